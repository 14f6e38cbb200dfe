#include "armlab/tune/optimiser.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <random>
#include <stdexcept>

#include <nlopt.hpp>
#include <tbb/parallel_for.h>

#include "armlab/util/error.hpp"

namespace armlab::tune {
namespace {

/// NLopt has no particle swarm and no genetic algorithm (its ESCH and ISRES are evolution strategies): those two
/// are ArmLab's own (issue 15, item 4), below.
enum class OwnMethod { none, particleSwarm, genetic };

struct AlgorithmEntry {
  const char* name;
  nlopt::algorithm algorithm;  ///< for OwnMethod::none
  const char* description;
  OwnMethod own = OwnMethod::none;
};

const std::vector<AlgorithmEntry>& algorithmTable() {
  static const std::vector<AlgorithmEntry> table = {
      {"LN_BOBYQA", nlopt::LN_BOBYQA, "local, derivative-free: bounded quadratic models (Powell)"},
      {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD, "local, derivative-free: Nelder-Mead simplex with bounds"},
      {"LN_SBPLX", nlopt::LN_SBPLX, "local, derivative-free: Subplex (Nelder-Mead on subspaces)"},
      {"GN_CRS2_LM", nlopt::GN_CRS2_LM, "global: controlled random search with local mutation (seeded)"},
      {"GN_ISRES", nlopt::GN_ISRES, "global: improved stochastic ranking evolution strategy (seeded)"},
      {"GN_DIRECT_L", nlopt::GN_DIRECT_L, "global, deterministic: locally biased DIRECT"},
      {"ARMLAB_PSO", nlopt::GN_DIRECT_L,
       "global: particle swarm with constriction (Clerc & Kennedy), seeded; each swarm step evaluated in parallel",
       OwnMethod::particleSwarm},
      {"ARMLAB_GA", nlopt::GN_DIRECT_L,
       "global: real-coded genetic algorithm (tournaments, SBX crossover, polynomial mutation, one elite; Deb), "
       "seeded; each generation evaluated in parallel",
       OwnMethod::genetic},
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


/// 10 + 2√n members (SPSO 2011's swarm size), at least 8.
std::size_t populationSize(std::size_t n) {
  return std::max<std::size_t>(8, 10 + static_cast<std::size_t>(std::lround(2.0 * std::sqrt(static_cast<double>(n)))));
}

using Point = std::vector<double>;

/// Shared by the two population methods: draws happen on the calling thread only, in a fixed order, and a batch's
/// costs are computed in parallel and then recorded in the batch's order, so the history is the same for a seed
/// whatever the number of threads.
struct PopulationRun {
  const std::function<double(const Point&)>& cost;
  const OptimiserSettings& settings;
  const std::function<double(const Point&, double)>& record;  ///< records a computed cost; returns it
  const std::vector<Evaluation>& evaluations;
  std::mt19937_64 random;
  bool stopped = false;

  int budgetLeft() const { return settings.maxEvaluations - static_cast<int>(evaluations.size()); }
  double uniform(double low, double high) { return std::uniform_real_distribution<double>(low, high)(random); }
  Point clamped(Point x) const {
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], settings.lower[i], settings.upper[i]);
    return x;
  }
  Point randomPoint() {
    Point x(settings.start.size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = uniform(settings.lower[i], settings.upper[i]);
    return x;
  }
  /// Evaluates the batch's first min(size, budget left) points in parallel, records them in order, and returns
  /// their costs (fewer than the batch when the budget ends inside it). The stop request is asked once per batch.
  std::vector<double> evaluate(const std::vector<Point>& batch) {
    if (settings.stopRequested && settings.stopRequested()) {
      stopped = true;
      return {};
    }
    const std::size_t count = std::min(batch.size(), static_cast<std::size_t>(std::max(0, budgetLeft())));
    std::vector<double> costs(count);
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t i) { costs[i] = cost(batch[i]); });
    for (std::size_t i = 0; i < count; ++i) record(batch[i], costs[i]);
    return costs;
  }
  bool done() const { return stopped || budgetLeft() <= 0; }
};

/// Particle swarm with Clerc & Kennedy's constriction (χ = 0.7298, c1 = c2 = 2.05: the stable, convergent
/// setting), global-best topology; a particle that leaves the box stops at its face with that velocity component
/// zeroed. Particle 0 starts at the (already evaluated) start, the others uniformly in the box, with velocities
/// (U(box) − x) / 2 (SPSO 2007).
void particleSwarm(PopulationRun& run, double startCost) {
  constexpr double chi = 0.7298, c = 2.05;
  const std::size_t n = run.settings.start.size(), size = populationSize(n);
  std::vector<Point> position(size), velocity(size, Point(n)), best(size);
  std::vector<double> bestCost(size);
  position[0] = run.settings.start;
  for (std::size_t p = 1; p < size; ++p) position[p] = run.randomPoint();
  for (std::size_t p = 0; p < size; ++p)
    for (std::size_t i = 0; i < n; ++i) velocity[p][i] = 0.5 * (run.uniform(run.settings.lower[i], run.settings.upper[i]) - position[p][i]);
  const std::vector<double> first = run.evaluate({position.begin() + 1, position.end()});
  if (first.size() < size - 1) return;
  best = position;
  bestCost[0] = startCost;
  for (std::size_t p = 1; p < size; ++p) bestCost[p] = first[p - 1];
  std::size_t leader = static_cast<std::size_t>(std::min_element(bestCost.begin(), bestCost.end()) - bestCost.begin());
  while (!run.done()) {
    for (std::size_t p = 0; p < size; ++p)
      for (std::size_t i = 0; i < n; ++i) {
        const double r1 = run.uniform(0, 1), r2 = run.uniform(0, 1);
        double& v = velocity[p][i];
        double& x = position[p][i];
        v = chi * (v + c * r1 * (best[p][i] - x) + c * r2 * (best[leader][i] - x));
        x += v;
        if (x < run.settings.lower[i]) x = run.settings.lower[i], v = 0;
        if (x > run.settings.upper[i]) x = run.settings.upper[i], v = 0;
      }
    const std::vector<double> costs = run.evaluate(position);
    for (std::size_t p = 0; p < costs.size(); ++p)
      if (costs[p] < bestCost[p]) bestCost[p] = costs[p], best[p] = position[p];
    leader = static_cast<std::size_t>(std::min_element(bestCost.begin(), bestCost.end()) - bestCost.begin());
  }
}

/// Real-coded genetic algorithm (Deb & Agrawal 1995; Deb 2001): binary tournaments, simulated binary crossover
/// (η = 15, probability 0.9 per pair, each variable with probability 0.5), polynomial mutation (η = 20,
/// probability 1/n per variable), children clamped to the box, and the best member kept (one elite).
void genetic(PopulationRun& run, double startCost) {
  constexpr double crossoverEta = 15, mutationEta = 20, crossoverProbability = 0.9;
  const std::size_t n = run.settings.start.size(), size = populationSize(n);
  std::vector<Point> population(size);
  population[0] = run.settings.start;
  for (std::size_t p = 1; p < size; ++p) population[p] = run.randomPoint();
  std::vector<double> fitness = run.evaluate({population.begin() + 1, population.end()});
  if (fitness.size() < size - 1) return;
  fitness.insert(fitness.begin(), startCost);
  auto tournament = [&]() -> const Point& {
    std::uniform_int_distribution<std::size_t> member(0, size - 1);
    const std::size_t a = member(run.random), b = member(run.random);
    return fitness[a] <= fitness[b] ? population[a] : population[b];
  };
  auto mutate = [&](Point& x) {
    for (std::size_t i = 0; i < n; ++i) {
      if (run.uniform(0, 1) >= 1.0 / static_cast<double>(n)) continue;
      const double u = run.uniform(0, 1);
      const double delta = u < 0.5 ? std::pow(2 * u, 1 / (mutationEta + 1)) - 1 : 1 - std::pow(2 * (1 - u), 1 / (mutationEta + 1));
      x[i] += delta * (run.settings.upper[i] - run.settings.lower[i]);
    }
  };
  while (!run.done()) {
    const std::size_t elite = static_cast<std::size_t>(std::min_element(fitness.begin(), fitness.end()) - fitness.begin());
    std::vector<Point> children;
    while (children.size() < size - 1) {
      Point first = tournament(), second = tournament();
      if (run.uniform(0, 1) < crossoverProbability)
        for (std::size_t i = 0; i < n; ++i) {
          if (run.uniform(0, 1) >= 0.5) continue;
          const double u = run.uniform(0, 1);
          const double beta = u <= 0.5 ? std::pow(2 * u, 1 / (crossoverEta + 1)) : std::pow(1 / (2 * (1 - u)), 1 / (crossoverEta + 1));
          const double a = first[i], b = second[i];
          first[i] = 0.5 * ((1 + beta) * a + (1 - beta) * b);
          second[i] = 0.5 * ((1 - beta) * a + (1 + beta) * b);
        }
      mutate(first);
      mutate(second);
      children.push_back(run.clamped(std::move(first)));
      if (children.size() < size - 1) children.push_back(run.clamped(std::move(second)));
    }
    const std::vector<double> costs = run.evaluate(children);
    if (costs.size() < children.size()) return;
    Point keptBest = population[elite];
    const double keptCost = fitness[elite];
    population.assign(1, std::move(keptBest));
    fitness.assign(1, keptCost);
    population.insert(population.end(), children.begin(), children.end());
    fitness.insert(fitness.end(), costs.begin(), costs.end());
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
  const std::function<double(const std::vector<double>&, double)> recordValue = [&](const std::vector<double>& x,
                                                                                    double value) {
    if (!std::isfinite(value)) throw std::logic_error("tune: the cost returned a non-finite value");
    result.evaluations.push_back({static_cast<int>(result.evaluations.size()) + 1, x, value});
    if (value < result.bestCost) result.bestCost = value, result.best = x;
    if (settings.onEvaluation) settings.onEvaluation(result.evaluations.back());
    return value;
  };
  auto record = [&](const std::vector<double>& x) { return recordValue(x, cost(x)); };
  const double startCost = record(settings.start);
  if (settings.maxEvaluations == 1) {
    result.stopReason = "MAXEVAL_REACHED";
    return result;
  }
  if (entry->own != OwnMethod::none) {
    // The population methods ask for a stop once per swarm step or generation (evaluated in parallel), so a stop
    // ends the run at the end of the batch it was asked in; relative_tolerance does not apply to them.
    PopulationRun run{cost, settings, recordValue, result.evaluations, std::mt19937_64(settings.seed)};
    if (entry->own == OwnMethod::particleSwarm) particleSwarm(run, startCost);
    else genetic(run, startCost);
    result.stopReason = run.stopped ? "STOPPED" : "MAXEVAL_REACHED";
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
