#pragma once
// The Tune tab (issue 15, item 4): `armlab-cli tune` from the window. One controller of the current scenario, the
// parameter groups to search with their ranges (within the parameters' metadata, checked by the same spec parser
// as the CLI: core/armlab/tune/tune_spec.hpp), an NLopt method, a budget and a seed, and a cost of Σ IAE plus
// optional torque and chattering weights. The tuning runs on a worker thread; a live convergence plot shows each
// evaluation's cost and the best so far. Stop ends it with the best point seen; the result can be applied to the
// window (the other controllers stay) or saved as a scenario that `armlab-cli run` reproduces.
// Target "IK scenario (IK tab)" tunes the IK tab's current scenario instead (its editor's text): the keys its method
// reads (the fuzzy methods' membership peaks first; ik_tune_spec.hpp) against Σ IAE + joint-rate penalties, with the
// same plot; the best point can be applied to the IK tab (which runs it) or saved as an IK scenario file that
// `armlab-cli ik --scenario` runs to the best cost.
// "Robust over draws" (off by default) adds the spec's "robust" object for either target: a sweep's factors, design
// and seed with the mean or a quantile of the per-draw costs, read by the CLI's own parser (detail::readRobust) and
// priced by its own cost (tune::robustCost); the plot then shows that statistic. "Save spec…" writes the
// specification the tab runs, which `armlab-cli tune` reproduces.
#include <QWidget>
#include <atomic>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "armlab/scenario/scenario.hpp"
#include "armlab/tune/ik_tune_spec.hpp"
#include "armlab/tune/tune_spec.hpp"

class QChartView;
class QComboBox;
class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QLineSeries;
class QLogValueAxis;
class QPushButton;
class QScatterSeries;
class QSpinBox;
class QTabWidget;
class QTableWidget;
class QTimer;
class QToolButton;
class QValueAxis;

namespace armlab::gui {

class TuneTab : public QWidget {
  Q_OBJECT
 public:
  /// What is tuned: one controller of the window's scenario, or the IK tab's closed-loop scenario.
  enum class Target { Window, Ik };
  explicit TuneTab(QWidget* parent = nullptr);
  ~TuneTab() override;
  /// The scenario whose controllers are offered (the window's); ignored while a tuning runs.
  void setScenario(const Scenario& scenario);
  /// The IK tab's current scenario (JSON text), whose keys Target::Ik offers; ignored while a tuning runs.
  void setIkScenario(const std::string& json);
  void setTarget(Target target);
  Target target() const;
  /// Starts tuning in the background; false (and failed()) when the settings are refused, with the parser's message.
  bool run();
  void stop() { stopRequested_ = true; }
  bool busy() const { return worker_.joinable(); }
  /// The evaluations recorded so far (copied under the lock).
  std::vector<tune::Evaluation> evaluations() const;
  /// After a finished tuning: the window's scenario with the tuned controller's parameters at the best point.
  const std::optional<Scenario>& tunedScenario() const { return tuned_; }
  /// After a finished tuning: the scenario `armlab-cli run` reproduces the best cost with (the tuned controller only).
  const std::optional<Scenario>& bestCandidate() const { return bestCandidate_; }
  std::optional<double> bestCost() const { return bestCost_; }
  /// After a finished IK tuning: the IK scenario at the best point (`armlab-cli ik --scenario` reproduces the cost).
  const std::optional<std::string>& bestIkScenario() const { return bestIkScenario_; }
  /// Writes the best candidate (a scenario, or an IK scenario) to `path` atomically; false (and failed()) on error.
  bool saveCandidateTo(const QString& path);
  /// The convergence plot, for the window's chart exports.
  QChartView* chartView() const { return chartView_; }
  QString stopReason() const { return stopReason_; }
  /// Test access: choose the controller and which groups to tune, with their ranges.
  void selectController(int index);
  void setTuned(const std::string& group, bool tuned, double minimum, double maximum);
  void setBudget(int evaluations, const std::string& algorithm);
  void setChatteringWeight(double weight);
  /// Target::Ik: the cost per rad/s of peak joint rate (the first weight box).
  void setJointRateWeight(double weight);
  /// The specification the tab runs, as `armlab-cli tune` reads it (throws InputError on a setting it cannot write).
  std::string specJson() const;
  /// Writes specJson(), checked by the CLI's parser first, to `path` atomically; false (and failed()) on error.
  bool saveSpecTo(const QString& path);
  /// "Robust over draws": on or off, and its settings ("monte_carlo", "latin_hypercube" or "factorial"; "mean" or
  /// "quantile" with its level).
  void setRobust(bool on);
  bool robust() const;
  void setRobustDraws(int draws, const std::string& design, int seed);
  void setRobustStatistic(const std::string& statistic, double quantile);
  /// The robust factors: emptied, or one appended (a sweep factor's path, distribution kind, min, max, integer).
  void clearRobustFactors();
  void addRobustFactor(const std::string& path, const std::string& kind, double minimum, double maximum, bool integer);
  /// Takes the "robust" object of a tuning specification file into the group (and turns it on); false (and
  /// failed()) when the file does not read or has no "robust".
  bool loadRobustFrom(const QString& specPath);
  /// After a finished robust tuning: the nominal run's cost at the best point (what the saved scenario runs to).
  std::optional<double> nominalBestCost() const { return nominalBestCost_; }
  /// Test access: the names the parameter table offers, in order.
  std::vector<std::string> offeredParameters() const;
  /// Test access: the convergence plot as a tuning that recorded `evaluations` leaves it (cleared first; none: the
  /// empty plot before any tuning).
  void replot(const std::vector<tune::Evaluation>& evaluations);
  /// The plot's axes (tests read their ticks).
  QValueAxis* evaluationAxis() const { return evaluationAxis_; }
  QValueAxis* linearCostAxis() const { return linearCostAxis_; }
  QLogValueAxis* logCostAxis() const { return costAxis_; }
  /// Tick counts the convergence plot's linear axes aim at (the labels' room may coarsen them).
  static constexpr int kEvaluationTicks = 6;
  static constexpr int kCostTicks = 5;

 signals:
  /// "Apply": the window runs this scenario (every controller, the tuned one with its best gains).
  void applyScenario(const armlab::Scenario& scenario);
  /// "Apply" in Target::Ik: the IK tab runs this IK scenario (JSON text).
  void applyIkScenario(const QString& json);
  void failed(const QString& message);
  void finished();

 private:
  /// The error's message on the status line and as failed(); returns false (the refused action's result).
  bool refuse(const std::exception& error);
  /// `,"robust":{...}` from the group, or nothing when it is off.
  std::string robustJson() const;
  /// The factor keys offered for the target (the common ones; any key path may be typed).
  void offerRobustKeys();
  void showRobustCostLabels();
  void saveSpec();
  void fillParameters();
  void fillIkParameters();
  void addParameterRow(const std::string& name, const std::string& unit, const std::string& description, double now,
                       double low, double high, bool tuned, const QString& nowTip);
  std::string parametersJson() const;
  std::string optimiserJson() const;
  void showTarget();
  void poll();
  /// Empties the convergence plot and gives it the axes of the empty plot.
  void clearPlot();
  /// Adds these evaluations to the convergence plot and fits its axes.
  void plot(const std::vector<tune::Evaluation>& fresh);
  /// Fits the cost axis to costs [low, high]: the log axis over a decade or more, else the linear one.
  void showCostRange(double low, double high);
  void finish();
  void saveCandidate();
  int rowOf(const std::string& group) const;

  Scenario scenario_;
  std::string ikScenario_;
  QComboBox* targetChoice_;
  QLabel* intro_;
  QLabel* controllerLabel_;
  QComboBox* controllerChoice_;
  QTableWidget* parameterTable_;
  QComboBox* algorithmChoice_;
  QSpinBox* evaluations_;
  QSpinBox* seed_;
  QDoubleSpinBox* torqueWeight_;
  QDoubleSpinBox* chatteringWeight_;
  QLabel* firstWeightLabel_;  ///< "torque w_τ" or, for the IK target, "joint rate w_rate"
  QCheckBox* robustGroup_;  ///< "Robust over draws": shows robustBody_ and the factor page
  QWidget* robustBody_;  ///< the settings row, hidden while off
  QSpinBox* robustDraws_;
  QComboBox* robustDesign_;
  QSpinBox* robustSeed_;
  QComboBox* robustStatistic_;
  QDoubleSpinBox* robustQuantile_;
  QTableWidget* factorTable_;
  QTabWidget* tables_;  ///< the parameter table and, while robust, the factor table
  QToolButton* addFactorButton_;
  QPushButton* runButton_;
  QPushButton* stopButton_;
  QPushButton* applyButton_;
  QPushButton* saveButton_;
  QPushButton* saveSpecButton_;
  QLabel* status_;
  QChartView* chartView_;
  QScatterSeries* costSeries_;
  QLineSeries* bestSeries_;
  QValueAxis* evaluationAxis_;
  QLogValueAxis* costAxis_;
  QValueAxis* linearCostAxis_;  ///< shown instead of costAxis_ while the costs span less than a decade
  QTimer* pollTimer_;

  std::thread worker_;
  std::atomic<bool> stopRequested_{false}, workerDone_{false};
  mutable std::mutex mutex_;
  std::vector<tune::Evaluation> recorded_;     // guarded by mutex_
  std::string workerError_;                    // guarded by mutex_
  tune::OptimiserResult result_;               // written by the worker before workerDone_
  std::optional<tune::TuneSpec> spec_;
  std::optional<tune::IkTuneSpec> ikSpec_;
  std::size_t plotted_ = 0;  ///< evaluations taken from recorded_
  std::size_t drawn_ = 0;    ///< of those, the ones drawn (a finite cost)
  double plottedBest_ = 0, plottedLow_ = 0, plottedHigh_ = 0;
  std::optional<Scenario> tuned_, bestCandidate_;
  std::optional<double> bestCost_, nominalBestCost_;
  double nominalWorker_ = 0;  ///< written by the worker before workerDone_ (robust runs)
  std::optional<std::string> bestIkScenario_;
  QString stopReason_;
};

}  // namespace armlab::gui
