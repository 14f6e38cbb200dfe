#include "chart_area.hpp"

#include <QChart>
#include <QComboBox>
#include <QElapsedTimer>
#include <QLineSeries>
#include <QColor>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QScrollArea>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "armlab/scenario/robot_defaults.hpp"
#include "armlab/widgets/chart_export.hpp"
#include "armlab/widgets/decimation.hpp"
#include "armlab/widgets/phase_plot_chart.hpp"
#include "armlab/widgets/chart_style.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "armlab/widgets/compact_combo.hpp"
#include "main_window.hpp"
#include "simulation_runner.hpp"

namespace armlab::gui {

const char* quantityName(int quantity) {
  static const char* names[] = {"position", "error", "torque"};
  return names[quantity];
}

const char* signalName(ChartSignal signal) {
  static const char* names[] = {"position", "velocity", "error", "error_rate", "torque", "internal", "phase"};
  return names[static_cast<int>(signal)];
}

namespace {
/// A picker entry's data: a ChartSignal, or kInternalItem + the internal's index.
constexpr int kInternalItem = 1000;
/// A phase plot redraws at most this often while the runs stream (each redraw replaces whole curves of up to
/// PhasePlotChart::kMaxPoints points, and takes the frame's one chart rebuild: kChartRebuildsPerFrame).
constexpr qint64 kPhaseRedrawMs = 100;

/// The joint an internal belongs to, from its name's trailing number (s1, theta_hat_m2, f_hat3), 0-based; −1 when it
/// has none or it is beyond the robot's joints (weight_norm, theta_hat_alpha).
int jointOfInternal(const QString& name, int dof) {
  int digits = 0;
  while (digits < name.size() && name.at(name.size() - 1 - digits).isDigit()) ++digits;
  if (digits == 0 || digits == name.size()) return -1;
  const int number = name.right(digits).toInt();
  return number >= 1 && number <= dof ? number - 1 : -1;
}

QElapsedTimer& phaseClock() {
  static QElapsedTimer clock = [] {
    QElapsedTimer c;
    c.start();
    return c;
  }();
  return clock;
}
}  // namespace

ChartArea::ChartArea(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  selector_ = new QHBoxLayout;
  selector_->setContentsMargins(4, 2, 4, 0);
  layout->addLayout(selector_);
  // The grid scrolls rather than widen the window: its charts' minimum sizes must not push the 3D view off screen.
  auto* gridHolder = new QWidget;
  grid_ = new QGridLayout(gridHolder);
  grid_->setContentsMargins(0, 0, 0, 0);
  grid_->setSpacing(2);
  auto* scroll = new QScrollArea;
  scroll->setObjectName("chartScroll");
  scroll->setWidget(gridHolder);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  layout->addWidget(scroll, 1);
}

void ChartArea::rebuild(const QStringList& names, const std::vector<QColor>& colours, const std::vector<Joint>& joints,
                        const std::vector<std::vector<Internal>>& internals) {
  for (QToolButton* button : jointButtons_) delete button;
  jointButtons_.clear();
  for (auto& row : charts_)
    for (widgets::TimeSeriesChart* chart : row) {
      grid_->removeWidget(chart);
      delete chart;
    }
  charts_.assign(3, {});
  chartStates_.clear();
  torqueChartShownTime_.clear();
  while (QLayoutItem* item = selector_->takeAt(0)) {
    delete item->widget();
    delete item;
  }
  for (auto& row : cells_)
    for (QWidget* cell : row) delete cell;
  cells_.assign(3, {});
  joints_ = joints;
  labels_ = names;
  colours_ = colours;
  const int dof = static_cast<int>(joints.size());
  signals_.clear();
  for (int q = 0; q < 3; ++q)
    for (int j = 0; j < dof; ++j) signals_.push_back(q == 0 ? ChartSignal::Position : q == 1 ? ChartSignal::Error : ChartSignal::Torque);
  shownInternal_.assign(signals_.size(), -1);
  phasePlots_.assign(signals_.size(), nullptr);  // the cells own them (deleted with the cells above)
  phaseDrawnUntil_.assign(signals_.size(), -1.0);
  phaseDrawnAt_.assign(signals_.size(), 0);
  // Every run's internals, each name (and unit) once: "s1" of P-SMC and of the HJI law are one signal, a curve each.
  internals_.clear();
  for (std::size_t run = 0; run < internals.size(); ++run)
    for (std::size_t i = 0; i < internals[run].size(); ++i) {
      const Internal& internal = internals[run][i];
      auto found = std::find_if(internals_.begin(), internals_.end(), [&](const InternalSignal& known) {
        return known.internal.name == internal.name && known.recordedUnit == internal.unit;
      });
      if (found == internals_.end()) {
        InternalSignal signal{internal, internal.unit, jointOfInternal(internal.name, dof),
                              std::vector<int>(static_cast<std::size_t>(names.size()), -1)};
        // A law's per-joint internal reads in its joint's units (s3 of the SCARA's sliding d3 in m/s, not rad/s);
        // the recording names it as the controller does.
        if (signal.joint >= 0 && joints[static_cast<std::size_t>(signal.joint)].prismatic)
          signal.internal.unit = QString::fromStdString(unitForJoint(internal.unit.toStdString(), JointType::prismatic));
        internals_.push_back(std::move(signal));
        found = internals_.end() - 1;
      }
      if (run < found->channel.size()) found->channel[run] = kChannelsPerJoint * dof + static_cast<int>(i);
    }
  for (int q = 0; q < 3; ++q)
    for (int j = 0; j < dof; ++j) {
      auto* chart = new widgets::TimeSeriesChart(QString(), QString());
      // Columns share the width equally whatever their titles' lengths (the size hint would widen the first).
      chart->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Expanding);
      chart->setObjectName(QStringLiteral("chart:%1:%2").arg(quantityName(q)).arg(j + 1));
      connect(chart, &widgets::TimeSeriesChart::userTimeRangeChanged, this, [this](double t0, double t1) {
        emit userZoomed();
        userT0_ = t0;
        userT1_ = t1;
      });
      connect(chart, &widgets::TimeSeriesChart::followingChanged, this, [this](bool on) {
        if (on) emit followRequested();
      });
      // A new plot width (resize, wider axis labels) changes the decimation's column count: decimate again.
      connect(chart->chart(), &QChart::plotAreaChanged, this, &ChartArea::redrawNeeded);
      // A curve hidden or shown from the legend, or the autoscale mode changed: settle and fit that chart again.
      const std::size_t index = static_cast<std::size_t>(q * dof + j);
      connect(chart, &widgets::TimeSeriesChart::displayChanged, this, [this, index] {
        if (index < chartStates_.size()) chartStates_[index].valid = false;
        emit redrawNeeded();
      });
      // The cell: a picker of the chart's signal above it.
      auto* cell = new QWidget(grid_->parentWidget());
      cell->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Expanding);
      auto* cellLayout = new QVBoxLayout(cell);
      cellLayout->setContentsMargins(0, 0, 0, 0);
      cellLayout->setSpacing(0);
      auto* picker = new QComboBox;
      picker->setObjectName(QStringLiteral("signal:%1:%2").arg(quantityName(q)).arg(j + 1));
      picker->setToolTip(tr("What this chart shows"));
      const bool prismatic = joints[static_cast<std::size_t>(j)].prismatic;
      picker->addItem(tr("position q"), static_cast<int>(ChartSignal::Position));
      picker->addItem(tr("velocity q̇"), static_cast<int>(ChartSignal::Velocity));
      picker->addItem(tr("error e"), static_cast<int>(ChartSignal::Error));
      picker->addItem(tr("error rate ė"), static_cast<int>(ChartSignal::ErrorRate));
      picker->addItem(prismatic ? tr("force τ") : tr("torque τ"), static_cast<int>(ChartSignal::Torque));
      picker->addItem(tr("phase plot e vs ė"), static_cast<int>(ChartSignal::Phase));
      // The controllers' internals of this joint (s1 on joint 1) and those of no joint (a weight norm), naming the
      // runs that have them.
      for (std::size_t i = 0; i < internals_.size(); ++i) {
        const InternalSignal& signal = internals_[i];
        if (signal.joint != j && signal.joint != -1) continue;
        QStringList owners;
        for (std::size_t run = 0; run < signal.channel.size(); ++run)
          if (signal.channel[run] >= 0 && static_cast<int>(run) < names.size()) owners << names[static_cast<int>(run)];
        const QString name = signal.internal.unit.isEmpty() ? signal.internal.name
                                                            : QStringLiteral("%1 [%2]").arg(signal.internal.name, signal.internal.unit);
        picker->addItem(tr("%1: %2").arg(name, owners.join(", ")), kInternalItem + static_cast<int>(i));
      }
      // The list may hold long entries (a 6-joint adaptive law's estimates): the cell's width does not follow them.
      widgets::sizeToAFewWords(picker, 110, 10);
      picker->setCurrentIndex(picker->findData(static_cast<int>(signals_[static_cast<std::size_t>(q * dof + j)])));
      connect(picker, &QComboBox::activated, this, [this, q, j, picker] {
        const int data = picker->currentData().toInt();
        if (data >= kInternalItem) showSignal(static_cast<std::size_t>(q), static_cast<std::size_t>(j), ChartSignal::Internal, data - kInternalItem);
        else showSignal(static_cast<std::size_t>(q), static_cast<std::size_t>(j), static_cast<ChartSignal>(data), -1);
      });
      cellLayout->addWidget(picker);
      cellLayout->addWidget(chart, 1);
      cell->hide();  // until relayout() places it
      charts_[static_cast<std::size_t>(q)].push_back(chart);
      cells_[static_cast<std::size_t>(q)].push_back(cell);
      configure(static_cast<std::size_t>(q), static_cast<std::size_t>(j));
    }
  // The joint selector: one toggle per joint; until the user toggles one, the first joints that fit are shown.
  selector_->addWidget(new QLabel(tr("Joints shown:")));
  for (int j = 0; j < dof; ++j) {
    const Joint& joint = joints[static_cast<std::size_t>(j)];
    auto* button = new QToolButton;
    button->setObjectName(QStringLiteral("joint-button:%1").arg(j));
    const bool named = !joint.name.isEmpty() && joint.name != QStringLiteral("q%1").arg(j + 1);
    button->setText(named ? QStringLiteral("%1: %2").arg(j + 1).arg(joint.name) : QStringLiteral("q%1").arg(j + 1));
    button->setToolTip(tr("Show or hide joint %1's charts (%2 joint)").arg(j + 1).arg(joint.prismatic ? tr("prismatic") : tr("revolute")));
    button->setCheckable(true);
    button->setChecked(true);
    connect(button, &QToolButton::clicked, this, [this, j](bool on) {
      userChoseJoints_ = true;
      setJointVisible(j, on);
    });
    selector_->addWidget(button);
    jointButtons_.push_back(button);
  }
  selector_->addStretch(1);
  userChoseJoints_ = false;
  fitJointsToWidth();
}

void ChartArea::fitJointsToWidth() {
  if (userChoseJoints_ || charts_.empty() || charts_[0].size() != jointButtons_.size()) return;
  const int fitting = std::clamp(width() / kMinimumColumnWidth, 1, kMaxAutoJoints);
  bool changed = false;
  for (std::size_t j = 0; j < jointButtons_.size(); ++j) {
    const bool visible = static_cast<int>(j) < fitting;
    if (jointButtons_[j]->isChecked() == visible && cells_[0][j]->isHidden() != visible) continue;
    const QSignalBlocker block(jointButtons_[j]);
    jointButtons_[j]->setChecked(visible);
    changed = true;
  }
  if (changed) relayout();
}

void ChartArea::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  fitJointsToWidth();
}

int ChartArea::visibleJointCount() const {
  int count = 0;
  for (std::size_t j = 0; j < jointButtons_.size(); ++j) count += jointVisible(static_cast<int>(j));
  return count;
}

void ChartArea::setJointVisible(int joint, bool visible) {
  if (joint < 0 || joint >= static_cast<int>(jointButtons_.size())) return;
  {
    const QSignalBlocker block(jointButtons_[static_cast<std::size_t>(joint)]);
    jointButtons_[static_cast<std::size_t>(joint)]->setChecked(visible);
  }
  relayout();
}

void ChartArea::relayout() {
  if (charts_.empty() || charts_[0].size() != jointButtons_.size() || cells_.size() != charts_.size()) return;
  // The shown joints' charts in consecutive columns of equal stretch; the grid is laid out afresh (hiding columns
  // in place left a shown one at its minimum width after a resize, and the grid wider than the view).
  for (auto& row : cells_)
    for (QWidget* cell : row) grid_->removeWidget(cell);
  for (int c = 0; c < grid_->columnCount(); ++c) grid_->setColumnStretch(c, 0);
  const std::size_t dof = jointButtons_.size();
  int column = 0;
  for (std::size_t j = 0; j < dof; ++j) {
    const bool visible = jointButtons_[j]->isChecked();
    for (std::size_t q = 0; q < charts_.size(); ++q) {
      widgets::TimeSeriesChart* chart = charts_[q][j];
      // Drawn afresh when shown again: its settled part was not kept up while hidden.
      if (visible && chart->isHidden() && q * dof + j < chartStates_.size()) chartStates_[q * dof + j].valid = false;
      if (visible && cells_[q][j]->isHidden()) phaseDrawnUntil_[q * dof + j] = -1.0;
      showCellView(q, j, visible);
      cells_[q][j]->setVisible(visible);
      if (visible) grid_->addWidget(cells_[q][j], static_cast<int>(q), column);
    }
    if (visible) grid_->setColumnStretch(column++, 1);
  }
  emit redrawNeeded();
}

bool ChartArea::jointVisible(int joint) const {
  return joint >= 0 && joint < static_cast<int>(jointButtons_.size()) && jointButtons_[static_cast<std::size_t>(joint)]->isChecked();
}

QToolButton* ChartArea::jointButton(int joint) const {
  return joint >= 0 && joint < static_cast<int>(jointButtons_.size()) ? jointButtons_[static_cast<std::size_t>(joint)] : nullptr;
}

void ChartArea::configure(std::size_t row, std::size_t joint) {
  const std::size_t dof = joints_.size();
  const std::size_t index = row * dof + joint;
  const ChartSignal shown = signals_[index];
  const Joint& info = joints_[joint];
  const int j = static_cast<int>(joint) + 1;
  const bool named = !info.name.isEmpty() && info.name != QStringLiteral("q%1").arg(j);  // the PUMA's are q1…q6
  const QString which = named ? QStringLiteral("%1 (%2)").arg(j).arg(info.name) : QString::number(j);
  const QString length = info.prismatic ? QStringLiteral("m") : QStringLiteral("rad");
  const InternalSignal* internal =
      shown == ChartSignal::Internal && shownInternal_[index] >= 0 ? &internals_[static_cast<std::size_t>(shownInternal_[index])] : nullptr;
  QString title, axis;
  switch (shown) {
    case ChartSignal::Position: title = tr("Joint %1 position").arg(which), axis = tr("q%1 [%2]").arg(j).arg(length); break;
    case ChartSignal::Velocity: title = tr("Joint %1 velocity").arg(which), axis = tr("q̇%1 [%2/s]").arg(j).arg(length); break;
    case ChartSignal::Phase:  // the time chart stands hidden behind the phase plot; it keeps the error's look
    case ChartSignal::Error: title = tr("Joint %1 tracking error e = q_d − q").arg(which), axis = tr("e%1 [%2]").arg(j).arg(length); break;
    case ChartSignal::ErrorRate: title = tr("Joint %1 error rate ė = q̇_d − q̇").arg(which), axis = tr("ė%1 [%2/s]").arg(j).arg(length); break;
    case ChartSignal::Torque:
      title = info.prismatic ? tr("Joint %1 force").arg(which) : tr("Joint %1 torque").arg(which);
      axis = tr("τ%1 [%2]").arg(j).arg(info.prismatic ? QStringLiteral("N") : QStringLiteral("N·m"));
      break;
    case ChartSignal::Internal: {
      const QString name = internal ? internal->internal.name : QString();
      const QString unit = internal ? internal->internal.unit : QString();
      title = tr("Controllers' internal %1").arg(name);
      // The value axis of a short chart has room for about a dozen characters: a long name ("theta_hat_alpha") is
      // in the title already, so its axis says only the unit.
      axis = unit.isEmpty() ? name : name.size() + unit.size() <= 10 ? QStringLiteral("%1 [%2]").arg(name, unit) : QStringLiteral("[%1]").arg(unit);
      break;
    }
  }
  widgets::TimeSeriesChart* chart = charts_[row][joint];
  chart->chart()->setTitle(title);
  chart->valueAxis()->setTitleText(axis);
  std::vector<widgets::SeriesStyle> styles;
  for (int c = 0; c < labels_.size(); ++c) {
    // A run whose controller has no such internal keeps its (empty) curve, so the curves stay in run order, but
    // not a legend entry: the legend lists who has it, as the picker does.
    const bool lacks = internal && (static_cast<std::size_t>(c) >= internal->channel.size() || internal->channel[static_cast<std::size_t>(c)] < 0);
    styles.push_back({lacks ? tr("%1 (none)").arg(labels_[c]) : labels_[c],
                      c < static_cast<int>(colours_.size()) ? colours_[static_cast<std::size_t>(c)] : QColor(Qt::gray), false, !lacks});
  }
  if (shown == ChartSignal::Phase) {
    widgets::PhasePlotChart*& phase = phasePlots_[index];
    if (!phase) {
      phase = new widgets::PhasePlotChart;
      phase->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Expanding);
      phase->setObjectName(QStringLiteral("phase:%1:%2").arg(quantityName(static_cast<int>(row))).arg(j));
      phase->hide();
      cells_[row][joint]->layout()->addWidget(phase);
      static_cast<QVBoxLayout*>(cells_[row][joint]->layout())->setStretchFactor(phase, 1);
    }
    phase->chart()->setTitle(tr("Joint %1 phase plot: ė against e").arg(which));
    phase->errorAxis()->setTitleText(tr("e%1 [%2]").arg(j).arg(length));
    phase->rateAxis()->setTitleText(tr("ė%1 [%2/s]").arg(j).arg(length));
    phase->setCurves(styles);
    phaseDrawnUntil_[index] = -1.0;
  }
  // The desired trajectory last, so its dashed line is drawn over runs that track it closely.
  if (shown == ChartSignal::Position || shown == ChartSignal::Velocity) styles.push_back({tr("desired"), widgets::desiredColour(), true, true});
  chart->setSeries(styles);
  if (index < chartStates_.size()) chartStates_[index].valid = false;
}

void ChartArea::showCellView(std::size_t row, std::size_t joint, bool jointShown) {
  const std::size_t index = row * joints_.size() + joint;
  const bool phase = signals_[index] == ChartSignal::Phase;
  charts_[row][joint]->setVisible(jointShown && !phase);
  if (phasePlots_[index]) phasePlots_[index]->setVisible(jointShown && phase);
}

void ChartArea::syncPicker(std::size_t row, std::size_t joint) {
  const std::size_t index = row * joints_.size() + joint;
  if (auto* picker = cells_[row][joint]->findChild<QComboBox*>()) {
    const QSignalBlocker block(picker);
    const int data = signals_[index] == ChartSignal::Internal ? kInternalItem + shownInternal_[index] : static_cast<int>(signals_[index]);
    picker->setCurrentIndex(picker->findData(data));
  }
}

void ChartArea::showSignal(std::size_t row, std::size_t joint, ChartSignal signal, int internal) {
  const std::size_t dof = joints_.size();
  if (row >= charts_.size() || joint >= dof) return;
  if (signal == ChartSignal::Internal && (internal < 0 || internal >= static_cast<int>(internals_.size()))) return;
  const std::size_t index = row * dof + joint;
  signals_[index] = signal;
  shownInternal_[index] = signal == ChartSignal::Internal ? internal : -1;
  syncPicker(row, joint);
  configure(row, joint);
  showCellView(row, joint, jointVisible(static_cast<int>(joint)));
  emit redrawNeeded();
}

void ChartArea::setSignal(ChartQuantity row, int joint, ChartSignal signal) {
  if (joint < 0 || signal == ChartSignal::Internal) return;  // an internal needs its name: setInternal
  showSignal(static_cast<std::size_t>(row), static_cast<std::size_t>(joint), signal, -1);
}

bool ChartArea::setInternal(ChartQuantity row, int joint, const QString& name) {
  for (std::size_t i = 0; i < internals_.size(); ++i)
    if (internals_[i].internal.name == name && joint >= 0) {
      showSignal(static_cast<std::size_t>(row), static_cast<std::size_t>(joint), ChartSignal::Internal, static_cast<int>(i));
      return true;
    }
  return false;
}

ChartSignal ChartArea::signal(ChartQuantity row, int joint) const {
  const std::size_t index = static_cast<std::size_t>(row) * joints_.size() + static_cast<std::size_t>(joint);
  return index < signals_.size() ? signals_[index] : ChartSignal::Position;
}

QString ChartArea::internal(ChartQuantity row, int joint) const {
  const std::size_t index = static_cast<std::size_t>(row) * joints_.size() + static_cast<std::size_t>(joint);
  if (index >= signals_.size() || signals_[index] != ChartSignal::Internal || shownInternal_[index] < 0) return {};
  return internals_[static_cast<std::size_t>(shownInternal_[index])].internal.name;
}

widgets::PhasePlotChart* ChartArea::phasePlot(ChartQuantity row, int joint) const {
  const std::size_t index = static_cast<std::size_t>(row) * joints_.size() + static_cast<std::size_t>(joint);
  return joint >= 0 && index < phasePlots_.size() ? phasePlots_[index] : nullptr;
}

QWidget* ChartArea::shownView(ChartQuantity row, int joint) const {
  if (signal(row, joint) == ChartSignal::Phase)
    if (widgets::PhasePlotChart* phase = phasePlot(row, joint)) return phase;
  return chart(row, joint);
}

QString ChartArea::stem(ChartQuantity row, int joint) const {
  const ChartSignal shown = signal(row, joint);
  if (shown == ChartSignal::Internal)
    return QStringLiteral("internal_%1_q%2").arg(widgets::fileStem(internal(row, joint)).replace('-', '_')).arg(joint + 1);
  return QStringLiteral("%1_q%2").arg(QString::fromLatin1(signalName(shown))).arg(joint + 1);
}

void ChartArea::setFollowing(bool following) {
  if (following_ && !following && !charts_.empty() && !charts_[0].empty()) {
    // Leaving follow mode keeps the range on screen until the user zooms or pans.
    userT0_ = charts_[0][0]->timeAxis()->min();
    userT1_ = charts_[0][0]->timeAxis()->max();
  }
  following_ = following;
  for (auto& row : charts_)
    for (widgets::TimeSeriesChart* chart : row) {
      const QSignalBlocker block(chart);
      chart->setFollowing(following);
    }
}

widgets::TimeSeriesChart* ChartArea::chart(ChartQuantity quantity, int joint) const {
  const auto q = static_cast<std::size_t>(quantity);
  if (q >= charts_.size() || joint < 0 || joint >= static_cast<int>(charts_[q].size())) return nullptr;
  return charts_[q][static_cast<std::size_t>(joint)];
}

int ChartArea::drawFrom(const std::vector<widgets::SeriesHistory>& histories, bool streaming, FrameDetail* detail) {
  double latest = 0;
  for (const widgets::SeriesHistory& history : histories)
    if (!history.empty()) latest = std::max(latest, history.lastTime());
  double t0 = userT0_, t1 = userT1_;
  if (following_ && !charts_.empty() && !charts_[0].empty()) charts_[0][0]->visibleTimeRange(latest, t0, t1);
  std::size_t chartCount = 0;
  for (const auto& row : charts_) chartCount += row.size();
  chartStates_.resize(chartCount);
  torqueChartShownTime_.resize(histories.size(), -1.0);
  // While streaming, at most this many charts change an axis or re-settle (a full rebuild of their curves) in one
  // frame; the others keep their previous range a few frames longer. Otherwise the follow window's step, which all
  // charts take at the same moment, would put six rebuilds into one frame.
  int rebuildsLeft = streaming ? kChartRebuildsPerFrame : std::numeric_limits<int>::max();
  int rebuilds = 0;
  // The chart whose value axis was just fitted: it settles again at once on the new axis (once).
  std::size_t refitted = std::numeric_limits<std::size_t>::max();

  std::size_t index = 0;
  for (std::size_t q = 0; q < charts_.size(); ++q)
    for (std::size_t j = 0; j < charts_[q].size(); ++j, ++index) {
      // A chart whose value axis was just fitted goes through once more (refitted), to settle on the new axis.
      for (bool again = true; again;) {
        again = false;
        widgets::TimeSeriesChart* chart = charts_[q][j];
        ChartState& state = chartStates_[index];
        const ChartSignal shown = signals_[index];
        if (shown == ChartSignal::Phase) {
          // An XY chart of the shown time range: redrawn whole, so while streaming only at kPhaseRedrawMs and within
          // the frame's rebuild budget; paused or stopped, whenever the charts are drawn.
          if (cells_[q][j]->isHidden() || !phasePlots_[index]) break;
          const qint64 now = phaseClock().elapsed();
          const bool due = !streaming || phaseDrawnUntil_[index] < 0 ||
                           (latest != phaseDrawnUntil_[index] && now - phaseDrawnAt_[index] >= kPhaseRedrawMs && rebuildsLeft > 0);
          if (due) {
            if (streaming && phaseDrawnUntil_[index] >= 0) --rebuildsLeft;
            ++rebuilds;
            drawPhase(index, j, histories, t0, t1);
            phaseDrawnUntil_[index] = latest;
            phaseDrawnAt_[index] = now;
            if (detail) detail->settledCharts += QString::number(index) + 'p';
          }
          break;
        }
        if (chart->isHidden()) break;  // a hidden joint's column costs nothing; it settles afresh when shown
        const int k = shown == ChartSignal::Position ? kPosition : shown == ChartSignal::Velocity ? kVelocity
                      : shown == ChartSignal::Error  ? kError    : shown == ChartSignal::ErrorRate ? kErrorRate : kTorque;
        const auto channel = [&](int kind) { return kChannelsPerJoint * static_cast<int>(j) + kind; };
        // The curves in legend order: one per controller, then (q, q̇) the desired trajectory. An internal is each
        // run's own channel; a run whose controller lacks it has no curve.
        std::vector<widgets::SampleView> curves;
        const InternalSignal* internal =
            shown == ChartSignal::Internal && shownInternal_[index] >= 0 ? &internals_[static_cast<std::size_t>(shownInternal_[index])] : nullptr;
        for (std::size_t r = 0; r < histories.size(); ++r) {
          const int internalChannel = internal && r < internal->channel.size() ? internal->channel[r] : -1;
          if (shown != ChartSignal::Internal) curves.push_back(histories[r].view(channel(k)));
          else if (internalChannel >= 0 && internalChannel < histories[r].channels()) curves.push_back(histories[r].view(internalChannel));
          else curves.push_back(widgets::SampleView{});
        }
        if (!histories.empty() && (shown == ChartSignal::Position || shown == ChartSignal::Velocity))
          curves.push_back(histories[0].view(channel(shown == ChartSignal::Position ? kDesiredPosition : kDesiredVelocity)));
        curves.resize(std::min<std::size_t>(curves.size(), static_cast<std::size_t>(chart->seriesCount())));

        const bool rangeDiffers = chart->timeAxis()->min() != t0 || chart->timeAxis()->max() != t1;
        const int columns = chart->plotColumns();
        // A new value axis only changes the flat tolerance of the decimation; worth a re-settle when it is off by 2×.
        const double toleranceRatio = 0.5 * chart->valuePerPixel() / std::max(1e-300, state.flatTolerance);
        const bool stale = state.t0 != chart->timeAxis()->min() || state.t1 != chart->timeAxis()->max() ||
                           state.columns != columns || !(toleranceRatio > 0.5 && toleranceRatio < 2.0);
        const double columnWidth = (chart->timeAxis()->max() - chart->timeAxis()->min()) / columns;
        const bool liveGrown = std::floor((latest - state.t0) / columnWidth) - state.splitColumn > columns / 8 + 2;
        // Settle (re-decimate the settled part, and take the new time range) when the axes moved or the live data
        // have grown past an eighth of the plot (a zoomed, non-following view of a running run); while streaming
        // only within the frame's budget, otherwise always (one consistent full picture).
        bool settle = !streaming || !state.valid || index == refitted;
        if (!settle && (rangeDiffers || stale || liveGrown) && rebuildsLeft > 0) {
          settle = true;
          --rebuildsLeft;
        }
        if (settle) ++rebuilds;
        if (settle && detail)
          detail->settledCharts += QString::number(index) +
                                        (!state.valid ? 'i' : index == refitted ? 'v' : rangeDiffers ? 'r' : stale ? 's' : liveGrown ? 'g' : '-');
        const double c0 = settle ? t0 : chart->timeAxis()->min();
        const double c1 = settle ? t1 : chart->timeAxis()->max();
        if (settle) {
          if (rangeDiffers) {
            chart->clearPoints();  // so the range change does not re-map points about to be replaced
            chart->setTimeRange(c0, c1);
          }
          const double settledWidth = (c1 - c0) / columns;
          state.valid = true;
          state.t0 = chart->timeAxis()->min();
          state.t1 = chart->timeAxis()->max();
          state.columns = columns;
          state.flatTolerance = 0.5 * chart->valuePerPixel();
          state.splitColumn = std::clamp(static_cast<int>(std::floor((latest - c0) / settledWidth)), 0, columns);
          state.splitTime = c0 + state.splitColumn * settledWidth;
          state.settledValues.clear();
          for (std::size_t s = 0; s < curves.size(); ++s) {
            const QList<QPointF> points =
                state.splitColumn > 0 ? widgets::decimateMinMax(curves[s], c0, state.splitTime, state.splitColumn, state.flatTolerance)
                                      : QList<QPointF>();
            // The values the value axis fits (robustly: a brief spike is left off), of the curves shown.
            if (chart->curveVisible(static_cast<int>(s)))
              for (const QPointF& p : points)
                if (p.x() >= c0 && p.x() <= c1) state.settledValues.push_back(p.y());
            chart->setSettledPoints(static_cast<int>(s), points);
          }
          state.liveUntil = -1;
        }
        // The live part: from the split to the right edge, replaced only when new samples arrived.
        if (settle || latest != state.liveUntil) {
          std::vector<double> values = state.settledValues;
          const double liveStart = state.splitTime, liveEnd = state.t1;
          const int liveColumnCount = state.columns - state.splitColumn;
          for (std::size_t s = 0; s < curves.size(); ++s) {
            const QList<QPointF> points =
                liveColumnCount > 0 ? widgets::decimateMinMax(curves[s], liveStart, liveEnd, liveColumnCount, state.flatTolerance)
                                    : QList<QPointF>();
            if (chart->curveVisible(static_cast<int>(s)))
              for (const QPointF& p : points)
                if (p.x() >= state.t0 && p.x() <= state.t1) values.push_back(p.y());
            chart->setLivePoints(static_cast<int>(s), points);
          }
          double low = std::numeric_limits<double>::infinity(), high = -low;
          chart->robustRange(std::move(values), low, high);
          state.liveUntil = latest;
          // A value axis change re-maps every curve of the chart: within the frame's budget too (the curve is
          // clipped at the plot's edge for the frame or two it may wait). The curves are emptied first and settled
          // again at once for the new scale (its decimation tolerance changes with it): one rebuild, where the
          // re-map followed by the re-settle it made due later were two (a fit frame went over 16 ms 9 % of the
          // time, docs/gui-engineering.md).
          if (following_ && index != refitted && chart->valueAxisNeedsFit(low, high) && rebuildsLeft > 0) {
            if (streaming) --rebuildsLeft;
            chart->clearPoints();
            chart->fitValueAxis(low, high);
            if (detail) detail->valueAxisFits += QString::number(index);
            refitted = index;
            again = true;  // this chart once more, settling on the new axis
            continue;
          }
        }
        if (shown == ChartSignal::Torque)
          for (std::size_t c = 0; c < histories.size(); ++c)
            if (!histories[c].empty()) torqueChartShownTime_[c] = histories[c].lastTime();
      }
    }
  return rebuilds;
}

void ChartArea::drawPhase(std::size_t index, std::size_t joint, const std::vector<widgets::SeriesHistory>& histories,
                          double t0, double t1) {
  widgets::PhasePlotChart* plot = phasePlots_[index];
  const int e = kChannelsPerJoint * static_cast<int>(joint) + kError;
  const int rate = kChannelsPerJoint * static_cast<int>(joint) + kErrorRate;
  for (std::size_t r = 0; r < histories.size() && static_cast<int>(r) < plot->curveCount(); ++r) {
    QList<QPointF> points;
    const widgets::SeriesHistory& history = histories[r];
    if (!history.empty()) {
      const widgets::SampleView error = history.view(e), errorRate = history.view(rate);
      const double* begin = error.time;
      const std::size_t first = static_cast<std::size_t>(std::lower_bound(begin, begin + error.size, t0) - begin);
      const std::size_t last = static_cast<std::size_t>(std::upper_bound(begin, begin + error.size, t1) - begin);
      if (last > first) {
        // Evenly thinned to kMaxPoints, the last sample kept. A bin of a compacted history (a long run) stands for
        // several samples: its midpoints of e and of ė, a point within the bin's spread of each.
        const std::size_t count = last - first;
        const std::size_t stride = (count + widgets::PhasePlotChart::kMaxPoints - 1) / widgets::PhasePlotChart::kMaxPoints;
        const auto at = [&](std::size_t i) {
          return QPointF(0.5 * (error.minimum[i] + error.maximum[i]), 0.5 * (errorRate.minimum[i] + errorRate.maximum[i]));
        };
        points.reserve(static_cast<qsizetype>(count / stride + 2));
        for (std::size_t i = first; i < last; i += stride) points.append(at(i));
        if ((count - 1) % stride != 0) points.append(at(last - 1));
      }
    }
    plot->setPoints(static_cast<int>(r), points);
  }
  plot->fitAxes();
}

}  // namespace armlab::gui
