// armlab-cli tune end to end: from a deliberately poor start the PID's kp on the 2-link arm is tuned to a lower IAE;
// the saved scenario, re-run by 'armlab-cli run', reproduces the reported cost exactly; the CSV holds every
// evaluation; the same seed gives the same bytes.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using armlab::testing::runCli;

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class TuneCli : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("armlab_tune_cli_" + std::to_string(::getpid()));
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string path(const std::string& name) const { return (folder_ / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(folder_ / name) << text; }
  fs::path folder_;
};

// kp = 5 N·m/rad against the printed 400 (the arm's gravity alone needs tens of N·m): a poor start.
constexpr const char* kPidSpec = R"({
  "name": "pid_kp",
  "base": {"preset": "default", "set": {"controllers[0]": {"kind": "pid", "label": "PID"}}},
  "controller": "PID",
  "parameters": [{"name": "kp", "min": 1, "max": 2000, "start": 5}],
  "optimiser": {"algorithm": "ALGORITHM", "evaluations": 25, "seed": 3}
})";

std::string specFor(const std::string& algorithm) {
  std::string text = kPidSpec;
  text.replace(text.find("ALGORITHM"), 9, algorithm);
  return text;
}

TEST_F(TuneCli, TuningPidKpFromAPoorStartLowersIaeAndTheSavedScenarioReproducesTheCost) {
  for (const std::string algorithm : {"LN_BOBYQA", "GN_CRS2_LM"}) {
    write("spec.json", specFor(algorithm));
    const auto tuned = runCli("tune " + path("spec.json") + " --save-scenario " + path("tuned.json") + " --csv " +
                              path("evaluations.csv") + " --json");
    ASSERT_EQ(tuned.exitCode, 0) << tuned.output;
    const auto summary = nlohmann::json::parse(tuned.output);
    const double before = summary["cost_before"], after = summary["cost_after"];
    EXPECT_LT(after, 0.5 * before) << algorithm;
    EXPECT_GT(summary["parameters"]["kp"]["after"].get<double>(), 5.0);

    // 'run' on the saved scenario: Σ IAE is the reported cost, to the last bit.
    const auto rerun = runCli("run " + path("tuned.json") + " --json");
    ASSERT_EQ(rerun.exitCode, 0) << rerun.output;
    const auto runs = nlohmann::json::parse(rerun.output)["runs"];
    ASSERT_EQ(runs.size(), 1u);
    double iae = 0;
    for (const auto& joint : runs[0]["joints"]) iae += joint["iae"].get<double>();
    EXPECT_EQ(iae, after) << algorithm;

    // The CSV: a header, then one row per evaluation, the first at the start with the "before" cost.
    std::istringstream csv(readFile(path("evaluations.csv")));
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line, "iteration,kp,cost,diverged");
    int rows = 0;
    double least = 1e300;
    while (std::getline(csv, line)) {
      ++rows;
      std::vector<std::string> cells;
      std::stringstream split(line);
      for (std::string cell; std::getline(split, cell, ',');) cells.push_back(cell);
      ASSERT_EQ(cells.size(), 4u) << line;
      if (rows == 1) {
        EXPECT_EQ(std::stod(cells[1]), 5.0);
        EXPECT_EQ(std::stod(cells[2]), before);
      }
      least = std::min(least, std::stod(cells[2]));
    }
    EXPECT_EQ(rows, summary["evaluations"].get<int>());
    EXPECT_LE(rows, 25);
    EXPECT_EQ(least, after);
  }
}

TEST_F(TuneCli, TheSameSeedGivesTheSameFiles) {
  write("spec.json", specFor("GN_ISRES"));
  auto once = [&](const std::string& tag) {
    const auto result = runCli("tune " + path("spec.json") + " --save-scenario " + path(tag + ".json") + " --csv " +
                               path(tag + ".csv"));
    EXPECT_EQ(result.exitCode, 0) << result.output;
    return readFile(path(tag + ".csv")) + readFile(path(tag + ".json"));
  };
  EXPECT_EQ(once("a"), once("b"));
}

TEST_F(TuneCli, EveryEvaluationDivergingExitsThreeWithFiniteCosts) {
  write("spec.json", R"({"base": {"preset": "default"}, "controller": 0,
    "parameters": [{"name": "kd", "min": 500000, "max": 1000000, "start": 1000000}],
    "optimiser": {"algorithm": "LN_BOBYQA", "evaluations": 3}})");
  const auto result = runCli("tune " + path("spec.json") + " --save-scenario " + path("t.json") + " --csv " + path("e.csv"));
  EXPECT_EQ(result.exitCode, 3) << result.output;
  const std::string csv = readFile(path("e.csv"));
  EXPECT_NE(csv.find(",1000000,1\n"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("nan"), std::string::npos);
}

// An "ik" spec: the membership peaks of the §3.2.1 PD-fuzzy loop (2 s, 12 evaluations). The saved file is an IK
// scenario; 'armlab-cli ik --scenario' on it gives the figures whose Σ IAE + w Σ peak rate is the reported cost.
TEST_F(TuneCli, AnIkSpecTunesTheMembershipPeaksAndTheSavedIkScenarioReproducesTheCost) {
  write("ik.json", R"({"name": "mf", "ik": {"scenario": {"model": "planar_2link", "method": "fuzzy_pd",
      "q0": [0.5, 0.5], "duration": 2, "step": 0.001, "trajectory": {"kind": "point", "point": [-0.5, 0.8]}}},
      "parameters": [{"name": "fuzzy.membership.error_peak", "min": 0.2, "max": 0.8},
                     {"name": "fuzzy.membership.output_peak", "min": 0.2, "max": 0.8}],
      "cost": {"joint_rate_weight": 0.05}, "optimiser": {"algorithm": "LN_BOBYQA", "evaluations": 12}})");
  const auto tuned = runCli("tune " + path("ik.json") + " --save-scenario " + path("tuned_ik.json") + " --csv " +
                            path("ik.csv") + " --json");
  ASSERT_EQ(tuned.exitCode, 0) << tuned.output;
  const auto summary = nlohmann::json::parse(tuned.output);
  EXPECT_EQ(summary["kind"], "ik");
  EXPECT_LT(summary["cost_after"].get<double>(), summary["cost_before"].get<double>());
  const auto rerun = runCli("ik --scenario " + path("tuned_ik.json") + " --json");
  ASSERT_EQ(rerun.exitCode, 0) << rerun.output;
  const auto figures = nlohmann::json::parse(rerun.output)["figures"];
  const double cost = figures["fuzzy_pd.iae_x"].get<double>() + figures["fuzzy_pd.iae_y"].get<double>() +
                      0.05 * (figures["fuzzy_pd.max_abs_rate_q1"].get<double>() +
                              figures["fuzzy_pd.max_abs_rate_q2"].get<double>());
  EXPECT_NEAR(cost, summary["cost_after"].get<double>(), 1e-12 * cost);  // the same run; only the sums' order differs
  std::istringstream csv(readFile(path("ik.csv")));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "iteration,fuzzy.membership.error_peak,fuzzy.membership.output_peak,cost,diverged");
  // A range that admits sets the type-2 footprint cannot have is refused before any run, naming the corner.
  write("bad.json", R"({"ik": {"scenario": {"model": "planar_2link", "method": "fuzzy_pd_t2", "q0": [0.5, 0.5],
      "trajectory": {"kind": "point", "point": [-0.5, 0.8]}}},
      "parameters": [{"name": "fuzzy.membership.rate_peak", "min": 0.05, "max": 0.5}]})");
  const auto bad = runCli("tune " + path("bad.json") + " --save-scenario " + path("never.json") + " --csv " +
                          path("never.csv"));
  EXPECT_EQ(bad.exitCode, 2) << bad.output;
  EXPECT_NE(bad.output.find("corner fuzzy.membership.rate_peak = 0.05"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(path("never.json")));
}

TEST_F(TuneCli, AnswersHelp) {
  for (const std::string flag : {"--help", "-h"}) {
    const auto result = runCli("tune " + flag);
    EXPECT_EQ(result.exitCode, 0);
    EXPECT_NE(result.output.find("usage: armlab-cli tune"), std::string::npos);
  }
}

}  // namespace
