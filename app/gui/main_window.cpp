#include "main_window.hpp"
#include "urdf_robot.hpp"
#include "tune_tab.hpp"
#include "armlab/scenes/urdf_visuals.hpp"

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
#include <QSet>
#include <QMimeData>
#include <QPushButton>
#include <QSaveFile>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QSplitter>
#include <QTableWidget>
#include <QTabWidget>
#include <QStatusBar>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <functional>
#include <limits>
#include <sys/resource.h>

#include "armlab/control/registry.hpp"
#include "armlab/scenario/presets.hpp"
#include "armlab/scenario/robot_defaults.hpp"
#include "armlab/scenes/arm_scene.hpp"
#include "armlab/scenes/robot_pose.hpp"
#include "armlab/util/error.hpp"
#include "armlab/widgets/chart_style.hpp"
#include "armlab/widgets/gain_panel.hpp"
#include "armlab/widgets/metrics_panel.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "chart_area.hpp"
#include "frame_profiler.hpp"
#include "ik_tab.hpp"
#include "robustness_tab.hpp"
#include "lmi_tab.hpp"
#include "osg_view_widget.hpp"
#include "window_exports.hpp"
#include "recording_export.hpp"
#include "run_controls.hpp"
#include "scenario_editor.hpp"

namespace armlab::gui {

namespace {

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

/// `page` in a scroll area: a tab's minimum size must not set the window's (the LMI tab's 822 px with the IK tab's
/// 649 px made the window wider than a 1280×720 screen, issue 11).
QScrollArea* scrollable(QWidget* page) {
  auto* scroll = new QScrollArea;
  scroll->setWidget(page);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  return scroll;
}

osg::Vec3d toOsg(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d toEigen(const osg::Vec3d& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

MainWindow::MainWindow(Options options, QWidget* parent)
    : QMainWindow(parent), options_(options), chartArea_(new ChartArea), charts_(chartArea_->charts()) {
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
  // The error banner: the message and a button that dismisses it (it also goes when the middle tab changes, so
  // a chart error does not stay over the IK or LMI tab; the status bar and lastError() keep the message).
  errorBox_ = new QFrame;
  errorBox_->setObjectName("errorBox");
  errorBox_->setStyleSheet("#errorBox { background: #fde2e1; border: 1px solid #e0a09b; }");
  auto* errorLayout = new QHBoxLayout(errorBox_);
  errorLayout->setContentsMargins(6, 4, 4, 4);
  errorBanner_ = new QLabel;
  errorBanner_->setObjectName("errorBanner");
  errorBanner_->setWordWrap(true);
  errorBanner_->setStyleSheet("color: #8a1c14;");
  errorBanner_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  errorLayout->addWidget(errorBanner_, 1);
  auto* dismiss = new QToolButton;
  dismiss->setObjectName("dismissError");
  dismiss->setText(tr("Dismiss"));
  dismiss->setToolTip(tr("Hide this message (the status bar keeps it for a few seconds)"));
  connect(dismiss, &QToolButton::clicked, this, &MainWindow::clearError);
  errorLayout->addWidget(dismiss, 0, Qt::AlignTop);
  errorBox_->hide();
  middleLayout->addWidget(errorBox_);
  middleTabs_ = new QTabWidget;
  middleTabs_->setObjectName("middleTabs");
  connect(chartArea_, &ChartArea::userZoomed, this, [this] { setFollowing(false); });
  connect(chartArea_, &ChartArea::followRequested, this, [this] { setFollowing(true); });
  connect(chartArea_, &ChartArea::redrawNeeded, this, &MainWindow::scheduleRedraw);
  // Short tab names: the five tabs fit the middle column of a 1280-pixel window without scroll arrows (the longer
  // names hid the Tune tab); what each tab holds is its tooltip.
  middleTabs_->setTabToolTip(middleTabs_->addTab(chartArea_, tr("Dynamics")),
                             tr("Run, tune and compare controllers on the chosen robot (chapters 4 and 5)"));
  ikTab_ = new IkTab;
  middleTabs_->setTabToolTip(middleTabs_->addTab(scrollable(ikTab_), tr("Inverse kinematics")),
                             tr("The chapter 3 experiments, IK scenarios and a target to drag in 3D"));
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
    clearError();
    showSceneMode();
    lastTrailTime_ = -1;
    frameScene(index == 0 ? dynamicsReach_ : sceneReach_);
    showRobotVisuals(index == 0);
    if (index == 0) updateScene();
  });
  lmiTab_ = new LmiTab;
  middleTabs_->setTabToolTip(middleTabs_->addTab(scrollable(lmiTab_), tr("LMI gains")),
                             tr("LMI gain synthesis for P-SMC and the hybrid law (chapter 4)"));
  connect(lmiTab_, &LmiTab::failed, this, [this](const QString& message) { showError(tr("LMI: %1").arg(message)); });
  connect(lmiTab_, &LmiTab::applyGains, this, [this](const std::vector<double>& kp, const std::vector<double>& kv) {
    if (applyLmiGains(kp, kv) > 0) {
      showTab(0);
      play();
    }
  });
  addRobustnessTab(middleTabs_);
  addTuneTab(middleTabs_);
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
    placeholder->setObjectName("view3d");
    placeholder->setAlignment(Qt::AlignCenter);
    placeholder->setMinimumSize(260, 220);  // as the view's, so that the layout is the same without OpenGL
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

  runControls_->addStatusLabels(statusBar());

  // Opens ready to run: the thesis's 2-link arm, CTC, trajectory (4.103), no perturbation.
  Scenario start;
  start.name = "2-link arm, CTC, trajectory (4.103)";
  setScenario(start);
  rebuildRecentMenu();
  // 1600×960, but never larger than the screen (it opened at 1600×960 on a 1280×720 screen, issue 11).
  const QSize available = screen() ? screen()->availableGeometry().size() : QSize(1600, 960);
  resize(initialSize(available));
}

QSize MainWindow::initialSize(const QSize& available) { return QSize(1600, 960).boundedTo(available); }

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
  file->addAction(tr("Open &robot (URDF)…"), this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Open robot"), QString(), tr("URDF (*.urdf)"));
    if (path.isEmpty()) return;
    try {
      setScenario(gui::scenarioWithUrdfRobot(scenario_, path.toStdString()));
    } catch (const std::exception& e) {
      showError(tr("Cannot open %1: %2").arg(QDir::toNativeSeparators(path), QString::fromUtf8(e.what())));
    }
  });
  recentMenu_ = file->addMenu(tr("Recent scenarios"));
  file->addSeparator();
  exports_->addMenuActions(file);
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

  runControls_ = new RunControls;
  addToolBar(runControls_);
  connect(runControls_, &RunControls::playRequested, this, &MainWindow::play);
  connect(runControls_, &RunControls::pauseRequested, this, &MainWindow::pause);
  connect(runControls_, &RunControls::stepRequested, this, &MainWindow::stepOnce);
  connect(runControls_, &RunControls::resetRequested, this, &MainWindow::reset);
  connect(runControls_, &RunControls::speedChanged, this, [this](double factor) { runner_->setSpeed(factor); });
  connect(runControls_, &RunControls::followToggled, this, &MainWindow::setFollowing);
  connect(runControls_, &RunControls::ghostToggled, this,
          [this](bool on) { changeScene([on](scenes::ArmScene& scene) { scene.setGhostVisible(on); }); });
  connect(runControls_, &RunControls::trailToggled, this,
          [this](bool on) { changeScene([on](scenes::ArmScene& scene) { scene.setTrailVisible(on); }); });
  connect(runControls_, &RunControls::homeViewRequested, this, [this] { if (view3d_) view3d_->goHome(); });
}

QWidget* MainWindow::buildScenarioPanel() {
  auto* panel = new QWidget;
  auto* layout = new QVBoxLayout(panel);
  layout->setContentsMargins(4, 4, 4, 4);
  scenarioEditor_ = new ScenarioEditor;
  connect(scenarioEditor_, &ScenarioEditor::presetChosen, this, [this](const QString& name) {
    try {
      setScenario(loadPreset(name.toStdString()));
    } catch (const std::exception& e) {
      showError(QString::fromUtf8(e.what()));
    }
  });
  connect(scenarioEditor_, &ScenarioEditor::robotChosen, this, [this](const QString& kind) {
    try {
      std::vector<std::string> dropped;
      const Scenario moved = scenarioForRobot(scenarioEditor_->edited(scenario_), kind.toStdString(), &dropped);
      if (setScenario(moved) && !dropped.empty()) {
        QStringList reasons;
        for (const std::string& reason : dropped) reasons << QString::fromStdString(reason);
        showError(tr("Not run on this robot: %1").arg(reasons.join("; ")));
      }
    } catch (const std::exception& e) {
      showError(QString::fromUtf8(e.what()));
    }
  });
  connect(scenarioEditor_, &ScenarioEditor::applyRequested, this, [this] {
    try {
      setScenario(scenarioEditor_->edited(scenario_));
    } catch (const std::exception& e) {
      showError(QString::fromUtf8(e.what()));
    }
  });
  layout->addWidget(scenarioEditor_);

  auto* gainBox = new QGroupBox(tr("Gains (act on the running simulation)"));
  auto* gainLayout = new QVBoxLayout(gainBox);
  gainLayout->setContentsMargins(2, 2, 2, 2);
  auto* semantics = new QLabel(tr("Reset restarts every run from t = 0 with the gains as set here; "
                                  "Restore defaults brings back a controller's."));
  semantics->setObjectName("resetSemantics");
  semantics->setWordWrap(true);
  semantics->setStyleSheet("color: #555;");
  gainLayout->addWidget(semantics);
  gains_ = new widgets::GainPanel;
  gainLayout->addWidget(gains_);
  connect(gains_, &widgets::GainPanel::parameterChanged, this, [this](int controller, const QString& name, double value) {
    runner_->setParameter(controller, name.toStdString(), value);
    if (controller >= 0 && controller < static_cast<int>(scenario_.controllers.size()))
      scenario_.controllers[static_cast<std::size_t>(controller)].parameters[name.toStdString()] = {value};
  });
  connect(gains_, &widgets::GainPanel::structuralParameterChanged, this,
          [this](int controller, const QString& name, double value) {
            if (controller < 0 || controller >= static_cast<int>(scenario_.controllers.size())) return;
            Scenario changed = scenario_;
            auto& parameters = changed.controllers[static_cast<std::size_t>(controller)].parameters;
            parameters[name.toStdString()] = {value};
            // A new node count replaces a scenario's free centres by evenly spaced ones (neural_controllers.hpp).
            if (name == QLatin1String("nodes")) parameters.erase("centres");
            // Queued: setScenario rebuilds the gain panel, whose spin box is still emitting this signal.
            QMetaObject::invokeMethod(this, [this, changed] { setScenario(changed); }, Qt::QueuedConnection);
          });
  layout->addWidget(gainBox, 1);

  auto* scroll = new QScrollArea;
  scroll->setWidget(panel);
  scroll->setWidgetResizable(true);
  scroll->setMinimumWidth(370);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  return scroll;
}

void MainWindow::setFollowing(bool following) {
  chartArea_->setFollowing(following);
  runControls_->setFollowChecked(following);
  scheduleRedraw();
}

widgets::TimeSeriesChart* MainWindow::chart(ChartQuantity quantity, int joint) const {
  return chartArea_->chart(quantity, joint);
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
      // A per-joint gain's unit as it reads on its joint (N/m, not N·m/rad, on the SCARA's d3).
      const std::vector<JointType> types = jointTypes(*simulator->setup().plant);
      for (ParameterSpec& spec : p.specs)
        if (spec.joint >= 0 && spec.joint < static_cast<int>(types.size()))
          spec.unit = unitForJoint(spec.unit, types[static_cast<std::size_t>(spec.joint)]);
      for (int i = 0; i < controller.parameters().size(); ++i) p.values.push_back(controller.parameters().value(i));
      // Restore defaults (and each slider's span) use the robot's defaults: scaled to its joint inertias.
      TrajectorySample start(simulator->setup().nominal->dof());
      simulator->setup().trajectory->evaluate(0.0, start);
      const auto robotDefaults = robotGains(controller.kind(), *simulator->setup().nominal, start.position);
      for (const ParameterSpec& spec : controller.parameters().specs()) {
        const auto group = robotDefaults.find(spec.group);
        p.defaults.push_back(group != robotDefaults.end() && spec.joint >= 0 ? group->second[static_cast<std::size_t>(spec.joint)]
                                                                            : spec.defaultValue);
      }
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
  drawnModel_ = scenes::canDraw(plant) ? plant.clone() : nullptr;
  // A URDF robot with visual elements is drawn from them (as `armlab-cli render` does); built here once per scenario,
  // posed on the render thread with every scene change that moves the arm.
  showRobotVisuals(false);
  robotVisuals_.reset();
  if (view3d_ && drawnModel_)
    if (const std::optional<UrdfRobot> urdf = urdfRobotOf(scenario.robot); urdf && !urdf->visuals.empty()) {
      robotVisuals_ = std::make_shared<scenes::UrdfVisuals>(*urdf);
      for (const std::string& mesh : robotVisuals_->skippedMeshes())
        showError(tr("3D view: cannot read the mesh %1 (left out)").arg(QString::fromStdString(mesh)));
    }
  if (drawnModel_) {
    // The arm at its start (and the ghost at q_d(0)) before Run, not only the pedestal.
    const Vector q0 = simulators.front()->position();
    TrajectorySample desired(dof_);
    simulators.front()->setup().trajectory->evaluate(0.0, desired);
    dynamicsReach_ = scenes::chainReach(scenes::robotPose(plant, q0));
    frameScene(dynamicsReach_);
    if (middleTabs_->currentIndex() == 0) {
      changeScene([actual = scenes::robotPose(plant, q0), ghost = scenes::robotPose(plant, desired.position),
                   visuals = robotVisuals_, q0](scenes::ArmScene& scene) {
        scene.setPose(actual, ghost);
        if (visuals) visuals->setPose(q0);
      });
      showRobotVisuals(true);
    }
  }
  const std::vector<JointType> types = jointTypes(plant);
  const std::vector<std::string> jointNameList = jointNames(plant);
  std::vector<ChartArea::Joint> joints;
  for (int j = 0; j < dof_; ++j)
    joints.push_back({j < static_cast<int>(jointNameList.size()) ? QString::fromStdString(jointNameList[static_cast<std::size_t>(j)]) : QString(),
                      types[static_cast<std::size_t>(j)] == JointType::prismatic});
  // The window keeps the labels itself. (The runner used to keep them, set on its thread when it took the runs:
  // read back right after load(), they could still be the previous run's, and the charts got too few curves.)
  controllerLabels_.clear();
  for (const std::string& label : labels) controllerLabels_ << QString::fromStdString(label);
  // Each run's controller internals, as its recording names them (the charts' pickers offer them), and its display
  // history: the joints' channels, then those internals (runChannelCount).
  std::vector<std::vector<ChartArea::Internal>> internals;
  std::vector<int> channelCounts;
  for (const auto& simulator : simulators) {
    const Recording& recording = simulator->recording();
    auto& run = internals.emplace_back();
    for (int c = recording.firstInternalColumn(); c < recording.columnCount(); ++c)
      run.push_back({QString::fromStdString(recording.column(c).name), QString::fromStdString(recording.column(c).unit)});
    channelCounts.push_back(runChannelCount(recording));
  }
  generation_ = runner_->load(std::move(simulators));
  if (lmiTab_) lmiTab_->setDof(dof_);
  histories_.clear();
  histories_.reserve(labels.size());
  for (const int channels : channelCounts) histories_.emplace_back(channels, std::size_t{1} << 15);
  statuses_.assign(labels.size(), SimulationStatus::Running);
  finalMetricsDone_ = false;
  awaitingChart_.clear();
  applied_.clear();
  simulatedTime_ = 0;
  changeScene([](scenes::ArmScene& scene) { scene.clearTrail(); });
  lastTrailTime_ = -1;
  playing_ = false;

  QStringList names;
  std::vector<QColor> colours;
  for (std::size_t c = 0; c < labels.size(); ++c) {
    names << QString::fromStdString(labels[c]);
    colours.push_back(runColour(static_cast<int>(c)));
  }
  chartArea_->rebuild(controllerLabels_, colours, joints, internals);
  gains_->setControllers(parameters);
  metrics_->setJointTypes(types);
  metrics_->setControllers(names, colours, dof_);
  {
    const QSignalBlocker block(sceneController_);
    sceneController_->clear();
    sceneController_->addItems(names);
  }
  scenarioEditor_->showScenario(scenario_);
  setWindowTitle(tr("ArmLab — %1").arg(QString::fromStdString(scenario_.name)));
  setFollowing(true);
  updateRunButtons();
  return true;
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
  runner_->setSpeed(runControls_->speed());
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

void MainWindow::reset() {
  // Reset keeps the gains as tuned (a tuning is re-run from t = 0), but not silently after a run diverged or
  // failed: the banner names the gains that differ from their defaults and how to get the defaults back.
  QStringList notes;
  for (std::size_t c = 0; c < statuses_.size(); ++c) {
    if (statuses_[c] != SimulationStatus::Diverged && statuses_[c] != SimulationStatus::Failed) continue;
    QStringList changed;
    const std::unique_ptr<Controller> probe = makeController(scenario_.controllers[c].kind, dof_);
    for (const ParameterSpec& spec : probe->parameters().specs()) {
      const QString name = QString::fromStdString(spec.name);
      const QDoubleSpinBox* spin = gains_->spinBox(static_cast<int>(c), name);
      const double fallback = gains_->defaultValue(static_cast<int>(c), name);
      if (spin && std::abs(spin->value() - fallback) > 1e-9 * std::max(1.0, std::abs(fallback)))
        changed << tr("%1 = %2 (default %3)").arg(name).arg(spin->value(), 0, 'g', 4).arg(fallback, 0, 'g', 4);
    }
    if (!changed.isEmpty())
      notes << tr("%1 %2 with %3").arg(controllerLabels_.value(static_cast<int>(c)),
                                        QString::fromUtf8(toString(statuses_[c])), changed.join(", "));
  }
  const bool ok = setScenario(scenario_);
  if (ok && !notes.isEmpty())
    showError(tr("Reset keeps the tuned gains: %1. Restore defaults on a controller's gain page brings back its "
                 "defaults.").arg(notes.join("; ")));
}

void MainWindow::setSpeed(double factor) { runControls_->setSpeed(factor); }

void MainWindow::updateRunButtons() {
  runControls_->setPlaying(playing_);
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
  const int chartRebuilds = chartArea_->drawFrom(histories_, playing_, timed ? &frameDetail_ : nullptr);
  const qint64 sceneStart = clock.nsecsElapsed();
  updateScene();
  if (timed) {
    frameDetail_.chartsMs = (sceneStart - chartsStart) * 1e-6;
    frameDetail_.sceneMs = (clock.nsecsElapsed() - sceneStart) * 1e-6;
    frameDetail_.trailPoints = view3d_ ? view3d_->trailSize() : 0;
  }
  // While streaming, a frame does at most one of the periodic extras: a chart rebuild (above), the IAE table's
  // numbers, the status texts. Each costs 1–4 ms; frames with two of them went over 16 ms several times as often
  // (docs/gui-engineering.md). What yields waits a frame or two.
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
    if (chartArea_->torqueShownTime(c) > it->simulatedTime) {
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
    runControls_->showTime(simulatedTime_, scenario_.simulation.duration);
    runControls_->showRate(playing_, realTimeFactor_, runStateText());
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
    runControls_->showLatency(ms);
  }
  emit redrawn();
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

void MainWindow::addRobustnessTab(QTabWidget* tabs) {
  // Issue 12: sweeps of the current scenario; a clicked draw becomes the window's scenario and runs.
  auto* robustness = new RobustnessTab;
  robustnessTab_ = robustness;
  // Scrolls, as the IK and LMI tabs, on a small screen.
  tabs->setTabToolTip(tabs->addTab(scrollable(robustness), tr("Robustness")),
                      tr("Sweeps: every controller on the same seeded draws of the perturbations"));
  connect(tabs, &QTabWidget::currentChanged, robustness, [this, robustness] {
    // The dynamics tab's colours: by controller identity (runColour), so a controller looks the same in both tabs.
    std::vector<QColor> colours;
    for (int c = 0; c < static_cast<int>(scenario_.controllers.size()); ++c) colours.push_back(runColour(c));
    robustness->setControllerColours(colours);
    robustness->setScenario(scenario_);
  });
  connect(robustness, &RobustnessTab::failed, this, [this](const QString& message) { showError(tr("Robustness: %1").arg(message)); });
  connect(robustness, &RobustnessTab::openDraw, this, [this](const Scenario& scenario) {
    if (!setScenario(scenario)) return;
    showTab(0);
    play();
  });
}

void MainWindow::addTuneTab(QTabWidget* tabs) {
  // Issue 15, item 4: armlab-cli tune from the window, on the current scenario; Apply runs the tuned gains.
  auto* tune = new TuneTab;
  tuneTab_ = tune;
  tabs->setTabToolTip(tabs->addTab(scrollable(tune), tr("Tune")),
                      tr("Tune a controller's gains or the IK tab's scenario against IAE"));
  connect(tabs, &QTabWidget::currentChanged, tune, [this, tune] {
    tune->setScenario(scenario_);
    tune->setIkScenario(ikTab_->scenarioText().toStdString());  // the IK target's problem
  });
  connect(tune, &TuneTab::failed, this, [this](const QString& message) { showError(tr("Tune: %1").arg(message)); });
  connect(tune, &TuneTab::applyScenario, this, [this](const Scenario& scenario) {
    if (!setScenario(scenario)) return;
    showTab(0);
    play();
  });
  connect(tune, &TuneTab::applyIkScenario, this, [this](const QString& json) {
    // The tuned IK scenario goes into the IK tab's editor and runs there (shown with its figures).
    ikTab_->setScenarioText(json);
    QString error;
    if (!ikTab_->runScenarioText(json, &error)) {
      showError(tr("Tune: %1").arg(error));
      return;
    }
    showTab(1);  // the IK tab (middleTabs_: dynamics, IK, …)
  });
}

void MainWindow::updateScene() {
  if (!view3d_) return;
  if (middleTabs_ && middleTabs_->currentIndex() == 1) return;  // the IK tab drives the scene itself
  const int c = sceneController_->currentIndex();
  if (c < 0 || c >= static_cast<int>(histories_.size()) || histories_[static_cast<std::size_t>(c)].empty()) return;
  if (!drawnModel_ || drawnModel_->dof() != dof_) return;
  const widgets::SeriesHistory& history = histories_[static_cast<std::size_t>(c)];
  Vector q(dof_), qd(dof_);
  for (int j = 0; j < dof_; ++j) {
    q[j] = history.lastValue(kChannelsPerJoint * j + kPosition);
    qd[j] = history.lastValue(kChannelsPerJoint * j + kDesiredPosition);
  }
  const bool extendsTrail = history.lastTime() > lastTrailTime_;
  if (extendsTrail) lastTrailTime_ = history.lastTime();
  changeScene([actual = scenes::robotPose(*drawnModel_, q), desired = scenes::robotPose(*drawnModel_, qd),
               extendsTrail, visuals = robotVisuals_, q](scenes::ArmScene& scene) {
    scene.setPose(actual, desired);
    if (visuals) visuals->setPose(q);
    if (extendsTrail) scene.appendTrailPoint(actual.endEffector.translation());
  });
}

void MainWindow::changeScene(std::function<void(scenes::ArmScene&)> change) {
  if (view3d_) view3d_->changeScene(std::move(change));
}

void MainWindow::showRobotVisuals(bool shown) {
  changeScene([visuals = shown ? robotVisuals_ : nullptr](scenes::ArmScene& scene) {
    scene.setRobotBody(visuals ? visuals->root() : nullptr);
  });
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
  QWidget* view = chartArea_->shownView(quantity, joint);  // the phase plot when the cell shows one
  if (!view) {
    showError(tr("Export: there is no %1 chart for joint %2").arg(quantityName(static_cast<int>(quantity))).arg(joint + 1));
    return false;
  }
  return exports_->exportChart(view, path, options);
}

std::vector<ExportableChart> MainWindow::exportableCharts() const {
  std::vector<ExportableChart> out;
  // Each cell as it is shown (its phase plot, or its time chart), named after the signal it shows (a chart switched
  // to ė is error_rate_q1, not the row's error_q1); two cells showing the same signal get distinct names.
  QSet<QString> stems;
  for (std::size_t q = 0; q < charts_.size(); ++q)
    for (std::size_t j = 0; j < charts_[q].size(); ++j) {
      const auto row = static_cast<ChartQuantity>(q);
      auto* view = qobject_cast<QChartView*>(chartArea_->shownView(row, static_cast<int>(j)));
      const QString base = chartArea_->stem(row, static_cast<int>(j));
      QString stem = base;
      for (int n = 2; stems.contains(stem); ++n) stem = QStringLiteral("%1_%2").arg(base).arg(n);
      stems.insert(stem);
      out.push_back({view, view->chart()->title(), stem, QStringLiteral("dynamics")});
    }
  if (ikTab_)
    for (widgets::TimeSeriesChart* chart : ikTab_->charts())
      out.push_back({chart, tr("IK: %1").arg(chart->chart()->title()), "ik_" + widgets::fileStem(chart->chart()->title()).replace('-', '_'),
                     QStringLiteral("inverse kinematics")});
  if (lmiTab_) out.push_back({lmiTab_->chartView(), tr("LMI: %1").arg(lmiTab_->chartView()->chart()->title()), QStringLiteral("lmi_gamma_vs_bound"), QStringLiteral("LMI")});
  if (robustnessTab_) {
    const char* stems[] = {"robustness_box", "robustness_histogram", "robustness_scatter"};
    const std::vector<QChartView*> views = robustnessTab_->chartViews();
    for (std::size_t i = 0; i < views.size(); ++i)
      out.push_back({views[i], tr("Robustness: %1").arg(views[i]->chart()->title()), QString::fromLatin1(stems[i]),
                     QStringLiteral("robustness")});
  }
  if (tuneTab_)
    out.push_back({tuneTab_->chartView(), tr("Tune: %1").arg(tuneTab_->chartView()->chart()->title()),
                   QStringLiteral("tune_convergence"), QStringLiteral("tuning")});
  return out;
}

void MainWindow::showError(const QString& message) {
  lastError_ = message;
  errorBanner_->setText(message);
  errorBox_->show();
  statusBar()->showMessage(message, 8000);
  if (!options_.quietErrors) {
    auto* box = new QMessageBox(QMessageBox::Warning, tr("ArmLab"), message, QMessageBox::Ok, this);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();  // window-modal, returns at once: the run and the window keep going
  }
}

void MainWindow::clearError() { errorBox_->hide(); }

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
