// armlab-cli end to end: exit codes, one-line errors, CSV written atomically and never partially.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../cli_support.hpp"

namespace {

namespace fs = std::filesystem;

using armlab::testing::CliResult;
using armlab::testing::runCli;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("armlab_cli_test_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path path = folder_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  std::string path(const std::string& name) const { return (folder_ / name).string(); }
  fs::path folder_;
};

int lineCount(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

TEST_F(Cli, RunWritesTableAndCsvWithUnits) {
  const std::string scenario = write("ok.json", R"({"simulation": {"duration": 0.5}})");
  const CliResult result = runCli("run " + scenario + " --csv " + path("out.csv"));
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_NE(result.output.find("iae [rad·s]"), std::string::npos);
  std::ifstream csv(path("out.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t [s],q1 [rad],dq1 [rad/s]", 0), 0u) << header;
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 501);
}

TEST_F(Cli, JsonOutputParsesAsMetrics) {
  const CliResult result = runCli("run --preset default --json");
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_NE(result.output.find("\"iae\""), std::string::npos);
  EXPECT_NE(result.output.find("\"status\": \"finished\""), std::string::npos);
}

TEST_F(Cli, CompareRunsEachController) {
  const CliResult result = runCli("compare --preset s4_6_1_model_uncertainty --controllers ctc,psmc --json");
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_NE(result.output.find("\"kind\": \"ctc\""), std::string::npos);
  EXPECT_NE(result.output.find("\"kind\": \"psmc\""), std::string::npos);
}

TEST_F(Cli, BadInputGivesOneLineAndExitTwoAndNoCsv) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{\"name\": ", "malformed JSON"},
      {R"({"controller": {"kind": "lqr"}})", "unknown controller"},
      {R"({"controller": {"kind": "ctc", "parameters": {"kp": -5}}})", "kp1"},
      {R"({"simulation": {"step": 0}})", "simulation.step"},
      {R"({"simulation": {"duration": -1}})", "simulation.duration"},
      {R"({"unknown": 1})", "unknown key"},
  };
  for (const auto& [json, expected] : cases) {
    const std::string scenario = write("bad.json", json);
    const CliResult result = runCli("run " + scenario + " --csv " + path("bad.csv"));
    EXPECT_EQ(result.exitCode, 2) << json << "\n" << result.output;
    EXPECT_EQ(lineCount(result.output), 1) << result.output;
    EXPECT_NE(result.output.find(expected), std::string::npos) << result.output;
    EXPECT_FALSE(fs::exists(path("bad.csv")));
  }
  EXPECT_EQ(runCli("run " + path("does_not_exist.json")).exitCode, 2);
  EXPECT_EQ(runCli("frobnicate").exitCode, 2);
}

TEST_F(Cli, DivergingGainsExitThreeWithoutCsv) {
  const std::string scenario = write("diverge.json", R"({
      "controller": {"kind": "ctc", "parameters": {"kp": 100000, "kd": 1000}},
      "simulation": {"controller_mode": "sampled", "control_period": 0.02, "state_bound": 1000}})");
  const CliResult result = runCli("run " + scenario + " --csv " + path("d.csv"));
  EXPECT_EQ(result.exitCode, 3) << result.output;
  EXPECT_NE(result.output.find("diverged at t = "), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(path("d.csv")));
  for (const auto& entry : fs::directory_iterator(folder_))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
}

TEST_F(Cli, UnwritableCsvPathIsAnErrorNotACrash) {
  const CliResult result = runCli("run --preset default --csv " + path("no/such/folder/out.csv"));
  EXPECT_EQ(result.exitCode, 4) << result.output;  // an output that cannot be written: exit 4 (README)
  EXPECT_NE(result.output.find("cannot write"), std::string::npos) << result.output;
}

TEST_F(Cli, PresetsListsTheThesisExperiments) {
  const CliResult result = runCli("presets");
  ASSERT_EQ(result.exitCode, 0);
  for (const char* name : {"s4_6_1_model_uncertainty", "s4_6_2_noise", "s4_6_3_disturbance", "s4_14_from_rest",
                           "s5_5_from_rest"})
    EXPECT_NE(result.output.find(name), std::string::npos) << name;
}

}  // namespace
