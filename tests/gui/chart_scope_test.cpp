// Scope tools of TimeSeriesChart (issue 11, item 4): hover readout and data cursor, legend toggles, y-fit to the
// zoomed range, robust autoscale, 1-2-5 ticks with readable labels, the desired line on top, colours by controller.
#include <gtest/gtest.h>

#include <QImage>
#include <QLabel>
#include <QLegendMarker>
#include <QStatusBar>
#include <QTableWidget>
#include <QTest>
#include <QValueAxis>
#include <cmath>

#include "armlab/widgets/chart_style.hpp"
#include "armlab/widgets/metrics_panel.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "gui_test_support.hpp"

using armlab::widgets::TimeSeriesChart;

namespace {

QList<QPointF> line(double slope, double t0, double t1, int n, double spikeHeight = 0.0) {
  QList<QPointF> points;
  for (int i = 0; i < n; ++i) {
    const double t = t0 + (t1 - t0) * i / (n - 1);
    points.append({t, slope * t + (i < 2 ? spikeHeight : 0.0)});
  }
  return points;
}

// A shown 600×400 chart with curves "a" (y = t) and "b" (y = 2t) over 0…10 s.
std::unique_ptr<TimeSeriesChart> twoLines() {
  armlab::test::application();
  auto chart = std::make_unique<TimeSeriesChart>("test", "y [1]");
  chart->setSeries({{"a", Qt::blue}, {"b", Qt::red}});
  chart->setFollowing(false);
  chart->setTimeRange(0, 10);
  chart->setPoints(0, line(1.0, 0, 10, 1001));
  chart->setPoints(1, line(2.0, 0, 10, 1001));
  chart->resize(600, 400);
  chart->show();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(chart.get()));
  chart->fitValueAxis();
  QCoreApplication::processEvents();
  return chart;
}

// The view position of time t at the plot's middle height.
QPoint plotPoint(const TimeSeriesChart& chart, double t) {
  const QRectF plot = chart.chart()->plotArea();
  const double x = plot.left() + (t - chart.timeAxis()->min()) / (chart.timeAxis()->max() - chart.timeAxis()->min()) * plot.width();
  return chart.mapFromScene(chart.chart()->mapToScene(QPointF(x, plot.center().y())));
}

bool isOneTwoFive(double step) {
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  return std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 5) < 1e-9;
}

}  // namespace

TEST(ChartScope, HoverShowsEveryCurvesValueAtTheMouseTime) {
  auto chart = twoLines();
  QTest::mouseMove(chart->viewport(), plotPoint(*chart, 4.0));
  ASSERT_TRUE(chart->hoverTime().has_value()) << "no hover readout over the plot";
  const double pixel = 10.0 / chart->chart()->plotArea().width();
  EXPECT_NEAR(*chart->hoverTime(), 4.0, 1.5 * pixel);
  const auto values = chart->valuesAt(4.0);
  ASSERT_EQ(values.size(), 2u);
  EXPECT_NEAR(*values[0], 4.0, 1e-9);
  EXPECT_NEAR(*values[1], 8.0, 1e-9);
  const QString text = chart->readoutText(*chart->hoverTime());
  EXPECT_TRUE(text.contains("a: ") && text.contains("b: ") && text.startsWith("t = ")) << text.toStdString();
  // Outside the plot (on the axis labels) there is none.
  QTest::mouseMove(chart->viewport(), QPoint(2, 2));
  EXPECT_FALSE(chart->hoverTime().has_value());
}

TEST(ChartScope, AClickPinsADataCursorAndEscapeRemovesIt) {
  auto chart = twoLines();
  EXPECT_FALSE(chart->cursorTime().has_value());
  QTest::mouseClick(chart->viewport(), Qt::LeftButton, {}, plotPoint(*chart, 7.0));
  ASSERT_TRUE(chart->cursorTime().has_value());
  EXPECT_NEAR(*chart->cursorTime(), 7.0, 0.05);
  EXPECT_TRUE(chart->following() == false) << "a click is not a zoom: following is unchanged";
  QTest::keyClick(chart.get(), Qt::Key_Escape);
  EXPECT_FALSE(chart->cursorTime().has_value());
}

TEST(ChartScope, LegendClickHidesAndShowsACurveAndTheFitFollows) {
  auto chart = twoLines();
  chart->fitValueAxisToVisible();
  EXPECT_GE(chart->valueAxis()->max(), 20.0);
  const QList<QLegendMarker*> markers = chart->chart()->legend()->markers(chart->series(1));
  ASSERT_EQ(markers.size(), 1);
  emit markers.front()->clicked();  // what QLegend does on a click on the entry
  EXPECT_FALSE(chart->curveVisible(1));
  EXPECT_FALSE(chart->series(1)->isVisible());
  EXPECT_FALSE(chart->liveSeries(1)->isVisible());
  EXPECT_TRUE(markers.front()->isVisible()) << "the entry must stay, to be clicked again";
  EXPECT_FALSE(chart->valuesAt(5.0)[1].has_value());
  chart->fitValueAxisToVisible();
  EXPECT_LT(chart->valueAxis()->max(), 15.0) << "the hidden curve still rules the axis";
  emit markers.front()->clicked();
  EXPECT_TRUE(chart->curveVisible(1));
}

TEST(ChartScope, YFitsTheZoomedTimeRange) {
  auto chart = twoLines();
  chart->setTimeRange(2.0, 3.0);
  chart->fitValueAxisToVisible();
  // y = t and 2t over 2…3 s span 2…6: the axis hugs that, not 0…20.
  EXPECT_LE(chart->valueAxis()->min(), 2.0);
  EXPECT_GE(chart->valueAxis()->max(), 6.0);
  EXPECT_GT(chart->valueAxis()->min(), 0.5);
  EXPECT_LT(chart->valueAxis()->max(), 8.0);
}

// The torque's first-instant spike does not flatten the rest; "show all" brings it back.
TEST(ChartScope, RobustAutoscaleLeavesABriefSpikeOffTheAxis) {
  armlab::test::application();
  TimeSeriesChart chart("torque", "τ [N·m]");
  chart.setSeries({{"CTC", Qt::blue}});
  chart.setFollowing(false);
  chart.setTimeRange(0, 10);
  QList<QPointF> torque;
  for (int i = 0; i <= 1200; ++i) {
    const double t = 10.0 * i / 1200;
    torque.append({t, (i < 3 ? 2000.0 : 0.0) + 20.0 * std::sin(t)});
  }
  chart.setPoints(0, torque);
  chart.fitValueAxis();
  EXPECT_TRUE(chart.spikeClipped());
  EXPECT_GE(chart.valueAxis()->max(), 20.0) << "the sine's peaks are cut";
  EXPECT_LT(chart.valueAxis()->max(), 60.0) << "the spike flattens the rest";
  chart.setRobustAutoscale(false);
  chart.fitValueAxisToVisible();
  EXPECT_GE(chart.valueAxis()->max(), 2000.0);
  EXPECT_FALSE(chart.spikeClipped());
  // A plain sine (no spike) is never cut: its peaks fill many columns.
  chart.setRobustAutoscale(true);
  double low = 0, high = 0;
  std::vector<double> sine;
  for (int i = 0; i <= 1200; ++i) sine.push_back(std::sin(10.0 * i / 1200));
  EXPECT_FALSE(chart.robustRange(sine, low, high));
  EXPECT_NEAR(high, 1.0, 1e-3);
  EXPECT_NEAR(low, -1.0, 1e-3);
}

// Ticks at 1-2-5 steps for any range, a zoom's too, labelled without runs of zeros ("0.000000100", "10000000.0").
TEST(ChartScope, TicksAreOneTwoFiveStepsWithReadableLabels) {
  armlab::test::application();
  TimeSeriesChart chart("t", "v");
  const std::vector<std::pair<double, double>> ranges{{0.02, 1.32}, {0, 10}, {1e-7, 4.2e-7}, {0, 1.2e7},
                                                      {-3.3e-3, 2.1e-3}, {-250, 310}, {0.08, 1.24}, {99990, 100010}};
  for (const auto& [min, max] : ranges) {
    chart.valueAxis()->setRange(min, max);
    const QValueAxis* axis = chart.valueAxis();
    EXPECT_EQ(axis->tickType(), QValueAxis::TicksDynamic);
    EXPECT_EQ(axis->tickAnchor(), 0.0);
    const double step = axis->tickInterval();
    EXPECT_TRUE(isOneTwoFive(step)) << step << " for [" << min << ", " << max << "]";
    const int intervals = static_cast<int>(std::floor((max - min) / step));
    EXPECT_GE(intervals, 2);
    EXPECT_LE(intervals, 12);
    const QByteArray format = axis->labelFormat().toLatin1();
    QStringList labels;
    for (double tick = std::ceil(min / step) * step; tick <= max; tick += step) {
      const QString label = QString::asprintf(format.constData(), tick);
      EXPECT_LE(label.size(), 9) << label.toStdString() << " (" << format.constData() << ")";
      EXPECT_FALSE(label.contains("0.00000") || label.contains("00000.")) << label.toStdString();
      labels << label;
    }
    const int ticks = static_cast<int>(labels.size());
    labels.removeDuplicates();
    EXPECT_EQ(static_cast<int>(labels.size()), ticks) << "ticks share a label: " << labels.join(' ').toStdString();
  }
  // The time axis too: 0…10 s ticks every 2 s (it was 2.5).
  chart.setTimeRange(0, 10);
  EXPECT_EQ(chart.timeAxis()->tickInterval(), 2.0);
}

// The desired line (dashed, last in the legend) is drawn over a run that tracks it exactly.
TEST(ChartScope, DesiredDashedLineIsDrawnOverAPerfectTracker) {
  armlab::test::application();
  TimeSeriesChart chart("position", "q [rad]");
  chart.setSeries({{"CTC", QColor(0, 0, 255)}, {"desired", armlab::widgets::desiredColour(), true}});
  chart.setFollowing(false);
  chart.setTimeRange(0, 10);
  const QList<QPointF> same = line(0.1, 0, 10, 800);
  chart.setPoints(0, same);
  chart.setPoints(1, same);
  chart.resize(600, 400);
  chart.fitValueAxis();
  const QImage image = chart.grab().toImage();
  int dark = 0, blue = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QColor c = image.pixelColor(x, y);
      if (c.blue() > 200 && c.red() < 80 && c.green() < 80) ++blue;
      if (c.red() < 50 && c.green() < 50 && c.blue() < 50) ++dark;
    }
  EXPECT_GT(dark, 150) << "the desired line is hidden";
  EXPECT_GT(blue, 100) << "the dashes should let the run show between them";
}

// A controller keeps its colour wherever it is in the list (it changed with the position).
TEST(ChartScope, ControllerColoursFollowTheControllerNotItsPlace) {
  auto window = armlab::test::makeWindow();
  armlab::Scenario s = armlab::test::defaultScenario(1.0);
  s.controllers = {armlab::ControllerSpec{"ctc", "", {}}, armlab::ControllerSpec{"smc_sat", "", {}}};
  ASSERT_TRUE(window->setScenario(s));
  const QColor ctcFirst = window->chart(armlab::gui::ChartQuantity::Torque, 0)->series(0)->pen().color();
  std::swap(s.controllers[0], s.controllers[1]);
  ASSERT_TRUE(window->setScenario(s));
  const QColor ctcSecond = window->chart(armlab::gui::ChartQuantity::Torque, 0)->series(1)->pen().color();
  EXPECT_EQ(ctcFirst, ctcSecond);
  EXPECT_EQ(ctcFirst, armlab::widgets::controllerColour("ctc"));
  // Two runs of one kind are told apart.
  EXPECT_NE(armlab::widgets::controllerColour("smc_sat", 0), armlab::widgets::controllerColour("smc_sat", 1));
}

// The run's state where the charts are read: the IAE table said "running" while paused, and the status bar said
// "paused" for a run that had finished.
TEST(RunStateCues, PausedRunsSayPausedAndFinishedRunsSayFinished) {
  auto window = armlab::test::makeWindow();
  ASSERT_TRUE(window->setScenario(armlab::test::defaultScenario(60.0)));
  QTableWidget* table = window->metricsPanel()->table();
  const auto statusOf = [&](int run) { return table->item(run, 1) ? table->item(run, 1)->text() : QString(); };
  EXPECT_EQ(statusOf(0), "ready");
  window->setSpeed(1.0);
  window->play();
  ASSERT_TRUE(armlab::test::waitUntil([&] { return window->latestTime() > 0.2; }));
  EXPECT_EQ(statusOf(0), "running");
  window->pause();
  ASSERT_TRUE(armlab::test::waitUntil([&] { return !window->runner().playing(); }));
  QCoreApplication::processEvents();
  EXPECT_EQ(statusOf(0), "paused");
  const auto statusBarSays = [&](const QString& text) {
    for (const QLabel* label : window->statusBar()->findChildren<QLabel*>())
      if (label->text() == text) return true;
    return false;
  };
  EXPECT_TRUE(armlab::test::waitUntil([&] { return statusBarSays("paused"); }));
  // To the end, as fast as possible: the status bar says so (no "paused").
  ASSERT_TRUE(window->setScenario(armlab::test::defaultScenario(1.0)));
  window->setSpeed(0.0);
  window->play();
  ASSERT_TRUE(armlab::test::waitUntil([&] { return window->latestTime() >= 1.0 - 1e-9 && !window->runner().playing(); }, 60000));
  EXPECT_TRUE(armlab::test::waitUntil([&] { return statusBarSays("finished"); })) << "a finished run is not 'paused'";
  EXPECT_FALSE(statusBarSays("paused"));
}
