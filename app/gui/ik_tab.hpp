#pragma once
// The inverse-kinematics tab (issue 3, item 7): pick one of the chapter-3 experiments (robot + solvers +
// trajectory, ik_presets.hpp), run it off the GUI thread, then watch each solver's joint solution, task error,
// status and figures; a time slider replays the run in the 3D scene. "Drag target": pick a model and a point
// solver, then drag the target in the 3D view; the solver re-solves from the previous solution at every mouse move
// and the tab shows the joints, the error, the status and the iterations. "Scenario…" edits one closed-loop run as an
// IK scenario file (ik_scenario.hpp): every constant of every method, checked by the same parser as `armlab-cli ik
// --scenario`, which runs the saved file to the same numbers (issue 14 item 4).
#include <QWidget>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "armlab/ik/ik_presets.hpp"
#include "armlab/ik/ik_solver.hpp"
#include "armlab/kinematics/kinematic_chain.hpp"
#include "armlab/scenes/chain_pose.hpp"

class QCheckBox;
class QComboBox;
class QDialog;
class QLabel;
class QPushButton;
class QSlider;
class QTableWidget;
class QPlainTextEdit;

namespace armlab::widgets {
class TimeSeriesChart;
}

namespace armlab::gui {

/// A figure's key ("smc_pd.iae_x") as words with its unit ("smc_pd: IAE of x [m·s]").
QString figureName(const std::string& key, const KinematicChain& chain);
/// The reach the 3D view is framed to while dragging the target on `chain` (a prismatic stroke counted at most as
/// long as the links), so the drag speed follows the arm's size.
double dragReach(const KinematicChain& chain);

class IkTab : public QWidget {
  Q_OBJECT
 public:
  explicit IkTab(QWidget* parent = nullptr);
  ~IkTab() override;
  /// Starts the named preset in the background (the Run button does the same).
  void runPreset(const QString& name);
  /// Parses an IK scenario's JSON text and starts its run in the background. On bad text returns false with
  /// `error` naming the key (nothing runs).
  bool runScenarioText(const QString& json, QString* error = nullptr);
  /// The scenario editor (created on first use): its text box is the QPlainTextEdit "ikScenarioText".
  QDialog* scenarioEditor();
  /// The IK tab's current scenario: the editor's text (the §3.2.1 PD-fuzzy template until it is edited). The Tune
  /// tab tunes it; setScenarioText puts a tuned one back.
  QString scenarioText();
  void setScenarioText(const QString& json);
  bool busy() const { return worker_.joinable() && !finished_; }
  const std::optional<IkPresetResult>& result() const { return result_; }

  /// Drag-target mode: on, the 3D view's left drag moves the target (MainWindow wires it).
  void setDragMode(bool on);
  bool dragMode() const { return dragChain_.has_value(); }
  /// Moves the target (scene = the chain's base frame, m) and solves for it from the previous solution.
  void setDragTarget(const Eigen::Vector3d& p_WT);
  const Eigen::Vector3d& dragTarget() const { return dragTarget_; }
  /// The last solve of drag mode (empty before the first).
  const std::optional<IkResult>& dragResult() const { return dragResult_; }
  const std::optional<KinematicChain>& dragChain() const { return dragChain_; }
  QString dragStatusText() const;
  /// The joint-solution and task-error charts (for export).
  std::vector<widgets::TimeSeriesChart*> charts() const { return {jointChart_, errorChart_}; }

 signals:
  /// The chain to draw at the replay time, and the reach for framing.
  void poseChanged(const armlab::scenes::ChainPose& pose, double reach);
  void failed(const QString& message);
  void finished();
  /// Drag mode switched on or off, and the target it starts from.
  void dragModeChanged(bool on, const Eigen::Vector3d& p_WT);
  void dragTargetChanged(const Eigen::Vector3d& p_WT);

 private:
  void showResult();
  void showRunAt(int sliderPosition);
  /// Runs `job` on the worker thread; `what` names it in the status line.
  void startRun(const QString& what, std::function<IkPresetResult()> job);
  void solveDragTarget();
  QComboBox* presets_;
  QComboBox* runs_;
  QPushButton* runButton_;
  QPushButton* scenarioButton_;
  QDialog* scenarioEditor_ = nullptr;
  QLabel* status_;
  QSlider* replay_;
  widgets::TimeSeriesChart* jointChart_;
  widgets::TimeSeriesChart* errorChart_;
  QTableWidget* figures_;
  QPlainTextEdit* notes_;
  std::thread worker_;
  std::atomic<bool> finished_{true};
  std::optional<IkPresetResult> result_;
  std::optional<KinematicChain> chain_;

  QCheckBox* dragToggle_;
  QComboBox* dragModel_;
  QComboBox* dragSolver_;
  QLabel* dragStatus_;
  std::optional<KinematicChain> dragChain_;
  std::unique_ptr<IkSolver> dragIk_;
  Vector dragQ_;  ///< the last solution: the next solve's initial guess, so a drag follows one branch
  Eigen::Vector3d dragTarget_ = Eigen::Vector3d::Zero();
  std::optional<IkResult> dragResult_;
  double dragSolveMs_ = 0;
};

}  // namespace armlab::gui
