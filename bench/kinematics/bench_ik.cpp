// IK benchmark (issue 4): 10,000 random reachable targets with random initial guesses (fixed seed) per solver
// and model; success = full-pose check ‖Δp‖ ≤ 1e-6 m and ‖Δθ‖ ≤ 1e-6 rad on FK of the returned joints. KDL's
// ChainIkSolverPos_LMA (full-pose weights) and ChainIkSolverPos_NR_JL run in the same program on the same targets.
// Counters: success_pct, in_limits_pct (success with the joints inside their limits; KDL's LMA ignores limits),
// median_us, p95_us, max_us (wall time per solve; compare the Time and CPU columns to see whether the run was
// preempted), mean_iterations. Also the fuzzy inference time per call.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <random>
#include <vector>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include "armlab/ik/fuzzy.hpp"
#include "armlab/ik/ik_solver.hpp"
#include "armlab/kinematics/models.hpp"
#include "kdl_bridge.hpp"

namespace armlab {
namespace {

constexpr int kTargets = 10000;
constexpr double kCheckTolerance = 1e-6;

struct Problem {
  std::vector<Vector> initialGuesses;
  std::vector<Eigen::Isometry3d> targets;
};

Problem makeProblem(const KinematicChain& chain) {
  std::mt19937_64 random(20261214);
  Problem problem;
  for (int k = 0; k < kTargets; ++k) {
    problem.targets.push_back(forwardKinematics(chain, sampleConfiguration(chain, random)));
    problem.initialGuesses.push_back(sampleConfiguration(chain, random));
  }
  return problem;
}

bool fullPoseCheck(const KinematicChain& chain, const Vector& q, const Eigen::Isometry3d& target) {
  if (!q.allFinite()) return false;
  const auto error = poseError(target, forwardKinematics(chain, q));
  return error.head<3>().norm() <= kCheckTolerance && error.tail<3>().norm() <= kCheckTolerance;
}

/// solve(k, q) writes the joints for target k into q and returns the iterations used.
void runSuite(benchmark::State& state, const KinematicChain& chain,
              const std::function<int(int, const Problem&, Vector&)>& solve) {
  const Problem problem = makeProblem(chain);
  std::vector<double> micros;
  micros.reserve(kTargets);
  int successes = 0, successesInLimits = 0;
  long iterations = 0;
  const Vector lower = chain.lowerLimits().array() - 1e-9, upper = chain.upperLimits().array() + 1e-9;
  for (auto _ : state) {
    micros.clear();
    successes = 0;
    successesInLimits = 0;
    iterations = 0;
    Vector q(chain.dof());
    for (int k = 0; k < kTargets; ++k) {
      const auto start = std::chrono::steady_clock::now();
      iterations += solve(k, problem, q);
      const auto stop = std::chrono::steady_clock::now();
      micros.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
      if (fullPoseCheck(chain, q, problem.targets[static_cast<std::size_t>(k)])) {
        ++successes;
        if ((q.array() >= lower.array()).all() && (q.array() <= upper.array()).all()) ++successesInLimits;
      }
    }
  }
  std::sort(micros.begin(), micros.end());
  state.counters["success_pct"] = 100.0 * successes / kTargets;
  state.counters["in_limits_pct"] = 100.0 * successesInLimits / kTargets;  // success with q inside the limits
  state.counters["median_us"] = micros[micros.size() / 2];
  state.counters["p95_us"] = micros[static_cast<std::size_t>(0.95 * static_cast<double>(micros.size()))];
  state.counters["max_us"] = micros.back();
  state.counters["mean_iterations"] = static_cast<double>(iterations) / kTargets;
}

IkOptions benchmarkOptions(const std::string& solver) {
  IkOptions options;
  options.tolerance = kCheckTolerance;
  options.weights = TaskWeights::Ones();  // full pose
  if (solver == "jacobian_transpose") options.maxIterations = 2000;
  if (solver == "dls") options.maxIterations = 500;
  if (solver == "pseudo_inverse" || solver == "lm") options.maxIterations = 100;
  if (solver == "lm_restarts") {
    options.maxIterations = 100;
    options.maxAttempts = 100;
    // Capped by attempts, not by wall time: with a 10 ms (and even 50 ms) wall budget a few solves in 10,000 lost
    // their restarts to the scheduler while other builds shared the 2 cores, which made the success rate depend on
    // the machine's load. max_us shows what the cap costs in the worst case.
    options.timeBudget = 0.0;
  }
  return options;
}

void ArmLabSolver(benchmark::State& state, const std::string& model, const std::string& solverName) {
  const KinematicChain chain = makeKinematicModel(model);
  auto solver = makeIkSolver(solverName, chain, benchmarkOptions(solverName));
  IkResult result;
  runSuite(state, chain, [&](int k, const Problem& problem, Vector& q) {
    solver->solve(problem.targets[static_cast<std::size_t>(k)], problem.initialGuesses[static_cast<std::size_t>(k)],
                  result);
    q = result.q;
    return result.iterations;
  });
}

void KdlLma(benchmark::State& state, const std::string& model) {
  const KinematicChain chain = makeKinematicModel(model);
  const KDL::Chain kdlChain = toKdlChain(chain);
  Eigen::Matrix<double, 6, 1> weights = Eigen::Matrix<double, 6, 1>::Ones();  // full-pose weights
  KDL::ChainIkSolverPos_LMA solver(kdlChain, weights, kCheckTolerance, 500, 1e-15);
  KDL::JntArray guess(chain.dof()), out(chain.dof());
  runSuite(state, chain, [&](int k, const Problem& problem, Vector& q) {
    guess.data = problem.initialGuesses[static_cast<std::size_t>(k)];
    solver.CartToJnt(guess, toKdl(problem.targets[static_cast<std::size_t>(k)]), out);
    q = out.data;
    return solver.lastNrOfIter;
  });
}

void KdlNrJl(benchmark::State& state, const std::string& model) {
  const KinematicChain chain = makeKinematicModel(model);
  const KDL::Chain kdlChain = toKdlChain(chain);
  KDL::JntArray lower(chain.dof()), upper(chain.dof());
  lower.data = chain.lowerLimits();
  upper.data = chain.upperLimits();
  KDL::ChainFkSolverPos_recursive fk(kdlChain);
  KDL::ChainIkSolverVel_pinv velocity(kdlChain);
  // NR_JL compares each twist component with eps; 1e-7 per component keeps the norms under the 1e-6 check.
  KDL::ChainIkSolverPos_NR_JL solver(kdlChain, lower, upper, fk, velocity, 100, 1e-7);
  KDL::JntArray guess(chain.dof()), out(chain.dof());
  runSuite(state, chain, [&](int k, const Problem& problem, Vector& q) {
    guess.data = problem.initialGuesses[static_cast<std::size_t>(k)];
    solver.CartToJnt(guess, toKdl(problem.targets[static_cast<std::size_t>(k)]), out);
    q = out.data;
    return 0;  // NR_JL does not report its iteration count
  });
}

void FuzzyInference(benchmark::State& state) {
  const FuzzyPdInference inference = FuzzyPdInference::thesisTable31();
  std::mt19937_64 random(1);
  std::uniform_real_distribution<double> unit(-1.2, 1.2);
  std::vector<double> inputs(1024);
  for (double& value : inputs) value = unit(random);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(inference.evaluate(inputs[k & 1023], inputs[(k + 511) & 1023]));
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
}

void registerAll() {
  for (const std::string model : {"planar_2link", "scara", "puma560"}) {
    for (const std::string& solver : ikSolverNames()) {
      benchmark::RegisterBenchmark(("IK/" + model + "/" + solver).c_str(), ArmLabSolver, model, solver)
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond);
    }
    benchmark::RegisterBenchmark(("IK/" + model + "/kdl_lma").c_str(), KdlLma, model)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("IK/" + model + "/kdl_nr_jl").c_str(), KdlNrJl, model)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("FuzzyInference/table_3_1", FuzzyInference);
}

}  // namespace
}  // namespace armlab

int main(int argc, char** argv) {
  armlab::registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
