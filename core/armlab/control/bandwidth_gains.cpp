#include "armlab/control/bandwidth_gains.hpp"

#include <algorithm>
#include <cmath>

#include "armlab/model/serial_chain_dynamics.hpp"
#include "armlab/util/error.hpp"

namespace armlab {

void applyBandwidthTuning(Controller& controller, const DynamicsModel& nominal, ConstVectorRef q,
                          const BandwidthTuning& tuning) {
  const double w = tuning.bandwidth, zeta = tuning.dampingRatio;
  require(std::isfinite(w) && w > 0.0, "bandwidth tuning: the bandwidth must be a positive number (rad/s)");
  require(std::isfinite(zeta) && zeta > 0.0, "bandwidth tuning: the damping ratio must be positive");
  const int n = nominal.dof();
  require(controller.dof() == n, "bandwidth tuning: controller and model have different joint counts");
  Matrix mass(n, n);
  nominal.massMatrix(q, mass);
  const Vector m = mass.diagonal();
  ParameterSet& p = controller.parameters();
  auto perJoint = [&](const std::string& group, const Vector& values) {
    p.setGroup(group, std::vector<double>(values.data(), values.data() + values.size()));
  };
  const Vector ones = Vector::Ones(n);
  const std::string kind = controller.kind();
  if (kind == "pid") {
    perJoint("kp", m * w * w);
    perJoint("kd", m * 2.0 * zeta * w);
    perJoint("ki", m * w * w * w / 10.0);
  } else if (kind == "ctc" || kind == "rbf_ctc") {
    perJoint("kp", ones * w * w);
    perJoint(kind == "ctc" ? "kd" : "kv", ones * 2.0 * zeta * w);
    if (kind == "rbf_ctc") {
      // Ẇ = γ_w h xᵀ P B M0⁻¹ learns as 1/M² in the joint's acceleration: scale the one rate by the lightest mode.
      const double lightest = Eigen::SelfAdjointEigenSolver<Matrix>(mass, Eigen::EigenvaluesOnly).eigenvalues()[0];
      p.set("gamma_w", 20.0 * std::min(1.0, lightest * lightest));
    }
  } else if (kind == "hybrid") {
    perJoint("kp", ones * w * w);
    perJoint("kv", ones * 2.0 * zeta * w);
    perJoint("k", m * 0.1 * w * w);
  } else if (kind == "smc_sign" || kind == "smc_sat") {
    perJoint("c", ones * w);
    perJoint("k", m * 0.1 * w * w);
  } else if (kind == "psmc") {
    perJoint("c", ones * w);
    perJoint("kp", m * w * w);
    // Model free: the robust gain must also hold gravity, which nothing else in the law cancels.
    Vector gravity(n);
    nominal.gravity(q, gravity);
    perJoint("h", m * 2.0 * zeta * w * p.value("phi") + 1.5 * gravity.cwiseAbs());
  } else if (kind == "adaptive_pdsmc") {
    perJoint("kp", m * w * w);
    perJoint("kd", m * 2.0 * zeta * w);
    if (const auto* chain = dynamic_cast<const SerialChainDynamics*>(&nominal)) {
      // The adaptation loop Ṡ = −M⁻¹ Y θ̃, θ̃̇ = L Yᵀ S oscillates at about √(L |Y|² / λ_min(M)): keep it at ω.
      Matrix regressor(n, kLinkParameterCount * n);
      SerialChainData data(chain->chain());
      const Vector zero = Vector::Zero(n);
      computeRegressor(*chain, data, q, zero, zero, zero, regressor);  // the gravity columns at q
      const double size = regressor.squaredNorm() + 2.0 * n;           // + the friction columns (~1 each)
      const double lightest = Eigen::SelfAdjointEigenSolver<Matrix>(mass, Eigen::EigenvaluesOnly).eigenvalues()[0];
      p.set("L", std::min(w * w * lightest / size, p.specs()[static_cast<std::size_t>(p.find("L"))].maximum));
    }
  } else if (kind == "hji_nn") {
    perJoint("alpha", ones * w / (2.0 * zeta));
    Vector gamma(n);
    const int first = p.find("gamma1");
    for (int j = 0; j < n; ++j) {
      const double gain = std::max(2.0 * zeta * w * m[j] - 0.5, 1e-12);  // 1/(2γ²)
      const ParameterSpec& spec = p.specs()[static_cast<std::size_t>(first + j)];
      gamma[j] = std::clamp(1.0 / std::sqrt(2.0 * gain), spec.minimum, spec.maximum);
    }
    perJoint("gamma", gamma);
  } else {
    throw InputError("bandwidth tuning: no rule for controller '" + kind + "'");
  }
}

}  // namespace armlab
