#include "armlab/scenario/robot_defaults.hpp"

#include <algorithm>
#include <cmath>

#include "armlab/control/registry.hpp"
#include "armlab/model/robot_library.hpp"
#include "armlab/model/serial_chain_dynamics.hpp"
#include "armlab/model/two_link_arm.hpp"
#include "armlab/sim/simulator.hpp"
#include "armlab/util/error.hpp"

namespace armlab {

namespace {

void replaceAll(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

/// How a default gain follows the joint inertia ratio r = M_jj / M_ref: as r^power. A gain whose unit carries a
/// torque (N·m) acts through M⁻¹, so its useful size is proportional to the inertia (power 1). The HJI law's
/// attenuation γ is dimensionless but sets the feedback gain 1/(2γ²) + ½ on s (N·m·s/rad, Table 4.1): power −½.
/// Everything else (CTC-type gains in 1/s², 1/s, which multiply by the model's M; rates, widths): power 0.
double inertiaPower(const std::string& controllerKind, const ParameterSpec& spec) {
  if (spec.joint < 0) return 0.0;
  if (controllerKind == "hji_nn" && spec.group == "gamma") return -0.5;
  return spec.unit.find("N·m") != std::string::npos ? 1.0 : 0.0;
}

/// The trajectory's joint count, or −1 when it is fixed by the kind but not known here (per-joint sines adapt).
int trajectoryJoints(const TrajectorySpec& trajectory) {
  if (trajectory.kind == "thesis_4_57" || trajectory.kind == "thesis_4_103" || trajectory.kind == "thesis_5_25") return 2;
  if (trajectory.kind == "setpoint") return static_cast<int>(trajectory.setpoint.size());
  if (trajectory.kind == "expression") return static_cast<int>(trajectory.expressions.size());
  // Sines: one value for all joints fits any robot; a per-joint list fits its own length.
  int joints = -1;
  for (const auto* list : {&trajectory.offset, &trajectory.amplitude, &trajectory.frequency, &trajectory.phase})
    if (list->size() > 1) joints = static_cast<int>(list->size());
  return joints;
}

TrajectorySpec jointSines(const DynamicsModel& model) {
  TrajectorySpec sines;
  sines.kind = "sines";
  const auto* chain = dynamic_cast<const SerialChainDynamics*>(&model);
  for (int j = 0; j < model.dof(); ++j) {
    double offset = 0.0, amplitude = 0.3;
    if (chain) {
      const DhJoint& joint = chain->chain().joint(j);
      const double range = joint.upperLimit - joint.lowerLimit;
      if (joint.type == JointType::prismatic) {
        amplitude = std::min(0.1, 0.1 * range);
        offset = joint.lowerLimit + 3.0 * amplitude;
      } else {
        amplitude = std::min(0.3, 0.25 * range);
        offset = joint.lowerLimit + amplitude < 0.0 && joint.upperLimit - amplitude > 0.0
                     ? 0.0
                     : 0.5 * (joint.lowerLimit + joint.upperLimit);
      }
    }
    sines.offset.push_back(offset);
    sines.amplitude.push_back(amplitude);
  }
  sines.frequency = {1.0};
  return sines;
}

}  // namespace

TrajectorySpec urdfJointSines(const DynamicsModel& model) {
  TrajectorySpec sines;
  sines.kind = "sines";
  const auto* chain = dynamic_cast<const SerialChainDynamics*>(&model);
  for (int j = 0; j < model.dof(); ++j) {
    double offset = 0.0;
    if (chain) {
      const DhJoint& joint = chain->chain().joint(j);
      const double middle = 0.5 * (joint.lowerLimit + joint.upperLimit);
      // Revolute joints half a radian off the middle: the middle is often a singular pose (the Panda's q2 = 0 lines
      // up joints 1 and 3 and leaves M a nearly massless mode that per-joint torque gains drive unstable at 1 kHz).
      const double low = joint.lowerLimit + 0.25, high = std::max(low, joint.upperLimit - 0.25);
      offset = joint.type == JointType::revolute ? std::clamp(middle + 0.5, low, high) : middle;
    }
    sines.offset.push_back(offset);
  }
  sines.amplitude = {0.2};
  sines.frequency = {1.0};
  return sines;
}

namespace {

/// The URDF robots: shipped ones and kind "urdf".
bool isUrdfKind(const std::string& kind) {
  const std::vector<std::string> urdfKinds = shippedUrdfRobotNames();
  return kind == "urdf" || std::find(urdfKinds.begin(), urdfKinds.end(), kind) != urdfKinds.end();
}

template <typename T>
void resizeTo(std::vector<T>& list, int dof, const T& fill) {
  if (!list.empty()) list.resize(static_cast<std::size_t>(dof), fill);
}

}  // namespace

std::vector<JointType> jointTypes(const DynamicsModel& model) {
  std::vector<JointType> types(static_cast<std::size_t>(model.dof()), JointType::revolute);
  if (const auto* chain = dynamic_cast<const SerialChainDynamics*>(&model))
    for (int j = 0; j < model.dof(); ++j) types[static_cast<std::size_t>(j)] = chain->chain().joint(j).type;
  return types;
}

std::vector<std::string> jointNames(const DynamicsModel& model) {
  std::vector<std::string> names;
  if (const auto* chain = dynamic_cast<const SerialChainDynamics*>(&model))
    for (int j = 0; j < model.dof(); ++j) {
      std::string name = chain->chain().joint(j).name;
      replaceAll(name, "theta", "θ");
      names.push_back(name);
    }
  return names;
}

JointUnits jointUnits(JointType type) {
  if (type == JointType::prismatic) return {"m", "m/s", "N"};
  return {"rad", "rad/s", "N·m"};
}

std::string unitForJoint(const std::string& revoluteUnit, JointType type) {
  if (type == JointType::revolute) return revoluteUnit;
  std::string unit = revoluteUnit;
  replaceAll(unit, "N·m", "N");
  replaceAll(unit, "rad", "m");
  return unit;
}

std::map<std::string, std::vector<double>> robotGains(const std::string& controllerKind, const DynamicsModel& model,
                                                     ConstVectorRef q) {
  std::map<std::string, std::vector<double>> gains;
  if (dynamic_cast<const TwoLinkArm*>(&model)) return gains;  // the arm the defaults were chosen for
  const int n = model.dof();
  // The 2-link arm's inertia: the geometric mean of its M_11 and M_22 at q = 0.
  Matrix reference(2, 2), mass(n, n);
  TwoLinkArm().massMatrix(Vector::Zero(2), reference);
  const double referenceInertia = std::sqrt(reference(0, 0) * reference(1, 1));
  model.massMatrix(q, mass);
  const std::unique_ptr<Controller> controller = makeController(controllerKind, n);
  for (const ParameterSpec& spec : controller->parameters().specs()) {
    const double power = inertiaPower(controllerKind, spec);
    if (power == 0.0) continue;
    std::vector<double>& values = gains[spec.group];
    values.resize(static_cast<std::size_t>(n));
    const double ratio = mass(spec.joint, spec.joint) / referenceInertia;
    values[static_cast<std::size_t>(spec.joint)] =
        std::clamp(spec.defaultValue * std::pow(ratio, power), spec.minimum, spec.maximum);
  }
  return gains;
}

Scenario scenarioForRobot(const Scenario& base, const std::string& kind, std::vector<std::string>* dropped) {
  Scenario s = base;
  s.robot.kind = kind;
  if (kind != base.robot.kind) {
    s.robot.parameters.clear();
    s.robot.parameterForm = "lumped";
  }
  // The model itself, through a scenario that is sure to build (the base's trajectory may not fit it).
  Scenario probe = s;
  probe.trajectory = TrajectorySpec{};
  probe.trajectory.kind = "sines";
  probe.perturbations = PerturbationSpec{};
  probe.initialCondition = InitialConditionSpec{};
  probe.controllers = {ControllerSpec{}};
  const std::unique_ptr<DynamicsModel> model = buildSimulation(probe).nominal->clone();
  const int n = model->dof();

  const bool urdf = isUrdfKind(kind);
  const int joints = trajectoryJoints(s.trajectory);
  if (joints >= 0 && joints != n) {
    if (kind == "two_link") {
      s.trajectory = TrajectorySpec{};  // (4.103)-(4.104), the thesis's own
    } else {
      s.trajectory = urdf ? urdfJointSines(*model) : jointSines(*model);
    }
  }
  // q_d(0): where a run from rest starts, and where the inertias are taken.
  TrajectorySample start(n);
  probe.trajectory = s.trajectory;
  buildSimulation(probe).trajectory->evaluate(0.0, start);
  if (s.initialCondition.kind == "rest")
    s.initialCondition.position.assign(start.position.data(), start.position.data() + n);
  resizeTo(s.perturbations.uncertainty.linkMassPercent, n, 0.0);
  if (kind == "two_link" && s.robot.parameterForm == "lumped") s.perturbations.uncertainty.linkMassPercent.clear();
  resizeTo(s.perturbations.disturbance.expressions, n, std::string("0"));

  // URDF robots get every law's gains from one closed-loop bandwidth (10 rad/s, ζ = 1, as their presets), scaled
  // by each joint's inertia at q_d(0) (bandwidth_gains.hpp): with the 2-link-arm gains scaled by M_jj / M_ref the
  // adaptive law diverged on the UR5e and three laws on the Panda-like arm (test
  // RobotDefaults.EveryControllerRunsOnEveryRobot).
  std::vector<ControllerSpec> kept;
  for (ControllerSpec controller : s.controllers) {
    try {
      if (urdf) {
        controller.parameters.clear();
        controller.tuningBandwidth = kUrdfDefaultBandwidth;
        controller.tuningDampingRatio = 1.0;
      } else {
        controller.parameters = robotGains(controller.kind, *model, start.position);
        controller.tuningBandwidth = 0.0;
      }
      // A controller that cannot run on this robot (the adaptive PD-SMC's regressor is the 2-link arm's) is dropped.
      Scenario single = s;
      single.controllers = {controller};
      Simulator check(buildSimulation(single));
      kept.push_back(controller);
    } catch (const InputError& error) {
      if (dropped) dropped->push_back(error.what());
    }
  }
  s.controllers = kept.empty() ? std::vector<ControllerSpec>{ControllerSpec{}} : kept;
  return s;
}

}  // namespace armlab
