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
    // The view is built with its chart: QChartView(parent) makes a default QChart of its own, and setChart()
    // releases that one without deleting it (Qt's documentation), which leaked a whole chart per view (issue 18).
    : QChartView(new QChart, parent), timeAxis_(new QValueAxis), valueAxis_(new QValueAxis) {
  QChart* chart = this->chart();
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
  // Live drawing without antialiasing: it costs several times the paint time at ~2 points per pixel column
  // (docs/gui.md); exports switch it on with the print look (chart_export.cpp).
  setRenderHint(QPainter::Antialiasing, false);
  setRubberBand(QChartView::RectangleRubberBand);
  setMinimumSize(220, 150);
}

void TimeSeriesChart::setSeries(const std::vector<SeriesStyle>& styles) {
  for (std::vector<QLineSeries*>* parts : {&settled_, &live_}) {
    for (QLineSeries* s : *parts) {
      chart()->removeSeries(s);
      delete s;
    }
    parts->clear();
  }
  styles_ = styles;
  for (const SeriesStyle& style : styles) {
    // Settled then live, curve by curve, so a later curve (the dashed desired line) is drawn over both parts of
    // the earlier ones.
    for (std::vector<QLineSeries*>* parts : {&settled_, &live_}) {
      auto* s = new QLineSeries;
      s->setName(style.name);
      s->setPen(linePen(style, printLook_));
      chart()->addSeries(s);
      s->attachAxis(timeAxis_);
      s->attachAxis(valueAxis_);
      parts->push_back(s);
      if (!style.inLegend || parts == &live_)
        for (QLegendMarker* marker : chart()->legend()->markers(s)) marker->setVisible(false);
    }
  }
}

QPen TimeSeriesChart::linePen(const SeriesStyle& style, bool printLook) {
  QPen pen(style.colour);
  // Live: a cosmetic 1 px pen. The raster engine draws it with its fast line stroker; the 1.6 px pen took 2.4×
  // the paint time of a chart (armlab_chart_bench). Files get the thicker, antialiased lines.
  pen.setWidthF(printLook ? (style.dashed ? 1.4 : 1.6) : 0.0);
  if (style.dashed) pen.setStyle(Qt::DashLine);
  return pen;
}

void TimeSeriesChart::setPrintLook(bool on) {
  if (printLook_ == on) return;
  printLook_ = on;
  setRenderHint(QPainter::Antialiasing, on);
  for (std::size_t i = 0; i < settled_.size() && i < styles_.size(); ++i) {
    settled_[i]->setPen(linePen(styles_[i], on));
    live_[i]->setPen(linePen(styles_[i], on));
  }
}

void TimeSeriesChart::setPoints(int index, const QList<QPointF>& points) {
  setSettledPoints(index, points);
  setLivePoints(index, {});
}

void TimeSeriesChart::setSettledPoints(int index, const QList<QPointF>& points) {
  settled_[static_cast<std::size_t>(index)]->replace(points);
}

void TimeSeriesChart::setLivePoints(int index, const QList<QPointF>& points) {
  QLineSeries* live = live_[static_cast<std::size_t>(index)];
  if (points.isEmpty() && live->count() == 0) return;
  live->replace(points);
}

void TimeSeriesChart::clearPoints() {
  for (std::vector<QLineSeries*>* parts : {&settled_, &live_})
    for (QLineSeries* s : *parts)
      if (s->count() > 0) s->clear();
}

void TimeSeriesChart::setFollowing(bool following) {
  if (following_ == following) return;
  following_ = following;
  emit followingChanged(following_);
}

void TimeSeriesChart::visibleTimeRange(double latestTime, double& t0, double& t1) const {
  if (following_) {
    // The right edge advances in steps of a tenth of the window, not every frame: a new axis range re-lays out the
    // tick labels and re-maps every series, which took half of a chart's update time (armlab_chart_bench).
    const double step = 0.1 * followWindow_;
    t1 = std::max(followWindow_, std::ceil(latestTime / step - 1e-9) * step);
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
  std::vector<QLineSeries*> all = settled_;
  all.insert(all.end(), live_.begin(), live_.end());
  for (QLineSeries* s : all) {
    if (!s->isVisible()) continue;
    for (const QPointF& p : s->points()) {
      if (p.x() < t0 || p.x() > t1 || !std::isfinite(p.y())) continue;
      low = std::min(low, p.y());
      high = std::max(high, p.y());
    }
  }
  fitValueAxis(low, high);
}

namespace {
// Qt's own nice-number rule (QValueAxis::applyNiceNumbers, AbstractDomain::looseNiceNumbers), computed here
// without touching the axis: applyNiceNumbers sets the range twice (raw, then nice), and every range change
// re-maps all the chart's curves.
double niceNumber(double x, bool ceiling) {
  const double z = std::pow(10.0, std::floor(std::log10(x)));
  double q = x / z;
  if (ceiling) q = q <= 1.0 ? 1.0 : q <= 2.0 ? 2.0 : q <= 5.0 ? 5.0 : 10.0;
  else q = q < 1.5 ? 1.0 : q < 3.0 ? 2.0 : q < 7.0 ? 5.0 : 10.0;
  return q * z;
}
void looseNiceNumbers(double& min, double& max, int& ticks) {
  const double range = niceNumber(max - min, true);
  const double step = niceNumber(range / (ticks - 1), false);
  min = std::floor(min / step);
  max = std::ceil(max / step);
  ticks = static_cast<int>(max - min) + 1;
  min *= step;
  max *= step;
}
// Qt Charts places fixed ticks at min + i·(max − min)/(ticks − 1) (ChartAxisElement::createValueLabels). With a
// decimal step the tick meant to be 0 can come out at −3e−17 and is labelled "-0.00" (seen on the error charts).
// Raising min by an ulp or a few, invisible on screen, puts that tick at +0 or a tiny positive value instead.
void avoidNegativeZeroTick(double& min, double max, int ticks) {
  if (!(min < 0.0 && max > 0.0 && ticks > 1)) return;
  const double step = (max - min) / (ticks - 1);
  const int zeroTick = static_cast<int>(std::lround(-min / step));
  if (zeroTick <= 0 || zeroTick >= ticks - 1) return;
  for (int attempt = 0; attempt < 64; ++attempt) {
    const double value = min + (zeroTick * (max - min) / (ticks - 1));  // Qt's expression, operation for operation
    if (value >= 0.0) return;
    min = std::nextafter(min, 0.0);
  }
}
}  // namespace

bool TimeSeriesChart::fittedValueRange(double low, double high, double& min, double& max, int& ticks) const {
  if (!(high >= low) || !std::isfinite(low) || !std::isfinite(high)) return false;
  const double currentLow = valueAxis_->min(), currentHigh = valueAxis_->max();
  const bool inside = low >= currentLow && high <= currentHigh;
  const bool fillsEnough = (high - low) >= 0.5 * (currentHigh - currentLow);
  if (inside && fillsEnough) return false;
  double span = high - low;
  if (span < 1e-9) span = std::max(1e-6, std::abs(high) * 0.1);
  // Growing data (a disturbance building up) gets more headroom, so the axis does not grow again every frame.
  const double margin = inside ? 0.08 : 0.2;
  min = low - margin * span;
  max = high + margin * span;
  ticks = kValueTicks;
  looseNiceNumbers(min, max, ticks);
  avoidNegativeZeroTick(min, max, ticks);
  return min != currentLow || max != currentHigh || ticks != valueAxis_->tickCount();
}

bool TimeSeriesChart::valueAxisNeedsFit(double low, double high) const {
  double min = 0, max = 0;
  int ticks = 0;
  return fittedValueRange(low, high, min, max, ticks);
}

void TimeSeriesChart::fitValueAxis(double low, double high) {
  double min = 0, max = 0;
  int ticks = 0;
  if (!fittedValueRange(low, high, min, max, ticks)) return;
  valueAxis_->setTickCount(ticks);
  valueAxis_->setRange(min, max);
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
