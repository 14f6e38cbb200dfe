// The inlined sin/cos of the 2-link model's inner loop (armlab/util/fast_trig.hpp) against libm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "armlab/util/fast_trig.hpp"

namespace armlab {
namespace {

// Distance in units in the last place of `expected`.
double ulpsFrom(double value, double expected) {
  if (value == expected) return 0.0;
  const double ulp = std::nextafter(std::abs(expected), std::numeric_limits<double>::infinity()) - std::abs(expected);
  return std::abs(value - expected) / ulp;
}

void expectWithinUlps(double from, double to, double step, double ulps) {
  double worstSin = 0.0, worstCos = 0.0;
  for (double x = from; x <= to; x += step) {
    const SinCos sc = sinCos(x);
    worstSin = std::max(worstSin, ulpsFrom(sc.sin, std::sin(x)));
    worstCos = std::max(worstCos, ulpsFrom(sc.cos, std::cos(x)));
  }
  EXPECT_LE(worstSin, ulps) << "sin on [" << from << ", " << to << "]";
  EXPECT_LE(worstCos, ulps) << "cos on [" << from << ", " << to << "]";
}

TEST(FastTrig, WithinOneUlpOfLibmForJointAngles) { expectWithinUlps(-4.0, 4.0, 1.3e-6, 1.0); }

TEST(FastTrig, WithinTwoUlpsUpToTheReductionLimit) { expectWithinUlps(-1e5, 1e5, 0.0731, 2.0); }

TEST(FastTrig, ExactAtSpecialPointsAndLibmBeyondTheLimit) {
  EXPECT_EQ(sinCos(0.0).sin, 0.0);
  EXPECT_EQ(sinCos(0.0).cos, 1.0);
  EXPECT_EQ(sinCos(-0.0).sin, 0.0);  // sin(−0) = +0: the sign of zero is not kept
  for (double x : {1e5 + 1.0, -3e7, 1e300}) {
    EXPECT_EQ(sinCos(x).sin, std::sin(x)) << x;
    EXPECT_EQ(sinCos(x).cos, std::cos(x)) << x;
  }
  EXPECT_TRUE(std::isnan(sinCos(std::numeric_limits<double>::quiet_NaN()).sin));
  EXPECT_TRUE(std::isnan(sinCos(std::numeric_limits<double>::infinity()).cos));
}

}  // namespace
}  // namespace armlab
