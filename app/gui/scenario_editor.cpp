#include "scenario_editor.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QProxyStyle>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSpinBox>
#include <QStackedWidget>
#include <QTabBar>
#include <QTabWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <map>

#include "armlab/control/registry.hpp"
#include "armlab/estimation/state_estimator.hpp"
#include "armlab/scenario/presets.hpp"
#include "armlab/util/error.hpp"
#include "armlab/util/expression.hpp"
#include "armlab/widgets/compact_combo.hpp"

namespace armlab::gui {

namespace {

struct Choice {
  const char* key;
  const char* text;
};
const std::vector<Choice> kTrajectories{{"thesis_4_103", "(4.103)–(4.104), §4.14"},
                                        {"thesis_4_57", "0.3 + 0.1 sin t, (4.57), §4.6"},
                                        {"thesis_5_25", "cos 2πt, sin 2πt, (5.25), §5.5"},
                                        {"setpoint", "set-point (constant q_d)"},
                                        {"sines", "joint sines o + a sin(ω t + φ)"},
                                        {"expression", "expressions of t, one per joint"}};
const std::vector<Choice> kDisturbances{{"none", "none"},
                                        {"thesis_4_59", "5 sin 3t, (4.59)"},
                                        {"staged_c11", "staged 3 sin t / 5 sin 3t / 4 sin 5t (C11)"},
                                        {"sine", "sine terms (every joint)"},
                                        {"expression", "expressions of t, one per joint"}};

void selectKey(QComboBox* combo, const std::string& key) {
  const int index = combo->findData(QString::fromStdString(key));
  if (index >= 0) combo->setCurrentIndex(index);
}

QDoubleSpinBox* makeSpin(double minimum, double maximum, int decimals, const QString& suffix, const QString& tip) {
  auto* spin = new QDoubleSpinBox;
  spin->setRange(minimum, maximum);
  spin->setDecimals(decimals);
  spin->setSuffix(suffix);
  spin->setToolTip(tip);
  return spin;
}

QLineEdit* makeLine(const QString& objectName, const QString& placeholder, const QString& tip) {
  auto* line = new QLineEdit;
  line->setObjectName(objectName);
  line->setPlaceholderText(placeholder);
  line->setToolTip(tip);
  return line;
}

/// The shortest text that reads back as the same double (so a shown scenario saves back unchanged).
QString exact(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return QString::fromLatin1(buffer, static_cast<int>(result.ptr - buffer));
}

QString listText(const std::vector<double>& values) {
  QStringList parts;
  for (double v : values) parts << exact(v);
  return parts.join(", ");
}

QString joined(const std::vector<std::string>& texts) {
  QStringList parts;
  for (const std::string& t : texts) parts << QString::fromStdString(t);
  return parts.join("; ");
}

double number(const QLineEdit* line, const QString& what) {
  bool ok = false;
  const double v = line->text().trimmed().toDouble(&ok);
  if (!ok || !std::isfinite(v)) throw InputError(what.toStdString() + ": \"" + line->text().toStdString() + "\" is not a number");
  return v;
}

/// "0, 0.5, 0.3" (commas or spaces); empty: none.
std::vector<double> numbers(const QLineEdit* line, const QString& what) {
  std::vector<double> values;
  for (const QString& part : line->text().split(QRegularExpression("[,\\s]+"), Qt::SkipEmptyParts)) {
    bool ok = false;
    const double v = part.toDouble(&ok);
    if (!ok || !std::isfinite(v)) throw InputError(what.toStdString() + ": \"" + part.toStdString() + "\" is not a number");
    values.push_back(v);
  }
  return values;
}

/// Expressions separated by ';' (muparser uses ',' between a function's arguments), each checked as typed.
std::vector<std::string> expressions(const QLineEdit* line, const QString& what) {
  std::vector<std::string> list;
  const QStringList parts = line->text().split(';', Qt::SkipEmptyParts);
  for (int i = 0; i < parts.size(); ++i) {
    const std::string text = parts[i].trimmed().toStdString();
    TimeExpression check(text, what.toStdString() + " " + std::to_string(i + 1));  // throws naming the problem
    list.push_back(text);
  }
  return list;
}

/// Sine terms "amplitude frequency phase start" separated by ';'.
std::vector<StagedSineTerm> sineTerms(const QLineEdit* line) {
  std::vector<StagedSineTerm> terms;
  for (const QString& part : line->text().split(';', Qt::SkipEmptyParts)) {
    std::vector<double> v;
    for (const QString& x : part.split(QRegularExpression("[,\\s]+"), Qt::SkipEmptyParts)) {
      bool ok = false;
      v.push_back(x.toDouble(&ok));
      if (!ok) throw InputError("disturbance terms: \"" + x.toStdString() + "\" is not a number");
    }
    if (v.size() != 4) throw InputError("disturbance terms: \"" + part.trimmed().toStdString() +
                                        "\" needs amplitude, frequency, phase and start (4 numbers)");
    terms.push_back({v[0], v[1], v[2], v[3]});
  }
  return terms;
}

/// Marks a field that does not parse (red, the problem as its tooltip) or clears the mark.
void mark(QLineEdit* line, const QString& problem) {
  if (!line->property("help").isValid()) line->setProperty("help", line->toolTip());
  line->setStyleSheet(problem.isEmpty() ? QString() : QStringLiteral("background: #fde2e1;"));
  line->setProperty("problem", problem);
  line->setToolTip(problem.isEmpty() ? line->property("help").toString() : problem);
}

/// A page of rows, packed at the top.
QWidget* formPage(QFormLayout*& form) {
  auto* page = new QWidget;
  auto* column = new QVBoxLayout(page);
  column->setContentsMargins(4, 4, 4, 4);
  form = new QFormLayout;
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  form->setContentsMargins(0, 0, 0, 0);
  column->addLayout(form);
  column->addStretch(1);
  return page;
}

/// The application's style with less horizontal padding in tabs (QStyle::PM_TabBarTabHSpace).
class CompactTabStyle : public QProxyStyle {
 public:
  int pixelMetric(PixelMetric metric, const QStyleOption* option, const QWidget* widget) const override {
    const int value = QProxyStyle::pixelMetric(metric, option, widget);
    return metric == PM_TabBarTabHSpace ? std::min(value, 10) : value;
  }
};

/// A tab's page that scrolls: the tallest tab (Settings) must not push the gain sliders off a 720 px screen.
QWidget* scrolling(QWidget* page) {
  auto* scroll = new QScrollArea;
  scroll->setWidget(page);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  return scroll;
}

}  // namespace

ScenarioEditor::ScenarioEditor(QWidget* parent) : QGroupBox(tr("Scenario"), parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  auto* tabs = tabs_ = new QTabWidget;
  tabs->setObjectName("scenarioTabs");
  tabs->setDocumentMode(true);
  tabs->addTab(scrolling(buildRunTab()), tr("Run"));
  tabs->addTab(scrolling(buildTrajectoryTab()), tr("Trajectory"));
  tabs->addTab(scrolling(buildPerturbationTab()), tr("Perturbations"));
  tabs->addTab(scrolling(buildSettingsTab()), tr("Settings"));
  tabs->addTab(scrolling(buildEstimatorTab()), tr("Estimator"));
  // Five tabs must fit the left column at 1280 px: narrower tab padding, and where that is not enough (a narrower
  // column, a larger font) elided names with the full names as tooltips, never tabs hidden behind scroll arrows.
  auto* compact = new CompactTabStyle;
  compact->setParent(tabs);
  tabs->tabBar()->setStyle(compact);
  tabs->setElideMode(Qt::ElideRight);
  tabs->setUsesScrollButtons(false);
  for (int i = 0; i < tabs->count(); ++i) tabs->setTabToolTip(i, tabs->tabText(i));
  // As tall as the Run tab's rows; the others scroll within it.
  tabs->setMinimumHeight(330);
  layout->addWidget(tabs);
  problemLabel_ = new QLabel;
  problemLabel_->setObjectName("scenarioProblem");
  problemLabel_->setWordWrap(true);
  problemLabel_->setStyleSheet("color: #8a1c14;");
  problemLabel_->hide();
  layout->addWidget(problemLabel_);
  apply_ = new QPushButton(tr("Apply and reset"));
  apply_->setObjectName("applyScenario");
  apply_->setToolTip(tr("Replace the runs by the edited scenario, from t = 0"));
  connect(apply_, &QPushButton::clicked, this, &ScenarioEditor::applyRequested);
  layout->addWidget(apply_);
  // Every edit is validated at once.
  for (QLineEdit* line : findChildren<QLineEdit*>()) connect(line, &QLineEdit::textChanged, this, &ScenarioEditor::validate);
  for (QDoubleSpinBox* spin : findChildren<QDoubleSpinBox*>()) connect(spin, &QDoubleSpinBox::valueChanged, this, &ScenarioEditor::validate);
  // No field may widen a page past the left column at 1280 px: the scroll areas scroll vertically only, and a
  // page wider than its viewport clips every field's right edge (combo arrows, spin buttons). Spin boxes size to
  // their range (1e6 with decimals) and line edits to a default width; the fields grow with the column.
  for (QAbstractSpinBox* spin : findChildren<QAbstractSpinBox*>()) spin->setMinimumWidth(72);
  for (QLineEdit* line : findChildren<QLineEdit*>())
    if (!qobject_cast<QAbstractSpinBox*>(line->parentWidget()) && !qobject_cast<QComboBox*>(line->parentWidget()))
      line->setMinimumWidth(72);
  for (QComboBox* combo : findChildren<QComboBox*>()) {
    // Long entries (the C11 disturbance) must not widen the panel past the window's left column.
    widgets::sizeToAFewWords(combo, 96, 8);
    if (combo != presetCombo_ && combo != robotCombo_) connect(combo, &QComboBox::currentIndexChanged, this, &ScenarioEditor::validate);
  }
  connect(controllerList_, &QListWidget::itemChanged, this, &ScenarioEditor::validate);
  connect(gravity_, &QCheckBox::toggled, this, &ScenarioEditor::validate);
  connect(recordEvery_, &QSpinBox::valueChanged, this, &ScenarioEditor::validate);
  connect(jacobianEvery_, &QSpinBox::valueChanged, this, &ScenarioEditor::validate);
}

QWidget* ScenarioEditor::buildRunTab() {
  QFormLayout* form = nullptr;
  QWidget* page = formPage(form);
  presetCombo_ = new QComboBox;
  presetCombo_->setObjectName("preset");
  presetCombo_->addItem(tr("(choose a preset)"), QString());
  presetDescription_ = new QLabel;
  presetDescription_->setObjectName("presetDescription");
  presetDescription_->setWordWrap(true);
  presetDescription_->setStyleSheet("color: #555;");
  try {
    // The presets with their descriptions (in the list's tooltips, and under it for the one pointed at).
    for (const std::string& name : presetNames()) {
      presetCombo_->addItem(QString::fromStdString(name), QString::fromStdString(name));
      presetCombo_->setItemData(presetCombo_->count() - 1, QString::fromStdString(loadPreset(name).description), Qt::ToolTipRole);
    }
  } catch (const std::exception& e) {
    presetCombo_->setToolTip(QString::fromUtf8(e.what()));
  }
  connect(presetCombo_, &QComboBox::highlighted, this,
          [this](int index) { presetDescription_->setText(presetCombo_->itemData(index, Qt::ToolTipRole).toString()); });
  connect(presetCombo_, &QComboBox::activated, this, [this](int index) {
    const QString name = presetCombo_->itemData(index).toString();
    presetDescription_->setText(presetCombo_->itemData(index, Qt::ToolTipRole).toString());
    if (!name.isEmpty()) emit presetChosen(name);
  });
  form->addRow(tr("Preset"), presetCombo_);
  form->addRow(presetDescription_);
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
  duration_ = makeSpin(0.01, 1e5, 2, " s", tr("End time of the run (simulation.duration)"));
  duration_->setObjectName("duration");
  form->addRow(tr("Duration"), duration_);
  return page;
}

QWidget* ScenarioEditor::buildTrajectoryTab() {
  QFormLayout* form = nullptr;
  QWidget* page = formPage(form);
  trajectoryCombo_ = new QComboBox;
  trajectoryCombo_->setObjectName("trajectory");
  for (const Choice& c : kTrajectories) trajectoryCombo_->addItem(QString::fromUtf8(c.text), QString::fromUtf8(c.key));
  connect(trajectoryCombo_, &QComboBox::currentIndexChanged, this, &ScenarioEditor::showKindPages);
  form->addRow(tr("Trajectory"), trajectoryCombo_);
  trajectoryPages_ = new QStackedWidget;
  trajectoryPages_->addWidget(new QLabel(tr("Two joints (the thesis's arm).")));
  QFormLayout* setpointForm = nullptr;
  trajectoryPages_->addWidget(formPage(setpointForm));
  setpoint_ = makeLine("setpoint", tr("one per joint, e.g. 0.5, -0.2"), tr("trajectory.position: q_d, one value per joint"));
  setpointForm->addRow(tr("q_d"), setpoint_);
  QFormLayout* sinesForm = nullptr;
  trajectoryPages_->addWidget(formPage(sinesForm));
  const QString perJoint = tr("one value for all joints, or one per joint");
  sineOffset_ = makeLine("sineOffset", tr("0"), tr("trajectory.offset o_j (rad or m): %1").arg(perJoint));
  sineAmplitude_ = makeLine("sineAmplitude", tr("0.2"), tr("trajectory.amplitude a_j (rad or m): %1").arg(perJoint));
  sineFrequency_ = makeLine("sineFrequency", tr("1"), tr("trajectory.frequency ω_j (rad/s): %1").arg(perJoint));
  sinePhase_ = makeLine("sinePhase", tr("0"), tr("trajectory.phase φ_j (rad): %1").arg(perJoint));
  sinesForm->addRow(tr("offset"), sineOffset_);
  sinesForm->addRow(tr("amplitude"), sineAmplitude_);
  sinesForm->addRow(tr("ω [rad/s]"), sineFrequency_);
  sinesForm->addRow(tr("phase [rad]"), sinePhase_);
  QFormLayout* expressionForm = nullptr;
  trajectoryPages_->addWidget(formPage(expressionForm));
  trajectoryExpressions_ = makeLine("trajectoryExpressions", tr("0.3 + 0.1*sin(t); cos(t)"),
                                    tr("trajectory.expressions: one muparser expression of t per joint, separated by ';'"));
  expressionForm->addRow(tr("q_d(t)"), trajectoryExpressions_);
  form->addRow(trajectoryPages_);
  initialKind_ = new QComboBox;
  initialKind_->setObjectName("initialKind");
  initialKind_->addItem(tr("on the trajectory: q(0) = q_d(0), q̇(0) = q̇_d(0) (C13)"), QStringLiteral("trajectory"));
  initialKind_->addItem(tr("at rest at q(0)"), QStringLiteral("rest"));
  form->addRow(tr("Start"), initialKind_);
  initialPosition_ = makeLine("initialPosition", tr("zeros"), tr("initial_condition.position: q(0), one per joint (at rest)"));
  form->addRow(tr("q(0)"), initialPosition_);
  connect(initialKind_, &QComboBox::currentIndexChanged, this, &ScenarioEditor::showKindPages);
  return page;
}

QWidget* ScenarioEditor::buildPerturbationTab() {
  QFormLayout* form = nullptr;
  QWidget* page = formPage(form);
  disturbanceCombo_ = new QComboBox;
  disturbanceCombo_->setObjectName("disturbance");
  for (const Choice& c : kDisturbances) disturbanceCombo_->addItem(QString::fromUtf8(c.text), QString::fromUtf8(c.key));
  connect(disturbanceCombo_, &QComboBox::currentIndexChanged, this, &ScenarioEditor::showKindPages);
  form->addRow(tr("Disturbance τ_d"), disturbanceCombo_);
  disturbancePages_ = new QStackedWidget;
  disturbancePages_->addWidget(new QWidget);
  QFormLayout* termsForm = nullptr;
  disturbancePages_->addWidget(formPage(termsForm));
  disturbanceTerms_ = makeLine("disturbanceTerms", tr("3 1 0 0; 5 3 0 2"),
                               tr("perturbations.disturbance.terms: amplitude [N·m], frequency [rad/s], phase [rad], "
                                  "start [s] per term, terms separated by ';' (on every joint)"));
  termsForm->addRow(tr("terms"), disturbanceTerms_);
  QFormLayout* expressionForm = nullptr;
  disturbancePages_->addWidget(formPage(expressionForm));
  disturbanceExpressions_ = makeLine("disturbanceExpressions", tr("2*sin(3*t); 0"),
                                     tr("perturbations.disturbance.expressions: τ_d(t) [N·m or N], one per joint, "
                                        "separated by ';'"));
  expressionForm->addRow(tr("τ_d(t)"), disturbanceExpressions_);
  form->addRow(disturbancePages_);
  massPercent_ = makeSpin(-99, 1e4, 1, " %", tr("perturbations.mass_percent: every link mass in the plant (C1)"));
  form->addRow(tr("Mass change"), massPercent_);
  linkMassPercent_ = makeLine("linkMassPercent", tr("per link %, e.g. 0, 10"),
                              tr("perturbations.link_mass_percent: added per link (the 2-link arm needs the physical "
                                 "parameter form, Settings)"));
  form->addRow(tr("Per link"), linkMassPercent_);
  viscousPercent_ = makeSpin(-100, 1e4, 1, " %", tr("perturbations.viscous_percent (C2)"));
  form->addRow(tr("Viscous friction"), viscousPercent_);
  coulombPercent_ = makeSpin(-100, 1e4, 1, " %", tr("perturbations.coulomb_percent (C2)"));
  form->addRow(tr("Coulomb friction"), coulombPercent_);
  payloadMass_ = makeSpin(0, 1e4, 2, " kg", tr("perturbations.payload.mass: point mass at the tip"));
  form->addRow(tr("Payload"), payloadMass_);
  payloadTime_ = makeSpin(0, 1e6, 2, " s", tr("perturbations.payload.from: attached from this time on"));
  form->addRow(tr("Payload from"), payloadTime_);
  positionNoise_ = makeSpin(0, 10, 4, "", tr("perturbations.noise.position: uniform noise amplitude on the measured q, "
                                             "rad or m (C12: 0.015)"));
  // Named in words: the combining dot of q̇ does not render in every UI font, and "Noise on q" then appeared twice.
  form->addRow(tr("Noise, position"), positionNoise_);
  velocityNoise_ = makeSpin(0, 100, 4, "", tr("perturbations.noise.velocity: on the measured q̇, rad/s or m/s"));
  form->addRow(tr("Noise, velocity"), velocityNoise_);
  gravity_ = new QCheckBox(tr("on"));
  gravity_->setToolTip(tr("robot.gravity: off runs the arm in the horizontal plane (C13)"));
  form->addRow(tr("Gravity"), gravity_);
  return page;
}

QWidget* ScenarioEditor::buildSettingsTab() {
  QFormLayout* form = nullptr;
  QWidget* page = formPage(form);
  name_ = makeLine("scenarioName", tr("untitled"), tr("name"));
  form->addRow(tr("Name"), name_);
  description_ = makeLine("scenarioDescription", QString(), tr("description"));
  form->addRow(tr("Description"), description_);
  integrator_ = new QComboBox;
  integrator_->addItem(tr("RK4, fixed step"), QStringLiteral("rk4"));
  integrator_->addItem(tr("Dormand–Prince 4(5), adaptive"), QStringLiteral("dopri45"));
  integrator_->addItem(tr("Semi-implicit Euler"), QStringLiteral("semi_implicit_euler"));
  integrator_->setToolTip(tr("simulation.integrator: RK4 (4th order, 4 stages a step), Dormand–Prince (adaptive "
                             "substeps within each step) or semi-implicit Euler (1st order, one stage a step: "
                             "MuJoCo's default)"));
  form->addRow(tr("Integrator"), integrator_);
  step_ = makeLine("step", "0.001", tr("simulation.step: output (and RK4/Euler) step [s]"));
  form->addRow(tr("Step [s]"), step_);
  controllerMode_ = new QComboBox;
  controllerMode_->addItem(tr("continuous (every stage)"), QStringLiteral("continuous"));
  controllerMode_->addItem(tr("sampled (zero-order hold)"), QStringLiteral("sampled"));
  form->addRow(tr("Controller"), controllerMode_);
  controlPeriod_ = makeLine("controlPeriod", "0.001", tr("simulation.control_period [s], a whole multiple of the step"));
  form->addRow(tr("Control period [s]"), controlPeriod_);
  relativeTolerance_ = makeLine("relativeTolerance", "1e-7", tr("simulation.relative_tolerance (Dormand–Prince)"));
  form->addRow(tr("Rel. tolerance"), relativeTolerance_);
  absoluteTolerance_ = makeLine("absoluteTolerance", "1e-9", tr("simulation.absolute_tolerance (Dormand–Prince)"));
  form->addRow(tr("Abs. tolerance"), absoluteTolerance_);
  minimumStep_ = makeLine("minimumStep", "1e-12", tr("simulation.minimum_step [s] (Dormand–Prince)"));
  form->addRow(tr("Minimum step [s]"), minimumStep_);
  stateBound_ = makeLine("stateBound", "10000", tr("simulation.state_bound: |q|, |q̇| above it = diverged"));
  form->addRow(tr("State bound"), stateBound_);
  recordEvery_ = new QSpinBox;
  recordEvery_->setRange(1, 1000000);
  recordEvery_->setToolTip(tr("simulation.record_every: one recorded row every k steps"));
  form->addRow(tr("Record every"), recordEvery_);
  settlingTime_ = makeLine("settlingTime", "1", tr("metrics.settling_time [s]: max |e| is taken from here on"));
  form->addRow(tr("Settling time [s]"), settlingTime_);
  errorTolerance_ = makeLine("errorTolerance", "0.001", tr("metrics.error_tolerance: |e| below it = converged"));
  form->addRow(tr("Error tolerance"), errorTolerance_);
  seed_ = makeLine("seed", "1", tr("seed: the same seed gives the same noise, bit for bit"));
  form->addRow(tr("Seed"), seed_);
  parameterForm_ = new QComboBox;
  parameterForm_->addItem(tr("lumped (Table 2.2)"), QStringLiteral("lumped"));
  parameterForm_->addItem(tr("physical (Table 2.1)"), QStringLiteral("physical"));
  parameterForm_->setToolTip(tr("robot.parameter_form (the 2-link arm only)"));
  form->addRow(tr("2-link form"), parameterForm_);
  robotParameters_ = makeLine("robotParameters", tr("e.g. alpha=22.2, v1=1.5"),
                              tr("robot.parameters (the 2-link arm only): lumped α β ε e1 e2 g v1 v2 p1 p2 l1 l2 as "
                                 "alpha, beta, epsilon, …; physical m1 m2 l1 l2 lc1 lc2 I1 I2 v1 v2 p1 p2 g"));
  form->addRow(tr("2-link parameters"), robotParameters_);
  return page;
}

QStringList ScenarioEditor::tabNames() { return {"run", "trajectory", "perturbations", "settings", "estimator"}; }

bool ScenarioEditor::showTab(const QString& name) {
  const qsizetype index = tabNames().indexOf(name.toLower());
  if (index < 0 || index >= tabs_->count()) return false;
  tabs_->setCurrentIndex(static_cast<int>(index));
  return true;
}

QWidget* ScenarioEditor::buildEstimatorTab() {
  // Issue 15 item 1: the estimator between the noisy encoders and the controller, and its noise settings
  // (docs/estimation.md). Each field is enabled for the kinds that read it, as the scenario parser accepts it.
  QFormLayout* form = nullptr;
  QWidget* page = formPage(form);
  estimatorKind_ = new QComboBox;
  estimatorKind_->setObjectName("estimatorKind");
  const std::map<std::string, QString> described = {
      {"none", tr("none (the controller sees the measurement)")},
      {"kalman", tr("Kalman filter, joint-wise kinematic model")},
      {"ekf", tr("extended Kalman filter, nominal dynamics")},
      {"high_gain", tr("high-gain observer")},
      {"sliding_mode", tr("sliding-mode observer")}};
  for (const std::string& kind : estimatorKinds()) {
    const auto text = described.find(kind);
    estimatorKind_->addItem(text == described.end() ? QString::fromStdString(kind) : text->second,
                            QString::fromStdString(kind));
  }
  estimatorKind_->setToolTip(tr("estimator.kind: what turns the measured (noisy) q into the q̂, q̂̇ the controller uses"));
  connect(estimatorKind_, &QComboBox::currentIndexChanged, this, &ScenarioEditor::showKindPages);
  form->addRow(tr("Estimator"), estimatorKind_);
  estimatorModel_ = new QComboBox;
  estimatorModel_->setObjectName("estimatorModel");
  estimatorModel_->addItem(tr("constant velocity"), QStringLiteral("constant_velocity"));
  estimatorModel_->addItem(tr("constant acceleration"), QStringLiteral("constant_acceleration"));
  estimatorModel_->setToolTip(tr("estimator.model (kalman): the per-joint kinematic model"));
  connect(estimatorModel_, &QComboBox::currentIndexChanged, this, &ScenarioEditor::showKindPages);
  form->addRow(tr("Model"), estimatorModel_);
  measurementStd_ = makeLine("measurementStd", "0.01",
                             tr("estimator.measurement_std: σ_v of the position measurement, rad (R = σ_v² I); "
                                "uniform noise of amplitude a has σ = a/√3"));
  form->addRow(tr("Measurement σ_v"), measurementStd_);
  processNoise_ = makeLine("processNoise", "1",
                           tr("estimator.process_noise: spectral density of the white acceleration (kalman constant "
                              "velocity, ekf; rad²/s³) or jerk (constant acceleration; rad²/s⁵) noise"));
  form->addRow(tr("Process noise q"), processNoise_);
  initialPositionStd_ = makeLine("initialPositionStd", "0.01", tr("estimator.initial_std.position: √P₀ of q, rad"));
  // Words, not q̇ / q̈: the combining dots do not show in the form font (three rows read "Initial σ of q").
  form->addRow(tr("Initial σ, position"), initialPositionStd_);
  initialVelocityStd_ = makeLine("initialVelocityStd", "1", tr("estimator.initial_std.velocity: √P₀ of q̇, rad/s"));
  form->addRow(tr("Initial σ, velocity"), initialVelocityStd_);
  initialAccelerationStd_ = makeLine("initialAccelerationStd", "10",
                                     tr("estimator.initial_std.acceleration: √P₀ of q̈, rad/s² (constant acceleration)"));
  form->addRow(tr("Initial σ, acceleration"), initialAccelerationStd_);
  jacobianEvery_ = new QSpinBox;
  jacobianEvery_->setObjectName("jacobianEvery");
  jacobianEvery_->setRange(1, 1000000);
  jacobianEvery_->setToolTip(tr("estimator.jacobian_every (ekf): re-linearise every this many updates (1: every one)"));
  form->addRow(tr("Jacobian every"), jacobianEvery_);
  observerEpsilon_ = makeLine("observerEpsilon", "0.05",
                              tr("estimator.epsilon (high_gain): ε in s; the observer's poles are at −1/ε for α = (2, 1)"));
  form->addRow(tr("ε [s]"), observerEpsilon_);
  observerAlpha_ = makeLine("observerAlpha", "2, 1", tr("estimator.alpha (high_gain): α₁, α₂ of s² + α₁ s + α₂, both > 0"));
  form->addRow(tr("α₁, α₂"), observerAlpha_);
  accelerationBound_ = makeLine("accelerationBound", "25",
                                tr("estimator.acceleration_bound (sliding_mode): L ≥ |q̈| in rad/s², for which the "
                                   "super-twisting observer is exact"));
  form->addRow(tr("L [rad/s²]"), accelerationBound_);
  slidingLambda_ = makeLine("slidingLambda", "1.5, 1.1",
                            tr("estimator.lambda (sliding_mode): λ₁, λ₀ (gains λ₁√L and λ₀L; Levant's 1.5, 1.1)"));
  form->addRow(tr("λ₁, λ₀"), slidingLambda_);
  return page;
}

void ScenarioEditor::showKindPages() {
  const QString trajectory = trajectoryCombo_->currentData().toString();
  trajectoryPages_->setCurrentIndex(trajectory == "setpoint" ? 1 : trajectory == "sines" ? 2 : trajectory == "expression" ? 3 : 0);
  const QString disturbance = disturbanceCombo_->currentData().toString();
  disturbancePages_->setCurrentIndex(disturbance == "sine" ? 1 : disturbance == "expression" ? 2 : 0);
  initialPosition_->setEnabled(initialKind_->currentData().toString() == "rest");
  // The estimator fields the chosen kind reads (the parser refuses the others by name).
  const QString estimator = estimatorKind_->currentData().toString();
  const bool kalman = estimator == "kalman", filter = kalman || estimator == "ekf";
  estimatorModel_->setEnabled(kalman);
  for (QWidget* field : std::initializer_list<QWidget*>{measurementStd_, processNoise_, initialPositionStd_, initialVelocityStd_})
    field->setEnabled(filter);
  initialAccelerationStd_->setEnabled(kalman && estimatorModel_->currentData().toString() == "constant_acceleration");
  jacobianEvery_->setEnabled(estimator == "ekf");
  observerEpsilon_->setEnabled(estimator == "high_gain");
  observerAlpha_->setEnabled(estimator == "high_gain");
  accelerationBound_->setEnabled(estimator == "sliding_mode");
  slidingLambda_->setEnabled(estimator == "sliding_mode");
}

void ScenarioEditor::showScenario(const Scenario& s) {
  shown_ = s;
  const QSignalBlocker blockThis(this);
  std::vector<QSignalBlocker> blocks;
  for (QWidget* field : findChildren<QWidget*>()) blocks.emplace_back(field);
  selectKey(robotCombo_, s.robot.kind);
  for (int i = 0; i < controllerList_->count(); ++i) {
    QListWidgetItem* item = controllerList_->item(i);
    const std::string kind = item->data(Qt::UserRole).toString().toStdString();
    const bool used = std::any_of(s.controllers.begin(), s.controllers.end(), [&](const ControllerSpec& c) { return c.kind == kind; });
    item->setCheckState(used ? Qt::Checked : Qt::Unchecked);
  }
  duration_->setValue(s.simulation.duration);
  selectKey(trajectoryCombo_, s.trajectory.kind);
  setpoint_->setText(listText(s.trajectory.setpoint));
  sineOffset_->setText(listText(s.trajectory.offset));
  sineAmplitude_->setText(listText(s.trajectory.amplitude));
  sineFrequency_->setText(listText(s.trajectory.frequency));
  sinePhase_->setText(listText(s.trajectory.phase));
  trajectoryExpressions_->setText(joined(s.trajectory.expressions));
  selectKey(initialKind_, s.initialCondition.kind);
  initialPosition_->setText(listText(s.initialCondition.position));
  const PerturbationSpec& p = s.perturbations;
  selectKey(disturbanceCombo_, p.disturbance.kind);
  QStringList terms;
  for (const StagedSineTerm& t : p.disturbance.terms)
    terms << QStringLiteral("%1 %2 %3 %4").arg(exact(t.amplitude), exact(t.frequency), exact(t.phase), exact(t.startTime));
  disturbanceTerms_->setText(terms.join("; "));
  disturbanceExpressions_->setText(joined(p.disturbance.expressions));
  massPercent_->setValue(p.uncertainty.massPercent);
  linkMassPercent_->setText(listText(p.uncertainty.linkMassPercent));
  viscousPercent_->setValue(p.uncertainty.viscousPercent);
  coulombPercent_->setValue(p.uncertainty.coulombPercent);
  payloadMass_->setValue(p.payloadMass);
  payloadTime_->setValue(p.payloadTime);
  positionNoise_->setValue(p.positionNoise);
  velocityNoise_->setValue(p.velocityNoise);
  gravity_->setChecked(s.robot.gravity);
  const SimulatorConfig& c = s.simulation;
  selectKey(integrator_, integratorKey(c.scheme));
  step_->setText(exact(c.step));
  selectKey(controllerMode_, c.controllerMode == ControllerMode::Continuous ? "continuous" : "sampled");
  controlPeriod_->setText(exact(c.controlPeriod));
  relativeTolerance_->setText(exact(c.relativeTolerance));
  absoluteTolerance_->setText(exact(c.absoluteTolerance));
  minimumStep_->setText(exact(c.minimumStep));
  stateBound_->setText(exact(c.stateBound));
  recordEvery_->setValue(c.recordEvery);
  settlingTime_->setText(exact(s.metrics.settlingTime));
  errorTolerance_->setText(exact(s.metrics.errorTolerance));
  seed_->setText(QString::number(s.seed));
  name_->setText(QString::fromStdString(s.name));
  description_->setText(QString::fromStdString(s.description));
  selectKey(parameterForm_, s.robot.parameterForm);
  QStringList parameters;
  for (const auto& [key, value] : s.robot.parameters) parameters << QStringLiteral("%1=%2").arg(QString::fromStdString(key), exact(value));
  robotParameters_->setText(parameters.join(", "));
  presetDescription_->setText(QString::fromStdString(s.description));
  // The preset the scenario came from (by its name), or the "choose" entry: opened with --preset or from a file, the
  // combo names what is shown instead of inviting a choice already made.
  const int presetIndex = presetCombo_->findData(QString::fromStdString(s.name));
  presetCombo_->setCurrentIndex(presetIndex > 0 ? presetIndex : 0);
  const EstimatorSpec& e = s.estimator;
  selectKey(estimatorKind_, e.kind);
  selectKey(estimatorModel_, e.model);
  measurementStd_->setText(exact(e.measurementStd));
  processNoise_->setText(exact(e.processNoise));
  initialPositionStd_->setText(exact(e.initialPositionStd));
  initialVelocityStd_->setText(exact(e.initialVelocityStd));
  initialAccelerationStd_->setText(exact(e.initialAccelerationStd));
  jacobianEvery_->setValue(e.jacobianEvery);
  observerEpsilon_->setText(exact(e.epsilon));
  observerAlpha_->setText(listText({e.alpha1, e.alpha2}));
  accelerationBound_->setText(exact(e.accelerationBound));
  slidingLambda_->setText(listText({e.lambda1, e.lambda0}));
  blocks.clear();
  showKindPages();
  validate();
}

Scenario ScenarioEditor::edited(const Scenario& base) const {
  Scenario s;
  s.name = name_->text().toStdString();
  s.description = description_->text().toStdString();
  s.robot.kind = robotCombo_->currentData().toString().toStdString();
  s.robot.gravity = gravity_->isChecked();
  s.robot.parameterForm = parameterForm_->currentData().toString().toStdString();
  for (const QString& pair : robotParameters_->text().split(QRegularExpression("[,\\s]+"), Qt::SkipEmptyParts)) {
    const QStringList keyValue = pair.split('=');
    bool ok = keyValue.size() == 2;
    const double value = ok ? keyValue[1].toDouble(&ok) : 0.0;
    if (!ok) throw InputError("robot.parameters: \"" + pair.toStdString() + "\" is not name=value");
    s.robot.parameters[keyValue[0].trimmed().toStdString()] = value;
  }
  // The base's runs of every kind still ticked, in its order with their labels and gains (a scenario may compare
  // two runs of one kind), then the newly ticked kinds with their defaults.
  std::vector<std::string> ticked;
  for (int i = 0; i < controllerList_->count(); ++i)
    if (controllerList_->item(i)->checkState() == Qt::Checked)
      ticked.push_back(controllerList_->item(i)->data(Qt::UserRole).toString().toStdString());
  s.controllers.clear();
  for (const ControllerSpec& spec : base.controllers)
    if (std::find(ticked.begin(), ticked.end(), spec.kind) != ticked.end()) s.controllers.push_back(spec);
  for (const std::string& kind : ticked)
    if (std::none_of(base.controllers.begin(), base.controllers.end(), [&](const ControllerSpec& c) { return c.kind == kind; })) {
      ControllerSpec spec;
      spec.kind = kind;
      s.controllers.push_back(spec);
    }
  s.trajectory.kind = trajectoryCombo_->currentData().toString().toStdString();
  if (s.trajectory.kind == "setpoint") s.trajectory.setpoint = numbers(setpoint_, tr("set-point"));
  if (s.trajectory.kind == "sines") {
    s.trajectory.offset = numbers(sineOffset_, tr("sine offset"));
    s.trajectory.amplitude = numbers(sineAmplitude_, tr("sine amplitude"));
    s.trajectory.frequency = numbers(sineFrequency_, tr("sine frequency"));
    s.trajectory.phase = numbers(sinePhase_, tr("sine phase"));
  }
  if (s.trajectory.kind == "expression") s.trajectory.expressions = expressions(trajectoryExpressions_, tr("trajectory expression"));
  s.initialCondition.kind = initialKind_->currentData().toString().toStdString();
  s.initialCondition.position = numbers(initialPosition_, tr("q(0)"));
  PerturbationSpec& p = s.perturbations;
  p.disturbance.kind = disturbanceCombo_->currentData().toString().toStdString();
  if (p.disturbance.kind == "sine") p.disturbance.terms = sineTerms(disturbanceTerms_);
  if (p.disturbance.kind == "expression") p.disturbance.expressions = expressions(disturbanceExpressions_, tr("disturbance expression"));
  p.uncertainty.massPercent = massPercent_->value();
  p.uncertainty.linkMassPercent = numbers(linkMassPercent_, tr("per-link mass %"));
  p.uncertainty.viscousPercent = viscousPercent_->value();
  p.uncertainty.coulombPercent = coulombPercent_->value();
  p.payloadMass = payloadMass_->value();
  p.payloadTime = payloadTime_->value();
  p.positionNoise = positionNoise_->value();
  p.velocityNoise = velocityNoise_->value();
  SimulatorConfig& c = s.simulation;
  c.scheme = integratorFromKey(integrator_->currentData().toString().toStdString()).value_or(c.scheme);
  c.step = number(step_, tr("step"));
  c.duration = duration_->value();
  c.controllerMode = controllerMode_->currentData().toString() == "continuous" ? ControllerMode::Continuous : ControllerMode::Sampled;
  c.controlPeriod = number(controlPeriod_, tr("control period"));
  c.relativeTolerance = number(relativeTolerance_, tr("relative tolerance"));
  c.absoluteTolerance = number(absoluteTolerance_, tr("absolute tolerance"));
  c.minimumStep = number(minimumStep_, tr("minimum step"));
  c.stateBound = number(stateBound_, tr("state bound"));
  c.recordEvery = recordEvery_->value();
  s.metrics.settlingTime = number(settlingTime_, tr("settling time"));
  s.metrics.errorTolerance = number(errorTolerance_, tr("error tolerance"));
  bool ok = false;
  s.seed = seed_->text().trimmed().toULongLong(&ok);
  if (!ok) throw InputError("seed: \"" + seed_->text().toStdString() + "\" is not a non-negative integer");
  // Every field is read whatever the kind (a field of another kind keeps its value for when the kind comes back);
  // the scenario writes and checks only the chosen kind's (serializeScenario, parseEstimator).
  EstimatorSpec& e = s.estimator;
  e.kind = estimatorKind_->currentData().toString().toStdString();
  e.model = estimatorModel_->currentData().toString().toStdString();
  e.measurementStd = number(measurementStd_, tr("estimator measurement σ_v"));
  e.processNoise = number(processNoise_, tr("estimator process noise"));
  e.initialPositionStd = number(initialPositionStd_, tr("estimator initial σ of q"));
  e.initialVelocityStd = number(initialVelocityStd_, tr("estimator initial σ of q̇"));
  e.initialAccelerationStd = number(initialAccelerationStd_, tr("estimator initial σ of q̈"));
  e.jacobianEvery = jacobianEvery_->value();
  e.epsilon = number(observerEpsilon_, tr("observer ε"));
  const std::vector<double> alpha = numbers(observerAlpha_, tr("observer α"));
  if (alpha.size() != 2) throw InputError("observer α: give two numbers α₁, α₂ (s² + α₁ s + α₂)");
  e.alpha1 = alpha[0];
  e.alpha2 = alpha[1];
  e.accelerationBound = number(accelerationBound_, tr("observer L"));
  const std::vector<double> lambda = numbers(slidingLambda_, tr("observer λ"));
  if (lambda.size() != 2) throw InputError("observer λ: give two numbers λ₁, λ₀");
  e.lambda1 = lambda[0];
  e.lambda0 = lambda[1];
  return s;
}

void ScenarioEditor::validate() {
  // Field by field first, so the field that does not parse is the one marked; then the whole scenario, whose
  // InputError names the key (e.g. "trajectory has 2 joints but the robot has 6").
  QString problem;
  const auto check = [&](QLineEdit* line, const std::function<void()>& parse) {
    QString fieldProblem;
    if (line->isVisibleTo(this) || !line->text().isEmpty()) {
      try {
        parse();
      } catch (const std::exception& e) {
        fieldProblem = QString::fromUtf8(e.what());
      }
    }
    mark(line, fieldProblem);
    if (problem.isEmpty()) problem = fieldProblem;
  };
  check(trajectoryExpressions_, [&] { expressions(trajectoryExpressions_, tr("trajectory expression")); });
  check(disturbanceExpressions_, [&] { expressions(disturbanceExpressions_, tr("disturbance expression")); });
  check(disturbanceTerms_, [&] { sineTerms(disturbanceTerms_); });
  check(observerAlpha_, [&] {
    if (numbers(observerAlpha_, tr("observer α")).size() != 2) throw InputError("observer α: give two numbers α₁, α₂");
  });
  check(slidingLambda_, [&] {
    if (numbers(slidingLambda_, tr("observer λ")).size() != 2) throw InputError("observer λ: give two numbers λ₁, λ₀");
  });
  for (QLineEdit* line : {setpoint_, sineOffset_, sineAmplitude_, sineFrequency_, sinePhase_, initialPosition_, linkMassPercent_})
    check(line, [&] { numbers(line, line->objectName()); });
  for (QLineEdit* line : {step_, controlPeriod_, relativeTolerance_, absoluteTolerance_, minimumStep_, stateBound_,
                          settlingTime_, errorTolerance_, measurementStd_, processNoise_, initialPositionStd_,
                          initialVelocityStd_, initialAccelerationStd_, observerEpsilon_, accelerationBound_})
    check(line, [&] { number(line, line->objectName()); });
  if (problem.isEmpty()) {
    try {
      const Scenario s = edited(shown_);
      require(!s.controllers.empty(), "scenario: tick at least one controller");
      parseScenario(serializeScenario(s));  // every key checked and every run built, as from a file
    } catch (const std::exception& e) {
      problem = QString::fromUtf8(e.what());
    }
  }
  problem_ = problem;
  problemLabel_->setText(problem);
  problemLabel_->setVisible(!problem.isEmpty());
  apply_->setEnabled(problem.isEmpty());
}

}  // namespace armlab::gui
