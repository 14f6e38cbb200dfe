#include "armlab/ik/fuzzy.hpp"

#include <algorithm>
#include <cmath>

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
  const std::vector<TriangularMembership> sets = {
      {-1.0, -1.0, -0.5}, {-1.0, -0.5, 0.0}, {-0.5, 0.0, 0.5}, {0.0, 0.5, 1.0}, {0.5, 1.0, 1.0}};
  return FuzzyPdInference(sets, sets, {-1.0, -0.5, 0.0, 0.5, 1.0}, thesisRuleTable31());
}

double FuzzyPdInference::evaluate(double input1, double input2) const {
  std::array<double, kMaxSets> mu1{}, mu2{};
  const std::size_t n1 = input1Sets_.size(), n2 = input2Sets_.size();
  for (std::size_t i = 0; i < n1; ++i) mu1[i] = membershipDegree(input1Sets_[i], input1);
  for (std::size_t j = 0; j < n2; ++j) mu2[j] = membershipDegree(input2Sets_[j], input2);
  double weighted = 0, total = 0;
  for (std::size_t i = 0; i < n1; ++i) {
    if (mu1[i] <= 0) continue;
    for (std::size_t j = 0; j < n2; ++j) {
      const double strength = std::min(mu1[i], mu2[j]);  // min inference (3.7)
      weighted += strength * outputPeaks_[static_cast<std::size_t>(flatRules_[i * kMaxSets + j])];
      total += strength;
    }
  }
  return total > 0 ? weighted / total : 0.0;  // centre average
}

std::vector<std::vector<int>> thesisRuleTable31() {
  // Table 3.1 as printed (NB = 0, NS = 1, Z = 2, PS = 3, PB = 4).
  return {{0, 0, 0, 1, 2}, {0, 0, 1, 2, 3}, {0, 1, 2, 3, 4}, {1, 2, 3, 4, 4}, {2, 3, 4, 4, 4}};
}

}  // namespace armlab
