// Costs of one live chart update (issue 3): decimating a follow window out of the display history, replacing a
// series' points in a chart that is shown, and appending samples to the bounded history. Run with
// QT_QPA_PLATFORM=offscreen.
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QPainter>
#include <QPen>
#include <cmath>

#include "armlab/widgets/decimation.hpp"
#include "armlab/widgets/series_history.hpp"
#include "armlab/widgets/time_series_chart.hpp"

using namespace armlab::widgets;

namespace {
QApplication& application() {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "armlab_chart_bench";
  static char* argv[] = {name, nullptr};
  // Never destroyed: a static QApplication torn down after Qt's own statics crashes at exit.
  static QApplication* app = new QApplication(argc, argv);
  return *app;
}

SeriesHistory filledHistory(double seconds) {
  SeriesHistory history(8, std::size_t{1} << 15);
  double values[8];
  for (int i = 0; i < static_cast<int>(seconds * 1000); ++i) {
    const double t = i * 1e-3;
    for (int c = 0; c < 8; ++c) values[c] = std::sin((c + 1) * t) + 0.01 * std::sin(97 * t);
    history.append(t, values);
  }
  return history;
}
}  // namespace

static void BM_DecimateTenSecondWindow(benchmark::State& state) {
  const SeriesHistory history = filledHistory(30.0);
  for (auto _ : state) benchmark::DoNotOptimize(decimateMinMax(history.view(3), 20.0, 30.0, static_cast<int>(state.range(0)), 0.0));
}
BENCHMARK(BM_DecimateTenSecondWindow)->Arg(300)->Arg(1000)->Unit(benchmark::kMicrosecond);

static void BM_HistoryAppendOneSample(benchmark::State& state) {
  SeriesHistory history(8, std::size_t{1} << 15);
  double values[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  double t = 0;
  for (auto _ : state) {
    history.append(t, values);
    t += 1e-3;
  }
}
BENCHMARK(BM_HistoryAppendOneSample);

// One chart of the window: 5 series of ~2 points per column replaced and the chart repainted off-screen.
// Arguments: pen width in tenths of a pixel (16: the old 1.6 px pen, 0: cosmetic 1 px), whether the time axis
// moves every frame (1) or stays (0), and points per pixel column in tenths (20: a min/max pair everywhere).
static void BM_ChartReplaceAndPaint(benchmark::State& state) {
  application();
  const SeriesHistory history = filledHistory(30.0);
  TimeSeriesChart chart("bench", "q [rad]");
  chart.resize(400, 260);
  std::vector<SeriesStyle> styles;
  for (int c = 0; c < 5; ++c) styles.push_back({QString::number(c), QColor::fromHsv(60 * c, 200, 200), c == 4, true});
  chart.setSeries(styles);
  const double penWidth = state.range(0) / 10.0;
  const bool axisMoves = state.range(1) != 0;
  const double pointsPerColumn = state.range(2) / 10.0;
  for (int c = 0; c < 5; ++c) {
    QPen pen = chart.series(c)->pen();
    pen.setWidthF(penWidth);
    chart.series(c)->setPen(pen);
  }
  chart.show();
  QImage target(chart.size(), QImage::Format_ARGB32_Premultiplied);
  double t1 = 20.0;
  double replaceSeconds = 0, paintSeconds = 0;
  QElapsedTimer clock;
  for (auto _ : state) {
    clock.start();
    const double w1 = axisMoves ? t1 : 20.0;
    const int columns = std::max(1, static_cast<int>(chart.plotColumns() * pointsPerColumn / 2.0));
    for (int c = 0; c < 5; ++c) chart.setPoints(c, decimateMinMax(history.view(c), t1 - 10.0, t1, columns, 0.0));
    chart.setTimeRange(w1 - 10.0, w1);
    chart.fitValueAxis(-1.1, 1.1);
    QCoreApplication::sendPostedEvents(nullptr, QEvent::MetaCall);
    replaceSeconds += clock.nsecsElapsed() * 1e-9;
    clock.start();
    QPainter painter(&target);
    chart.render(&painter);
    paintSeconds += clock.nsecsElapsed() * 1e-9;
    t1 += 0.016;
    if (t1 > 30.0) t1 = 20.0;
  }
  state.counters["replace_ms"] = benchmark::Counter(1e3 * replaceSeconds / state.iterations());
  state.counters["paint_ms"] = benchmark::Counter(1e3 * paintSeconds / state.iterations());
}
BENCHMARK(BM_ChartReplaceAndPaint)
    ->ArgNames({"pen10", "axis_moves", "points_per_column10"})
    ->Args({16, 1, 20})
    ->Args({0, 1, 20})
    ->Args({16, 0, 20})
    ->Args({0, 0, 20})
    ->Args({0, 0, 10})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
