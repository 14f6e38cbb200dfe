#include "armlab/widgets/time_series_chart.hpp"

#include <QChart>
#include <QGraphicsLayout>
#include <QFontMetricsF>
#include <QGraphicsLineItem>
#include <QGraphicsRectItem>
#include <QGraphicsSimpleTextItem>
#include <QKeyEvent>
#include <QLegendMarker>
#include <QLogValueAxis>
#include <QMenu>
#include <QMouseEvent>
#include <QPen>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <limits>

namespace armlab::widgets {

void applyChartLook(QChart* chart, const QString& fontFamily, QValueAxis* horizontal, QValueAxis* vertical) {
  chart->setMargins(QMargins(4, 2, 4, 2));
  chart->legend()->setAlignment(Qt::AlignBottom);
  chart->legend()->setFont(QFont(fontFamily, 8));
  // The legend's frame margins made a 15 px line of entries 39 px high, taken from the plot of a short chart.
  chart->legend()->setContentsMargins(0, 0, 0, 0);
  if (QGraphicsLayout* entries = chart->legend()->layout()) entries->setContentsMargins(0, 0, 0, 0);
  QFont titleFont = chart->titleFont();
  titleFont.setPointSize(9);
  titleFont.setBold(true);
  chart->setTitleFont(titleFont);
  for (QValueAxis* axis : {horizontal, vertical}) {
    QFont axisFont = axis->labelsFont();
    axisFont.setPointSize(8);
    axis->setLabelsFont(axisFont);
    axis->setTitleFont(axisFont);
    // Qt Charts elides a tick label to "…" when it exceeds the axis' length over the tick count, or when the layout
    // squeezes an axis to its 40 % share of a short chart (seen at 1280×720 on every chart). The ticks are spaced
    // so that their labels never overlap (TimeSeriesChart::readableTickStep) instead.
    axis->setTruncateLabels(false);
  }
  chart->addAxis(horizontal, Qt::AlignBottom);
  chart->addAxis(vertical, Qt::AlignLeft);
}

TimeSeriesChart::TimeSeriesChart(const QString& title, const QString& valueAxisTitle, QWidget* parent)
    // The view is built with its chart: QChartView(parent) makes a default QChart of its own, and setChart()
    // releases that one without deleting it (Qt's documentation), which leaked a whole chart per view (issue 18).
    : QChartView(new QChart, parent), timeAxis_(new QValueAxis), valueAxis_(new QValueAxis) {
  QChart* chart = this->chart();
  chart->setTitle(title);
  timeAxis_->setTitleText("t [s]");
  valueAxis_->setTitleText(valueAxisTitle);
  timeAxis_->setRange(0, followWindow_);
  applyChartLook(chart, font().family(), timeAxis_, valueAxis_);
  // Live drawing without antialiasing: it costs several times the paint time at ~2 points per pixel column
  // (docs/gui.md); exports switch it on with the print look (chart_export.cpp).
  setRenderHint(QPainter::Antialiasing, false);
  setRubberBand(QChartView::RectangleRubberBand);
  setMinimumSize(220, 150);
  // A right click shows the chart's menu on release (the right drag pans; Qt's context menu comes on the press).
  setContextMenuPolicy(Qt::PreventContextMenu);
  setMouseTracking(true);  // the hover readout
  setFocusPolicy(Qt::ClickFocus);  // Y and Escape
  // 1-2-5 ticks whatever the range (a rubber-band zoom gave ticks like 0.08, 0.66, 1.24).
  applyNiceTicks(timeAxis_, kTimeTicks);
  applyNiceTicks(valueAxis_, kValueTicks);
  connect(timeAxis_, &QValueAxis::rangeChanged, this, [this] { applyNiceTicks(timeAxis_, kTimeTicks); });
  connect(valueAxis_, &QValueAxis::rangeChanged, this, [this] { applyNiceTicks(valueAxis_, kValueTicks); });
  QPen hoverPen(QColor(90, 90, 90, 160));
  hoverPen.setCosmetic(true);
  hoverPen.setStyle(Qt::DotLine);
  hoverLine_ = new QGraphicsLineItem(chart);
  hoverLine_->setPen(hoverPen);
  hoverLine_->setZValue(20);
  hoverLine_->hide();
  QPen cursorPen(QColor(200, 0, 120));
  cursorPen.setCosmetic(true);
  cursorLine_ = new QGraphicsLineItem(chart);
  cursorLine_->setPen(cursorPen);
  cursorLine_->setZValue(20);
  cursorLine_->hide();
  readoutBox_ = new QGraphicsRectItem(chart);
  readoutBox_->setBrush(QColor(255, 255, 255, 225));
  readoutBox_->setPen(QPen(QColor(160, 160, 160)));
  readoutBox_->setZValue(21);
  readoutBox_->hide();
  readout_ = new QGraphicsSimpleTextItem(readoutBox_);
  readout_->setFont(QFont(font().family(), 8));
  spikeNote_ = new QGraphicsSimpleTextItem(chart);
  spikeNote_->setFont(QFont(font().family(), 7));
  spikeNote_->setBrush(QColor(150, 90, 0));
  spikeNote_->setZValue(19);
  spikeNote_->hide();
  connect(chart, &QChart::plotAreaChanged, this, [this] {
    // A new plot size gives each tick label a new room: as many ticks as fit, none elided.
    applyNiceTicks(timeAxis_, kTimeTicks);
    applyNiceTicks(valueAxis_, kValueTicks);
    spikeNote_->setPos(this->chart()->plotArea().topRight() - QPointF(spikeNote_->boundingRect().width() + 2, 0));
    showReadout();
  });
}

double TimeSeriesChart::niceTickStep(double span, int ticks) {
  if (!(span > 0) || !std::isfinite(span)) return 1.0;
  const double raw = span / std::max(1, ticks);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  const double q = raw / decade;
  return (q < 1.5 ? 1.0 : q < 3.5 ? 2.0 : q < 7.5 ? 5.0 : 10.0) * decade;
}

QString TimeSeriesChart::tickLabelFormat(double step, double magnitude) {
  // Plain decimals, as many as the step needs, while a label stays short; else scientific notation with the
  // mantissa digits the step needs ("4.0e-07", "1.2e+07"; never "0.000000100" or "10000000.0").
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  const int integerDigits = magnitude >= 1.0 ? static_cast<int>(std::floor(std::log10(magnitude))) + 1 : 1;
  if (decimals + integerDigits <= 7) return QStringLiteral("%.%1f").arg(decimals);
  const int digits = std::clamp(static_cast<int>(std::ceil(std::log10(std::max(magnitude, step) / step) - 1e-9)), 1, 6);
  return QStringLiteral("%.%1e").arg(digits);
}

void TimeSeriesChart::applyNiceTicks(QValueAxis* axis, int ticks) {
  prepareTicks(axis, axis->min(), axis->max(), ticks, axisPixels(axis), 0.0);
}

void TimeSeriesChart::applyReadableTicks(QValueAxis* axis, int ticks, double pixels, double minimumStep) {
  prepareTicks(axis, axis->min(), axis->max(), ticks, pixels, minimumStep);
}

void TimeSeriesChart::setRangeWithReadableTicks(QValueAxis* axis, double min, double max, int ticks, double pixels,
                                                double minimumStep) {
  if (!std::isfinite(min) || !std::isfinite(max) || min > max) return;
  prepareTicks(axis, min, max, ticks, pixels, minimumStep);
  axis->setRange(min, max);
}

void TimeSeriesChart::setRangeWithReadableTicks(QLogValueAxis* axis, double min, double max, double pixels) {
  if (!(min > 0) || !std::isfinite(max) || min > max) return;
  const double base = std::pow(10.0, readableLogDecades(min, max, pixels, axis->labelsFont()));
  if (axis->base() != base) axis->setBase(base);
  axis->setRange(min, max);
}

void TimeSeriesChart::applyReadableTicks(QLogValueAxis* axis, double pixels) {
  setRangeWithReadableTicks(axis, axis->min(), axis->max(), pixels);
}

double TimeSeriesChart::axisPixels(const QValueAxis* axis) const {
  const QRectF plot = chart()->plotArea();
  return axis == timeAxis_ ? plot.width() : plot.height();
}

void TimeSeriesChart::setAxisRange(QValueAxis* axis, double min, double max, int ticks) {
  // The ticks first: a range change lays the axis out at once with the interval it has, and a later interval change
  // only at the next layout request (an export drawn before it had 2000 grid lines of the old 0.2 step).
  setRangeWithReadableTicks(axis, min, max, ticks, axisPixels(axis));
}

namespace {
/// The smallest 1-2-5 number (1, 2 or 5 × 10^k, formed as niceTickStep forms it) not below x (x > 0, at most 1e300).
double oneTwoFiveAtLeast(double x) {
  double power = std::floor(std::log10(x));
  if (std::pow(10.0, power) > x) power -= 1;  // log10 rounded up just below a power of ten
  const double decade = std::pow(10.0, power);
  for (double q : {1.0, 2.0, 5.0})
    if (q * decade >= x) return q * decade;
  return std::pow(10.0, power + 1);
}
}  // namespace

double TimeSeriesChart::readableTickStep(double min, double max, int ticks, double pixels, Qt::Orientation orientation,
                                         const QFont& font, double minimumStep) {
  if (!std::isfinite(min) || !std::isfinite(max)) return 1.0;
  if (min > max) std::swap(min, max);
  const double magnitude = std::max(std::abs(min), std::abs(max));
  // The finest step allowed. Qt Charts draws a dynamic axis' ticks by adding the step to the first tick until it
  // passes the range's end, with no cap: a span over ten steps at most (kMaxTicks, one tick of slack for Qt's sums
  // rounding), and at least 1e-9 of the magnitude (far above the doubles' 2.2e-16, so that the sum always grows).
  // Half spans: max - min overflows for ends near ±1.8e308.
  const double halfSpan = max / 2 - min / 2;
  double finest = std::max({halfSpan / ((kMaxTicks - 2) / 2.0), magnitude * 1e-9, std::numeric_limits<double>::min()});
  if (minimumStep > 0 && std::isfinite(minimumStep)) finest = std::max(finest, std::min(minimumStep, 1e300));
  double step = niceTickStep(max - min, ticks);
  if (!(step >= finest) || !std::isfinite(step)) step = oneTwoFiveAtLeast(finest);  // (niceTickStep overflows near 1.8e308)
  if (!(pixels > 0) || !(max > min) || !std::isfinite(pixels)) return step;
  // Labels sit centred on their ticks: neighbours are one step apart on screen, and need their extent along the axis
  // (the font's height, or the widest label's width) plus a gap of 2 px (digits are about two thirds of the font's
  // height, so stacked labels 15 px apart read as a column of numbers, not a blur).
  constexpr double kGap = 2.0;
  const QFontMetricsF metrics(font);
  double coarsestWithTwo = step;
  for (int attempt = 0; attempt < 24; ++attempt) {
    // The ticks where Qt Charts 6.4 puts them (ChartValueAxisY::calculateLayout, anchor 0): the first multiple of
    // the step at or after min, then the step added while the value is <= max; at most kMaxTicks of them.
    const QByteArray format = tickLabelFormat(step, magnitude).toLatin1();
    int count = 0;
    double widest = 0;
    for (double value = -std::floor(-min / step) * step; value <= max && count < kMaxTicks; value += step) {
      ++count;
      if (orientation == Qt::Horizontal)
        widest = std::max(widest, metrics.horizontalAdvance(QString::asprintf(format.constData(), value)));
    }
    if (count < 2) return coarsestWithTwo;  // a scale needs two ticks: the coarsest step that has them
    coarsestWithTwo = step;
    const double need = orientation == Qt::Horizontal ? widest : metrics.height();
    if (need + kGap <= pixels * step / (max - min)) return step;
    // The next 1-2-5 step up.
    const double decade = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    const double q = std::round(step / decade);
    const double coarser = (q < 2 ? 2.0 : q < 5 ? 5.0 : 10.0) * decade;
    if (!std::isfinite(coarser)) return step;
    step = coarser;
  }
  return step;
}

double TimeSeriesChart::readableLogDecades(double min, double max, double pixels, const QFont& font) {
  if (!(min > 0) || !(max >= min) || !std::isfinite(max)) return 1.0;
  return readableTickStep(std::log10(min), std::log10(max), kValueTicks, pixels, Qt::Vertical, font, 1.0);
}

void TimeSeriesChart::prepareTicks(QValueAxis* axis, double min, double max, int ticks, double pixels, double minimumStep) {
  const double step = readableTickStep(min, max, ticks, pixels, axis->orientation(), axis->labelsFont(), minimumStep);
  const QString format = tickLabelFormat(step, std::max(std::abs(min), std::abs(max)));
  // The step before the tick type: a dynamic axis with the default step of 0 would never reach its end.
  if (axis->tickInterval() != step) axis->setTickInterval(step);
  if (axis->tickAnchor() != 0.0) axis->setTickAnchor(0.0);
  if (axis->tickType() != QValueAxis::TicksDynamic) axis->setTickType(QValueAxis::TicksDynamic);
  if (axis->labelFormat() != format) axis->setLabelFormat(format);
}

bool TimeSeriesChart::curveVisible(int index) const {
  return index >= 0 && index < seriesCount() && settled_[static_cast<std::size_t>(index)]->isVisible();
}

void TimeSeriesChart::setCurveVisible(int index, bool visible) {
  if (index < 0 || index >= seriesCount() || curveVisible(index) == visible) return;
  settled_[static_cast<std::size_t>(index)]->setVisible(visible);
  live_[static_cast<std::size_t>(index)]->setVisible(visible);
  // Hiding a series hides its legend entry too: keep the entry (to click again), dimmed.
  for (QLegendMarker* marker : chart()->legend()->markers(settled_[static_cast<std::size_t>(index)])) {
    marker->setVisible(styles_[static_cast<std::size_t>(index)].inLegend);
    QColor label = palette().color(QPalette::Text);
    QBrush brush = marker->brush();
    QColor fill = styles_[static_cast<std::size_t>(index)].colour;
    if (!visible) label.setAlpha(90), fill.setAlpha(50);
    marker->setLabelBrush(label);
    brush.setColor(fill);
    marker->setBrush(brush);
  }
  for (QLegendMarker* marker : chart()->legend()->markers(live_[static_cast<std::size_t>(index)])) marker->setVisible(false);
  showReadout();
  emit displayChanged();
}

void TimeSeriesChart::setRobustAutoscale(bool on) {
  if (robust_ == on) return;
  robust_ = on;
  emit displayChanged();
}

bool TimeSeriesChart::robustRange(std::vector<double> values, double& low, double& high) const {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  spikeClipped_ = false;
  if (values.empty()) return false;
  const auto [lowest, highest] = std::minmax_element(values.begin(), values.end());
  low = *lowest, high = *highest;
  if (!robust_ || values.size() < 50) return false;
  // The curves hold ~2 points per pixel column (min and max): a spike a few columns wide is a few points, well
  // outside the 2 %…98 % quantiles; a sine's peaks fill many columns and lie just past them (kept whole).
  const auto quantile = [&](double p) {
    const auto at = values.begin() + static_cast<std::ptrdiff_t>(p * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), at, values.end());
    return *at;
  };
  const double q02 = quantile(0.02), q98 = quantile(0.98);
  const double span = std::max(q98 - q02, 1e-12 * std::max(std::abs(q02), std::abs(q98)));
  bool cut = false;
  if (high - q98 > 0.5 * span + 1e-300) high = q98 + 0.25 * span, cut = true;
  if (q02 - low > 0.5 * span + 1e-300) low = q02 - 0.25 * span, cut = true;
  spikeClipped_ = cut;
  return cut;
}

void TimeSeriesChart::fitValueAxisToVisible() {
  double low = 0, high = 0;
  std::vector<double> values;
  const double t0 = timeAxis_->min(), t1 = timeAxis_->max();
  for (std::size_t i = 0; i < settled_.size(); ++i) {
    if (!settled_[i]->isVisible()) continue;
    for (QLineSeries* s : {settled_[i], live_[i]})
      for (const QPointF& p : s->points())
        if (p.x() >= t0 && p.x() <= t1) values.push_back(p.y());
  }
  robustRange(std::move(values), low, high);
  if (!(high >= low)) return;
  // A tight fit (5 % margins): the ticks are 1-2-5 steps whatever the range, so its ends need not be round.
  double span = high - low;
  if (span < 1e-12 * std::max(1.0, std::abs(high))) span = std::max(1e-9, std::abs(high) * 0.1);
  setAxisRange(valueAxis_, low - 0.05 * span, high + 0.05 * span, kValueTicks);
  showSpikeNote();
}

void TimeSeriesChart::showSpikeNote() {
  // Files (the print look) get the note without the hint about the window's menu.
  const QString text = printLook_ ? tr("a spike is beyond the axis") : tr("a spike is beyond the axis (right-click: show all)");
  if (spikeNote_->isVisible() == spikeClipped_ && spikeNote_->text() == text) return;
  spikeNote_->setText(text);
  spikeNote_->setPos(chart()->plotArea().topRight() - QPointF(spikeNote_->boundingRect().width() + 2, 0));
  spikeNote_->setVisible(spikeClipped_);
}

std::vector<std::optional<double>> TimeSeriesChart::valuesAt(double t) const {
  std::vector<std::optional<double>> values(settled_.size());
  for (std::size_t i = 0; i < settled_.size(); ++i) {
    if (!settled_[i]->isVisible()) continue;
    // The curve's two parts in time order: settled up to the split, live after it.
    for (QLineSeries* s : {settled_[i], live_[i]}) {
      const QList<QPointF> points = s->points();
      const auto after = std::lower_bound(points.begin(), points.end(), t, [](const QPointF& p, double x) { return p.x() < x; });
      if (after == points.end()) continue;
      if (after->x() == t || after == points.begin()) {
        if (after->x() == t) values[i] = after->y();
        continue;
      }
      const QPointF& b = *after;
      const QPointF& a = *(after - 1);
      values[i] = a.y() + (b.y() - a.y()) * (t - a.x()) / (b.x() - a.x());
    }
  }
  return values;
}

QString TimeSeriesChart::readoutText(double t) const {
  const std::vector<std::optional<double>> values = valuesAt(t);
  const double step = niceTickStep(valueAxis_->max() - valueAxis_->min(), kValueTicks) / 100.0;
  const QString format = tickLabelFormat(step, std::max(std::abs(valueAxis_->min()), std::abs(valueAxis_->max())));
  QStringList lines{QStringLiteral("t = %1 s").arg(t, 0, 'f', 3)};
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i]) lines << QStringLiteral("%1: %2").arg(styles_[i].name, QString::asprintf(format.toLatin1().constData(), *values[i]));
  return lines.join('\n');
}

void TimeSeriesChart::setCursorTime(std::optional<double> t) {
  cursorTime_ = t;
  showReadout();
}

double TimeSeriesChart::timeAtPosition(QPointF viewPosition) const {
  const QRectF plot = chart()->plotArea();
  const double fraction = (mapToScene(viewPosition.toPoint()).x() - chart()->pos().x() - plot.left()) / std::max(1.0, plot.width());
  return timeAxis_->min() + std::clamp(fraction, 0.0, 1.0) * (timeAxis_->max() - timeAxis_->min());
}

void TimeSeriesChart::showReadout() {
  if (!readout_) return;
  const QRectF plot = chart()->plotArea();
  const auto lineAt = [&](QGraphicsLineItem* line, std::optional<double> t) {
    const bool inside = t && *t >= timeAxis_->min() && *t <= timeAxis_->max();
    line->setVisible(inside);
    if (!inside) return;
    const double x = plot.left() + (*t - timeAxis_->min()) / (timeAxis_->max() - timeAxis_->min()) * plot.width();
    line->setLine(x, plot.top(), x, plot.bottom());
  };
  lineAt(hoverLine_, hoverTime_);
  lineAt(cursorLine_, cursorTime_);
  const std::optional<double> shown = hoverTime_ ? hoverTime_ : cursorTime_;
  readoutBox_->setVisible(shown.has_value());
  if (!shown) return;
  readout_->setText(readoutText(*shown));
  readout_->setPos(4, 2);
  const QRectF text = readout_->boundingRect();
  readoutBox_->setRect(0, 0, text.width() + 8, text.height() + 4);
  // In the plot's top corner away from the time read, so the box never covers it.
  const bool leftHalf = (*shown - timeAxis_->min()) < 0.5 * (timeAxis_->max() - timeAxis_->min());
  const double x = leftHalf ? plot.right() - text.width() - 12 : plot.left() + 4;
  readoutBox_->setPos(x, plot.top() + 4);
}

void TimeSeriesChart::showMenu(QPoint at) {
  QMenu menu(this);
  menu.addAction(tr("Fit y to the visible range (Y)"), this, &TimeSeriesChart::fitValueAxisToVisible);
  QAction* all = menu.addAction(tr("Show all: the autoscale includes brief spikes"));
  all->setCheckable(true);
  all->setChecked(!robust_);
  connect(all, &QAction::toggled, this, [this](bool on) {
    setRobustAutoscale(!on);
    fitValueAxisToVisible();
  });
  if (cursorTime_) menu.addAction(tr("Remove the data cursor (Esc)"), this, [this] { setCursorTime(std::nullopt); });
  menu.addAction(tr("Follow the run (double-click)"), this, [this] { setFollowing(true); });
  menu.exec(mapToGlobal(at));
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
    const int index = static_cast<int>(settled_.size()) - 1;
    for (QLegendMarker* marker : chart()->legend()->markers(settled_.back()))
      connect(marker, &QLegendMarker::clicked, this, [this, index] { setCurveVisible(index, !curveVisible(index)); });
  }
  showReadout();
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
  showSpikeNote();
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
  if (t1 > t0) setAxisRange(timeAxis_, t0, t1, kTimeTicks);
}

void TimeSeriesChart::fitValueAxis() {
  double low = 0, high = 0;
  std::vector<double> values;
  const double t0 = timeAxis_->min(), t1 = timeAxis_->max();
  std::vector<QLineSeries*> all = settled_;
  all.insert(all.end(), live_.begin(), live_.end());
  for (QLineSeries* s : all) {
    if (!s->isVisible()) continue;
    for (const QPointF& p : s->points())
      if (p.x() >= t0 && p.x() <= t1) values.push_back(p.y());
  }
  robustRange(std::move(values), low, high);
  if (high >= low) fitValueAxis(low, high);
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
  showSpikeNote();
  if (!fittedValueRange(low, high, min, max, ticks)) return;
  valueAxis_->setTickCount(ticks);
  setAxisRange(valueAxis_, min, max, kValueTicks);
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
  setAxisRange(timeAxis_, pivot - (pivot - t0) * factor, pivot + (t1 - pivot) * factor, kTimeTicks);
  leaveFollowing();
  event->accept();
}

void TimeSeriesChart::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::RightButton || event->button() == Qt::MiddleButton) {
    panning_ = true;
    panMoved_ = false;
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
    if (delta.isNull()) return;
    panMoved_ = true;
    lastPanPosition_ = event->pos();
    chart()->scroll(-delta.x(), delta.y());
    leaveFollowing();
    event->accept();
    return;
  }
  const bool overPlot = chart()->plotArea().contains(mapToScene(event->pos()) - chart()->pos());
  hoverTime_ = overPlot ? std::optional<double>(timeAtPosition(event->position())) : std::nullopt;
  showReadout();
  QChartView::mouseMoveEvent(event);
}

void TimeSeriesChart::leaveEvent(QEvent* event) {
  hoverTime_.reset();
  showReadout();
  QChartView::leaveEvent(event);
}

void TimeSeriesChart::keyPressEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_Y) {
    fitValueAxisToVisible();
    event->accept();
    return;
  }
  if (event->key() == Qt::Key_Escape && cursorTime_) {
    setCursorTime(std::nullopt);
    event->accept();
    return;
  }
  QChartView::keyPressEvent(event);
}

void TimeSeriesChart::mouseReleaseEvent(QMouseEvent* event) {
  if (panning_ && (event->button() == Qt::RightButton || event->button() == Qt::MiddleButton)) {
    panning_ = false;
    event->accept();
    if (event->button() == Qt::RightButton && !panMoved_) showMenu(event->pos());
    return;
  }
  // A click without a drag is not a zoom: it must not stop following the run.
  const bool zoomed = event->button() == Qt::LeftButton && rubberBand() != QChartView::NoRubberBand &&
                      (event->pos() - pressPosition_).manhattanLength() > 6;
  QChartView::mouseReleaseEvent(event);
  if (zoomed) leaveFollowing();
  // A click in the plot without a drag pins the data cursor there.
  if (event->button() == Qt::LeftButton && !zoomed && chart()->plotArea().contains(mapToScene(event->pos()) - chart()->pos()))
    setCursorTime(timeAtPosition(event->position()));
}

void TimeSeriesChart::mouseDoubleClickEvent(QMouseEvent* event) {
  setCursorTime(std::nullopt);
  setFollowing(true);
  event->accept();
}

}  // namespace armlab::widgets
