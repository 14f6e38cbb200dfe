#pragma once
// The window's chart area (issue 11, item 6): per joint a position, an error and a torque chart, one curve per
// compared controller, all on one time range; drawn from the display histories in settled and live parts within a
// per-frame rebuild budget (docs/gui-engineering.md). A joint selector above the charts picks which joints' columns
// are shown, so a 6-joint robot fits the screen (issue 11, item 1): until the user picks, the first joints that fit
// the width at kMinimumColumnWidth each (at most kMaxAutoJoints); the grid scrolls if the user shows more. Units follow each joint's type (rad, rad/s, N·m or m, m/s, N).
#include <QString>
#include <QStringList>
#include <QWidget>
#include <QtGlobal>
#include <limits>
#include <vector>

#include "armlab/widgets/series_history.hpp"

class QColor;
class QGridLayout;
class QHBoxLayout;
class QToolButton;

namespace armlab::widgets {
class PhasePlotChart;
class TimeSeriesChart;
}

namespace armlab::gui {

struct FrameDetail;

enum class ChartQuantity { Position = 0, Error = 1, Torque = 2 };
/// What a chart plots (issue 11, item 3): chosen per chart with the picker above it; a row starts with its quantity.
/// Internal: one of the controllers' internals (ChartArea::setInternal); Phase: the joint's e against ė, an XY chart
/// in the time chart's place.
enum class ChartSignal { Position, Velocity, Error, ErrorRate, Torque, Internal, Phase };

/// "position", "error", "torque": chart object names (the row a chart is in).
const char* quantityName(int quantity);
/// "position", "velocity", "error", "error_rate", "torque", "internal", "phase": export file stems (the signal shown).
const char* signalName(ChartSignal signal);

class ChartArea : public QWidget {
  Q_OBJECT
 public:
  explicit ChartArea(QWidget* parent = nullptr);

  /// One joint as the charts label it.
  struct Joint {
    QString name;            ///< e.g. "θ1", "d3" (empty: "q<i>")
    bool prismatic = false;  ///< m, m/s, N instead of rad, rad/s, N·m
  };
  /// One of a controller's internals as its recording names it (Controller::internalNames()).
  struct Internal {
    QString name;  ///< e.g. "s1", "theta_hat_alpha", "weight_norm"
    QString unit;  ///< e.g. "rad/s"
  };
  /// New charts for these runs (legend labels in run order) and joints; forgets what was drawn.
  /// `colours`: one per label, by the controller's identity (MainWindow::runColour), not its place in the list.
  /// `internals`: per run, its controller's internals, in the order its display history holds them after the
  /// joints' channels (runChannelCount). The pickers offer each name once, on its joint's charts (a trailing joint
  /// number: s1, theta_hat_m2) or on every chart (weight_norm, theta_hat_alpha).
  void rebuild(const QStringList& labels, const std::vector<QColor>& colours, const std::vector<Joint>& joints,
               const std::vector<std::vector<Internal>>& internals = {});
  /// Shows or hides joint `joint`'s column of charts.
  void setJointVisible(int joint, bool visible);
  bool jointVisible(int joint) const;
  /// The joint selector's button of joint `joint` (objectName "joint-button:<i>").
  QToolButton* jointButton(int joint) const;
  /// Switches chart (quantity row, joint) to `signal`: title, axis and curves follow, and it is drawn afresh.
  void setSignal(ChartQuantity row, int joint, ChartSignal signal);
  ChartSignal signal(ChartQuantity row, int joint) const;
  /// Switches chart (row, joint) to the controllers' internal `name` (e.g. "s1"); false if no run has it.
  bool setInternal(ChartQuantity row, int joint, const QString& name);
  /// The internal chart (row, joint) shows ("" unless its signal is Internal).
  QString internal(ChartQuantity row, int joint) const;
  /// The view shown in cell (row, joint): its phase plot for Phase, else its time chart.
  QWidget* shownView(ChartQuantity row, int joint) const;
  /// The phase plot of cell (row, joint) (objectName "phase:<row>:<joint>"), null until it was first chosen.
  widgets::PhasePlotChart* phasePlot(ChartQuantity row, int joint) const;
  /// The file stem for what cell (row, joint) shows, e.g. "error_rate_q1", "internal_s1_q1", "phase_q2".
  QString stem(ChartQuantity row, int joint) const;
  static constexpr int kMaxAutoJoints = 3;
  static constexpr int kMinimumColumnWidth = 250;
  /// Joints shown now.
  int visibleJointCount() const;
  /// Every chart, [quantity][joint].
  const std::vector<std::vector<widgets::TimeSeriesChart*>>& charts() const { return charts_; }
  widgets::TimeSeriesChart* chart(ChartQuantity quantity, int joint) const;

  /// Following: the charts show the last 10 s of the run; otherwise the user's range (kept from the screen).
  void setFollowing(bool following);
  bool following() const { return following_; }

  /// Redraws the charts from `histories` (one per run). Streaming (the runs play): only the live parts past each
  /// chart's split are replaced, and at most kChartRebuildsPerFrame charts re-settle; otherwise everything is
  /// redrawn. Returns how many charts were rebuilt (re-settled, or a new value axis). `detail` (benchmark mode, may
  /// be null) receives which charts re-settled and which changed their value axis.
  int drawFrom(const std::vector<widgets::SeriesHistory>& histories, bool streaming, FrameDetail* detail);
  /// The latest sample time of run `controller` a torque chart showed at its last refresh (−1: none yet).
  double torqueShownTime(std::size_t controller) const {
    return controller < torqueChartShownTime_.size() ? torqueChartShownTime_[controller] : -1.0;
  }

  static constexpr int kChartRebuildsPerFrame = 1;

 signals:
  /// The user zoomed or panned a chart (following is off now).
  void userZoomed();
  /// The user asked a chart to follow the run again (double-click).
  void followRequested();
  /// A chart's plot area changed size: its decimation needs a redraw.
  void redrawNeeded();

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  /// Until the user picks joints: shows the first joints that fit the width.
  void fitJointsToWidth();
  /// Puts the shown joints' charts into the grid.
  void relayout();
  bool userChoseJoints_ = false;
  /// What a chart's settled part was decimated for (TimeSeriesChart: settled and live parts).
  struct ChartState {
    bool valid = false;
    double t0 = 0, t1 = 0, flatTolerance = 0;
    int columns = 0;
    int splitColumn = 0;   ///< pixel columns [0, splitColumn) are settled, the rest live
    double splitTime = 0;
    std::vector<double> settledValues;  ///< the settled part's visible values (for the value axis' fit)
    double liveUntil = -1; ///< the latest sample time the live part holds
  };

  QGridLayout* grid_ = nullptr;
  QHBoxLayout* selector_ = nullptr;
  std::vector<QToolButton*> jointButtons_;
  std::vector<std::vector<widgets::TimeSeriesChart*>> charts_;  // [quantity][joint]
  std::vector<ChartState> chartStates_;  ///< row-major over charts_
  std::vector<ChartSignal> signals_;     ///< row-major over charts_
  std::vector<int> shownInternal_;       ///< row-major over charts_: index into internals_ (Internal), else −1
  std::vector<widgets::PhasePlotChart*> phasePlots_;  ///< row-major over charts_: made when first chosen
  std::vector<double> phaseDrawnUntil_;  ///< row-major: the latest sample time its phase plot holds (−1: redraw)
  std::vector<qint64> phaseDrawnAt_;     ///< row-major: when (ms) it was last drawn
  /// Every internal of the runs, each name once: its unit, its joint (−1: none) and its channel in each run (−1: the
  /// run's controller has none).
  struct InternalSignal {
    Internal internal;     ///< its unit as the chart shows it (in the joint's units)
    QString recordedUnit;  ///< as the recording names it
    int joint = -1;
    std::vector<int> channel;
  };
  std::vector<InternalSignal> internals_;
  std::vector<std::vector<QWidget*>> cells_;  ///< [row][joint]: the signal picker above the chart
  std::vector<Joint> joints_;
  QStringList labels_;
  std::vector<QColor> colours_;  ///< one per label, by controller identity (MainWindow::runColour)
  /// Title, axis and curves of chart (row, joint) for its signal.
  void configure(std::size_t row, std::size_t joint);
  /// Cell (row, joint) shows its phase plot or its time chart, as its signal says (and its joint is shown).
  void showCellView(std::size_t row, std::size_t joint, bool jointShown);
  /// Redraws the phase plot of chart `index` (row-major) from the histories over [t0, t1].
  void drawPhase(std::size_t index, std::size_t joint, const std::vector<widgets::SeriesHistory>& histories, double t0,
                 double t1);
  /// Sets the picker of cell (row, joint) to what it shows.
  void syncPicker(std::size_t row, std::size_t joint);
  /// Cell (row, joint) shows `signal` (`internal`: index into internals_ for Internal): picker, title, axes and
  /// curves follow, and it is drawn afresh.
  void showSignal(std::size_t row, std::size_t joint, ChartSignal signal, int internal);
  std::vector<double> torqueChartShownTime_;
  bool following_ = true;
  double userT0_ = 0, userT1_ = 10;
};

}  // namespace armlab::gui
