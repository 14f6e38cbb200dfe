#pragma once
// The workbench window (issue 3): scenario editor and gain sliders on the left, live charts in the middle, the 3D
// arm and the IAE bars on the right. The simulation runs in SimulationRunner's thread; this window only draws what
// the hand-off brings, in redraws coalesced by a single-shot timer. Its parts have classes of their own
// (issue 11, item 6): ScenarioEditor (scenario_editor.hpp), RunControls (the toolbar and the status bar's run
// figures, run_controls.hpp), ChartArea (the charts and their per-frame drawing, chart_area.hpp), IkTab, LmiTab,
// OsgViewWidget; the window wires them to the runner and to each other.
#include <QColor>
#include <QElapsedTimer>
#include <QMainWindow>
#include <QTimer>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "armlab/scenario/scenario.hpp"
#include "armlab/widgets/series_history.hpp"
#include "chart_area.hpp"
#include "simulation_runner.hpp"
#include "window_exports.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QMenu;
class QAction;
class QGridLayout;
class QTabWidget;

namespace armlab::widgets {
class GainPanel;
class MetricsPanel;
class TimeSeriesChart;
}  // namespace armlab::widgets
namespace armlab::scenes {
class ArmScene;
class UrdfVisuals;
}

namespace armlab::gui {

class OsgViewWidget;
class FrameProfiler;
class IkTab;
class LmiTab;
class TuneTab;
class RunControls;
class ScenarioEditor;

/// How the benchmark mode times a frame.
enum class TimingMode {
  Off,
  /// After the update, the posted events it caused are delivered at once (scene processing, layout, repaint of the
  /// dirty regions, flush to the display): the work the event loop would do for this frame, timed.
  NaturalFlush,
  /// After the update, every chart, the IAE panel and the 3D view are repainted in full (the earlier measure).
  FullRepaint,
};

/// What a frame did besides its total time, to tell the slow frames apart (benchmark mode; milliseconds).
struct FrameDetail {
  double startMs = 0;         ///< the frame's start, since the timing mode was set (the benchmark's start)
  double chartsMs = 0;        ///< parts of the update: the charts (decimation, replace, axes),
  double iaeMs = 0;           ///< the IAE bars and table,
  double sceneMs = 0;         ///< the 3D scene's pose and trail
  double threadCpuMs = 0;     ///< CPU time the GUI thread got during the frame (less than the total: it waited)
  long voluntarySwitches = 0;   ///< GUI thread context switches during the frame: it blocked (e.g. on the display)
  long involuntarySwitches = 0; ///< it was preempted (another thread or process took the core)
  QString settledCharts;      ///< charts that re-settled, e.g. "3r": index (row-major) and why (r time range,
                              ///< s stale columns or value scale, g live part grown, i first)
  QString valueAxisFits;      ///< charts whose value axis changed
  bool iaeTableChanged = false, iaeAxisChanged = false;
  int iaeBarsReplaced = 0;
  bool statusTextChanged = false;
  int trailPoints = 0;
  std::vector<double> paintParts;  ///< FrameProfiler::partNames() order (empty without a profiler)
};

/// Timings the benchmark mode collects (milliseconds).
struct FrameTimings {
  std::vector<double> update;       ///< hand-off, history, decimation, series replace, scene pose
  std::vector<double> paint;        ///< what follows the update until the frame is on the display (TimingMode)
  std::vector<double> total;        ///< update + paint: the whole frame
  std::vector<double> interval;     ///< from one redraw's start to the next one's (1000 / frame rate)
  std::vector<double> scenePaint;   ///< the render thread's last scene frame, if one finished since the previous
                                    ///< GUI frame (0: none)
  std::vector<double> sliderToChart;///< from a gain change to the end of the first frame whose torque chart shows
                                    ///< samples computed with it
  std::vector<FrameDetail> detail;  ///< per frame, as update
};

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  struct Options {
    bool with3dView = true;   ///< QOpenGLWidget needs a real display (not the offscreen platform)
    bool quietErrors = false; ///< errors go to the banner only, no message box (tests)
  };
  explicit MainWindow(Options options, QWidget* parent = nullptr);
  ~MainWindow() override;
  /// The size the window opens at on a screen of `available` size: 1600×960 or the screen, whichever is smaller.
  static QSize initialSize(const QSize& available);
  ChartArea* chartArea() const { return chartArea_; }

  /// Replaces the scenario and resets the runs; on a bad scenario shows the error and keeps the current one.
  bool setScenario(const Scenario& scenario);
  const Scenario& scenario() const { return scenario_; }
  bool loadScenarioFile(const QString& path);
  bool saveScenarioFile(const QString& path);

  void play();
  void pause();
  void stepOnce();
  void reset();
  void setSpeed(double factor);

  /// Export of one chart (PNG/SVG/PDF by suffix), the recording (CSV / MAT), and the comparison report: the window's
  /// WindowExports (window_exports.hpp) does them; these are its shortcuts.
  bool exportChart(ChartQuantity quantity, int joint, const QString& path, const widgets::ExportOptions& options = {});
  bool exportCsv(const QString& path, bool zoomedRangeOnly) { return exports_->exportCsv(path, zoomedRangeOnly); }
  bool exportMat(const QString& path) { return exports_->exportMat(path); }
  bool writeReport(const QString& folder) { return exports_->writeReport(folder); }
  WindowExports& exports() { return *exports_; }
  /// Every chart the window can export: the dynamics charts, the IK tab's, the LMI curve.
  std::vector<ExportableChart> exportableCharts() const;

  QString lastError() const { return lastError_; }
  /// The URDF robot's visuals the 3D view draws, or null (a robot without any, or a DH-coded one).
  const scenes::UrdfVisuals* robotVisuals() const { return robotVisuals_.get(); }
  /// Shows `message` in the error banner (and a message box unless quietErrors).
  void showError(const QString& message);
  /// Hides the error banner.
  void clearError();
  widgets::GainPanel* gainPanel() const { return gains_; }
  widgets::MetricsPanel* metricsPanel() const { return metrics_; }
  IkTab* ikTab() const { return ikTab_; }
  LmiTab* lmiTab() const { return lmiTab_; }
  TuneTab* tuneTab() const { return tuneTab_; }
  /// Sets kp (and kv where the controller has it) of every P-SMC / hybrid controller of the scenario, then resets
  /// (E15: the LMI gains are those of ë + kv ė + kp e = 0). Returns the number of controllers changed.
  int applyLmiGains(const std::vector<double>& kp, const std::vector<double>& kv);
  /// Shows the dynamics charts (0) or the inverse-kinematics tab (1); the 3D view follows the tab.
  void showTab(int index);
  widgets::TimeSeriesChart* chart(ChartQuantity quantity, int joint) const;
  const widgets::SeriesHistory& history(int controller) const { return histories_.at(static_cast<std::size_t>(controller)); }
  int controllerCount() const { return static_cast<int>(histories_.size()); }
  SimulationRunner& runner() { return *runner_; }
  double latestTime() const;
  /// Bytes of the runs' full-rate recordings held in memory, and spilled to disk (as of the last hand-off).
  std::size_t recordingBytes() const { return recordingBytes_; }
  std::size_t spilledRecordingBytes() const { return spilledBytes_; }
  const FrameTimings& timings() const { return timings_; }
  /// Every gain change the simulation thread applied in the current runs, in order.
  const std::vector<AppliedParameter>& appliedParameters() const { return applied_; }
  /// Benchmark mode: every redraw also delivers its paint synchronously and is timed.
  void setTimingMode(TimingMode mode) {
    timingMode_ = mode;
    sinceTimingStart_.start();
  }
  /// Benchmark mode: charges each frame's paint to the window's parts (registered here) through `profiler`.
  void setFrameProfiler(FrameProfiler* profiler);
  void setFollowing(bool following);

 signals:
  void redrawn();
  void dataArrived();

 protected:
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void closeEvent(QCloseEvent* event) override;

 private:
  void buildMenus();
  QWidget* buildScenarioPanel();
  void addRobustnessTab(QTabWidget* tabs);
  class RobustnessTab* robustnessTab_ = nullptr;
  TuneTab* tuneTab_ = nullptr;
  void addTuneTab(QTabWidget* tabs);
  void scheduleRedraw();
  void redraw();
  void updateScene();
  /// Applies `change` to the 3D scene before the view's next frame; nothing without a 3D view.
  void changeScene(std::function<void(scenes::ArmScene&)> change);
  /// Sizes the scene to `reach` and puts the camera at the home view for it.
  void frameScene(double reach);
  /// The 3D view's mode from the middle tab and the IK tab's drag mode: the label above it, the controller picker,
  /// the IK target marker and plane dragging; clears the trail.
  void showSceneMode();
  /// Runs `work`; on an exception shows failure.arg(what) and returns false, else shows `done` in the status bar.
  bool guarded(const QString& failure, const QString& done, const std::function<void()>& work);
  void addRecentFile(const QString& path);
  void rebuildRecentMenu();
  void updateRunButtons();
  void computeFinalMetrics();
  QStringList labels() const;
  /// The IAE table's status of a run, and the status bar's state when the runs do not play.
  QString runStatusText(SimulationStatus status) const;
  QString runStateText() const;
  /// Run `run`'s colour in the charts and the IAE bars.
  QColor runColour(int run) const;

  Options options_;
  Scenario scenario_;
  std::unique_ptr<SimulationRunner> runner_;
  std::uint64_t generation_ = 0;
  std::vector<widgets::SeriesHistory> histories_;
  std::vector<SimulationStatus> statuses_;
  bool finalMetricsDone_ = false;
  double simulatedTime_ = 0, realTimeFactor_ = 0;
  std::size_t recordingBytes_ = 0, spilledBytes_ = 0;
  bool playing_ = false;
  int dof_ = 2;
  std::unique_ptr<DynamicsModel> drawnModel_;  ///< the plant the 3D view draws (null: no geometry to draw)
  /// A URDF robot's own visual elements, drawn instead of its DH cylinders on the Dynamics tab (null: none). Shared
  /// with the render thread's scene changes, which pose it; the scene graph holds its root node.
  std::shared_ptr<scenes::UrdfVisuals> robotVisuals_;
  /// Puts the robot's visuals in the scene (the Dynamics tab) or takes them out (the IK tab draws its own chain).
  void showRobotVisuals(bool shown);

  static constexpr double kFramePeriodMs = 16.0;
  QTimer redrawTimer_;
  QElapsedTimer sinceRedrawStart_;
  QElapsedTimer sinceStatusText_;
  std::uint64_t frameCount_ = 0;

  // Gain changes waiting for the chart: id → (controller, simulated time it acts from, request time).
  std::vector<AppliedParameter> awaitingChart_;
  std::vector<AppliedParameter> applied_;
  TimingMode timingMode_ = TimingMode::Off;
  FrameTimings timings_;
  FrameProfiler* profiler_ = nullptr;
  QElapsedTimer sinceTimingStart_;
  FrameDetail frameDetail_;  ///< the frame being drawn (benchmark mode)
  double lastTrailTime_ = -1;

  QString lastError_;
  QWidget* errorBox_ = nullptr;  ///< the banner: errorBanner_ and its Dismiss button
  QLabel* errorBanner_ = nullptr;
  RunControls* runControls_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  ScenarioEditor* scenarioEditor_ = nullptr;
  QComboBox* sceneController_ = nullptr;
  QLabel* sceneControllerLabel_ = nullptr;

  widgets::GainPanel* gains_ = nullptr;
  widgets::MetricsPanel* metrics_ = nullptr;
  ChartArea* chartArea_ = nullptr;
  /// chartArea_'s charts, [quantity][joint] (the export and report code reads them).
  const std::vector<std::vector<widgets::TimeSeriesChart*>>& charts_;
  OsgViewWidget* view3d_ = nullptr;
  QTabWidget* middleTabs_ = nullptr;
  IkTab* ikTab_ = nullptr;
  LmiTab* lmiTab_ = nullptr;
  WindowExports* exports_ = nullptr;
  double dynamicsReach_ = 2.6;
  QStringList controllerLabels_;  ///< the loaded runs' legend labels, in run order
  /// The reach the 3D scene is sized to, as last set here (the scene itself lives on the view's render thread).
  double sceneReach_ = 2.6;
  std::uint64_t renderedFramesSeen_ = 0;  ///< the view's finished frames at the previous timed GUI frame
};

}  // namespace armlab::gui
