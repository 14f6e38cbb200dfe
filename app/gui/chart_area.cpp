#include "chart_area.hpp"

#include <QChart>
#include <QColor>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QScrollArea>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "armlab/widgets/decimation.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "main_window.hpp"
#include "simulation_runner.hpp"

namespace armlab::gui {

const char* quantityName(int quantity) {
  static const char* names[] = {"position", "error", "torque"};
  return names[quantity];
}

QColor controllerColour(int index) {
  static const std::vector<QColor> palette{QColor("#1f77b4"), QColor("#d62728"), QColor("#2ca02c"),
                                           QColor("#ff7f0e"), QColor("#9467bd"), QColor("#8c564b"),
                                           QColor("#e377c2"), QColor("#17becf")};
  return palette[static_cast<std::size_t>(index) % palette.size()];
}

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

void ChartArea::rebuild(const QStringList& names, const std::vector<Joint>& joints) {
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
  const int dof = static_cast<int>(joints.size());
  for (int q = 0; q < 3; ++q)
    for (int j = 0; j < dof; ++j) {
      const Joint& joint = joints[static_cast<std::size_t>(j)];
      const QString unit = joint.prismatic ? QStringLiteral("m") : QStringLiteral("rad");
      const bool named = !joint.name.isEmpty() && joint.name != QStringLiteral("q%1").arg(j + 1);  // the PUMA's are q1…q6
      const QString which = named ? QStringLiteral("%1 (%2)").arg(j + 1).arg(joint.name) : QString::number(j + 1);
      QString title, axis;
      if (q == 0) title = tr("Joint %1 position: desired (dashed) and actual").arg(which), axis = tr("q%1 [%2]").arg(j + 1).arg(unit);
      if (q == 1) title = tr("Joint %1 tracking error e = q_d − q").arg(which), axis = tr("e%1 [%2]").arg(j + 1).arg(unit);
      if (q == 2)
        title = joint.prismatic ? tr("Joint %1 force").arg(which) : tr("Joint %1 torque").arg(which),
        axis = tr("τ%1 [%2]").arg(j + 1).arg(joint.prismatic ? QStringLiteral("N") : QStringLiteral("N·m"));
      auto* chart = new widgets::TimeSeriesChart(title, axis);
      // Columns share the width equally whatever their titles' lengths (the size hint would widen the first).
      chart->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Expanding);
      chart->setObjectName(QStringLiteral("chart:%1:%2").arg(quantityName(q)).arg(j + 1));
      std::vector<widgets::SeriesStyle> styles;
      for (int c = 0; c < names.size(); ++c) styles.push_back({names[c], controllerColour(c), false, true});
      // The desired trajectory last, so its dashed line is drawn over runs that track it closely.
      if (q == 0) styles.push_back({tr("desired"), QColor(20, 20, 20), true, true});
      chart->setSeries(styles);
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
      charts_[static_cast<std::size_t>(q)].push_back(chart);
      chart->setParent(grid_->parentWidget());  // hidden until relayout() places it
      chart->hide();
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
    if (jointButtons_[j]->isChecked() == visible && charts_[0][j]->isHidden() != visible) continue;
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
  if (charts_.empty() || charts_[0].size() != jointButtons_.size()) return;
  // The shown joints' charts in consecutive columns of equal stretch; the grid is laid out afresh (hiding columns
  // in place left a shown one at its minimum width after a resize, and the grid wider than the view).
  for (auto& row : charts_)
    for (widgets::TimeSeriesChart* chart : row) grid_->removeWidget(chart);
  for (int c = 0; c < grid_->columnCount(); ++c) grid_->setColumnStretch(c, 0);
  const std::size_t dof = jointButtons_.size();
  int column = 0;
  for (std::size_t j = 0; j < dof; ++j) {
    const bool visible = jointButtons_[j]->isChecked();
    for (std::size_t q = 0; q < charts_.size(); ++q) {
      widgets::TimeSeriesChart* chart = charts_[q][j];
      // Drawn afresh when shown again: its settled part was not kept up while hidden.
      if (visible && chart->isHidden() && q * dof + j < chartStates_.size()) chartStates_[q * dof + j].valid = false;
      chart->setVisible(visible);
      if (visible) grid_->addWidget(chart, static_cast<int>(q), column);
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
        if (chart->isHidden()) break;  // a hidden joint's column costs nothing; it settles afresh when shown
        const int k = q == 0 ? kPosition : q == 1 ? kError : kTorque;
        const auto channel = [&](int kind) { return kChannelsPerJoint * static_cast<int>(j) + kind; };
        // The curves in legend order: one per controller, then (positions) the desired trajectory.
        std::vector<widgets::SampleView> curves;
        for (const widgets::SeriesHistory& history : histories) curves.push_back(history.view(channel(k)));
        if (q == 0 && !histories.empty()) curves.push_back(histories[0].view(channel(kDesiredPosition)));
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
          state.settledLow = std::numeric_limits<double>::infinity();
          state.settledHigh = -state.settledLow;
          for (std::size_t s = 0; s < curves.size(); ++s) {
            const QList<QPointF> points =
                state.splitColumn > 0 ? widgets::decimateMinMax(curves[s], c0, state.splitTime, state.splitColumn, state.flatTolerance)
                                      : QList<QPointF>();
            for (const QPointF& p : points)
              if (p.x() >= c0 && p.x() <= c1) state.settledLow = std::min(state.settledLow, p.y()), state.settledHigh = std::max(state.settledHigh, p.y());
            chart->setSettledPoints(static_cast<int>(s), points);
          }
          state.liveUntil = -1;
        }
        // The live part: from the split to the right edge, replaced only when new samples arrived.
        if (settle || latest != state.liveUntil) {
          double low = state.settledLow, high = state.settledHigh;
          const double liveStart = state.splitTime, liveEnd = state.t1;
          const int liveColumnCount = state.columns - state.splitColumn;
          for (std::size_t s = 0; s < curves.size(); ++s) {
            const QList<QPointF> points =
                liveColumnCount > 0 ? widgets::decimateMinMax(curves[s], liveStart, liveEnd, liveColumnCount, state.flatTolerance)
                                    : QList<QPointF>();
            for (const QPointF& p : points)
              if (p.x() >= state.t0 && p.x() <= state.t1) low = std::min(low, p.y()), high = std::max(high, p.y());
            chart->setLivePoints(static_cast<int>(s), points);
          }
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
        if (q == static_cast<std::size_t>(ChartQuantity::Torque))
          for (std::size_t c = 0; c < histories.size(); ++c)
            if (!histories[c].empty()) torqueChartShownTime_[c] = histories[c].lastTime();
      }
    }
  return rebuilds;
}

}  // namespace armlab::gui
