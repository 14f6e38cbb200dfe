#pragma once
// A robustness sweep (issue 12): a base scenario, factors that replace scenario values by key path, and a design
// (Monte-Carlo, optionally Latin hypercube, or full factorial). Draw i is a pure function of (sweep seed, i): any
// partition of the draws (threads, MPI ranks, shards) gives the same draws (style.md §9, Drake monte_carlo.h).
// Every controller of the base scenario runs on the same draw (paired design). docs/sweeps.md describes the format.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "armlab/perturbation/disturbance.hpp"
#include "armlab/scenario/scenario.hpp"

namespace armlab::sweep {

enum class DistributionKind { Uniform, Normal, LogUniform, List, Grid };

struct Distribution {
  DistributionKind kind = DistributionKind::Uniform;
  double minimum = 0, maximum = 0;  ///< uniform, log-uniform, grid; normal: truncation bounds (may be ±inf)
  double mean = 0, deviation = 1;   ///< normal (before truncation)
  std::vector<double> values;       ///< list; grid: the points, min + k (max − min)/(points − 1)
  /// Value at unit quantile u ∈ [0, 1): inverse CDF, or the list entry floor(u · count).
  double atQuantile(double u) const;
  bool isDiscrete() const { return kind == DistributionKind::List || kind == DistributionKind::Grid; }
  std::string describe() const;  ///< e.g. "uniform [-20, 20]", for error messages
};

struct Factor {
  std::string path;         ///< scenario key path, e.g. "controllers[1].parameters.k"
  Distribution distribution;
  bool integer = false;     ///< round the drawn value to the nearest integer (seeds, counts)
};

enum class Design { MonteCarlo, Factorial };

struct SweepSpec {
  std::string name = "sweep";
  std::string description;
  std::string baseDescription;    ///< "preset s4_6_2_noise" or "file base.json", for the summary
  std::string baseScenarioJson;   ///< the base scenario, serialised in full (serializeScenario)
  Scenario base;
  int joints = 0;                 ///< the base robot's joint count (a sweep's factors never change the robot)
  std::vector<Factor> factors;
  Design design = Design::MonteCarlo;
  std::uint64_t samples = 0;      ///< Monte-Carlo draw count
  bool latinHypercube = false;
  std::uint64_t seed = 1;
  std::string canonicalJson;      ///< the spec with its base resolved: identifies the sweep for --resume and merge

  std::uint64_t drawCount() const;
  int controllerCount() const { return static_cast<int>(base.controllers.size()); }
};

/// A spec's "base": {"preset": NAME} | {"file": PATH} | {"scenario": {...}}, with optional "set": {key path: value}
/// applied on top. Shared by sweep and tune specifications; errors start "<owner>: base".
struct BaseScenario {
  Scenario scenario;
  std::string description;  ///< "preset s4_6_2_noise", "file base.json" or "inline scenario"
};
BaseScenario parseBaseScenario(const std::string& baseJsonText, const std::string& baseFolder,
                               const std::string& owner);

/// Parses a sweep specification; `baseFolder` resolves a relative "base": {"file": ...}. Throws InputError
/// "sweep: <key path>: <problem>" — a factor's errors name its path and distribution.
SweepSpec parseSweepSpec(const std::string& jsonText, const std::string& baseFolder = ".");
SweepSpec loadSweepSpec(const std::string& path);

/// The draws of a specification — its "seed", "factors" and "design", with a sweep's checks and messages — over the
/// scenario JSON already in `spec.baseScenarioJson`, whatever kind of scenario that is: `checkScenario` parses a
/// scenario's JSON text (throwing InputError naming the key) and is called on each factor alone at the edges of its
/// support, so a bad path or an out-of-range value is reported when the spec is read. parseSweepSpec reads a sweep's
/// draws with it over a dynamics scenario (parseScenario), the robust IK tuning over an IK scenario (ik_tune_spec.hpp).
void parseDraws(const std::string& jsonText, const std::function<void(const std::string&)>& checkScenario,
                SweepSpec& spec);

/// The factor values of draw `index` (after integer rounding), in factor order.
std::vector<double> drawValues(const SweepSpec& spec, std::uint64_t index);
/// The base scenario's JSON with the values set at the factors' key paths (not parsed: any scenario kind).
std::string scenarioJsonWithValues(const SweepSpec& spec, const std::vector<double>& values);
/// The base scenario with the values applied to its JSON, parsed (and so validated) by the scenario parser.
Scenario scenarioWithValues(const SweepSpec& spec, const std::vector<double>& values);
inline Scenario scenarioForDraw(const SweepSpec& spec, std::uint64_t index) {
  return scenarioWithValues(spec, drawValues(spec, index));
}

/// A keyed bijection of [0, n) (cycle-walking Feistel network): the Latin-hypercube stratum of draw i for one
/// factor, computed from (key, i) alone so that no permutation of all n draws is ever stored.
std::uint64_t permuteIndex(std::uint64_t index, std::uint64_t n, std::uint64_t key);
/// Uniform in [0, 1) from (seed, stream, counter) through SplitMix64, identical on every IEEE-754 platform.
double unitUniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter);

/// unitUniform(seed, stream, ·) with the (seed, stream) part hashed once: at(counter) is bit for bit
/// unitUniform(seed, stream, counter), at one SplitMix64 round instead of three (the bootstrap's inner loop).
class UniformStream {
 public:
  UniformStream(std::uint64_t seed, std::uint64_t stream)
      : key_(UniformNoise::splitmix64(seed ^ UniformNoise::splitmix64(stream))) {}
  /// Inline: the bootstrap's inner loop (10⁸ calls per merge of 1,000 draws) spent a fifth of its time calling it.
  double at(std::uint64_t counter) const {
    return static_cast<double>(UniformNoise::splitmix64(key_ + counter) >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t key_;
};

}  // namespace armlab::sweep
