#pragma once
// Per-joint gains from one closed-loop bandwidth ω and damping ratio ζ, scaled by each joint's inertia, so that one
// setting suits joints that move 30 kg·m² (the SCARA's shoulder) and 1.65e-3 kg·m² (its wrist) alike: a fixed
// torque gain tuned for the 2-link arm puts the wrist's poles beyond RK4's stability at 1 kHz (docs/serial_chains.md).
//
// Diagonal scaling cannot see a light *coupled* mode: the Panda near q2 = 0 (joints 1 and 3 coaxial) has λ_min(M)
// far below every M_jj, and torque-gain laws (PID, P-SMC, adaptive, HJI) then put a pole there beyond RK4 at 1 kHz.
//
// With m_j = M_jj(q) of the nominal model (the rotor inertia included), the linearised loop of each law is given the
// error dynamics ë + 2ζω ė + ω² e = 0 (docs/serial_chains.md, "Gains from a bandwidth"):
//   pid            kp = m ω², kd = 2ζω m, ki = m ω³ / 10 (a slow integral: Routh holds for ζ ≥ 0.05)
//   ctc, rbf_ctc   kp = ω², kd (kv) = 2ζω  (the law multiplies by M0 itself); rbf_ctc γ_w = 20 min(1, λ_min(M)²)
//                  (its weight law divides by M0, so it learns as 1/M² on the lightest mode)
//   hybrid         kp = ω², kv = 2ζω, robust gain k = 0.1 m ω²
//   smc_sign/sat   c = ω, k = 0.1 m ω²  (robust torque: 10 % of the torque that accelerates the joint by ω² rad/s²)
//   psmc           c = ω, kp = m ω², h = 2ζω m φ + 1.5 |G_j(q)| (inside the layer h·sat(s/φ) acts as the damping
//                  2ζω m; the law is model free, so the robust gain also holds gravity)
//   adaptive_pdsmc kp = m ω², kd = 2ζω m  (Λ = kd⁻¹ kp = ω / (2ζ)); on a chain L = ω² λ_min(M) / |Y_g|², Y_g the
//                  regressor at rest (gravity): the adaptation loop's frequency √(L |Y|²/λ_min(M)) stays near ω
//   hji_nn         α = ω / (2ζ), γ from 1/(2γ²) + ½ = 2ζω m (clipped to γ's range)
#include "armlab/control/controller.hpp"

namespace armlab {

struct BandwidthTuning {
  double bandwidth = 10.0;    ///< ω, rad/s (> 0)
  double dampingRatio = 1.0;  ///< ζ (> 0)
};

/// Sets `controller`'s gain groups from `tuning` and the nominal model's inertia at `q`. Throws InputError for a
/// controller kind it has no rule for, a non-positive ω or ζ, or a gain outside its parameter's range.
void applyBandwidthTuning(Controller& controller, const DynamicsModel& nominal, ConstVectorRef q,
                          const BandwidthTuning& tuning);

}  // namespace armlab
