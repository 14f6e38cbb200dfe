#include "armlab/tune/optimiser.hpp"

#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include <nlopt.hpp>

#include "armlab/util/error.hpp"

namespace armlab::tune {
namespace {

struct AlgorithmEntry {
  const char* name;
  nlopt::algorithm algorithm;
  const char* description;
};

const std::vector<AlgorithmEntry>& algorithmTable() {
  static const std::vector<AlgorithmEntry> table = {
      {"LN_BOBYQA", nlopt::LN_BOBYQA, "local, derivative-free: bounded quadratic models (Powell)"},
      {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD, "local, derivative-free: Nelder-Mead simplex with bounds"},
      {"LN_SBPLX", nlopt::LN_SBPLX, "local, derivative-free: Subplex (Nelder-Mead on subspaces)"},
      {"GN_CRS2_LM", nlopt::GN_CRS2_LM, "global: controlled random search with local mutation (seeded)"},
      {"GN_ISRES", nlopt::GN_ISRES, "global: improved stochastic ranking evolution strategy (seeded)"},
      {"GN_DIRECT_L", nlopt::GN_DIRECT_L, "global, deterministic: locally biased DIRECT"},
  };
  return table;
}

std::string resultName(nlopt::result result) {
  switch (result) {
    case nlopt::SUCCESS: return "SUCCESS";
    case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED: return "FTOL_REACHED";
    case nlopt::XTOL_REACHED: return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
    default: return "FAILURE (" + std::to_string(static_cast<int>(result)) + ")";
  }
}

}  // namespace

const std::vector<std::pair<std::string, std::string>>& optimiserAlgorithms() {
  static const std::vector<std::pair<std::string, std::string>> names = [] {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& entry : algorithmTable()) out.emplace_back(entry.name, entry.description);
    return out;
  }();
  return names;
}

OptimiserResult minimise(const std::function<double(const std::vector<double>&)>& cost,
                         const OptimiserSettings& settings) {
  const AlgorithmEntry* entry = nullptr;
  std::string known;
  for (const auto& candidate : algorithmTable()) {
    if (settings.algorithm == candidate.name) entry = &candidate;
    known += (known.empty() ? "" : ", ") + std::string(candidate.name);
  }
  require(entry != nullptr, "optimiser.algorithm \"" + settings.algorithm + "\" is not one of: " + known);
  const std::size_t n = settings.start.size();
  require(n >= 1, "optimiser: at least one parameter is needed");
  require(settings.lower.size() == n && settings.upper.size() == n, "optimiser: one bound pair per parameter");
  for (std::size_t i = 0; i < n; ++i) {
    require(std::isfinite(settings.lower[i]) && std::isfinite(settings.upper[i]) && settings.lower[i] < settings.upper[i],
            "optimiser: parameter " + std::to_string(i + 1) + " needs finite bounds with min < max");
    require(std::isfinite(settings.start[i]) && settings.start[i] >= settings.lower[i] &&
                settings.start[i] <= settings.upper[i],
            "optimiser: parameter " + std::to_string(i + 1) + ": the start lies outside its bounds");
  }
  require(settings.maxEvaluations >= 1, "optimiser.evaluations must be at least 1");
  require(std::isfinite(settings.relativeTolerance) && settings.relativeTolerance >= 0,
          "optimiser.relative_tolerance must be a finite number >= 0");

  OptimiserResult result;
  result.bestCost = std::numeric_limits<double>::infinity();
  result.best = settings.start;
  // The start is evaluated first, by us, so the "before" cost and the first CSV row are the same for every
  // algorithm (the global methods do not start from it); NLopt then has the rest of the budget.
  auto record = [&](const std::vector<double>& x) {
    const double value = cost(x);
    if (!std::isfinite(value)) throw std::logic_error("tune: the cost returned a non-finite value");
    result.evaluations.push_back({static_cast<int>(result.evaluations.size()) + 1, x, value});
    if (value < result.bestCost) result.bestCost = value, result.best = x;
    if (settings.onEvaluation) settings.onEvaluation(result.evaluations.back());
    return value;
  };
  record(settings.start);
  if (settings.maxEvaluations == 1) {
    result.stopReason = "MAXEVAL_REACHED";
    return result;
  }

  nlopt::opt optimiser(entry->algorithm, static_cast<unsigned>(n));
  optimiser.set_lower_bounds(settings.lower);
  optimiser.set_upper_bounds(settings.upper);
  optimiser.set_maxeval(settings.maxEvaluations - 1);
  if (settings.relativeTolerance > 0) optimiser.set_xtol_rel(settings.relativeTolerance);
  // A local method's first steps span a quarter of each range: gains differ by orders of magnitude between
  // parameters, and NLopt's default step (from the start value) stalls a start near zero.
  std::vector<double> step(n);
  for (std::size_t i = 0; i < n; ++i) step[i] = 0.25 * (settings.upper[i] - settings.lower[i]);
  optimiser.set_initial_step(step);
  // NLopt's population methods (CRS2, ISRES) evaluate their whole first population before they look at maxeval:
  // the budget is enforced here, by stopping the run at the call that would exceed it (that call is not made).
  using Record = decltype(record);
  struct Context {
    Record* recordCall;
    nlopt::opt* optimiser;
    const std::vector<Evaluation>* evaluations;
    int budget;
    const std::function<bool()>* stopRequested;
    bool exhausted = false, stopped = false;
    std::exception_ptr error;  ///< NLopt's C++ wrapper would turn an exception in the cost into "nlopt failure"
  } context{&record, &optimiser, &result.evaluations, settings.maxEvaluations, &settings.stopRequested, false, false,
            nullptr};
  optimiser.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) {
        auto& c = *static_cast<Context*>(data);
        if (static_cast<int>(c.evaluations->size()) >= c.budget) {
          c.exhausted = true;
          c.optimiser->force_stop();
          return std::numeric_limits<double>::max();
        }
        if (*c.stopRequested && (*c.stopRequested)()) {
          c.stopped = true;
          c.optimiser->force_stop();
          return std::numeric_limits<double>::max();
        }
        try {
          return (*c.recordCall)(x);
        } catch (...) {
          c.error = std::current_exception();
          c.optimiser->force_stop();
          return std::numeric_limits<double>::max();
        }
      },
      &context);
  nlopt::srand(settings.seed);
  std::vector<double> x = settings.start;
  double minimum = 0;
  try {
    result.stopReason = resultName(optimiser.optimize(x, minimum));
  } catch (const nlopt::forced_stop&) {
    if (context.error) std::rethrow_exception(context.error);
    if (!context.exhausted && !context.stopped) throw;
    result.stopReason = context.stopped ? "STOPPED" : "MAXEVAL_REACHED";
  } catch (const nlopt::roundoff_limited&) {
    // Progress stopped at floating-point resolution: the best point seen so far stands.
    result.stopReason = "ROUNDOFF_LIMITED";
  }
  return result;
}

}  // namespace armlab::tune
