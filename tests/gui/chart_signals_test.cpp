// The charts' signals and their labels (issue 11, Build item 3 and what was seen at 1280×720), under
// QT_QPA_PLATFORM=offscreen: a chart shows any controller's internals (s, adaptive estimates, network weight norm)
// or a phase plot e vs ė; tick labels are never elided; an exported chart is named after the signal it shows; the
// Robustness tab's scatter labels its factor axis whole.
#include <gtest/gtest.h>

#include <QAbstractAxis>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QDir>
#include <QFileInfo>
#include <QFontMetricsF>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QValueAxis>
#include <QXYSeries>
#include <algorithm>
#include <cmath>
#include <set>

#include "armlab/scenario/presets.hpp"
#include "armlab/widgets/metrics_panel.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "chart_area.hpp"
#include "gui_test_support.hpp"
#include "main_window.hpp"
#include "robustness_tab.hpp"

namespace {

using armlab::gui::ChartQuantity;
using armlab::gui::MainWindow;
using armlab::test::defaultScenario;
using armlab::test::makeWindow;
using armlab::test::waitUntil;

// Chooses the entry of the signal picker `pickerName` whose text contains `text`, as the user's click does.
bool pick(MainWindow& window, const QString& pickerName, const QString& text) {
  auto* picker = window.findChild<QComboBox*>(pickerName);
  if (!picker) return false;
  const int index = picker->findText(text, Qt::MatchContains);
  if (index < 0) return false;
  picker->setCurrentIndex(index);
  emit picker->activated(index);
  return true;
}

QStringList pickerTexts(MainWindow& window, const QString& pickerName) {
  QStringList texts;
  if (auto* picker = window.findChild<QComboBox*>(pickerName))
    for (int i = 0; i < picker->count(); ++i) texts << picker->itemText(i);
  return texts;
}

void runToEnd(MainWindow& window, const armlab::Scenario& scenario) {
  ASSERT_TRUE(window.setScenario(scenario)) << window.lastError().toStdString();
  window.setSpeed(0.0);
  window.play();
  ASSERT_TRUE(waitUntil([&] {
    return window.latestTime() >= scenario.simulation.duration - 1e-9 && !window.runner().playing();
  }, 60000));
}

// The lowest and highest value curve `index` of `chart` draws (settled and live parts).
std::pair<double, double> shownRange(armlab::widgets::TimeSeriesChart* chart, int index) {
  double low = 1e300, high = -1e300;
  for (QLineSeries* part : {chart->series(index), chart->liveSeries(index)})
    for (const QPointF& p : part->points()) low = std::min(low, p.y()), high = std::max(high, p.y());
  return {low, high};
}

std::pair<double, double> columnRange(const armlab::Recording& recording, const std::string& name) {
  const int column = recording.find(name);
  if (column < 0) return {1e300, -1e300};
  const auto& values = recording.column(column).values;
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  return {*low, *high};
}

// The tick values `axis` shows (dynamic ticks from its anchor and interval, or its fixed tick count).
std::vector<double> tickValues(const QValueAxis* axis) {
  std::vector<double> ticks;
  if (axis->tickType() == QValueAxis::TicksDynamic) {
    for (double k = std::ceil((axis->min() - axis->tickAnchor()) / axis->tickInterval() - 1e-9);
         axis->tickAnchor() + k * axis->tickInterval() <= axis->max() + 1e-9 * axis->tickInterval(); ++k)
      ticks.push_back(axis->tickAnchor() + k * axis->tickInterval());
  } else {
    for (int i = 0; i < axis->tickCount(); ++i) ticks.push_back(axis->min() + i * (axis->max() - axis->min()) / (axis->tickCount() - 1));
  }
  return ticks;
}

// Whether neighbouring tick labels of `axis` (laid out along `pixels`) stand clear of each other: one tick step apart
// on screen, each label's extent along the axis (width, or height on a vertical axis) plus 2 px must fit. Qt Charts
// neither elides nor hides a horizontal label that overlaps its neighbour: "-19.5-6.386.7419.9" was four labels.
::testing::AssertionResult labelsStandClear(const QValueAxis* axis, double pixels) {
  const std::vector<double> ticks = tickValues(axis);
  if (ticks.size() < 2) return ::testing::AssertionFailure() << ticks.size() << " tick(s)";
  const double spacing = pixels * (ticks[1] - ticks[0]) / (axis->max() - axis->min());
  const QFontMetricsF metrics(axis->labelsFont());
  const QByteArray format = axis->labelFormat().toLatin1();
  QStringList labels;
  double extent = 0;
  for (double t : ticks) {
    labels << QString::asprintf(format.constData(), t);
    extent = std::max(extent, axis->orientation() == Qt::Horizontal ? metrics.horizontalAdvance(labels.back()) : metrics.height());
  }
  if (extent + 2 <= spacing) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "labels " << labels.join(" ").toStdString() << " need " << extent + 2 << " px, ticks are "
                                       << spacing << " px apart";
}

int pointCount(armlab::widgets::TimeSeriesChart* chart, int index) {
  return static_cast<int>(chart->series(index)->count() + chart->liveSeries(index)->count());
}

// Issue 11, item 3: "each controller's internals (the sliding variable s, adaptive estimates, network weights)".
// The pickers offered q, q̇, e, ė and τ only, though every recording carries the internals.
TEST(ChartSignals, AChartCanShowEachControllersInternals) {
  auto window = makeWindow();
  armlab::Scenario s = defaultScenario(1.5);
  s.initialCondition.kind = "rest";
  s.controllers = {armlab::ControllerSpec{"psmc", "", {}}, armlab::ControllerSpec{"hji_nn", "", {}},
                   armlab::ControllerSpec{"ctc", "", {}}, armlab::ControllerSpec{"rbf_ctc", "", {}}};
  runToEnd(*window, s);
  // Joint 1's pickers offer joint 1's s (and the weight norm, which belongs to no joint), not joint 2's.
  const QStringList joint1 = pickerTexts(*window, "signal:torque:1");
  EXPECT_TRUE(joint1.filter("s1 [rad/s]").size() == 1) << joint1.join(" | ").toStdString();
  EXPECT_TRUE(joint1.filter("weight_norm").size() == 1) << joint1.join(" | ").toStdString();
  EXPECT_TRUE(joint1.filter("s2 [").isEmpty()) << joint1.join(" | ").toStdString();
  EXPECT_TRUE(pickerTexts(*window, "signal:position:2").filter("s2 [rad/s]").size() == 1);

  ASSERT_TRUE(pick(*window, "signal:torque:1", "s1 [rad/s]"));
  armlab::widgets::TimeSeriesChart* chart = window->chart(ChartQuantity::Torque, 0);
  ASSERT_TRUE(waitUntil([&] { return pointCount(chart, 0) > 10 && pointCount(chart, 1) > 10; }));
  EXPECT_TRUE(chart->chart()->title().contains("s1")) << chart->chart()->title().toStdString();
  EXPECT_TRUE(chart->valueAxis()->titleText().contains("[rad/s]")) << chart->valueAxis()->titleText().toStdString();
  const std::vector<armlab::Recording> recordings = window->runner().copyRecordings();
  ASSERT_EQ(recordings.size(), 4u);
  for (int run = 0; run < 2; ++run) {  // P-SMC's s1 and the HJI law's s1, each its own
    const auto [low, high] = columnRange(recordings[static_cast<std::size_t>(run)], "s1");
    const auto [shownLow, shownHigh] = shownRange(chart, run);
    EXPECT_NEAR(shownLow, low, chart->valuePerPixel()) << "run " << run;
    EXPECT_NEAR(shownHigh, high, chart->valuePerPixel()) << "run " << run;
  }
  EXPECT_EQ(pointCount(chart, 2), 0) << "CTC has no sliding variable";
  EXPECT_EQ(pointCount(chart, 3), 0) << "nor has the RBF-compensated CTC";
  EXPECT_TRUE(chart->series(2)->name().contains("(none)")) << chart->series(2)->name().toStdString();
  // The two laws' s1 differ, so the check above tells the runs apart.
  EXPECT_GT(std::abs(columnRange(recordings[0], "s1").first - columnRange(recordings[1], "s1").first),
            2 * chart->valuePerPixel());

  ASSERT_TRUE(pick(*window, "signal:error:2", "weight_norm"));
  armlab::widgets::TimeSeriesChart* norm = window->chart(ChartQuantity::Error, 1);
  ASSERT_TRUE(waitUntil([&] { return pointCount(norm, 1) > 10 && pointCount(norm, 3) > 10; }));
  for (int run : {1, 3}) {  // the HJI law (its printed weight law leaves W at 0) and the RBF network, which learns
    const auto [low, high] = columnRange(recordings[static_cast<std::size_t>(run)], "weight_norm");
    EXPECT_NEAR(shownRange(norm, run).first, low, norm->valuePerPixel()) << "run " << run;
    EXPECT_NEAR(shownRange(norm, run).second, high, norm->valuePerPixel()) << "run " << run;
  }
  EXPECT_GT(columnRange(recordings[3], "weight_norm").second, 2 * norm->valuePerPixel()) << "the RBF weights grow";
  EXPECT_EQ(pointCount(norm, 0), 0);
  EXPECT_EQ(pointCount(norm, 2), 0);
}

// Issue 11, item 3: "a phase plot (e vs ė)": an XY chart of the joint's error against its rate, a curve per run.
TEST(ChartSignals, APhasePlotShowsTheErrorAgainstItsRate) {
  auto window = makeWindow();
  armlab::Scenario s = defaultScenario(1.5);
  s.initialCondition.kind = "rest";
  s.controllers = {armlab::ControllerSpec{"ctc", "", {}}, armlab::ControllerSpec{"smc_sat", "", {}}};
  runToEnd(*window, s);
  ASSERT_TRUE(pick(*window, "signal:error:1", "phase"));
  auto* phase = window->findChild<QChartView*>("phase:error:1");
  ASSERT_NE(phase, nullptr);
  const auto curve = [&](int run) { return qobject_cast<QXYSeries*>(phase->chart()->series().value(run)); };
  ASSERT_TRUE(waitUntil([&] { return phase->isVisible() && curve(1) && curve(1)->count() > 10; }));
  EXPECT_TRUE(window->chart(ChartQuantity::Error, 0)->isHidden()) << "the phase plot takes the time chart's place";
  const auto* x = qobject_cast<QValueAxis*>(phase->chart()->axes(Qt::Horizontal).value(0));
  const auto* y = qobject_cast<QValueAxis*>(phase->chart()->axes(Qt::Vertical).value(0));
  ASSERT_TRUE(x && y);
  EXPECT_TRUE(x->titleText().contains("e1 [rad]")) << x->titleText().toStdString();
  EXPECT_TRUE(y->titleText().contains("ė1 [rad/s]")) << y->titleText().toStdString();
  const std::vector<armlab::Recording> recordings = window->runner().copyRecordings();
  for (int run = 0; run < 2; ++run) {
    const armlab::Recording& r = recordings[static_cast<std::size_t>(run)];
    const QList<QPointF> points = curve(run)->points();
    ASSERT_FALSE(points.isEmpty());
    // Every sample of this short run is drawn (no bin merged yet), in time order, as (e, ė).
    const auto& e = r.column(r.errorColumn(0)).values;
    const auto& de = r.column(r.errorRateColumn(0)).values;
    EXPECT_DOUBLE_EQ(points.front().x(), e.front());
    EXPECT_DOUBLE_EQ(points.front().y(), de.front());
    EXPECT_DOUBLE_EQ(points.back().x(), e.back());
    EXPECT_DOUBLE_EQ(points.back().y(), de.back());
    double xLow = 1e300, xHigh = -1e300;
    for (const QPointF& p : points) xLow = std::min(xLow, p.x()), xHigh = std::max(xHigh, p.x());
    EXPECT_DOUBLE_EQ(xLow, *std::min_element(e.begin(), e.end()));
    EXPECT_DOUBLE_EQ(xHigh, *std::max_element(e.begin(), e.end()));
    // The axes hold the curve.
    EXPECT_LE(x->min(), xLow);
    EXPECT_GE(x->max(), xHigh);
  }
  // It is exported as what it shows, and the picker switches back to the time chart.
  bool exported = false;
  for (const armlab::gui::ExportableChart& c : window->exportableCharts())
    if (c.view == phase) exported = c.stem == "phase_q1";
  EXPECT_TRUE(exported);
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QString svg = dir.filePath("phase.svg");
  ASSERT_TRUE(window->exportChart(ChartQuantity::Error, 0, svg)) << window->lastError().toStdString();
  const QByteArray file = armlab::test::readAll(svg);
  EXPECT_TRUE(file.contains("phase plot")) << "the file holds the chart shown, not the time chart behind it";
  EXPECT_TRUE(file.contains("SMC (sat)")) << "with its whole legend";
  ASSERT_TRUE(pick(*window, "signal:error:1", "error e"));
  EXPECT_FALSE(window->chart(ChartQuantity::Error, 0)->isHidden());
  EXPECT_TRUE(phase->isHidden());
}

// Seen at 1280×720: the position and torque charts' tick labels came out as "…" (Qt Charts elides a label that
// does not fit the room a tick gives it: the plot's height or width over the tick count).
TEST(ChartSignals, TickLabelsAreWholeAt1280x720And1600x1000) {
  auto window = makeWindow();
  armlab::Scenario s = defaultScenario(3.0);
  s.controllers = {armlab::ControllerSpec{"ctc", "", {}}, armlab::ControllerSpec{"smc_sat", "", {}},
                   armlab::ControllerSpec{"psmc", "", {}}};
  for (const QSize size : {QSize(1280, 720), QSize(1600, 1000)}) {
    window->resize(size);
    runToEnd(*window, s);
    for (int i = 0; i < 5; ++i) QCoreApplication::processEvents();
    int checked = 0;
    for (int q = 0; q < 3; ++q)
      for (int j = 0; j < 2; ++j) {
        armlab::widgets::TimeSeriesChart* chart = window->chart(static_cast<ChartQuantity>(q), j);
        if (chart->isHidden()) continue;
        ++checked;
        const QRectF plot = chart->chart()->plotArea();
        EXPECT_TRUE(labelsStandClear(chart->valueAxis(), plot.height())) << size.width() << " " << chart->objectName().toStdString();
        EXPECT_TRUE(labelsStandClear(chart->timeAxis(), plot.width())) << size.width() << " " << chart->objectName().toStdString();
        // Still a scale to read: at least three value ticks.
        EXPECT_GE(tickValues(chart->valueAxis()).size(), 3u) << chart->objectName().toStdString() << ", plot " << plot.height() << " px";
      }
    EXPECT_EQ(checked, 6) << size.width();
    // The IAE bars' log axis: a label per decade, each the font's height (plus 2 px) from the next.
    const QLogValueAxis* iae = window->metricsPanel()->iaeAxis();
    const double plotHeight = window->metricsPanel()->barChart()->chart()->plotArea().height();
    const double decades = std::log10(iae->max() / iae->min());
    EXPECT_FALSE(iae->labelsTruncated()) << size.width();
    EXPECT_GE(plotHeight / decades, QFontMetricsF(iae->labelsFont()).height() + 2)
        << size.width() << ": " << decades << " decades on " << plotHeight << " px";
    EXPECT_GE(decades, 2.0) << "still a log scale";
  }
}

// Seen: a chart switched to ė was exported as error_q1 (the row's name), so two files could share a name and
// neither said what it held.
TEST(ChartSignals, ExportedChartsAreNamedAfterTheSignalTheyShow) {
  auto window = makeWindow();
  runToEnd(*window, defaultScenario(1.0));
  armlab::gui::ChartArea* area = window->chartArea();
  area->setSignal(ChartQuantity::Error, 0, armlab::gui::ChartSignal::ErrorRate);
  area->setSignal(ChartQuantity::Position, 1, armlab::gui::ChartSignal::Velocity);
  area->setSignal(ChartQuantity::Torque, 0, armlab::gui::ChartSignal::Position);  // a second position_q1
  QString rateStem, velocityStem;
  std::set<QString> stems;
  int dynamics = 0;
  for (const armlab::gui::ExportableChart& c : window->exportableCharts()) {
    if (c.view == window->chart(ChartQuantity::Error, 0)) rateStem = c.stem;
    if (c.view == window->chart(ChartQuantity::Position, 1)) velocityStem = c.stem;
    if (c.group == "dynamics") ++dynamics, stems.insert(c.stem);
  }
  EXPECT_EQ(rateStem, "error_rate_q1");
  EXPECT_EQ(velocityStem, "velocity_q2");
  EXPECT_EQ(static_cast<int>(stems.size()), dynamics) << "two charts would write the same file";
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  ASSERT_TRUE(window->writeReport(dir.filePath("report"))) << window->lastError().toStdString();
  for (const char* name : {"error_rate_q1.png", "velocity_q2.svg", "torque_q2.png"})
    EXPECT_TRUE(QFileInfo::exists(QDir(dir.filePath("report")).filePath(name))) << name;
}

// Seen at 1280×720: the Robustness tab's scatter cut its factor axis' tick labels.
TEST(ChartSignals, RobustnessScatterLabelsItsFactorAxisWhole) {
  auto window = makeWindow();
  window->resize(1280, 720);
  armlab::Scenario scenario = armlab::loadPreset("s4_6_2_noise");
  scenario.simulation.duration = 0.3;
  ASSERT_TRUE(window->setScenario(scenario));
  auto* tab = window->findChild<armlab::gui::RobustnessTab*>();
  ASSERT_NE(tab, nullptr);
  auto* tabs = window->findChild<QTabWidget*>();
  ASSERT_NE(tabs, nullptr);
  for (int i = 0; i < tabs->count(); ++i)
    if (tabs->widget(i)->isAncestorOf(tab)) tabs->setCurrentIndex(i);
  ASSERT_TRUE(tab->isVisible());
  tab->selectSweep(0);
  tab->findChild<QSpinBox*>("robustnessDraws")->setValue(12);
  QSignalSpy finished(tab, &armlab::gui::RobustnessTab::finished);
  ASSERT_TRUE(tab->run());
  ASSERT_TRUE(finished.wait(120000));
  for (int i = 0; i < 5; ++i) QCoreApplication::processEvents();
  auto* scatter = window->findChild<QChartView*>("robustnessScatter");
  ASSERT_NE(scatter, nullptr);
  int axes = 0;
  for (QAbstractAxis* axis : scatter->chart()->axes()) {
    ++axes;
    EXPECT_FALSE(axis->labelsTruncated()) << (axis->orientation() == Qt::Horizontal ? "factor" : "metric") << " axis, plot "
                                          << scatter->chart()->plotArea().width() << " px wide";
  }
  EXPECT_EQ(axes, 2);
  // Qt Charts does not elide a horizontal axis' labels that overlap: "-19.5-6.386.7419.9" was four labels run together.
  auto* factor = qobject_cast<QValueAxis*>(scatter->chart()->axes(Qt::Horizontal).value(0));
  auto* metric = qobject_cast<QValueAxis*>(scatter->chart()->axes(Qt::Vertical).value(0));
  ASSERT_TRUE(factor && metric);
  EXPECT_TRUE(labelsStandClear(factor, scatter->chart()->plotArea().width()));
  EXPECT_TRUE(labelsStandClear(metric, scatter->chart()->plotArea().height()));
}

}  // namespace
