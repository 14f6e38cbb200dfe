#pragma once
// A phase plot (issue 11, item 3): a joint's tracking error e against its rate ė, one curve per compared controller,
// over the time range the charts show. A sliding-mode law drives the state onto the line ė = −c e (its surface
// s = c e + ė = 0, (2.46)–(2.56); P-SMC (4.3)) and along it to the origin; a phase plot shows that where a time chart cannot. An XY
// chart, not a time chart: no following, zoom or time readout; the axes fit the curves with readable 1-2-5 ticks.
#include <QChartView>
#include <QList>
#include <QPen>
#include <QPointF>
#include <vector>

#include "armlab/widgets/time_series_chart.hpp"

class QLineSeries;
class QValueAxis;

namespace armlab::widgets {

class PhasePlotChart : public QChartView {
  Q_OBJECT
 public:
  explicit PhasePlotChart(QWidget* parent = nullptr);

  /// One curve per style (legend order), emptied.
  void setCurves(const std::vector<SeriesStyle>& styles);
  int curveCount() const { return static_cast<int>(curves_.size()); }
  QLineSeries* curve(int index) const { return curves_[static_cast<std::size_t>(index)]; }
  /// Replaces curve `index`'s points (x = e, y = ė, in time order).
  void setPoints(int index, const QList<QPointF>& points);
  /// Fits both axes to the curves' points (5 % margins) with ticks readable at the plot's size.
  void fitAxes();
  /// Print look (exports): antialiased 1.6 px lines; off (live): cosmetic 1 px lines, as the time charts.
  void setPrintLook(bool on);
  bool printLook() const { return printLook_; }
  QValueAxis* errorAxis() const { return errorAxis_; }
  QValueAxis* rateAxis() const { return rateAxis_; }

  /// Most points a curve gets (a 10 s window at 1 kHz is 10,001 samples; Qt Charts rebuilds a curve's whole path on
  /// every replace, so a longer one is thinned evenly, its last sample kept).
  static constexpr int kMaxPoints = 4000;

 private:
  void applyTicks();
  bool printLook_ = false;
  std::vector<SeriesStyle> styles_;
  QValueAxis* errorAxis_;
  QValueAxis* rateAxis_;
  std::vector<QLineSeries*> curves_;
};

}  // namespace armlab::widgets
