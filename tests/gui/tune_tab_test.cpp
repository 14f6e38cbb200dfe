// The Tune tab (issue 15, item 4): armlab-cli tune from the window, with a live convergence plot, Stop, Apply and a
// saved scenario that `run` reproduces. Driven through the tab's own controls' state, offscreen.
#include <gtest/gtest.h>

#include <QChartView>
#include <QScatterSeries>
#include <QSignalSpy>
#include <QTabWidget>

#include "armlab/tune/tune_spec.hpp"
#include "gui_test_support.hpp"
#include "main_window.hpp"
#include "tune_tab.hpp"

namespace {

using armlab::gui::TuneTab;

struct Fixture {
  std::unique_ptr<armlab::gui::MainWindow> window = armlab::test::makeWindow();
  TuneTab* tab = nullptr;
  explicit Fixture(const armlab::Scenario& scenario) {
    EXPECT_TRUE(window->setScenario(scenario));
    tab = window->findChild<TuneTab*>();
    auto* tabs = window->findChild<QTabWidget*>();
    for (int i = 0; tab && tabs && i < tabs->count(); ++i)
      if (tabs->widget(i)->isAncestorOf(tab)) tabs->setCurrentIndex(i);  // the tab takes the window's scenario
  }
};

armlab::Scenario pidScenario() {
  armlab::Scenario s = armlab::test::defaultScenario(1.0);
  s.controllers = {armlab::ControllerSpec{"ctc", "CTC", {}}, armlab::ControllerSpec{"pid", "PID", {}}};
  s.controllers[1].parameters["kp"] = {40.0};
  return s;
}

// A local search of PID's kp from 40 within [10, 2000]: every evaluation is plotted, the best is no worse than the
// start, the saved scenario reproduces the best cost exactly, and Apply gives the window that kp (CTC untouched).
TEST(TuneTab, TunesAGainPlotsEachEvaluationAndAppliesTheBest) {
  Fixture f(pidScenario());
  ASSERT_NE(f.tab, nullptr);
  f.tab->selectController(1);
  f.tab->setTuned("kp", true, 10.0, 2000.0);
  f.tab->setTuned("kd", false, 1.0, 2.0);
  f.tab->setTuned("ki", false, 1.0, 2.0);
  f.tab->setBudget(12, "LN_BOBYQA");
  QSignalSpy finished(f.tab, &TuneTab::finished);
  ASSERT_TRUE(f.tab->run());
  ASSERT_TRUE(finished.wait(120000));
  const std::vector<armlab::tune::Evaluation> evaluations = f.tab->evaluations();
  ASSERT_FALSE(evaluations.empty());
  EXPECT_LE(evaluations.size(), 12u);
  EXPECT_EQ(evaluations.front().parameters, std::vector<double>{40.0});
  auto* chart = f.tab->findChild<QChartView*>("tuneConvergence");
  ASSERT_NE(chart, nullptr);
  auto* points = qobject_cast<QScatterSeries*>(chart->chart()->series().at(0));
  ASSERT_NE(points, nullptr);
  EXPECT_EQ(points->count(), static_cast<int>(evaluations.size())) << "an evaluation is missing from the plot";
  ASSERT_TRUE(f.tab->bestCost().has_value());
  EXPECT_LE(*f.tab->bestCost(), evaluations.front().cost);
  ASSERT_TRUE(f.tab->bestCandidate().has_value());
  EXPECT_EQ(armlab::tune::scenarioCost(*f.tab->bestCandidate(), {}).cost, *f.tab->bestCost())
      << "the saved scenario does not reproduce the best cost";

  const auto& tuned = f.tab->tunedScenario();
  ASSERT_TRUE(tuned.has_value());
  ASSERT_EQ(tuned->controllers.size(), 2u);
  EXPECT_EQ(tuned->controllers[0].kind, "ctc");
  const double bestKp = f.tab->bestCandidate()->controllers.front().parameters.at("kp").front();
  emit f.tab->applyScenario(*tuned);
  EXPECT_EQ(f.window->scenario().controllers[1].parameters.at("kp").front(), bestKp);
  EXPECT_TRUE(f.window->scenario().controllers[0].parameters.empty());
}

// Stop ends a long tuning at once with the best point seen and the reason "STOPPED".
TEST(TuneTab, StopEndsTheTuningWithTheBestSoFar) {
  Fixture f(pidScenario());
  f.tab->selectController(1);
  f.tab->setTuned("kp", true, 10.0, 2000.0);
  f.tab->setBudget(100000, "GN_CRS2_LM");
  QSignalSpy finished(f.tab, &TuneTab::finished);
  ASSERT_TRUE(f.tab->run());
  ASSERT_TRUE(armlab::test::waitUntil([&] { return f.tab->evaluations().size() >= 3; }, 60000));
  f.tab->stop();
  ASSERT_TRUE(finished.count() > 0 || finished.wait(60000));
  EXPECT_EQ(f.tab->stopReason(), "STOPPED");
  const auto evaluations = f.tab->evaluations();
  EXPECT_LT(evaluations.size(), 1000u);
  double best = evaluations.front().cost;
  for (const auto& e : evaluations) best = std::min(best, e.cost);
  EXPECT_EQ(f.tab->bestCost(), best);
}

// Settings the CLI would refuse are refused here with its message, naming the problem; nothing starts.
TEST(TuneTab, RefusesACrossedRangeNamingIt) {
  Fixture f(pidScenario());
  f.tab->selectController(1);
  f.tab->setTuned("kp", true, 500.0, 50.0);
  QSignalSpy failed(f.tab, &TuneTab::failed);
  EXPECT_FALSE(f.tab->run());
  ASSERT_EQ(failed.count(), 1);
  EXPECT_TRUE(failed.at(0).at(0).toString().contains("min must be below max")) << failed.at(0).at(0).toString().toStdString();
  EXPECT_FALSE(f.tab->busy());
}

}  // namespace
