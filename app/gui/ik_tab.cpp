#include "ik_tab.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QFileDialog>
#include <QFontDatabase>
#include <QElapsedTimer>
#include <QGridLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSlider>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "armlab/ik/ik_scenario_text.hpp"
#include "armlab/kinematics/models.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/util/atomic_file.hpp"
#include "armlab/scenes/robot_pose.hpp"
#include "armlab/widgets/decimation.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "armlab/widgets/compact_combo.hpp"

namespace armlab::gui {

namespace {
QList<QPointF> toPoints(const std::vector<double>& time, const std::vector<double>& values, int columns) {
  const widgets::SampleView view{time.data(), values.data(), values.data(), time.size()};
  return widgets::decimateMinMax(view, time.empty() ? 0 : time.front(), time.empty() ? 1 : time.back(), columns);
}
}  // namespace

QString figureName(const std::string& key, const KinematicChain& chain) {
  // "<run>.<figure>[_<axis or joint>]" (appendRunFigures) as words with units: x, y, z in m, yaw in rad; a joint's
  // rate in rad/s or m/s by its type. The run label may itself hold dots ("singular_pass.dls_fuzzy",
  // "noisy.type2_fou0.1"); figure names never do, so the split is at the last one.
  const std::size_t dot = key.rfind('.');
  const QString run = QString::fromStdString(dot == std::string::npos ? std::string() : key.substr(0, dot));
  const std::string figure = dot == std::string::npos ? key : key.substr(dot + 1);
  const auto axisUnit = [](const std::string& axis) { return axis == "yaw" ? QStringLiteral("rad") : QStringLiteral("m"); };
  const auto after = [&](const std::string& prefix) { return figure.substr(prefix.size()); };
  const auto starts = [&](const std::string& prefix) { return figure.rfind(prefix, 0) == 0; };
  QString text;
  if (starts("iae_")) {
    text = QObject::tr("IAE of %1 [%2·s]").arg(QString::fromStdString(after("iae_")), axisUnit(after("iae_")));
  } else if (starts("max_abs_error_")) {
    text = QObject::tr("max |e| of %1 [%2]").arg(QString::fromStdString(after("max_abs_error_")), axisUnit(after("max_abs_error_")));
  } else if (starts("max_abs_rate_")) {
    const std::string joint = after("max_abs_rate_");
    QString unit = QStringLiteral("rad/s");
    for (const DhJoint& j : chain.joints())
      if (j.name == joint && j.type == JointType::prismatic) unit = QStringLiteral("m/s");
    text = QObject::tr("max |q̇| of %1 [%2]").arg(QString::fromStdString(joint), unit);
  } else if (figure == "time_to_converge_s") {
    text = QObject::tr("time to converge [s]");
  } else if (figure == "min_task_sigma") {
    text = QObject::tr("smallest singular value of the task Jacobian, min over the run");
  } else if (figure == "completed") {
    text = QObject::tr("completed (1 yes, 0 no)");
  } else if (figure == "training_rms_joint") {
    text = QObject::tr("training RMS error of the joints [rad]");
  } else if (figure == "min_damping" || figure == "max_damping") {
    text = figure == "min_damping" ? QObject::tr("DLS damping λ, min over the run") : QObject::tr("DLS damping λ, max over the run");
  } else if (starts("rms_error_after_")) {
    text = QObject::tr("RMS of ‖e‖ after %1").arg(QString::fromStdString(after("rms_error_after_")));
  } else if (starts("rms_joint_rate_after_")) {
    text = QObject::tr("RMS of ‖q̇‖ after %1").arg(QString::fromStdString(after("rms_joint_rate_after_")));
  } else if (starts("validation_rms_")) {
    text = QObject::tr("validation RMS of %1 [%2]").arg(QString::fromStdString(after("validation_rms_")), axisUnit(after("validation_rms_")));
  } else {
    text = QString::fromStdString(figure);
  }
  return run.isEmpty() ? text : QStringLiteral("%1: %2").arg(run, text);
}

double dragReach(const KinematicChain& chain) {
  // What the view is framed to while dragging, so that a pixel of mouse travel moves the target by a fraction of the
  // arm's size: the links (|a|, and |d| of revolute joints) plus each prismatic stroke, but a stroke counted at most
  // as long as the links. The SCARA's 15 m stroke (reachBound) framed the view so that 36 px moved the target 16 m.
  double links = 0, strokes = 0;
  for (const DhJoint& joint : chain.joints()) {
    links += std::abs(joint.a);
    if (joint.type == JointType::revolute) links += std::abs(joint.dOffset);
  }
  for (const DhJoint& joint : chain.joints())
    if (joint.type == JointType::prismatic) strokes += std::min(joint.upperLimit - joint.lowerLimit, links);
  return links + strokes;
}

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
  scenarioButton_ = new QPushButton(tr("Scenario…"));
  scenarioButton_->setObjectName("ikScenarioButton");
  scenarioButton_->setToolTip(tr("Edit and run one closed-loop IK run with every constant of its method (an IK "
                                 "scenario file, as armlab-cli ik --scenario reads)"));
  bar->addWidget(scenarioButton_);
  bar->addWidget(new QLabel(tr("Solver")));
  runs_ = new QComboBox;
  runs_->setObjectName("ikRunSolver");
  // It lists the solvers of the last experiment run; before one (e.g. in drag mode) it says so instead of being an
  // empty box. The drag target's solver is the "Point solver" below.
  runs_->setPlaceholderText(tr("run an experiment first"));
  runs_->setEnabled(false);
  bar->addWidget(runs_, 1);
  layout->addLayout(bar, 0, 0, 1, 2);
  auto* dragBar = new QHBoxLayout;
  dragToggle_ = new QCheckBox(tr("Drag target in 3D"));
  dragToggle_->setObjectName("ikDragTarget");
  dragToggle_->setToolTip(tr("Left-drag in the 3D view moves the target on the horizontal plane through it, "
                             "Ctrl+left-drag moves it up and down; the solver re-solves at every move (shift-drag "
                             "pans, the right button zooms)"));
  dragBar->addWidget(dragToggle_);
  dragBar->addWidget(new QLabel(tr("Model")));
  dragModel_ = new QComboBox;
  dragModel_->setObjectName("ikDragModel");
  for (const std::string& name : kinematicModelNames()) dragModel_->addItem(QString::fromStdString(name), QString::fromStdString(name));
  dragBar->addWidget(dragModel_, 1);
  dragBar->addWidget(new QLabel(tr("Point solver")));
  dragSolver_ = new QComboBox;
  for (const std::string& name : ikSolverNames()) dragSolver_->addItem(QString::fromStdString(name), QString::fromStdString(name));
  dragSolver_->setCurrentIndex(std::max(0, dragSolver_->findData("lm")));
  dragBar->addWidget(dragSolver_, 1);
  layout->addLayout(dragBar, 1, 0, 1, 2);
  dragStatus_ = new QLabel;
  dragStatus_->setObjectName("ikDragStatus");
  dragStatus_->setWordWrap(true);
  dragStatus_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  dragStatus_->hide();
  layout->addWidget(dragStatus_, 2, 0, 1, 2);
  status_ = new QLabel(tr("Pick an experiment and press Run."));
  status_->setWordWrap(true);
  layout->addWidget(status_, 3, 0, 1, 2);
  jointChart_ = new widgets::TimeSeriesChart(tr("Joint solution q(t)"), tr("q [rad or m]"));
  errorChart_ = new widgets::TimeSeriesChart(tr("Task error e = x_d − x"), tr("e [m or rad]"));
  layout->addWidget(jointChart_, 4, 0);
  layout->addWidget(errorChart_, 4, 1);
  auto* replayBar = new QHBoxLayout;
  replayBar->addWidget(new QLabel(tr("Replay in 3D")));
  replay_ = new QSlider(Qt::Horizontal);
  replay_->setEnabled(false);
  replayBar->addWidget(replay_, 1);
  layout->addLayout(replayBar, 5, 0, 1, 2);
  figures_ = new QTableWidget;
  figures_->setColumnCount(2);
  figures_->setHorizontalHeaderLabels({tr("figure"), tr("value")});
  figures_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  figures_->verticalHeader()->setVisible(false);
  notes_ = new QPlainTextEdit;
  notes_->setReadOnly(true);
  layout->addWidget(figures_, 6, 0);
  layout->addWidget(notes_, 6, 1);
  layout->setRowStretch(4, 3);
  layout->setRowStretch(6, 2);

  // The combo boxes size to a few words, not to their longest entry, so that the tab fits a 1280-pixel window without
  // a horizontal scroll bar (the experiment names made the first row 1,000 px wide); each list still opens wide.
  for (QComboBox* combo : {presets_, runs_, dragModel_, dragSolver_}) {
    widgets::sizeToAFewWords(combo, combo == presets_ ? 120 : 96, combo == presets_ ? 10 : 6);
  }
  connect(dragToggle_, &QCheckBox::toggled, this, &IkTab::setDragMode);
  // A new model or solver restarts drag mode with it.
  for (QComboBox* combo : {dragModel_, dragSolver_})
    connect(combo, &QComboBox::currentIndexChanged, this, [this] {
      if (!dragMode()) return;
      setDragMode(false);
      setDragMode(true);
    });

  connect(runButton_, &QPushButton::clicked, this, [this] { runPreset(presets_->currentData().toString()); });
  connect(scenarioButton_, &QPushButton::clicked, this, [this] {
    QDialog* editor = scenarioEditor();
    editor->show();
    editor->raise();
  });
  connect(runs_, &QComboBox::currentIndexChanged, this, [this] { showResult(); });
  connect(replay_, &QSlider::valueChanged, this, &IkTab::showRunAt);
  connect(this, &IkTab::finished, this, [this] {
    if (worker_.joinable()) worker_.join();
    runButton_->setEnabled(true);
    scenarioButton_->setEnabled(true);
    runs_->clear();
    runs_->setEnabled(result_.has_value() && !result_->runs.empty());
    if (!result_) return;
    for (const IkPresetRun& run : result_->runs) runs_->addItem(QString::fromStdString(run.label));
    runs_->setCurrentIndex(0);  // with a placeholder text the first item is not selected by itself
    showResult();
  });
}

IkTab::~IkTab() {
  if (worker_.joinable()) worker_.join();
}

void IkTab::runPreset(const QString& name) {
  if (busy()) return;
  const int index = presets_->findData(name);
  if (index >= 0) presets_->setCurrentIndex(index);
  startRun(name, [preset = name.toStdString()] { return runIkPreset(preset); });
}

bool IkTab::runScenarioText(const QString& json, QString* error) {
  if (busy()) {
    if (error) *error = tr("a run is still going");
    return false;
  }
  // Parsed and resolved here, so a bad key or a trajectory that does not fit the model is reported before anything
  // runs; the worker runs the resolved setup (shared: the job must be copyable, the reference is not).
  std::shared_ptr<IkRunSetup> setup;
  std::optional<KinematicChain> chain;
  try {
    const IkScenario scenario = parseIkScenario(json.toStdString());
    chain = makeKinematicModel(scenario.model);
    setup = std::make_shared<IkRunSetup>(resolveIkScenario(scenario, *chain));
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    status_->setText(tr("Scenario not run: %1").arg(QString::fromUtf8(e.what())));
    return false;
  }
  startRun(tr("the scenario (%1 on %2)").arg(QString::fromUtf8(toString(setup->options.method)), QString::fromStdString(chain->name())),
           [chain = *chain, setup] { return runResolvedIkScenario(chain, *setup); });
  return true;
}

QDialog* IkTab::scenarioEditor() {
  if (scenarioEditor_) return scenarioEditor_;
  auto* dialog = new QDialog(this);
  dialog->setObjectName("ikScenarioEditor");
  dialog->setWindowTitle(tr("IK scenario"));
  dialog->resize(560, 620);
  auto* layout = new QVBoxLayout(dialog);
  auto* intro = new QLabel(tr("One closed-loop IK run with every constant of its method. Unknown keys and values out of "
                              "range are refused by name. The same file runs headless: armlab-cli ik --scenario FILE."));
  intro->setWordWrap(true);
  layout->addWidget(intro);
  auto* templateBar = new QHBoxLayout;
  templateBar->addWidget(new QLabel(tr("Start from")));
  auto* model = new QComboBox;
  model->setObjectName("ikScenarioModel");
  for (const std::string& name : kinematicModelNames()) model->addItem(QString::fromStdString(name), QString::fromStdString(name));
  templateBar->addWidget(model, 1);
  auto* method = new QComboBox;
  method->setObjectName("ikScenarioMethod");
  for (const std::string& name : closedLoopMethodNames()) method->addItem(QString::fromStdString(name), QString::fromStdString(name));
  templateBar->addWidget(method, 1);
  auto* fill = new QPushButton(tr("Template"));
  fill->setToolTip(tr("Replace the text by the model's template with this method, every key at its default"));
  templateBar->addWidget(fill);
  layout->addLayout(templateBar);
  auto* text = new QPlainTextEdit;
  text->setObjectName("ikScenarioText");
  text->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  text->setLineWrapMode(QPlainTextEdit::NoWrap);
  layout->addWidget(text, 1);
  auto* message = new QLabel;
  message->setObjectName("ikScenarioMessage");
  message->setWordWrap(true);
  message->setTextInteractionFlags(Qt::TextSelectableByMouse);
  message->setStyleSheet("color: #b00020;");
  layout->addWidget(message);
  auto* buttons = new QHBoxLayout;
  auto* open = new QPushButton(tr("Open…"));
  auto* save = new QPushButton(tr("Save…"));
  auto* run = new QPushButton(tr("Run"));
  run->setObjectName("ikScenarioRun");
  run->setDefault(true);
  auto* close = new QPushButton(tr("Close"));
  buttons->addWidget(open);
  buttons->addWidget(save);
  buttons->addStretch(1);
  buttons->addWidget(run);
  buttons->addWidget(close);
  layout->addLayout(buttons);

  const auto fillTemplate = [model, method, text, message] {
    try {
      const IkScenario scenario = ikScenarioTemplate(model->currentData().toString().toStdString(),
                                                     method->currentData().toString().toStdString());
      text->setPlainText(QString::fromStdString(serializeIkScenario(scenario)));
      message->clear();
    } catch (const std::exception& e) {
      message->setText(QString::fromUtf8(e.what()));
    }
  };
  // The 2-link arm's §3.2.1 loop to start with.
  method->setCurrentIndex(std::max(0, method->findData("fuzzy_pd")));
  fillTemplate();
  connect(fill, &QPushButton::clicked, dialog, fillTemplate);
  connect(run, &QPushButton::clicked, dialog, [this, text, message, dialog] {
    QString error;
    if (runScenarioText(text->toPlainText(), &error)) {
      message->clear();
      dialog->hide();
    } else {
      message->setText(error);
    }
  });
  connect(close, &QPushButton::clicked, dialog, &QDialog::hide);
  connect(open, &QPushButton::clicked, dialog, [dialog, text, message] {
    const QString path = QFileDialog::getOpenFileName(dialog, tr("Open an IK scenario"), {}, tr("IK scenario (*.json)"));
    if (path.isEmpty()) return;
    try {
      text->setPlainText(QString::fromStdString(readScenarioText(path.toStdString())));
      message->clear();
    } catch (const std::exception& e) {
      message->setText(QString::fromUtf8(e.what()));
    }
  });
  connect(save, &QPushButton::clicked, dialog, [dialog, text, message] {
    QString path = QFileDialog::getSaveFileName(dialog, tr("Save the IK scenario"), QStringLiteral("ik_scenario.json"), tr("IK scenario (*.json)"));
    if (path.isEmpty()) return;
    try {
      parseIkScenario(text->toPlainText().toStdString());  // a file that would not load again is not written
      const std::string content = text->toPlainText().toStdString();
      writeFileAtomically(path.toStdString(), [&](std::ostream& out) { out << content; });
      message->clear();
    } catch (const std::exception& e) {
      message->setText(QString::fromUtf8(e.what()));
    }
  });
  scenarioEditor_ = dialog;
  return dialog;
}

QString IkTab::scenarioText() {
  return scenarioEditor()->findChild<QPlainTextEdit*>("ikScenarioText")->toPlainText();
}

void IkTab::setScenarioText(const QString& json) {
  scenarioEditor()->findChild<QPlainTextEdit*>("ikScenarioText")->setPlainText(json);
}

void IkTab::startRun(const QString& what, std::function<IkPresetResult()> job) {
  if (worker_.joinable()) worker_.join();
  runButton_->setEnabled(false);
  scenarioButton_->setEnabled(false);
  status_->setText(tr("Running %1 …").arg(what));
  finished_ = false;
  worker_ = std::thread([this, job = std::move(job)] {
    std::optional<IkPresetResult> result;
    std::optional<KinematicChain> chain;
    QString error;
    try {
      result = job();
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
    auto* name = new QTableWidgetItem(figureName(result_->figures[i].first, *chain_));
    name->setToolTip(QString::fromStdString(result_->figures[i].first));  // the key, as armlab-cli ik --json writes it
    figures_->setItem(static_cast<int>(i), 0, name);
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

void IkTab::setDragMode(bool on) {
  if (on == dragMode()) return;
  {
    const QSignalBlocker block(dragToggle_);
    dragToggle_->setChecked(on);
  }
  dragResult_.reset();
  if (!on) {
    dragChain_.reset();
    dragIk_.reset();
    dragStatus_->hide();
    emit dragModeChanged(false, dragTarget_);
    return;
  }
  try {
    dragChain_ = makeKinematicModel(dragModel_->currentData().toString().toStdString());
    IkOptions options;
    // Solved on the GUI thread at every mouse move: bounded so the view stays responsive (restarts included).
    options.timeBudget = 0.02;
    options.maxAttempts = 8;
    dragIk_ = makeIkSolver(dragSolver_->currentData().toString().toStdString(), *dragChain_, options);
    // Start away from the stretched-out singularity; prismatic joints a tenth into their travel (the SCARA's
    // 15 m stroke would put mid-range far above the arm).
    const Vector lower = dragChain_->lowerLimits(), upper = dragChain_->upperLimits();
    dragQ_ = Vector::Constant(dragChain_->dof(), 0.4);
    for (int i = 0; i < dragChain_->dof(); ++i)
      if (dragChain_->joint(i).type == JointType::prismatic) dragQ_[i] = lower[i] + 0.1 * (upper[i] - lower[i]);
    dragTarget_ = forwardKinematics(*dragChain_, dragQ_).translation();
  } catch (const std::exception& e) {
    dragChain_.reset();
    dragIk_.reset();
    emit failed(QString::fromUtf8(e.what()));
    const QSignalBlocker block(dragToggle_);
    dragToggle_->setChecked(false);
    return;
  }
  dragStatus_->show();
  emit dragModeChanged(true, dragTarget_);
  solveDragTarget();
}

void IkTab::setDragTarget(const Eigen::Vector3d& p_WT) {
  if (!dragMode() || !p_WT.allFinite()) return;
  dragTarget_ = p_WT;
  solveDragTarget();
}

void IkTab::solveDragTarget() {
  QElapsedTimer clock;
  clock.start();
  try {
    dragResult_ = dragIk_->solvePosition(dragTarget_, dragQ_);
  } catch (const std::exception& e) {
    emit failed(QString::fromUtf8(e.what()));
    return;
  }
  dragSolveMs_ = clock.nsecsElapsed() * 1e-6;
  // The next solve starts from this one (its closest point when the target is out of reach), so the arm moves
  // continuously instead of jumping between branches.
  dragQ_ = dragResult_->q;
  dragStatus_->setText(dragStatusText());
  emit dragTargetChanged(dragTarget_);
  try {
    emit poseChanged(scenes::chainPose(*dragChain_, dragResult_->q), dragReach(*dragChain_));
  } catch (const std::exception& e) {
    emit failed(QString::fromUtf8(e.what()));
  }
}

QString IkTab::dragStatusText() const {
  if (!dragResult_ || !dragChain_) return {};
  const IkResult& r = *dragResult_;
  QStringList joints;
  for (int i = 0; i < r.q.size(); ++i)
    joints << QStringLiteral("%1 %2").arg(r.q[i], 0, 'f', 4).arg(dragChain_->joint(i).type == JointType::prismatic ? "m" : "rad");
  const Eigen::Vector3d reached = r.achieved.translation();
  QString text = tr("Target (%1, %2, %3) m — %4: ‖e‖ = %5 m after %6 iterations (%7 ms)")
                     .arg(dragTarget_.x(), 0, 'f', 3).arg(dragTarget_.y(), 0, 'f', 3).arg(dragTarget_.z(), 0, 'f', 3)
                     .arg(QString::fromUtf8(toString(r.status)))
                     .arg(r.residual, 0, 'g', 3).arg(r.iterations).arg(dragSolveMs_, 0, 'f', 2);
  if (r.status == IkStatus::unreachable)
    text += tr(" — unreachable: the arm shows the closest point (%1, %2, %3) m")
                .arg(reached.x(), 0, 'f', 3).arg(reached.y(), 0, 'f', 3).arg(reached.z(), 0, 'f', 3);
  return text + tr("\nq = (%1)").arg(joints.join(", "));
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
