#include "benchmark_mode.hpp"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>
#include <QSlider>
#include <algorithm>
#include <fstream>
#include <iostream>
#include <unistd.h>

#include "armlab/widgets/gain_panel.hpp"
#include "main_window.hpp"

namespace armlab::gui {

double residentMemoryMiB() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  if (!(statm >> pages >> resident)) return 0.0;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

namespace {
QJsonObject summary(std::vector<double> values, double threshold) {
  QJsonObject o;
  o["count"] = static_cast<int>(values.size());
  if (values.empty()) return o;
  std::sort(values.begin(), values.end());
  const auto at = [&](double p) { return values[std::min(values.size() - 1, static_cast<std::size_t>(p * (values.size() - 1)))]; };
  o["median_ms"] = at(0.5);
  o["p95_ms"] = at(0.95);
  o["p99_ms"] = at(0.99);
  o["max_ms"] = values.back();
  o["over_threshold"] = static_cast<int>(std::count_if(values.begin(), values.end(), [&](double v) { return v > threshold; }));
  o["threshold_ms"] = threshold;
  return o;
}
}  // namespace

BenchmarkMode::BenchmarkMode(MainWindow& window, double seconds, QString reportPath, TimingMode timing)
    : QObject(&window), window_(window), seconds_(seconds), reportPath_(std::move(reportPath)), timing_(timing) {
  sliderTimer_.setInterval(2000);
  memoryTimer_.setInterval(10000);
  endTimer_.setSingleShot(true);
  connect(&sliderTimer_, &QTimer::timeout, this, &BenchmarkMode::moveSlider);
  connect(&memoryTimer_, &QTimer::timeout, this, &BenchmarkMode::sampleMemory);
  connect(&endTimer_, &QTimer::timeout, this, &BenchmarkMode::finish);
}

void BenchmarkMode::start() {
  window_.setTimingMode(timing_);
  clock_.start();
  sampleMemory();
  window_.play();
  sliderTimer_.start();
  memoryTimer_.start();
  endTimer_.start(static_cast<int>(seconds_ * 1000));
}

void BenchmarkMode::moveSlider() {
  // The first gain of the first controller, alternately up and down by a tenth of its range.
  widgets::GainPanel* gains = window_.gainPanel();
  if (gains->count() == 0) return;
  const auto sliders = gains->widget(0)->findChildren<QSlider*>();
  if (sliders.isEmpty()) return;
  QSlider* slider = sliders.front();
  slider->setValue(slider->value() + ((sliderMoves_++ % 2) ? -100 : 100));
}

void BenchmarkMode::sampleMemory() {
  const double wall = clock_.elapsed() / 1000.0;
  residentMiB_.emplace_back(wall, residentMemoryMiB());
  double history = 0;
  for (int c = 0; c < window_.controllerCount(); ++c) history += window_.history(c).memoryBytes();
  historyMiB_.emplace_back(wall, history / (1024.0 * 1024.0));
  simulatedSeconds_.push_back(window_.latestTime());
  recordingMiB_.push_back(static_cast<double>(window_.recordingBytes()) / (1024.0 * 1024.0));
  spilledMiB_.push_back(static_cast<double>(window_.spilledRecordingBytes()) / (1024.0 * 1024.0));
}

void BenchmarkMode::finish() {
  sampleMemory();
  window_.pause();
  const FrameTimings& t = window_.timings();
  QJsonObject report;
  report["timing"] = timing_ == TimingMode::FullRepaint ? "full_repaint" : "natural_flush";
  report["wall_seconds"] = clock_.elapsed() / 1000.0;
  report["simulated_seconds"] = window_.latestTime();
  report["controllers"] = window_.controllerCount();
  report["frame_update"] = summary(t.update, 16.0);
  report["frame_paint"] = summary(t.paint, 16.0);
  report["frame_total"] = summary(t.total, 16.0);
  report["frame_interval"] = summary(t.interval, 17.0);
  if (qEnvironmentVariableIsSet("ARMLAB_BENCH_FRAMES_CSV")) {
    // Every frame (update, paint, interval in ms), for looking at the frame time over the run.
    std::ofstream frames(qEnvironmentVariable("ARMLAB_BENCH_FRAMES_CSV").toStdString());
    frames << "frame,update_ms,paint_ms,interval_ms\n";
    for (std::size_t i = 0; i < t.total.size(); ++i)
      frames << i << ',' << t.update[i] << ',' << t.paint[i] << ',' << (i > 0 && i - 1 < t.interval.size() ? t.interval[i - 1] : 0.0) << '\n';
  }
  {
    // The slowest frames, to tell a start-up frame or a load spike from a pattern.
    std::vector<std::size_t> order(t.total.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const std::size_t shown = std::min<std::size_t>(order.size(), 12);
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(shown), order.end(),
                      [&](std::size_t a, std::size_t b) { return t.total[a] > t.total[b]; });
    QJsonArray slowest;
    for (std::size_t i = 0; i < shown; ++i)
      slowest.append(QJsonObject{{"frame", static_cast<int>(order[i])}, {"update_ms", t.update[order[i]]},
                                 {"paint_ms", t.paint[order[i]]}});
    report["slowest_frames"] = slowest;
  }
  report["scene_paintGL"] = summary(t.scenePaint, 16.0);
  report["slider_to_torque_chart"] = summary(t.sliderToChart, 100.0);
  report["frames_per_second"] = static_cast<double>(t.total.size()) / std::max(1e-9, clock_.elapsed() / 1000.0);
  QJsonArray memory;
  for (std::size_t i = 0; i < residentMiB_.size(); ++i)
    memory.append(QJsonObject{{"wall_s", residentMiB_[i].first}, {"resident_MiB", residentMiB_[i].second},
                              {"display_history_MiB", historyMiB_[i].second},
                              {"recordings_in_memory_MiB", recordingMiB_[i]},
                              {"recordings_spilled_to_disk_MiB", spilledMiB_[i]},
                              {"simulated_s", simulatedSeconds_[i]}});
  report["memory"] = memory;
  const QByteArray json = QJsonDocument(report).toJson();
  std::cout << json.toStdString();
  if (!reportPath_.isEmpty()) {
    QSaveFile file(reportPath_);
    if (!file.open(QIODevice::WriteOnly) || file.write(json) < 0 || !file.commit()) {
      std::cerr << "armlab: cannot write " << reportPath_.toStdString() << "\n";
      emit finished(1);
      return;
    }
  }
  emit finished(0);
}

}  // namespace armlab::gui
