#pragma once
// A scenario: robot, controller(s), trajectory, perturbations, initial condition, integrator, seed. Read from and
// written to JSON (docs/scenario.md); unknown keys and bad values are rejected with InputError naming the key.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "armlab/estimation/state_estimator.hpp"
#include "armlab/metrics/metrics.hpp"
#include "armlab/model/uncertainty.hpp"
#include "armlab/model/urdf_import.hpp"
#include "armlab/sim/simulator.hpp"

namespace armlab {

struct RobotSpec {
  std::string kind = "two_link";            ///< registry key (robotKinds())
  bool gravity = true;                      ///< false: horizontal plane (C13)
  std::string parameterForm = "lumped";     ///< "lumped" (Table 2.2) or "physical" (Table 2.1)
  std::map<std::string, double> parameters; ///< overrides by name, e.g. "alpha", "v1", "m2"
  std::string file;                         ///< kind "urdf": the URDF (resolved against the scenario's folder)
  std::string tip;                          ///< kind "urdf": the chain's tip link; empty: the file's single chain
};

struct ControllerSpec {
  std::string kind = "ctc";                               ///< registry key (controllerKinds())
  std::string label;                                      ///< legend label; empty: the display name
  std::map<std::string, std::vector<double>> parameters;  ///< name or group → one value or one per joint
  /// "tuning": {"bandwidth": ω, "damping_ratio": ζ}: per-joint gains from the nominal inertia at q(0)
  /// (control/bandwidth_gains.hpp), applied before `parameters`. bandwidth 0: not used.
  double tuningBandwidth = 0.0;
  double tuningDampingRatio = 1.0;
};

struct TrajectorySpec {
  std::string kind = "thesis_4_103";  ///< thesis_4_57, thesis_4_103, thesis_5_25, setpoint, sines, expression
  std::vector<double> setpoint;             ///< kind = setpoint
  /// kind = sines (any joint count): q_j = offset_j + amplitude_j sin(frequency_j t + phase_j); one value per joint
  /// or a single value for all. Defaults: offset 0, amplitude 0.2, frequency 1 rad/s, phase 0.
  std::vector<double> offset, amplitude, frequency, phase;
  std::vector<std::string> expressions;     ///< kind = expression, one per joint, in t
};

struct DisturbanceSpec {
  std::string kind = "none";                ///< none, thesis_4_59, staged_c11, sine, expression
  std::vector<StagedSineTerm> terms;        ///< kind = sine
  std::vector<std::string> expressions;     ///< kind = expression
};

struct PerturbationSpec {
  ModelUncertainty uncertainty;             ///< without payloadMass (see payload)
  double payloadMass = 0.0;                 ///< kg at the tip
  double payloadTime = 0.0;                 ///< from this time (s)
  double positionNoise = 0.0;               ///< amplitude of uniform noise on measured q (rad), C12
  double velocityNoise = 0.0;               ///< amplitude on measured q̇ (rad/s)
  DisturbanceSpec disturbance;
};

struct InitialConditionSpec {
  std::string kind = "trajectory";          ///< "rest" (q = position, q̇ = 0) or "trajectory" (C13)
  std::vector<double> position;             ///< kind = rest; empty: zeros
};

struct Scenario {
  std::string name = "untitled";
  std::string description;
  RobotSpec robot;
  std::vector<ControllerSpec> controllers{ControllerSpec{}};
  TrajectorySpec trajectory;
  PerturbationSpec perturbations;
  InitialConditionSpec initialCondition;
  SimulatorConfig simulation;
  MetricsOptions metrics;
  /// Between the measured joints and every controller of the scenario (issue 15); kind "none" by default.
  EstimatorSpec estimator;
  std::uint64_t seed = 1;
};

/// Parses JSON text; throws InputError("scenario: <key path>: <problem>") on malformed JSON or bad values.
/// The URDF behind a robot spec (kind "urdf", or a shipped URDF robot such as "ur5e"), for drawing its visuals;
/// nullopt for the DH-coded robots. Throws InputError as importUrdfFile.
std::optional<UrdfRobot> urdfRobotOf(const RobotSpec& spec);
/// `baseDirectory` resolves relative paths in the scenario (robot.file); empty: the working directory.
Scenario parseScenario(const std::string& jsonText, const std::string& baseDirectory = "");
/// Reads and parses a scenario file: a folder, a missing file, a read error or a file over
/// kScenarioFileSizeLimit is an InputError naming the path.
Scenario loadScenario(const std::string& path);
inline constexpr std::size_t kScenarioFileSizeLimit = std::size_t{16} << 20;
/// The text of a scenario file, with loadScenario's checks (also used for sweep specifications).
std::string readScenarioText(const std::string& path);
std::string serializeScenario(const Scenario& scenario);
/// Written atomically.
void saveScenario(const Scenario& scenario, const std::string& path);

/// Builds a runnable setup for controllers[index]; throws InputError on unknown kinds or bad parameters.
SimulationSetup buildSimulation(const Scenario& scenario, int controllerIndex = 0);

/// Result of running one controller of a scenario.
struct RunResult {
  std::string label;
  SimulationStatus status = SimulationStatus::Running;
  std::string message;
  Recording recording;
  RunMetrics metrics;
  double wallSeconds = 0;
};
/// Runs controllers[index]; first refuses (InputError naming simulation.record_every) a run whose recording would
/// not fit in memory (requireRecordingFits with defaultRecordingLimitBytes()).
RunResult runScenario(const Scenario& scenario, int controllerIndex = 0);

/// Memory the run's recording will take: rows (duration / step / record_every) × columns (t, 8 per joint and the
/// controller's internals) × 8 bytes.
std::uint64_t estimatedRecordingBytes(const Scenario& scenario, int controllerIndex = 0);
/// Throws InputError naming simulation.record_every (with the smallest value that fits) when the estimate exceeds
/// `limitBytes`. The workbench spills long recordings to disk and does not need it; the CLI and sweeps hold them.
void requireRecordingFits(const Scenario& scenario, int controllerIndex, std::uint64_t limitBytes);
/// Half of the machine's physical memory.
std::uint64_t defaultRecordingLimitBytes();

}  // namespace armlab
