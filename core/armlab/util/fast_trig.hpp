#pragma once
// sin and cos of one angle in one pass, for the integrator's inner loop (the 2-link model needs sin/cos of q1 and
// q2 at every RK4 stage). libm's sincos was ~17 % of a CTC step (bench/core, callgrind: ~110 instructions a call,
// most of it call overhead, range checks and spills around two calls); this inlined version with the same
// algorithm — Cody–Waite reduction by π/2 with a three-part constant and fdlibm's minimax kernels, evaluated in
// another order (below) — is within 1 ulp of libm for |x| ≤ 4 (joint angles) and 2 ulp up to |x| = 1e5
// (tests/core/test_fast_trig.cpp), and falls back to libm beyond that and for non-finite x.
#include <cmath>

namespace armlab {

struct SinCos {
  double sin;
  double cos;
};

inline SinCos sinCos(double x) {
  if (!(std::abs(x) <= 1e5)) return {std::sin(x), std::cos(x)};  // large or NaN: libm's full reduction
  // x = k·π/2 + r, |r| ≤ π/4 (plus rounding). π/2 split as in fdlibm's __ieee754_rem_pio2 (33 + 33 + 53 bits):
  // k·pio2_1 and k·pio2_2 are exact for |k| < 2^20, so r carries the reduction error of pio2_2t only.
  constexpr double twoOverPi = 6.36619772367581382433e-01;
  constexpr double pio2_1 = 1.57079632673412561417e+00;
  constexpr double pio2_2 = 6.07710050630396597660e-11;
  constexpr double pio2_2t = 2.02226624879595063154e-21;
  // Round to nearest by the 1.5·2^52 shift (exact for |x·2/π| < 2^51; std::nearbyint is a libm call on baseline x86-64).
  constexpr double roundingShift = 6755399441055744.0;
  // The step of a simulation is one chain of dependent operations (each RK4 stage needs the previous one's sin/cos),
  // so this is written for latency, not instruction count: joint angles within ±0.78 rad (k = 0, where the
  // reduction would give r = x exactly) skip the reduction's 21-cycle chain, and the polynomials are evaluated
  // with Estrin's scheme (powers of z in parallel) instead of Horner's. 28 → 19 ns per sin/cos pair of two angles in
  // a dependent loop (25 ns with the reduction); the error bound is the same (tests/core/test_fast_trig.cpp).
  double r = x;
  long long quadrant = 0;
  if (!(std::abs(x) < 0.78)) {  // |x·2/π| < 0.4966: k = 0 below
    const double k = (x * twoOverPi + roundingShift) - roundingShift;
    r = ((x - k * pio2_1) - k * pio2_2) - k * pio2_2t;
    quadrant = static_cast<long long>(k) & 3;
  }
  const double z = r * r;
  const double z2 = z * z;
  // fdlibm __kernel_sin / __kernel_cos minimax coefficients on [−π/4, π/4].
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double sinPoly = (S2 + z * S3) + z2 * ((S4 + z * S5) + z2 * S6);
  const double s = r + (z * r) * (S1 + z * sinPoly);
  const double cosPoly = z * ((C1 + z * C2) + z2 * ((C3 + z * C4) + z2 * (C5 + z * C6)));
  const double halfZ = 0.5 * z;
  const double w = 1.0 - halfZ;
  const double c = w + (((1.0 - w) - halfZ) + z * cosPoly);
  switch (quadrant) {
    case 0: return {s, c};
    case 1: return {c, -s};
    case 2: return {-s, -c};
    default: return {-c, s};
  }
}

}  // namespace armlab
