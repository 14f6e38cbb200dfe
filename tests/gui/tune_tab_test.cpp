// The Tune tab (issue 15, item 4): armlab-cli tune from the window, with a live convergence plot, Stop, Apply and a
// saved scenario that `run` reproduces. Driven through the tab's own controls' state, offscreen.
#include <gtest/gtest.h>

#include <QChartView>
#include <QLabel>
#include <QProcess>
#include <QScatterSeries>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTemporaryDir>
#include <algorithm>
#include <fstream>

#include <nlohmann/json.hpp>

#include "armlab/ik/ik_scenario_text.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/tune/ik_tune_spec.hpp"
#include "armlab/tune/optimiser.hpp"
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

// --- Robust over draws ---------------------------------------------------------------------------------------------

/// `armlab-cli tune SPEC --json` (the command itself, on the file the tab saved): its summary.
nlohmann::json cliTune(const QString& spec, const QString& folder) {
#ifdef ARMLAB_CLI_PATH
  QProcess cli;
  cli.start(ARMLAB_CLI_PATH, {"tune", spec, "--json", "--save-scenario", folder + "/cli_tuned.json", "--csv",
                              folder + "/cli.csv"});
  EXPECT_TRUE(cli.waitForFinished(300000));
  EXPECT_EQ(cli.exitCode(), 0) << cli.readAllStandardError().toStdString();
  return nlohmann::json::parse(cli.readAllStandardOutput().toStdString(), nullptr, false);
#else
  (void)spec, (void)folder;
  ADD_FAILURE() << "armlab-cli was not built";
  return {};
#endif
}

/// PID's kp over 4 Latin-hypercube draws of the masses and viscous friction, priced at their 0.75-quantile.
void setRobustPidProblem(TuneTab* tab) {
  tab->selectController(1);
  tab->setTuned("kp", true, 10.0, 2000.0);
  tab->setTuned("kd", false, 1.0, 2.0);
  tab->setTuned("ki", false, 1.0, 2.0);
  tab->setBudget(8, "LN_BOBYQA");
  tab->setRobust(true);
  tab->setRobustDraws(4, "latin_hypercube", 7);
  tab->setRobustStatistic("quantile", 0.75);
  tab->clearRobustFactors();
  tab->addRobustFactor("perturbations.mass_percent", "uniform", -20, 20, false);
  tab->addRobustFactor("perturbations.viscous_percent", "uniform", 0, 30, false);
}

// A robust tuning from the tab is the command's: the spec the tab saves, run by armlab-cli tune, gives the same best
// cost (the statistic over the draws, within 1e-12) at the same best point, after as many evaluations; the in-process
// parse of that file (loadTuneSpec + minimise, the command's two calls) gives every evaluation's cost bit for bit.
// The plotted costs are the statistic, not the nominal run, and the saved scenario runs to the nominal cost.
TEST(TuneTab, ARobustTuningEqualsTheCommandsOnTheSavedSpec) {
  Fixture f(pidScenario());
  setRobustPidProblem(f.tab);
  QSignalSpy finished(f.tab, &TuneTab::finished);
  ASSERT_TRUE(f.tab->run());
  ASSERT_TRUE(finished.wait(300000));
  const std::vector<armlab::tune::Evaluation> evaluations = f.tab->evaluations();
  ASSERT_FALSE(evaluations.empty());
  ASSERT_TRUE(f.tab->bestCost().has_value());
  ASSERT_TRUE(f.tab->bestCandidate().has_value());
  auto* points = qobject_cast<QScatterSeries*>(f.tab->chartView()->chart()->series().at(0));
  ASSERT_NE(points, nullptr);
  ASSERT_EQ(points->count(), static_cast<int>(evaluations.size()));
  EXPECT_EQ(points->at(0).y(), evaluations.front().cost) << "the plot shows another cost than the optimiser's";

  QTemporaryDir folder;
  const QString specPath = folder.filePath("robust_spec.json");
  ASSERT_TRUE(f.tab->saveSpecTo(specPath));
  const armlab::tune::TuneSpec spec = armlab::tune::loadTuneSpec(specPath.toStdString());
  ASSERT_TRUE(spec.robust.enabled);
  EXPECT_EQ(spec.robust.draws.drawCount(), 4u);
  EXPECT_EQ(spec.robust.statistic, armlab::tune::RobustStatistic::Quantile);
  const armlab::tune::OptimiserResult direct =
      armlab::tune::minimise([&](const std::vector<double>& x) { return armlab::tune::evaluateCost(spec, x); },
                             spec.optimiser);
  ASSERT_EQ(direct.evaluations.size(), evaluations.size());
  for (std::size_t i = 0; i < evaluations.size(); ++i) {
    EXPECT_EQ(direct.evaluations[i].parameters, evaluations[i].parameters) << "evaluation " << i;
    EXPECT_EQ(direct.evaluations[i].cost, evaluations[i].cost) << "evaluation " << i;
  }
  const double bestKp = f.tab->bestCandidate()->controllers.front().parameters.at("kp").front();
  EXPECT_EQ(direct.best, std::vector<double>{bestKp});

  const nlohmann::json cli = cliTune(specPath, folder.path());
  ASSERT_TRUE(cli.is_object());
  EXPECT_TRUE(cli.at("robust").get<bool>());
  EXPECT_EQ(cli.at("evaluations").get<std::size_t>(), evaluations.size());
  EXPECT_NEAR(cli.at("cost_after").get<double>(), *f.tab->bestCost(), 1e-12);
  EXPECT_NEAR(cli.at("parameters").at("kp").at("after").get<double>(), bestKp, 1e-12 * bestKp);

  // The statistic is not the nominal run's cost (the draws do move it), and the saved scenario is the nominal run.
  ASSERT_TRUE(f.tab->nominalBestCost().has_value());
  EXPECT_NE(*f.tab->nominalBestCost(), *f.tab->bestCost());
  EXPECT_EQ(armlab::tune::scenarioCost(*f.tab->bestCandidate(), {}).cost, *f.tab->nominalBestCost());
}

// A robust tuning runs on the worker as a single-run one does, and Stop ends it with the best point seen.
TEST(TuneTab, StopEndsARobustTuningWithTheBestSoFar) {
  Fixture f(pidScenario());
  setRobustPidProblem(f.tab);
  f.tab->setBudget(100000, "GN_CRS2_LM");
  QSignalSpy finished(f.tab, &TuneTab::finished);
  ASSERT_TRUE(f.tab->run());
  EXPECT_TRUE(f.tab->busy());
  ASSERT_TRUE(armlab::test::waitUntil([&] { return f.tab->evaluations().size() >= 3; }, 60000));
  f.tab->stop();
  ASSERT_TRUE(finished.count() > 0 || finished.wait(60000));
  EXPECT_EQ(f.tab->stopReason(), "STOPPED");
  const auto evaluations = f.tab->evaluations();
  double best = evaluations.front().cost;
  for (const auto& e : evaluations) best = std::min(best, e.cost);
  EXPECT_EQ(f.tab->bestCost(), best);
}

// A factor the scenario refuses at an edge of its range is refused with the core's message (sweep::parseDraws through
// detail::readRobust), on the tab's status line and in failed(); nothing starts. So is an unknown key.
TEST(TuneTab, ARobustFactorOutOfRangeIsRefusedWithTheCoresMessage) {
  Fixture f(pidScenario());
  setRobustPidProblem(f.tab);
  f.tab->clearRobustFactors();
  f.tab->addRobustFactor("perturbations.mass_percent", "uniform", -150, 20, false);
  QSignalSpy failed(f.tab, &TuneTab::failed);
  EXPECT_FALSE(f.tab->run());
  EXPECT_FALSE(f.tab->busy());
  ASSERT_EQ(failed.count(), 1);
  const std::string message = failed.at(0).at(0).toString().toStdString();
  // The message armlab-cli tune prints for the same spec (its parser, on the same JSON).
  std::string expected;
  try {
    armlab::tune::parseTuneSpec(f.tab->specJson());
  } catch (const std::exception& error) {
    expected = error.what();
  }
  EXPECT_EQ(message, expected);
  EXPECT_NE(message.find("tune: robust: factors[0] (perturbations.mass_percent, uniform [-150, 20]) at -150"),
            std::string::npos)
      << message;
  auto* status = f.tab->findChild<QLabel*>("tuneStatus");
  ASSERT_NE(status, nullptr);
  EXPECT_EQ(status->text().toStdString(), message);

  f.tab->clearRobustFactors();
  f.tab->addRobustFactor("perturbations.mass", "uniform", 0, 10, false);
  EXPECT_FALSE(f.tab->run());
  ASSERT_EQ(failed.count(), 2);
  EXPECT_NE(failed.at(1).at(0).toString().toStdString().find("unknown key"), std::string::npos)
      << failed.at(1).at(0).toString().toStdString();
}

// The group off is the tab without it: the spec has no "robust" (bit for bit the spec of the same settings before the
// group was ever turned on), and the run is the single-run tuning whose saved scenario prices to the best cost.
TEST(TuneTab, TheRobustGroupOffGivesTheSingleRunTuning) {
  Fixture f(pidScenario());
  setRobustPidProblem(f.tab);
  f.tab->setRobust(false);
  const std::string off = f.tab->specJson();
  EXPECT_FALSE(nlohmann::json::parse(off).contains("robust"));
  Fixture g(pidScenario());  // never robust
  g.tab->selectController(1);
  g.tab->setTuned("kp", true, 10.0, 2000.0);
  g.tab->setTuned("kd", false, 1.0, 2.0);
  g.tab->setTuned("ki", false, 1.0, 2.0);
  g.tab->setBudget(8, "LN_BOBYQA");
  EXPECT_EQ(off, g.tab->specJson());
  QSignalSpy finished(f.tab, &TuneTab::finished);
  ASSERT_TRUE(f.tab->run());
  ASSERT_TRUE(finished.wait(120000));
  ASSERT_TRUE(f.tab->bestCost().has_value());
  EXPECT_FALSE(f.tab->nominalBestCost().has_value());
  EXPECT_EQ(armlab::tune::scenarioCost(*f.tab->bestCandidate(), {}).cost, *f.tab->bestCost());
}

// "Load…" takes a spec file's "robust" object: the tab then writes an object the parser reads to the same draws
// (count, design, seed, statistic, factors); a file whose object the parser refuses leaves the group as it was.
TEST(TuneTab, LoadsTheRobustObjectOfASpecFile) {
  Fixture f(pidScenario());
  f.tab->selectController(1);
  f.tab->setTuned("kp", true, 10.0, 2000.0);
  f.tab->setTuned("kd", false, 1.0, 2.0);
  f.tab->setTuned("ki", false, 1.0, 2.0);
  QTemporaryDir folder;
  const std::string robust = R"({"factors": [
      {"path": "perturbations.mass_percent", "distribution": {"kind": "uniform", "min": 0, "max": 30}},
      {"path": "perturbations.noise.position", "distribution": {"kind": "normal", "mean": 0.01, "sd": 0.002, "min": 0, "max": 0.02}},
      {"path": "seed", "distribution": {"kind": "uniform", "min": 1, "max": 1000}, "integer": true}],
    "design": {"samples": 16, "latin_hypercube": true}, "seed": 414, "statistic": "quantile", "quantile": 0.9})";
  const QString good = folder.filePath("good.json");
  std::ofstream(good.toStdString()) << R"({"name": "x", "robust": )" << robust << "}";
  ASSERT_TRUE(f.tab->loadRobustFrom(good));
  EXPECT_TRUE(f.tab->robust());
  const armlab::tune::TuneSpec fromTab = armlab::tune::parseTuneSpec(f.tab->specJson());
  nlohmann::json reference = nlohmann::json::parse(f.tab->specJson());
  reference["robust"] = nlohmann::json::parse(robust);
  const armlab::tune::TuneSpec fromFile = armlab::tune::parseTuneSpec(reference.dump());
  const auto& a = fromTab.robust;
  const auto& b = fromFile.robust;
  EXPECT_EQ(a.draws.drawCount(), b.draws.drawCount());
  EXPECT_EQ(a.draws.latinHypercube, b.draws.latinHypercube);
  EXPECT_EQ(a.draws.seed, b.draws.seed);
  EXPECT_EQ(a.statistic, b.statistic);
  EXPECT_EQ(a.quantile, b.quantile);
  ASSERT_EQ(a.draws.factors.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a.draws.factors[i].path, b.draws.factors[i].path);
    EXPECT_EQ(a.draws.factors[i].integer, b.draws.factors[i].integer);
    EXPECT_EQ(a.draws.factors[i].distribution.describe(), b.draws.factors[i].distribution.describe());
  }
  EXPECT_EQ(armlab::tune::evaluateCost(fromTab, {40.0}), armlab::tune::evaluateCost(fromFile, {40.0}));

  // The parser's defaults are taken with the rest: no "seed" is seed 1 (docs/sweeps.md), no "statistic" the mean.
  const QString defaults = folder.filePath("defaults.json");
  std::ofstream(defaults.toStdString())
      << R"({"robust": {"factors": [{"path": "perturbations.mass_percent", "distribution": {"kind": "uniform", "min": 0, "max": 30}}],
                        "design": {"samples": 3}}})";
  ASSERT_TRUE(f.tab->loadRobustFrom(defaults));
  const armlab::tune::TuneSpec withDefaults = armlab::tune::parseTuneSpec(f.tab->specJson());
  EXPECT_EQ(withDefaults.robust.draws.seed, 1u);
  EXPECT_EQ(withDefaults.robust.draws.drawCount(), 3u);
  EXPECT_FALSE(withDefaults.robust.draws.latinHypercube);
  EXPECT_EQ(withDefaults.robust.statistic, armlab::tune::RobustStatistic::Mean);

  const QString bad = folder.filePath("bad.json");
  std::ofstream(bad.toStdString()) << R"({"robust": {"factors": [], "statistic": "median"}})";
  const std::string before = f.tab->specJson();
  QSignalSpy failed(f.tab, &TuneTab::failed);
  EXPECT_FALSE(f.tab->loadRobustFrom(bad));
  ASSERT_EQ(failed.count(), 1);
  EXPECT_NE(failed.at(0).at(0).toString().toStdString().find("tune: robust.statistic must be"), std::string::npos)
      << failed.at(0).at(0).toString().toStdString();
  EXPECT_EQ(f.tab->specJson(), before);
}

// The IK target's robust tuning (over draws of the start q0[0]) is the command's too: the same best cost and point.
TEST(TuneTab, ARobustIkTuningEqualsTheCommandsOnTheSavedSpec) {
  Fixture f(pidScenario());
  f.window->ikTab()->setScenarioText(kShortFuzzyPd);
  f.show();
  f.tab->setTarget(TuneTab::Target::Ik);
  f.tab->setTuned("fuzzy.membership.rate_peak", false, 0.3, 0.7);
  f.tab->setTuned("fuzzy.membership.output_peak", false, 0.3, 0.7);
  f.tab->setTuned("fuzzy.membership.error_peak", true, 0.3, 0.7);
  f.tab->setBudget(6, "LN_BOBYQA");
  f.tab->setJointRateWeight(0.05);
  f.tab->setRobust(true);
  f.tab->setRobustDraws(3, "monte_carlo", 5);
  f.tab->setRobustStatistic("mean", 0.5);
  f.tab->clearRobustFactors();
  f.tab->addRobustFactor("q0[0]", "uniform", 0.4, 0.6, false);
  QSignalSpy finished(f.tab, &TuneTab::finished);
  ASSERT_TRUE(f.tab->run());
  ASSERT_TRUE(finished.wait(300000));
  ASSERT_TRUE(f.tab->bestCost().has_value());
  QTemporaryDir folder;
  const QString specPath = folder.filePath("robust_ik_spec.json");
  ASSERT_TRUE(f.tab->saveSpecTo(specPath));
  const nlohmann::json cli = cliTune(specPath, folder.path());
  ASSERT_TRUE(cli.is_object());
  EXPECT_TRUE(cli.at("robust").get<bool>());
  EXPECT_EQ(cli.at("evaluations").get<std::size_t>(), f.tab->evaluations().size());
  EXPECT_NEAR(cli.at("cost_after").get<double>(), *f.tab->bestCost(), 1e-12);
  const armlab::tune::IkTuneSpec spec = armlab::tune::loadIkTuneSpec(specPath.toStdString());
  double best = 0;
  for (const auto& e : f.tab->evaluations())
    if (e.cost == *f.tab->bestCost()) best = e.parameters.front();
  EXPECT_NEAR(cli.at("parameters").at("fuzzy.membership.error_peak").at("after").get<double>(), best, 1e-12);
  EXPECT_NE(*f.tab->nominalBestCost(), *f.tab->bestCost());
}

}  // namespace
