#pragma once
// Bounded minimisation of a black-box cost through NLopt (issue 15, item 4): the derivative-free local methods
// (BOBYQA, Nelder–Mead, Subplex) and the global ones (controlled random search, ISRES, DIRECT-L). Every call of the
// cost is kept in order, so a tuning run's whole history can be written out. NLopt's stochastic methods draw from
// one generator seeded here before each run (nlopt::srand), so a fixed seed gives the same evaluations.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace armlab::tune {

struct Evaluation {
  int iteration = 0;  ///< 1-based call number
  std::vector<double> parameters;
  double cost = 0;
};

struct OptimiserSettings {
  std::string algorithm = "LN_BOBYQA";  ///< one of optimiserAlgorithms()
  std::vector<double> lower, upper;     ///< bounds per parameter (finite, lower < upper)
  std::vector<double> start;            ///< within the bounds
  int maxEvaluations = 100;             ///< budget of cost calls (≥ 1)
  std::uint64_t seed = 1;
  /// Relative tolerance on the parameters at which a local method stops before the budget (0: budget only).
  double relativeTolerance = 1e-6;
  /// Asked before every cost call after the first: true ends the run there, with stopReason "STOPPED" and the best
  /// point seen so far (the workbench's Stop button). Called on the optimising thread; empty: never stop.
  std::function<bool()> stopRequested;
  /// Told of every evaluation as it is recorded (a live convergence plot). Called on the optimising thread.
  std::function<void(const Evaluation&)> onEvaluation;
};

struct OptimiserResult {
  std::vector<double> best;  ///< the parameters of the lowest cost seen (the start if nothing improved on it)
  double bestCost = 0;
  std::vector<Evaluation> evaluations;  ///< every call, in order
  std::string stopReason;               ///< NLopt's result code as text, e.g. "MAXEVAL_REACHED"
};

/// The accepted algorithm names with a one-line description each.
const std::vector<std::pair<std::string, std::string>>& optimiserAlgorithms();

/// Minimises `cost` within the bounds. The cost must return a finite value (the caller maps a diverged run to a
/// large finite cost); a NaN or infinite return is a logic error. Throws InputError for bad settings (an unknown
/// algorithm, bounds not finite or crossed, a start outside them, a budget below 1).
OptimiserResult minimise(const std::function<double(const std::vector<double>&)>& cost,
                         const OptimiserSettings& settings);

}  // namespace armlab::tune
