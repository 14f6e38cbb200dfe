// ArmLab beside its anchors in one process (issue 16, item 4): MuJoCo 2.2 (Debian's libmujoco-dev) on the PUMA 560
// and the 7-joint Panda-like arm, and a hand-written C++ loop on the 2-link arm (2.30), each doing the same physics
// as ArmLab's run: computed torque (2.35) with τ' of (2.39), 10 s at 1 kHz, RK4, the law evaluated at every stage;
// and the two chains again with semi-implicit Euler on both sides (MuJoCo's default integrator, the law once per step).
// Rounds are interleaved (every case once per round, in turn), so a slow phase of this shared machine hits all of
// them alike; the figures are medians of the rounds, wall and CPU time, and their ratios.
//   ./build/bench/mujoco/armlab_bench_mujoco [--rounds N]
//   ./build/bench/mujoco/armlab_bench_mujoco --check   (the agreement checks below only; a ctest)
//
// The MuJoCo side loads the same robot (URDF through mj_loadXML), checks at start-up that its mass matrix
// (mj_fullM of qM) and bias (qfrc_bias) equal ArmLab's M and N q̇ + G on a few states, and runs with contacts and
// every other constraint off, RK4 (opt.integrator = mjINT_RK4), timestep 1e-3. Its controller is MuJoCo's control
// callback, which MuJoCo calls at every RK4 stage, reading MuJoCo's own M and bias. Friction: the viscous part is
// MuJoCo's joint damping; the Coulomb part p sgn(q̇) (thesis C2), which MuJoCo has no term for (its frictionloss is
// a constraint), is applied with the torque, so both plants integrate M q̈ + N q̇ + G + v q̇ + p sgn(q̇) = τ; the
// armature is MuJoCo's dof_armature (ArmLab's M includes it, so does MuJoCo's qM). With Euler, MuJoCo integrates its
// joint damping implicitly ((M + h D) q̈ = …), where ArmLab's semi-implicit Euler takes q̈ explicitly: there the damping
// is off and the viscous torque too is applied with the control, so both integrate the same explicit q̈.
#include <mujoco/mujoco.h>

#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <urdf_parser/urdf_parser.h>

#include "armlab/metrics/metrics.hpp"
#include "armlab/model/robot_library.hpp"
#include "armlab/model/two_link_arm.hpp"
#include "armlab/scenario/presets.hpp"
#include "armlab/scenario/robot_defaults.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/util/process_memory.hpp"

namespace {

using armlab::Vector;

constexpr double kDuration = 10.0, kStep = 1e-3;
constexpr double kKp = 25.0, kKd = 10.0;  // the chain_puma560_ctc preset's CTC gains (kp 25, kd 10)

// ------------------------------------------------------------------------------------------- the scenarios
/// The chain_puma560_ctc preset's robot and CTC law on the exact model (no +10 % mass), 10 s.
armlab::Scenario pumaScenario() {
  armlab::Scenario s = armlab::loadPreset("chain_puma560_ctc");
  s.controllers.resize(1);  // CTC, kp 25, kd 10
  s.perturbations.uncertainty = {};
  s.simulation.duration = kDuration;
  s.simulation.step = kStep;
  return s;
}

/// The same law, gains and run on the Panda-like arm, along its default joint sines (urdfJointSines), from rest at
/// q_d(0).
armlab::Scenario pandaScenario() {
  armlab::Scenario s = armlab::scenarioForRobot(pumaScenario(), "panda_like");
  s.controllers.resize(1);
  s.controllers[0].tuningBandwidth = 0.0;  // the PUMA run's kp 25, kd 10, not bandwidth gains
  s.controllers[0].parameters = {{"kp", {kKp}}, {"kd", {kKd}}};
  return s;
}

/// The same run integrated by semi-implicit Euler (the law evaluated once per step).
armlab::Scenario withEuler(armlab::Scenario s) {
  s.simulation.scheme = armlab::IntegratorScheme::SemiImplicitEuler;
  return s;
}

/// The workbench's default: the 2-link arm (2.30) with gravity, CTC, trajectory (4.103), from rest at zero.
armlab::Scenario twoLinkScenario(bool sampled, int recordEvery) {
  armlab::Scenario s = armlab::loadPreset("default");
  s.simulation.duration = kDuration;
  s.simulation.step = kStep;
  s.simulation.recordEvery = recordEvery;
  if (sampled) {
    s.simulation.controllerMode = armlab::ControllerMode::Sampled;
    s.simulation.controlPeriod = kStep;
  }
  return s;
}

/// q_j = o_j + a_j sin(ω_j t + φ_j) with its derivatives: the "sines" trajectory, written out as a MuJoCo user would.
struct JointSines {
  std::vector<double> offset, amplitude, frequency, phase;
  JointSines(const armlab::TrajectorySpec& spec, int n) {
    const auto entry = [](const std::vector<double>& v, int j, double fallback) {
      return v.empty() ? fallback : v.size() == 1 ? v[0] : v[j];
    };
    for (int j = 0; j < n; ++j) {
      offset.push_back(entry(spec.offset, j, 0.0));
      amplitude.push_back(entry(spec.amplitude, j, 0.2));
      frequency.push_back(entry(spec.frequency, j, 1.0));
      phase.push_back(entry(spec.phase, j, 0.0));
    }
  }
};

double iaeSum(const armlab::Recording& recording) {
  double sum = 0.0;
  for (const auto& joint : armlab::computeMetrics(recording, {}).joints) sum += joint.iae;
  return sum;
}

armlab::Recording runArmLab(const armlab::Scenario& scenario) {
  armlab::Simulator simulator(armlab::buildSimulation(scenario));
  if (simulator.run() != armlab::SimulationStatus::Finished) throw std::runtime_error(simulator.message());
  return std::move(simulator.recording());
}

// ------------------------------------------------------------------------------------------------- MuJoCo
/// One robot in MuJoCo with the CTC law of the ArmLab run as its control callback.
struct MujocoArm {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  int n = 0;
  JointSines sines;
  std::vector<double> viscous, coulomb;
  std::vector<double> mass, servo;
  bool viscousWithTheControl = false;  // Euler: the viscous torque applied explicitly (no implicit damping)
  double iae = 0.0;  // Σ_j ∫|e_j| dt, trapezoidal over the 1 ms samples, as armlab::computeMetrics

  MujocoArm(const std::string& urdf, const armlab::SerialChainDynamics& armlab, const JointSines& trajectory,
            mjtIntegrator integrator = mjINT_RK4)
      : n(armlab.dof()), sines(trajectory), mass(n * n), servo(n), viscousWithTheControl(integrator == mjINT_EULER) {
    // The compiler options of MuJoCo's URDF reader, stated rather than left to defaults: visuals dropped (they
    // carry no inertia), fixed links fused into their parent (their inertia added), inertias from <inertial>.
    // MuJoCo's compiler rejects principal moments that break the triangle inequality A + B ≥ C, which Corke's
    // PUMA tensors do (link 1: diag(0, 0.35, 0); link 3: 0.066 + 0.0125 < 0.086); balanceinertia lets it compile
    // them (it replaces such moments by their mean), and it refuses a moving body lighter than mjMINVAL (the
    // PUMA's link 1 has no mass, only 0.35 kg·m² about its axis), which boundmass lifts to 1e-9 kg; restoreInertias
    // then puts the file's masses and moments back.
    std::string xml = urdf;
    const std::size_t robotTag = xml.find('>', xml.find("<robot"));
    xml.insert(robotTag + 1,
               "\n<mujoco><compiler discardvisual=\"true\" fusestatic=\"true\" balanceinertia=\"true\" "
               "boundmass=\"1e-9\" inertiafromgeom=\"false\"/></mujoco>");
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("armlab_bench_mujoco_" + std::to_string(getpid()) + ".urdf");
    { std::ofstream(path) << xml; }
    char error[1000] = "";
    model = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
    std::filesystem::remove(path);
    if (!model) throw std::runtime_error(std::string("MuJoCo could not load the URDF: ") + error);
    if (model->nq != n || model->nv != n) throw std::runtime_error("MuJoCo's model has another joint count");
    for (int j = 0; j < n; ++j)
      if (model->jnt_type[j] != mjJNT_HINGE) throw std::runtime_error("MuJoCo's model has a non-hinge joint");
    // The plant of (2.20) has no joint limits and no contacts: every constraint off.
    model->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT;
    model->opt.integrator = integrator;
    model->opt.timestep = kStep;
    model->opt.gravity[0] = armlab.activeGravity()[0];  // ArmLab's gravity in the base frame = MuJoCo's world
    model->opt.gravity[1] = armlab.activeGravity()[1];
    model->opt.gravity[2] = armlab.activeGravity()[2];
    const auto& p = armlab.parameters();
    for (int j = 0; j < n; ++j) {
      model->dof_armature[j] = p.armature.size() ? p.armature[j] : 0.0;
      model->dof_damping[j] = p.viscous.size() ? p.viscous[j] : 0.0;
      model->dof_frictionloss[j] = 0.0;
      viscous.push_back(model->dof_damping[j]);
      if (viscousWithTheControl) model->dof_damping[j] = 0.0;
      coulomb.push_back(p.coulomb.size() ? p.coulomb[j] : 0.0);
    }
    restoreInertias(urdf);
    data = mj_makeData(model);
  }
  ~MujocoArm() {
    if (data) mj_deleteData(data);
    if (model) mj_deleteModel(model);
  }
  MujocoArm(const MujocoArm&) = delete;
  MujocoArm& operator=(const MujocoArm&) = delete;

  /// Each body's mass and principal moments as the URDF gives them, the moments in the principal axes MuJoCo
  /// found (body_iquat): diag(Rᵀ I R), I the file's tensor about the centre of mass in the link frame. MuJoCo checks
  /// the triangle inequality and the least mass only when compiling; the dynamics take any symmetric tensor and a
  /// massless body with inertia. A body that fused a massive fixed child (its mass differs from the file's link by
  /// more than boundmass) keeps MuJoCo's combined inertia.
  int restoredBodies = 0;
  void restoreInertias(const std::string& urdf) {
    const urdf::ModelInterfaceSharedPtr file = urdf::parseURDF(urdf);
    if (!file) throw std::runtime_error("urdfdom could not parse the URDF");
    for (int b = 1; b < model->nbody; ++b) {
      const urdf::LinkConstSharedPtr link = file->getLink(mj_id2name(model, mjOBJ_BODY, b));
      if (!link || !link->inertial) continue;
      const urdf::Inertial& in = *link->inertial;
      if (std::abs(model->body_mass[b] - in.mass) > 1e-9 + 1e-12 * in.mass) continue;
      Eigen::Matrix3d tensor;
      tensor << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      double x, y, z, w;
      in.origin.rotation.getQuaternion(x, y, z, w);
      const Eigen::Matrix3d origin = Eigen::Quaterniond(w, x, y, z).toRotationMatrix();
      const mjtNum* q = model->body_iquat + 4 * b;  // MuJoCo's quaternions are (w, x, y, z)
      const Eigen::Matrix3d axes = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
      const Eigen::Matrix3d principal = axes.transpose() * origin * tensor * origin.transpose() * axes;
      const double offDiagonal = (principal - Eigen::Matrix3d(principal.diagonal().asDiagonal())).cwiseAbs().maxCoeff();
      if (offDiagonal > 1e-9 * std::max(1e-12, principal.trace()))
        throw std::runtime_error(std::string("MuJoCo's principal axes of ") + link->name + " are not the file's");
      bool changed = model->body_mass[b] != in.mass;
      model->body_mass[b] = in.mass;
      for (int k = 0; k < 3; ++k) {
        changed = changed || std::abs(model->body_inertia[3 * b + k] - principal(k, k)) > 1e-12;
        model->body_inertia[3 * b + k] = principal(k, k);
      }
      restoredBodies += changed;
    }
  }

  // The callback MuJoCo calls at each RK4 stage, or once per Euler step (after qM and qfrc_bias, before the
  // accelerations): CTC (2.35),
  // τ = M (q̈_d + kp e + kd ė) + N q̇ + G + F, from MuJoCo's own M and bias; the plant's Coulomb term subtracted.
  static MujocoArm* active;
  static void control(const mjModel* m, mjData* d) {
    MujocoArm& arm = *active;
    const double t = d->time;
    for (int j = 0; j < arm.n; ++j) {
      const double w = arm.sines.frequency[j], a = arm.sines.amplitude[j];
      const double s = std::sin(w * t + arm.sines.phase[j]), c = std::cos(w * t + arm.sines.phase[j]);
      const double e = arm.sines.offset[j] + a * s - d->qpos[j], de = a * w * c - d->qvel[j];
      arm.servo[j] = -a * w * w * s + kKp * e + kKd * de;
    }
    mj_fullM(m, arm.mass.data(), d->qM);
    for (int i = 0; i < arm.n; ++i) {
      double torque = d->qfrc_bias[i] + arm.viscous[i] * d->qvel[i] + arm.coulomb[i] * armlab::signum(d->qvel[i]);
      for (int k = 0; k < arm.n; ++k) torque += arm.mass[i * arm.n + k] * arm.servo[k];
      d->qfrc_applied[i] = torque - arm.coulomb[i] * armlab::signum(d->qvel[i]) -
                           (arm.viscousWithTheControl ? arm.viscous[i] * d->qvel[i] : 0.0);
    }
  }

  double errorSum() const {
    double sum = 0.0;
    for (int j = 0; j < n; ++j)
      sum += std::abs(sines.offset[j] + sines.amplitude[j] * std::sin(sines.frequency[j] * data->time + sines.phase[j]) -
                      data->qpos[j]);
    return sum;
  }

  /// 10 s from (q0, 0) at t = 0.
  void run(const Vector& q0) {
    mj_resetData(model, data);
    for (int j = 0; j < n; ++j) data->qpos[j] = q0[j];
    active = this;
    mjcb_control = &MujocoArm::control;
    const long steps = std::lround(kDuration / kStep);
    iae = 0.0;
    double previous = errorSum();
    for (long k = 0; k < steps; ++k) {
      mj_step(model, data);
      const double now = errorSum();
      iae += 0.5 * kStep * (now + previous);
      previous = now;
    }
    mjcb_control = nullptr;
  }

  /// max |M_mujoco − M_armlab| / max |M_armlab| and the same for the bias N q̇ + G, over `states` states.
  std::array<double, 2> compare(const armlab::SerialChainDynamics& armlab, int states) {
    armlab::DynamicsData terms(n);
    Vector zero = Vector::Zero(n), bias(n), q(n), qd(n);
    double massDiff = 0.0, massScale = 0.0, biasDiff = 0.0, biasScale = 0.0;
    for (int s = 0; s < states; ++s) {
      for (int j = 0; j < n; ++j) {
        q[j] = 0.9 * std::sin(1.3 * s + 0.7 * j + 0.2);  // spread over ±0.9 rad, different per joint and state
        qd[j] = 1.5 * std::cos(2.1 * s + 1.1 * j);
      }
      armlab.computeTerms(q, qd, terms);
      bias = terms.coriolis * qd + terms.gravity;  // qfrc_bias holds no friction
      mj_resetData(model, data);
      for (int j = 0; j < n; ++j) data->qpos[j] = q[j], data->qvel[j] = qd[j];
      mj_forward(model, data);
      mj_fullM(model, mass.data(), data->qM);
      for (int i = 0; i < n; ++i) {
        for (int k = 0; k < n; ++k) {
          massDiff = std::max(massDiff, std::abs(mass[i * n + k] - terms.mass(i, k)));
          massScale = std::max(massScale, std::abs(terms.mass(i, k)));
        }
        biasDiff = std::max(biasDiff, std::abs(data->qfrc_bias[i] - bias[i]));
        biasScale = std::max(biasScale, std::abs(bias[i]));
      }
    }
    return {massDiff / massScale, biasDiff / biasScale};
  }
};
MujocoArm* MujocoArm::active = nullptr;

// ------------------------------------------------------------------------------- the hand-written 2-link loop
/// The same physics as ArmLab's default run, written out: (2.30) in closed form with the lumped parameters of
/// Table 2.2, CTC (2.35)/(2.39) at every RK4 stage, trajectory (4.103)–(4.104), libm sin/cos. It records the same
/// 17 columns as armlab::Recording (t; q, q̇, q_d, q̇_d, e, ė, τ, τ_d per joint; τ the first stage's), or, with
/// `record` false, only accumulates Σ IAE.
struct HandWrittenTwoLink {
  armlab::TwoLinkLumpedParameters p;
  std::vector<std::vector<double>> columns;
  double iae = 0.0;

  struct Desired {
    double q[2], qd[2], qdd[2];
  };
  static Desired desired(double t) {
    // (4.103)-(4.104): q1 = 0.3 + 0.1 sin t + 0.3 sin 1.7t + 0.2 sin 2.9t, q2 = 0.4 + 0.1 cos t + 0.3 cos 2.9t + 0.2 cos 3.7t
    const double s1 = std::sin(t), c1 = std::cos(t), s17 = std::sin(1.7 * t), c17 = std::cos(1.7 * t);
    const double s29 = std::sin(2.9 * t), c29 = std::cos(2.9 * t), s37 = std::sin(3.7 * t), c37 = std::cos(3.7 * t);
    Desired d;
    d.q[0] = 0.3 + 0.1 * s1 + 0.3 * s17 + 0.2 * s29;
    d.qd[0] = 0.1 * c1 + 0.3 * 1.7 * c17 + 0.2 * 2.9 * c29;
    d.qdd[0] = -0.1 * s1 - 0.3 * 1.7 * 1.7 * s17 - 0.2 * 2.9 * 2.9 * s29;
    d.q[1] = 0.4 + 0.1 * c1 + 0.3 * c29 + 0.2 * c37;
    d.qd[1] = -0.1 * s1 - 0.3 * 2.9 * s29 - 0.2 * 3.7 * s37;
    d.qdd[1] = -0.1 * c1 - 0.3 * 2.9 * 2.9 * c29 - 0.2 * 3.7 * 3.7 * c37;
    return d;
  }

  // ẋ of x = [q1, q2, q̇1, q̇2] under the CTC torque at desired state `r`; the torque into `tau`.
  void derivative(const double x[4], const Desired& r, double dx[4], double tau[2]) const {
    const double c1 = std::cos(x[0]), s1 = std::sin(x[0]), c2 = std::cos(x[1]), s2 = std::sin(x[1]);
    const double c12 = c1 * c2 - s1 * s2;
    const double m00 = p.alpha + 2.0 * p.epsilon * c2, m01 = p.beta + p.epsilon * c2, m11 = p.beta;
    const double b = p.epsilon * s2;
    const double bias0 = -b * x[3] * x[2] - b * (x[2] + x[3]) * x[3] + p.g * (p.e1 * c12 + p.e2 * c1) +
                         p.viscous[0] * x[2] + p.coulomb[0] * armlab::signum(x[2]);
    const double bias1 = b * x[2] * x[2] + p.g * p.e1 * c12 + p.viscous[1] * x[3] + p.coulomb[1] * armlab::signum(x[3]);
    const double v0 = r.qdd[0] + kKp * (r.q[0] - x[0]) + kKd * (r.qd[0] - x[2]);
    const double v1 = r.qdd[1] + kKp * (r.q[1] - x[1]) + kKd * (r.qd[1] - x[3]);
    tau[0] = m00 * v0 + m01 * v1 + bias0;
    tau[1] = m01 * v0 + m11 * v1 + bias1;
    // The exact model: q̈ = M⁻¹ (τ − bias) by Cramer's rule.
    const double r0 = tau[0] - bias0, r1 = tau[1] - bias1, inverseDet = 1.0 / (m00 * m11 - m01 * m01);
    dx[0] = x[2];
    dx[1] = x[3];
    dx[2] = (m11 * r0 - m01 * r1) * inverseDet;
    dx[3] = (m00 * r1 - m01 * r0) * inverseDet;
  }

  void recordRow(double t, const double x[4], const Desired& r, const double tau[2]) {
    double row[17] = {t};
    for (int j = 0; j < 2; ++j) {
      double* c = row + 1 + 8 * j;
      c[0] = x[j], c[1] = x[2 + j], c[2] = r.q[j], c[3] = r.qd[j], c[4] = r.q[j] - x[j], c[5] = r.qd[j] - x[2 + j];
      c[6] = tau[j], c[7] = 0.0;
    }
    for (int i = 0; i < 17; ++i) columns[i].push_back(row[i]);
  }

  void run(bool record) {
    const long steps = std::lround(kDuration / kStep);
    if (record) {
      columns.assign(17, {});
      for (auto& c : columns) c.reserve(steps + 1);
    }
    double x[4] = {0.0, 0.0, 0.0, 0.0}, stage[4], k1[4], k2[4], k3[4], k4[4], tau[2], unused[2];
    Desired start = desired(0.0);
    iae = 0.0;
    double previous = std::abs(start.q[0] - x[0]) + std::abs(start.q[1] - x[1]);
    for (long k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) * kStep, h = kStep;
      const Desired middle = desired(t + 0.5 * h), end = desired(t + h);
      derivative(x, start, k1, tau);
      if (record) recordRow(t, x, start, tau);
      for (int i = 0; i < 4; ++i) stage[i] = x[i] + 0.5 * h * k1[i];
      derivative(stage, middle, k2, unused);
      for (int i = 0; i < 4; ++i) stage[i] = x[i] + 0.5 * h * k2[i];
      derivative(stage, middle, k3, unused);
      for (int i = 0; i < 4; ++i) stage[i] = x[i] + h * k3[i];
      derivative(stage, end, k4, unused);
      for (int i = 0; i < 4; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      start = end;
      const double now = std::abs(start.q[0] - x[0]) + std::abs(start.q[1] - x[1]);
      iae += 0.5 * h * (now + previous);
      previous = now;
    }
    if (record) {
      // The last row, as ArmLab records it: the state at t = 10 s with the law evaluated there.
      derivative(x, start, k1, tau);
      recordRow(static_cast<double>(steps) * kStep, x, start, tau);
    }
  }
};

// ----------------------------------------------------------------------------------------------- timing
double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string loadAverage() {
  std::ifstream file("/proc/loadavg");
  std::string one, five, fifteen;
  file >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

struct Case {
  std::string name;
  std::function<void()> run;
  int batch = 1;  // runs per timed sample, so that a sample lasts tens of ms
  std::vector<double> wall, cpu;  // seconds per run, one per round
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

void timeOnce(Case& c) {
  const double cpu0 = cpuSeconds();
  const auto wall0 = std::chrono::steady_clock::now();
  for (int b = 0; b < c.batch; ++b) c.run();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  c.wall.push_back(wall / c.batch);
  c.cpu.push_back((cpuSeconds() - cpu0) / c.batch);
}

const char* verdict(bool met) { return met ? "met" : "not met"; }

}  // namespace

int main(int argc, char** argv) {
  int rounds = 5;
  bool checkOnly = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << "Usage: armlab_bench_mujoco [--rounds N | --check]\n"
                   "ArmLab beside MuJoCo (PUMA 560 and Panda-like arm) and a hand-written loop (2-link arm): CTC,\n"
                   "10 s at 1 kHz, RK4 (and the chains with semi-implicit Euler on both sides), in N interleaved\n"
                   "rounds (default 5, at least 3); prints medians of wall and\n"
                   "CPU time, their ratios and the issue-16 targets. First it checks that MuJoCo's M and bias equal\n"
                   "ArmLab's (1e-9 relative) and that each pair of runs gives the same sum of IAE (1e-9 relative);\n"
                   "--check stops there. Exit codes: 0 ok, 2 bad input, 1 a check or a run failed.\n";
      return 0;
    }
    if (arg == "--check") {
      checkOnly = true;
      continue;
    }
    if (arg == "--rounds" && i + 1 < argc) {
      char* end = nullptr;
      const long value = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || value < 3 || value > 1000) {
        std::cerr << "armlab_bench_mujoco: --rounds must be a whole number from 3 to 1000\n";
        return 2;
      }
      rounds = static_cast<int>(value);
      continue;
    }
    std::cerr << "armlab_bench_mujoco: unknown option '" << arg << "' (--help lists the options)\n";
    return 2;
  }
  try {
    armlab::keepFreedMemoryForReuse();  // the CLI's heap policy (armlab/util/process_memory.hpp)
    std::printf("MuJoCo %d (mj_version), load average at start %s\n", mj_version(), loadAverage().c_str());

    // ---- the robots, and their M and bias in MuJoCo against ArmLab's
    const armlab::Scenario puma = pumaScenario(), panda = pandaScenario();
    const armlab::Scenario twoLink = twoLinkScenario(false, 1), twoLinkSampled = twoLinkScenario(true, 1);
    const auto pumaSetup = armlab::buildSimulation(puma), pandaSetup = armlab::buildSimulation(panda);
    const auto& pumaModel = dynamic_cast<const armlab::SerialChainDynamics&>(*pumaSetup.nominal);
    const auto& pandaModel = dynamic_cast<const armlab::SerialChainDynamics&>(*pandaSetup.nominal);
    // URDF cannot hold the PUMA's armature: the file leaves it out and MujocoArm sets dof_armature. The
    // comparison below is against the PUMA as ArmLab runs it (pumaModel), not the one written for MuJoCo.
    MujocoArm pumaMujoco(armlab::dhChainToUrdf(pumaModel, "puma560", true), pumaModel,
                         JointSines(puma.trajectory, pumaModel.dof()));
    MujocoArm pandaMujoco(armlab::shippedUrdfRobot("panda_like"), pandaModel,
                          JointSines(panda.trajectory, pandaModel.dof()));
    const armlab::Scenario pumaEuler = withEuler(puma), pandaEuler = withEuler(panda);
    MujocoArm pumaMujocoEuler(armlab::dhChainToUrdf(pumaModel, "puma560", true), pumaModel,
                              JointSines(puma.trajectory, pumaModel.dof()), mjINT_EULER);
    MujocoArm pandaMujocoEuler(armlab::shippedUrdfRobot("panda_like"), pandaModel,
                               JointSines(panda.trajectory, pandaModel.dof()), mjINT_EULER);
    for (auto [name, arm, model] : {std::tuple{"PUMA 560", &pumaMujoco, &pumaModel},
                                    std::tuple{"Panda-like", &pandaMujoco, &pandaModel}}) {
      const auto [massDiff, biasDiff] = arm->compare(*model, 8);
      std::printf("%-10s MuJoCo vs ArmLab on 8 states: max |ΔM| / max |M| = %.2e, max |Δbias| / max |bias| = %.2e "
                  "(%d bodies' moments restored after balanceinertia)\n",
                  name, massDiff, biasDiff, arm->restoredBodies);
      if (!(massDiff < 1e-9 && biasDiff < 1e-9))
        throw std::runtime_error(std::string(name) + ": MuJoCo's model is not ArmLab's (difference above 1e-9)");
    }

    // ---- the same results: Σ IAE of each pair of runs
    HandWrittenTwoLink loop;
    const double pumaIae = iaeSum(runArmLab(puma)), pandaIae = iaeSum(runArmLab(panda));
    const double twoLinkIae = iaeSum(runArmLab(twoLink));
    const double pumaEulerIae = iaeSum(runArmLab(pumaEuler)), pandaEulerIae = iaeSum(runArmLab(pandaEuler));
    pumaMujoco.run(pumaSetup.initialPosition);
    pandaMujoco.run(pandaSetup.initialPosition);
    pumaMujocoEuler.run(pumaSetup.initialPosition);
    pandaMujocoEuler.run(pandaSetup.initialPosition);
    loop.run(true);
    armlab::Recording loopRecording;
    loopRecording.configure(2, {});
    {
      std::vector<double> row(17);
      for (std::size_t r = 0; r < loop.columns[0].size(); ++r) {
        for (int i = 0; i < 17; ++i) row[i] = loop.columns[i][r];
        loopRecording.append(row.data());
      }
    }
    std::printf("Σ IAE (rad·s)  PUMA: ArmLab %.9g MuJoCo %.9g | Panda-like: ArmLab %.9g MuJoCo %.9g | 2-link: ArmLab "
                "%.9g hand-written %.9g\n",
                pumaIae, pumaMujoco.iae, pandaIae, pandaMujoco.iae, twoLinkIae, iaeSum(loopRecording));
    std::printf("Σ IAE (rad·s), semi-implicit Euler  PUMA: ArmLab %.9g MuJoCo %.9g | Panda-like: ArmLab %.9g MuJoCo "
                "%.9g\n",
                pumaEulerIae, pumaMujocoEuler.iae, pandaEulerIae, pandaMujocoEuler.iae);
    // The same physics gives the same IAE up to rounding (the runs sum the same terms in other orders).
    for (auto [name, ours, theirs] : {std::tuple{"PUMA 560", pumaIae, pumaMujoco.iae},
                                      std::tuple{"Panda-like", pandaIae, pandaMujoco.iae},
                                      std::tuple{"PUMA 560 (Euler)", pumaEulerIae, pumaMujocoEuler.iae},
                                      std::tuple{"Panda-like (Euler)", pandaEulerIae, pandaMujocoEuler.iae},
                                      std::tuple{"2-link (recorded)", twoLinkIae, iaeSum(loopRecording)},
                                      std::tuple{"2-link (online)", twoLinkIae, loop.iae}}) {
      std::printf("  %-18s relative difference of Σ IAE %.1e\n", name, std::abs(ours - theirs) / std::abs(ours));
      if (!(std::abs(ours - theirs) <= 1e-9 * std::abs(ours)))
        throw std::runtime_error(std::string(name) + ": the runs' sums of IAE differ by more than 1e-9 relative");
    }
    if (checkOnly) {
      std::printf("checks passed\n");
      return 0;
    }

    // ---- interleaved rounds
    const auto sparse = [](armlab::Scenario s) {
      s.simulation.recordEvery = 1000;
      return s;
    };
    const armlab::Scenario twoLinkSparse = sparse(twoLink), pumaSparse = sparse(puma), pandaSparse = sparse(panda);
    std::vector<Case> cases;
    cases.push_back({"PUMA 560: ArmLab (full recording, as the CLI)", [&] { runArmLab(puma); }});
    cases.push_back({"PUMA 560: ArmLab (1 row in 1000)", [&] { runArmLab(pumaSparse); }});
    cases.push_back({"PUMA 560: MuJoCo", [&] { pumaMujoco.run(pumaSetup.initialPosition); }});
    cases.push_back({"Panda-like: ArmLab (full recording)", [&] { runArmLab(panda); }});
    cases.push_back({"Panda-like: ArmLab (1 row in 1000)", [&] { runArmLab(pandaSparse); }});
    cases.push_back({"Panda-like: MuJoCo", [&] { pandaMujoco.run(pandaSetup.initialPosition); }});
    cases.push_back({"2-link: ArmLab (full recording)", [&] { runArmLab(twoLink); }, 10});
    cases.push_back({"2-link: hand-written (17 columns recorded)", [&] { loop.run(true); }, 10});
    cases.push_back({"2-link: ArmLab (1 row in 1000)", [&] { runArmLab(twoLinkSparse); }, 10});
    cases.push_back({"2-link: hand-written (Σ IAE only)", [&] { loop.run(false); }, 10});
    cases.push_back({"2-link: ArmLab sampled at 1 kHz (full recording)", [&] { runArmLab(twoLinkSampled); }, 10});
    cases.push_back({"PUMA 560, Euler: ArmLab (full recording)", [&] { runArmLab(pumaEuler); }});
    cases.push_back({"PUMA 560, Euler: MuJoCo", [&] { pumaMujocoEuler.run(pumaSetup.initialPosition); }});
    cases.push_back({"Panda-like, Euler: ArmLab (full recording)", [&] { runArmLab(pandaEuler); }});
    cases.push_back({"Panda-like, Euler: MuJoCo", [&] { pandaMujocoEuler.run(pandaSetup.initialPosition); }});
    for (Case& c : cases) c.run();  // warm: the first run in a process pays its page faults
    for (int r = 0; r < rounds; ++r)
      for (Case& c : cases) timeOnce(c);

    std::printf("\n%d interleaved rounds, medians per 10 s run; load average at end %s\n", rounds, loadAverage().c_str());
    std::printf("%-52s %10s %10s %12s\n", "case", "wall ms", "CPU ms", "wall RTF");
    for (const Case& c : cases)
      std::printf("%-52s %10.3f %10.3f %11.0fx\n", c.name.c_str(), 1e3 * median(c.wall), 1e3 * median(c.cpu),
                  kDuration / median(c.wall));
    const auto ratio = [&](int a, int b, bool wall) {
      return wall ? median(cases[a].wall) / median(cases[b].wall) : median(cases[a].cpu) / median(cases[b].cpu);
    };
    // The rule, fixed before the figures: a ratio target is met when the ratio of the wall medians and that of the
    // CPU medians both meet it (on this shared machine wall time also counts waiting for a core); the real-time
    // factor is the wall figure.
    std::printf("\nratios (wall, CPU); a target is met when both meet it\n");
    const auto both = [&](int a, int b, double limit) {
      return ratio(a, b, true) <= limit && ratio(a, b, false) <= limit;
    };
    std::printf("PUMA ArmLab/MuJoCo          %.2f, %.2f (1 row in 1000: %.2f, %.2f)  target <= 0.67: %s\n",
                ratio(0, 2, true), ratio(0, 2, false), ratio(1, 2, true), ratio(1, 2, false), verdict(both(0, 2, 0.67)));
    std::printf("Panda ArmLab/MuJoCo         %.2f, %.2f (1 row in 1000: %.2f, %.2f)  target <= 0.67: %s\n",
                ratio(3, 5, true), ratio(3, 5, false), ratio(4, 5, true), ratio(4, 5, false), verdict(both(3, 5, 0.67)));
    std::printf("2-link ArmLab/hand-written  recorded %.2f, %.2f; unrecorded %.2f, %.2f  target <= 1.2: %s\n",
                ratio(6, 7, true), ratio(6, 7, false), ratio(8, 9, true), ratio(8, 9, false),
                verdict(both(6, 7, 1.2) && both(8, 9, 1.2)));
    const double realTime = kDuration / median(cases[6].wall);
    std::printf("2-link ArmLab wall RTF      %.0fx  target >= 6000x: %s\n", realTime, verdict(realTime >= 6000.0));
    // Sampled cheaper by 1.5x: sampled / every-stage <= 1 / 1.5.
    std::printf("2-link every-stage/sampled  %.2f, %.2f  target >= 1.5: %s\n", 1.0 / ratio(10, 6, true),
                1.0 / ratio(10, 6, false), verdict(both(10, 6, 1.0 / 1.5)));
    std::printf("semi-implicit Euler, ArmLab/MuJoCo: PUMA %.2f, %.2f; Panda-like %.2f, %.2f\n", ratio(11, 12, true),
                ratio(11, 12, false), ratio(13, 14, true), ratio(13, 14, false));
    // Issue 13's figure: the 7-joint arm's 10 s, 1 kHz CTC run under 20 ms (wall), with RK4 and with Euler.
    std::printf("Panda-like 10 s CTC run, wall ms: RK4 %.1f, semi-implicit Euler %.1f  target < 20 ms: RK4 %s, Euler "
                "%s\n",
                1e3 * median(cases[3].wall), 1e3 * median(cases[13].wall), verdict(median(cases[3].wall) < 0.020),
                verdict(median(cases[13].wall) < 0.020));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "armlab_bench_mujoco: " << e.what() << "\n";
    return 1;
  }
}
