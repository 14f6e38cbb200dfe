#pragma once
// A live time-series chart (Qt Charts): one line series per compared controller (plus optional reference lines),
// axis titles with units, a legend; zoom with the rubber band or the wheel, pan with the right or middle button,
// double-click (or setFollowing(true)) to follow the run again. Data arrives already decimated and replaces a
// series' points in one call: never append point by point to a series in a chart (quadratic in Qt 6.4,
// stack-notes).
#include <QChartView>
#include <QColor>
#include <QLineSeries>
#include <QList>
#include <QPointF>
#include <QString>
#include <QValueAxis>
#include <vector>

namespace armlab::widgets {

struct SeriesStyle {
  QString name;
  QColor colour;
  bool dashed = false;
  bool inLegend = true;
};

class TimeSeriesChart : public QChartView {
  Q_OBJECT
 public:
  TimeSeriesChart(const QString& title, const QString& valueAxisTitle, QWidget* parent = nullptr);

  void setSeries(const std::vector<SeriesStyle>& styles);
  int seriesCount() const { return static_cast<int>(series_.size()); }
  QLineSeries* series(int index) const { return series_[static_cast<std::size_t>(index)]; }
  /// Replaces the points of one series (one QXYSeries::replace call).
  void setPoints(int index, const QList<QPointF>& points);

  /// Following: the time axis shows the last `window` seconds of the run and the value axis fits the data.
  bool following() const { return following_; }
  void setFollowing(bool following);
  void setFollowWindow(double seconds) { followWindow_ = seconds; }
  double followWindow() const { return followWindow_; }
  /// The time range to draw given the run's latest time: the follow window, or the user's zoomed range.
  void visibleTimeRange(double latestTime, double& t0, double& t1) const;
  /// Sets the time axis (without leaving follow mode); used to keep every chart on the same range.
  void setTimeRange(double t0, double t1);
  /// Fits the value axis to the points currently in the series (with a margin).
  void fitValueAxis();
  /// Fits the value axis to [low, high] with a margin; it grows at once but shrinks only when the data fill less
  /// than half of it, so the axis (and the chart's layout) does not change every frame.
  void fitValueAxis(double low, double high);
  /// Width of the plot area in pixels: the decimation's column count.
  int plotColumns() const;
  /// Value units per pixel on the value axis (for the decimation's flat tolerance).
  double valuePerPixel() const;
  QValueAxis* timeAxis() const { return timeAxis_; }
  QValueAxis* valueAxis() const { return valueAxis_; }

 signals:
  /// The user zoomed or panned: the new time range (and following() is now false).
  void userTimeRangeChanged(double t0, double t1);
  void followingChanged(bool following);

 protected:
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;

 private:
  void leaveFollowing();
  QValueAxis* timeAxis_;
  QValueAxis* valueAxis_;
  std::vector<QLineSeries*> series_;
  bool following_ = true;
  double followWindow_ = 10.0;
  bool panning_ = false;
  QPoint lastPanPosition_;
  QPoint pressPosition_;
  double userT0_ = 0.0, userT1_ = 10.0;
};

}  // namespace armlab::widgets
