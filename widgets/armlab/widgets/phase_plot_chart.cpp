#include "armlab/widgets/phase_plot_chart.hpp"

#include <QChart>
#include <QLegend>
#include <QLineSeries>
#include <QPen>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

namespace armlab::widgets {

PhasePlotChart::PhasePlotChart(QWidget* parent)
    // Built with its chart (QChartView(parent) makes a default chart that setChart() would leak, issue 18).
    : QChartView(new QChart, parent), errorAxis_(new QValueAxis), rateAxis_(new QValueAxis) {
  QChart* chart = this->chart();
  applyChartLook(chart, font().family(), errorAxis_, rateAxis_);  // the time charts' look, readable ticks
  setRenderHint(QPainter::Antialiasing, false);  // as the live time charts: exports turn it on
  setMinimumSize(220, 150);
  connect(chart, &QChart::plotAreaChanged, this, &PhasePlotChart::applyTicks);
}

void PhasePlotChart::setCurves(const std::vector<SeriesStyle>& styles) {
  for (QLineSeries* s : curves_) {
    chart()->removeSeries(s);
    delete s;
  }
  curves_.clear();
  styles_ = styles;
  for (const SeriesStyle& style : styles) {
    auto* s = new QLineSeries;
    s->setName(style.name);
    s->setPen(TimeSeriesChart::linePen(style, printLook_));
    chart()->addSeries(s);
    s->attachAxis(errorAxis_);
    s->attachAxis(rateAxis_);
    curves_.push_back(s);
  }
}

void PhasePlotChart::setPrintLook(bool on) {
  if (printLook_ == on) return;
  printLook_ = on;
  setRenderHint(QPainter::Antialiasing, on);
  for (std::size_t i = 0; i < curves_.size() && i < styles_.size(); ++i) curves_[i]->setPen(TimeSeriesChart::linePen(styles_[i], printLook_));
}

void PhasePlotChart::setPoints(int index, const QList<QPointF>& points) {
  if (index < 0 || index >= curveCount()) return;
  QLineSeries* s = curves_[static_cast<std::size_t>(index)];
  if (points.isEmpty() && s->count() == 0) return;
  s->replace(points);
}

void PhasePlotChart::fitAxes() {
  double xLow = INFINITY, xHigh = -INFINITY, yLow = INFINITY, yHigh = -INFINITY;
  for (QLineSeries* s : curves_) {
    if (!s->isVisible()) continue;
    for (const QPointF& p : s->points()) {
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
      xLow = std::min(xLow, p.x()), xHigh = std::max(xHigh, p.x());
      yLow = std::min(yLow, p.y()), yHigh = std::max(yHigh, p.y());
    }
  }
  // The range with its ticks (setRangeWithReadableTicks: the step first, or a fit from errors near 1e-9 to errors
  // near 1 would lay the axis out with 1e9 ticks of the old step).
  const QRectF plot = chart()->plotArea();
  const auto fit = [](QValueAxis* axis, double low, double high, double pixels) {
    if (!(high >= low)) low = -1, high = 1;  // nothing drawn yet
    double span = high - low;
    if (span < 1e-12 * std::max(1.0, std::abs(high))) span = std::max(1e-9, 0.1 * std::abs(high));
    TimeSeriesChart::setRangeWithReadableTicks(axis, low - 0.05 * span, high + 0.05 * span, TimeSeriesChart::kValueTicks, pixels);
  };
  fit(errorAxis_, xLow, xHigh, plot.width());
  fit(rateAxis_, yLow, yHigh, plot.height());
}

void PhasePlotChart::applyTicks() {
  const QRectF plot = chart()->plotArea();
  TimeSeriesChart::applyReadableTicks(errorAxis_, TimeSeriesChart::kValueTicks, plot.width());
  TimeSeriesChart::applyReadableTicks(rateAxis_, TimeSeriesChart::kValueTicks, plot.height());
}

}  // namespace armlab::widgets
