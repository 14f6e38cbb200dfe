#include "main_window.hpp"

#include <QApplication>
#include <QChart>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QDragEnterEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QSplitter>
#include <QTableWidget>
#include <QTabWidget>
#include <QStatusBar>
#include <QToolBar>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <functional>
#include <limits>
#include <sys/resource.h>

#include "armlab/control/registry.hpp"
#include "armlab/scenario/presets.hpp"
#include "armlab/scenes/arm_scene.hpp"
#include "armlab/scenes/robot_pose.hpp"
#include "armlab/util/error.hpp"
#include "armlab/widgets/chart_style.hpp"
#include "armlab/widgets/gain_panel.hpp"
#include "armlab/widgets/metrics_panel.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "frame_profiler.hpp"
#include "ik_tab.hpp"
#include "lmi_tab.hpp"
#include "osg_view_widget.hpp"
#include "window_exports.hpp"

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

/// CPU time and context switches of the calling thread (benchmark mode: did a slow frame run, or wait?).
struct ThreadUsage {
  std::int64_t cpuNanoseconds = 0;
  long voluntarySwitches = 0, involuntarySwitches = 0;
};
ThreadUsage threadUsage() {
  ThreadUsage usage;
  timespec cpu{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu) == 0) usage.cpuNanoseconds = std::int64_t{cpu.tv_sec} * 1000000000 + cpu.tv_nsec;
  rusage self{};
  if (getrusage(RUSAGE_THREAD, &self) == 0) usage.voluntarySwitches = self.ru_nvcsw, usage.involuntarySwitches = self.ru_nivcsw;
  return usage;
}

osg::Vec3d toOsg(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d toEigen(const osg::Vec3d& p) { return {p.x(), p.y(), p.z()}; }

const char* quantityName(int quantity) {
  static const char* names[] = {"position", "error", "torque"};
  return names[quantity];
}

}  // namespace

MainWindow::MainWindow(Options options, QWidget* parent) : QMainWindow(parent), options_(options) {
  setWindowTitle(tr("ArmLab — robotic arm control workbench"));
  setAcceptDrops(true);
  runner_ = std::make_unique<SimulationRunner>([this] {
    // From the simulation thread: queue a call into the GUI thread (coalesced by the runner).
    QMetaObject::invokeMethod(this, [this] { emit dataArrived(); scheduleRedraw(); }, Qt::QueuedConnection);
  });
  redrawTimer_.setSingleShot(true);
  redrawTimer_.setTimerType(Qt::PreciseTimer);
  connect(&redrawTimer_, &QTimer::timeout, this, &MainWindow::redraw);
  sinceRedrawStart_.start();

  WindowExports::Source source;
  source.scenario = [this]() -> const Scenario& { return scenario_; };
  source.labels = [this] { return labels(); };
  source.charts = [this] { return exportableCharts(); };
  source.visitRecordings = [this](const WindowExports::RecordingVisitor& visit) { runner_->visitRecordings(visit); };
  source.simulatedTime = [this] { return simulatedTime_; };
  source.visibleTimeRange = [this](double& t0, double& t1) {
    if (const widgets::TimeSeriesChart* c = chart(ChartQuantity::Position, 0)) t0 = c->timeAxis()->min(), t1 = c->timeAxis()->max();
  };
  exports_ = new WindowExports(this, std::move(source));
  connect(exports_, &WindowExports::failed, this, &MainWindow::showError);
  connect(exports_, &WindowExports::done, this, [this](const QString& message) { statusBar()->showMessage(message, 6000); });

  buildMenus();

  auto* splitter = new QSplitter(Qt::Horizontal);
  splitter->addWidget(buildScenarioPanel());

  auto* middle = new QWidget;
  auto* middleLayout = new QVBoxLayout(middle);
  middleLayout->setContentsMargins(0, 0, 0, 0);
  errorBanner_ = new QLabel;
  errorBanner_->setObjectName("errorBanner");
  errorBanner_->setWordWrap(true);
  errorBanner_->setStyleSheet("background: #fde2e1; color: #8a1c14; padding: 6px; border: 1px solid #e0a09b;");
  errorBanner_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  errorBanner_->hide();
  middleLayout->addWidget(errorBanner_);
  middleTabs_ = new QTabWidget;
  middleTabs_->addTab(buildChartGrid(), tr("Dynamics: run, tune, compare"));
  ikTab_ = new IkTab;
  middleTabs_->addTab(ikTab_, tr("Inverse kinematics (ch. 3)"));
  connect(ikTab_, &IkTab::poseChanged, this, [this](const scenes::ChainPose& pose, double reach) {
    if (middleTabs_->currentIndex() != 1) return;
    if (reach != sceneReach_) {
      frameScene(reach);
      changeScene([](scenes::ArmScene& scene) { scene.clearTrail(); });
    }
    changeScene([pose](scenes::ArmScene& scene) {
      scene.setPose(pose, pose);
      scene.appendTrailPoint(pose.endEffector.translation());
    });
  });
  connect(ikTab_, &IkTab::failed, this, [this](const QString& message) { showError(tr("Inverse kinematics: %1").arg(message)); });
  // Drag target: the view's left drag moves the IK target on the horizontal plane through it.
  connect(ikTab_, &IkTab::dragModeChanged, this, [this] { showSceneMode(); });
  connect(ikTab_, &IkTab::dragTargetChanged, this, [this](const Eigen::Vector3d& p_WT) {
    changeScene([p_WT](scenes::ArmScene& scene) { scene.setTargetMarker(p_WT); });
    if (view3d_) view3d_->setDragTarget(toOsg(p_WT));
  });
  connect(middleTabs_, &QTabWidget::currentChanged, this, [this](int index) {
    showSceneMode();
    lastTrailTime_ = -1;
    frameScene(index == 0 ? dynamicsReach_ : sceneReach_);
    if (index == 0) updateScene();
  });
  lmiTab_ = new LmiTab;
  middleTabs_->addTab(lmiTab_, tr("LMI gains (ch. 4)"));
  connect(lmiTab_, &LmiTab::failed, this, [this](const QString& message) { showError(tr("LMI: %1").arg(message)); });
  connect(lmiTab_, &LmiTab::applyGains, this, [this](const std::vector<double>& kp, const std::vector<double>& kv) {
    if (applyLmiGains(kp, kv) > 0) {
      showTab(0);
      play();
    }
  });
  middleLayout->addWidget(middleTabs_, 1);
  splitter->addWidget(middle);

  auto* right = new QSplitter(Qt::Vertical);
  auto* sceneBox = new QWidget;
  auto* sceneLayout = new QVBoxLayout(sceneBox);
  sceneLayout->setContentsMargins(0, 0, 0, 0);
  auto* sceneBar = new QHBoxLayout;
  sceneControllerLabel_ = new QLabel(tr("3D: arm of"));
  sceneBar->addWidget(sceneControllerLabel_);
  sceneController_ = new QComboBox;
  sceneController_->setToolTip(tr("Which compared controller the 3D arm shows; the green ghost is the desired pose"));
  connect(sceneController_, &QComboBox::currentIndexChanged, this, [this] {
    changeScene([](scenes::ArmScene& scene) { scene.clearTrail(); });
    lastTrailTime_ = -1;
    updateScene();
  });
  sceneBar->addWidget(sceneController_, 1);
  sceneLayout->addLayout(sceneBar);
  if (options_.with3dView) {
    view3d_ = new OsgViewWidget;
    view3d_->setObjectName("view3d");
    connect(view3d_, &OsgViewWidget::planeDragged, this,
            [this](const osg::Vec3d& p_W) { ikTab_->setDragTarget(toEigen(p_W)); });
    sceneLayout->addWidget(view3d_, 1);
  } else {
    auto* placeholder = new QLabel(tr("3D view off (no OpenGL display)"));
    placeholder->setAlignment(Qt::AlignCenter);
    sceneLayout->addWidget(placeholder, 1);
  }
  right->addWidget(sceneBox);
  metrics_ = new widgets::MetricsPanel;
  right->addWidget(metrics_);
  right->setStretchFactor(0, 3);
  right->setStretchFactor(1, 2);
  splitter->addWidget(right);
  splitter->setStretchFactor(0, 0);
  splitter->setStretchFactor(1, 3);
  splitter->setStretchFactor(2, 2);
  splitter->setSizes({370, 800, 430});
  setCentralWidget(splitter);

  timeLabel_ = new QLabel;
  rateLabel_ = new QLabel;
  latencyLabel_ = new QLabel;
  // Each fixed to its widest text: a label whose size can change asks its layout to run again at every new text
  // (the time and rate at 10 Hz, the latency at each gain change), re-laying out and repainting the status bar.
  const auto fixToWidest = [](QLabel* label, const QString& widest) {
    label->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    label->setText(widest);
    label->setFixedSize(label->sizeHint());
    label->clear();
  };
  fixToWidest(timeLabel_, tr("t = 88888.888 s / 88888.8 s"));
  fixToWidest(rateLabel_, tr("real-time factor 888.88×"));
  fixToWidest(latencyLabel_, tr("gain → chart 88888 ms"));
  statusBar()->addPermanentWidget(latencyLabel_);
  statusBar()->addPermanentWidget(rateLabel_);
  statusBar()->addPermanentWidget(timeLabel_);

  // Opens ready to run: the thesis's 2-link arm, CTC, trajectory (4.103), no perturbation.
  Scenario start;
  start.name = "2-link arm, CTC, trajectory (4.103)";
  setScenario(start);
  rebuildRecentMenu();
  resize(1600, 960);
}

MainWindow::~MainWindow() {
  redrawTimer_.stop();
  runner_.reset();  // joins the simulation thread before the widgets go
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&Open scenario…"), QKeySequence::Open, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Open scenario"), QString(), tr("Scenario (*.json)"));
    if (!path.isEmpty()) loadScenarioFile(path);
  });
  file->addAction(tr("&Save scenario…"), QKeySequence::Save, this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Save scenario"), QString::fromStdString(scenario_.name) + ".json",
                                                      tr("Scenario (*.json)"));
    if (!path.isEmpty()) saveScenarioFile(path);
  });
  recentMenu_ = file->addMenu(tr("Recent scenarios"));
  file->addSeparator();
  exports_->addMenuActions(file);
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

  QToolBar* bar = addToolBar(tr("Run"));
  bar->setMovable(false);
  playAction_ = bar->addAction(tr("▶ Run"), this, &MainWindow::play);
  playAction_->setShortcut(Qt::Key_Space);
  pauseAction_ = bar->addAction(tr("⏸ Pause"), this, &MainWindow::pause);
  stepAction_ = bar->addAction(tr("Step"), this, &MainWindow::stepOnce);
  bar->addAction(tr("⟲ Reset"), this, &MainWindow::reset);
  bar->addSeparator();
  bar->addWidget(new QLabel(tr(" Speed ")));
  speedCombo_ = new QComboBox;
  speedCombo_->setObjectName("speed");
  for (double s : {0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0}) speedCombo_->addItem(QStringLiteral("%1×").arg(s), s);
  speedCombo_->addItem(tr("as fast as possible"), 0.0);
  speedCombo_->setCurrentIndex(4);
  connect(speedCombo_, &QComboBox::currentIndexChanged, this,
          [this] { runner_->setSpeed(speedCombo_->currentData().toDouble()); });
  bar->addWidget(speedCombo_);
  bar->addSeparator();
  followAction_ = bar->addAction(tr("Follow run"));
  followAction_->setCheckable(true);
  followAction_->setChecked(true);
  followAction_->setToolTip(tr("Charts follow the last 10 s; drag a rectangle or use the wheel to zoom, the right button to pan, double-click to follow again"));
  connect(followAction_, &QAction::toggled, this, &MainWindow::setFollowing);
  QAction* ghost = bar->addAction(tr("Ghost"));
  ghost->setCheckable(true);
  ghost->setChecked(true);
  ghost->setToolTip(tr("Show the desired pose as a translucent ghost"));
  connect(ghost, &QAction::toggled, this, [this](bool on) { changeScene([on](scenes::ArmScene& scene) { scene.setGhostVisible(on); }); });
  QAction* trail = bar->addAction(tr("Trail"));
  trail->setCheckable(true);
  trail->setChecked(true);
  connect(trail, &QAction::toggled, this, [this](bool on) { changeScene([on](scenes::ArmScene& scene) { scene.setTrailVisible(on); }); });
  bar->addAction(tr("Home view"), this, [this] { if (view3d_) view3d_->goHome(); });
}

QWidget* MainWindow::buildScenarioPanel() {
  auto* panel = new QWidget;
  auto* layout = new QVBoxLayout(panel);
  layout->setContentsMargins(4, 4, 4, 4);

  auto* scenarioBox = new QGroupBox(tr("Scenario"));
  auto* form = new QFormLayout(scenarioBox);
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
    if (name.isEmpty()) return;
    try {
      setScenario(loadPreset(name.toStdString()));
    } catch (const std::exception& e) {
      showError(QString::fromUtf8(e.what()));
    }
  });
  form->addRow(tr("Preset"), presetCombo_);
  robotCombo_ = new QComboBox;
  for (const RobotInfo& robot : robotKinds()) {
    robotCombo_->addItem(QString::fromStdString(robot.displayName), QString::fromStdString(robot.kind));
    robotCombo_->setItemData(robotCombo_->count() - 1, QString::fromStdString(robot.reference), Qt::ToolTipRole);
  }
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
  connect(apply, &QPushButton::clicked, this, [this] { setScenario(scenarioFromControls()); });
  form->addRow(apply);
  layout->addWidget(scenarioBox);

  auto* gainBox = new QGroupBox(tr("Gains (act on the running simulation)"));
  auto* gainLayout = new QVBoxLayout(gainBox);
  gainLayout->setContentsMargins(2, 2, 2, 2);
  gains_ = new widgets::GainPanel;
  gainLayout->addWidget(gains_);
  connect(gains_, &widgets::GainPanel::parameterChanged, this, [this](int controller, const QString& name, double value) {
    runner_->setParameter(controller, name.toStdString(), value);
    if (controller >= 0 && controller < static_cast<int>(scenario_.controllers.size()))
      scenario_.controllers[static_cast<std::size_t>(controller)].parameters[name.toStdString()] = {value};
  });
  layout->addWidget(gainBox, 1);

  auto* scroll = new QScrollArea;
  scroll->setWidget(panel);
  scroll->setWidgetResizable(true);
  scroll->setMinimumWidth(370);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  // Long entries (the C11 disturbance) must not widen the panel past the window's left column.
  for (QComboBox* combo : {presetCombo_, robotCombo_, trajectoryCombo_, disturbanceCombo_}) {
    combo->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    combo->setMinimumContentsLength(16);
  }
  return scroll;
}

QWidget* MainWindow::buildChartGrid() {
  chartArea_ = new QWidget;
  chartGrid_ = new QGridLayout(chartArea_);
  chartGrid_->setContentsMargins(0, 0, 0, 0);
  chartGrid_->setSpacing(2);
  return chartArea_;
}

void MainWindow::rebuildCharts() {
  for (auto& row : charts_)
    for (widgets::TimeSeriesChart* chart : row) {
      chartGrid_->removeWidget(chart);
      delete chart;
    }
  charts_.assign(3, {});
  const QStringList names = labels();
  for (int q = 0; q < 3; ++q)
    for (int j = 0; j < dof_; ++j) {
      QString title, axis;
      if (q == 0) title = tr("Joint %1 position: desired (dashed) and actual").arg(j + 1), axis = tr("q%1 [rad]").arg(j + 1);
      if (q == 1) title = tr("Joint %1 tracking error e = q_d − q").arg(j + 1), axis = tr("e%1 [rad]").arg(j + 1);
      if (q == 2) title = tr("Joint %1 torque").arg(j + 1), axis = tr("τ%1 [N·m]").arg(j + 1);
      auto* chart = new widgets::TimeSeriesChart(title, axis);
      chart->setObjectName(QStringLiteral("chart:%1:%2").arg(quantityName(q)).arg(j + 1));
      std::vector<widgets::SeriesStyle> styles;
      for (int c = 0; c < names.size(); ++c) styles.push_back({names[c], runColour(c), false, true});
      // The desired trajectory last, so its dashed line is drawn over runs that track it closely.
      if (q == 0) styles.push_back({tr("desired"), widgets::desiredColour(), true, true});
      chart->setSeries(styles);
      connect(chart, &widgets::TimeSeriesChart::userTimeRangeChanged, this, [this](double t0, double t1) {
        setFollowing(false);
        userT0_ = t0;
        userT1_ = t1;
      });
      connect(chart, &widgets::TimeSeriesChart::followingChanged, this, [this](bool on) {
        if (on) setFollowing(true);
      });
      // A new plot width (resize, wider axis labels) changes the decimation's column count: decimate again.
      connect(chart->chart(), &QChart::plotAreaChanged, this, &MainWindow::scheduleRedraw);
      // A curve hidden or shown from the legend, or the autoscale mode changed: settle and fit that chart again.
      const std::size_t index = static_cast<std::size_t>(q * dof_ + j);
      connect(chart, &widgets::TimeSeriesChart::displayChanged, this, [this, index] {
        if (index < chartStates_.size()) chartStates_[index].valid = false;
        scheduleRedraw();
      });
      charts_[static_cast<std::size_t>(q)].push_back(chart);
      chartGrid_->addWidget(chart, q, j);
    }
}

void MainWindow::setFollowing(bool following) {
  if (following_ && !following && !charts_.empty() && !charts_[0].empty()) {
    // Leaving follow mode keeps the range on screen until the user zooms or pans.
    userT0_ = charts_[0][0]->timeAxis()->min();
    userT1_ = charts_[0][0]->timeAxis()->max();
  }
  following_ = following;
  {
    const QSignalBlocker block(followAction_);
    followAction_->setChecked(following);
  }
  for (auto& row : charts_)
    for (widgets::TimeSeriesChart* chart : row) {
      const QSignalBlocker block(chart);
      chart->setFollowing(following);
    }
  scheduleRedraw();
}

widgets::TimeSeriesChart* MainWindow::chart(ChartQuantity quantity, int joint) const {
  const auto q = static_cast<std::size_t>(quantity);
  if (q >= charts_.size() || joint < 0 || joint >= static_cast<int>(charts_[q].size())) return nullptr;
  return charts_[q][static_cast<std::size_t>(joint)];
}

QStringList MainWindow::labels() const { return controllerLabels_; }

QColor MainWindow::runColour(int run) const {
  // By the controller's kind (chart_style.hpp), not its place in the list; a second run of a kind is darker.
  if (run < 0 || run >= static_cast<int>(scenario_.controllers.size())) return Qt::gray;
  const std::string& kind = scenario_.controllers[static_cast<std::size_t>(run)].kind;
  int occurrence = 0;
  for (int c = 0; c < run; ++c) occurrence += scenario_.controllers[static_cast<std::size_t>(c)].kind == kind;
  return widgets::controllerColour(kind, occurrence);
}

bool MainWindow::setScenario(const Scenario& scenario) {
  std::vector<std::unique_ptr<Simulator>> simulators;
  std::vector<std::string> labels;
  std::vector<widgets::ControllerParameters> parameters;
  try {
    require(!scenario.controllers.empty(), "scenario: no controller selected");
    for (std::size_t c = 0; c < scenario.controllers.size(); ++c) {
      auto simulator = std::make_unique<Simulator>(buildSimulation(scenario, static_cast<int>(c)));
      const Controller& controller = simulator->controller();
      std::string label = scenario.controllers[c].label.empty() ? controller.displayName() : scenario.controllers[c].label;
      // Two runs of the same kind need distinct legend entries.
      for (const std::string& existing : labels)
        if (existing == label) label += " #" + std::to_string(c + 1);
      labels.push_back(label);
      widgets::ControllerParameters p;
      p.label = QString::fromStdString(label);
      p.note = QString::fromStdString(controller.note());
      p.specs = controller.parameters().specs();
      for (int i = 0; i < controller.parameters().size(); ++i) p.values.push_back(controller.parameters().value(i));
      parameters.push_back(std::move(p));
      simulators.push_back(std::move(simulator));
    }
  } catch (const std::exception& e) {
    showError(tr("Cannot use scenario \"%1\": %2").arg(QString::fromStdString(scenario.name), QString::fromUtf8(e.what())));
    return false;
  }
  clearError();
  scenario_ = scenario;
  const DynamicsModel& plant = *simulators.front()->setup().plant;
  dof_ = plant.dof();
  linkLengths_ = plant.linkLengths();
  if (scenes::canDraw(plant)) {
    const Vector q0 = simulators.front()->position();
    dynamicsReach_ = scenes::chainReach(scenes::robotPose(plant, q0));
    frameScene(dynamicsReach_);
  }
  // The window keeps the labels itself. (The runner used to keep them, set on its thread when it took the runs:
  // read back right after load(), they could still be the previous run's, and the charts got too few curves.)
  controllerLabels_.clear();
  for (const std::string& label : labels) controllerLabels_ << QString::fromStdString(label);
  generation_ = runner_->load(std::move(simulators));
  if (lmiTab_) lmiTab_->setDof(dof_);
  histories_.assign(labels.size(), widgets::SeriesHistory(kChannelsPerJoint * dof_, std::size_t{1} << 15));
  statuses_.assign(labels.size(), SimulationStatus::Running);
  finalMetricsDone_ = false;
  awaitingChart_.clear();
  applied_.clear();
  torqueChartShownTime_.clear();
  chartStates_.clear();
  simulatedTime_ = 0;
  changeScene([](scenes::ArmScene& scene) { scene.clearTrail(); });
  lastTrailTime_ = -1;
  playing_ = false;

  rebuildCharts();
  gains_->setControllers(parameters);
  QStringList names;
  std::vector<QColor> colours;
  for (std::size_t c = 0; c < labels.size(); ++c) {
    names << QString::fromStdString(labels[c]);
    colours.push_back(runColour(static_cast<int>(c)));
  }
  metrics_->setControllers(names, colours, dof_);
  {
    const QSignalBlocker block(sceneController_);
    sceneController_->clear();
    sceneController_->addItems(names);
  }
  showScenarioInControls();
  setWindowTitle(tr("ArmLab — %1").arg(QString::fromStdString(scenario_.name)));
  setFollowing(true);
  updateRunButtons();
  return true;
}

void MainWindow::showScenarioInControls() {
  const Scenario& s = scenario_;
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

Scenario MainWindow::scenarioFromControls() const {
  Scenario s = scenario_;
  s.robot.kind = robotCombo_->currentData().toString().toStdString();
  std::vector<ControllerSpec> controllers;
  for (int i = 0; i < controllerList_->count(); ++i) {
    const QListWidgetItem* item = controllerList_->item(i);
    if (item->checkState() != Qt::Checked) continue;
    const std::string kind = item->data(Qt::UserRole).toString().toStdString();
    // Keep tuned gains of a controller that stays selected.
    auto existing = std::find_if(scenario_.controllers.begin(), scenario_.controllers.end(),
                                 [&](const ControllerSpec& c) { return c.kind == kind; });
    ControllerSpec spec = existing != scenario_.controllers.end() ? *existing : ControllerSpec{};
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

bool MainWindow::loadScenarioFile(const QString& path) {
  Scenario loaded;
  try {
    loaded = loadScenario(path.toStdString());
  } catch (const std::exception& e) {
    showError(tr("Cannot open %1: %2").arg(QDir::toNativeSeparators(path), QString::fromUtf8(e.what())));
    return false;
  }
  if (!setScenario(loaded)) return false;
  addRecentFile(path);
  statusBar()->showMessage(tr("Opened %1").arg(path), 4000);
  return true;
}

bool MainWindow::saveScenarioFile(const QString& path) {
  try {
    saveScenario(scenario_, path.toStdString());
  } catch (const std::exception& e) {
    showError(tr("Cannot save %1: %2").arg(path, QString::fromUtf8(e.what())));
    return false;
  }
  addRecentFile(path);
  statusBar()->showMessage(tr("Saved %1").arg(path), 4000);
  return true;
}

void MainWindow::addRecentFile(const QString& path) {
  QSettings settings("ArmLab", "armlab");
  QStringList recent = settings.value("recentScenarios").toStringList();
  const QString absolute = QFileInfo(path).absoluteFilePath();
  recent.removeAll(absolute);
  recent.prepend(absolute);
  while (recent.size() > 8) recent.removeLast();
  settings.setValue("recentScenarios", recent);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  recentMenu_->clear();
  const QStringList recent = QSettings("ArmLab", "armlab").value("recentScenarios").toStringList();
  for (const QString& path : recent) recentMenu_->addAction(path, this, [this, path] { loadScenarioFile(path); });
  recentMenu_->setEnabled(!recent.isEmpty());
}

void MainWindow::play() {
  runner_->setSpeed(speedCombo_->currentData().toDouble());
  runner_->play();
  playing_ = true;
  updateRunButtons();
}

void MainWindow::pause() {
  runner_->pause();
  playing_ = false;
  updateRunButtons();
}

void MainWindow::stepOnce() {
  runner_->stepOnce();
  playing_ = false;
  updateRunButtons();
}

void MainWindow::reset() { setScenario(scenario_); }

void MainWindow::setSpeed(double factor) {
  int index = speedCombo_->findData(factor);
  if (index < 0) {
    speedCombo_->addItem(factor > 0 ? QStringLiteral("%1×").arg(factor) : tr("as fast as possible"), factor);
    index = speedCombo_->count() - 1;
  }
  speedCombo_->setCurrentIndex(index);
  runner_->setSpeed(factor);
}

void MainWindow::updateRunButtons() {
  playAction_->setEnabled(!playing_);
  pauseAction_->setEnabled(playing_);
  // The IAE table's status column follows Run and Pause at once (it said "running" while paused).
  for (std::size_t c = 0; c < statuses_.size(); ++c) metrics_->setStatus(static_cast<int>(c), runStatusText(statuses_[c]));
}

QString MainWindow::runStatusText(SimulationStatus status) const {
  // A run the simulator still has going is "running" only while the runs play; stopped by Pause it is "paused".
  if (status == SimulationStatus::Running) return playing_ ? tr("running") : simulatedTime_ > 0 ? tr("paused") : tr("ready");
  return QString::fromUtf8(toString(status));
}

QString MainWindow::runStateText() const {
  // Not playing: "paused" while a run can go on, else how the runs ended (a finished run said "paused").
  if (std::any_of(statuses_.begin(), statuses_.end(), [](SimulationStatus s) { return s == SimulationStatus::Running; }))
    return simulatedTime_ > 0 ? tr("paused") : tr("ready");
  const bool allFinished = std::all_of(statuses_.begin(), statuses_.end(), [](SimulationStatus s) { return s == SimulationStatus::Finished; });
  return allFinished ? tr("finished") : tr("stopped (diverged)");
}

void MainWindow::scheduleRedraw() {
  // Coalesce to one redraw per frame period counted from the previous redraw's start (not from the data's
  // arrival, which would add the redraw's own duration to every period and cap the rate well below 60 Hz).
  // Rounded down to whole milliseconds; the timer's own latency (~0.5–1 ms) brings the period to about 16.7 ms.
  if (redrawTimer_.isActive()) return;
  const double wait = kFramePeriodMs - sinceRedrawStart_.nsecsElapsed() * 1e-6;
  redrawTimer_.start(static_cast<int>(std::clamp(std::floor(wait), 0.0, kFramePeriodMs)));
}

double MainWindow::latestTime() const {
  double t = 0;
  for (const auto& history : histories_)
    if (!history.empty()) t = std::max(t, history.lastTime());
  return t;
}

void MainWindow::redraw() {
  QElapsedTimer clock;
  clock.start();
  const bool timed = timingMode_ != TimingMode::Off;
  if (timed && frameCount_ > 0) timings_.interval.push_back(sinceRedrawStart_.nsecsElapsed() * 1e-6);
  ThreadUsage usageAtStart;
  if (timed) {
    frameDetail_ = {};
    frameDetail_.startMs = sinceTimingStart_.nsecsElapsed() * 1e-6;
    usageAtStart = threadUsage();
  }
  sinceRedrawStart_.start();
  ++frameCount_;
  Handoff handoff = runner_->take();
  if (handoff.generation != generation_) return;  // data of runs replaced since
  for (std::size_t c = 0; c < handoff.streams.size() && c < histories_.size(); ++c) {
    const ControllerStream& stream = handoff.streams[c];
    const std::size_t channels = static_cast<std::size_t>(histories_[c].channels());
    for (std::size_t i = 0; i < stream.time.size(); ++i) histories_[c].append(stream.time[i], &stream.values[i * channels]);
  }
  // The compared runs fill their histories at the same moment, and four compactions in one frame took 5–14 ms (the
  // 600 s bench's frames at t = 131 s and 524 s). So at most one history compacts per frame, a little early.
  for (widgets::SeriesHistory& history : histories_)
    if (history.compactIfAtLeast(history.capacity() - history.capacity() / 16)) break;
  simulatedTime_ = handoff.simulatedTime;
  recordingBytes_ = handoff.recordingBytes;
  spilledBytes_ = handoff.spilledBytes;
  realTimeFactor_ = handoff.realTimeFactor;
  if (playing_ != handoff.playing) {
    playing_ = handoff.playing;
    updateRunButtons();
  }
  for (const std::string& error : handoff.errors) showError(QString::fromStdString(error));
  const QStringList names = labels();
  for (std::size_t c = 0; c < handoff.status.size() && c < statuses_.size(); ++c) {
    const SimulationStatus status = handoff.status[c];
    if (status != statuses_[c] && (status == SimulationStatus::Diverged || status == SimulationStatus::Failed))
      showError(tr("%1: %2. The data recorded up to then is kept; export it from the File menu.")
                    .arg(c < static_cast<std::size_t>(names.size()) ? names[static_cast<int>(c)] : QString(),
                         QString::fromStdString(handoff.messages[c])));
    statuses_[c] = status;
    metrics_->setStatus(static_cast<int>(c), runStatusText(status));
  }
  for (AppliedParameter& applied : handoff.applied) {
    applied_.push_back(applied);
    awaitingChart_.push_back(std::move(applied));
  }
  const qint64 chartsStart = clock.nsecsElapsed();
  const int chartRebuilds = updateCharts(playing_);
  const qint64 sceneStart = clock.nsecsElapsed();
  updateScene();
  if (timed) {
    frameDetail_.chartsMs = (sceneStart - chartsStart) * 1e-6;
    frameDetail_.sceneMs = (clock.nsecsElapsed() - sceneStart) * 1e-6;
    frameDetail_.trailPoints = view3d_ ? view3d_->trailSize() : 0;
  }
  // While streaming, a frame does at most one of the periodic extras: a chart rebuild (above), the IAE table's
  // numbers, the status texts. Each costs 1–4 ms; frames with two of them went over 16 ms several times as often
  // (docs/gui.md). What yields waits a frame or two.
  bool frameBusy = playing_ && chartRebuilds > 0;
  if (!handoff.iae.empty()) {
    const qint64 iaeStart = clock.nsecsElapsed();
    metrics_->setLiveIae(handoff.iae, !frameBusy);
    const widgets::MetricsPanel::LiveIaeChange& change = metrics_->lastLiveIaeChange();
    frameBusy = frameBusy || (playing_ && change.tableChanged);
    if (timed) {
      frameDetail_.iaeMs = (clock.nsecsElapsed() - iaeStart) * 1e-6;
      frameDetail_.iaeTableChanged = change.tableChanged;
      frameDetail_.iaeAxisChanged = change.axisChanged;
      frameDetail_.iaeBarsReplaced = change.barsReplaced;
    }
  }

  // A gain change is visible once a torque chart has been redrawn with samples computed after it; the latency is
  // taken at the end of this frame (after its paint in the benchmark mode).
  std::vector<std::chrono::steady_clock::time_point> shownGainChanges;
  for (auto it = awaitingChart_.begin(); it != awaitingChart_.end();) {
    const auto c = static_cast<std::size_t>(it->controller);
    if (c < torqueChartShownTime_.size() && torqueChartShownTime_[c] > it->simulatedTime) {
      shownGainChanges.push_back(it->requested);
      it = awaitingChart_.erase(it);
    } else {
      ++it;
    }
  }
  // The status texts at 10 Hz while playing (in fixed-size labels, so no relayout), in a frame without another extra.
  if (!playing_ || !sinceStatusText_.isValid() || (sinceStatusText_.elapsed() >= 100 && !frameBusy)) {
    sinceStatusText_.start();
    frameDetail_.statusTextChanged = true;
    timeLabel_->setText(tr("t = %1 s / %2 s").arg(simulatedTime_, 0, 'f', 3).arg(scenario_.simulation.duration, 0, 'f', 1));
    rateLabel_->setText(playing_ ? tr("real-time factor %1×").arg(realTimeFactor_, 0, 'f', 2) : runStateText());
  }

  const bool allStopped = !statuses_.empty() && std::none_of(statuses_.begin(), statuses_.end(), [](SimulationStatus s) {
    return s == SimulationStatus::Running;
  });
  if (allStopped && !finalMetricsDone_) computeFinalMetrics();

  const double updateMs = clock.nsecsElapsed() * 1e-6;
  if (timingMode_ != TimingMode::Off) {
    timings_.update.push_back(updateMs);
    QElapsedTimer paint;
    paint.start();
    if (profiler_) profiler_->beginFrame();
    if (timingMode_ == TimingMode::FullRepaint) {
      // The measure used before staggering: every chart, the IAE panel and the 3D view repainted in full.
      QCoreApplication::sendPostedEvents(nullptr, QEvent::MetaCall);
      chartArea_->repaint();
      metrics_->repaint();
      if (view3d_) view3d_->repaint();
    } else {
      // What the event loop does next, done now so that it is timed: the chart scenes process their changes
      // (queued calls), layouts run, and the window repaints its dirty regions and flushes them to the display.
      // Each pass can post the next stage's events, hence a few passes.
      for (int pass = 0; pass < 4; ++pass) QCoreApplication::sendPostedEvents();
    }
    if (profiler_) frameDetail_.paintParts = profiler_->endFrame();
    timings_.paint.push_back(paint.nsecsElapsed() * 1e-6);
    timings_.total.push_back(clock.nsecsElapsed() * 1e-6);
    // The render thread's last frame if it finished one since the previous GUI frame, else 0.
    if (view3d_) {
      const std::uint64_t rendered = view3d_->renderedFrames();
      timings_.scenePaint.push_back(rendered != renderedFramesSeen_ ? view3d_->lastFrameMilliseconds() : 0.0);
      renderedFramesSeen_ = rendered;
    }
    const ThreadUsage usageAtEnd = threadUsage();
    frameDetail_.threadCpuMs = (usageAtEnd.cpuNanoseconds - usageAtStart.cpuNanoseconds) * 1e-6;
    frameDetail_.voluntarySwitches = usageAtEnd.voluntarySwitches - usageAtStart.voluntarySwitches;
    frameDetail_.involuntarySwitches = usageAtEnd.involuntarySwitches - usageAtStart.involuntarySwitches;
    timings_.detail.push_back(std::move(frameDetail_));
  }
  const auto frameEnd = std::chrono::steady_clock::now();
  for (const auto& requested : shownGainChanges) {
    const double ms = std::chrono::duration<double, std::milli>(frameEnd - requested).count();
    timings_.sliderToChart.push_back(ms);
    latencyLabel_->setText(tr("gain → chart %1 ms").arg(ms, 0, 'f', 0));
  }
  emit redrawn();
}

int MainWindow::updateCharts(bool streaming) {
  const double latest = latestTime();
  double t0 = userT0_, t1 = userT1_;
  if (following_ && !charts_.empty() && !charts_[0].empty()) charts_[0][0]->visibleTimeRange(latest, t0, t1);
  std::size_t chartCount = 0;
  for (const auto& row : charts_) chartCount += row.size();
  chartStates_.resize(chartCount);
  torqueChartShownTime_.resize(histories_.size(), -1.0);
  // While streaming, at most this many charts change an axis or re-settle (a full rebuild of their curves) in one
  // frame; the others keep their previous range a few frames longer. Otherwise the follow window's step, which all
  // charts take at the same moment, would put six rebuilds into one frame.
  int rebuildsLeft = streaming ? kChartRebuildsPerFrame : std::numeric_limits<int>::max();
  int rebuilds = 0;
  // The chart whose value axis was just fitted: it settles again at once on the new axis (once).
  std::size_t refitted = std::numeric_limits<std::size_t>::max();

  std::size_t index = 0;
  for (std::size_t q = 0; q < charts_.size(); ++q)
    for (std::size_t j = 0; j < charts_[q].size(); ++j, ++index) {
      // A chart whose value axis was just fitted goes through once more (refitted), to settle on the new axis.
      for (bool again = true; again;) {
        again = false;
        widgets::TimeSeriesChart* chart = charts_[q][j];
        ChartState& state = chartStates_[index];
        const int k = q == 0 ? kPosition : q == 1 ? kError : kTorque;
        const auto channel = [&](int kind) { return kChannelsPerJoint * static_cast<int>(j) + kind; };
        // The curves in legend order: one per controller, then (positions) the desired trajectory.
        std::vector<widgets::SampleView> curves;
        for (const widgets::SeriesHistory& history : histories_) curves.push_back(history.view(channel(k)));
        if (q == 0 && !histories_.empty()) curves.push_back(histories_[0].view(channel(kDesiredPosition)));
        curves.resize(std::min<std::size_t>(curves.size(), static_cast<std::size_t>(chart->seriesCount())));

        const bool rangeDiffers = chart->timeAxis()->min() != t0 || chart->timeAxis()->max() != t1;
        const int columns = chart->plotColumns();
        // A new value axis only changes the flat tolerance of the decimation; worth a re-settle when it is off by 2×.
        const double toleranceRatio = 0.5 * chart->valuePerPixel() / std::max(1e-300, state.flatTolerance);
        const bool stale = state.t0 != chart->timeAxis()->min() || state.t1 != chart->timeAxis()->max() ||
                           state.columns != columns || !(toleranceRatio > 0.5 && toleranceRatio < 2.0);
        const double columnWidth = (chart->timeAxis()->max() - chart->timeAxis()->min()) / columns;
        const bool liveGrown = std::floor((latest - state.t0) / columnWidth) - state.splitColumn > columns / 8 + 2;
        // Settle (re-decimate the settled part, and take the new time range) when the axes moved or the live data
        // have grown past an eighth of the plot (a zoomed, non-following view of a running run); while streaming
        // only within the frame's budget, otherwise always (one consistent full picture).
        bool settle = !streaming || !state.valid || index == refitted;
        if (!settle && (rangeDiffers || stale || liveGrown) && rebuildsLeft > 0) {
          settle = true;
          --rebuildsLeft;
        }
        if (settle) ++rebuilds;
        if (settle && timingMode_ != TimingMode::Off)
          frameDetail_.settledCharts += QString::number(index) +
                                        (!state.valid ? 'i' : index == refitted ? 'v' : rangeDiffers ? 'r' : stale ? 's' : liveGrown ? 'g' : '-');
        const double c0 = settle ? t0 : chart->timeAxis()->min();
        const double c1 = settle ? t1 : chart->timeAxis()->max();
        if (settle) {
          if (rangeDiffers) {
            chart->clearPoints();  // so the range change does not re-map points about to be replaced
            chart->setTimeRange(c0, c1);
          }
          const double settledWidth = (c1 - c0) / columns;
          state.valid = true;
          state.t0 = chart->timeAxis()->min();
          state.t1 = chart->timeAxis()->max();
          state.columns = columns;
          state.flatTolerance = 0.5 * chart->valuePerPixel();
          state.splitColumn = std::clamp(static_cast<int>(std::floor((latest - c0) / settledWidth)), 0, columns);
          state.splitTime = c0 + state.splitColumn * settledWidth;
          state.settledValues.clear();
          for (std::size_t s = 0; s < curves.size(); ++s) {
            const QList<QPointF> points =
                state.splitColumn > 0 ? widgets::decimateMinMax(curves[s], c0, state.splitTime, state.splitColumn, state.flatTolerance)
                                      : QList<QPointF>();
            // The values the value axis fits (robustly: a brief spike is left off), of the curves shown.
            if (chart->curveVisible(static_cast<int>(s)))
              for (const QPointF& p : points)
                if (p.x() >= c0 && p.x() <= c1) state.settledValues.push_back(p.y());
            chart->setSettledPoints(static_cast<int>(s), points);
          }
          state.liveUntil = -1;
        }
        // The live part: from the split to the right edge, replaced only when new samples arrived.
        if (settle || latest != state.liveUntil) {
          std::vector<double> values = state.settledValues;
          const double liveStart = state.splitTime, liveEnd = state.t1;
          const int liveColumnCount = state.columns - state.splitColumn;
          for (std::size_t s = 0; s < curves.size(); ++s) {
            const QList<QPointF> points =
                liveColumnCount > 0 ? widgets::decimateMinMax(curves[s], liveStart, liveEnd, liveColumnCount, state.flatTolerance)
                                    : QList<QPointF>();
            if (chart->curveVisible(static_cast<int>(s)))
              for (const QPointF& p : points)
                if (p.x() >= state.t0 && p.x() <= state.t1) values.push_back(p.y());
            chart->setLivePoints(static_cast<int>(s), points);
          }
          double low = std::numeric_limits<double>::infinity(), high = -low;
          chart->robustRange(std::move(values), low, high);
          state.liveUntil = latest;
          // A value axis change re-maps every curve of the chart: within the frame's budget too (the curve is
          // clipped at the plot's edge for the frame or two it may wait). The curves are emptied first and settled
          // again at once for the new scale (its decimation tolerance changes with it): one rebuild, where the
          // re-map followed by the re-settle it made due later were two (a fit frame went over 16 ms 9 % of the
          // time, docs/gui.md).
          if (following_ && index != refitted && chart->valueAxisNeedsFit(low, high) && rebuildsLeft > 0) {
            if (streaming) --rebuildsLeft;
            chart->clearPoints();
            chart->fitValueAxis(low, high);
            if (timingMode_ != TimingMode::Off) frameDetail_.valueAxisFits += QString::number(index);
            refitted = index;
            again = true;  // this chart once more, settling on the new axis
            continue;
          }
        }
        if (q == static_cast<std::size_t>(ChartQuantity::Torque))
          for (std::size_t c = 0; c < histories_.size(); ++c)
            if (!histories_[c].empty()) torqueChartShownTime_[c] = histories_[c].lastTime();
      }
    }
  return rebuilds;
}

int MainWindow::applyLmiGains(const std::vector<double>& kp, const std::vector<double>& kv) {
  Scenario changed = scenario_;
  int count = 0;
  for (ControllerSpec& spec : changed.controllers) {
    if (spec.kind != "psmc" && spec.kind != "hybrid") continue;
    const std::unique_ptr<Controller> probe = makeController(spec.kind, dof_);
    if (probe->parameters().hasGroup("kp")) spec.parameters["kp"] = kp;
    if (probe->parameters().hasGroup("kv")) spec.parameters["kv"] = kv;
    ++count;
  }
  if (count == 0) {
    showError(tr("LMI gains: the scenario has no P-SMC or hybrid controller to apply them to"));
    return 0;
  }
  return setScenario(changed) ? count : 0;
}

void MainWindow::setFrameProfiler(FrameProfiler* profiler) {
  profiler_ = profiler;
  if (!profiler_) return;
  for (std::size_t q = 0; q < charts_.size(); ++q)
    for (std::size_t j = 0; j < charts_[q].size(); ++j)
      profiler_->registerWidget(charts_[q][j], QStringLiteral("chart_%1_q%2").arg(quantityName(static_cast<int>(q))).arg(j + 1));
  profiler_->registerWidget(metrics_->barChart(), "iae_bars");
  profiler_->registerWidget(metrics_->table(), "iae_table");
  profiler_->registerWidget(view3d_, "view3d");
  profiler_->registerWidget(statusBar(), "status_bar");
}

void MainWindow::showTab(int index) { middleTabs_->setCurrentIndex(index); }

void MainWindow::updateScene() {
  if (!view3d_) return;
  if (middleTabs_ && middleTabs_->currentIndex() == 1) return;  // the IK tab drives the scene itself
  const int c = sceneController_->currentIndex();
  if (c < 0 || c >= static_cast<int>(histories_.size()) || histories_[static_cast<std::size_t>(c)].empty()) return;
  if (static_cast<int>(linkLengths_.size()) != dof_) return;
  const widgets::SeriesHistory& history = histories_[static_cast<std::size_t>(c)];
  Vector q(dof_), qd(dof_);
  for (int j = 0; j < dof_; ++j) {
    q[j] = history.lastValue(kChannelsPerJoint * j + kPosition);
    qd[j] = history.lastValue(kChannelsPerJoint * j + kDesiredPosition);
  }
  const bool extendsTrail = history.lastTime() > lastTrailTime_;
  if (extendsTrail) lastTrailTime_ = history.lastTime();
  changeScene([actual = scenes::planarChainPose(linkLengths_, q), desired = scenes::planarChainPose(linkLengths_, qd),
               extendsTrail](scenes::ArmScene& scene) {
    scene.setPose(actual, desired);
    if (extendsTrail) scene.appendTrailPoint(actual.endEffector.translation());
  });
}

void MainWindow::changeScene(std::function<void(scenes::ArmScene&)> change) {
  if (view3d_) view3d_->changeScene(std::move(change));
}

void MainWindow::showSceneMode() {
  const int tab = middleTabs_->currentIndex();
  const bool dragging = tab == 1 && ikTab_->dragMode();
  sceneControllerLabel_->setText(dragging ? tr("3D: drag the target (Ctrl: height; Shift pans)")
                                 : tab == 1 ? tr("3D: inverse-kinematics replay")
                                            : tr("3D: arm of"));
  sceneController_->setVisible(tab != 1);
  const Eigen::Vector3d p_WT = ikTab_->dragTarget();
  changeScene([p_WT, dragging](scenes::ArmScene& scene) {
    scene.setTargetMarker(p_WT);
    scene.setTargetVisible(dragging);
    scene.clearTrail();
  });
  if (view3d_) view3d_->setPlaneDrag(dragging, toOsg(p_WT));
}

void MainWindow::frameScene(double reach) {
  sceneReach_ = reach;
  changeScene([reach](scenes::ArmScene& scene) { scene.setReach(reach); });
  if (!view3d_) return;
  osg::Vec3d eye, center, up;
  scenes::ArmScene::homeViewForReach(reach, eye, center, up);
  view3d_->setHome(eye, center, up);
}

void MainWindow::computeFinalMetrics() {
  finalMetricsDone_ = true;
  try {
    // One run's whole recording at a time (visitRecordings): a 10-minute comparison of four runs would otherwise
    // read ~340 MB of spilled rows back at once.
    std::vector<RunMetrics> all;
    bool complete = true;
    const MetricsOptions options = scenario_.metrics;
    runner_->visitRecordings([&](std::size_t, const Recording& recording) {
      if (recording.rowCount() < 2) complete = false;
      if (complete) all.push_back(computeMetrics(recording, options));
    });
    if (complete) metrics_->setFinalMetrics(all);
  } catch (const std::exception& e) {
    showError(tr("Metrics: %1").arg(QString::fromUtf8(e.what())));
  }
}

bool MainWindow::exportChart(ChartQuantity quantity, int joint, const QString& path, const widgets::ExportOptions& options) {
  widgets::TimeSeriesChart* view = chart(quantity, joint);
  if (!view) {
    showError(tr("Export: there is no %1 chart for joint %2").arg(quantityName(static_cast<int>(quantity))).arg(joint + 1));
    return false;
  }
  return exports_->exportChart(view, path, options);
}

std::vector<ExportableChart> MainWindow::exportableCharts() const {
  std::vector<ExportableChart> out;
  for (std::size_t q = 0; q < charts_.size(); ++q)
    for (std::size_t j = 0; j < charts_[q].size(); ++j)
      out.push_back({charts_[q][j], charts_[q][j]->chart()->title(),
                     QStringLiteral("%1_q%2").arg(quantityName(static_cast<int>(q))).arg(j + 1), QStringLiteral("dynamics")});
  if (ikTab_)
    for (widgets::TimeSeriesChart* chart : ikTab_->charts())
      out.push_back({chart, tr("IK: %1").arg(chart->chart()->title()), "ik_" + widgets::fileStem(chart->chart()->title()).replace('-', '_'),
                     QStringLiteral("inverse kinematics")});
  if (lmiTab_) out.push_back({lmiTab_->chartView(), tr("LMI: %1").arg(lmiTab_->chartView()->chart()->title()), QStringLiteral("lmi_gamma_vs_bound"), QStringLiteral("LMI")});
  return out;
}

void MainWindow::showError(const QString& message) {
  lastError_ = message;
  errorBanner_->setText(message);
  errorBanner_->show();
  statusBar()->showMessage(message, 8000);
  if (!options_.quietErrors) {
    auto* box = new QMessageBox(QMessageBox::Warning, tr("ArmLab"), message, QMessageBox::Ok, this);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();  // window-modal, returns at once: the run and the window keep going
  }
}

void MainWindow::clearError() {
  errorBanner_->hide();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  for (const QUrl& url : event->mimeData()->urls())
    if (url.isLocalFile() && url.toLocalFile().endsWith(".json", Qt::CaseInsensitive)) {
      event->acceptProposedAction();
      return;
    }
}

void MainWindow::dropEvent(QDropEvent* event) {
  for (const QUrl& url : event->mimeData()->urls())
    if (url.isLocalFile() && url.toLocalFile().endsWith(".json", Qt::CaseInsensitive)) {
      loadScenarioFile(url.toLocalFile());
      event->acceptProposedAction();
      return;
    }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  runner_->pause();
  QMainWindow::closeEvent(event);
}

}  // namespace armlab::gui
