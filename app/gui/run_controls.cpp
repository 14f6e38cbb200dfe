#include "run_controls.hpp"

#include <QAction>
#include <QComboBox>
#include <QLabel>
#include <QStatusBar>
#include <QStyle>

namespace armlab::gui {

RunControls::RunControls(QWidget* parent) : QToolBar(tr("Run"), parent) {
  setObjectName("runControls");
  setMovable(false);
  // The style's media icons beside the words: "⏸" (U+23F8) is missing from the usual fonts and showed as a box.
  setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  playAction_ = addAction(style()->standardIcon(QStyle::SP_MediaPlay), tr("Run"), this, &RunControls::playRequested);
  playAction_->setShortcut(Qt::Key_Space);
  playAction_->setToolTip(tr("Run (Space)"));
  pauseAction_ = addAction(style()->standardIcon(QStyle::SP_MediaPause), tr("Pause"), this, &RunControls::pauseRequested);
  stepAction_ = addAction(style()->standardIcon(QStyle::SP_MediaSkipForward), tr("Step"), this, &RunControls::stepRequested);
  stepAction_->setToolTip(tr("One output step of every run"));
  QAction* reset = addAction(style()->standardIcon(QStyle::SP_BrowserReload), tr("Reset"), this, &RunControls::resetRequested);
  reset->setObjectName("reset");
  reset->setToolTip(tr("Reset: every run back to t = 0 with the gains as they are now (tuned gains are kept; "
                       "each controller's Restore defaults in the gain panel brings back its defaults)"));
  addSeparator();
  addWidget(new QLabel(tr(" Speed ")));
  speedCombo_ = new QComboBox;
  speedCombo_->setObjectName("speed");
  for (double s : {0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0}) speedCombo_->addItem(QStringLiteral("%1×").arg(s), s);
  speedCombo_->addItem(tr("as fast as possible"), 0.0);
  speedCombo_->setCurrentIndex(4);
  connect(speedCombo_, &QComboBox::currentIndexChanged, this, [this] { emit speedChanged(speed()); });
  addWidget(speedCombo_);
  addSeparator();
  followAction_ = addAction(tr("Follow run"));
  followAction_->setCheckable(true);
  followAction_->setChecked(true);
  followAction_->setToolTip(tr("Charts follow the last 10 s; drag a rectangle or use the wheel to zoom, the right button to pan, double-click to follow again"));
  connect(followAction_, &QAction::toggled, this, &RunControls::followToggled);
  QAction* ghost = addAction(tr("Ghost"));
  ghost->setCheckable(true);
  ghost->setChecked(true);
  ghost->setToolTip(tr("Show the desired pose as a translucent ghost"));
  connect(ghost, &QAction::toggled, this, &RunControls::ghostToggled);
  QAction* trail = addAction(tr("Trail"));
  trail->setCheckable(true);
  trail->setChecked(true);
  connect(trail, &QAction::toggled, this, &RunControls::trailToggled);
  addAction(tr("Home view"), this, &RunControls::homeViewRequested);
}

void RunControls::addStatusLabels(QStatusBar* bar) {
  timeLabel_ = new QLabel;
  rateLabel_ = new QLabel;
  latencyLabel_ = new QLabel;
  // Each fixed to its widest text: a label whose size can change asks its layout to run again at every new text
  // (the time and rate at 10 Hz, the latency at each gain change), re-laying out and repainting the status bar.
  const auto fixToWidest = [](QLabel* label, const QString& widest) {
    label->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    label->setText(widest);
    label->setFixedSize(label->sizeHint());
    label->clear();
  };
  fixToWidest(timeLabel_, tr("t = 88888.888 s / 88888.8 s"));
  fixToWidest(rateLabel_, tr("real-time factor 888.88×"));
  fixToWidest(latencyLabel_, tr("gain → chart 88888 ms"));
  bar->addPermanentWidget(latencyLabel_);
  bar->addPermanentWidget(rateLabel_);
  bar->addPermanentWidget(timeLabel_);
}

void RunControls::setPlaying(bool playing) {
  playAction_->setEnabled(!playing);
  pauseAction_->setEnabled(playing);
}

double RunControls::speed() const { return speedCombo_->currentData().toDouble(); }

void RunControls::setSpeed(double factor) {
  int index = speedCombo_->findData(factor);
  if (index < 0) {
    speedCombo_->addItem(factor > 0 ? QStringLiteral("%1×").arg(factor) : tr("as fast as possible"), factor);
    index = speedCombo_->count() - 1;
  }
  if (index == speedCombo_->currentIndex()) emit speedChanged(factor);
  speedCombo_->setCurrentIndex(index);
}

void RunControls::setFollowChecked(bool following) {
  const QSignalBlocker block(followAction_);
  followAction_->setChecked(following);
}

void RunControls::showTime(double simulated, double duration) {
  timeLabel_->setText(tr("t = %1 s / %2 s").arg(simulated, 0, 'f', 3).arg(duration, 0, 'f', 1));
}

void RunControls::showRate(bool playing, double realTimeFactor, const QString& stoppedText) {
  rateLabel_->setText(playing ? tr("real-time factor %1×").arg(realTimeFactor, 0, 'f', 2) : stoppedText);
}

void RunControls::showLatency(double milliseconds) {
  latencyLabel_->setText(tr("gain → chart %1 ms").arg(milliseconds, 0, 'f', 0));
}

}  // namespace armlab::gui
