#pragma once
// The window's scenario editor (issue 11, item 6): preset, robot, compared controllers, trajectory, disturbance,
// model uncertainty, payload, noise, gravity and duration. It shows a scenario and builds the edited one; the window
// applies it (Apply and reset) or loads the chosen preset.
#include <QGroupBox>

#include "armlab/scenario/scenario.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QListWidget;

namespace armlab::gui {

class ScenarioEditor : public QGroupBox {
  Q_OBJECT
 public:
  explicit ScenarioEditor(QWidget* parent = nullptr);

  /// Shows `scenario` in the fields (no signal).
  void showScenario(const Scenario& scenario);
  /// `base` with the fields' values; the gains of a controller that stays selected are kept.
  Scenario edited(const Scenario& base) const;

 signals:
  /// The user picked the preset of this name.
  void presetChosen(const QString& name);
  /// The user picked robot `kind` (the window moves the edited scenario to it, scenarioForRobot).
  void robotChosen(const QString& kind);
  /// The user pressed Apply and reset.
  void applyRequested();

 private:
  QComboBox* presetCombo_ = nullptr;
  QComboBox* robotCombo_ = nullptr;
  QListWidget* controllerList_ = nullptr;
  QComboBox* trajectoryCombo_ = nullptr;
  QComboBox* disturbanceCombo_ = nullptr;
  QDoubleSpinBox* massPercent_ = nullptr;
  QDoubleSpinBox* viscousPercent_ = nullptr;
  QDoubleSpinBox* coulombPercent_ = nullptr;
  QDoubleSpinBox* payloadMass_ = nullptr;
  QDoubleSpinBox* payloadTime_ = nullptr;
  QDoubleSpinBox* positionNoise_ = nullptr;
  QCheckBox* gravity_ = nullptr;
  QDoubleSpinBox* duration_ = nullptr;
};

}  // namespace armlab::gui
