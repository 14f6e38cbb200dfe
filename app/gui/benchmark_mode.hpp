#pragma once
// armlab --bench SECONDS: plays the loaded comparison at the chosen speed with timed frames (the update, then the
// paint it causes delivered synchronously: TimingMode); moves a gain slider every 2 s and times how long until a
// torque chart is redrawn with samples computed with the new gain; samples the process's resident memory every
// 10 s; then writes a JSON report and quits.
#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>
#include <vector>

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
  int sliderMoves_ = 0;
  std::vector<std::pair<double, double>> residentMiB_;  // (wall s, MiB)
  std::vector<std::pair<double, double>> historyMiB_;   // display history (bounded by design)
  std::vector<double> recordingMiB_;                    // the runs' full-rate recordings: the part in memory
  std::vector<double> spilledMiB_;                      // and the part spilled to disk (grows by design)
  std::vector<double> simulatedSeconds_;
};

/// Resident set size of this process (MiB) from /proc/self/statm; 0 if unavailable.
double residentMemoryMiB();

}  // namespace armlab::gui
