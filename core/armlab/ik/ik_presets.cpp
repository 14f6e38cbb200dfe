#include "armlab/ik/ik_presets.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <tuple>
#include <numbers>
#include <sstream>

#include "armlab/ik/adaptive_damping.hpp"
#include "armlab/ik/ann_ik.hpp"
#include "armlab/kinematics/models.hpp"
#include "armlab/util/error.hpp"

namespace armlab {

namespace {

constexpr double kPi = std::numbers::pi;

std::string axisLabel(TaskAxis axis) { return toString(axis); }

ClosedLoopOptions twoLinkOptions(ClosedLoopMethod method) {
  ClosedLoopOptions options;
  options.method = method;
  options.duration = 10.0;
  options.step = 1e-3;  // the first-order loops are not stiff: RK4 at 1 ms
  options.recordInterval = 1e-3;
  return options;
}

ClosedLoopOptions scaraOptions(ClosedLoopMethod method) {
  ClosedLoopOptions options;
  options.method = method;
  options.duration = 10.0;  // C6: 10 s covers the singular instants t = 0, 2π (E12)
  options.step = 5e-6;      // C6: H/φ = 5·10⁴, RK4 stable only below ≈ 1e-5 s
  options.recordInterval = 1e-3;
  return options;
}

IkPresetResult twoLinkFuzzyVsDls() { return runTwoLinkFuzzyVsDls(1.0); }

}  // namespace

IkPresetResult runTwoLinkFuzzyVsDls(double dlsGain) {
  IkPresetResult result;
  result.model = "planar_2link";
  const KinematicChain chain = makePlanarTwoLink();
  Vector target(2);
  target << -0.5, 0.8;
  const auto reference = makeCartesianSetpoint({TaskAxis::x, TaskAxis::y}, target);
  Vector q0(2);
  q0 << 0.5, 0.5;  // thesis C5: start pose not given
  for (ClosedLoopMethod method : {ClosedLoopMethod::fuzzy_pd, ClosedLoopMethod::dls}) {
    ClosedLoopOptions options = twoLinkOptions(method);
    if (method == ClosedLoopMethod::dls) options.clikGain = dlsGain;
    const ClosedLoopRun run = runClosedLoopIk(chain, *reference, q0, options);
    appendRunFigures(toString(method), run, chain, result.figures);
    result.runs.push_back({toString(method), run});
  }
  std::ostringstream gain;
  gain << dlsGain;
  result.description = "§3.2.1: 2-link arm to (-0.5, 0.8), PD-fuzzy IK vs DLS (K = " + gain.str() + " /s), 10 s";
  result.notes = {
      "fuzzy_pd: C4 (5 triangular MFs, Table 3.1, min inference, centre average, ke=0.3 kd=0.2 kF=30), C5 (q̇ = "
      "DLS(λ=0.1)·U, algebraic loop in ė solved by Newton each evaluation, q0 = (0.5, 0.5)).",
      "dls: q̇ = (JᵀJ + λ²I)⁻¹Jᵀ K e with λ = 0.1 and K = 1 /s; the thesis gives no DLS gain, and DLS's convergence "
      "time scales as 1/K (K = 2: 3.85 s; K = 9/7, the fuzzy loop's small-signal gain: 5.99 s), so 'fuzzy is "
      "faster' holds only relative to this K.",
      "time_to_converge_s: first time after which ‖e‖ < 1e-3 m to the end of the 10 s run."};
  return result;
}

namespace {

IkPresetResult scaraRun(const std::function<std::unique_ptr<CartesianTrajectory>()>& makeReference,
                        const std::vector<std::pair<std::string, ClosedLoopOptions>>& methods) {
  IkPresetResult result;
  result.model = "scara";
  const KinematicChain chain = makeScara();
  const auto reference = makeReference();
  const Vector q0 = *reference->referenceJoints(0.0);  // start on the trajectory, at rest (C6 leaves it open)
  for (const auto& [label, options] : methods) {
    const ClosedLoopRun run = runClosedLoopIk(chain, *reference, q0, options);
    appendRunFigures(label, run, chain, result.figures);
    result.runs.push_back({label, run});
  }
  return result;
}

AnnIkOptions table33AnnOptions() {
  // The thesis does not give the network or its data. Sampling box around the (3.49)–(3.51) joint path
  // (θ1 ∈ π/3 ± 0.1, θ2 ∈ π/6 ± 0.1, d3 ∈ [1.9, 2.9], θ4 = 0) with margins; 4–32–32–4 tanh MLP, Adam.
  AnnIkOptions options;
  options.jointLower.resize(4);
  options.jointUpper.resize(4);
  options.jointLower << kPi / 3 - 0.25, kPi / 6 - 0.25, 1.8, -0.3;
  options.jointUpper << kPi / 3 + 0.25, kPi / 6 + 0.25, 3.0, 0.3;
  options.samples = 5000;
  options.training.hiddenLayers = {32, 32};
  options.training.epochs = 200;
  options.training.batchSize = 32;
  options.training.learningRate = 2e-3;
  options.training.seed = 1;
  return options;
}

IkPresetResult scaraTable33() {
  IkPresetResult result = scaraRun([] { return makeScaraTrajectory349(); },
                                   {{"smc_pd", scaraOptions(ClosedLoopMethod::smc_pd)}});
  const KinematicChain chain = makeScara();
  const AnnIk network(chain, {TaskAxis::x, TaskAxis::y, TaskAxis::z, TaskAxis::yaw}, table33AnnOptions());
  ClosedLoopOptions annOptions = scaraOptions(ClosedLoopMethod::smc_pd);
  annOptions.step = 1e-3;  // the ANN is open-loop: no dynamics to resolve
  const auto reference = makeScaraTrajectory349();
  const ClosedLoopRun run = runAnnIk(chain, *reference, network, annOptions);
  appendRunFigures("ann", run, chain, result.figures);
  result.runs.push_back({"ann", run});
  result.figures.emplace_back("ann.training_rms_joint", network.trainingRms());
  const Vector validation = network.validationTaskRms(2000, 99);
  for (int i = 0; i < validation.size(); ++i) {
    result.figures.emplace_back("ann.validation_rms_" + axisLabel(result.runs.back().run.axes[static_cast<std::size_t>(i)]),
                                validation[i]);
  }
  result.notes = {"Thesis Table 3.3 (IAE over the run): proposed Err_x 0.0014, Err_y 0.0020, Err_z 0.0000; "
                  "NN 0.0097, 0.0048, 0.0000.",
                  "smc_pd: kp = H = 500, kd = 10, φ = 0.01, β = 50 (C6), θ̈ = Jᵀu, RK4 5 µs, start on the "
                  "trajectory at rest; 10 s (the thesis horizon is not printed).",
                  "ann: 4-32-32-4 tanh MLP, 5000 FK samples in a box around the path, 200 epochs Adam, seed 1 "
                  "(network and data not given in the thesis)."};
  return result;
}

// Issue 15 item 2: fixed-λ DLS against Nakamura's rule and the fuzzy rule, all with K = 10 /s and λ ≤ 0.1 (the
// thesis's λ), w0 = defaultManipulabilityThreshold (10 % of the robot's largest w), e0 = 0.05, RK4 at 0.1 ms.
// These values were fixed before the first run (docs/results.md, "Adaptive DLS damping").
std::vector<std::pair<std::string, ClosedLoopOptions>> dampingMethods(const KinematicChain& chain,
                                                                      const std::vector<TaskAxis>& axes) {
  ClosedLoopOptions fixed;
  fixed.method = ClosedLoopMethod::dls;
  fixed.clikGain = 10;
  fixed.step = 1e-4;
  fixed.recordInterval = 1e-3;
  fixed.dlsDamping = 0.1;
  fixed.dampingMax = 0.1;
  fixed.dampingMin = 0.0;
  fixed.manipulabilityThreshold = defaultManipulabilityThreshold(chain, axes);
  fixed.dampingErrorScale = 0.05;
  ClosedLoopOptions nakamura = fixed, fuzzy = fixed;
  nakamura.method = ClosedLoopMethod::dls_nakamura;
  fuzzy.method = ClosedLoopMethod::dls_fuzzy;
  return {{"dls", fixed}, {"dls_nakamura", nakamura}, {"dls_fuzzy", fuzzy}};
}

void appendDampingFigures(const std::string& label, const ClosedLoopRun& run,
                          std::vector<std::pair<std::string, double>>& figures) {
  figures.emplace_back(label + ".min_damping", run.minDamping);
  figures.emplace_back(label + ".max_damping", run.maxDamping);
}

/// Runs every damping method on each named trajectory (labels "<trajectory>.<method>").
IkPresetResult dampingComparison(const std::string& model, const KinematicChain& chain,
                                 const std::vector<std::tuple<std::string, std::shared_ptr<CartesianTrajectory>, Vector,
                                                              double>>& trajectories) {
  IkPresetResult result;
  result.model = model;
  for (const auto& [name, reference, q0, duration] : trajectories) {
    for (auto [method, options] : dampingMethods(chain, reference->axes())) {
      options.duration = duration;
      const ClosedLoopRun run = runClosedLoopIk(chain, *reference, q0, options);
      const std::string label = name + "." + method;
      appendRunFigures(label, run, chain, result.figures);
      appendDampingFigures(label, run, result.figures);
      result.runs.push_back({label, run});
    }
  }
  std::ostringstream threshold;
  threshold << dampingMethods(chain, std::get<1>(trajectories.front())->axes()).front().second.manipulabilityThreshold;
  result.notes = {"dls: λ = 0.1; dls_nakamura: λ = 0.1 (1 − w/w0) for w < w0; dls_fuzzy: λ = 0.1 F(w/w0, ‖e‖/0.05), "
                  "rule table in docs/kinematics.md; all q̇ = J_DLS⁺(ẋ_d + K e), K = 10 /s, RK4 0.1 ms.",
                  "w = √det(J Jᵀ) of the task Jacobian; w0 = " + threshold.str() +
                      " (10 % of the largest w over 2000 configurations in the limits).",
                  "Line trajectories: one pass out to the far point and back in 4 s, then held for 2 s; 'near' ends "
                  "at 0.99 of the reach, 'grazing' at 0.999 (added after the first run: on 'near' w never fell "
                  "below w0), 'beyond' at 1.02 (outside the workspace: the error there is unavoidable)."};
  return result;
}

/// A task point on the ray from the base axis through `from`, at `fraction` of the reach `reach` (planar
/// distance on the first two axes for the SCARA, spatial distance for a position task).
Vector radialPoint(const Vector& from, int radialAxes, double reach, double fraction) {
  Vector to = from;
  const double distance = from.head(radialAxes).norm();
  to.head(radialAxes) *= fraction * reach / distance;
  return to;
}

Vector taskValue(const KinematicChain& chain, const std::vector<TaskAxis>& axes, const Vector& q) {
  KinematicData data(chain);
  Vector values(static_cast<Eigen::Index>(axes.size()));
  Matrix jacobian(static_cast<Eigen::Index>(axes.size()), chain.dof());
  taskCoordinates(chain, axes, q, data, values, jacobian);
  return values;
}

IkPresetResult scaraAdaptiveDamping() {
  const KinematicChain chain = makeScara();
  const std::vector<TaskAxis> axes = {TaskAxis::x, TaskAxis::y, TaskAxis::z, TaskAxis::yaw};
  std::shared_ptr<CartesianTrajectory> singular = makeScaraTrajectory356();
  Vector q0(4);
  q0 << 0.0, kPi / 2, 1.0, 0.0;  // elbow at 90°: planar distance √2 of the reach 2 (L11 = L2 = 1)
  const Vector from = taskValue(chain, axes, q0);
  const double reach = ScaraParameters{}.l11 + ScaraParameters{}.l2;
  std::shared_ptr<CartesianTrajectory> near = makeCartesianLine(axes, from, radialPoint(from, 2, reach, 0.99), 4.0);
  std::shared_ptr<CartesianTrajectory> grazing = makeCartesianLine(axes, from, radialPoint(from, 2, reach, 0.999), 4.0);
  std::shared_ptr<CartesianTrajectory> beyond = makeCartesianLine(axes, from, radialPoint(from, 2, reach, 1.02), 4.0);
  return dampingComparison("scara", chain,
                           {{"singular_pass", singular, *singular->referenceJoints(0.0), 10.0},
                            {"near_reach", near, q0, 6.0},
                            {"grazing_reach", grazing, q0, 6.0},
                            {"beyond_reach", beyond, q0, 6.0}});
}

IkPresetResult pumaAdaptiveDamping() {
  const KinematicChain chain = makePuma560();
  const std::vector<TaskAxis> axes = {TaskAxis::x, TaskAxis::y, TaskAxis::z};
  const Vector q0 = Vector::Zero(6);  // Corke's qz: upper arm forward, forearm up
  const Vector from = taskValue(chain, axes, q0);
  // The wrist centre (the flange: d6 = 0) is farthest from the shoulder with the elbow stretched:
  // √((a2 + √(a3² + d4²))² + d3²) = 0.877 m; on that sphere the position Jacobian loses rank (elbow singularity).
  const double a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318;
  const double reach = std::hypot(a2 + std::hypot(a3, d4), d3);
  std::shared_ptr<CartesianTrajectory> near = makeCartesianLine(axes, from, radialPoint(from, 3, reach, 0.99), 4.0);
  std::shared_ptr<CartesianTrajectory> grazing = makeCartesianLine(axes, from, radialPoint(from, 3, reach, 0.999), 4.0);
  std::shared_ptr<CartesianTrajectory> beyond = makeCartesianLine(axes, from, radialPoint(from, 3, reach, 1.02), 4.0);
  return dampingComparison("puma560", chain,
                           {{"near_reach", near, q0, 6.0}, {"grazing_reach", grazing, q0, 6.0},
                            {"beyond_reach", beyond, q0, 6.0}});
}

/// Issue 15 item 3: the §3.2.1 loop (C4, C5) with type-1 and interval type-2 sets under uniform noise of 0.01 (m or
/// rad) on the target and 0.01 (rad or m) on the measured joints (seed 1; the same noise for every run), and without
/// noise, from q0 to a set-point; the primary footprint δ = 0.1 again over seeds 1..10. `typeOneNote` says where the
/// type-1 loop's set-up comes from and when its clean run converges (the RMS window starts at 8 s after it).
IkPresetResult type2NoiseComparison(const std::string& model, const KinematicChain& chain,
                                    const std::vector<TaskAxis>& axes, const Vector& target, const Vector& q0,
                                    const std::string& typeOneNote, const std::string& convergenceNote) {
  IkPresetResult result;
  result.model = model;
  const auto reference = makeCartesianSetpoint(axes, target);
  const auto runOnce = [&](ClosedLoopMethod method, double footprint, bool noisy, std::uint64_t seed) {
    ClosedLoopOptions options = twoLinkOptions(method);
    options.footprint = footprint;
    if (noisy) {
      options.targetNoise = 0.01;
      options.jointNoise = 0.01;
      options.noiseSeed = seed;
    }
    return runClosedLoopIk(chain, *reference, q0, options);
  };
  const auto addRun = [&](const std::string& label, ClosedLoopMethod method, double footprint, bool noisy) {
    const ClosedLoopRun run = runOnce(method, footprint, noisy, 1);
    appendRunFigures(label, run, chain, result.figures);
    appendSteadyStateFigures(label, run, 8.0, result.figures);
    result.runs.push_back({label, run});
  };
  addRun("clean.type1", ClosedLoopMethod::fuzzy_pd, 0.0, false);
  addRun("clean.type2_fou0.1", ClosedLoopMethod::fuzzy_pd_t2, 0.1, false);
  addRun("noisy.type1", ClosedLoopMethod::fuzzy_pd, 0.0, true);
  for (double footprint : {0.05, 0.1, 0.2}) {
    std::ostringstream label;
    label << "noisy.type2_fou" << footprint;
    addRun(label.str(), ClosedLoopMethod::fuzzy_pd_t2, footprint, true);
  }
  // The primary comparison (δ = 0.1) again over seeds 1..10: the ratio type-2 / type-1 of each steady-state RMS,
  // its smallest, mean and largest value (the verdict rule reads seed 1; these show how far it moves with the draw).
  std::vector<double> errorRatios, rateRatios;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    std::vector<std::pair<std::string, double>> one, two;
    appendSteadyStateFigures("", runOnce(ClosedLoopMethod::fuzzy_pd, 0.0, true, seed), 8.0, one);
    appendSteadyStateFigures("", runOnce(ClosedLoopMethod::fuzzy_pd_t2, 0.1, true, seed), 8.0, two);
    errorRatios.push_back(two[0].second / one[0].second);
    rateRatios.push_back(two[1].second / one[1].second);
  }
  const auto summarise = [&](const std::string& name, const std::vector<double>& ratios) {
    double sum = 0;
    for (double r : ratios) sum += r;
    result.figures.emplace_back("seeds_1_10." + name + "_ratio_min", *std::min_element(ratios.begin(), ratios.end()));
    result.figures.emplace_back("seeds_1_10." + name + "_ratio_mean", sum / static_cast<double>(ratios.size()));
    result.figures.emplace_back("seeds_1_10." + name + "_ratio_max", *std::max_element(ratios.begin(), ratios.end()));
  };
  summarise("type2_fou0.1_over_type1_rms_error_after_8s", errorRatios);
  summarise("type2_fou0.1_over_type1_rms_joint_rate_after_8s", rateRatios);
  result.notes = {typeOneNote + "; fuzzy_pd_t2: the same rule base with each input "
                  "triangle's sloped feet moved out (upper MF) and in (lower MF) by the footprint δ, interval firing, "
                  "Karnik–Mendel reduction, output (y_l + y_r)/2.",
                  "noise: uniform ±0.01 m on the target and ±0.01 rad on the measured joints, one sample per 1 ms "
                  "step, seed 1 (identical in every noisy run); errors and metrics are the true ones.",
                  "rms_error_after_8s / rms_joint_rate_after_8s: RMS of ‖e‖ and ‖q̇‖ over the samples with t ≥ 8 s (" +
                      convergenceNote + ")."};
  return result;
}

IkPresetResult twoLinkType2Noise() {
  Vector q0(2);
  q0 << 0.5, 0.5;
  return type2NoiseComparison("planar_2link", makePlanarTwoLink(), {TaskAxis::x, TaskAxis::y},
                              (Vector(2) << -0.5, 0.8).finished(), q0,
                              "fuzzy_pd: C4/C5 as in two_link_fuzzy_vs_dls", "the clean type-1 loop converges at 6.04 s");
}

/// Issue 15 item 3 on the SCARA (x, y, z, yaw; Table 3.2) and the PUMA 560 (position task, 6 joints, redundant):
/// the §3.2.1 loop unchanged (C4/C5 scalings, λ = 0.1, one fuzzy controller per task axis), from the poses the
/// adaptive-damping presets start at to a set-point away from every singularity. Noise 0.01 on the target (m; rad
/// on yaw) and on the joints (rad; m on the SCARA's d3).
IkPresetResult scaraType2Noise() {
  const KinematicChain chain = makeScara();
  const std::vector<TaskAxis> axes = {TaskAxis::x, TaskAxis::y, TaskAxis::z, TaskAxis::yaw};
  Vector q0(4), q1(4);
  q0 << 0.0, kPi / 2, 1.0, 0.0;  // elbow at 90°, as scara_adaptive_damping
  q1 << 0.6, 1.1, 1.5, 0.4;      // θ2 stays away from 0 and π on the way
  return type2NoiseComparison("scara", chain, axes, taskValue(chain, axes, q1), q0,
                              "fuzzy_pd: C4/C5 on the SCARA's four task axes, q0 = (0, π/2, 1, 0), set-point FK(0.6, "
                              "1.1, 1.5, 0.4)",
                              "the clean type-1 loop converges at 5.31 s");
}

IkPresetResult pumaType2Noise() {
  const KinematicChain chain = makePuma560();
  const std::vector<TaskAxis> axes = {TaskAxis::x, TaskAxis::y, TaskAxis::z};
  const Vector q0 = Vector::Zero(6);  // Corke's qz, as puma560_adaptive_damping
  Vector q1(6);
  q1 << 0.4, -0.3, 0.3, 0.0, 0.0, 0.0;
  return type2NoiseComparison("puma560", chain, axes, taskValue(chain, axes, q1), q0,
                              "fuzzy_pd: C4/C5 on the PUMA 560's position task (3 axes, 6 joints), q0 = qz, "
                              "set-point FK(0.4, -0.3, 0.3, 0, 0, 0)",
                              "the clean type-1 loop converges at 4.26 s");
}

struct PresetEntry {
  IkPresetInfo info;
  std::function<IkPresetResult()> run;
};

const std::vector<PresetEntry>& presetTable() {
  static const std::vector<PresetEntry> table = {
      {{"two_link_fuzzy_vs_dls", "§3.2.1: 2-link arm to (-0.5, 0.8), PD-fuzzy IK vs DLS, 10 s"}, twoLinkFuzzyVsDls},
      {{"scara_nonsingular_smc", "§3.3.5: SCARA SMC+PD IK along (3.49)-(3.51), 10 s"},
       [] {
         IkPresetResult result = scaraRun([] { return makeScaraTrajectory349(); },
                                          {{"smc_pd", scaraOptions(ClosedLoopMethod::smc_pd)}});
         result.notes = {"C6 reading: θ̈ = Jᵀu, β = 50, yaw_d = θ1_d + θ2_d (θ4 = 0), RK4 5 µs."};
         return result;
       }},
      {{"scara_singular_pass_smc", "§3.3.5: SCARA SMC+PD IK through the singularity (3.56)-(3.58), 10 s"},
       [] {
         IkPresetResult result = scaraRun([] { return makeScaraTrajectory356(); },
                                          {{"smc_pd", scaraOptions(ClosedLoopMethod::smc_pd)}});
         result.notes = {"E12: θ2_d = (π/6)(1 − cos t) is singular at t = 2kπ (0 and 6.28 s in 10 s).",
                         "Thesis claim: joint rates stay under 5 rad/s."};
         return result;
       }},
      {{"scara_singular_pass_novakovic", "(3.41)-(3.43) Novakovic law with (3.46) and (3.48) through the singularity"},
       [] {
         ClosedLoopOptions burton = scaraOptions(ClosedLoopMethod::novakovic);
         burton.denominator = NovakovicDenominator::burton_zinober;
         ClosedLoopOptions spong = burton;
         spong.denominator = NovakovicDenominator::spong;
         IkPresetResult result = scaraRun([] { return makeScaraTrajectory356(); },
                                          {{"novakovic_3_46", burton}, {"novakovic_3_48", spong}});
         result.notes = {"δ = 10, α = β = 50, ε = μ = 0.01 (not given in the thesis)."};
         return result;
       }},
      {{"scara_singular_pass_pseudo_inverse", "Comparator: pseudo-inverse and DLS CLIK (K = 10) through (3.56)-(3.58)"},
       [] {
         ClosedLoopOptions pinv = scaraOptions(ClosedLoopMethod::pseudo_inverse);
         pinv.clikGain = 10;
         pinv.step = 1e-4;
         ClosedLoopOptions dls = pinv;
         dls.method = ClosedLoopMethod::dls;
         IkPresetResult result = scaraRun([] { return makeScaraTrajectory356(); },
                                          {{"pseudo_inverse", pinv}, {"dls", dls}});
         result.notes = {"q̇ = J⁺(ẋ_d + K e) and q̇ = J_DLS⁺(ẋ_d + K e), λ = 0.1, K = 10 /s, RK4 0.1 ms."};
         return result;
       }},
      {{"scara_table_3_3", "Table 3.3: SMC+PD IK vs an MLP (ANN) IK along (3.49)-(3.51), IAE per axis"}, scaraTable33},
      {{"scara_adaptive_damping", "§6.2: fixed vs Nakamura vs fuzzy DLS damping, SCARA singular pass and reach lines"},
       scaraAdaptiveDamping},
      {{"puma560_adaptive_damping", "§6.2: fixed vs Nakamura vs fuzzy DLS damping, PUMA 560 lines to the reach"},
       pumaAdaptiveDamping},
      {{"two_link_fuzzy_t2_noise", "§6.2: type-1 vs interval type-2 fuzzy PD IK under target and joint noise"},
       twoLinkType2Noise},
      {{"scara_fuzzy_t2_noise", "§6.2: type-1 vs interval type-2 fuzzy PD IK on the SCARA under target and joint noise"},
       scaraType2Noise},
      {{"puma560_fuzzy_t2_noise",
        "§6.2: type-1 vs interval type-2 fuzzy PD IK on the PUMA 560 (position, 6 joints) under target and joint noise"},
       pumaType2Noise},
  };
  return table;
}

}  // namespace

void appendSteadyStateFigures(const std::string& label, const ClosedLoopRun& run, double from,
                              std::vector<std::pair<std::string, double>>& figures) {
  double errorSquares = 0, rateSquares = 0;
  long count = 0;
  for (std::size_t k = 0; k < run.time.size(); ++k) {
    if (run.time[k] < from) continue;
    errorSquares += run.error[k].squaredNorm();
    rateSquares += run.qDot[k].squaredNorm();
    ++count;
  }
  std::ostringstream suffix;
  suffix << "_after_" << from << "s";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  figures.emplace_back(label + ".rms_error" + suffix.str(), count > 0 ? std::sqrt(errorSquares / count) : nan);
  figures.emplace_back(label + ".rms_joint_rate" + suffix.str(), count > 0 ? std::sqrt(rateSquares / count) : nan);
}

void appendRunFigures(const std::string& label, const ClosedLoopRun& run, const KinematicChain& chain,
                      std::vector<std::pair<std::string, double>>& figures) {
  for (std::size_t k = 0; k < run.axes.size(); ++k) {
    figures.emplace_back(label + ".iae_" + axisLabel(run.axes[k]), run.iae[static_cast<Eigen::Index>(k)]);
  }
  for (std::size_t k = 0; k < run.axes.size(); ++k) {
    figures.emplace_back(label + ".max_abs_error_" + axisLabel(run.axes[k]),
                         run.maxAbsError[static_cast<Eigen::Index>(k)]);
  }
  for (int i = 0; i < chain.dof(); ++i) {
    figures.emplace_back(label + ".max_abs_rate_" + chain.joint(i).name, run.maxAbsJointRate[i]);
  }
  figures.emplace_back(label + ".time_to_converge_s", run.timeToConverge);
  figures.emplace_back(label + ".min_task_sigma", run.minSmallestSingularValue);
  figures.emplace_back(label + ".completed", run.completed ? 1.0 : 0.0);
}

std::vector<IkPresetInfo> ikPresets() {
  std::vector<IkPresetInfo> infos;
  for (const PresetEntry& entry : presetTable()) infos.push_back(entry.info);
  return infos;
}

IkPresetResult runIkPreset(const std::string& name) {
  for (const PresetEntry& entry : presetTable()) {
    if (entry.info.name == name) {
      IkPresetResult result = entry.run();
      result.name = entry.info.name;
      result.description = entry.info.description;
      return result;
    }
  }
  std::string known;
  for (const PresetEntry& entry : presetTable()) known += (known.empty() ? "" : ", ") + entry.info.name;
  throw InputError("unknown IK preset '" + name + "' (known: " + known + ")");
}

}  // namespace armlab
