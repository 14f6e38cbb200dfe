#pragma once
// A joint-space controller: (time, measured state, desired state, controller state) → torque (+ state derivative).
//
// Controllers see only the *nominal* model (bound at reset) and the *measured* state; the simulator owns the plant
// and the perturbations. Controllers with internal states (PID integral, adaptive parameter estimates, network
// weights) declare them with stateSize(): the simulator integrates them with the plant in continuous mode, or by a
// forward-Euler update at the control period in sampled mode, exactly like a Simulink continuous / discrete block.
#include <memory>
#include <string>
#include <vector>

#include "armlab/control/parameter.hpp"
#include "armlab/model/dynamics_model.hpp"
#include "armlab/trajectory/trajectory.hpp"

namespace armlab {

class TwoLinkArm;

/// Everything a control law may read at one evaluation. Sizes: n = dof for q, qd; desired is n as well.
struct ControlInput {
  double time = 0.0;
  Eigen::Ref<const Vector> position;      ///< measured q (may contain noise, C12), n
  Eigen::Ref<const Vector> velocity;      ///< measured q̇, n
  const TrajectorySample& desired;        ///< q_d, q̇_d, q̈_d at `time`
  Eigen::Ref<const Vector> state;         ///< controller state x_c, stateSize()
};

class Controller {
 public:
  explicit Controller(int dof) : dof_(dof) {}
  virtual ~Controller() = default;

  /// Registry key, e.g. "ctc", "smc_sat".
  virtual std::string kind() const = 0;
  /// Human-readable name for legends, e.g. "CTC".
  virtual std::string displayName() const = 0;
  virtual std::unique_ptr<Controller> clone() const = 0;

  int dof() const { return dof_; }
  ParameterSet& parameters() { return parameters_; }
  const ParameterSet& parameters() const { return parameters_; }

  /// Binds the nominal model (kept by pointer: it must outlive the controller's use) and resets any caches.
  virtual void reset(const DynamicsModel& nominalModel);

  /// Size of the controller's integrated state.
  virtual int stateSize() const { return 0; }
  /// Initial controller state into `state` (stateSize()).
  virtual void initialState(VectorRef state) const { state.setZero(); }

  /// Evaluates the law: torque (n) and, if stateSize() > 0, the state derivative (stateSize()).
  virtual void compute(const ControlInput& input, VectorRef torque, VectorRef stateDerivative) = 0;

  /// Names (with units in brackets) of recorded internals, e.g. "s1 [rad/s]", "theta_hat_alpha [kg·m²]".
  virtual std::vector<std::string> internalNames() const { return {}; }
  /// The internals of the last compute(), into `values` (internalNames().size()).
  virtual void internals(VectorRef values) const { (void)values; }

  /// A note shown next to the controller in the UI and reports (e.g. "the printed weight law keeps W = 0", C9).
  virtual std::string note() const { return {}; }

  /// A parameter that is a list of any length rather than one value per joint (the Gaussian networks' `centres`),
  /// set from a scenario before a run. Returns false if the controller has no list parameter `name`; throws
  /// InputError naming the problem for bad values.
  virtual bool setListParameter(const std::string& name, const std::vector<double>& values) {
    (void)name, (void)values;
    return false;
  }

 protected:
  const DynamicsModel* nominal_ = nullptr;
  /// nominal_ if it is the 2-link arm, else nullptr: its non-virtual calls take scalar arguments in registers.
  const TwoLinkArm* nominalTwoLink_ = nullptr;
  DynamicsData nominalData_;
  int dof_;
  ParameterSet parameters_;
};

}  // namespace armlab
