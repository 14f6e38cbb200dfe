// The DSDP wrapper on problems with known answers, its error paths, and concurrent use (DSDP has global state).
#include <gtest/gtest.h>

#include <limits>
#include <thread>

#include "armlab/lmi/sdp.hpp"
#include "armlab/util/error.hpp"

namespace armlab::lmi {
namespace {

// One variable y, 1×1 blocks: F0 + y F1 ⪰ 0 for each (constant, coefficient) pair.
SdpProblem scalarProblem(double objective, const std::vector<std::pair<double, double>>& blocks) {
  SdpProblem problem;
  problem.variableCount = 1;
  problem.objective = Vector::Constant(1, objective);
  for (const auto& [constant, coefficient] : blocks) {
    LmiBlock block;
    block.constant = Matrix::Constant(1, 1, constant);
    block.coefficients = {Matrix::Constant(1, 1, coefficient)};
    problem.blocks.push_back(block);
  }
  return problem;
}

// max y s.t. [[1 − y, y/2], [y/2, 2 − y]] ⪰ 0.
SdpProblem twoByTwoProblem() {
  SdpProblem problem;
  problem.variableCount = 1;
  problem.objective = Vector::Constant(1, 1.0);
  LmiBlock block;
  block.constant = (Matrix(2, 2) << 1.0, 0.0, 0.0, 2.0).finished();
  block.coefficients = {(Matrix(2, 2) << -1.0, 0.5, 0.5, -1.0).finished()};
  problem.blocks.push_back(block);
  return problem;
}

TEST(Sdp, MaximisesOverAMatrixInequality) {
  // The determinant (1 − y)(2 − y) − y²/4 = ¾y² − 3y + 2 vanishes first at y = 2 − 2/√3 (where 1 − y > 0).
  const SdpProblem problem = twoByTwoProblem();
  const SdpSolution solution = solveSdp(problem);
  ASSERT_EQ(solution.status, SdpStatus::Optimal) << solution.message;
  EXPECT_NEAR(solution.y[0], 2.0 - 2.0 / std::sqrt(3.0), 1e-7);
  EXPECT_NEAR(blockMinimumEigenvalue(problem, 0, solution.y), 0.0, 1e-7);
}

TEST(Sdp, AStrictlyFeasibleStartReachesTheSameOptimum) {
  // y = 0 is strictly inside ([[1, 0], [0, 2]] ≻ 0); y = 1.5 is outside (1 − y < 0) and must be ignored.
  SdpProblem problem = twoByTwoProblem();
  const SdpSolution fromDefault = solveSdp(problem);
  ASSERT_EQ(fromDefault.status, SdpStatus::Optimal) << fromDefault.message;
  problem.initialPoint = Vector::Constant(1, 0.0);
  const SdpSolution fromInside = solveSdp(problem);
  ASSERT_EQ(fromInside.status, SdpStatus::Optimal) << fromInside.message;
  EXPECT_NEAR(fromInside.y[0], 2.0 - 2.0 / std::sqrt(3.0), 1e-7);
  problem.initialPoint = Vector::Constant(1, 1.5);
  const SdpSolution fromOutside = solveSdp(problem);
  ASSERT_EQ(fromOutside.status, SdpStatus::Optimal) << fromOutside.message;
  EXPECT_EQ(fromOutside.y[0], fromDefault.y[0]);  // the outside point is not used: DSDP's default start, same run
  EXPECT_EQ(fromOutside.iterations, fromDefault.iterations);
  problem.initialPoint = Vector::Constant(2, 0.0);
  EXPECT_THROW(solveSdp(problem), InputError);
  problem.initialPoint = Vector::Constant(1, std::numeric_limits<double>::quiet_NaN());
  EXPECT_THROW(solveSdp(problem), InputError);
}

TEST(Sdp, ReportsAnInfeasibleProblem) {
  // −1 − y ⪰ 0 and −1 + y ⪰ 0: y ≤ −1 and y ≥ 1.
  const SdpSolution solution = solveSdp(scalarProblem(1.0, {{-1.0, -1.0}, {-1.0, 1.0}}));
  EXPECT_EQ(solution.status, SdpStatus::Infeasible) << solution.message;
}

TEST(Sdp, ReportsAnUnboundedProblem) {
  // max y s.t. 1 + y ⪰ 0.
  const SdpSolution solution = solveSdp(scalarProblem(1.0, {{1.0, 1.0}}));
  EXPECT_EQ(solution.status, SdpStatus::Unbounded) << solution.message;
}

TEST(Sdp, RejectsMalformedProblems) {
  SdpProblem problem = scalarProblem(1.0, {{1.0, -1.0}});
  problem.objective = Vector::Constant(2, 1.0);
  EXPECT_THROW(solveSdp(problem), InputError);  // objective size

  problem = scalarProblem(std::nan(""), {{1.0, -1.0}});
  EXPECT_THROW(solveSdp(problem), InputError);  // NaN objective

  problem = scalarProblem(1.0, {{1.0, -1.0}});
  problem.blocks[0].coefficients[0] = Matrix::Identity(2, 2);
  EXPECT_THROW(solveSdp(problem), InputError);  // coefficient size

  problem = scalarProblem(1.0, {{1.0, -1.0}});
  problem.blocks[0].constant = (Matrix(2, 2) << 1.0, 2.0, 0.0, 1.0).finished();
  problem.blocks[0].coefficients[0] = Matrix::Identity(2, 2);
  EXPECT_THROW(solveSdp(problem), InputError);  // asymmetric

  problem = scalarProblem(1.0, {{1.0, -1.0}});
  problem.blocks[0].coefficients.clear();
  EXPECT_THROW(solveSdp(problem), InputError);  // one coefficient per variable
}

TEST(Sdp, ConcurrentSolvesAgreeWithSequentialOnes) {
  const SdpProblem problem = twoByTwoProblem();
  const SdpSolution reference = solveSdp(problem);
  ASSERT_EQ(reference.status, SdpStatus::Optimal);
  std::vector<double> results(2 * 50, 0.0);
  auto worker = [&](int offset) {
    for (int i = 0; i < 50; ++i) {
      const SdpSolution s = solveSdp(problem);
      results[offset + i] = s.status == SdpStatus::Optimal ? s.y[0] : -1.0;
    }
  };
  std::thread first(worker, 0), second(worker, 50);
  first.join();
  second.join();
  for (double y : results) EXPECT_EQ(y, reference.y[0]);  // bit-identical: the mutex serialises DSDP
}

}  // namespace
}  // namespace armlab::lmi
