#include "ik_tab.hpp"

#include <QComboBox>
#include <QGridLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSlider>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "armlab/kinematics/models.hpp"
#include "armlab/scenes/robot_pose.hpp"
#include "armlab/widgets/decimation.hpp"
#include "armlab/widgets/time_series_chart.hpp"

namespace armlab::gui {

namespace {
QList<QPointF> toPoints(const std::vector<double>& time, const std::vector<double>& values, int columns) {
  const widgets::SampleView view{time.data(), values.data(), values.data(), time.size()};
  return widgets::decimateMinMax(view, time.empty() ? 0 : time.front(), time.empty() ? 1 : time.back(), columns);
}
}  // namespace

IkTab::IkTab(QWidget* parent) : QWidget(parent) {
  auto* layout = new QGridLayout(this);
  auto* bar = new QHBoxLayout;
  bar->addWidget(new QLabel(tr("Experiment")));
  presets_ = new QComboBox;
  for (const IkPresetInfo& info : ikPresets()) {
    presets_->addItem(QString::fromStdString(info.name), QString::fromStdString(info.name));
    presets_->setItemData(presets_->count() - 1, QString::fromStdString(info.description), Qt::ToolTipRole);
  }
  bar->addWidget(presets_, 1);
  runButton_ = new QPushButton(tr("Run"));
  bar->addWidget(runButton_);
  bar->addWidget(new QLabel(tr("Solver")));
  runs_ = new QComboBox;
  bar->addWidget(runs_, 1);
  layout->addLayout(bar, 0, 0, 1, 2);
  status_ = new QLabel(tr("Pick an experiment and press Run."));
  status_->setWordWrap(true);
  layout->addWidget(status_, 1, 0, 1, 2);
  jointChart_ = new widgets::TimeSeriesChart(tr("Joint solution q(t)"), tr("q [rad or m]"));
  errorChart_ = new widgets::TimeSeriesChart(tr("Task error e = x_d − x"), tr("e [m or rad]"));
  layout->addWidget(jointChart_, 2, 0);
  layout->addWidget(errorChart_, 2, 1);
  auto* replayBar = new QHBoxLayout;
  replayBar->addWidget(new QLabel(tr("Replay in 3D")));
  replay_ = new QSlider(Qt::Horizontal);
  replay_->setEnabled(false);
  replayBar->addWidget(replay_, 1);
  layout->addLayout(replayBar, 3, 0, 1, 2);
  figures_ = new QTableWidget;
  figures_->setColumnCount(2);
  figures_->setHorizontalHeaderLabels({tr("figure"), tr("value")});
  figures_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  figures_->verticalHeader()->setVisible(false);
  notes_ = new QPlainTextEdit;
  notes_->setReadOnly(true);
  layout->addWidget(figures_, 4, 0);
  layout->addWidget(notes_, 4, 1);
  layout->setRowStretch(2, 3);
  layout->setRowStretch(4, 2);

  connect(runButton_, &QPushButton::clicked, this, [this] { runPreset(presets_->currentData().toString()); });
  connect(runs_, &QComboBox::currentIndexChanged, this, [this] { showResult(); });
  connect(replay_, &QSlider::valueChanged, this, &IkTab::showRunAt);
  connect(this, &IkTab::finished, this, [this] {
    if (worker_.joinable()) worker_.join();
    runButton_->setEnabled(true);
    runs_->clear();
    if (!result_) return;
    for (const IkPresetRun& run : result_->runs) runs_->addItem(QString::fromStdString(run.label));
    showResult();
  });
}

IkTab::~IkTab() {
  if (worker_.joinable()) worker_.join();
}

void IkTab::runPreset(const QString& name) {
  if (busy()) return;
  if (worker_.joinable()) worker_.join();
  const int index = presets_->findData(name);
  if (index >= 0) presets_->setCurrentIndex(index);
  runButton_->setEnabled(false);
  status_->setText(tr("Running %1 …").arg(name));
  finished_ = false;
  worker_ = std::thread([this, preset = name.toStdString()] {
    std::optional<IkPresetResult> result;
    std::optional<KinematicChain> chain;
    QString error;
    try {
      result = runIkPreset(preset);
      chain = makeKinematicModel(result->model);
    } catch (const std::exception& e) {
      error = QString::fromUtf8(e.what());
    }
    QMetaObject::invokeMethod(this, [this, result = std::move(result), chain = std::move(chain), error]() mutable {
      result_ = std::move(result);
      chain_ = std::move(chain);
      finished_ = true;
      if (!error.isEmpty()) {
        status_->setText(tr("Failed: %1").arg(error));
        emit failed(error);
      }
      emit finished();
    }, Qt::QueuedConnection);
  });
}

void IkTab::showResult() {
  const int index = runs_->currentIndex();
  if (!result_ || index < 0 || index >= static_cast<int>(result_->runs.size())) return;
  const ClosedLoopRun& run = result_->runs[static_cast<std::size_t>(index)].run;
  status_->setText(tr("%1 on %2 — %3: %4%5")
                       .arg(QString::fromStdString(result_->name), QString::fromStdString(result_->model),
                            QString::fromStdString(result_->runs[static_cast<std::size_t>(index)].label),
                            run.completed ? tr("completed") : tr("stopped"),
                            run.message.empty() ? QString() : QStringLiteral(" (%1)").arg(QString::fromStdString(run.message))));
  const int dof = run.q.empty() ? 0 : static_cast<int>(run.q.front().size());
  std::vector<widgets::SeriesStyle> jointStyles, errorStyles;
  for (int j = 0; j < dof; ++j) jointStyles.push_back({tr("q%1").arg(j + 1), QColor::fromHsv(70 * j, 200, 190), false, true});
  for (std::size_t a = 0; a < run.axes.size(); ++a)
    errorStyles.push_back({QString::fromUtf8(toString(run.axes[a])), QColor::fromHsv(static_cast<int>(70 * a), 200, 190), false, true});
  jointChart_->setSeries(jointStyles);
  errorChart_->setSeries(errorStyles);
  jointChart_->setFollowing(false);
  errorChart_->setFollowing(false);
  const double t1 = run.time.empty() ? 1.0 : run.time.back();
  std::vector<double> values(run.time.size());
  for (int j = 0; j < dof; ++j) {
    for (std::size_t k = 0; k < run.time.size(); ++k) values[k] = run.q[k][j];
    jointChart_->setPoints(j, toPoints(run.time, values, jointChart_->plotColumns()));
  }
  for (std::size_t a = 0; a < run.axes.size(); ++a) {
    for (std::size_t k = 0; k < run.time.size(); ++k) values[k] = run.error[k][static_cast<Eigen::Index>(a)];
    errorChart_->setPoints(static_cast<int>(a), toPoints(run.time, values, errorChart_->plotColumns()));
  }
  for (widgets::TimeSeriesChart* chart : {jointChart_, errorChart_}) {
    chart->setTimeRange(run.time.empty() ? 0.0 : run.time.front(), t1);
    chart->fitValueAxis();
  }
  figures_->setRowCount(static_cast<int>(result_->figures.size()));
  for (std::size_t i = 0; i < result_->figures.size(); ++i) {
    figures_->setItem(static_cast<int>(i), 0, new QTableWidgetItem(QString::fromStdString(result_->figures[i].first)));
    figures_->setItem(static_cast<int>(i), 1, new QTableWidgetItem(QString::number(result_->figures[i].second, 'g', 5)));
  }
  QString notes = QString::fromStdString(result_->description) + "\n\n";
  for (const std::string& note : result_->notes) notes += "• " + QString::fromStdString(note) + "\n";
  notes_->setPlainText(notes);
  replay_->setRange(0, std::max(0, static_cast<int>(run.time.size()) - 1));
  replay_->setEnabled(!run.time.empty());
  replay_->setValue(replay_->maximum());
  showRunAt(replay_->value());
}

void IkTab::showRunAt(int sliderPosition) {
  const int index = runs_->currentIndex();
  if (!result_ || !chain_ || index < 0 || index >= static_cast<int>(result_->runs.size())) return;
  const ClosedLoopRun& run = result_->runs[static_cast<std::size_t>(index)].run;
  if (sliderPosition < 0 || sliderPosition >= static_cast<int>(run.q.size())) return;
  try {
    emit poseChanged(scenes::chainPose(*chain_, run.q[static_cast<std::size_t>(sliderPosition)]), chain_->reachBound());
  } catch (const std::exception& e) {
    emit failed(QString::fromUtf8(e.what()));
  }
}

}  // namespace armlab::gui
