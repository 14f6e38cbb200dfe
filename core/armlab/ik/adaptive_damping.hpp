#pragma once
// Damping laws for the DLS map J_DLS⁺ = Jᵀ(JJᵀ + λ²I)⁻¹ of (2.17) (issue 15 item 2, thesis §6.2: "fuzzy rules can
// be designed and give large value when the solution is near to the singularities and reduce the damping factor
// when the end effector far away from the singularity"):
//   fixed     λ = λ0 (the thesis's DLS, λ = 0.1);
//   nakamura  λ² = λ0² (1 − w/w0)² for w < w0, else 0 (Nakamura & Hanafusa 1986), w = √det(J Jᵀ) (Yoshikawa);
//   fuzzy     λ = λmin + (λmax − λmin) · F(w/w0, ‖e‖/e0), F a 3 × 3 Mamdani rule base on the project's engine
//             (fuzzy.hpp) whose output peaks lie in [0, 1], so λ ∈ [λmin, λmax] by construction.
#include <vector>

#include "armlab/ik/cartesian_trajectory.hpp"
#include "armlab/ik/fuzzy.hpp"
#include "armlab/kinematics/kinematic_chain.hpp"
#include "armlab/util/types.hpp"

namespace armlab {

/// Yoshikawa's manipulability w = √det(J Jᵀ) of a task Jacobian (m × n, m ≤ n; for m > n, √det(JᵀJ)). Never NaN
/// for a finite J: a determinant that rounds below zero at an exact singularity counts as 0.
double manipulabilityMeasure(const Matrix& jacobian);

/// Nakamura's rule: λ0 (1 − w/w0) for w < w0, else 0. Requires λ0 ≥ 0 and w0 > 0 (checked by the caller).
double nakamuraDamping(double manipulability, double lambda0, double threshold);

/// The fuzzy damping schedule. Inputs (each clipped to [0, 1]): m = w/w0 with sets Small (shoulder, 0..0.5),
/// Medium (0, 0.5, 1), Large (0.5..1, shoulder); n = ‖e‖/e0 with the same three sets. Output peaks
/// Zero 0, Small 1/3, Medium 2/3, Large 1. Rules (rows m = S, M, L; columns n = S, M, L):
///   S: M L L    near the singularity always damp, more when the correction K e is large
///   M: Z S M    in the transition damp only while the error is not small
///   L: Z Z S    far from it: no damping (DLS = exact inverse), a little against a large transient only
class FuzzyDampingRule {
 public:
  /// Throws InputError naming the bad value: needs 0 ≤ λmin ≤ λmax, λmax > 0, w0 > 0, e0 > 0, all finite.
  FuzzyDampingRule(double lambdaMin, double lambdaMax, double manipulabilityThreshold, double errorScale);
  double damping(double manipulability, double errorNorm) const;
  /// The rule table (3 × 3, entries 0..3 = Z, S, M, L), for the docs and tests.
  static std::vector<std::vector<int>> ruleTable();

 private:
  double lambdaMin_, lambdaMax_, threshold_, errorScale_;
  FuzzyPdInference rules_;
};

/// 10 % of the largest manipulability of `chain`'s task Jacobian for `axes` over 2000 configurations drawn
/// uniformly inside the joint limits (seed fixed): the default w0 for Nakamura's and the fuzzy rule, so that
/// "near a singularity" means the same fraction of each robot's own scale.
double defaultManipulabilityThreshold(const KinematicChain& chain, const std::vector<TaskAxis>& axes);

}  // namespace armlab
