// armlab-cli sweep end to end (issue 12): the same bytes at 1 and 2 threads, as 3 shards merged, through the Slurm
// script's body, under mpirun -np 2; --resume after a kill and after Ctrl-C; a draw re-run alone reproduces its
// row; a diverging draw is a row; bad input is exit 2 naming the factor.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

struct CliResult {
  int exitCode;
  std::string output;
};

CliResult runShell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), output};
}

CliResult runCli(const std::string& arguments) { return runShell(std::string(ARMLAB_CLI_PATH) + " " + arguments); }

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else out.back().push_back(c);
  }
  return out;
}

const char* const kOutputs[] = {"rows.csv", "rows.mat", "summary.json", "summary.csv", "pairs.csv"};

// §4.6.2's three controllers on 1 s runs: 24 draws run in well under a second.
const char* const kSpec = R"({
  "name": "test", "base": {"preset": "s4_6_2_noise"}, "seed": 11,
  "design": {"kind": "monte_carlo", "samples": 24, "latin_hypercube": true},
  "factors": [
    {"path": "perturbations.mass_percent", "distribution": {"kind": "uniform", "min": -20, "max": 20}},
    {"path": "perturbations.noise.position", "distribution": {"kind": "normal", "mean": 0.015, "sd": 0.005, "min": 0, "max": 0.03}},
    {"path": "seed", "distribution": {"kind": "uniform", "min": 1, "max": 1000000000}, "integer": true},
    {"path": "controllers[1].parameters.k", "distribution": {"kind": "log_uniform", "min": 30, "max": 80}},
    {"path": "simulation.duration", "distribution": {"kind": "list", "values": [1]}}]})";

class SweepCli : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("armlab_sweep_test_" + std::to_string(::getpid()) + "_" +
                                           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(folder_ / name) << text;
    return (folder_ / name).string();
  }
  std::string path(const std::string& name) const { return (folder_ / name).string(); }
  void expectSameOutputs(const std::string& a, const std::string& b) {
    for (const char* file : kOutputs) {
      ASSERT_TRUE(fs::exists(fs::path(a) / file)) << a << "/" << file;
      ASSERT_TRUE(fs::exists(fs::path(b) / file)) << b << "/" << file;
      EXPECT_TRUE(readFile(fs::path(a) / file) == readFile(fs::path(b) / file)) << file << " differs: " << a << " vs " << b;
    }
  }
  fs::path folder_;
};

TEST_F(SweepCli, SameBytesAtOneAndTwoThreadsAndAsMergedShards) {
  const std::string spec = write("spec.json", kSpec);
  ASSERT_EQ(runCli("sweep " + spec + " --out " + path("one") + " --threads 1").exitCode, 0);
  ASSERT_EQ(runCli("sweep " + spec + " --out " + path("two") + " --threads 2 --quiet").exitCode, 0);
  expectSameOutputs(path("one"), path("two"));
  for (int k : {2, 0, 1}) {  // any order
    const CliResult shard = runCli("sweep " + spec + " --out " + path("shards") + " --shard " + std::to_string(k) + "/3");
    ASSERT_EQ(shard.exitCode, 0) << shard.output;
  }
  EXPECT_FALSE(fs::exists(path("shards") + "/rows.csv"));  // a shard task does not join
  const CliResult merge = runCli("sweep-merge " + path("shards"));
  ASSERT_EQ(merge.exitCode, 0) << merge.output;
  expectSameOutputs(path("one"), path("shards"));

  const std::vector<std::string> rows = lines(readFile(path("one") + "/rows.csv"));
  ASSERT_EQ(rows.size(), 1u + 24 * 3);
  EXPECT_EQ(rows[0].rfind("draw,controller,label,perturbations.mass_percent,perturbations.noise.position,seed,"
                          "controllers[1].parameters.k,simulation.duration,status,diverged_time,diverged_joint,iae_1,",
                          0),
            0u)
      << rows[0];
  // Paired: the three controllers of a draw share its drawn values.
  for (std::size_t draw = 0; draw < 24; ++draw) {
    const auto a = fields(rows[1 + 3 * draw]), c = fields(rows[3 + 3 * draw]);
    EXPECT_EQ(a[0], std::to_string(draw));
    for (int f = 3; f < 8; ++f) EXPECT_EQ(a[f], c[f]);
    EXPECT_EQ(a[8], "ok");
  }
  const nlohmann::json summary = nlohmann::json::parse(readFile(path("one") + "/summary.json"));
  ASSERT_EQ(summary["controllers"].size(), 3u);
  ASSERT_EQ(summary["pairs"].size(), 3u);
  const auto& iae = summary["controllers"][0]["metrics"]["iae_1"];
  EXPECT_EQ(iae["n"], 24);
  EXPECT_LE(iae["mean_ci95"][0].get<double>(), iae["mean"].get<double>());
  EXPECT_GE(iae["mean_ci95"][1].get<double>(), iae["mean"].get<double>());
}

TEST_F(SweepCli, EveryControllerKindGivesTheSameBytesAtTwoThreads) {
  // Controllers with internal state (adaptive, neural) run concurrently in one process: nothing may be shared.
  const std::string spec = write("kinds.json", R"({"name": "kinds", "base": {"preset": "s4_6_2_noise", "set": {
      "simulation.duration": 0.5, "controllers": [{"kind": "pid"}, {"kind": "ctc"}, {"kind": "smc_sign"},
      {"kind": "smc_sat"}, {"kind": "psmc"}, {"kind": "hybrid"}, {"kind": "adaptive_pdsmc"}, {"kind": "hji_nn"},
      {"kind": "rbf_ctc"}]}},
    "design": {"kind": "monte_carlo", "samples": 12},
    "factors": [{"path": "perturbations.mass_percent", "distribution": {"kind": "uniform", "min": -20, "max": 20}}]})");
  ASSERT_EQ(runCli("sweep " + spec + " --out " + path("one") + " --threads 1 --quiet").exitCode, 0);
  ASSERT_EQ(runCli("sweep " + spec + " --out " + path("two") + " --threads 2 --quiet").exitCode, 0);
  expectSameOutputs(path("one"), path("two"));
  EXPECT_EQ(lines(readFile(path("one") + "/rows.csv")).size(), 1u + 12 * 9);
}

TEST_F(SweepCli, MatFileReadsBackInScipy) {
  // An independent reader (scipy.io.loadmat, Debian python3-scipy) must load rows.mat and find rows.csv's numbers.
  const std::string spec = write("spec.json", kSpec);
  ASSERT_EQ(runCli("sweep " + spec + " --out " + path("out") + " --quiet").exitCode, 0);
  const std::string script = write("check.py", R"(import csv, math, sys
import scipy.io
m = scipy.io.loadmat(sys.argv[1] + "/rows.mat")
rows = list(csv.DictReader(open(sys.argv[1] + "/rows.csv")))
assert m["iae_1"].shape == (len(rows), 1), m["iae_1"].shape
for i, r in enumerate(rows):
    assert m["iae_1"][i, 0] == float(r["iae_1"]), (i, m["iae_1"][i, 0], r["iae_1"])
    assert m["factor_perturbations_mass_percent"][i, 0] == float(r["perturbations.mass_percent"])
    assert m["status"][i, 0] == {"ok": 0, "diverged": 1, "failed": 2}[r["status"]]
    assert m["labels"][int(r["controller"])].strip() == r["label"], (m["labels"], r["label"])
assert [p.strip() for p in m["factor_paths"]][3] == "controllers[1].parameters.k"
print("scipy ok", len(rows))
)");
  const CliResult check = runShell("/usr/bin/python3 " + script + " " + path("out"));
  ASSERT_EQ(check.exitCode, 0) << check.output;
  EXPECT_NE(check.output.find("scipy ok 72"), std::string::npos) << check.output;
}

TEST_F(SweepCli, SlurmScriptBodyRunsEachShard) {
  const std::string spec = write("spec.json", kSpec);
  const CliResult emit = runCli("sweep " + spec + " --out " + path("slurm") + " --emit-slurm " + path("job.sh") +
                                " --shards 3");
  ASSERT_EQ(emit.exitCode, 0) << emit.output;
  const std::string script = readFile(path("job.sh"));
  EXPECT_NE(script.find("#SBATCH --array=0-2"), std::string::npos) << script;
  EXPECT_NE(script.find("--shard \"${SLURM_ARRAY_TASK_ID}/3\""), std::string::npos) << script;
  // What each array task runs, without a cluster: the script with the variable the scheduler sets.
  for (int task = 0; task < 3; ++task) {
    const CliResult run = runShell("SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash " + path("job.sh"));
    ASSERT_EQ(run.exitCode, 0) << run.output;
  }
  EXPECT_NE(runShell("bash " + path("job.sh")).exitCode, 0);  // outside an array task it refuses
  ASSERT_EQ(runCli("sweep-merge " + path("slurm")).exitCode, 0);
  ASSERT_EQ(runCli("sweep " + spec + " --out " + path("local") + " --quiet").exitCode, 0);
  expectSameOutputs(path("local"), path("slurm"));
}

TEST_F(SweepCli, MpiRanksGiveTheLocalBytes) {
  const std::string mpirun = ARMLAB_MPIRUN;
  ASSERT_FALSE(mpirun.empty()) << "mpirun not found: scripts/setup.sh installs openmpi-bin";
  const std::string spec = write("spec.json", kSpec);
  ASSERT_EQ(runCli("sweep " + spec + " --out " + path("local") + " --quiet").exitCode, 0);
  // CI runs as root: OpenMPI needs both variables; two ranks on any machine need --oversubscribe.
  const CliResult mpi = runShell("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + mpirun +
                                 " -np 2 --oversubscribe " + ARMLAB_CLI_PATH + " sweep " + spec + " --out " +
                                 path("mpi") + " --quiet");
  ASSERT_EQ(mpi.exitCode, 0) << mpi.output;
  EXPECT_TRUE(fs::exists(path("mpi") + "/shards/shard-1-of-2.csv"));  // the gather went through shard files
  expectSameOutputs(path("local"), path("mpi"));
}

TEST_F(SweepCli, DrawReRunAloneReproducesItsRow) {
  const std::string spec = write("spec.json", kSpec);
  ASSERT_EQ(runCli("sweep " + spec + " --out " + path("out") + " --quiet").exitCode, 0);
  const std::vector<std::string> rows = lines(readFile(path("out") + "/rows.csv"));
  const std::vector<std::string> header = fields(rows[0]);
  constexpr int draw = 17;
  ASSERT_EQ(runCli("sweep " + spec + " --draw " + std::to_string(draw) + " --save-scenario " + path("draw.json")).exitCode, 0);
  const CliResult run = runCli("run " + path("draw.json") + " --json");
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const nlohmann::json json = nlohmann::json::parse(run.output);
  ASSERT_EQ(json["runs"].size(), 3u);
  int compared = 0;
  for (int c = 0; c < 3; ++c) {
    const std::vector<std::string> row = fields(rows[1 + 3 * draw + c]);
    ASSERT_EQ(row[0], std::to_string(draw));
    EXPECT_EQ(row[2], json["runs"][c]["label"]);
    for (std::size_t col = 11; col < header.size(); ++col) {
      const auto underscore = header[col].rfind('_');
      const std::string key = header[col].substr(0, underscore);
      const int joint = std::stoi(header[col].substr(underscore + 1)) - 1;
      const auto& value = json["runs"][c]["joints"][joint][key];
      const double fromRow = std::strtod(row[col].c_str(), nullptr);
      if (value.is_null()) {
        EXPECT_TRUE(std::isnan(fromRow)) << header[col];
      } else {
        EXPECT_EQ(fromRow, value.get<double>()) << header[col] << " of controller " << c;  // bit for bit
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 50);
}

TEST_F(SweepCli, ResumeAfterKillGivesTheFullIdenticalOutput) {
  // 10 s runs: each draw takes tens of milliseconds, so the kill lands mid-sweep.
  std::string spec = kSpec;
  spec.replace(spec.find("\"values\": [1]"), 13, "\"values\": [10]");
  spec.replace(spec.find("\"samples\": 24"), 13, "\"samples\": 48");  // ~0.5 s at one thread on a quiet machine
  const std::string specPath = write("spec.json", spec);
  ASSERT_EQ(runCli("sweep " + specPath + " --out " + path("reference") + " --quiet --threads 2").exitCode, 0);
  const pid_t child = fork();
  if (child == 0) {
    execl(ARMLAB_CLI_PATH, ARMLAB_CLI_PATH, "sweep", specPath.c_str(), "--out", path("killed").c_str(), "--quiet",
          "--threads", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  const std::string partial = path("killed") + "/shards/shard-0-of-1.partial";
  for (int i = 0; i < 500; ++i) {  // until a few draws are on disk
    if (fs::exists(partial) && lines(readFile(partial)).size() >= 12) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before it was killed";
  const std::size_t kept = lines(readFile(partial)).size();
  EXPECT_GE(kept, 12u);
  EXPECT_LT(kept, 144u);
  EXPECT_FALSE(fs::exists(path("killed") + "/rows.csv"));
  // Without --resume the folder is not overwritten.
  const CliResult refused = runCli("sweep " + specPath + " --out " + path("killed") + " --quiet");
  EXPECT_EQ(refused.exitCode, 2) << refused.output;
  EXPECT_NE(refused.output.find("--resume"), std::string::npos) << refused.output;
  const CliResult resumed = runCli("sweep " + specPath + " --out " + path("killed") + " --resume --quiet");
  ASSERT_EQ(resumed.exitCode, 0) << resumed.output;
  expectSameOutputs(path("reference"), path("killed"));
}

TEST_F(SweepCli, CtrlCKeepsFinishedRowsAndResumes) {
  std::string spec = kSpec;
  spec.replace(spec.find("\"values\": [1]"), 13, "\"values\": [10]");
  spec.replace(spec.find("\"samples\": 24"), 13, "\"samples\": 48");  // ~0.5 s at one thread on a quiet machine
  const std::string specPath = write("spec.json", spec);
  const pid_t child = fork();
  if (child == 0) {
    execl(ARMLAB_CLI_PATH, ARMLAB_CLI_PATH, "sweep", specPath.c_str(), "--out", path("stopped").c_str(), "--quiet",
          "--threads", "2", static_cast<char*>(nullptr));
    _exit(127);
  }
  const std::string partial = path("stopped") + "/shards/shard-0-of-1.partial";
  for (int i = 0; i < 500; ++i) {
    if (fs::exists(partial) && lines(readFile(partial)).size() >= 6) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 130) << "a clean stop, not a finished run or a crash";
  const std::string text = readFile(partial);
  EXPECT_EQ(lines(text).size() % 3, 0u) << "whole draws only";
  EXPECT_EQ(text.back(), '\n');
  ASSERT_EQ(runCli("sweep " + specPath + " --out " + path("stopped") + " --resume --quiet --threads 2").exitCode, 0);
  ASSERT_EQ(runCli("sweep " + specPath + " --out " + path("reference") + " --quiet --threads 1").exitCode, 0);
  expectSameOutputs(path("reference"), path("stopped"));
}

TEST_F(SweepCli, DivergingDrawIsARowWithItsStatus) {
  // A state bound of 0.2 rad is crossed on the way to the 4.57 trajectory: the run stops as diverged.
  const std::string spec = write("spec.json", R"({"name": "diverging", "base": {"preset": "s4_6_2_noise"},
    "design": {"kind": "factorial"},
    "factors": [{"path": "simulation.state_bound", "distribution": {"kind": "list", "values": [10000, 0.2]}},
                {"path": "simulation.duration", "distribution": {"kind": "list", "values": [1]}}]})");
  const CliResult run = runCli("sweep " + spec + " --out " + path("out") + " --quiet");
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const std::vector<std::string> rows = lines(readFile(path("out") + "/rows.csv"));
  ASSERT_EQ(rows.size(), 1u + 2 * 3);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(fields(rows[1 + c])[5], "ok");
    const std::vector<std::string> row = fields(rows[4 + c]);
    EXPECT_EQ(row[5], "diverged") << rows[4 + c];
    const double time = std::strtod(row[6].c_str(), nullptr);
    EXPECT_GT(time, 0.0);
    EXPECT_LT(time, 1.0);
    EXPECT_TRUE(row[7] == "1" || row[7] == "2") << "joint " << row[7];
    EXPECT_EQ(row[8], "nan");  // no metrics of a stopped run
  }
  const nlohmann::json summary = nlohmann::json::parse(readFile(path("out") + "/summary.json"));
  EXPECT_EQ(summary["controllers"][0]["diverged"], 1);
  EXPECT_DOUBLE_EQ(summary["controllers"][0]["divergence_rate"].get<double>(), 0.5);
  EXPECT_EQ(summary["controllers"][0]["metrics"]["iae_1"]["n"], 1);
}

TEST_F(SweepCli, BadInputIsExitTwoNamingIt) {
  const std::string spec = write("bad.json", R"({"base": {"preset": "s4_6_2_noise"}, "design": {"samples": 3},
    "factors": [{"path": "perturbations.mass_pct", "distribution": {"kind": "uniform", "min": 0, "max": 1}}]})");
  const CliResult bad = runCli("sweep " + spec + " --out " + path("out"));
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.output.find("perturbations.mass_pct"), std::string::npos) << bad.output;
  EXPECT_EQ(std::count(bad.output.begin(), bad.output.end(), '\n'), 1) << bad.output;
  EXPECT_EQ(runCli("sweep " + spec).exitCode, 2);
  EXPECT_EQ(runCli("sweep --preset s4_6_mass_noise --out " + path("x") + " --shard 3/3").exitCode, 2);
  EXPECT_EQ(runCli("sweep-merge " + path("nothing")).exitCode, 2);
  // A folder holds one sweep: another spec (here another seed) into it is refused, naming sweep.json.
  std::string other = kSpec;
  other.replace(other.find("\"seed\": 11"), 10, "\"seed\": 12");
  ASSERT_EQ(runCli("sweep " + write("a.json", kSpec) + " --out " + path("one") + " --quiet").exitCode, 0);
  const CliResult different = runCli("sweep " + write("b.json", other) + " --out " + path("one") + " --resume");
  EXPECT_EQ(different.exitCode, 2);
  EXPECT_NE(different.output.find("sweep.json differs"), std::string::npos) << different.output;
  for (const char* help : {"sweep --help", "sweep -h", "sweep-merge --help", "sweep-merge -h"}) {
    const CliResult usage = runCli(help);
    EXPECT_EQ(usage.exitCode, 0) << help;
    EXPECT_NE(usage.output.find("usage: armlab-cli sweep"), std::string::npos) << help;
  }
  const CliResult list = runCli("sweep --list-presets");
  EXPECT_EQ(list.exitCode, 0);
  EXPECT_NE(list.output.find("s4_6_mass_noise"), std::string::npos) << list.output;
}

}  // namespace
