#pragma once
// The window's scenario editor (issue 11, items 2 and 6): every key of the scenario format (docs/scenario keys in
// README.md), in four tabs: Run (preset with its description, robot, compared controllers, duration), Trajectory
// (thesis trajectories, set-point, joint sines, expressions; initial condition), Perturbations (disturbance: thesis,
// sine terms, expressions; model uncertainty with per-link mass %; payload; position and velocity noise; gravity),
// Settings (integrator and its tolerances, controller mode and period, state bound, recording, metrics, seed, name,
// description, the 2-link arm's parameters), Estimator (issue 15: the kind and its noise settings). Every change is validated at once: a field that does not parse is
// marked and the problem named under the editor (the scenario's own InputError, naming the key); Apply is enabled
// only for a scenario that builds. The window applies it (Apply and reset), or loads the chosen preset.
#include <QGroupBox>
#include <QString>
#include <QStringList>

#include "armlab/scenario/scenario.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QPushButton;
class QSpinBox;
class QStackedWidget;
class QTabWidget;

namespace armlab::gui {

class ScenarioEditor : public QGroupBox {
  Q_OBJECT
 public:
  explicit ScenarioEditor(QWidget* parent = nullptr);

  /// Shows `scenario` in the fields (no signal).
  void showScenario(const Scenario& scenario);
  /// The scenario of the fields; the gains and labels of a controller that stays selected come from `base`.
  /// Throws InputError naming the field when one does not parse.
  Scenario edited(const Scenario& base) const;
  /// The problem with the fields as they are (empty: the scenario builds).
  QString problem() const { return problem_; }
  /// The editor's tabs, lower case ("run", "trajectory", "perturbations", "settings", "estimator").
  static QStringList tabNames();
  /// Brings the tab of this name (tabNames()) to the front; false if there is none.
  bool showTab(const QString& name);

 signals:
  /// The user picked the preset of this name.
  void presetChosen(const QString& name);
  /// The user picked robot `kind` (the window moves the edited scenario to it, scenarioForRobot).
  void robotChosen(const QString& kind);
  /// The user pressed Apply and reset.
  void applyRequested();

 private:
  QWidget* buildRunTab();
  QWidget* buildTrajectoryTab();
  QWidget* buildPerturbationTab();
  QWidget* buildSettingsTab();
  QWidget* buildEstimatorTab();
  /// Checks the fields and the scenario they make; marks what does not parse and names the problem.
  void validate();
  void showKindPages();

  QTabWidget* tabs_ = nullptr;
  Scenario shown_;  ///< the scenario last shown (its controllers' gains for validation)
  QString problem_;
  QLabel* problemLabel_ = nullptr;
  QPushButton* apply_ = nullptr;

  QComboBox* presetCombo_ = nullptr;
  QLabel* presetDescription_ = nullptr;
  QComboBox* robotCombo_ = nullptr;
  QListWidget* controllerList_ = nullptr;
  QDoubleSpinBox* duration_ = nullptr;

  QComboBox* trajectoryCombo_ = nullptr;
  QStackedWidget* trajectoryPages_ = nullptr;
  QLineEdit* setpoint_ = nullptr;
  QLineEdit* sineOffset_ = nullptr;
  QLineEdit* sineAmplitude_ = nullptr;
  QLineEdit* sineFrequency_ = nullptr;
  QLineEdit* sinePhase_ = nullptr;
  QLineEdit* trajectoryExpressions_ = nullptr;
  QComboBox* initialKind_ = nullptr;
  QLineEdit* initialPosition_ = nullptr;

  QComboBox* disturbanceCombo_ = nullptr;
  QStackedWidget* disturbancePages_ = nullptr;
  QLineEdit* disturbanceTerms_ = nullptr;
  QLineEdit* disturbanceExpressions_ = nullptr;
  QDoubleSpinBox* massPercent_ = nullptr;
  QLineEdit* linkMassPercent_ = nullptr;
  QDoubleSpinBox* viscousPercent_ = nullptr;
  QDoubleSpinBox* coulombPercent_ = nullptr;
  QDoubleSpinBox* payloadMass_ = nullptr;
  QDoubleSpinBox* payloadTime_ = nullptr;
  QDoubleSpinBox* positionNoise_ = nullptr;
  QDoubleSpinBox* velocityNoise_ = nullptr;
  QCheckBox* gravity_ = nullptr;

  QComboBox* integrator_ = nullptr;
  QLineEdit* step_ = nullptr;
  QComboBox* controllerMode_ = nullptr;
  QLineEdit* controlPeriod_ = nullptr;
  QLineEdit* relativeTolerance_ = nullptr;
  QLineEdit* absoluteTolerance_ = nullptr;
  QLineEdit* minimumStep_ = nullptr;
  QLineEdit* stateBound_ = nullptr;
  QSpinBox* recordEvery_ = nullptr;
  QLineEdit* settlingTime_ = nullptr;
  QLineEdit* errorTolerance_ = nullptr;
  QLineEdit* seed_ = nullptr;
  QLineEdit* name_ = nullptr;
  QLineEdit* description_ = nullptr;
  QComboBox* parameterForm_ = nullptr;
  QLineEdit* robotParameters_ = nullptr;

  QComboBox* estimatorKind_ = nullptr;
  QComboBox* estimatorModel_ = nullptr;
  QLineEdit* measurementStd_ = nullptr;
  QLineEdit* processNoise_ = nullptr;
  QLineEdit* initialPositionStd_ = nullptr;
  QLineEdit* initialVelocityStd_ = nullptr;
  QLineEdit* initialAccelerationStd_ = nullptr;
  QSpinBox* jacobianEvery_ = nullptr;
  QLineEdit* observerEpsilon_ = nullptr;
  QLineEdit* observerAlpha_ = nullptr;
  QLineEdit* accelerationBound_ = nullptr;
  QLineEdit* slidingLambda_ = nullptr;
};

}  // namespace armlab::gui
