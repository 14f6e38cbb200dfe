#include "armlab/widgets/time_series_chart.hpp"

#include <QChart>
#include <QLegendMarker>
#include <QMouseEvent>
#include <QPen>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <limits>

namespace armlab::widgets {

TimeSeriesChart::TimeSeriesChart(const QString& title, const QString& valueAxisTitle, QWidget* parent)
    : QChartView(parent), timeAxis_(new QValueAxis), valueAxis_(new QValueAxis) {
  auto* chart = new QChart;
  chart->setTitle(title);
  chart->setMargins(QMargins(4, 2, 4, 2));
  chart->legend()->setAlignment(Qt::AlignBottom);
  chart->legend()->setFont(QFont(font().family(), 8));
  QFont titleFont = chart->titleFont();
  titleFont.setPointSize(9);
  titleFont.setBold(true);
  chart->setTitleFont(titleFont);
  timeAxis_->setTitleText("t [s]");
  valueAxis_->setTitleText(valueAxisTitle);
  for (QValueAxis* axis : {timeAxis_, valueAxis_}) {
    QFont axisFont = axis->labelsFont();
    axisFont.setPointSize(8);
    axis->setLabelsFont(axisFont);
    axis->setTitleFont(axisFont);
  }
  timeAxis_->setRange(0, followWindow_);
  chart->addAxis(timeAxis_, Qt::AlignBottom);
  chart->addAxis(valueAxis_, Qt::AlignLeft);
  setChart(chart);
  // Live drawing without antialiasing: it costs several times the paint time at ~2 points per pixel column
  // (docs/gui.md); exports switch it on (chart_export.cpp).
  setRenderHint(QPainter::Antialiasing, false);
  setRubberBand(QChartView::RectangleRubberBand);
  setMinimumSize(220, 150);
}

void TimeSeriesChart::setSeries(const std::vector<SeriesStyle>& styles) {
  for (QLineSeries* s : series_) {
    chart()->removeSeries(s);
    delete s;
  }
  series_.clear();
  for (const SeriesStyle& style : styles) {
    auto* s = new QLineSeries;
    s->setName(style.name);
    QPen pen(style.colour);
    pen.setWidthF(style.dashed ? 1.4 : 1.6);
    if (style.dashed) pen.setStyle(Qt::DashLine);
    s->setPen(pen);
    chart()->addSeries(s);
    s->attachAxis(timeAxis_);
    s->attachAxis(valueAxis_);
    series_.push_back(s);
    if (!style.inLegend)
      for (QLegendMarker* marker : chart()->legend()->markers(s)) marker->setVisible(false);
  }
}

void TimeSeriesChart::setPoints(int index, const QList<QPointF>& points) {
  series_[static_cast<std::size_t>(index)]->replace(points);
}

void TimeSeriesChart::setFollowing(bool following) {
  if (following_ == following) return;
  following_ = following;
  emit followingChanged(following_);
}

void TimeSeriesChart::visibleTimeRange(double latestTime, double& t0, double& t1) const {
  if (following_) {
    t1 = std::max(latestTime, followWindow_);
    t0 = t1 - followWindow_;
  } else {
    t0 = timeAxis_->min();
    t1 = timeAxis_->max();
  }
}

void TimeSeriesChart::setTimeRange(double t0, double t1) {
  if (t1 > t0) timeAxis_->setRange(t0, t1);
}

void TimeSeriesChart::fitValueAxis() {
  double low = std::numeric_limits<double>::infinity(), high = -low;
  const double t0 = timeAxis_->min(), t1 = timeAxis_->max();
  for (QLineSeries* s : series_) {
    if (!s->isVisible()) continue;
    for (const QPointF& p : s->points()) {
      if (p.x() < t0 || p.x() > t1 || !std::isfinite(p.y())) continue;
      low = std::min(low, p.y());
      high = std::max(high, p.y());
    }
  }
  fitValueAxis(low, high);
}

void TimeSeriesChart::fitValueAxis(double low, double high) {
  if (!(high >= low) || !std::isfinite(low) || !std::isfinite(high)) return;
  const double currentLow = valueAxis_->min(), currentHigh = valueAxis_->max();
  const bool inside = low >= currentLow && high <= currentHigh;
  const bool fillsEnough = (high - low) >= 0.5 * (currentHigh - currentLow);
  if (inside && fillsEnough) return;
  double span = high - low;
  if (span < 1e-9) span = std::max(1e-6, std::abs(high) * 0.1);
  valueAxis_->setRange(low - 0.08 * span, high + 0.08 * span);
  valueAxis_->applyNiceNumbers();
}

int TimeSeriesChart::plotColumns() const {
  return std::max(16, static_cast<int>(chart()->plotArea().width()));
}

double TimeSeriesChart::valuePerPixel() const {
  const double height = std::max(1.0, chart()->plotArea().height());
  return (valueAxis_->max() - valueAxis_->min()) / height;
}

void TimeSeriesChart::leaveFollowing() {
  setFollowing(false);
  emit userTimeRangeChanged(timeAxis_->min(), timeAxis_->max());
}

void TimeSeriesChart::wheelEvent(QWheelEvent* event) {
  const QRectF plot = chart()->plotArea();
  const double fraction = std::clamp((event->position().x() - plot.left()) / std::max(1.0, plot.width()), 0.0, 1.0);
  const double t0 = timeAxis_->min(), t1 = timeAxis_->max();
  const double pivot = t0 + fraction * (t1 - t0);
  const double factor = event->angleDelta().y() > 0 ? 0.8 : 1.25;
  timeAxis_->setRange(pivot - (pivot - t0) * factor, pivot + (t1 - pivot) * factor);
  leaveFollowing();
  event->accept();
}

void TimeSeriesChart::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::RightButton || event->button() == Qt::MiddleButton) {
    panning_ = true;
    lastPanPosition_ = event->pos();
    event->accept();
    return;
  }
  pressPosition_ = event->pos();
  QChartView::mousePressEvent(event);
}

void TimeSeriesChart::mouseMoveEvent(QMouseEvent* event) {
  if (panning_) {
    const QPoint delta = event->pos() - lastPanPosition_;
    lastPanPosition_ = event->pos();
    chart()->scroll(-delta.x(), delta.y());
    leaveFollowing();
    event->accept();
    return;
  }
  QChartView::mouseMoveEvent(event);
}

void TimeSeriesChart::mouseReleaseEvent(QMouseEvent* event) {
  if (panning_ && (event->button() == Qt::RightButton || event->button() == Qt::MiddleButton)) {
    panning_ = false;
    event->accept();
    return;
  }
  // A click without a drag is not a zoom: it must not stop following the run.
  const bool zoomed = event->button() == Qt::LeftButton && rubberBand() != QChartView::NoRubberBand &&
                      (event->pos() - pressPosition_).manhattanLength() > 6;
  QChartView::mouseReleaseEvent(event);
  if (zoomed) leaveFollowing();
}

void TimeSeriesChart::mouseDoubleClickEvent(QMouseEvent* event) {
  setFollowing(true);
  event->accept();
}

}  // namespace armlab::widgets
