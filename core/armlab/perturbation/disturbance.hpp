#pragma once
// External disturbance torques τ_d of (2.20) and measurement noise in the feedback path.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "armlab/util/types.hpp"

namespace armlab {

/// τ_d(t), n-vector, entering (2.20) on the left: M q̈ + N q̇ + G + F + τ_d = τ.
class Disturbance {
 public:
  virtual ~Disturbance() = default;
  virtual std::string description() const = 0;
  virtual void evaluate(double t, VectorRef torque) const = 0;
  virtual std::unique_ptr<Disturbance> clone() const = 0;
};

/// Σ of a sin(ω t + φ) terms, each switched on at its own start time, the same on every joint listed in `joints`
/// (empty: all joints).
struct StagedSineTerm { double amplitude = 0, frequency = 0, phase = 0, startTime = 0; };
std::unique_ptr<Disturbance> makeStagedSineDisturbance(int dof, std::vector<StagedSineTerm> terms,
                                                       std::vector<int> joints, std::string description);
/// 5 sin 3t N·m on every joint from t = 0 — eq. (4.59), §4.6.3.
std::unique_ptr<Disturbance> makeThesisDisturbance459(int dof);
/// 3 sin t from 0, + 5 sin 3t from 2 s, + 4 sin 5t from 5 s on both joints — §4.14, thesis C11.
std::unique_ptr<Disturbance> makeStagedDisturbanceC11(int dof);
/// One muparser expression of t per joint (N·m); throws InputError naming the joint on a malformed expression.
std::unique_ptr<Disturbance> makeExpressionDisturbance(const std::vector<std::string>& expressions);

/// Counter-based uniform noise: value(k, channel) depends only on (seed, k, channel) through SplitMix64, so runs are
/// reproducible bit for bit across compilers and platforms (no std:: distributions) and independent of call order.
class UniformNoise {
 public:
  UniformNoise(std::uint64_t seed = 1, double amplitude = 0.0) : seed_(seed), amplitude_(amplitude) {}
  /// Uniform in [−amplitude, amplitude] for sample index k (one per control step, C12) and channel (joint).
  double sample(std::uint64_t k, std::uint64_t channel) const;
  double amplitude() const { return amplitude_; }
  std::uint64_t seed() const { return seed_; }
  /// SplitMix64's finaliser (Steele, Lea & Flood 2014). Inline: the sweep bootstrap calls it ~10⁸ times per merge.
  static std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
  }

 private:
  std::uint64_t seed_;
  double amplitude_;
};

}  // namespace armlab
