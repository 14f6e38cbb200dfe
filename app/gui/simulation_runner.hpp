#pragma once
// The simulation thread of the workbench (style.md §5, MuJoCo simulate): one Simulator per compared controller
// steps in a background thread, paced to a real-time factor or as fast as possible. GUI requests (play, pause,
// step, new gains, a new set of simulators) travel as atomics and a queue of actions applied between steps. New
// samples of the plotted channels reach the GUI through a short hand-off under a lock; the simulators'
// recordings stay in this thread, full rate, and are visited on request for export. Rows already handed to the
// GUI move from a recording to an unnamed temporary spill file per run once it holds spillThresholdRows, so a
// long run's memory stays flat; visitRecordings() reads them back, one run at a time.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "armlab/sim/simulator.hpp"

namespace armlab::gui {

/// Plotted channels per joint j, in this order at index kChannelsPerJoint·j + k; after the joints' channels come the
/// run's controller internals (Recording::firstInternalColumn() on, in internalNames() order): runChannelCount().
enum Channel {
  kDesiredPosition = 0, kPosition = 1, kError = 2, kTorque = 3,
  kVelocity = 4, kDesiredVelocity = 5, kErrorRate = 6,  ///< q̇, q̇_d, ė: signals a chart can be switched to (issue 11)
  kChannelsPerJoint = 7
};

/// Channels a run hands to the GUI: kChannelsPerJoint per joint, then every internal of its controller (the sliding
/// variable, adaptive estimates, a network's weight norm: a chart can show any of them, issue 11).
int runChannelCount(const Recording& recording);

/// New samples of one controller's run since the last hand-off: time and, row-major, the plotted channels.
struct ControllerStream {
  std::vector<double> time;
  std::vector<double> values;  ///< time.size() × channels
};

/// A gain change as applied by the simulation thread.
struct AppliedParameter {
  std::uint64_t id = 0;
  int controller = 0;
  std::string name;
  double value = 0;
  double simulatedTime = 0;  ///< the change acts from this time on
  std::chrono::steady_clock::time_point requested;
};

struct Handoff {
  std::vector<ControllerStream> streams;       ///< one per controller
  std::vector<std::vector<double>> iae;        ///< running ∫|e| dt per controller and joint, eq. (4.102)
  std::vector<SimulationStatus> status;
  std::vector<std::string> messages;           ///< why a run stopped
  std::vector<AppliedParameter> applied;
  std::vector<std::string> errors;             ///< rejected requests, e.g. an out-of-range gain
  double simulatedTime = 0;
  double realTimeFactor = 0;                   ///< achieved over the last second
  bool playing = false;
  std::size_t recordingBytes = 0;             ///< the full-rate recordings' samples held in memory
  std::size_t spilledBytes = 0;               ///< the full-rate recordings' samples spilled to disk
  std::uint64_t generation = 0;                ///< increments with every new set of simulators (load/reset)
};

class SimulationRunner {
 public:
  /// `notify` is called from the simulation thread when new data waits (at most once until the next take()).
  /// Rows a recording holds in memory before its handed rows are spilled: 8192 rows, 8 s at 1 kHz.
  static constexpr std::size_t kDefaultSpillThresholdRows = 8192;
  /// "As fast as possible" advances at most this many steps per burst (and at most 8 ms of wall time), so what a
  /// recording holds between two spills stays bounded in rows however fast the machine and the model are: 8 ms at
  /// 6,000× real time were 48,000 rows of a 1 kHz run.
  static constexpr int kMaxStepsPerBurst = 4096;
  /// Paced runs advance in bursts of this much wall time (at most this far behind real time, a quarter frame).
  static constexpr double kPacingBurstSeconds = 0.004;
  explicit SimulationRunner(std::function<void()> notify, std::size_t spillThresholdRows = kDefaultSpillThresholdRows);
  ~SimulationRunner();
  SimulationRunner(const SimulationRunner&) = delete;
  SimulationRunner& operator=(const SimulationRunner&) = delete;

  /// Replaces the runs (paused, at t = 0) by these simulators at the next step boundary; returns the generation.
  std::uint64_t load(std::vector<std::unique_ptr<Simulator>> simulators);
  void play();
  void pause();
  /// One output step of every run (pauses first).
  void stepOnce();
  /// Real-time factor: 1 is real time, 0.1 slow motion, 0 as fast as possible.
  void setSpeed(double factor);
  double speed() const { return speed_.load(); }
  bool playing() const { return playing_.load(); }
  /// Queues a gain change of controller `controller`; returns its id (seen again in Handoff::applied).
  std::uint64_t setParameter(int controller, const std::string& name, double value);

  /// Moves the samples gathered since the last call out (under the short hand-off lock).
  Handoff take();
  /// Calls visit(run, whole) for each run in order with its full recording (spilled rows read back, then the rows
  /// still in memory), all at one step boundary: the simulation thread runs `visit` and waits meanwhile, and the
  /// caller blocks until the last run. Only one run's whole recording exists at a time (a 600 s run at 1 kHz is
  /// ~85 MB), so exports and final metrics never hold every run at once. `visit` must not touch widgets. Throws
  /// what `visit` throws, or std::runtime_error if a spill file cannot be read back.
  void visitRecordings(const std::function<void(std::size_t run, const Recording& whole)>& visit);
  /// Copies of every full recording at once (visitRecordings into a vector; for short runs and tests).
  std::vector<Recording> copyRecordings();

 private:
  struct Run;
  using Action = std::function<void()>;
  void post(Action action);
  void loop();
  void handOff(bool force);
  void spillHandedRows();
  void anchorClock();

  std::function<void()> notify_;
  std::atomic<bool> quit_{false};
  std::atomic<bool> playing_{false};
  std::atomic<double> speed_{1.0};
  std::atomic<bool> notified_{false};
  std::atomic<std::uint64_t> nextParameterId_{1};

  std::mutex actionMutex_;
  std::condition_variable wake_;
  std::deque<Action> actions_;

  // Touched only by the simulation thread.
  std::vector<std::unique_ptr<Run>> runs_;
  int stepsRequested_ = 0;
  std::chrono::steady_clock::time_point anchorWall_;
  double anchorSimulated_ = 0;
  double anchoredSpeed_ = -1;
  std::deque<std::pair<std::chrono::steady_clock::time_point, double>> rateWindow_;
  std::size_t spillThresholdRows_;

  mutable std::mutex handoffMutex_;
  Handoff pending_;
  std::uint64_t generation_ = 0;

  std::thread thread_;
};

}  // namespace armlab::gui
