#pragma once
// The inverse-kinematics tab (issue 3, item 7): pick one of the chapter-3 experiments (robot + solvers +
// trajectory, ik_presets.hpp), run it off the GUI thread, then watch each solver's joint solution, task error,
// status and figures; a time slider replays the run in the 3D scene.
#include <QWidget>
#include <atomic>
#include <memory>
#include <optional>
#include <thread>

#include "armlab/ik/ik_presets.hpp"
#include "armlab/kinematics/kinematic_chain.hpp"
#include "armlab/scenes/chain_pose.hpp"

class QComboBox;
class QLabel;
class QPushButton;
class QSlider;
class QTableWidget;
class QPlainTextEdit;

namespace armlab::widgets {
class TimeSeriesChart;
}

namespace armlab::gui {

class IkTab : public QWidget {
  Q_OBJECT
 public:
  explicit IkTab(QWidget* parent = nullptr);
  ~IkTab() override;
  /// Starts the named preset in the background (the Run button does the same).
  void runPreset(const QString& name);
  bool busy() const { return worker_.joinable() && !finished_; }
  const std::optional<IkPresetResult>& result() const { return result_; }

 signals:
  /// The chain to draw at the replay time, and the reach for framing.
  void poseChanged(const armlab::scenes::ChainPose& pose, double reach);
  void failed(const QString& message);
  void finished();

 private:
  void showResult();
  void showRunAt(int sliderPosition);
  QComboBox* presets_;
  QComboBox* runs_;
  QPushButton* runButton_;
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
};

}  // namespace armlab::gui
