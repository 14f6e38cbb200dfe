#pragma once
// The window's run controls (issue 11, item 6): the toolbar (Run, Pause, Step, Reset, speed, Follow run, Ghost,
// Trail, Home view) and the status bar's run figures (simulated time, real-time factor, gain → chart latency).
// It only says what the user asked for; the window acts on it.
#include <QToolBar>

class QAction;
class QComboBox;
class QLabel;
class QStatusBar;

namespace armlab::gui {

class RunControls : public QToolBar {
  Q_OBJECT
 public:
  explicit RunControls(QWidget* parent = nullptr);

  /// Adds the run figures to `bar` (right-aligned, fixed widths).
  void addStatusLabels(QStatusBar* bar);
  /// Run is enabled while paused, Pause while playing.
  void setPlaying(bool playing);
  /// The chosen real-time factor (0: as fast as possible).
  double speed() const;
  /// Selects `factor` (adding it to the list if missing) and emits speedChanged.
  void setSpeed(double factor);
  /// Checks or unchecks Follow run without emitting followToggled.
  void setFollowChecked(bool following);
  void showTime(double simulated, double duration);
  /// While playing the real-time factor, else `stoppedText` (ready, paused, finished, stopped).
  void showRate(bool playing, double realTimeFactor, const QString& stoppedText);
  void showLatency(double milliseconds);

  QAction* playAction() const { return playAction_; }
  QAction* pauseAction() const { return pauseAction_; }

 signals:
  void playRequested();
  void pauseRequested();
  void stepRequested();
  void resetRequested();
  void speedChanged(double factor);
  void followToggled(bool following);
  void ghostToggled(bool on);
  void trailToggled(bool on);
  void homeViewRequested();

 private:
  QAction* playAction_ = nullptr;
  QAction* pauseAction_ = nullptr;
  QAction* stepAction_ = nullptr;
  QAction* followAction_ = nullptr;
  QComboBox* speedCombo_ = nullptr;
  QLabel* timeLabel_ = nullptr;
  QLabel* rateLabel_ = nullptr;
  QLabel* latencyLabel_ = nullptr;
};

}  // namespace armlab::gui
