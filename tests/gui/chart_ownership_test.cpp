// Issue 18: every chart view owns exactly one chart. QChartView(parent) makes a default QChart and setChart()
// releases it without deleting it, so each view built leaked a whole chart, and rebuildCharts (every scenario
// change) leaked six more for the 2-link arm. Counted here through Qt's object hooks, independently of the views.
#include <gtest/gtest.h>

#include <QAbstractAxis>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTabWidget>

#include "armlab/scenario/presets.hpp"
#include "armlab/widgets/metrics_panel.hpp"
#include "robustness_tab.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "gui_test_support.hpp"

using armlab::test::QObjectCensus;

TEST(ChartOwnership, EachChartViewOwnsExactlyOneChart) {
  armlab::test::application();
  QObjectCensus census;
  ASSERT_TRUE(census.valid()) << "Qt's object hooks are not available in this Qt build";
  {
    armlab::widgets::TimeSeriesChart chart("title", "v [1]");
    armlab::widgets::MetricsPanel panel;
    EXPECT_EQ(census.count<QChart>(), 2) << "a view made a chart it does not show";
  }
  QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
  EXPECT_EQ(census.count<QChart>(), 0) << "a chart outlived its view";
}

TEST(ChartOwnership, ApplyingAScenario50TimesKeepsTheLiveChartCountFlat) {
  armlab::test::application();
  QObjectCensus census;
  ASSERT_TRUE(census.valid()) << "Qt's object hooks are not available in this Qt build";
  auto window = armlab::test::makeWindow();
  armlab::Scenario scenario = armlab::test::defaultScenario(1.0);
  scenario.controllers = {armlab::ControllerSpec{"ctc", "", {}}, armlab::ControllerSpec{"smc_sat", "", {}}};
  ASSERT_TRUE(window->setScenario(scenario));
  QCoreApplication::processEvents();
  // Every live chart is shown by one of the window's views: 3 × 2 dynamics charts, the IAE bars, the two IK
  // charts and the LMI curve.
  const int views = static_cast<int>(window->findChildren<QChartView*>().size());
  const int before = census.count<QChart>();
  EXPECT_EQ(before, views);
  for (int i = 0; i < 50; ++i) {
    ASSERT_TRUE(window->setScenario(scenario));
    QCoreApplication::processEvents();
    QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
  }
  EXPECT_EQ(census.count<QChart>(), before) << "charts leaked by 50 scenario changes";
  EXPECT_EQ(static_cast<int>(window->findChildren<QChartView*>().size()), views);
  window.reset();
  QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
  EXPECT_EQ(census.count<QChart>(), 0) << "charts outlived the window";
}

// The same audit for QChart::removeAxis, which hands the axis back to the caller: the Robustness tab's box,
// histogram and scatter charts are cleared and refilled on every redraw (a metric picked, a sweep finished), and
// leaked their axes each time. Picking the metric 20 times must leave the live axis count where it was.
TEST(ChartOwnership, RedrawingTheRobustnessChartsKeepsTheLiveAxisCountFlat) {
  armlab::test::application();
  QObjectCensus census;
  ASSERT_TRUE(census.valid()) << "Qt's object hooks are not available in this Qt build";
  auto window = armlab::test::makeWindow();
  armlab::Scenario scenario = armlab::loadPreset("s4_6_2_noise");
  scenario.simulation.duration = 0.2;
  ASSERT_TRUE(window->setScenario(scenario));
  auto* tab = window->findChild<armlab::gui::RobustnessTab*>();
  ASSERT_NE(tab, nullptr);
  tab->selectSweep(0);
  tab->findChild<QSpinBox*>("robustnessDraws")->setValue(8);
  QSignalSpy finished(tab, &armlab::gui::RobustnessTab::finished);
  ASSERT_TRUE(tab->run());
  ASSERT_TRUE(finished.wait(120000));
  QCoreApplication::processEvents();
  auto* metric = tab->findChild<QComboBox*>("robustnessMetric");
  ASSERT_NE(metric, nullptr);
  ASSERT_GE(metric->count(), 2);
  const int axesBefore = census.count<QAbstractAxis>();
  EXPECT_GT(axesBefore, 0);
  for (int i = 0; i < 20; ++i) {
    metric->setCurrentIndex((metric->currentIndex() + 1) % metric->count());
    QCoreApplication::processEvents();
    QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
  }
  EXPECT_EQ(census.count<QAbstractAxis>(), axesBefore) << "axes leaked by 20 redraws of the robustness charts";
}
