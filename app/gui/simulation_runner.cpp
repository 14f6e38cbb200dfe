#include "simulation_runner.hpp"

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>
#ifdef __linux__
#include <pthread.h>
#include <sched.h>
#endif

#include "armlab/util/error.hpp"
#include "recording_spill.hpp"

namespace armlab::gui {

using Clock = std::chrono::steady_clock;

int runChannelCount(const Recording& recording) {
  return kChannelsPerJoint * recording.dof() + (recording.columnCount() - recording.firstInternalColumn());
}

struct SimulationRunner::Run {
  std::unique_ptr<Simulator> simulator;
  /// The rows moved from the simulator's recording to disk (its first `spill->rows()` rows); null until the first.
  std::unique_ptr<RecordingSpill> spill;
  std::size_t spilledRows() const { return spill ? spill->rows() : 0; }
  std::size_t handedRows = 0;  ///< rows handed to the GUI, counted from the run's start (spilled ones included)
  std::vector<double> iae;
  double lastTime = 0;
  std::vector<double> lastAbsError;
};

SimulationRunner::SimulationRunner(std::function<void()> notify, std::size_t spillThresholdRows)
    : notify_(std::move(notify)), spillThresholdRows_(spillThresholdRows) {
  thread_ = std::thread([this] { loop(); });
}

SimulationRunner::~SimulationRunner() {
  quit_ = true;
  wake_.notify_all();
  thread_.join();
}

void SimulationRunner::post(Action action) {
  {
    std::lock_guard lock(actionMutex_);
    actions_.push_back(std::move(action));
  }
  wake_.notify_all();
}

std::uint64_t SimulationRunner::load(std::vector<std::unique_ptr<Simulator>> simulators) {
  std::uint64_t generation;
  {
    std::lock_guard lock(handoffMutex_);
    generation = ++generation_;
  }
  // Simulators are not copyable; the action owns them through a shared holder until the thread takes them.
  auto holder = std::make_shared<std::vector<std::unique_ptr<Simulator>>>(std::move(simulators));
  post([this, holder, generation] {
    runs_.clear();
    for (auto& simulator : *holder) {
      auto run = std::make_unique<Run>();
      const int dof = simulator->recording().dof();
      run->iae.assign(static_cast<std::size_t>(dof), 0.0);
      run->lastAbsError.assign(static_cast<std::size_t>(dof), 0.0);
      run->simulator = std::move(simulator);
      runs_.push_back(std::move(run));
    }
    playing_ = false;
    stepsRequested_ = 0;
    rateWindow_.clear();
    {
      std::lock_guard lock(handoffMutex_);
      pending_ = Handoff{};
      pending_.generation = generation;
      pending_.streams.resize(runs_.size());
    }
    handOff(true);
  });
  return generation;
}

void SimulationRunner::play() {
  post([this] {
    playing_ = true;
    anchoredSpeed_ = -1;  // re-anchor the clock: a pause must not make the run catch up afterwards
  });
}

void SimulationRunner::pause() {
  post([this] {
    playing_ = false;
    handOff(true);
  });
}

void SimulationRunner::stepOnce() {
  post([this] {
    playing_ = false;
    ++stepsRequested_;
  });
}

void SimulationRunner::setSpeed(double factor) {
  speed_ = std::isfinite(factor) && factor > 0 ? factor : 0.0;
  wake_.notify_all();
}

std::uint64_t SimulationRunner::setParameter(int controller, const std::string& name, double value) {
  const std::uint64_t id = nextParameterId_++;
  const auto requested = Clock::now();
  post([this, controller, name, value, id, requested] {
    std::string error;
    AppliedParameter applied{id, controller, name, value, 0.0, requested};
    if (controller < 0 || controller >= static_cast<int>(runs_.size())) {
      error = "gain " + name + ": no controller " + std::to_string(controller + 1) + " in this run";
    } else {
      try {
        ParameterSet& parameters = runs_[static_cast<std::size_t>(controller)]->simulator->controller().parameters();
        const int index = parameters.find(name);
        // A structural parameter sizes the controller state the simulator integrates: never changed mid-run.
        require(index < 0 || !parameters.specs()[static_cast<std::size_t>(index)].structural,
                "gain " + name + " fixes the controller's state size: set it in the scenario");
        parameters.set(name, value);
        applied.simulatedTime = runs_[static_cast<std::size_t>(controller)]->simulator->time();
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    std::lock_guard lock(handoffMutex_);
    if (error.empty()) pending_.applied.push_back(std::move(applied));
    else pending_.errors.push_back(std::move(error));
  });
  return id;
}

Handoff SimulationRunner::take() {
  Handoff out;
  {
    std::lock_guard lock(handoffMutex_);
    out = std::move(pending_);
    pending_ = Handoff{};
    pending_.generation = out.generation;
    pending_.streams.resize(out.streams.size());
    pending_.iae = out.iae;
    pending_.status = out.status;
    pending_.messages = out.messages;
    pending_.simulatedTime = out.simulatedTime;
    pending_.realTimeFactor = out.realTimeFactor;
    pending_.playing = out.playing;
    pending_.recordingBytes = out.recordingBytes;
    pending_.spilledBytes = out.spilledBytes;
  }
  notified_ = false;
  return out;
}

void SimulationRunner::visitRecordings(const std::function<void(std::size_t run, const Recording& whole)>& visit) {
  auto promise = std::make_shared<std::promise<void>>();
  auto future = promise->get_future();
  post([this, promise, &visit] {
    try {
      for (std::size_t r = 0; r < runs_.size(); ++r) {
        // The spilled rows from disk, then the tail still in memory.
        const Run& run = *runs_[r];
        const Recording& live = run.simulator->recording();
        Recording whole;
        live.copyRowsTo(0, 0, whole);  // configures `whole` like `live`
        whole.reserve(run.spilledRows() + live.rowCount());
        if (run.spill) run.spill->readInto(whole);
        live.copyRowsTo(0, live.rowCount(), whole);
        visit(r, whole);
      }
      promise->set_value();
    } catch (...) {
      promise->set_exception(std::current_exception());
    }
  });
  future.get();  // `visit` stays alive until here
}

std::vector<Recording> SimulationRunner::copyRecordings() {
  std::vector<Recording> copies;
  visitRecordings([&copies](std::size_t, const Recording& whole) { copies.push_back(whole); });
  return copies;
}

void SimulationRunner::spillHandedRows() {
  for (auto& runPointer : runs_) {
    Run& run = *runPointer;
    Recording& recording = run.simulator->recording();
    if (recording.rowCount() < spillThresholdRows_) continue;
    // Only rows the GUI already has: the hand-off reads the in-memory rows after them.
    const std::size_t handedInMemory = run.handedRows - run.spilledRows();
    if (handedInMemory == 0) continue;
    try {
      if (!run.spill) run.spill = std::make_unique<RecordingSpill>();
      run.spill->append(recording, handedInMemory);
      recording.eraseFirstRows(handedInMemory);
    } catch (const std::exception& e) {
      // Keep recording in memory (it grows as before) and say so once.
      spillThresholdRows_ = std::numeric_limits<std::size_t>::max();
      std::lock_guard lock(handoffMutex_);
      pending_.errors.push_back(std::string("recordings stay in memory: ") + e.what());
      return;
    }
  }
}

void SimulationRunner::anchorClock() {
  anchorWall_ = Clock::now();
  anchorSimulated_ = 0;
  for (const auto& run : runs_) anchorSimulated_ = std::max(anchorSimulated_, run->simulator->time());
  anchoredSpeed_ = speed_.load();
}

void SimulationRunner::handOff(bool force) {
  // Gather the new rows outside the lock: the recordings belong to this thread.
  std::vector<ControllerStream> fresh(runs_.size());
  double simulatedTime = 0;
  bool anyNew = false;
  for (std::size_t r = 0; r < runs_.size(); ++r) {
    Run& run = *runs_[r];
    const Recording& recording = run.simulator->recording();
    const int dof = recording.dof();
    // Row indices into the in-memory part: the spilled rows are gone from it.
    const std::size_t rows = recording.rowCount();
    const std::size_t firstNew = run.handedRows - run.spilledRows();
    simulatedTime = std::max(simulatedTime, run.simulator->time());
    if (rows <= firstNew) continue;
    anyNew = true;
    ControllerStream& stream = fresh[r];
    const std::size_t count = rows - firstNew;
    stream.time.reserve(count);
    stream.values.reserve(count * static_cast<std::size_t>(runChannelCount(recording)));
    // The controller's internals are recorded in any case (Simulator::recordRow): handing them on is a copy of a
    // few doubles a row here, on the simulation thread, and nothing in the simulator's step.
    const int firstInternal = recording.firstInternalColumn(), columns = recording.columnCount();
    const auto& time = recording.column(Recording::kTime).values;
    for (std::size_t row = firstNew; row < rows; ++row) {
      stream.time.push_back(time[row]);
      for (int j = 0; j < dof; ++j) {
        const double error = recording.column(recording.errorColumn(j)).values[row];
        stream.values.push_back(recording.column(recording.desiredPositionColumn(j)).values[row]);
        stream.values.push_back(recording.column(recording.positionColumn(j)).values[row]);
        stream.values.push_back(error);
        stream.values.push_back(recording.column(recording.torqueColumn(j)).values[row]);
        stream.values.push_back(recording.column(recording.velocityColumn(j)).values[row]);
        stream.values.push_back(recording.column(recording.desiredVelocityColumn(j)).values[row]);
        stream.values.push_back(recording.column(recording.errorRateColumn(j)).values[row]);
        // eq. (4.102), trapezoidal like computeMetrics.
        const auto jj = static_cast<std::size_t>(j);
        if (row + run.spilledRows() > 0) run.iae[jj] += 0.5 * (std::abs(error) + run.lastAbsError[jj]) * (time[row] - run.lastTime);
        run.lastAbsError[jj] = std::abs(error);
      }
      for (int c = firstInternal; c < columns; ++c) stream.values.push_back(recording.column(c).values[row]);
      run.lastTime = time[row];
    }
    run.handedRows = run.spilledRows() + rows;
  }
  std::size_t recordingBytes = 0, spilledBytes = 0;
  for (const auto& run : runs_) {
    for (const RecordingColumn& column : run->simulator->recording().columns()) recordingBytes += column.values.size() * sizeof(double);
    if (run->spill) spilledBytes += run->spill->bytes();
  }
  const auto now = Clock::now();
  rateWindow_.emplace_back(now, simulatedTime);
  while (rateWindow_.size() > 2 && now - rateWindow_.front().first > std::chrono::seconds(1)) rateWindow_.pop_front();
  double rate = 0;
  if (rateWindow_.size() >= 2) {
    const double wall = std::chrono::duration<double>(rateWindow_.back().first - rateWindow_.front().first).count();
    if (wall > 0) rate = (rateWindow_.back().second - rateWindow_.front().second) / wall;
  }
  {
    std::lock_guard lock(handoffMutex_);
    pending_.streams.resize(runs_.size());
    for (std::size_t r = 0; r < runs_.size(); ++r) {
      ControllerStream& target = pending_.streams[r];
      target.time.insert(target.time.end(), fresh[r].time.begin(), fresh[r].time.end());
      target.values.insert(target.values.end(), fresh[r].values.begin(), fresh[r].values.end());
    }
    pending_.iae.resize(runs_.size());
    pending_.status.resize(runs_.size());
    pending_.messages.resize(runs_.size());
    for (std::size_t r = 0; r < runs_.size(); ++r) {
      pending_.iae[r] = runs_[r]->iae;
      pending_.status[r] = runs_[r]->simulator->status();
      pending_.messages[r] = runs_[r]->simulator->message();
    }
    pending_.simulatedTime = simulatedTime;
    pending_.realTimeFactor = playing_ ? rate : 0.0;
    pending_.playing = playing_;
    pending_.recordingBytes = recordingBytes;
    pending_.spilledBytes = spilledBytes;
  }
  if ((anyNew || force) && !notified_.exchange(true) && notify_) notify_();
}

void SimulationRunner::loop() {
#ifdef __linux__
  // Batch scheduling: a wake-up of this thread does not preempt a running thread of normal policy, so on a busy
  // machine it waits for the GUI thread's frame instead of interrupting it (and maybe handing the core to another
  // process for a whole time slice). Its pacing tolerates that delay; it still gets its fair share of the CPU.
  sched_param batch{};
  pthread_setschedparam(pthread_self(), SCHED_BATCH, &batch);
#endif
  while (!quit_) {
    std::deque<Action> actions;
    {
      std::unique_lock lock(actionMutex_);
      const bool idle = !playing_ && stepsRequested_ == 0;
      if (actions_.empty() && idle) wake_.wait_for(lock, std::chrono::milliseconds(100));
      actions.swap(actions_);
    }
    for (Action& action : actions) action();
    if (quit_) break;

    const auto isRunning = [](const std::unique_ptr<Run>& run) {
      return run->simulator->status() == SimulationStatus::Running;
    };
    if (std::none_of(runs_.begin(), runs_.end(), isRunning)) {
      if (playing_) {
        playing_ = false;
        handOff(true);
      }
      stepsRequested_ = 0;
      continue;
    }
    const auto stepAll = [&] {
      for (auto& run : runs_)
        if (isRunning(run)) run->simulator->step();
    };
    if (stepsRequested_ > 0) {
      --stepsRequested_;
      stepAll();
      handOff(true);
      spillHandedRows();
      continue;
    }
    if (!playing_) continue;

    const double speed = speed_.load();
    if (speed != anchoredSpeed_) anchorClock();
    const auto chunkEnd = Clock::now() + std::chrono::milliseconds(8);
    if (speed <= 0.0) {
      for (int steps = 0; steps < kMaxStepsPerBurst && Clock::now() < chunkEnd &&
                          std::any_of(runs_.begin(), runs_.end(), isRunning);
           ++steps)
        stepAll();
    } else {
      double simulated = 0, step = 1e-3;
      for (const auto& run : runs_) {
        simulated = std::max(simulated, run->simulator->time());
        step = run->simulator->setup().config.step;
      }
      const double elapsed = std::chrono::duration<double>(Clock::now() - anchorWall_).count();
      double target = anchorSimulated_ + elapsed * speed;
      if (target - simulated > 0.25) {
        // Fell behind (the runs are slower than asked): re-anchor so the run does not race to catch up.
        anchorClock();
        target = simulated + step;
      }
      // Wake when a burst of steps is due, not for every step: at 1 kHz steps a wake-up per step was ~16 per
      // frame, each a chance to preempt the GUI thread mid-frame (the benchmark counts its context switches).
      const double burst = std::max(step, kPacingBurstSeconds * speed);
      if (target < simulated + burst - 0.5 * step) {
        const double wait = (simulated + burst - target) / speed;
        std::unique_lock lock(actionMutex_);
        wake_.wait_for(lock, std::chrono::duration<double>(std::min(wait, 0.005)), [this] { return !actions_.empty(); });
        continue;
      }
      while (Clock::now() < chunkEnd) {
        bool advanced = false;
        for (auto& run : runs_)
          if (isRunning(run) && run->simulator->time() < target - 0.5 * step) {
            run->simulator->step();
            advanced = true;
          }
        if (!advanced) break;
      }
    }
    handOff(false);
    spillHandedRows();
  }
}

}  // namespace armlab::gui
