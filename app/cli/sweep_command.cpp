// armlab-cli sweep / sweep-merge: robustness sweeps (issue 12, docs/sweeps.md). One process runs a shard of the
// draws on every core (oneTBB); under mpirun each rank runs one shard and rank 0 joins them; batch schedulers run
// shards as separate tasks (--shard K/M, --emit-slurm) and sweep-merge joins them. Every path gives the same bytes.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#ifdef ARMLAB_HAVE_MPI
#include <mpi.h>
#endif

#include <nlohmann/json.hpp>

#include "armlab/sweep/sweep_presets.hpp"
#include "armlab/sweep/sweep_runner.hpp"
#include "armlab/util/atomic_file.hpp"
#include "armlab/util/error.hpp"
#include "cli_command.hpp"
#include "program_launch.hpp"

namespace armlab::cli {
namespace {

namespace fs = std::filesystem;
using namespace armlab::sweep;

bool wantsHelp(const std::vector<std::string>& args) {
  for (const auto& a : args)
    if (a == "--help" || a == "-h") return true;
  return false;
}
int printUsage(const std::string& name) {
  for (const auto& command : commands())
    if (command.name == name) std::cout << command.usage << '\n';
  return 0;
}

std::atomic<bool> interrupted{false};
extern "C" void onInterrupt(int) { interrupted.store(true); }

struct SweepOptions {
  std::string specPath, preset, outFolder;
  int threads = 0;
  bool resume = false;
  bool quiet = false;
  std::uint64_t shard = 0, shards = 0;  // shards = 0: not given
  std::string slurmPath;
  std::uint64_t slurmShards = 0;
  bool listPresets = false;
  std::string showPreset;
  bool haveDraw = false;
  std::uint64_t draw = 0;
  std::string saveScenarioPath;
};

std::uint64_t parseCount(const std::string& text, const std::string& option) {
  require(!text.empty() && text.find_first_not_of("0123456789") == std::string::npos,
          "option " + option + " needs a whole number (got \"" + text + "\")");
  return std::stoull(text);
}

SweepOptions parseSweepOptions(const std::vector<std::string>& args) {
  SweepOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      require(i + 1 < args.size(), "option " + a + " needs a value");
      return args[++i];
    };
    if (a == "--out") o.outFolder = value();
    else if (a == "--preset") o.preset = value();
    else if (a == "--threads") {
      o.threads = static_cast<int>(parseCount(value(), a));
      require(o.threads >= 1 && o.threads <= 1024, "option --threads must be in [1, 1024]");
    } else if (a == "--resume") o.resume = true;
    else if (a == "--quiet") o.quiet = true;
    else if (a == "--shard") {
      const std::string text = value();
      const auto slash = text.find('/');
      require(slash != std::string::npos, "option --shard needs K/M, e.g. 0/3 (got \"" + text + "\")");
      o.shard = parseCount(text.substr(0, slash), a);
      o.shards = parseCount(text.substr(slash + 1), a);
      require(o.shards >= 1 && o.shard < o.shards, "option --shard K/M needs 0 <= K < M (got " + text + ")");
    } else if (a == "--emit-slurm") o.slurmPath = value();
    else if (a == "--shards") {
      o.slurmShards = parseCount(value(), a);
      require(o.slurmShards >= 1 && o.slurmShards <= 1000000, "option --shards must be in [1, 1e6]");
    } else if (a == "--list-presets") o.listPresets = true;
    else if (a == "--show-preset") o.showPreset = value();
    else if (a == "--draw") {
      o.draw = parseCount(value(), a);
      o.haveDraw = true;
    } else if (a == "--save-scenario") o.saveScenarioPath = value();
    else if (!a.empty() && a[0] == '-') throw InputError("unknown option " + a + " (see 'armlab-cli sweep --help')");
    else {
      require(o.specPath.empty(), "only one sweep file may be given (got " + a + ")");
      o.specPath = a;
    }
  }
  return o;
}

/// "draws 120/1000  41.3 draws/s  ETA 21 s" on one terminal line, redrawn at most 10 times a second.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled), start_(std::chrono::steady_clock::now()) {}
  void update(std::uint64_t done, std::uint64_t total, std::uint64_t resumed) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done != total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double seconds = std::chrono::duration<double>(now - start_).count();
    const double rate = seconds > 0 ? static_cast<double>(done - resumed) / seconds : 0.0;
    constexpr int width = 30;
    const int filled = total ? static_cast<int>(width * static_cast<double>(done) / static_cast<double>(total)) : width;
    std::ostringstream line;
    line << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
         << std::string(static_cast<std::size_t>(width - filled), '.') << "] draws " << done << "/" << total << "  "
         << std::fixed << std::setprecision(1) << rate << " draws/s";
    if (rate > 0 && done < total) line << "  ETA " << std::setprecision(0) << static_cast<double>(total - done) / rate << " s";
    line << "   ";
    std::cerr << line.str() << std::flush;
    drawn_ = true;
  }
  void finish() {
    if (enabled_ && drawn_) std::cerr << '\n';
  }

 private:
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

/// A few lines from summary.json: per controller the finished and diverged counts and the IAE of each joint with
/// its interval (every other metric is in the summary files).
void printSummary(const std::string& folder) {
  std::ifstream in(fs::path(folder) / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  std::cout << std::left << std::setw(34) << "controller" << std::right << std::setw(7) << "ok" << std::setw(10)
            << "diverged";
  const auto& first = summary["controllers"][0]["metrics"];
  std::vector<std::string> iae;
  for (auto it = first.begin(); it != first.end(); ++it)
    if (it.key().rfind("iae_", 0) == 0) iae.push_back(it.key());
  for (const auto& key : iae) std::cout << "  " << std::left << std::setw(30) << (key + " mean [95 % CI]");
  std::cout << '\n';
  for (const auto& c : summary["controllers"]) {
    std::cout << std::left << std::setw(34) << c["label"].get<std::string>().substr(0, 33) << std::right << std::setw(7)
              << c["ok"].get<int>() << std::setw(10) << c["diverged"].get<int>();
    for (const auto& key : iae) {
      const auto& m = c["metrics"][key];
      std::ostringstream cell;
      if (m["mean"].is_null()) cell << "-";
      else
        cell << std::setprecision(4) << m["mean"].get<double>() << " [" << m["mean_ci95"][0].get<double>() << ", "
             << m["mean_ci95"][1].get<double>() << "]";
      std::cout << "  " << std::left << std::setw(30) << cell.str();
    }
    std::cout << '\n';
  }
}

SweepSpec specFrom(const SweepOptions& o) {
  require(o.specPath.empty() != o.preset.empty(),
          "give exactly one of SPEC.json or --preset NAME (see 'armlab-cli sweep --list-presets')");
  return o.preset.empty() ? loadSweepSpec(o.specPath) : loadSweepPreset(o.preset);
}

std::string shellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

int emitSlurm(const SweepOptions& o, const SweepSpec& spec) {
  require(o.slurmShards >= 1, "--emit-slurm needs --shards M (the job array's size)");
  require(!o.outFolder.empty(), "--emit-slurm needs --out DIR (a folder every task can write, e.g. on a shared file system)");
  const std::string cli = fs::canonical("/proc/self/exe").string();
  const std::string folder = fs::absolute(o.outFolder).lexically_normal().string();
  const std::string source = o.preset.empty() ? shellQuote(fs::absolute(o.specPath).lexically_normal().string())
                                              : "--preset " + shellQuote(o.preset);
  const int threads = o.threads > 0 ? o.threads : 1;
  std::ostringstream script;
  script << "#!/bin/bash\n"
         << "# Slurm job array for the ArmLab sweep \"" << spec.name << "\" (" << spec.drawCount() << " draws x "
         << spec.controllerCount() << " controllers), written by armlab-cli sweep --emit-slurm.\n"
         << "# Each task runs one shard (SLURM_ARRAY_TASK_ID = K of " << o.slurmShards
         << ") into the shared folder; when all are done, join them:\n"
         << "#   sbatch --dependency=afterok:<this job id> --wrap \"" << cli << " sweep-merge " << folder << "\"\n"
         << "# A task that was preempted or failed resumes its own shard when resubmitted (--resume).\n"
         << "#SBATCH --job-name=armlab-sweep\n"
         << "#SBATCH --array=0-" << (o.slurmShards - 1) << "\n"
         << "#SBATCH --cpus-per-task=" << threads << "\n"
         << "#SBATCH --output=" << folder << "/slurm-%A_%a.out\n"
         << "set -euo pipefail\n"
         << ": \"${SLURM_ARRAY_TASK_ID:?this script runs as a Slurm array task (sbatch), or set it by hand}\"\n"
         << "ARMLAB_CLI=\"${ARMLAB_CLI:-" << cli << "}\"\n"
         << "\"$ARMLAB_CLI\" sweep " << source << " --out " << shellQuote(folder) << " --shard \"${SLURM_ARRAY_TASK_ID}/"
         << o.slurmShards << "\" --threads \"${SLURM_CPUS_PER_TASK:-" << threads << "}\" --resume --quiet\n";
  const std::string text = script.str();
  // The folder must exist when the job is submitted: Slurm opens the tasks' --output files in it.
  prepareFolder(spec, folder);
  writeFileAtomically(o.slurmPath, [&](std::ostream& out) { out << text; });
  fs::permissions(o.slurmPath, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  std::cout << "wrote " << o.slurmPath << ": sbatch it, then sweep-merge " << folder << '\n';
  return 0;
}

struct MpiWorld {
  int rank = 0, size = 1;
  bool active = false;
};

/// Whether mpirun started this process (OpenMPI or PMI variables set).
[[maybe_unused]] bool launchedByMpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

/// MPI is started only when the process was launched by mpirun: the same binary runs alone without an MPI runtime.
MpiWorld startMpiIfLaunched() {
  MpiWorld world;
#ifdef ARMLAB_HAVE_MPI
  if (launchedByMpirun()) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &world.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &world.size);
    world.active = true;
  }
#endif
  return world;
}

/// Under MPI: true if any rank's flag is true (errors and interrupts are decided together, so no rank waits for
/// one that left). A rank that gets here first sleeps while it waits: OpenMPI's blocking collectives poll at full
/// speed, so a rank done with its shard took a core from the others (and from rank 0's join of the shards, whose
/// bootstrap runs on every core of the node); that capped two ranks on two cores at 1.6× (issue 12). A millisecond
/// of latency per call is nothing beside a shard.
bool anyRank(const MpiWorld& world, bool flag) {
#ifdef ARMLAB_HAVE_MPI
  if (world.active) {
    int local = flag ? 1 : 0, global = 0;
    MPI_Request request;
    MPI_Iallreduce(&local, &global, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &request);
    for (int done = 0;;) {
      MPI_Test(&request, &done, MPI_STATUS_IGNORE);
      if (done) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return global != 0;
  }
#endif
  (void)world;
  return flag;
}

void stopMpi(const MpiWorld& world) {
#ifdef ARMLAB_HAVE_MPI
  if (world.active) MPI_Finalize();
#endif
  (void)world;
}

int defaultThreads(const MpiWorld& world) {
  if (!world.active) return 0;
  // Ranks on one node share its cores.
  const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  const int ranksHere = local ? std::max(1, std::atoi(local)) : 1;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / ranksHere);
}

int runSweep(const SweepOptions& o) {
  require(!o.outFolder.empty(), "sweep needs --out DIR (see 'armlab-cli sweep --help')");
  MpiWorld world = startMpiIfLaunched();
  require(!(world.active && world.size > 1 && o.shards > 0), "--shard is for batch tasks; under mpirun each rank is a shard");
  SweepSpec spec;
  // Errors are held until every rank has heard of them (anyRank), then rethrown as what they were: bad input
  // stays exit 2.
  std::string error;
  bool inputError = false;
  auto attempt = [&](const std::function<void()>& work) {
    try {
      work();
    } catch (const InputError& e) {
      error = e.what();
      inputError = true;
    } catch (const std::exception& e) {
      error = e.what();
    }
  };
  auto rethrow = [&] {
    if (inputError) throw InputError(error);
    throw std::runtime_error(error);
  };
  attempt([&] {
    spec = specFrom(o);
    if (world.rank == 0) prepareFolder(spec, o.outFolder);
  });
  if (anyRank(world, !error.empty())) {
    stopMpi(world);
    if (!error.empty()) rethrow();
    return 2;
  }
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
  ShardOptions options;
  options.threads = o.threads > 0 ? o.threads : defaultThreads(world);
  options.resume = o.resume;
  options.stop = &interrupted;
  if (world.active && world.size > 1) {
    options.shard = static_cast<std::uint64_t>(world.rank);
    options.shards = static_cast<std::uint64_t>(world.size);
  } else if (o.shards > 0) {
    options.shard = o.shard;
    options.shards = o.shards;
  }
  ProgressBar bar(!o.quiet && world.rank == 0 && isatty(STDERR_FILENO));
  std::uint64_t resumed = 0;
  options.progress = [&](std::uint64_t done, std::uint64_t total) { bar.update(done, total, resumed); };
  ShardResult result;
  attempt([&] {
    result = runShard(spec, o.outFolder, options);
    resumed = result.resumedDraws;
  });
  bar.finish();
  const bool failed = anyRank(world, !error.empty());
  const bool stopped = anyRank(world, !result.complete);
  if (failed || stopped) {
    stopMpi(world);
    if (!error.empty()) rethrow();
    if (failed) return 1;
    if (world.rank == 0)
      std::cerr << "armlab-cli sweep: interrupted: " << result.doneDraws << " of "
                << result.endDraw - result.firstDraw << " draws of this shard kept in " << o.outFolder
                << "; continue with --resume\n";
    return 130;
  }
  // A batch task (--shard) only writes its shard; a local run or the MPI job joins them here.
  int exitCode = 0;
  if (o.shards == 0 && world.rank == 0) {
    attempt([&] {
      finishSweep(spec, o.outFolder, options.shards);
      if (!o.quiet) {
        std::cout << "sweep " << spec.name << ": " << spec.drawCount() << " draws x " << spec.controllerCount()
                  << " controllers -> " << (fs::path(o.outFolder) / "rows.csv").string() << ", rows.mat, summary.json\n";
        printSummary(o.outFolder);
      }
    });
  }
  if (anyRank(world, !error.empty())) exitCode = 1;
  stopMpi(world);
  if (!error.empty()) rethrow();
  return exitCode;
}

const CommandRegistrar sweepCommand({
    "sweep",
    "run a robustness sweep (Monte-Carlo or factorial draws x every controller) to CSV, MAT and a summary",
    "usage: armlab-cli sweep (SPEC.json | --preset NAME) --out DIR [--threads N] [--resume] [--quiet]\n"
    "       armlab-cli sweep (SPEC.json | --preset NAME) --out DIR --shard K/M [--threads N] [--resume]\n"
    "       armlab-cli sweep (SPEC.json | --preset NAME) --out DIR --emit-slurm SCRIPT --shards M [--threads N]\n"
    "       armlab-cli sweep (SPEC.json | --preset NAME) --draw I [--save-scenario FILE]\n"
    "       armlab-cli sweep --list-presets | --show-preset NAME\n"
    "  --out DIR        output folder: rows.csv, rows.mat, summary.json, summary.csv, pairs.csv (docs/sweeps.md)\n"
    "  --threads N      worker threads (default: every core; under mpirun: the node's cores / its ranks)\n"
    "  --resume         continue an interrupted sweep in DIR: finished draws are kept, not run again\n"
    "  --shard K/M      run only draws [N*K/M, N*(K+1)/M) into DIR/shards (0 <= K < M); join with sweep-merge\n"
    "  --emit-slurm F   write a Slurm job-array script running shard SLURM_ARRAY_TASK_ID of --shards M\n"
    "  --draw I         print the scenario of draw I (or save it with --save-scenario): 'run' reproduces its row\n"
    "  --quiet          no progress bar (it is shown only on a terminal anyway) and no closing line\n"
    "Under 'mpirun -np R armlab-cli sweep ...' each rank runs one shard and rank 0 joins them.\n"
    "Ctrl-C stops after the draws in flight, keeping every finished row (exit 130).\n"
    "exit codes: 0 done, 2 bad input, 130 interrupted (continue with --resume); diverged draws are rows, not errors",
    [](const std::vector<std::string>& args) {
      if (wantsHelp(args)) return printUsage("sweep");
      const SweepOptions o = parseSweepOptions(args);
      if (o.listPresets) {
        for (const auto& name : sweepPresetNames()) {
          const SweepSpec spec = loadSweepPreset(name);
          std::cout << std::left << std::setw(28) << name << spec.description << '\n';
        }
        return 0;
      }
      if (!o.showPreset.empty()) {
        std::cout << sweepPresetText(o.showPreset);
        return 0;
      }
      if (o.haveDraw) {
        const SweepSpec spec = specFrom(o);
        require(o.draw < spec.drawCount(), "draw " + std::to_string(o.draw) + " is out of range (the sweep has " +
                                               std::to_string(spec.drawCount()) + " draws)");
        Scenario scenario = scenarioForDraw(spec, o.draw);
        scenario.name = spec.name + " draw " + std::to_string(o.draw);
        if (o.saveScenarioPath.empty()) std::cout << serializeScenario(scenario);
        else saveScenario(scenario, o.saveScenarioPath);
        return 0;
      }
      if (!o.slurmPath.empty()) return emitSlurm(o, specFrom(o));
#ifdef ARMLAB_MPI_HANDOFF
      // armlab-cli links no MPI (its libraries cost every command's start-up, issue 16): under mpirun each rank
      // becomes armlab-sweep-mpi, this command built with MPI, with the same arguments and process.
      if (launchedByMpirun()) {
        std::vector<std::string> mpiArgs{"sweep"};
        mpiArgs.insert(mpiArgs.end(), args.begin(), args.end());
        replaceProcess(siblingProgram("ARMLAB_SWEEP_MPI", "armlab-sweep-mpi"), mpiArgs,
                       "build the armlab-sweep-mpi target, or set ARMLAB_SWEEP_MPI");
      }
#endif
      return runSweep(o);
    }});

const CommandRegistrar sweepMergeCommand({
    "sweep-merge",
    "join the shards of a sweep (--shard K/M tasks) into rows.csv, rows.mat and the summary",
    "usage: armlab-cli sweep-merge DIR\n"
    "  DIR is the --out folder the shards were written to; every shard K of M must be finished.\n"
    "  The result is byte for byte the one a single 'armlab-cli sweep' would have written.",
    [](const std::vector<std::string>& args) {
      if (wantsHelp(args)) return printUsage("sweep-merge");
      require(args.size() == 1 && args[0][0] != '-', "usage: armlab-cli sweep-merge DIR");
      const SweepSpec spec = loadFolderSpec(args[0]);
      finishSweep(spec, args[0], shardCountInFolder(args[0]));
      std::cout << "merged " << (fs::path(args[0]) / "rows.csv").string() << '\n';
      return 0;
    }});

}  // namespace
}  // namespace armlab::cli
