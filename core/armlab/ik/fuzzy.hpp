#pragma once
// A small two-input Mamdani engine for the PD-like fuzzy IK of thesis §3.2: triangular membership functions
// (3.6), rules (3.7) from a table such as Table 3.1, min inference and centre-average defuzzification (thesis C4).
#include <array>
#include <vector>

namespace armlab {

/// Triangle with feet `left`, `right` and peak `peak` (thesis E7: in (3.6) b is the peak).
/// left == peak makes a left shoulder (μ = 1 for x ≤ peak), right == peak a right shoulder.
struct TriangularMembership {
  double left = -1, peak = 0, right = 1;
};
/// eq. (3.6): f(x; a, b, c) = max(min((x − a)/(b − a), (c − x)/(c − b)), 0), with shoulders as above.
double membershipDegree(const TriangularMembership& set, double x);

/// Rule l: IF input1 is A1[i] AND input2 is A2[j] THEN output is B[rules[i][j]] (3.7). Firing strength
/// min(μ_i, μ_j); output Σ w c_B / Σ w with c_B the peak of the output set (centre average).
class FuzzyPdInference {
 public:
  static constexpr int kMaxSets = 9;

  /// Throws InputError if a set list is empty or longer than kMaxSets, the rule table is not
  /// |input1| × |input2|, or a rule names an output set that does not exist.
  FuzzyPdInference(std::vector<TriangularMembership> input1Sets, std::vector<TriangularMembership> input2Sets,
                   std::vector<double> outputPeaks, std::vector<std::vector<int>> rules);

  /// Thesis C4: five sets NB, NS, Z, PS, PB peaking at −1, −0.5, 0, 0.5, 1 (half-width 0.5, shoulders at the
  /// ends) for both inputs and the output, and the rules of Table 3.1.
  static FuzzyPdInference thesisTable31();

  /// Crisp output for crisp inputs (inputs outside the universe fire the shoulder sets). 0 if no rule fires.
  double evaluate(double input1, double input2) const;

  const std::vector<std::vector<int>>& rules() const { return rules_; }

 private:
  std::vector<TriangularMembership> input1Sets_, input2Sets_;
  std::vector<double> outputPeaks_;
  std::vector<std::vector<int>> rules_;
  std::array<int, kMaxSets * kMaxSets> flatRules_{};
};

/// Table 3.1 as printed, rows e = NB..PB, columns ė = NB..PB, entries 0..4 = NB..PB.
std::vector<std::vector<int>> thesisRuleTable31();

}  // namespace armlab
