#include "tune_tab.hpp"

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QCheckBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLegend>
#include <QMenu>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QPushButton>
#include <QScatterSeries>
#include <QSpinBox>
#include <QTabBar>
#include <QTabWidget>
#include <QTableWidget>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "armlab/ik/ik_scenario.hpp"
#include "armlab/tune/optimiser.hpp"
#include "armlab/util/atomic_file.hpp"
#include "armlab/util/error.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "factor_table.hpp"

namespace armlab::gui {

namespace {

enum Column { kTuned, kGroup, kUnit, kCurrent, kMinimum, kMaximum, kColumns };

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

QString shortNumber(double value) { return QString::number(value, 'g', 4); }

}  // namespace

TuneTab::TuneTab(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  intro_ = new QLabel;
  intro_->setWordWrap(true);
  layout->addWidget(intro_);

  auto* form = new QFormLayout;
  targetChoice_ = new QComboBox;
  targetChoice_->setObjectName("tuneTarget");
  targetChoice_->addItem(tr("Window scenario"));
  targetChoice_->addItem(tr("IK scenario (IK tab)"));
  targetChoice_->setToolTip(tr("A controller of the window's scenario, or the IK tab's closed-loop scenario (its "
                               "Scenario… editor): the keys its method reads, the fuzzy membership peaks first"));
  // The target and, for the window's scenario, its controller on one row (rows are what a 1280×720 window lacks).
  auto* target = new QHBoxLayout;
  target->addWidget(targetChoice_, 1);
  controllerLabel_ = new QLabel(tr("controller"));
  target->addSpacing(12);
  target->addWidget(controllerLabel_);
  controllerChoice_ = new QComboBox;
  controllerChoice_->setObjectName("tuneController");
  target->addWidget(controllerChoice_, 1);
  form->addRow(tr("Target"), target);
  algorithmChoice_ = new QComboBox;
  algorithmChoice_->setObjectName("tuneAlgorithm");
  for (const auto& [name, description] : tune::optimiserAlgorithms()) {
    algorithmChoice_->addItem(QString::fromStdString(name));
    algorithmChoice_->setItemData(algorithmChoice_->count() - 1, QString::fromStdString(description), Qt::ToolTipRole);
  }
  // The method, the budget and the seed on one row, so that the convergence plot fits a 1280×720 window.
  auto* budget = new QHBoxLayout;
  budget->addWidget(algorithmChoice_, 1);
  budget->addSpacing(12);
  budget->addWidget(new QLabel(tr("evaluations")));
  evaluations_ = new QSpinBox;
  evaluations_->setObjectName("tuneEvaluations");
  evaluations_->setRange(1, 100000);
  evaluations_->setValue(100);
  evaluations_->setToolTip(tr("Budget: the number of runs (the start counts as the first)"));
  budget->addWidget(evaluations_);
  budget->addWidget(new QLabel(tr("seed")));
  seed_ = new QSpinBox;
  seed_->setRange(0, 1 << 30);
  seed_->setValue(1);
  seed_->setToolTip(tr("Seed of the stochastic methods: the same seed gives the same evaluations"));
  budget->addWidget(seed_);
  form->addRow(tr("Method"), budget);  // NLopt's and ArmLab's own (particle swarm, genetic)
  torqueWeight_ = new QDoubleSpinBox;
  chatteringWeight_ = new QDoubleSpinBox;
  for (QDoubleSpinBox* weight : {torqueWeight_, chatteringWeight_}) {
    weight->setRange(0, 1e6);
    weight->setDecimals(4);
    weight->setValue(0);
  }
  // Both weights on one row of short labels (a one-line formula made the tab wider than the window at 1280×720, a
  // row each pushed the convergence plot below the window's edge); the formula is the intro's and the tooltips'.
  auto* weights = new QHBoxLayout;
  firstWeightLabel_ = new QLabel;
  weights->addWidget(firstWeightLabel_);
  weights->addWidget(torqueWeight_, 1);
  weights->addSpacing(12);
  weights->addWidget(new QLabel(tr("chattering w_c")));
  weights->addWidget(chatteringWeight_, 1);
  form->addRow(tr("Cost weights"), weights);
  layout->addLayout(form);

  parameterTable_ = new QTableWidget(0, kColumns);
  parameterTable_->setObjectName("tuneParameters");
  parameterTable_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  parameterTable_->horizontalHeader()->setStretchLastSection(true);
  parameterTable_->verticalHeader()->hide();
  parameterTable_->setMinimumHeight(120);

  // "Robust over draws": the spec's optional "robust" object (docs/tuning.md). Off, only its check box shows (the tab
  // is then as it was, a row taller); on, a row of settings below it and the factors as the tables' second page.
  // A check box over the settings row rather than a checkable QGroupBox: off, a group box still drew its empty frame
  // under the title (flat or not, in this style).
  robustGroup_ = new QCheckBox(tr("Robust over draws"));
  robustGroup_->setObjectName("tuneRobust");
  robustGroup_->setChecked(false);
  robustGroup_->setToolTip(tr("The cost of a point is the mean or a quantile of its costs over a sweep's draws "
                              "(armlab-cli tune's \"robust\": factors, design, seed; docs/sweeps.md)"));
  layout->addWidget(robustGroup_);
  robustBody_ = new QWidget;
  auto* robustLayout = new QVBoxLayout(robustBody_);
  robustLayout->setContentsMargins(20, 0, 0, 0);  // indented under its check box
  // Prefixes and suffixes rather than labels, and the factor buttons beside the table: the tab's width and height
  // are what a 1280×720 window has least of (the fit test, WorkbenchWindow.EditorAndMiddleTabsFit…).
  auto* drawRow = new QHBoxLayout;
  drawRow->setSpacing(4);
  robustDraws_ = new QSpinBox;
  robustDraws_->setObjectName("tuneRobustDraws");
  robustDraws_->setRange(1, 100000);  // the parser's limit per evaluation
  robustDraws_->setValue(8);
  robustDraws_->setSuffix(tr(" draws"));
  robustDraws_->setToolTip(tr("Draws per evaluation (Monte-Carlo): each evaluation runs the scenario this many times"));
  drawRow->addWidget(robustDraws_);
  robustDesign_ = new QComboBox;
  robustDesign_->setObjectName("tuneRobustDesign");
  robustDesign_->addItem(tr("Monte-Carlo"), "monte_carlo");
  robustDesign_->addItem(tr("Latin hypercube"), "latin_hypercube");
  robustDesign_->addItem(tr("factorial"), "factorial");
  robustDesign_->setToolTip(tr("Factorial: every combination of the grid and list factors (the draw count is theirs)"));
  drawRow->addWidget(robustDesign_, 1);
  robustSeed_ = new QSpinBox;
  robustSeed_->setRange(0, std::numeric_limits<int>::max());
  robustSeed_->setValue(1);
  robustSeed_->setPrefix(tr("seed "));
  robustSeed_->setToolTip(tr("Seed of the draws: draw i depends on (seed, i) only, so every evaluation sees the same draws"));
  drawRow->addWidget(robustSeed_, 1);
  robustStatistic_ = new QComboBox;
  robustStatistic_->setObjectName("tuneRobustStatistic");
  robustStatistic_->addItem(tr("mean"), "mean");
  robustStatistic_->addItem(tr("quantile"), "quantile");
  robustStatistic_->setToolTip(tr("The cost of a point: the mean of its draws' costs, or their quantile at the level beside"));
  drawRow->addWidget(robustStatistic_);
  robustQuantile_ = new QDoubleSpinBox;
  robustQuantile_->setRange(0, 1);
  robustQuantile_->setDecimals(4);
  robustQuantile_->setSingleStep(0.05);
  robustQuantile_->setValue(0.9);
  robustQuantile_->setToolTip(tr("The quantile's level (type 7, as numpy's default)"));
  robustQuantile_->setEnabled(false);
  drawRow->addWidget(robustQuantile_);
  robustLayout->addLayout(drawRow);
  // The factors share the parameter table's room, as a second page of it (a tab shown while the group is on): stacked
  // below it they left the convergence plot no height at 1280×720.
  auto* factorPage = new QWidget;
  auto* factorRow = new QHBoxLayout(factorPage);
  factorRow->setContentsMargins(0, 2, 0, 0);
  factorTable_ = makeFactorTable("tuneRobustFactors");  // the Robustness tab's table (factor_table.hpp)
  factorTable_->setToolTip(tr("Factors as a sweep has them: a scenario key path, uniform / log_uniform / grid with min "
                              "and max (or a whole distribution as JSON), integer for seeds"));
  factorTable_->setMinimumHeight(84);
  factorRow->addWidget(factorTable_, 1);
  auto* factorButtons = new QVBoxLayout;
  factorButtons->setSpacing(2);
  // "Add" offers the common keys of the target as a menu (offerRobustKeys); any key path can be typed in the table.
  addFactorButton_ = new QToolButton;
  addFactorButton_->setObjectName("tuneRobustAdd");
  addFactorButton_->setText(tr("Add"));
  addFactorButton_->setPopupMode(QToolButton::InstantPopup);
  addFactorButton_->setMenu(new QMenu(addFactorButton_));
  addFactorButton_->setToolTip(tr("Adds a common factor (any key path can be typed into the table)"));
  auto* removeFactor = new QToolButton;
  removeFactor->setText(tr("Remove"));
  removeFactor->setToolTip(tr("Removes the selected factor"));
  auto* loadRobust = new QToolButton;
  loadRobust->setText(tr("Load…"));
  loadRobust->setToolTip(tr("Takes the \"robust\" object of a tuning spec file (armlab-cli tune SPEC.json)"));
  for (QToolButton* button : {addFactorButton_, removeFactor, loadRobust}) {
    button->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    factorButtons->addWidget(button);
  }
  factorButtons->addStretch(1);
  factorRow->addLayout(factorButtons);
  robustBody_->setVisible(false);
  layout->addWidget(robustBody_);
  tables_ = new QTabWidget;
  tables_->setObjectName("tuneTables");
  tables_->setDocumentMode(true);
  tables_->addTab(parameterTable_, tr("Parameters"));
  tables_->addTab(factorPage, tr("Robust factors"));
  tables_->tabBar()->setVisible(false);
  layout->addWidget(tables_);
  connect(robustGroup_, &QCheckBox::toggled, this, [this](bool on) {
    robustBody_->setVisible(on);
    // Off: the parameter table alone, as the tab had it; on: the factors a click away, shown first.
    tables_->tabBar()->setVisible(on);
    tables_->setCurrentIndex(on ? 1 : 0);
  });
  connect(robustStatistic_, &QComboBox::currentIndexChanged, this,
          [this] { robustQuantile_->setEnabled(robustStatistic_->currentData().toString() == "quantile"); });
  connect(robustDesign_, &QComboBox::currentIndexChanged, this,
          [this] { robustDraws_->setEnabled(robustDesign_->currentData().toString() != "factorial"); });
  connect(removeFactor, &QToolButton::clicked, this, [this] {
    if (factorTable_->currentRow() >= 0) factorTable_->removeRow(factorTable_->currentRow());
  });
  connect(loadRobust, &QToolButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Load robust settings from a tuning spec"), QString(),
                                                      tr("Tuning spec (*.json)"));
    if (!path.isEmpty()) loadRobustFrom(path);
  });

  auto* buttons = new QHBoxLayout;
  runButton_ = new QPushButton(tr("Tune"));
  runButton_->setObjectName("tuneRun");
  stopButton_ = new QPushButton(tr("Stop"));
  stopButton_->setEnabled(false);
  applyButton_ = new QPushButton(tr("Apply tuned gains"));
  applyButton_->setToolTip(tr("Runs the window's scenario with the tuned controller at its best gains (the others unchanged)"));
  applyButton_->setEnabled(false);
  saveButton_ = new QPushButton(tr("Save tuned scenario…"));
  saveButton_->setToolTip(tr("The tuned controller alone at its best gains: armlab-cli run reproduces the best cost"));
  saveButton_->setEnabled(false);
  saveSpecButton_ = new QPushButton(tr("Save spec…"));
  saveSpecButton_->setToolTip(tr("The tuning specification of these settings: armlab-cli tune SPEC.json runs the same tuning"));
  for (QPushButton* button : {runButton_, stopButton_, applyButton_, saveButton_, saveSpecButton_}) buttons->addWidget(button);
  buttons->addStretch(1);
  layout->addLayout(buttons);
  status_ = new QLabel(tr("Pick a controller and the gains to tune."));
  status_->setObjectName("tuneStatus");
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(status_);

  auto* chart = new QChart;
  // The legend's words are in the title: a legend row pushed the plot's foot below a 1280×720 window.
  chart->setTitle(tr("Convergence: cost of each evaluation (dots) and the best so far (line)"));
  costSeries_ = new QScatterSeries;
  costSeries_->setName(tr("evaluation"));
  costSeries_->setMarkerSize(6);
  bestSeries_ = new QLineSeries;
  bestSeries_->setName(tr("best so far"));
  chart->addSeries(costSeries_);
  chart->addSeries(bestSeries_);
  // The linear axes tick at 1-2-5 steps spaced for their labels (widgets::TimeSeriesChart::setRangeWithReadableTicks;
  // Qt's own 5 fixed ticks read 3.12, 2.8, 2.47 and 0, 7, 15, 22, 30), and label themselves to match.
  evaluationAxis_ = new QValueAxis;
  evaluationAxis_->setTitleText(tr("evaluation"));
  costAxis_ = new QLogValueAxis;
  costAxis_->setTitleText(tr("cost"));
  costAxis_->setLabelFormat("%.3g");
  // A log axis labels powers of its base only: over less than a decade (an IK tuning's 2.6 → 1.9) it would show none,
  // so such a range is drawn on a linear axis instead (showCostRange switches).
  linearCostAxis_ = new QValueAxis;
  linearCostAxis_->setTitleText(tr("cost"));
  chart->addAxis(evaluationAxis_, Qt::AlignBottom);
  chart->addAxis(costAxis_, Qt::AlignLeft);
  chart->addAxis(linearCostAxis_, Qt::AlignLeft);
  linearCostAxis_->setVisible(false);
  for (QAbstractSeries* series : std::initializer_list<QAbstractSeries*>{costSeries_, bestSeries_}) {
    series->attachAxis(evaluationAxis_);
    series->attachAxis(costAxis_);
  }
  chart->legend()->hide();
  // A new plot size gives the labels a new room: the steps again for the same ranges.
  connect(chart, &QChart::plotAreaChanged, this, [this](const QRectF& plot) {
    widgets::TimeSeriesChart::applyReadableTicks(evaluationAxis_, kEvaluationTicks, plot.width(), 1.0);
    widgets::TimeSeriesChart::applyReadableTicks(linearCostAxis_, kCostTicks, plot.height());
    widgets::TimeSeriesChart::applyReadableTicks(costAxis_, plot.height());
  });
  chartView_ = new QChartView(chart);  // built with its chart (issue 18)
  chartView_->setObjectName("tuneConvergence");
  chartView_->setRenderHint(QPainter::Antialiasing);
  // Its height is what is left (at least 200 px): a chart view's size hint follows its scene, which grows with the
  // view, and counted in the page's preferred height it made the page scroll at 1280×720 (the fit test).
  chartView_->setMinimumHeight(200);
  chartView_->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Ignored);
  layout->addWidget(chartView_, 1);

  clearPlot();

  pollTimer_ = new QTimer(this);
  pollTimer_->setInterval(100);
  connect(pollTimer_, &QTimer::timeout, this, &TuneTab::poll);
  connect(controllerChoice_, &QComboBox::currentIndexChanged, this, [this] { fillParameters(); });
  connect(targetChoice_, &QComboBox::currentIndexChanged, this, [this] {
    showTarget();
    fillParameters();
    offerRobustKeys();
  });
  showTarget();
  connect(runButton_, &QPushButton::clicked, this, [this] { run(); });
  connect(stopButton_, &QPushButton::clicked, this, [this] { stop(); });
  connect(applyButton_, &QPushButton::clicked, this, [this] {
    if (tuned_) emit applyScenario(*tuned_);
    if (bestIkScenario_) emit applyIkScenario(QString::fromStdString(*bestIkScenario_));
  });
  connect(saveButton_, &QPushButton::clicked, this, &TuneTab::saveCandidate);
  connect(saveSpecButton_, &QPushButton::clicked, this, &TuneTab::saveSpec);
  offerRobustKeys();
}

TuneTab::~TuneTab() {
  stopRequested_ = true;
  if (worker_.joinable()) worker_.join();
}

void TuneTab::setScenario(const Scenario& scenario) {
  if (busy()) return;
  scenario_ = scenario;
  const int previous = controllerChoice_->currentIndex();
  const QSignalBlocker block(controllerChoice_);
  controllerChoice_->clear();
  for (const ControllerSpec& c : scenario_.controllers)
    controllerChoice_->addItem(QString::fromStdString(c.label.empty() ? c.kind : c.label + " (" + c.kind + ")"));
  controllerChoice_->setCurrentIndex(std::clamp(previous, 0, controllerChoice_->count() - 1));
  fillParameters();
}

TuneTab::Target TuneTab::target() const { return targetChoice_->currentIndex() == 1 ? Target::Ik : Target::Window; }

void TuneTab::setTarget(Target target) { targetChoice_->setCurrentIndex(target == Target::Ik ? 1 : 0); }

void TuneTab::setIkScenario(const std::string& json) {
  if (busy()) return;
  ikScenario_ = json;
  if (target() == Target::Ik) fillParameters();
}

void TuneTab::showTarget() {
  // The words of the chosen problem: the weights' meaning and the parameter column change, the rest is shared.
  const bool ik = target() == Target::Ik;
  intro_->setText(
      ik ? tr("Tunes the IK tab's closed-loop scenario against Σ IAE (3.52)–(3.55) + w_rate Σ max|dq_j/dt| + w_c Σ "
              "chattering of dq_j/dt; each evaluation is one run (<code>armlab-cli tune</code>, \"ik\" spec).")
         : tr("Tunes one controller's gains against Σ IAE (4.102) + w_τ Σ RMS τ + w_c Σ chattering; each evaluation "
              "runs the scenario with that controller only (<code>armlab-cli tune</code>, docs/tuning.md)."));
  controllerLabel_->setVisible(!ik);
  controllerChoice_->setVisible(!ik);
  // "dq/dt", not q̇: the combining dot lands on the wrong glyph in the default fonts.
  firstWeightLabel_->setText(ik ? tr("joint rate w_rate") : tr("torque w_τ"));
  torqueWeight_->setToolTip(ik ? tr("Cost per rad/s of peak joint rate max|dq_j/dt|, summed over joints")
                               : tr("Cost per N·m of RMS torque, summed over joints"));
  chatteringWeight_->setToolTip(
      ik ? tr("Cost per rad/s of joint-rate chattering (RMS of dq_j/dt's step-to-step change), summed over joints")
         : tr("Cost per N·m of chattering (RMS of the torque's step-to-step change), summed over joints"));
  parameterTable_->setHorizontalHeaderLabels(
      {tr("Tune"), ik ? tr("IK scenario key") : tr("Gain (every joint)"), tr("Unit"), tr("Now"), tr("Min"), tr("Max")});
  applyButton_->setText(ik ? tr("Apply to the IK tab") : tr("Apply tuned gains"));
  applyButton_->setToolTip(ik ? tr("Puts the tuned IK scenario into the IK tab's editor and runs it there")
                              : tr("Runs the window's scenario with the tuned controller at its best gains (the others unchanged)"));
  saveButton_->setText(ik ? tr("Save tuned IK scenario…") : tr("Save tuned scenario…"));
  saveButton_->setToolTip(ik ? tr("The IK scenario at the best point: armlab-cli ik --scenario reproduces the best cost")
                             : tr("The tuned controller alone at its best gains: armlab-cli run reproduces the best cost"));
  tuned_.reset();
  bestCandidate_.reset();
  bestIkScenario_.reset();
  applyButton_->setEnabled(false);
  saveButton_->setEnabled(false);
}

void TuneTab::addParameterRow(const std::string& name, const std::string& unit, const std::string& description,
                              double now, double low, double high, bool tuned, const QString& nowTip) {
  const int row = parameterTable_->rowCount();
  parameterTable_->insertRow(row);
  auto* tick = new QTableWidgetItem;
  tick->setFlags(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled);
  tick->setCheckState(tuned ? Qt::Checked : Qt::Unchecked);
  parameterTable_->setItem(row, kTuned, tick);
  const auto fixed = [](const QString& text, const QString& tip) {
    auto* item = new QTableWidgetItem(text);
    item->setFlags(Qt::ItemIsEnabled);
    item->setToolTip(tip);
    return item;
  };
  const QString meaning = QString::fromStdString(description);
  parameterTable_->setItem(row, kGroup, fixed(QString::fromStdString(name), meaning));
  parameterTable_->setItem(row, kUnit, fixed(QString::fromStdString(unit), meaning));
  parameterTable_->setItem(row, kCurrent, fixed(shortNumber(now), nowTip));
  parameterTable_->setItem(row, kMinimum, new QTableWidgetItem(shortNumber(low)));
  parameterTable_->setItem(row, kMaximum, new QTableWidgetItem(shortNumber(high)));
}

void TuneTab::fillIkParameters() {
  IkScenario scenario;
  try {
    scenario = parseIkScenario(ikScenario_);
  } catch (const std::exception& error) {
    status_->setText(tr("The IK tab's scenario does not parse: %1").arg(QString::fromUtf8(error.what())));
    return;
  }
  const std::vector<tune::IkTunableValue> keys = tune::ikTunableParametersOf(scenario);
  const bool fuzzy = scenario.options.method == ClosedLoopMethod::fuzzy_pd ||
                     scenario.options.method == ClosedLoopMethod::fuzzy_pd_t2;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const std::string& name = keys[k].key.name;
    const double now = keys[k].current;
    // Ranges to start from (the spec parser checks every corner of the box and names a bad one): the membership
    // peaks over the middle of (0, 1), where a type-2 footprint of up to 0.125 fits on the whole box; λmin up to
    // the λmax in force; any other key a tenth to ten times its value.
    double low = now / 10.0, high = now * 10.0;
    if (name.rfind("fuzzy.membership.", 0) == 0) low = std::min(0.25, now), high = std::max(0.75, now);
    else if (name == "fuzzy.footprint") low = 0.0, high = std::min(now * 1.2, 0.12);
    else if (name == "damping.lambda_min") low = 0.0, high = scenario.options.dampingMax;
    else if (!(now > 0)) low = 0.0, high = 1.0;
    if (!(low < high)) low = 0.0, high = 1.0;
    // Checked to start: the fuzzy methods' three membership peaks (issue 15: "the fuzzy membership functions"),
    // any other method's first two keys.
    addParameterRow(name, keys[k].key.unit, keys[k].key.meaning, now, low, high, k < (fuzzy ? 3u : 2u),
                    tr("the IK tab's scenario's value: where the search starts"));
  }
  status_->setText(tr("IK scenario: %1 on %2; tick the keys to tune.")
                       .arg(QString::fromUtf8(toString(scenario.options.method)), QString::fromStdString(scenario.model)));
}

void TuneTab::fillParameters() {
  parameterTable_->setRowCount(0);
  if (target() == Target::Ik) {
    fillIkParameters();
    return;
  }
  const int index = controllerChoice_->currentIndex();
  if (index < 0) return;
  std::unique_ptr<Controller> controller;
  try {
    controller = std::move(buildSimulation(scenario_, index).controller);
  } catch (const std::exception& error) {
    status_->setText(tr("Cannot build the scenario: %1").arg(QString::fromUtf8(error.what())));
    return;
  }
  const ParameterSet& parameters = controller->parameters();
  std::set<std::string> seen;
  for (const ParameterSpec& spec : parameters.specs()) {
    if (!seen.insert(spec.group).second) continue;
    // One value for every joint (the group), starting from joint 1's: the CLI's "kp" rather than "kp1".
    const double now = parameters.value(spec.name);
    double low = spec.minimum, high = spec.maximum;
    if (now > 0) low = std::max(spec.minimum, now / 10.0), high = std::min(spec.maximum, now * 10.0);
    else high = std::min(spec.maximum, std::max(spec.minimum + 1.0, 100.0));
    if (!(low < high)) low = spec.minimum, high = spec.maximum;
    const int row = parameterTable_->rowCount();
    // e.g. kp and kd, c and k
    addParameterRow(spec.group, spec.unit, spec.description, now, low, high, row < 2,
                    tr("joint 1's value now: where the search starts"));
    parameterTable_->item(row, kMinimum)->setToolTip(tr("allowed: %1 … %2").arg(shortNumber(spec.minimum), shortNumber(spec.maximum)));
    parameterTable_->item(row, kMaximum)->setToolTip(parameterTable_->item(row, kMinimum)->toolTip());
  }
}

int TuneTab::rowOf(const std::string& group) const {
  for (int row = 0; row < parameterTable_->rowCount(); ++row)
    if (parameterTable_->item(row, kGroup)->text().toStdString() == group) return row;
  return -1;
}

void TuneTab::selectController(int index) { controllerChoice_->setCurrentIndex(index); }

void TuneTab::setTuned(const std::string& group, bool tuned, double minimum, double maximum) {
  const int row = rowOf(group);
  if (row < 0) return;
  parameterTable_->item(row, kTuned)->setCheckState(tuned ? Qt::Checked : Qt::Unchecked);
  parameterTable_->item(row, kMinimum)->setText(QString::number(minimum, 'g', 17));
  parameterTable_->item(row, kMaximum)->setText(QString::number(maximum, 'g', 17));
}

void TuneTab::setBudget(int evaluations, const std::string& algorithm) {
  evaluations_->setValue(evaluations);
  algorithmChoice_->setCurrentText(QString::fromStdString(algorithm));
}

void TuneTab::setChatteringWeight(double weight) { chatteringWeight_->setValue(weight); }

void TuneTab::setJointRateWeight(double weight) { torqueWeight_->setValue(weight); }

std::vector<std::string> TuneTab::offeredParameters() const {
  std::vector<std::string> names;
  for (int row = 0; row < parameterTable_->rowCount(); ++row)
    names.push_back(parameterTable_->item(row, kGroup)->text().toStdString());
  return names;
}

std::string TuneTab::parametersJson() const {
  std::string parameters;
  for (int row = 0; row < parameterTable_->rowCount(); ++row) {
    if (parameterTable_->item(row, kTuned)->checkState() != Qt::Checked) continue;
    const std::string group = parameterTable_->item(row, kGroup)->text().toStdString();
    bool lowOk = false, highOk = false;
    const double low = parameterTable_->item(row, kMinimum)->text().toDouble(&lowOk);
    const double high = parameterTable_->item(row, kMaximum)->text().toDouble(&highOk);
    require(lowOk && highOk && std::isfinite(low) && std::isfinite(high),
            "tune: the range of " + group + " must be two numbers (min, max)");
    parameters += (parameters.empty() ? "" : ",") + std::string("{\"name\":\"") + group + "\",\"min\":" + number(low) +
                  ",\"max\":" + number(high) + "}";
  }
  require(!parameters.empty(), target() == Target::Ik ? "tune: tick at least one key to tune"
                                                      : "tune: tick at least one gain to tune");
  return "[" + parameters + "]";
}

std::string TuneTab::optimiserJson() const {
  return "{\"algorithm\":\"" + algorithmChoice_->currentText().toStdString() +
         "\",\"evaluations\":" + std::to_string(evaluations_->value()) + ",\"seed\":" + std::to_string(seed_->value()) +
         "}";
}

std::string TuneTab::specJson() const {
  // The CLI's own specification, so that the window and `armlab-cli tune` accept and refuse the same settings.
  if (target() == Target::Ik)
    return "{\"name\":\"workbench\",\"ik\":{\"scenario\":" + (ikScenario_.empty() ? std::string("null") : ikScenario_) +
           "},\"parameters\":" + parametersJson() + ",\"cost\":{\"joint_rate_weight\":" + number(torqueWeight_->value()) +
           ",\"chattering_weight\":" + number(chatteringWeight_->value()) + "},\"optimiser\":" + optimiserJson() +
           robustJson() + "}";
  return "{\"name\":\"workbench\",\"base\":{\"scenario\":" + serializeScenario(scenario_) +
         "},\"controller\":" + std::to_string(controllerChoice_->currentIndex()) + ",\"parameters\":" +
         parametersJson() + ",\"cost\":{\"rms_torque_weight\":" + number(torqueWeight_->value()) +
         ",\"chattering_weight\":" + number(chatteringWeight_->value()) + "},\"optimiser\":" + optimiserJson() +
         robustJson() + "}";
}

std::string TuneTab::robustJson() const {
  if (!robustGroup_->isChecked()) return {};  // exactly the spec of a tab without the group
  // The object armlab-cli tune reads (detail::readRobust); the parser checks it, here it is only written.
  nlohmann::json robust;
  robust["factors"] = factorsJson(factorTable_);
  const QString design = robustDesign_->currentData().toString();
  if (design == "factorial")
    robust["design"] = {{"kind", "factorial"}};
  else
    robust["design"] = {{"kind", "monte_carlo"}, {"samples", robustDraws_->value()}, {"latin_hypercube", design == "latin_hypercube"}};
  robust["seed"] = robustSeed_->value();
  robust["statistic"] = robustStatistic_->currentData().toString().toStdString();
  if (robust["statistic"] == "quantile") robust["quantile"] = robustQuantile_->value();
  return ",\"robust\":" + robust.dump();
}

namespace {

/// The common factors offered for each target, with ranges to start from (the §4.6 masses ±20 %, noise amplitudes,
/// the noise seed; the IK noise levels and start): path, distribution, min, max, integer — a factor table's row.
const std::vector<QStringList>& commonFactors(TuneTab::Target target) {
  static const std::vector<QStringList> window = {
      {"perturbations.mass_percent", "uniform", "-20", "20", "no"},
      {"perturbations.viscous_percent", "uniform", "-20", "20", "no"},
      {"perturbations.coulomb_percent", "uniform", "-20", "20", "no"},
      {"perturbations.noise.position", "uniform", "0", "0.01", "no"},
      {"perturbations.noise.velocity", "uniform", "0", "0.1", "no"},
      {"seed", "uniform", "1", "2000000000", "yes"},
      {"initial_condition.position[0]", "uniform", "-0.1", "0.1", "no"}};
  static const std::vector<QStringList> ik = {
      {"noise.seed", "uniform", "1", "2000000000", "yes"}, {"noise.target", "uniform", "0", "0.01", "no"},
      {"noise.joints", "uniform", "0", "0.01", "no"},      {"q0[0]", "uniform", "0.4", "0.6", "no"},
      {"q0[1]", "uniform", "0.4", "0.6", "no"}};
  return target == TuneTab::Target::Ik ? ik : window;
}

}  // namespace

void TuneTab::offerRobustKeys() {
  const std::vector<QStringList>& offered = commonFactors(target());
  QMenu* menu = addFactorButton_->menu();
  menu->clear();
  for (const QStringList& row : offered)
    connect(menu->addAction(row[0]), &QAction::triggered, this, [this, row] { appendFactorRow(factorTable_, row); });
  // The other target's keys mean nothing here: start again from the first common factor (IK: the start q0[0], which
  // every IK scenario has; the window: the masses).
  factorTable_->setRowCount(0);
  appendFactorRow(factorTable_, offered[target() == Target::Ik ? 3 : 0]);
}

void TuneTab::setRobust(bool on) { robustGroup_->setChecked(on); }

bool TuneTab::robust() const { return robustGroup_->isChecked(); }

void TuneTab::setRobustDraws(int draws, const std::string& design, int seed) {
  robustDraws_->setValue(draws);
  robustDesign_->setCurrentIndex(std::max(0, robustDesign_->findData(QString::fromStdString(design))));
  robustSeed_->setValue(seed);
}

void TuneTab::setRobustStatistic(const std::string& statistic, double quantile) {
  robustStatistic_->setCurrentIndex(std::max(0, robustStatistic_->findData(QString::fromStdString(statistic))));
  robustQuantile_->setValue(quantile);
}

void TuneTab::clearRobustFactors() { factorTable_->setRowCount(0); }

void TuneTab::addRobustFactor(const std::string& path, const std::string& kind, double minimum, double maximum,
                              bool integer) {
  appendFactorRow(factorTable_, {QString::fromStdString(path), QString::fromStdString(kind),
                                 QString::number(minimum, 'g', 17), QString::number(maximum, 'g', 17), integer ? "yes" : "no"});
}

bool TuneTab::loadRobustFrom(const QString& specPath) {
  try {
    const nlohmann::json file = nlohmann::json::parse(readScenarioText(specPath.toStdString()), nullptr, false);
    require(!file.is_discarded() && file.is_object(), "tune: " + specPath.toStdString() + " is not a JSON object");
    require(file.contains("robust"), "tune: " + specPath.toStdString() + " has no \"robust\" object");
    // The object is checked by the CLI's parser on this tab's problem before it is taken: a refused one leaves
    // the group as it was, with the parser's message.
    nlohmann::json spec = nlohmann::json::parse(specJson());
    spec["robust"] = file.at("robust");
    // The settings as the parser read them (its defaults included: a missing seed is 1), the factors as written.
    const tune::RobustSettings parsed = target() == Target::Ik ? tune::parseIkTuneSpec(spec.dump()).robust
                                                               : tune::parseTuneSpec(spec.dump()).robust;
    const nlohmann::json& robust = file.at("robust");
    const bool factorial = parsed.draws.design == sweep::Design::Factorial;
    require(parsed.draws.seed <= static_cast<std::uint64_t>(robustSeed_->maximum()),
            "tune: robust.seed " + std::to_string(parsed.draws.seed) + " is above the seed box's " +
                std::to_string(robustSeed_->maximum()) + " (run that spec with armlab-cli tune)");
    setRobustDraws(factorial ? robustDraws_->value() : static_cast<int>(parsed.draws.samples),
                   factorial ? "factorial" : (parsed.draws.latinHypercube ? "latin_hypercube" : "monte_carlo"),
                   static_cast<int>(parsed.draws.seed));
    setRobustStatistic(parsed.statistic == tune::RobustStatistic::Quantile ? "quantile" : "mean",
                       parsed.statistic == tune::RobustStatistic::Quantile ? parsed.quantile : robustQuantile_->value());
    showFactors(factorTable_, robust.value("factors", nlohmann::json::array()));
    setRobust(true);
    status_->setText(tr("Robust settings loaded from %1.").arg(specPath));
    return true;
  } catch (const std::exception& error) {
    return refuse(error);
  }
}

bool TuneTab::refuse(const std::exception& error) {
  const QString message = QString::fromUtf8(error.what());
  status_->setText(message);
  emit failed(message);
  return false;
}

void TuneTab::saveSpec() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Save tuning spec"), QStringLiteral("tune_spec.json"),
                                                    tr("Tuning spec (*.json)"));
  if (!path.isEmpty()) saveSpecTo(path);
}

bool TuneTab::saveSpecTo(const QString& path) {
  try {
    const std::string text = specJson();
    // Only a spec the CLI accepts is written (the same refusal, with its message, as Tune's).
    if (target() == Target::Ik) tune::parseIkTuneSpec(text);
    else tune::parseTuneSpec(text);
    // Ordered: the file lists the keys as the tab wrote them; numbers round-trip (shortest exact form).
    const std::string pretty = nlohmann::ordered_json::parse(text).dump(2) + "\n";
    writeFileAtomically(path.toStdString(), [&](std::ostream& out) { out << pretty; });
    status_->setText(tr("Spec saved to %1: armlab-cli tune runs it.").arg(path));
    return true;
  } catch (const std::exception& error) {
    return refuse(error);
  }
}

bool TuneTab::run() {
  if (busy()) return false;
  // One worker for both problems: the optimiser's settings and the cost of a point.
  tune::OptimiserSettings settings;
  std::function<double(const std::vector<double>&)> cost, nominal;  // nominal: a robust run's single-run cost
  try {
    spec_.reset();
    ikSpec_.reset();
    if (target() == Target::Ik) {
      ikSpec_ = tune::parseIkTuneSpec(specJson());
      settings = ikSpec_->optimiser;
      cost = [spec = *ikSpec_](const std::vector<double>& values) { return tune::evaluateIkCost(spec, values); };
      if (ikSpec_->robust.enabled)
        nominal = [spec = *ikSpec_](const std::vector<double>& values) {
          return tune::ikScenarioCost(tune::ikCandidateScenario(spec, values), spec.weights).cost;
        };
    } else {
      spec_ = tune::parseTuneSpec(specJson());
      settings = spec_->optimiser;
      cost = [spec = *spec_](const std::vector<double>& values) { return tune::evaluateCost(spec, values); };
      if (spec_->robust.enabled)
        nominal = [spec = *spec_](const std::vector<double>& values) {
          return tune::scenarioCost(tune::candidateScenario(spec, values), spec.weights).cost;
        };
    }
  } catch (const std::exception& error) {
    return refuse(error);
  }
  settings.stopRequested = [this] { return stopRequested_.load(); };
  settings.onEvaluation = [this](const tune::Evaluation& evaluation) {
    const std::lock_guard lock(mutex_);
    recorded_.push_back(evaluation);
  };
  {
    const std::lock_guard lock(mutex_);
    recorded_.clear();
    workerError_.clear();
  }
  clearPlot();
  tuned_.reset();
  bestCandidate_.reset();
  bestCost_.reset();
  nominalBestCost_.reset();
  bestIkScenario_.reset();
  stopReason_.clear();
  showRobustCostLabels();
  stopRequested_ = false;
  workerDone_ = false;
  runButton_->setEnabled(false);
  stopButton_->setEnabled(true);
  applyButton_->setEnabled(false);
  saveButton_->setEnabled(false);
  controllerChoice_->setEnabled(false);
  targetChoice_->setEnabled(false);
  status_->setText(tr("Tuning…"));
  // The draws are read (the spec parsed) already: their settings are not edited under a run that ignores them.
  robustGroup_->setEnabled(false);
  robustBody_->setEnabled(false);
  tables_->widget(1)->setEnabled(false);
  saveSpecButton_->setEnabled(false);
  worker_ = std::thread([this, settings = std::move(settings), cost = std::move(cost), nominal = std::move(nominal)] {
    try {
      result_ = tune::minimise(cost, settings);
      // What the saved scenario runs to (the statistic is over the draws; one run is the nominal one).
      if (nominal) nominalWorker_ = nominal(result_.best);
    } catch (const std::exception& error) {
      const std::lock_guard lock(mutex_);
      workerError_ = error.what();
    }
    workerDone_ = true;
  });
  pollTimer_->start();
  return true;
}

std::vector<tune::Evaluation> TuneTab::evaluations() const {
  const std::lock_guard lock(mutex_);
  return recorded_;
}

void TuneTab::poll() {
  const bool done = workerDone_.load();  // read first: every evaluation recorded before it is then in the copy
  std::vector<tune::Evaluation> fresh;
  {
    const std::lock_guard lock(mutex_);
    fresh.assign(recorded_.begin() + static_cast<std::ptrdiff_t>(plotted_), recorded_.end());
  }
  if (!fresh.empty()) {
    plot(fresh);
    status_->setText(tr("%1 of %2 evaluations, best cost %3")
                         .arg(plotted_)
                         .arg(evaluations_->value())
                         .arg(drawn_ > 0 ? shortNumber(plottedBest_) : QStringLiteral("–")));
  }
  if (done) finish();
}

void TuneTab::clearPlot() {
  costSeries_->clear();
  bestSeries_->clear();
  plotted_ = 0;
  drawn_ = 0;
  // Before any evaluation: ten evaluations and costs 0.1 … 10, so that the empty plot has a scale to read.
  showCostRange(0.1, 10.0);
  const QRectF plot = chartView_->chart()->plotArea();
  widgets::TimeSeriesChart::setRangeWithReadableTicks(evaluationAxis_, 0, 10, kEvaluationTicks, plot.width(), 1.0);
}

void TuneTab::showRobustCostLabels() {
  // The plotted cost is the statistic over the draws when robust: the titles say which.
  QString cost = tr("cost");
  QString title = tr("Convergence: cost of each evaluation (dots) and the best so far (line)");
  if (robustGroup_->isChecked()) {
    const bool mean = robustStatistic_->currentData().toString() == "mean";
    // Short: the axis title has the plot's height, which is least with the group on ("0.9-quantile cost" was cut).
    cost = mean ? tr("mean cost") : tr("q%1 cost").arg(robustQuantile_->value());
    title = tr("Convergence over the draws: each evaluation (dots), the best so far (line)");
  }
  chartView_->chart()->setTitle(title);
  costAxis_->setTitleText(cost);
  linearCostAxis_->setTitleText(cost);
}

void TuneTab::replot(const std::vector<tune::Evaluation>& evaluations) {
  clearPlot();
  plot(evaluations);
}

void TuneTab::plot(const std::vector<tune::Evaluation>& fresh) {
  for (const tune::Evaluation& e : fresh) {
    ++plotted_;
    // The optimiser refuses a non-finite cost (optimiser.cpp), so none should come; one would be neither drawn nor
    // stretch the axes (a range reaching infinity is refused by Qt, and a NaN one poisons every later min and max).
    if (!std::isfinite(e.cost)) continue;
    // The log axis needs positive values; a cost of exactly 0 is drawn at the axis' floor.
    const double shown = std::max(e.cost, 1e-12);
    if (drawn_ == 0 || e.cost < plottedBest_) plottedBest_ = e.cost;
    plottedLow_ = drawn_ == 0 ? shown : std::min(plottedLow_, shown);
    plottedHigh_ = drawn_ == 0 ? shown : std::max(plottedHigh_, shown);
    costSeries_->append(e.iteration, shown);
    bestSeries_->append(e.iteration, std::max(plottedBest_, 1e-12));
    ++drawn_;
  }
  if (fresh.empty()) return;
  widgets::TimeSeriesChart::setRangeWithReadableTicks(evaluationAxis_, 0, std::max<double>(static_cast<double>(plotted_), 1.0) + 1.0,
                                                      kEvaluationTicks, chartView_->chart()->plotArea().width(), 1.0);
  if (drawn_ > 0) showCostRange(plottedLow_, plottedHigh_);
}

void TuneTab::showCostRange(double low, double high) {
  const bool logarithmic = high >= 10.0 * low;
  QAbstractAxis* wanted = logarithmic ? static_cast<QAbstractAxis*>(costAxis_) : linearCostAxis_;
  QAbstractAxis* unwanted = logarithmic ? static_cast<QAbstractAxis*>(linearCostAxis_) : costAxis_;
  if (!wanted->isVisible()) {
    // Attaching lays an axis out at once, with the step it has, over a range of Qt's choosing: the series' domain
    // when the axis' own span is below 1e-12 (QValueAxisPrivate::initializeDomain), as after costs of exactly 0 —
    // then a step of 5e-16 met a range of 1 (docs/gui-engineering.md, "Tick steps"). Fixed ticks (a count, not a
    // step) for that moment; the readable step comes with the range below.
    linearCostAxis_->setTickType(QValueAxis::TicksFixed);
    for (QAbstractSeries* series : std::initializer_list<QAbstractSeries*>{costSeries_, bestSeries_}) {
      series->detachAxis(unwanted);
      series->attachAxis(wanted);
    }
    unwanted->setVisible(false);
    wanted->setVisible(true);
  }
  // Capped at the largest double: a margin beyond it would be a range reaching infinity, which Qt refuses.
  constexpr double kLargest = std::numeric_limits<double>::max();
  const double pixels = chartView_->chart()->plotArea().height();
  if (logarithmic) {
    widgets::TimeSeriesChart::setRangeWithReadableTicks(costAxis_, low / 1.5, std::min(high * 1.5, kLargest), pixels);
  } else {
    const double margin = std::max(0.08 * (high - low), 1e-3 * high);
    widgets::TimeSeriesChart::setRangeWithReadableTicks(linearCostAxis_, std::max(0.0, low - margin),
                                                        std::min(high + margin, kLargest), kCostTicks, pixels);
  }
}

void TuneTab::finish() {
  pollTimer_->stop();
  worker_.join();
  runButton_->setEnabled(true);
  stopButton_->setEnabled(false);
  controllerChoice_->setEnabled(true);
  targetChoice_->setEnabled(true);
  robustGroup_->setEnabled(true);
  robustBody_->setEnabled(true);
  tables_->widget(1)->setEnabled(true);
  saveSpecButton_->setEnabled(true);
  std::string error;
  {
    const std::lock_guard lock(mutex_);
    error = workerError_;
  }
  if (!error.empty()) {
    status_->setText(QString::fromStdString(error));
    emit failed(QString::fromStdString(error));
    emit finished();
    return;
  }
  bestCost_ = result_.bestCost;
  stopReason_ = QString::fromStdString(result_.stopReason);
  if (ikSpec_) {
    bestIkScenario_ = tune::ikCandidateScenario(*ikSpec_, result_.best) + "\n";
  } else {
    bestCandidate_ = tune::candidateScenario(*spec_, result_.best);
    Scenario tuned = scenario_;
    tuned.controllers[static_cast<std::size_t>(spec_->controllerIndex)] = bestCandidate_->controllers.front();
    tuned_ = std::move(tuned);
  }
  const std::vector<tune::TunedParameter>& parameters = ikSpec_ ? ikSpec_->parameters : spec_->parameters;
  QString gains;
  for (std::size_t p = 0; p < parameters.size(); ++p)
    // The membership peaks by their last word: three full key paths wrapped the line to a third row.
    gains += QStringLiteral("%1%2 = %3%4")
                 .arg(gains.isEmpty() ? "" : ", ", QString::fromStdString(parameters[p].name).remove("fuzzy.membership."),
                      shortNumber(result_.best[p]),
                      parameters[p].unit.empty() ? QString() : " " + QString::fromStdString(parameters[p].unit));
  const double before = result_.evaluations.empty() ? 0.0 : result_.evaluations.front().cost;
  status_->setText(tr("%1 after %2 evaluations (%3): cost %4 → %5 at %6.")
                       .arg(result_.stopReason == "STOPPED" ? tr("Stopped") : tr("Done"))
                       .arg(result_.evaluations.size())
                       .arg(stopReason_, shortNumber(before), shortNumber(result_.bestCost), gains));
  const tune::RobustSettings& robust = ikSpec_ ? ikSpec_->robust : spec_->robust;
  if (robust.enabled) {
    nominalBestCost_ = nominalWorker_;
    status_->setText(status_->text() + tr(" (%1 of %2 draws; the nominal run: %3)")
                                           .arg(robust.statistic == tune::RobustStatistic::Mean
                                                    ? tr("mean")
                                                    : tr("%1-quantile").arg(robust.quantile))
                                           .arg(robust.draws.drawCount())
                                           .arg(shortNumber(*nominalBestCost_)));
  }
  applyButton_->setEnabled(true);
  saveButton_->setEnabled(true);
  emit finished();
}

void TuneTab::saveCandidate() {
  if (!bestCandidate_ && !bestIkScenario_) return;
  const bool ik = bestIkScenario_.has_value();
  const QString path = QFileDialog::getSaveFileName(this, ik ? tr("Save tuned IK scenario") : tr("Save tuned scenario"),
                                                    ik ? QStringLiteral("tuned_ik.json") : QStringLiteral("tuned.json"),
                                                    ik ? tr("IK scenario (*.json)") : tr("Scenario (*.json)"));
  if (!path.isEmpty()) saveCandidateTo(path);
}

bool TuneTab::saveCandidateTo(const QString& path) {
  try {
    require(bestCandidate_ || bestIkScenario_, "tune: nothing to save yet (no finished tuning)");
    if (bestIkScenario_)
      writeFileAtomically(path.toStdString(), [&](std::ostream& out) { out << *bestIkScenario_; });
    else
      saveScenario(*bestCandidate_, path.toStdString());  // atomic (scenario.hpp)
    status_->setText(status_->text() + tr(" Saved to %1.").arg(path));
    return true;
  } catch (const std::exception& error) {
    return refuse(error);
  }
}

}  // namespace armlab::gui
