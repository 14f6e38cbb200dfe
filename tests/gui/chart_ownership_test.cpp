// Issue 18: every chart view owns exactly one chart. QChartView(parent) makes a default QChart and setChart()
// releases it without deleting it, so each view built leaked a whole chart, and rebuildCharts (every scenario
// change) leaked six more for the 2-link arm. Counted here through Qt's object hooks, independently of the views.
#include <gtest/gtest.h>

#include <QChart>
#include <QChartView>

#include "armlab/widgets/metrics_panel.hpp"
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
