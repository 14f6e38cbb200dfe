// The Tune tab (issue 15, item 4): armlab-cli tune from the window, with a live convergence plot, Stop, Apply and a
// saved scenario that `run` reproduces. Driven through the tab's own controls' state, offscreen.
#include <gtest/gtest.h>

#include <QChartView>
#include <QScatterSeries>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTemporaryDir>
#include <algorithm>

#include "armlab/ik/ik_scenario_text.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/tune/ik_tune_spec.hpp"
#include "armlab/tune/tune_spec.hpp"
#include "gui_test_support.hpp"
#include "ik_tab.hpp"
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
    show();
  }
  /// Brings the Tune tab to the front, so that it takes the window's and the IK tab's current scenarios.
  void show() {
    auto* tabs = window->findChild<QTabWidget*>();
    for (int i = 0; tab && tabs && i < tabs->count(); ++i)
      if (tabs->widget(i)->isAncestorOf(tab)) {
        tabs->setCurrentIndex(i == 0 ? 1 : 0);  // away first: the tab takes the scenarios as it is shown
        tabs->setCurrentIndex(i);
      }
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

// The §3.2.1 PD-fuzzy loop shortened to 2 s: the IK tab's scenario that the IK target tunes.
const char* kShortFuzzyPd = R"({"model": "planar_2link", "method": "fuzzy_pd", "q0": [0.5, 0.5], "duration": 2,
  "step": 0.001, "trajectory": {"kind": "point", "point": [-0.5, 0.8]}})";

// Target "IK scenario (IK tab)": the IK tab's editor text is the problem, its method's keys are offered (the three
// membership peaks first and ticked, no SMC gain), every evaluation is plotted, the saved IK scenario file prices
// to the best cost exactly (and 'armlab-cli ik --scenario''s run of it, runIkScenario, gives the same figures), and
// Apply puts it into the IK tab's editor and runs it there.
TEST(TuneTab, TunesTheIkTabsScenarioMembershipPeaksAndTheSavedFileReproducesTheBestCost) {
  Fixture f(pidScenario());
  ASSERT_NE(f.tab, nullptr);
  armlab::gui::IkTab* ik = f.window->ikTab();
  ik->setScenarioText(kShortFuzzyPd);
  f.show();
  f.tab->setTarget(TuneTab::Target::Ik);
  const std::vector<std::string> offered = f.tab->offeredParameters();
  ASSERT_GE(offered.size(), 3u);
  EXPECT_EQ(offered[0], "fuzzy.membership.error_peak");
  EXPECT_EQ(offered[1], "fuzzy.membership.rate_peak");
  EXPECT_EQ(offered[2], "fuzzy.membership.output_peak");
  EXPECT_EQ(std::count(offered.begin(), offered.end(), "smc.kp"), 0);
  EXPECT_EQ(std::count(offered.begin(), offered.end(), "fuzzy.footprint"), 0) << "fuzzy_pd has no footprint";
  f.tab->setTuned("fuzzy.membership.rate_peak", false, 0.3, 0.7);
  f.tab->setTuned("fuzzy.membership.output_peak", true, 0.3, 0.7);
  f.tab->setTuned("fuzzy.membership.error_peak", true, 0.3, 0.7);
  f.tab->setBudget(10, "LN_BOBYQA");
  f.tab->setJointRateWeight(0.05);
  QSignalSpy finished(f.tab, &TuneTab::finished);
  ASSERT_TRUE(f.tab->run());
  ASSERT_TRUE(finished.wait(120000));
  const std::vector<armlab::tune::Evaluation> evaluations = f.tab->evaluations();
  ASSERT_FALSE(evaluations.empty());
  EXPECT_LE(evaluations.size(), 10u);
  EXPECT_EQ(evaluations.front().parameters, (std::vector<double>{0.5, 0.5}));  // Table 3.1's sets
  auto* points = qobject_cast<QScatterSeries*>(f.tab->chartView()->chart()->series().at(0));
  ASSERT_NE(points, nullptr);
  EXPECT_EQ(points->count(), static_cast<int>(evaluations.size())) << "an evaluation is missing from the plot";
  ASSERT_TRUE(f.tab->bestCost().has_value());
  EXPECT_LT(*f.tab->bestCost(), evaluations.front().cost) << "ten local steps should improve on Table 3.1";
  ASSERT_TRUE(f.tab->bestIkScenario().has_value());
  EXPECT_FALSE(f.tab->tunedScenario().has_value()) << "the IK target must not offer a dynamics scenario";

  QTemporaryDir folder;
  const QString path = folder.filePath("tuned_ik.json");
  ASSERT_TRUE(f.tab->saveCandidateTo(path));
  const std::string saved = armlab::readScenarioText(path.toStdString());
  armlab::tune::IkCostWeights weights;
  weights.jointRate = 0.05;
  EXPECT_EQ(armlab::tune::ikScenarioCost(saved, weights).cost, *f.tab->bestCost())
      << "the saved IK scenario does not reproduce the best cost";
  const armlab::IkPresetResult rerun = armlab::runIkScenario(armlab::parseIkScenario(saved));
  double figures = 0;
  for (const auto& [key, value] : rerun.figures)
    if (key.find(".iae_") != std::string::npos) figures += value;
    else if (key.find(".max_abs_rate_q") != std::string::npos) figures += 0.05 * value;
  EXPECT_NEAR(figures, *f.tab->bestCost(), 1e-12 * figures);  // the same run; only the sums' order differs

  QSignalSpy ran(ik, &armlab::gui::IkTab::finished);
  emit f.tab->applyIkScenario(QString::fromStdString(*f.tab->bestIkScenario()));
  EXPECT_EQ(ik->scenarioText().toStdString(), *f.tab->bestIkScenario());
  ASSERT_TRUE(ran.count() > 0 || ran.wait(60000)) << "Apply did not run the tuned scenario in the IK tab";
  ASSERT_TRUE(ik->result().has_value());
  EXPECT_EQ(ik->result()->runs.size(), 1u);
}

// A range the IK scenario cannot take is refused with the spec parser's message naming the key; nothing starts.
TEST(TuneTab, RefusesAnIkRangeOutsideTheKeysDomainNamingIt) {
  Fixture f(pidScenario());
  f.window->ikTab()->setScenarioText(kShortFuzzyPd);
  f.show();
  f.tab->setTarget(TuneTab::Target::Ik);
  f.tab->setTuned("fuzzy.membership.error_peak", true, 0.5, 1.0);
  QSignalSpy failed(f.tab, &TuneTab::failed);
  EXPECT_FALSE(f.tab->run());
  ASSERT_EQ(failed.count(), 1);
  const std::string message = failed.at(0).at(0).toString().toStdString();
  EXPECT_NE(message.find("fuzzy.membership.error_peak = 1 is outside (0, 1)"), std::string::npos) << message;
  EXPECT_FALSE(f.tab->busy());
}

}  // namespace
