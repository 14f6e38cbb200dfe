#pragma once
// A small two-input Mamdani engine for the PD-like fuzzy IK of thesis §3.2: triangular membership functions
// (3.6), rules (3.7) from a table such as Table 3.1, min inference and centre-average defuzzification (thesis C4);
// and its interval type-2 extension (thesis §6.2, issue 15 item 3): each triangle blurred into a footprint of
// uncertainty, interval firing strengths, Karnik–Mendel type reduction.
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

  /// Table 3.1's rules on a tunable five-set partition (issue 15 item 4, membership tuning): each universe has
  /// peaks −1, −a, 0, a, 1 with 0 < a < 1 (`errorPeak` for input 1, `ratePeak` for input 2, `outputPeak` for the
  /// output), every triangle's feet on its neighbours' peaks and shoulders at ±1. One number per universe keeps the
  /// sets ordered, a partition of unity and odd-symmetric (a PD law that treats +e and −e alike) for every a in
  /// (0, 1). fivePartition(0.5, 0.5, 0.5) is thesisTable31() bit for bit. Throws InputError outside (0, 1).
  static FuzzyPdInference fivePartition(double errorPeak, double ratePeak, double outputPeak);

  /// Crisp output for crisp inputs (inputs outside the universe fire the shoulder sets). 0 if no rule fires.
  double evaluate(double input1, double input2) const;

  const std::vector<std::vector<int>>& rules() const { return rules_; }
  const std::vector<TriangularMembership>& input1Sets() const { return input1Sets_; }
  const std::vector<TriangularMembership>& input2Sets() const { return input2Sets_; }
  const std::vector<double>& outputPeaks() const { return outputPeaks_; }
  /// Rule (i, j)'s output set.
  int rule(std::size_t i, std::size_t j) const { return flatRules_[i * kMaxSets + j]; }

 private:
  std::vector<TriangularMembership> input1Sets_, input2Sets_;
  std::vector<double> outputPeaks_;
  std::vector<std::vector<int>> rules_;
  std::array<int, kMaxSets * kMaxSets> flatRules_{};
};

/// Centre average over the output sets: Σ_k F_k c_k / Σ_k F_k, summed in k order (0 if Σ F = 0). The type-1
/// engine and every switch point of the type-2 reduction use this one sum, so with a zero footprint the two give
/// the same double (test_fuzzy.cpp).
double centreAverage(const double* strengths, const double* centres, int count);

/// Interval type-2 triangle: the type-1 triangle with each sloped side's foot moved out by `footprint` (upper
/// membership) and in by `footprint` (lower membership); shoulders stay flat. footprint = 0 is the type-1 set.
struct IntervalMembership {
  double lower = 0, upper = 0;
};
IntervalMembership intervalMembershipDegree(const TriangularMembership& set, double footprint, double x);

/// Type-reduced interval [y_l, y_r] of a rule base with crisp consequents c_k (sorted ascending) and interval
/// firing strengths [f̲_k, f̄_k] (Karnik & Mendel 2001; Mendel, Uncertain Rule-Based Fuzzy Systems, 2nd ed. §7.5):
///   y_l = min over L of (Σ_{k≤L} f̄_k c_k + Σ_{k>L} f̲_k c_k) / (Σ_{k≤L} f̄_k + Σ_{k>L} f̲_k), y_r the max with
///   the roles of f̲, f̄ swapped. Both are 0 if no upper strength is positive.
struct TypeReducedInterval {
  double left = 0, right = 0;
  int iterations = 0;  ///< KM iterations used (left + right)
};
/// The Karnik–Mendel iteration: start at the mid-strength average, switch at the centre bracketing the current y,
/// repeat until the switch point stops moving (at most count + 1 passes each; it converges in a finite number).
TypeReducedInterval karnikMendel(const double* lowerStrengths, const double* upperStrengths, const double* centres,
                                 int count);
/// The same interval by trying every switch point L = 0..count (the definition above); for tests and checking.
TypeReducedInterval typeReduceByEnumeration(const double* lowerStrengths, const double* upperStrengths,
                                            const double* centres, int count);

/// The two-input rule base of a FuzzyPdInference with interval type-2 inputs: footprint δ ≥ 0 (input units) on
/// every input set, interval firing [min(μ̲_i, μ̲_j), min(μ̄_i, μ̄_j)], strengths summed per output set,
/// Karnik–Mendel reduction and the output (y_l + y_r)/2. δ = 0 gives FuzzyPdInference::evaluate bit for bit.
class IntervalType2FuzzyPd {
 public:
  /// Throws InputError unless 0 ≤ footprint < footprintLimit(typeOne) (0.25 for C4's sets), or if the output
  /// peaks are not strictly increasing.
  IntervalType2FuzzyPd(FuzzyPdInference typeOne, double footprint);
  double evaluate(double input1, double input2) const;
  /// [y_l, y_r] before the final average.
  TypeReducedInterval evaluateInterval(double input1, double input2) const;
  double footprint() const { return footprint_; }
  /// The largest footprint allowed for `typeOne` (exclusive): half the narrowest sloped side of an input set.
  static double footprintLimit(const FuzzyPdInference& typeOne);

 private:
  FuzzyPdInference typeOne_;
  double footprint_;
};

/// Table 3.1 as printed, rows e = NB..PB, columns ė = NB..PB, entries 0..4 = NB..PB.
std::vector<std::vector<int>> thesisRuleTable31();

}  // namespace armlab
