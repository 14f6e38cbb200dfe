#include "armlab/ik/fuzzy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "armlab/util/error.hpp"

namespace armlab {

double membershipDegree(const TriangularMembership& set, double x) {
  if (x <= set.peak) {
    if (set.left >= set.peak) return 1.0;  // left shoulder
    return std::max((x - set.left) / (set.peak - set.left), 0.0);
  }
  if (set.right <= set.peak) return 1.0;  // right shoulder
  return std::max((set.right - x) / (set.right - set.peak), 0.0);
}

FuzzyPdInference::FuzzyPdInference(std::vector<TriangularMembership> input1Sets,
                                   std::vector<TriangularMembership> input2Sets, std::vector<double> outputPeaks,
                                   std::vector<std::vector<int>> rules)
    : input1Sets_(std::move(input1Sets)), input2Sets_(std::move(input2Sets)), outputPeaks_(std::move(outputPeaks)),
      rules_(std::move(rules)) {
  const auto sizeOk = [](std::size_t n) { return n > 0 && n <= static_cast<std::size_t>(kMaxSets); };
  require(sizeOk(input1Sets_.size()) && sizeOk(input2Sets_.size()),
          "fuzzy inference: each input needs 1.." + std::to_string(kMaxSets) + " membership functions");
  require(!outputPeaks_.empty(), "fuzzy inference: the output needs at least one set");
  require(rules_.size() == input1Sets_.size(), "fuzzy inference: the rule table needs one row per set of input 1");
  for (std::size_t i = 0; i < rules_.size(); ++i) {
    require(rules_[i].size() == input2Sets_.size(),
            "fuzzy inference: rule row " + std::to_string(i) + " needs one entry per set of input 2");
    for (std::size_t j = 0; j < rules_[i].size(); ++j) {
      const int output = rules_[i][j];
      require(output >= 0 && output < static_cast<int>(outputPeaks_.size()),
              "fuzzy inference: rule (" + std::to_string(i) + ", " + std::to_string(j) + ") names no output set");
      flatRules_[i * kMaxSets + j] = output;
    }
  }
}

FuzzyPdInference FuzzyPdInference::thesisTable31() {
  // thesis C4: peaks −1, −0.5, 0, 0.5, 1, half-width 0.5, shoulders at the ends.
  return fivePartition(0.5, 0.5, 0.5);
}

FuzzyPdInference FuzzyPdInference::fivePartition(double errorPeak, double ratePeak, double outputPeak) {
  const auto check = [](double a, const char* which) {
    std::ostringstream got;
    got << a;
    require(std::isfinite(a) && a > 0 && a < 1,
            std::string("fuzzy inference: the ") + which + " inner peak must lie in (0, 1) (got " + got.str() + ")");
  };
  check(errorPeak, "error");
  check(ratePeak, "error-rate");
  check(outputPeak, "output");
  // Feet on the neighbours' peaks: adjacent sets cross at μ = 0.5 and the degrees sum to 1 everywhere.
  const auto partition = [](double a) {
    return std::vector<TriangularMembership>{{-1.0, -1.0, -a}, {-1.0, -a, 0.0}, {-a, 0.0, a}, {0.0, a, 1.0}, {a, 1.0, 1.0}};
  };
  return FuzzyPdInference(partition(errorPeak), partition(ratePeak), {-1.0, -outputPeak, 0.0, outputPeak, 1.0},
                          thesisRuleTable31());
}

double FuzzyPdInference::evaluate(double input1, double input2) const {
  std::array<double, kMaxSets> mu1{}, mu2{}, strengths{};
  const std::size_t n1 = input1Sets_.size(), n2 = input2Sets_.size();
  for (std::size_t i = 0; i < n1; ++i) mu1[i] = membershipDegree(input1Sets_[i], input1);
  for (std::size_t j = 0; j < n2; ++j) mu2[j] = membershipDegree(input2Sets_[j], input2);
  for (std::size_t i = 0; i < n1; ++i) {
    if (mu1[i] <= 0) continue;
    for (std::size_t j = 0; j < n2; ++j) {
      // min inference (3.7); the strengths of rules with the same consequent add up (centre average).
      strengths[static_cast<std::size_t>(flatRules_[i * kMaxSets + j])] += std::min(mu1[i], mu2[j]);
    }
  }
  return centreAverage(strengths.data(), outputPeaks_.data(), static_cast<int>(outputPeaks_.size()));
}

double centreAverage(const double* strengths, const double* centres, int count) {
  double weighted = 0, total = 0;
  for (int k = 0; k < count; ++k) {
    weighted += strengths[k] * centres[k];
    total += strengths[k];
  }
  return total > 0 ? weighted / total : 0.0;
}

IntervalMembership intervalMembershipDegree(const TriangularMembership& set, double footprint, double x) {
  // Each sloped side's foot moves by ±δ; a shoulder side (foot == peak) stays a shoulder. With δ = 0 both are the
  // type-1 triangle itself (x − 0 == x exactly), which the zero-footprint identity relies on.
  const bool leftShoulder = set.left >= set.peak, rightShoulder = set.right <= set.peak;
  const TriangularMembership upper{leftShoulder ? set.left : set.left - footprint, set.peak,
                                   rightShoulder ? set.right : set.right + footprint};
  const TriangularMembership lower{leftShoulder ? set.left : set.left + footprint, set.peak,
                                   rightShoulder ? set.right : set.right - footprint};
  return {membershipDegree(lower, x), membershipDegree(upper, x)};
}

namespace {

/// Weights for switch point `last` (entries 0..last take `first`, the rest `second`), then the centre average.
double switchedAverage(const double* first, const double* second, const double* centres, int count, int last,
                       double* weights) {
  for (int k = 0; k < count; ++k) weights[k] = k <= last ? first[k] : second[k];
  return centreAverage(weights, centres, count);
}

bool anyPositive(const double* values, int count) {
  for (int k = 0; k < count; ++k)
    if (values[k] > 0) return true;
  return false;
}

}  // namespace

TypeReducedInterval karnikMendel(const double* lowerStrengths, const double* upperStrengths, const double* centres,
                                 int count) {
  TypeReducedInterval result;
  if (!anyPositive(upperStrengths, count)) return result;
  std::array<double, FuzzyPdInference::kMaxSets> weights{};
  for (int k = 0; k < count; ++k) weights[static_cast<std::size_t>(k)] = 0.5 * (lowerStrengths[k] + upperStrengths[k]);
  // The switch point is found for y clamped to the centres whose upper strength is positive. Exactly, a weighted
  // average lies there anyway; the clamp keeps a rounded one (an ulp past a lone firing centre) from putting every
  // positive strength on the f̲ side, which made the denominator 0 (found by the enumeration test).
  double lowestFiring = 0, highestFiring = 0;
  bool found = false;
  for (int k = 0; k < count; ++k) {
    if (upperStrengths[k] <= 0) continue;
    if (!found) lowestFiring = centres[k];
    highestFiring = centres[k];
    found = true;
  }
  const auto clampToFiring = [&](double y) { return std::clamp(y, lowestFiring, highestFiring); };
  const double start = centreAverage(weights.data(), centres, count);
  // y_l: upper strengths on the centres at or below y, lower above (KM step 3); the switch point is the last
  // centre ≤ y, so the lowest firing centre always gets its f̄ > 0 and no denominator is 0.
  const auto lastAtOrBelow = [&](double unclamped) {
    const double y = clampToFiring(unclamped);
    int last = -1;
    while (last + 1 < count && centres[last + 1] <= y) ++last;
    return last;
  };
  // y_r: the mirror image; the highest firing centre is never "below" y and keeps its f̄.
  const auto lastBelow = [&](double unclamped) {
    const double y = clampToFiring(unclamped);
    int last = -1;
    while (last + 1 < count && centres[last + 1] < y) ++last;
    return last;
  };
  // One KM end point: average with `first` up to the switch point and `second` after it, move the switch point to
  // where the new average falls, stop when it stays (KM steps 2–5).
  const auto endPoint = [&](const double* first, const double* second, const auto& switchPointOf) {
    int switchPoint = switchPointOf(start);
    double y = start;
    for (int pass = 0; pass <= count + 1; ++pass) {
      y = switchedAverage(first, second, centres, count, switchPoint, weights.data());
      ++result.iterations;
      const int next = switchPointOf(y);
      if (next == switchPoint) break;
      switchPoint = next;
    }
    return y;
  };
  result.left = endPoint(upperStrengths, lowerStrengths, lastAtOrBelow);
  // y_r: lower strengths on the centres below y, upper at or above.
  result.right = endPoint(lowerStrengths, upperStrengths, lastBelow);
  return result;
}

TypeReducedInterval typeReduceByEnumeration(const double* lowerStrengths, const double* upperStrengths,
                                            const double* centres, int count) {
  TypeReducedInterval result;
  if (!anyPositive(upperStrengths, count)) return result;
  std::array<double, FuzzyPdInference::kMaxSets> weights{};
  result.left = std::numeric_limits<double>::infinity();
  result.right = -std::numeric_limits<double>::infinity();
  for (int last = -1; last < count; ++last) {
    double leftTotal = 0, rightTotal = 0;
    for (int k = 0; k < count; ++k) {
      leftTotal += k <= last ? upperStrengths[k] : lowerStrengths[k];
      rightTotal += k <= last ? lowerStrengths[k] : upperStrengths[k];
    }
    if (leftTotal > 0)
      result.left = std::min(result.left, switchedAverage(upperStrengths, lowerStrengths, centres, count, last, weights.data()));
    if (rightTotal > 0)
      result.right = std::max(result.right, switchedAverage(lowerStrengths, upperStrengths, centres, count, last, weights.data()));
    ++result.iterations;
  }
  return result;
}

double IntervalType2FuzzyPd::footprintLimit(const FuzzyPdInference& typeOne) {
  double narrowest = std::numeric_limits<double>::infinity();
  for (const auto* sets : {&typeOne.input1Sets(), &typeOne.input2Sets()}) {
    for (const TriangularMembership& set : *sets) {
      if (set.left < set.peak) narrowest = std::min(narrowest, set.peak - set.left);
      if (set.right > set.peak) narrowest = std::min(narrowest, set.right - set.peak);
    }
  }
  // Half the narrowest side: adjacent sets of a partition like C4's meet at μ = 0.5 halfway between their peaks, so
  // the lower triangles still overlap there and some lower strength is positive at every input. Past it the lower
  // sets leave gaps, where KM's interval spans every centre that fires: with δ = 0.3 on C4 the output of the
  // §3.2.1 loop fell to zero at e = −0.47 and the arm stopped 1.56 m short (measured, issue 15).
  return 0.5 * narrowest;
}

IntervalType2FuzzyPd::IntervalType2FuzzyPd(FuzzyPdInference typeOne, double footprint)
    : typeOne_(std::move(typeOne)), footprint_(footprint) {
  const double limit = footprintLimit(typeOne_);
  std::ostringstream range;
  range << "[0, " << limit << ")";
  require(std::isfinite(footprint) && footprint >= 0 && footprint < limit,
          "type-2 fuzzy: footprint must lie in " + range.str() + " (half the narrowest side of an input set)");
  const std::vector<double>& peaks = typeOne_.outputPeaks();
  for (std::size_t k = 1; k < peaks.size(); ++k)
    require(peaks[k] > peaks[k - 1], "type-2 fuzzy: the output peaks must increase strictly (KM sorts by centre)");
}

TypeReducedInterval IntervalType2FuzzyPd::evaluateInterval(double input1, double input2) const {
  constexpr std::size_t kMax = FuzzyPdInference::kMaxSets;
  std::array<IntervalMembership, kMax> mu1{}, mu2{};
  std::array<double, kMax> lower{}, upper{};
  const auto& sets1 = typeOne_.input1Sets();
  const auto& sets2 = typeOne_.input2Sets();
  for (std::size_t i = 0; i < sets1.size(); ++i) mu1[i] = intervalMembershipDegree(sets1[i], footprint_, input1);
  for (std::size_t j = 0; j < sets2.size(); ++j) mu2[j] = intervalMembershipDegree(sets2[j], footprint_, input2);
  // The same (i, j) order and the same skip as FuzzyPdInference::evaluate, so that δ = 0 sums identically.
  for (std::size_t i = 0; i < sets1.size(); ++i) {
    if (mu1[i].upper <= 0) continue;
    for (std::size_t j = 0; j < sets2.size(); ++j) {
      const auto k = static_cast<std::size_t>(typeOne_.rule(i, j));
      lower[k] += std::min(mu1[i].lower, mu2[j].lower);
      upper[k] += std::min(mu1[i].upper, mu2[j].upper);
    }
  }
  return karnikMendel(lower.data(), upper.data(), typeOne_.outputPeaks().data(),
                      static_cast<int>(typeOne_.outputPeaks().size()));
}

double IntervalType2FuzzyPd::evaluate(double input1, double input2) const {
  const TypeReducedInterval interval = evaluateInterval(input1, input2);
  return 0.5 * (interval.left + interval.right);  // y = (y_l + y_r)/2; (y + y)/2 == y exactly when δ = 0
}

std::vector<std::vector<int>> thesisRuleTable31() {
  // Table 3.1 as printed (NB = 0, NS = 1, Z = 2, PS = 3, PB = 4).
  return {{0, 0, 0, 1, 2}, {0, 0, 1, 2, 3}, {0, 1, 2, 3, 4}, {1, 2, 3, 4, 4}, {2, 3, 4, 4, 4}};
}

}  // namespace armlab
