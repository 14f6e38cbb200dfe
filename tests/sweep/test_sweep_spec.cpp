// Sweep specifications: validation naming the factor, draws as pure functions of (seed, i), the Latin hypercube's
// strata, the factorial enumeration, and the truncated normal's inverse CDF.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "armlab/sweep/sweep_spec.hpp"
#include "armlab/sweep/sweep_presets.hpp"
#include "armlab/util/error.hpp"

namespace {

using namespace armlab;
using namespace armlab::sweep;

std::string specWith(const std::string& factors, const std::string& design = R"({"kind": "monte_carlo", "samples": 10})") {
  return R"({"name": "t", "base": {"preset": "s4_6_2_noise"}, "seed": 3, "design": )" + design +
         R"(, "factors": )" + factors + "}";
}

std::string errorOf(const std::string& text) {
  try {
    parseSweepSpec(text);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(SweepSpec, BadFactorPathIsNamed) {
  const std::string message =
      errorOf(specWith(R"([{"path": "perturbations.mass_pct", "distribution": {"kind": "uniform", "min": 0, "max": 1}}])"));
  EXPECT_NE(message.find("factors[0] (perturbations.mass_pct"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown key \"perturbations.mass_pct\""), std::string::npos) << message;
  const std::string index = errorOf(
      specWith(R"([{"path": "controllers[7].parameters.k", "distribution": {"kind": "list", "values": [1]}}])"));
  EXPECT_NE(index.find("controllers[7].parameters.k"), std::string::npos) << index;
  EXPECT_NE(index.find("out of range"), std::string::npos) << index;
  EXPECT_NE(errorOf(specWith(R"([{"path": "robot..kind", "distribution": {"kind": "list", "values": [1]}}])"))
                .find("robot..kind"),
            std::string::npos);
}

// Every way the text fails to be a JSON object is bad input with the sweep's prefix: a number beyond double's range
// (nlohmann's out_of_range, not a parse error) left the CLI before with exit 1 and nlohmann's bare message.
TEST(SweepSpec, TextThatIsNoJsonObjectIsBadInput) {
  EXPECT_EQ(errorOf(R"({"seed": )").rfind("sweep: malformed JSON: ", 0), 0u) << errorOf(R"({"seed": )");
  const std::string overflow = errorOf(R"({"base": {"preset": "s4_6_2_noise"}, "factors": [], "seed": 1e999})");
  EXPECT_EQ(overflow.rfind("sweep: a number overflows: ", 0), 0u) << overflow;
  EXPECT_NE(overflow.find("1e999"), std::string::npos) << overflow;
  EXPECT_EQ(errorOf("[1, 2]"), "sweep: the specification must be a JSON object");
}

TEST(SweepSpec, BadDistributionIsNamed) {
  const std::string kind =
      errorOf(specWith(R"([{"path": "perturbations.mass_percent", "distribution": {"kind": "gauss", "mean": 0}}])"));
  EXPECT_NE(kind.find("perturbations.mass_percent"), std::string::npos) << kind;
  EXPECT_NE(kind.find("\"gauss\""), std::string::npos) << kind;
  const std::string range = errorOf(
      specWith(R"([{"path": "perturbations.mass_percent", "distribution": {"kind": "uniform", "min": -150, "max": 20}}])"));
  EXPECT_NE(range.find("perturbations.mass_percent, uniform [-150, 20]) at -150"), std::string::npos) << range;
  EXPECT_NE(range.find("outside the allowed range"), std::string::npos) << range;
  const std::string logUniform = errorOf(
      specWith(R"([{"path": "perturbations.mass_percent", "distribution": {"kind": "log_uniform", "min": 0, "max": 2}}])"));
  EXPECT_NE(logUniform.find("log_uniform needs min > 0"), std::string::npos) << logUniform;
  const std::string key = errorOf(specWith(
      R"([{"path": "seed", "distribution": {"kind": "uniform", "min": 1, "max": 2, "step": 1}, "integer": true}])"));
  EXPECT_NE(key.find("unknown key \"factors[0] (seed).distribution.step\""), std::string::npos) << key;
  EXPECT_NE(errorOf(specWith("[]", R"({"kind": "factorial"})")).find("at least one factor"), std::string::npos);
  EXPECT_NE(errorOf(specWith(R"([{"path": "seed", "distribution": {"kind": "uniform", "min": 1, "max": 2}}])",
                             R"({"kind": "factorial"})"))
                .find("list or grid"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"base": {"preset": "s4_6_2_noise"}, "factors": [], "extra": 1})").find("unknown key \"extra\""),
            std::string::npos);
}

TEST(SweepSpec, DrawDependsOnlyOnSeedAndIndex) {
  const SweepSpec spec = parseSweepSpec(specWith(
      R"([{"path": "perturbations.mass_percent", "distribution": {"kind": "uniform", "min": -20, "max": 20}},
          {"path": "seed", "distribution": {"kind": "uniform", "min": 1, "max": 1000000}, "integer": true}])",
      R"({"kind": "monte_carlo", "samples": 1000})"));
  const std::vector<double> late = drawValues(spec, 777);
  for (std::uint64_t i = 0; i < 777; ++i) drawValues(spec, i);  // nothing carries over between draws
  EXPECT_EQ(drawValues(spec, 777), late);
  EXPECT_NE(drawValues(spec, 776), late);
  EXPECT_EQ(late[1], std::round(late[1]));
  const Scenario scenario = scenarioForDraw(spec, 777);
  EXPECT_EQ(scenario.perturbations.uncertainty.massPercent, late[0]);
  EXPECT_EQ(static_cast<double>(scenario.seed), late[1]);
  EXPECT_EQ(scenario.controllers.size(), 3u);  // paired: every controller of the base on the same draw
}

TEST(SweepSpec, LatinHypercubePutsOneDrawInEachStratumOfEveryFactor) {
  constexpr int n = 97;  // not a power of two: exercises the cycle walking
  const SweepSpec spec = parseSweepSpec(specWith(
      R"([{"path": "perturbations.mass_percent", "distribution": {"kind": "uniform", "min": 0, "max": 97}},
          {"path": "perturbations.viscous_percent", "distribution": {"kind": "uniform", "min": 0, "max": 97}}])",
      R"({"kind": "monte_carlo", "samples": 97, "latin_hypercube": true})"));
  std::set<int> strata[2];
  for (int i = 0; i < n; ++i) {
    const auto v = drawValues(spec, static_cast<std::uint64_t>(i));
    for (int f = 0; f < 2; ++f) strata[f].insert(static_cast<int>(std::floor(v[f])));
  }
  EXPECT_EQ(strata[0].size(), static_cast<std::size_t>(n));
  EXPECT_EQ(strata[1].size(), static_cast<std::size_t>(n));
  std::set<std::uint64_t> image;
  for (std::uint64_t i = 0; i < 1000; ++i) image.insert(permuteIndex(i, 1000, 42));
  EXPECT_EQ(image.size(), 1000u);
  EXPECT_EQ(*image.rbegin(), 999u);
}

TEST(SweepSpec, FactorialEnumeratesEveryCombinationLastFactorFastest) {
  const SweepSpec spec = parseSweepSpec(specWith(
      R"([{"path": "perturbations.mass_percent", "distribution": {"kind": "grid", "min": -20, "max": 20, "points": 3}},
          {"path": "seed", "distribution": {"kind": "list", "values": [5, 6]}, "integer": true}])",
      R"({"kind": "factorial"})"));
  ASSERT_EQ(spec.drawCount(), 6u);
  const std::vector<std::vector<double>> expected = {{-20, 5}, {-20, 6}, {0, 5}, {0, 6}, {20, 5}, {20, 6}};
  for (std::uint64_t i = 0; i < 6; ++i) EXPECT_EQ(drawValues(spec, i), expected[i]) << i;
}

TEST(SweepSpec, TruncatedNormalInverseCdf) {
  Distribution d;
  d.kind = DistributionKind::Normal;
  d.mean = 2;
  d.deviation = 3;
  d.minimum = -INFINITY;
  d.maximum = INFINITY;
  // Φ⁻¹(0.975) = 1.959963984540054 (standard tables).
  EXPECT_NEAR(d.atQuantile(0.975), 2 + 3 * 1.959963984540054, 1e-9);
  EXPECT_NEAR(d.atQuantile(0.5), 2, 1e-12);
  // Truncated to [2, 5] (z in [0, 1]): the median is Φ⁻¹((Φ(0) + Φ(1))/2) = Φ⁻¹(0.670672...) = 0.44171... σ.
  d.minimum = 2;
  d.maximum = 5;
  const double target = 0.5 * (0.5 + 0.5 * std::erfc(-1 / std::sqrt(2.0)));
  const double z = (d.atQuantile(0.5) - 2) / 3;
  EXPECT_NEAR(0.5 * std::erfc(-z / std::sqrt(2.0)), target, 1e-12);
  EXPECT_GE(d.atQuantile(0.0), 2.0);
  EXPECT_LE(d.atQuantile(std::nextafter(1.0, 0.0)), 5.0);
}

TEST(SweepSpec, PresetsParse) {
  const auto names = sweepPresetNames();
  ASSERT_GE(names.size(), 3u);
  for (const auto& name : names) {
    const SweepSpec spec = loadSweepPreset(name);
    EXPECT_GE(spec.drawCount(), 1000u) << name;
    EXPECT_FALSE(spec.factors.empty()) << name;
    EXPECT_FALSE(spec.description.empty()) << name;
  }
}

}  // namespace
