#include "scenario_editor.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QListWidget>
#include <QPushButton>
#include <algorithm>

#include "armlab/control/registry.hpp"
#include "armlab/scenario/presets.hpp"

namespace armlab::gui {

namespace {

struct Choice {
  const char* key;
  const char* text;
};
const std::vector<Choice> kTrajectories{{"thesis_4_103", "(4.103)–(4.104), §4.14"},
                                        {"thesis_4_57", "0.3 + 0.1 sin t, (4.57), §4.6"},
                                        {"thesis_5_25", "cos 2πt, sin 2πt, (5.25), §5.5"}};
const std::vector<Choice> kDisturbances{{"none", "none"},
                                        {"thesis_4_59", "5 sin 3t, (4.59)"},
                                        {"staged_c11", "staged 3 sin t / 5 sin 3t / 4 sin 5t (C11)"}};

void selectKey(QComboBox* combo, const std::string& key, const QString& fallbackText) {
  int index = combo->findData(QString::fromStdString(key));
  if (index < 0) {
    combo->addItem(fallbackText, QString::fromStdString(key));
    index = combo->count() - 1;
  }
  combo->setCurrentIndex(index);
}

QDoubleSpinBox* makeSpin(double minimum, double maximum, int decimals, const QString& suffix, const QString& tip) {
  auto* spin = new QDoubleSpinBox;
  spin->setRange(minimum, maximum);
  spin->setDecimals(decimals);
  spin->setSuffix(suffix);
  spin->setToolTip(tip);
  return spin;
}

}  // namespace

ScenarioEditor::ScenarioEditor(QWidget* parent) : QGroupBox(tr("Scenario"), parent) {
  auto* form = new QFormLayout(this);
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  presetCombo_ = new QComboBox;
  presetCombo_->addItem(tr("(choose a preset)"), QString());
  try {
    for (const std::string& name : presetNames()) presetCombo_->addItem(QString::fromStdString(name), QString::fromStdString(name));
  } catch (const std::exception& e) {
    presetCombo_->setToolTip(QString::fromUtf8(e.what()));
  }
  connect(presetCombo_, &QComboBox::activated, this, [this](int index) {
    const QString name = presetCombo_->itemData(index).toString();
    if (!name.isEmpty()) emit presetChosen(name);
  });
  form->addRow(tr("Preset"), presetCombo_);
  robotCombo_ = new QComboBox;
  robotCombo_->setObjectName("robot");
  for (const RobotInfo& robot : robotKinds()) {
    robotCombo_->addItem(QString::fromStdString(robot.displayName), QString::fromStdString(robot.kind));
    robotCombo_->setItemData(robotCombo_->count() - 1, QString::fromStdString(robot.reference), Qt::ToolTipRole);
  }
  robotCombo_->setToolTip(tr("Picking a robot resets the runs with defaults that run on it: its own trajectory (joint "
                              "sines for the SCARA and the PUMA) and every gain at its default, those in torque units "
                              "scaled to the robot's joint inertias"));
  connect(robotCombo_, &QComboBox::activated, this,
          [this](int index) { emit robotChosen(robotCombo_->itemData(index).toString()); });
  form->addRow(tr("Robot"), robotCombo_);
  controllerList_ = new QListWidget;
  controllerList_->setObjectName("controllers");
  for (const ControllerInfo& info : controllerKinds()) {
    auto* item = new QListWidgetItem(QString::fromStdString(info.displayName));
    item->setToolTip(QString::fromStdString(info.displayName + ": thesis " + info.reference));
    item->setData(Qt::UserRole, QString::fromStdString(info.kind));
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(Qt::Unchecked);
    controllerList_->addItem(item);
  }
  controllerList_->setMaximumHeight(150);
  controllerList_->setToolTip(tr("Tick one controller, or several to compare them on the same run"));
  form->addRow(tr("Controllers"), controllerList_);
  trajectoryCombo_ = new QComboBox;
  for (const Choice& c : kTrajectories) trajectoryCombo_->addItem(QString::fromUtf8(c.text), QString::fromUtf8(c.key));
  form->addRow(tr("Trajectory"), trajectoryCombo_);
  disturbanceCombo_ = new QComboBox;
  for (const Choice& c : kDisturbances) disturbanceCombo_->addItem(QString::fromUtf8(c.text), QString::fromUtf8(c.key));
  form->addRow(tr("Disturbance τ_d"), disturbanceCombo_);
  massPercent_ = makeSpin(-90, 500, 1, " %", tr("All link masses changed by this much in the plant (C1)"));
  form->addRow(tr("Mass change"), massPercent_);
  viscousPercent_ = makeSpin(-100, 1000, 1, " %", tr("Viscous friction change in the plant (C2)"));
  form->addRow(tr("Viscous friction"), viscousPercent_);
  coulombPercent_ = makeSpin(-100, 1000, 1, " %", tr("Coulomb friction change in the plant (C2)"));
  form->addRow(tr("Coulomb friction"), coulombPercent_);
  payloadMass_ = makeSpin(0, 100, 2, " kg", tr("Point mass at the tip"));
  form->addRow(tr("Payload"), payloadMass_);
  payloadTime_ = makeSpin(0, 1e4, 2, " s", tr("The payload is attached from this time on"));
  form->addRow(tr("Payload from"), payloadTime_);
  positionNoise_ = makeSpin(0, 1, 4, " rad", tr("Uniform noise amplitude on the measured q (C12: 0.015)"));
  form->addRow(tr("Position noise"), positionNoise_);
  gravity_ = new QCheckBox(tr("gravity (off: horizontal plane, C13)"));
  form->addRow(QString(), gravity_);
  duration_ = makeSpin(0.01, 1e5, 2, " s", tr("End time of the run"));
  form->addRow(tr("Duration"), duration_);
  auto* apply = new QPushButton(tr("Apply and reset"));
  apply->setObjectName("applyScenario");
  connect(apply, &QPushButton::clicked, this, &ScenarioEditor::applyRequested);
  form->addRow(apply);
  // Long entries (the C11 disturbance) must not widen the panel past the window's left column.
  for (QComboBox* combo : {presetCombo_, robotCombo_, trajectoryCombo_, disturbanceCombo_}) {
    combo->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    combo->setMinimumContentsLength(16);
  }
}

void ScenarioEditor::showScenario(const Scenario& s) {
  selectKey(robotCombo_, s.robot.kind, QString::fromStdString(s.robot.kind));
  for (int i = 0; i < controllerList_->count(); ++i) {
    QListWidgetItem* item = controllerList_->item(i);
    const std::string kind = item->data(Qt::UserRole).toString().toStdString();
    const bool used = std::any_of(s.controllers.begin(), s.controllers.end(), [&](const ControllerSpec& c) { return c.kind == kind; });
    item->setCheckState(used ? Qt::Checked : Qt::Unchecked);
  }
  selectKey(trajectoryCombo_, s.trajectory.kind, tr("%1 (from the scenario file)").arg(QString::fromStdString(s.trajectory.kind)));
  selectKey(disturbanceCombo_, s.perturbations.disturbance.kind,
            tr("%1 (from the scenario file)").arg(QString::fromStdString(s.perturbations.disturbance.kind)));
  massPercent_->setValue(s.perturbations.uncertainty.massPercent);
  viscousPercent_->setValue(s.perturbations.uncertainty.viscousPercent);
  coulombPercent_->setValue(s.perturbations.uncertainty.coulombPercent);
  payloadMass_->setValue(s.perturbations.payloadMass);
  payloadTime_->setValue(s.perturbations.payloadTime);
  positionNoise_->setValue(s.perturbations.positionNoise);
  gravity_->setChecked(s.robot.gravity);
  duration_->setValue(s.simulation.duration);
}

Scenario ScenarioEditor::edited(const Scenario& base) const {
  Scenario s = base;
  s.robot.kind = robotCombo_->currentData().toString().toStdString();
  std::vector<ControllerSpec> controllers;
  for (int i = 0; i < controllerList_->count(); ++i) {
    const QListWidgetItem* item = controllerList_->item(i);
    if (item->checkState() != Qt::Checked) continue;
    const std::string kind = item->data(Qt::UserRole).toString().toStdString();
    // Keep tuned gains of a controller that stays selected.
    auto existing = std::find_if(base.controllers.begin(), base.controllers.end(),
                                 [&](const ControllerSpec& c) { return c.kind == kind; });
    ControllerSpec spec = existing != base.controllers.end() ? *existing : ControllerSpec{};
    spec.kind = kind;
    controllers.push_back(spec);
  }
  s.controllers = controllers;
  s.trajectory.kind = trajectoryCombo_->currentData().toString().toStdString();
  s.perturbations.disturbance.kind = disturbanceCombo_->currentData().toString().toStdString();
  s.perturbations.uncertainty.massPercent = massPercent_->value();
  s.perturbations.uncertainty.viscousPercent = viscousPercent_->value();
  s.perturbations.uncertainty.coulombPercent = coulombPercent_->value();
  s.perturbations.payloadMass = payloadMass_->value();
  s.perturbations.payloadTime = payloadTime_->value();
  s.perturbations.positionNoise = positionNoise_->value();
  s.robot.gravity = gravity_->isChecked();
  s.simulation.duration = duration_->value();
  return s;
}

}  // namespace armlab::gui
