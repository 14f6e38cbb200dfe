#pragma once
// armlab --bench SECONDS: plays the loaded comparison at the chosen speed with timed frames (the update, then the
// paint it causes delivered synchronously: TimingMode); moves a gain slider every 2 s and times how long until a
// torque chart is redrawn with samples computed with the new gain; samples the process's resident memory every
// 10 s; then writes a JSON report and quits. Each frame's paint is broken down by FrameProfiler (which widget
// painted how long, the flush to the display, layout, queued calls) when the application is a TimedApplication.
#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>
#include <vector>

#include "frame_profiler.hpp"
#include "main_window.hpp"

namespace armlab::gui {

class BenchmarkMode : public QObject {
  Q_OBJECT
 public:
  BenchmarkMode(MainWindow& window, double seconds, QString reportPath, TimingMode timing = TimingMode::NaturalFlush);
  void start();

 signals:
  void finished(int exitCode);

 private:
  void moveSlider();
  void sampleMemory();
  void finish();

  MainWindow& window_;
  double seconds_;
  QString reportPath_;
  TimingMode timing_;
  QTimer sliderTimer_, memoryTimer_, endTimer_;
  QElapsedTimer clock_;
  qint64 startEpochMs_ = 0;  ///< wall clock at start, to line frames up with system samples taken outside
  double firstPaintOnScreenMs_ = -1;  ///< the window's first paint and flush to the display, before the frames
  FrameProfiler profiler_;
  int sliderMoves_ = 0;
  std::vector<std::pair<double, double>> residentMiB_;  // (wall s, MiB)
  std::vector<std::pair<double, double>> historyMiB_;   // display history (bounded by design)
  std::vector<double> recordingMiB_;                    // the runs' full-rate recordings: the part in memory
  std::vector<double> spilledMiB_;                      // and the part spilled to disk (grows by design)
  std::vector<double> frameRecordsMiB_;                 // this benchmark's per-frame records (grow by design)
  std::vector<double> simulatedSeconds_;
};

/// Resident set size of this process (MiB) from /proc/self/statm; 0 if unavailable.
double residentMemoryMiB();

}  // namespace armlab::gui
