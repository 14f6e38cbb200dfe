// LMI analysis and synthesis of §4.5/§4.13 in the forms of thesis E14, each result checked independently with Eigen.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "armlab/lmi/gain_lmi.hpp"
#include "armlab/util/error.hpp"

namespace armlab::lmi {
namespace {

Vector pair(double a, double b) { return (Vector(2) << a, b).finished(); }

// Independent of certificate.cpp: the largest singular value of (jωI − A)⁻¹ on a dense logarithmic grid, refined by
// golden-section search around the best grid point.
double gridResolventPeakSquared(const Matrix& A) {
  auto value = [&](double omega) {
    Eigen::MatrixXcd m = -A.cast<std::complex<double>>();
    m.diagonal().array() += std::complex<double>(0.0, omega);
    const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXcd>(m).singularValues();
    return 1.0 / (s(s.size() - 1) * s(s.size() - 1));
  };
  double best = value(0.0), bestOmega = 0.0;
  const int points = 4000;
  std::vector<double> grid(points);
  for (int i = 0; i < points; ++i) grid[i] = 1e-4 * std::pow(1e8, static_cast<double>(i) / (points - 1));
  int bestIndex = -1;
  for (int i = 0; i < points; ++i) {
    const double v = value(grid[i]);
    if (v > best) best = v, bestOmega = grid[i], bestIndex = i;
  }
  if (bestIndex < 0) return best;
  double a = bestIndex > 0 ? grid[bestIndex - 1] : 0.0, b = bestIndex + 1 < points ? grid[bestIndex + 1] : bestOmega;
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int k = 0; k < 100; ++k) {
    const double c = b - ratio * (b - a), d = a + ratio * (b - a);
    if (value(c) > value(d)) b = d; else a = c;
  }
  return std::max(best, value(0.5 * (a + b)));
}

TEST(ResolventPeak, MatchesADenseFrequencyGrid) {
  for (const auto& [kp, kv] : std::vector<std::pair<double, double>>{{25, 10}, {250, 25}, {5, 1}, {100, 2}, {25, 250}}) {
    const Matrix A = pdClosedLoopMatrix(pair(kp, 1.5 * kp), pair(kv, 0.7 * kv));
    const ResolventPeak peak = resolventPeak(A);
    ASSERT_TRUE(peak.hurwitz);
    EXPECT_NEAR(peak.value, gridResolventPeakSquared(A), 1e-8 * peak.value) << kp << ", " << kv;
  }
}

TEST(ResolventPeak, OverdampedJointPeaksAtZeroFrequency) {
  // One joint with kv² ≫ kp: the peak is at ω = 0, where (−A)⁻¹ = [[kv/kp, 1/kp], [−1, 0]].
  const Matrix A = pdClosedLoopMatrix(Vector::Constant(1, 25.0), Vector::Constant(1, 250.0));
  const Matrix inverse = (Matrix(2, 2) << 10.0, 0.04, -1.0, 0.0).finished();
  const double expected = std::pow(Eigen::JacobiSVD<Matrix>(inverse).singularValues()(0), 2);
  EXPECT_NEAR(resolventPeak(A).value, expected, 1e-10 * expected);
}

TEST(GainAnalysis, BetaEqualsTheFrequencyDomainValueOnAGrid) {
  // E14a: min β = sup_ω ‖(jωI − A)⁻¹‖². Joints differ so that the worst one has to be found.
  int solved = 0;
  for (double kp : {1.0, 5.0, 25.0, 100.0, 250.0, 1000.0}) {
    for (double kv : {1.0, 5.0, 10.0, 25.0}) {
      const GainAnalysis analysis = analyzeGain(pair(kp, 1.5 * kp), pair(kv, 0.7 * kv));
      ASSERT_EQ(analysis.status, SdpStatus::Optimal) << kp << ", " << kv << ": " << analysis.message;
      EXPECT_LE(analysis.relativeMismatch, 1e-6) << kp << ", " << kv << ": " << analysis.message;
      EXPECT_NEAR(analysis.gamma, 1.0 / std::sqrt(analysis.beta), 1e-15);
      // The P returned certifies β (up to the solver's tolerance): the LMI matrix at 1.000001·β is negative definite.
      const Matrix lmi = riccatiLmiMatrix(analysis.closedLoop, analysis.P, analysis.beta * (1.0 + 1e-6));
      EXPECT_LT(Eigen::SelfAdjointEigenSolver<Matrix>(0.5 * (lmi + lmi.transpose())).eigenvalues().maxCoeff(), 0.0);
      ++solved;
    }
  }
  EXPECT_EQ(solved, 24);
}

TEST(GainAnalysis, SolvesHeavilyOverdampedGains) {
  // Heavily overdamped gains (Table 4.1's printed hybrid kp = 25, kv = 250: an error pole at −0.1 1/s, β ≈ 101) defeat
  // DSDP's end-game from its default start (it stopped with a relative gap of 7e-6); from the strictly feasible start
  // and the rescaled re-solve they are found, and must match the frequency-domain value.
  for (const auto& [kp, kv] : std::vector<std::pair<double, double>>{{25, 250}, {1, 250}, {5, 50}, {250, 250}}) {
    const GainAnalysis analysis = analyzeGain(pair(kp, kp), pair(kv, kv));
    EXPECT_NEAR(analysis.frequencyBeta, gridResolventPeakSquared(analysis.closedLoop), 1e-7 * analysis.frequencyBeta);
    ASSERT_EQ(analysis.status, SdpStatus::Optimal) << kp << ", " << kv << ": " << analysis.message;
    EXPECT_LE(analysis.relativeMismatch, 1e-6) << kp << ", " << kv;
  }
}

TEST(GainAnalysis, PureProportionalGainIsInfeasible) {
  // Thesis E13: A_new = [[0, I], [−Kp, 0]] has eigenvalues ±j√kp, so (4.40) has no solution for any kp.
  for (double kp : {1.0, 5.0, 25.0, 1000.0}) {
    const GainAnalysis analysis = analyzeGain(pair(kp, kp), pair(0.0, 0.0));
    EXPECT_EQ(analysis.status, SdpStatus::Infeasible) << kp << ": " << analysis.message;
    EXPECT_TRUE(std::isinf(analysis.frequencyBeta));
    EXPECT_NE(analysis.message.find("E13"), std::string::npos);
  }
  EXPECT_EQ(analyzeGain(pair(25, 25), pair(-1.0, 10.0)).status, SdpStatus::Infeasible);  // unstable joint 1
}

TEST(GainAnalysis, RejectsBadGains) {
  EXPECT_THROW(analyzeGain(pair(25, 25), Vector::Constant(3, 10.0)), InputError);
  EXPECT_THROW(analyzeGain(Vector(0), Vector(0)), InputError);
  EXPECT_THROW(analyzeGain(pair(25, std::nan("")), pair(10, 10)), InputError);
  EXPECT_THROW(analyzeGain(pair(25, 25), pair(10, INFINITY)), InputError);
}

// The Schur form of (4.52) built here, apart from certificate.cpp: [[AᵀP + PA + I, P], [P, −βI]].
double schurMaxEigenvalue(const Matrix& A, const Matrix& P, double beta) {
  const Eigen::Index s = A.rows();
  Matrix lmi(2 * s, 2 * s);
  lmi << A.transpose() * P + P * A + Matrix::Identity(s, s), P, P, -beta * Matrix::Identity(s, s);
  return Eigen::SelfAdjointEigenSolver<Matrix>(0.5 * (lmi + lmi.transpose())).eigenvalues().maxCoeff();
}

TEST(GainSynthesis, SynthesizedGainMakesTheLmiNegativeDefinite) {
  for (double bound : {1.0, 10.0, 50.0, 500.0}) {
    SynthesisOptions options;
    options.gainBound = bound;
    const GainSynthesis result = synthesizeGains(options);
    ASSERT_EQ(result.status, SdpStatus::Optimal) << bound << ": " << result.message;
    ASSERT_EQ(result.kp.size(), 2);
    const Matrix A = pdClosedLoopMatrix(result.kp, result.kv);
    const Eigen::VectorXcd poles = Eigen::EigenSolver<Matrix>(A).eigenvalues();
    EXPECT_LT(poles.real().maxCoeff(), 0.0);
    EXPECT_LT(schurMaxEigenvalue(A, result.P, result.beta), 0.0) << bound;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix>(result.P).eigenvalues().minCoeff(), 0.0);
    EXPECT_TRUE(result.certificate.holds);
    // The exact β of the returned gain can only be better than the one the synthesis certified.
    EXPECT_LE(result.exactBeta, result.beta * (1.0 + 1e-9));
    EXPECT_NEAR(result.exactBeta, gridResolventPeakSquared(A), 1e-7 * result.exactBeta);
    // E14: the optimum sits on the bound ‖Y‖ = ȳ, and ‖F‖ ≤ ȳ / q_min.
    EXPECT_NEAR(Eigen::JacobiSVD<Matrix>(result.Y).singularValues()(0), bound, 1e-4 * bound);
    const Matrix F = result.Y * result.Q.inverse();
    EXPECT_LE(Eigen::JacobiSVD<Matrix>(F).singularValues()(0), bound / options.qMin * (1.0 + 1e-6));
    EXPECT_NEAR(F(0, 0), result.kp[0], 1e-9 * result.kp[0]);
    EXPECT_NEAR(F(1, 3), result.kv[1], 1e-9 * result.kv[1]);
    EXPECT_NEAR(F(0, 1), 0.0, 1e-9 * result.kp[0]);  // diagonal per joint
  }
}

TEST(GainSynthesis, GammaGrowsWithTheBoundTowardsOne) {
  SynthesisOptions options;
  const std::vector<TradeOffPoint> curve = gammaVersusBound(options, logSpacedBounds(0.5, 1000.0, 8));
  ASSERT_EQ(curve.size(), 8u);
  for (std::size_t i = 0; i < curve.size(); ++i) {
    ASSERT_EQ(curve[i].status, SdpStatus::Optimal) << curve[i].gainBound;
    // β ≥ 1 for any PD gain ((−A)⁻¹ has an entry −1), so γ < 1; and γ² < 1 − q_min² (the (1,1) entry of the LMI).
    EXPECT_LT(curve[i].gamma * curve[i].gamma, 1.0 - options.qMin * options.qMin);
    if (i > 0) {
      EXPECT_GE(curve[i].gamma, curve[i - 1].gamma - 1e-7);
    }
  }
  EXPECT_GT(curve.back().gamma, 0.99);
  EXPECT_NEAR(curve.front().gainBound, 0.5, 1e-12);
  EXPECT_NEAR(curve.back().gainBound, 1000.0, 1e-9);
}

TEST(GainSynthesis, ReportsAnUnreachableBoundAsInfeasible) {
  SynthesisOptions options;
  options.gainBound = 1e-4;  // Y ≈ 0: almost no feedback around the double integrator
  const GainSynthesis result = synthesizeGains(options);
  EXPECT_EQ(result.status, SdpStatus::Infeasible) << result.message;
  EXPECT_EQ(result.kp.size(), 0);
}

TEST(GainSynthesis, RejectsBadRequests) {
  SynthesisOptions options;
  options.gainBound = -1.0;
  EXPECT_THROW(synthesizeGains(options), InputError);
  options.gainBound = std::nan("");
  EXPECT_THROW(synthesizeGains(options), InputError);
  options = SynthesisOptions{};
  options.qMin = 1.0;
  EXPECT_THROW(synthesizeGains(options), InputError);
  options = SynthesisOptions{};
  options.dof = 0;
  EXPECT_THROW(synthesizeGains(options), InputError);
  EXPECT_THROW(logSpacedBounds(-1.0, 10.0, 5), InputError);
  EXPECT_THROW(gammaVersusBound(SynthesisOptions{}, {}), InputError);
  EXPECT_THROW(solvePrintedProblem(PrintedProblem::Eq455, 0), InputError);
}

TEST(PrintedProblems, AreUnboundedWithXFree) {
  // Thesis E14: β → 0 only as P → 0, so K = P⁻¹X grows without bound and no gain comes out.
  for (PrintedProblem problem : {PrintedProblem::Eq455, PrintedProblem::Eq4101}) {
    const PrintedProblemReport report = solvePrintedProblem(problem, 2);
    EXPECT_EQ(report.status, SdpStatus::Unbounded) << report.message;
    EXPECT_LT(report.beta, 1e-5);
    EXPECT_GT(report.gainNorm, 1e3);
    EXPECT_NE(report.message.find("E14"), std::string::npos);
  }
}

TEST(GainSynthesis, TwoThreadsAtOnceGiveTheSequentialResults) {
  SynthesisOptions options;
  const GainSynthesis reference = synthesizeGains(options);
  const GainAnalysis referenceAnalysis = analyzeGain(pair(25, 25), pair(10, 10));
  ASSERT_EQ(reference.status, SdpStatus::Optimal);
  std::vector<int> mismatches(2, 0);
  auto worker = [&](int index) {
    for (int i = 0; i < 10; ++i) {
      const GainSynthesis s = synthesizeGains(options);
      const GainAnalysis a = analyzeGain(pair(25, 25), pair(10, 10));
      if (s.status != SdpStatus::Optimal || s.kp != reference.kp || s.kv != reference.kv ||
          a.beta != referenceAnalysis.beta) {
        ++mismatches[index];
      }
    }
  };
  std::thread first(worker, 0), second(worker, 1);
  first.join();
  second.join();
  EXPECT_EQ(mismatches[0], 0);
  EXPECT_EQ(mismatches[1], 0);
}

}  // namespace
}  // namespace armlab::lmi
