#pragma once
// A live time-series chart (Qt Charts): one line series per compared controller (plus optional reference lines),
// axis titles with units, a legend; zoom with the rubber band or the wheel, pan with the right or middle button,
// double-click (or setFollowing(true)) to follow the run again. Data arrives already decimated and replaces a
// series' points in one call: never append point by point to a series in a chart (quadratic in Qt 6.4,
// stack-notes).
//
// Scope tools (issue 11, item 4): hovering shows a readout of every visible curve's value at the time under the mouse
// (a thin vertical line and a box with the values); a click without a drag pins a data cursor there (Escape or a
// double-click removes it). A click on a legend entry hides or shows that curve. Y fits the value axis to what is
// visible (the zoomed time range); the autoscale is robust (brief spikes, such as the torque at t = 0, are left
// off the axis, with a note), and "show all" turns that off. Both axes tick at 1-2-5 steps anchored at 0, labelled
// in plain decimals or, for very large or small values, scientific notation.
//
// Each curve is two QLineSeries of the same pen: a settled part, replaced only when the axes change, and a live
// part after it that takes the new samples. Qt Charts rebuilds a series' whole path and its stroked outline on
// every replace (LineChartItem::updateGeometry), the largest cost of a frame; with the split a streaming frame
// rebuilds only the few columns since the last settling.
#include <QChartView>
#include <QColor>
#include <QLineSeries>
#include <QList>
#include <QPen>
#include <QPointF>
#include <QString>
#include <QValueAxis>
#include <optional>
#include <vector>

class QGraphicsLineItem;
class QGraphicsSimpleTextItem;
class QGraphicsRectItem;
class QLogValueAxis;

namespace armlab::widgets {

struct SeriesStyle {
  QString name;
  QColor colour;
  bool dashed = false;
  bool inLegend = true;
};

/// The workbench charts' look, shared by the time charts and the phase plot: small margins, the legend below without
/// its frame margins (a 15 px line of entries took 39 px), 9 pt bold title, 8 pt axes, and Qt's elision of tick
/// labels off (their ticks are spaced for them instead: TimeSeriesChart::readableTickStep). `horizontal` and
/// `vertical` are added to the chart at the bottom and the left.
void applyChartLook(QChart* chart, const QString& fontFamily, QValueAxis* horizontal, QValueAxis* vertical);

class TimeSeriesChart : public QChartView {
  Q_OBJECT
 public:
  TimeSeriesChart(const QString& title, const QString& valueAxisTitle, QWidget* parent = nullptr);

  void setSeries(const std::vector<SeriesStyle>& styles);
  int seriesCount() const { return static_cast<int>(settled_.size()); }
  /// The settled part of curve `index` (all of it after setPoints).
  QLineSeries* series(int index) const { return settled_[static_cast<std::size_t>(index)]; }
  QLineSeries* liveSeries(int index) const { return live_[static_cast<std::size_t>(index)]; }
  /// Print look (exports): antialiasing and 1.6 px lines. Off (live): aliased cosmetic 1 px lines, much cheaper.
  void setPrintLook(bool on);
  bool printLook() const { return printLook_; }
  /// Replaces the points of curve `index` (its settled part; the live part is cleared).
  void setPoints(int index, const QList<QPointF>& points);
  /// Replaces only the settled part of curve `index`.
  void setSettledPoints(int index, const QList<QPointF>& points);
  /// Replaces only the live part of curve `index`.
  void setLivePoints(int index, const QList<QPointF>& points);
  /// Empties every part of every curve: a cheap state to change the axes from, so that the change does not
  /// re-map points about to be replaced anyway.
  void clearPoints();

  /// Following: the time axis shows the last `window` seconds of the run (its right edge moving in steps of a tenth
  /// of the window) and the value axis fits the data.
  bool following() const { return following_; }
  void setFollowing(bool following);
  void setFollowWindow(double seconds) { followWindow_ = seconds; }
  double followWindow() const { return followWindow_; }
  /// The time range to draw given the run's latest time: the follow window, or the user's zoomed range.
  void visibleTimeRange(double latestTime, double& t0, double& t1) const;
  /// Sets the time axis (without leaving follow mode); used to keep every chart on the same range.
  void setTimeRange(double t0, double t1);
  /// Fits the value axis to the points currently in the curves (with a margin).
  void fitValueAxis();
  /// Fits the value axis to [low, high] with a margin; it grows at once but shrinks only when the data fill less
  /// than half of it, so the axis (and the chart's layout) does not change every frame.
  void fitValueAxis(double low, double high);
  /// Whether fitValueAxis(low, high) would change the axis.
  bool valueAxisNeedsFit(double low, double high) const;
  /// Tick count the value axis aims at (nice numbers may give one or two more).
  static constexpr int kValueTicks = 5;
  /// Intervals the time axis aims at (10 s: a tick every 2 s).
  static constexpr int kTimeTicks = 6;
  /// Robust autoscale (on by default): the fitted range leaves out brief spikes; off: every point fits.
  bool robustAutoscale() const { return robust_; }
  void setRobustAutoscale(bool on);
  /// The range to fit given the visible values: their min and max, except that a side reaching beyond the 2 % …
  /// 98 % quantiles by more than half their span (a spike a few columns wide) is cut at that quantile. Returns
  /// true when a side was cut. With robust autoscale off, plain min and max.
  bool robustRange(std::vector<double> values, double& low, double& high) const;
  /// Fits the value axis to the visible points now (time range as shown), growing or shrinking: the Y key.
  void fitValueAxisToVisible();
  /// Whether the last fit left a spike off the axis (a note says so on the chart).
  bool spikeClipped() const { return spikeClipped_; }

  /// Curve `index` shown (both parts); a click on its legend entry toggles it.
  bool curveVisible(int index) const;
  void setCurveVisible(int index, bool visible);

  /// The value of every curve at time t, interpolated between its drawn points; nullopt where a curve has no
  /// point on both sides of t or is hidden.
  std::vector<std::optional<double>> valuesAt(double t) const;
  /// The readout's text for time t ("t = 1.234 s", then "name: value" per visible curve).
  QString readoutText(double t) const;
  /// The hover readout's time (nullopt when the mouse is not over the plot).
  std::optional<double> hoverTime() const { return hoverTime_; }
  /// The pinned data cursor's time (nullopt: none).
  std::optional<double> cursorTime() const { return cursorTime_; }
  void setCursorTime(std::optional<double> t);
  /// A 1-2-5 step (1, 2 or 5 × 10^k) giving about `ticks` intervals over `span`.
  static double niceTickStep(double span, int ticks);
  /// A printf label format for ticks `step` apart on values up to `magnitude`: decimals enough for the step, or
  /// scientific notation beyond 1e5 or below 1e-3.
  static QString tickLabelFormat(double step, double magnitude);
  /// Most ticks any readable step leaves on an axis, whatever the range (Qt Charts draws a dynamic axis' ticks one
  /// step at a time with no cap of its own: docs/gui-engineering.md, "Tick steps").
  static constexpr int kMaxTicks = 12;
  /// The step for [min, max] on an axis `pixels` long: the 1-2-5 step of about `ticks` intervals, made coarser until
  /// neighbouring labels do not overlap (one step apart on screen: a label's width on a horizontal axis, the font's
  /// height on a vertical one, plus a gap), but never so coarse that fewer than two ticks remain. `pixels` ≤ 0 (not
  /// laid out yet): no limit. Seen at 1280×720: fixed steps left labels that Qt Charts elided to "…".
  /// For every input the step is a finite 1-2-5 number > 0 that leaves at most kMaxTicks ticks in [min, max], and is
  /// at least 1e-9 of the range's magnitude, so that adding it up tick by tick (as Qt Charts does) always advances
  /// (for [1e12, 1e12 + 1e-4] that means one tick or none). `minimumStep` > 0: no finer step (1 on an axis that
  /// counts). A non-finite end (which QValueAxis refuses as a range) gives 1.
  static double readableTickStep(double min, double max, int ticks, double pixels, Qt::Orientation orientation,
                                 const QFont& font, double minimumStep = 0.0);
  /// Decades between the labels of a vertical log axis over [min, max] (both > 0): readableTickStep on the exponents
  /// with whole decades (1, 2, 5, 10, … decades), so at most kMaxTicks labels that do not overlap. The axis' base is
  /// 10^decades (QLogValueAxis labels the powers of its base). Not positive or not finite: 1.
  static double readableLogDecades(double min, double max, double pixels, const QFont& font);
  /// Dynamic 1-2-5 ticks anchored at 0 for `axis`' range, readable along `pixels` (readableTickStep), labels
  /// formatted to match: for any chart's value axis (the phase plot, the Robustness tab). For the axis' current
  /// range only: to change the range, setRangeWithReadableTicks.
  static void applyReadableTicks(QValueAxis* axis, int ticks, double pixels, double minimumStep = 0.0);
  /// Sets `axis` to [min, max] with readable ticks for that range. The step goes in first: Qt Charts lays a shown
  /// axis out inside setRange with the step it has, and the step of a range 1e8 times shorter (the Tune tab's
  /// convergence plot, from costs near 1e-11 to costs near 2) made 4e8 ticks and grew past 4 GB. A non-finite or
  /// crossed range leaves the axis as it is (Qt refuses it, and the new step would then meet the old range).
  static void setRangeWithReadableTicks(QValueAxis* axis, double min, double max, int ticks, double pixels,
                                        double minimumStep = 0.0);
  /// The same for a vertical log axis: its base set to 10^readableLogDecades first, then the range. A range not
  /// within (0, ∞) leaves the axis as it is.
  static void setRangeWithReadableTicks(QLogValueAxis* axis, double min, double max, double pixels);
  /// The log axis' base for its current range, readable along `pixels` (after a resize).
  static void applyReadableTicks(QLogValueAxis* axis, double pixels);
  /// A curve's pen: live, a cosmetic 1 px line (the raster engine's fast path); print look (files), 1.6 px.
  static QPen linePen(const SeriesStyle& style, bool printLook);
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
  /// A curve was hidden or shown from the legend, or the autoscale mode changed: the owner fits the axis again.
  void displayChanged();

 protected:
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  void leaveFollowing();
  /// 1-2-5 ticks anchored at 0 for the axis' current range, readable at the plot's size (labels formatted to match).
  void applyNiceTicks(QValueAxis* axis, int ticks);
  static void prepareTicks(QValueAxis* axis, double min, double max, int ticks, double pixels, double minimumStep);
  /// Sets the range with its 1-2-5 ticks already in place (one layout, not two).
  void setAxisRange(QValueAxis* axis, double min, double max, int ticks);
  /// The plot's length along `axis` in pixels (0 before the first layout).
  double axisPixels(const QValueAxis* axis) const;
  double timeAtPosition(QPointF viewPosition) const;
  void showReadout();
  void showMenu(QPoint at);
  void showSpikeNote();
  /// The range (and tick count) fitValueAxis(low, high) would set; false if it would keep the axis as it is.
  bool fittedValueRange(double low, double high, double& min, double& max, int& ticks) const;
  QValueAxis* timeAxis_;
  QValueAxis* valueAxis_;
  std::vector<QLineSeries*> settled_, live_;
  std::vector<SeriesStyle> styles_;
  bool printLook_ = false;
  bool following_ = true;
  double followWindow_ = 10.0;
  bool panning_ = false;
  QPoint lastPanPosition_;
  QPoint pressPosition_;
  double userT0_ = 0.0, userT1_ = 10.0;
  bool robust_ = true;
  mutable bool spikeClipped_ = false;  ///< the last robustRange cut a spike (shown with the next fit)
  bool panMoved_ = false;
  std::optional<double> hoverTime_, cursorTime_;
  QGraphicsLineItem* hoverLine_ = nullptr;
  QGraphicsLineItem* cursorLine_ = nullptr;
  QGraphicsRectItem* readoutBox_ = nullptr;
  QGraphicsSimpleTextItem* readout_ = nullptr;
  QGraphicsSimpleTextItem* spikeNote_ = nullptr;
};

}  // namespace armlab::widgets
