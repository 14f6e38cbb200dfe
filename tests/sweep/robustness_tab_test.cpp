// The Robustness tab (issue 12, item 5) under QT_QPA_PLATFORM=offscreen: a sweep of the current scenario runs on
// the worker thread and fills the pairs table; a click on a scatter point opens exactly that draw's scenario; a bad
// factor path is reported naming it.
#include <gtest/gtest.h>

#include <QApplication>
#include <QChartView>
#include <QScatterSeries>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTableWidget>
#include <QTest>

#include "armlab/scenario/presets.hpp"
#include "armlab/sweep/sweep_runner.hpp"
#include "robustness_tab.hpp"

namespace {

using namespace armlab;

QApplication& application() {
  static int argc = 1;
  static char name[] = "robustness_tab_test";
  static char* argv[] = {name, nullptr};
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static QApplication* app = new QApplication(argc, argv);  // never destroyed (Qt statics at exit)
  return *app;
}

Scenario shortScenario() {
  Scenario scenario = loadPreset("s4_6_2_noise");
  scenario.simulation.duration = 0.5;
  return scenario;
}

TEST(RobustnessTab, RunsASweepAndOpensAClickedDraw) {
  application();
  gui::RobustnessTab tab;
  tab.resize(1200, 800);
  tab.setScenario(shortScenario());
  tab.selectSweep(0);
  tab.findChild<QSpinBox*>("robustnessDraws")->setValue(8);
  QSignalSpy finished(&tab, &gui::RobustnessTab::finished);
  ASSERT_TRUE(tab.run());
  ASSERT_TRUE(finished.wait(60000));
  EXPECT_EQ(tab.rowCount(), 8u * 3u);
  EXPECT_EQ(tab.findChild<QTableWidget*>("robustnessPairs")->rowCount(), 3);

  // The scatter's first series is the first controller against the first factor (mass_percent); a click at one of
  // its points must open that draw: the scenario the core gives for it.
  auto* view = tab.findChild<QChartView*>("robustnessScatter");
  ASSERT_NE(view, nullptr);
  auto* series = qobject_cast<QScatterSeries*>(view->chart()->series().value(0));
  ASSERT_NE(series, nullptr);
  ASSERT_EQ(series->count(), 8);
  const QPointF point = series->at(5);
  std::vector<Scenario> opened;
  QObject::connect(&tab, &gui::RobustnessTab::openDraw, [&](const Scenario& s) { opened.push_back(s); });
  emit series->clicked(point);
  ASSERT_EQ(opened.size(), 1u);
  const Scenario& scenario = opened[0];
  EXPECT_EQ(scenario.perturbations.uncertainty.massPercent, point.x());
  EXPECT_EQ(scenario.controllers.size(), 3u);
  EXPECT_EQ(scenario.simulation.duration, 0.5);
}

TEST(RobustnessTab, BadFactorPathIsReported) {
  application();
  gui::RobustnessTab tab;
  tab.setScenario(shortScenario());
  tab.selectSweep(0);
  tab.findChild<QTableWidget*>("robustnessFactors")->item(0, 0)->setText("perturbations.mass_pct");
  QSignalSpy failed(&tab, &gui::RobustnessTab::failed);
  EXPECT_FALSE(tab.run());
  ASSERT_EQ(failed.count(), 1);
  EXPECT_TRUE(failed.at(0).at(0).toString().contains("perturbations.mass_pct"));
}

}  // namespace
