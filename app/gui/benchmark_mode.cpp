#include "benchmark_mode.hpp"

#include <QCoreApplication>
#include <QDateTime>
#include <QElapsedTimer>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>
#include <QSlider>
#include <QWindow>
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
  // The window's first paint on the display is start-up, not streaming: the X server maps the window and takes
  // its first full image (under Xvfb 35–80 ms, nearly all of it a wait in that first flush, docs/gui-engineering.md). It is
  // done and timed here, once the window is exposed, and reported on its own (`first_paint_on_screen_ms`); the
  // frames are timed from the first streaming frame on.
  {
    QElapsedTimer firstPaint;
    firstPaint.start();
    while (!(window_.windowHandle() && window_.windowHandle()->isExposed()) && firstPaint.elapsed() < 5000)
      QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    firstPaint.restart();
    window_.repaint();  // paints and flushes to the display at once
    firstPaintOnScreenMs_ = firstPaint.nsecsElapsed() * 1e-6;
  }
  window_.setTimingMode(timing_);
  // The paint breakdown needs the TimedApplication of main.cpp; under another QApplication the parts stay zero.
  profiler_.install();
  window_.setFrameProfiler(&profiler_);
  clock_.start();
  startEpochMs_ = QDateTime::currentMSecsSinceEpoch();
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
  // The benchmark's own per-frame records grow with the run (~0.5 KB a frame with the paint breakdown, 17 MiB
  // over 600 s): in the resident set, so reported beside it.
  const FrameTimings& t = window_.timings();
  std::size_t records = (t.update.capacity() + t.paint.capacity() + t.total.capacity() + t.interval.capacity() +
                         t.scenePaint.capacity() + t.sliderToChart.capacity()) * sizeof(double) +
                        t.detail.capacity() * sizeof(FrameDetail);
  for (const FrameDetail& d : t.detail) records += d.paintParts.capacity() * sizeof(double);
  frameRecordsMiB_.push_back(static_cast<double>(records) / (1024.0 * 1024.0));
}

void BenchmarkMode::finish() {
  sampleMemory();
  window_.pause();
  window_.setFrameProfiler(nullptr);
  profiler_.uninstall();
  const FrameTimings& t = window_.timings();
  QJsonObject report;
  report["timing"] = timing_ == TimingMode::FullRepaint ? "full_repaint" : "natural_flush";
  report["wall_seconds"] = clock_.elapsed() / 1000.0;
  report["start_epoch_ms"] = static_cast<double>(startEpochMs_);
  report["simulated_seconds"] = window_.latestTime();
  report["controllers"] = window_.controllerCount();
  report["first_paint_on_screen_ms"] = firstPaintOnScreenMs_;
  report["frame_update"] = summary(t.update, 16.0);
  report["frame_paint"] = summary(t.paint, 16.0);
  report["frame_total"] = summary(t.total, 16.0);
  report["frame_interval"] = summary(t.interval, 17.0);
  {
    // Start-up apart from streaming: the first frames paint the whole window and warm Qt's and OSG's caches. Every
    // frame stays in the figures above; this one adds those that start after the first second.
    std::vector<double> streaming;
    for (std::size_t i = 0; i < t.total.size() && i < t.detail.size(); ++i)
      if (t.detail[i].startMs >= 1000.0) streaming.push_back(t.total[i]);
    report["frame_total_streaming_after_1s"] = summary(streaming, 16.0);
  }
  const QStringList partNames = profiler_.partNames();
  {
    // Where the paint time goes: per part, the distribution over frames and the share of all paint time.
    QJsonObject parts;
    double allPaint = 0;
    for (double p : t.paint) allPaint += p;
    for (int part = 0; part < partNames.size(); ++part) {
      std::vector<double> values;
      double sum = 0;
      for (const FrameDetail& d : t.detail)
        if (part < static_cast<int>(d.paintParts.size())) values.push_back(d.paintParts[static_cast<std::size_t>(part)]), sum += values.back();
      QJsonObject o = summary(values, 16.0);
      o["share_of_paint"] = allPaint > 0 ? sum / allPaint : 0.0;
      parts[partNames[part]] = o;
    }
    report["paint_parts"] = parts;
  }
  const auto detailOf = [&](std::size_t i) {
    QJsonObject o{{"frame", static_cast<int>(i)}, {"update_ms", t.update[i]}, {"paint_ms", t.paint[i]}};
    if (i >= t.detail.size()) return o;
    const FrameDetail& d = t.detail[i];
    o["start_s"] = d.startMs / 1000.0;
    o["charts_update_ms"] = d.chartsMs;
    o["iae_update_ms"] = d.iaeMs;
    o["scene_update_ms"] = d.sceneMs;
    if (i < t.scenePaint.size()) o["osg_frame_ms"] = t.scenePaint[i];
    o["thread_cpu_ms"] = d.threadCpuMs;
    o["voluntary_switches"] = static_cast<int>(d.voluntarySwitches);
    o["involuntary_switches"] = static_cast<int>(d.involuntarySwitches);
    o["settled_charts"] = d.settledCharts;
    o["value_axis_fits"] = d.valueAxisFits;
    o["iae_table_changed"] = d.iaeTableChanged;
    o["iae_axis_changed"] = d.iaeAxisChanged;
    o["status_text_changed"] = d.statusTextChanged;
    QJsonObject parts;
    for (int part = 0; part < partNames.size() && part < static_cast<int>(d.paintParts.size()); ++part)
      if (d.paintParts[static_cast<std::size_t>(part)] >= 0.05) parts[partNames[part]] = d.paintParts[static_cast<std::size_t>(part)];
    o["paint_parts_ms"] = parts;
    return o;
  };
  if (qEnvironmentVariableIsSet("ARMLAB_BENCH_FRAMES_CSV")) {
    // Every frame, for looking at the frame time over the run and at what the slow ones did.
    std::ofstream frames(qEnvironmentVariable("ARMLAB_BENCH_FRAMES_CSV").toStdString());
    frames << "frame,start_ms,update_ms,paint_ms,interval_ms,charts_update_ms,iae_update_ms,scene_update_ms,osg_frame_ms,"
              "thread_cpu_ms,voluntary_switches,involuntary_switches,settled_charts,value_axis_fits,iae_table_changed,"
              "iae_axis_changed,iae_bars_replaced,status_text_changed,trail_points";
    for (const QString& name : partNames) frames << ",paint_" << name.toStdString() << "_ms";
    frames << '\n';
    for (std::size_t i = 0; i < t.total.size(); ++i) {
      frames << i << ',' << (i < t.detail.size() ? t.detail[i].startMs : 0.0) << ',' << t.update[i] << ',' << t.paint[i] << ','
             << (i > 0 && i - 1 < t.interval.size() ? t.interval[i - 1] : 0.0);
      const FrameDetail d = i < t.detail.size() ? t.detail[i] : FrameDetail{};
      frames << ',' << d.chartsMs << ',' << d.iaeMs << ',' << d.sceneMs << ',' << (i < t.scenePaint.size() ? t.scenePaint[i] : 0.0)
             << ',' << d.threadCpuMs << ',' << d.voluntarySwitches << ',' << d.involuntarySwitches << ','
             << d.settledCharts.toStdString() << ',' << d.valueAxisFits.toStdString() << ',' << d.iaeTableChanged << ','
             << d.iaeAxisChanged << ',' << d.iaeBarsReplaced << ',' << d.statusTextChanged << ',' << d.trailPoints;
      for (int part = 0; part < partNames.size(); ++part)
        frames << ',' << (part < static_cast<int>(d.paintParts.size()) ? d.paintParts[static_cast<std::size_t>(part)] : 0.0);
      frames << '\n';
    }
  }
  {
    // The slowest frames, to tell a start-up frame or a load spike from a pattern.
    std::vector<std::size_t> order(t.total.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const std::size_t shown = std::min<std::size_t>(order.size(), 12);
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(shown), order.end(),
                      [&](std::size_t a, std::size_t b) { return t.total[a] > t.total[b]; });
    QJsonArray slowest;
    for (std::size_t i = 0; i < shown; ++i) slowest.append(detailOf(order[i]));
    report["slowest_frames"] = slowest;
  }
  {
    // The render thread's scene frame (scene changes, OSG frame, read-back), over the GUI frames in which one had
    // finished since the previous GUI frame.
    std::vector<double> rendered;
    for (double ms : t.scenePaint)
      if (ms > 0) rendered.push_back(ms);
    report["scene_paintGL"] = summary(rendered, 16.0);
  }
  report["slider_to_torque_chart"] = summary(t.sliderToChart, 100.0);
  report["frames_per_second"] = static_cast<double>(t.total.size()) / std::max(1e-9, clock_.elapsed() / 1000.0);
  QJsonArray memory;
  for (std::size_t i = 0; i < residentMiB_.size(); ++i)
    memory.append(QJsonObject{{"wall_s", residentMiB_[i].first}, {"resident_MiB", residentMiB_[i].second},
                              {"display_history_MiB", historyMiB_[i].second},
                              {"recordings_in_memory_MiB", recordingMiB_[i]},
                              {"recordings_spilled_to_disk_MiB", spilledMiB_[i]},
                              {"bench_frame_records_MiB", frameRecordsMiB_[i]},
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
