// The workbench window under QT_QPA_PLATFORM=offscreen (issue 3, item 6): a slider changes the gain of the running
// controller and the torque responds; exports write valid files; a bad scenario shows an error instead of
// crashing; a diverging run keeps its data; a long run keeps the display memory bounded.
#include <gtest/gtest.h>
#include <matio.h>

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QPlainTextEdit>
#include <QLogValueAxis>
#include <QScrollBar>
#include <QStatusBar>
#include <QTabBar>
#include <QTableWidget>
#include <QTabWidget>
#include <QThread>
#include <QDir>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QHeaderView>
#include <QFile>
#include <QImage>
#include <QLabel>
#include <QSlider>
#include <QSpinBox>
#include <QSvgRenderer>
#include <QTemporaryDir>
#include <QTest>
#include <QTextStream>
#include <QLineEdit>
#include <QPushButton>
#include <QMouseEvent>
#include <QScrollArea>
#include <QSignalSpy>
#include <QToolButton>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <functional>

#include "armlab/ik/ik_presets.hpp"
#include "armlab/kinematics/models.hpp"
#include "armlab/scenario/presets.hpp"
#include "armlab/scenario/robot_defaults.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/widgets/gain_panel.hpp"
#include "armlab/widgets/metrics_panel.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "frame_profiler.hpp"
#include "gui_test_support.hpp"
#include "ik_tab.hpp"
#include "lmi_tab.hpp"
#include "chart_area.hpp"
#include "main_window.hpp"
#include "tune_tab.hpp"
#include "osg_view_widget.hpp"
#include "robustness_tab.hpp"
#include "run_controls.hpp"
#include "scenario_editor.hpp"

using armlab::gui::ChartQuantity;
using armlab::gui::MainWindow;

using armlab::test::application;
using armlab::test::defaultScenario;
using armlab::test::makeWindow;
using armlab::test::readAll;
using armlab::test::waitUntil;

// Qt labels fixed ticks at min + i·(max − min)/(ticks − 1); with decimal steps the zero tick used to come out at
// −3e−17, labelled "-0.00" (seen on an error chart). Every fitted axis that spans zero must put that tick at ≥ 0.
TEST(TimeSeriesChartAxis, ZeroTickIsNeverNegative) {
  application();
  int spanningZero = 0;
  armlab::widgets::TimeSeriesChart chart("t", "v");
  for (int a = 0; a < 40; ++a) {
    for (int b = 0; b < 40; ++b) {
      // Ranges from 1e-3 to 1e2 on each side of zero, as the error and torque charts see them.
      const double low = -std::pow(10.0, -3.0 + 5.0 * a / 39.0), high = std::pow(10.0, -3.0 + 5.0 * b / 39.0);
      chart.fitValueAxis(0.0, 1e-12);  // a fresh axis each time (the fit keeps an axis that already fits)
      chart.fitValueAxis(low, high);
      const QValueAxis* axis = chart.valueAxis();
      const double min = axis->min(), max = axis->max();
      const int ticks = axis->tickCount();
      ASSERT_LE(min, low);
      ASSERT_GE(max, high);
      for (int i = 0; i < ticks; ++i) {
        const double value = min + (i * (max - min) / (ticks - 1));  // Qt's ChartAxisElement::createValueLabels
        if (std::abs(value) < 1e-9 * (max - min)) {
          EXPECT_GE(value, 0.0) << "axis [" << min << ", " << max << "], " << ticks << " ticks";
          ++spanningZero;
        }
      }
    }
  }
  EXPECT_GT(spanningZero, 800);  // most of these ranges have a zero tick
}

TEST(WorkbenchWindow, OpensReadyToRunTheThesisDefault) {
  auto window = makeWindow();
  const armlab::Scenario& s = window->scenario();
  EXPECT_EQ(s.robot.kind, "two_link");
  ASSERT_EQ(s.controllers.size(), 1u);
  EXPECT_EQ(s.controllers[0].kind, "ctc");
  EXPECT_EQ(s.trajectory.kind, "thesis_4_103");
  EXPECT_EQ(s.perturbations.disturbance.kind, "none");
  EXPECT_FALSE(s.perturbations.uncertainty.any());
  EXPECT_GT(window->gainPanel()->count(), 0);
  EXPECT_NE(window->chart(ChartQuantity::Torque, 1), nullptr);
}

// A comparison gets one curve per controller in every chart, the moment the scenario is set: the window used to
// read the legend labels back from the simulation thread, which takes a new set of runs a little later, and then
// built the charts with the previous scenario's controllers (seen on a screenshot: three compared, one curve).
TEST(WorkbenchWindow, ComparisonChartsHaveACurvePerControllerAsSoonAsTheScenarioIsSet) {
  auto window = makeWindow();
  for (int round = 0; round < 5; ++round) {
    armlab::Scenario one = defaultScenario(1.0);
    ASSERT_TRUE(window->setScenario(one));
    armlab::Scenario three = defaultScenario(1.0);
    three.controllers = {armlab::ControllerSpec{"ctc", "", {}}, armlab::ControllerSpec{"smc_sat", "", {}},
                         armlab::ControllerSpec{"hybrid", "", {}}};
    ASSERT_TRUE(window->setScenario(three));  // no event processing in between: nothing waits for the runner
    for (int joint = 0; joint < 2; ++joint) {
      ASSERT_NE(window->chart(ChartQuantity::Torque, joint), nullptr);
      EXPECT_EQ(window->chart(ChartQuantity::Position, joint)->seriesCount(), 4) << "3 controllers and the desired";
      EXPECT_EQ(window->chart(ChartQuantity::Error, joint)->seriesCount(), 3);
      EXPECT_EQ(window->chart(ChartQuantity::Torque, joint)->seriesCount(), 3);
    }
    EXPECT_EQ(window->chart(ChartQuantity::Torque, 1)->series(2)->name(), "Hybrid CTC-SMC");
  }
}

// Issue 11, item 1: the SCARA and the PUMA from the window. Picking the PUMA with the default (2-link) trajectory gave
// "trajectory has 2 joints but the robot has 6"; now the robot's defaults (robot_defaults.hpp) run and track.
TEST(WorkbenchWindow, PickingThePumaAndPressingRunTracksWithoutAnError) {
  auto window = makeWindow();
  auto* robot = window->findChild<QComboBox*>("robot");
  ASSERT_NE(robot, nullptr);
  const int puma = robot->findData("puma560");
  ASSERT_GE(puma, 0);
  robot->setCurrentIndex(puma);
  emit robot->activated(puma);  // as a user's pick
  ASSERT_EQ(window->scenario().robot.kind, "puma560") << window->lastError().toStdString();
  EXPECT_TRUE(window->lastError().isEmpty()) << window->lastError().toStdString();
  ASSERT_NE(window->chart(ChartQuantity::Torque, 5), nullptr);
  window->setSpeed(0.0);
  window->findChild<armlab::gui::RunControls*>("runControls")->playAction()->trigger();
  ASSERT_TRUE(waitUntil([&] { return window->latestTime() >= window->scenario().simulation.duration - 1e-9; }, 60000));
  EXPECT_TRUE(window->lastError().isEmpty()) << window->lastError().toStdString();
  const armlab::Recording recording = window->runner().copyRecordings().front();
  for (int j = 0; j < 6; ++j) {
    const auto& e = recording.column(recording.find("e" + std::to_string(j + 1))).values;
    double worst = 0;
    for (std::size_t i = e.size() / 10; i < e.size(); ++i) worst = std::max(worst, std::abs(e[i]));
    EXPECT_LT(worst, 1e-3) << "joint " << j + 1;  // CTC on the exact model
  }
}

// Issue 11, item 1: with 6 joints the window grew to ~1970 px and the 3D view left the screen. At 1600×1000 and at
// 1280×720 the window keeps the size asked for, the 3D view and the metrics are inside it, and every shown chart
// keeps a plot area (its axes are not cut).
TEST(WorkbenchWindow, SixJointLayoutFitsTheScreenWithThe3dViewOnScreen) {
  EXPECT_EQ(MainWindow::initialSize(QSize(1280, 720)), QSize(1280, 720));
  EXPECT_EQ(MainWindow::initialSize(QSize(2560, 1440)), QSize(1600, 960));
  auto window = makeWindow();
  armlab::Scenario puma;
  puma.robot.kind = "puma560";
  puma.trajectory.kind = "sines";
  for (const QSize size : {QSize(1600, 1000), QSize(1280, 720)}) {
    window->resize(size);
    QCoreApplication::processEvents();
    ASSERT_TRUE(window->setScenario(puma)) << window->lastError().toStdString();
    QCoreApplication::processEvents();
    QCoreApplication::processEvents();
    EXPECT_EQ(window->size(), size) << "minimum " << window->minimumSizeHint().width() << "x"
                                    << window->minimumSizeHint().height();
    const QRect inside = window->rect();
    auto* view = window->findChild<QWidget*>("view3d");
    ASSERT_NE(view, nullptr);
    const QRect r(view->mapTo(window.get(), QPoint(0, 0)), view->size());
    EXPECT_TRUE(inside.contains(r)) << "3D view at " << r.x() << "," << r.y() << " " << r.width() << "x" << r.height()
                                    << " in " << size.width() << "x" << size.height();
    EXPECT_GE(r.width(), 240);
    EXPECT_GE(r.height(), 200);
    const QRect metrics(window->metricsPanel()->mapTo(window.get(), QPoint(0, 0)), window->metricsPanel()->size());
    EXPECT_TRUE(inside.contains(metrics));
    // The charts shown fit the chart area's width (no sideways scrolling until the user asks for more joints).
    const int shown = window->chartArea()->visibleJointCount();
    EXPECT_GE(shown, 2) << size.width();
    EXPECT_LE(shown, armlab::gui::ChartArea::kMaxAutoJoints);
    EXPECT_FALSE(window->findChild<QScrollArea*>("chartScroll")->horizontalScrollBar()->isVisible()) << size.width();
    for (int q = 0; q < 3; ++q)
      for (int j = 0; j < 6; ++j) {
        armlab::widgets::TimeSeriesChart* chart = window->chart(static_cast<ChartQuantity>(q), j);
        EXPECT_EQ(chart->isHidden(), j >= shown);
        if (!chart->isHidden()) {
          EXPECT_GT(chart->plotColumns(), 100) << "chart " << q << "," << j;
        }
      }
  }
  // Narrow, then wide again: the shown columns share the width (one stayed at its minimum width before).
  window->resize(900, 720);
  QCoreApplication::processEvents();
  window->resize(1600, 1000);
  QCoreApplication::processEvents();
  QCoreApplication::processEvents();
  const int shown = window->chartArea()->visibleJointCount();
  for (int j = 1; j < shown; ++j)
    EXPECT_NEAR(window->chart(ChartQuantity::Position, j)->width(), window->chart(ChartQuantity::Position, 0)->width(), 2);
  // The joint selector shows the others.
  window->chartArea()->jointButton(5)->click();
  EXPECT_FALSE(window->chart(ChartQuantity::Torque, 5)->isHidden());
}

// At 1280×720 the scenario editor's five tabs show their full names and every page fits the left column (a page
// wider than its viewport clipped the right edge of every field: combo arrows, spin buttons), and the IK tab needs no
// sideways scrolling. QComboBox's AdjustToMinimumContentsLengthWithIcon reserves an icon's width per character in its
// minimum hint; the combos' minimum widths are set instead (scenario_editor.cpp, ik_tab.cpp).
TEST(WorkbenchWindow, EditorAndMiddleTabsFitTheirColumnsAt1280By720) {
  auto window = makeWindow();
  window->resize(1280, 720);
  auto* editor = window->findChild<armlab::gui::ScenarioEditor*>();
  ASSERT_NE(editor, nullptr);
  for (const QString& name : armlab::gui::ScenarioEditor::tabNames()) {
    ASSERT_TRUE(editor->showTab(name));
    QCoreApplication::processEvents();
    QCoreApplication::processEvents();
    auto* tabs = editor->findChild<QTabWidget*>("scenarioTabs");
    ASSERT_NE(tabs, nullptr);
    auto* scroll = qobject_cast<QScrollArea*>(tabs->currentWidget());
    ASSERT_NE(scroll, nullptr) << name.toStdString();
    EXPECT_LE(scroll->widget()->width(), scroll->viewport()->width()) << name.toStdString();
    EXPECT_LE(scroll->widget()->minimumSizeHint().width(), scroll->viewport()->width()) << name.toStdString();
    QTabBar* bar = tabs->tabBar();
    int total = 0;
    for (int i = 0; i < bar->count(); ++i) {
      total += bar->tabRect(i).width();
      EXPECT_GT(bar->tabRect(i).width(), bar->fontMetrics().horizontalAdvance(bar->tabText(i)))
          << bar->tabText(i).toStdString() << " is elided";
    }
    EXPECT_LE(total, bar->width());
  }
  // The IK, LMI and Robustness tabs (the LMI tab's bound and its two actions on one row were 810 px wide, the
  // Robustness tab's rows 650 px), and the middle column's five tab names without scroll arrows.
  auto* middle = window->findChild<QTabWidget*>("middleTabs");
  ASSERT_NE(middle, nullptr);
  int middleTotal = 0;
  for (int i = 0; i < middle->count(); ++i) middleTotal += middle->tabBar()->tabRect(i).width();
  EXPECT_LE(middleTotal, middle->tabBar()->width());
  const std::pair<int, QWidget*> middleTabs[] = {
      {1, window->ikTab()}, {2, window->lmiTab()}, {3, window->findChild<armlab::gui::RobustnessTab*>()}};
  for (const auto& [index, tab] : middleTabs) {
    window->showTab(index);
    QCoreApplication::processEvents();
    QCoreApplication::processEvents();
    auto* scroll = qobject_cast<QScrollArea*>(tab->parentWidget()->parentWidget());
    ASSERT_NE(scroll, nullptr);
    EXPECT_LE(tab->minimumSizeHint().width(), scroll->viewport()->width()) << "tab " << index;
    EXPECT_FALSE(scroll->horizontalScrollBar()->isVisible()) << "tab " << index;
  }
  // The Tune tab in both targets, its convergence plot included, without scrolling either way (a row per setting
  // had pushed the plot's axis below the window's edge; docs/screenshot-tune-ik-1280x720.png).
  auto* tune = window->tuneTab();
  ASSERT_NE(tune, nullptr);
  // Then both again with "Robust over draws" on (its row of settings and the factor page; two draws of the offered
  // first factor).
  for (const bool robust : {false, true})
  for (const auto target : {armlab::gui::TuneTab::Target::Window, armlab::gui::TuneTab::Target::Ik}) {
    window->showTab(4);
    tune->setTarget(target);
    tune->setRobust(robust);
    tune->setRobustDraws(2, "monte_carlo", 1);
    // After a (3-evaluation) tuning: the status then holds the two-line result and the plot its points.
    tune->setBudget(3, "LN_BOBYQA");
    QSignalSpy finished(tune, &armlab::gui::TuneTab::finished);
    ASSERT_TRUE(tune->run());
    ASSERT_TRUE(finished.wait(60000));
    QCoreApplication::processEvents();
    QCoreApplication::processEvents();
    auto* scroll = qobject_cast<QScrollArea*>(tune->parentWidget()->parentWidget());
    ASSERT_NE(scroll, nullptr);
    const int which = static_cast<int>(target) + (robust ? 2 : 0);  // 2, 3: robust
    EXPECT_LE(tune->minimumSizeHint().width(), scroll->viewport()->width()) << "target " << which;
    EXPECT_LE(tune->minimumSizeHint().height(), scroll->viewport()->height()) << "target " << which;
    EXPECT_FALSE(scroll->horizontalScrollBar()->isVisible()) << "target " << which;
    EXPECT_FALSE(scroll->verticalScrollBar()->isVisible()) << "target " << which;
  }
}

// Issue 11, item 1: the SCARA's prismatic d3 is in metres and newtons, on the charts, the gains and the metrics.
TEST(WorkbenchWindow, PrismaticJointIsInMetresAndNewtons) {
  auto window = makeWindow();
  armlab::Scenario scara;
  scara.robot.kind = "scara";
  scara.trajectory.kind = "sines";
  scara.controllers[0].kind = "pid";
  ASSERT_TRUE(window->setScenario(armlab::scenarioForRobot(scara, "scara"))) << window->lastError().toStdString();
  EXPECT_TRUE(window->chart(ChartQuantity::Position, 2)->valueAxis()->titleText().contains("[m]"));
  EXPECT_TRUE(window->chart(ChartQuantity::Error, 2)->valueAxis()->titleText().contains("[m]"));
  EXPECT_TRUE(window->chart(ChartQuantity::Torque, 2)->valueAxis()->titleText().contains("[N]"));
  EXPECT_TRUE(window->chart(ChartQuantity::Torque, 1)->valueAxis()->titleText().contains("[N·m]"));
  EXPECT_TRUE(window->chart(ChartQuantity::Position, 1)->valueAxis()->titleText().contains("[rad]"));
  QStringList labels;
  for (QLabel* label : window->gainPanel()->findChildren<QLabel*>()) labels << label->text();
  EXPECT_TRUE(labels.contains("kp3 [N/m]")) << labels.join(", ").toStdString();
  EXPECT_TRUE(labels.contains("kp2 [N·m/rad]"));
  EXPECT_TRUE(window->metricsPanel()->table()->horizontalHeaderItem(4)->text().contains("m·s"));
  EXPECT_TRUE(window->metricsPanel()->table()->horizontalHeaderItem(3)->text().contains("rad·s"));
}

// Issue 11, item 3: a 150 px drag took kp1 from 25 to 759,000. A 10 px drag from the default now changes the gain by
// at most a few per cent (Ctrl: ten times as much, Shift: a tenth), and Restore defaults brings the default back.
TEST(WorkbenchWindow, TenPixelSliderDragChangesTheGainByAFewPerCentAndRestoreDefaultsRestores) {
  auto window = makeWindow();
  ASSERT_TRUE(window->setScenario(defaultScenario(5.0)));
  QCoreApplication::processEvents();
  armlab::widgets::GainPanel* gains = window->gainPanel();
  QSlider* slider = gains->slider(0, "kp1");
  QDoubleSpinBox* spin = gains->spinBox(0, "kp1");
  ASSERT_NE(slider, nullptr);
  const double fallback = gains->defaultValue(0, "kp1");
  EXPECT_EQ(fallback, 25.0);
  EXPECT_EQ(spin->value(), fallback);
  const auto drag = [&](int pixels, Qt::KeyboardModifiers modifiers) {
    const QPoint from = slider->rect().center();
    QTest::mousePress(slider, Qt::LeftButton, modifiers, from);
    QTest::mouseMove(slider, from + QPoint(pixels / 2, 0));
    QMouseEvent move(QEvent::MouseMove, QPointF(from + QPoint(pixels, 0)), slider->mapToGlobal(QPointF(from + QPoint(pixels, 0))),
                     Qt::NoButton, Qt::LeftButton, modifiers);
    QCoreApplication::sendEvent(slider, &move);
    QTest::mouseRelease(slider, Qt::LeftButton, modifiers, from + QPoint(pixels, 0));
    return spin->value();
  };
  const double plain = drag(10, Qt::NoModifier);
  EXPECT_GT(plain, fallback) << "the drag did not move the gain";
  EXPECT_LT(std::abs(plain / fallback - 1.0), 0.05) << "slider " << slider->width() << " px wide";
  EXPECT_EQ(window->scenario().controllers[0].parameters.at("kp1").front(), plain);
  gains->restoreButton(0)->click();
  EXPECT_EQ(spin->value(), fallback);
  EXPECT_EQ(window->scenario().controllers[0].parameters.at("kp1").front(), fallback);
  const double fine = drag(10, Qt::ShiftModifier);
  EXPECT_LT(std::abs(fine / fallback - 1.0), 0.006);
  EXPECT_GT(fine, fallback);
  gains->restoreButton(0)->click();
  const double coarse = drag(10, Qt::ControlModifier);
  EXPECT_GT(coarse / fallback - 1.0, 4 * (plain / fallback - 1.0));
  // Keys: → one step, Shift+→ a tenth of it.
  gains->restoreButton(0)->click();
  QTest::keyClick(slider, Qt::Key_Right);
  const double step = spin->value() / fallback - 1.0;
  gains->restoreButton(0)->click();
  QTest::keyClick(slider, Qt::Key_Right, Qt::ShiftModifier);
  EXPECT_NEAR(spin->value() / fallback - 1.0, step / 10, step / 20);
  EXPECT_LT(step, 0.01);
  EXPECT_GT(step, 0.0);
  // A typed value beyond the slider's span is taken, and the span moves to it.
  spin->setValue(400.0);
  EXPECT_EQ(window->scenario().controllers[0].parameters.at("kp1").front(), 400.0);
  EXPECT_GT(gains->span(0, "kp1").high, 400.0);
}

// Issue 11, item 3: a diverging gain survived Reset silently. Reset keeps tuned gains (stated in the window), and
// after a diverged run it says which gains differ from their defaults.
// Issue 14 item 4: the RBF controller's new parameters reach the gain panel from its ParameterSpecs; the node count
// (structural: it sizes W) has no slider, Restore defaults leaves it alone, and typing it rebuilds the run with it.
TEST(WorkbenchWindow, GainPanelShowsTheRbfNodeCountAndTheFrictionSwitch) {
  auto window = makeWindow();
  ASSERT_TRUE(window->setScenario(armlab::parseScenario(
      R"({"controller": {"kind": "rbf_ctc", "parameters": {"nodes": 9}}, "simulation": {"duration": 1}})")))
      << window->lastError().toStdString();
  QCoreApplication::processEvents();
  armlab::widgets::GainPanel* gains = window->gainPanel();
  QDoubleSpinBox* nodes = gains->spinBox(0, "nodes");
  QDoubleSpinBox* friction = gains->spinBox(0, "include_friction");
  ASSERT_NE(nodes, nullptr);
  ASSERT_NE(friction, nullptr);
  EXPECT_EQ(nodes->value(), 9.0);
  EXPECT_FALSE(gains->slider(0, "nodes")->isEnabled());
  EXPECT_TRUE(friction->isEnabled());
  EXPECT_EQ(friction->value(), 0.0);  // default: no F0, as Table 4.1
  gains->restoreButton(0)->click();
  EXPECT_EQ(nodes->value(), 9.0);
  EXPECT_EQ(window->scenario().controllers[0].parameters.at("nodes").front(), 9.0);
  nodes->setValue(11.0);  // the run is rebuilt (queued) with 11 nodes
  QCoreApplication::processEvents();
  EXPECT_TRUE(window->lastError().isEmpty()) << window->lastError().toStdString();
  EXPECT_EQ(window->scenario().controllers[0].parameters.at("nodes").front(), 11.0);
  ASSERT_NE(gains->spinBox(0, "nodes"), nullptr);
  EXPECT_EQ(gains->spinBox(0, "nodes")->value(), 11.0);
}

TEST(WorkbenchWindow, ResetAfterADivergedRunNamesTheTunedGains) {
  auto window = makeWindow();
  armlab::Scenario s = defaultScenario(5.0);
  s.controllers[0].kind = "pid";
  ASSERT_TRUE(window->setScenario(s));
  EXPECT_FALSE(window->findChild<QLabel*>("resetSemantics")->text().isEmpty());
  window->gainPanel()->spinBox(0, "kd1")->setValue(1e6);
  window->setSpeed(0.0);
  window->play();
  ASSERT_TRUE(waitUntil([&] { return window->lastError().contains("diverged"); })) << window->lastError().toStdString();
  window->reset();
  EXPECT_TRUE(window->lastError().contains("Reset keeps the tuned gains")) << window->lastError().toStdString();
  EXPECT_TRUE(window->lastError().contains("kd1 = 1e+06 (default 60)")) << window->lastError().toStdString();
  EXPECT_EQ(window->gainPanel()->spinBox(0, "kd1")->value(), 1e6);
}

// Issue 11, item 2: every key of the scenario format is in the editor. A scenario shown and read back from the
// fields alone (the editor starts from an empty scenario; only the compared controllers' gains come from the base)
// serializes to the same JSON: every preset, and one with every key away from its default.
TEST(ScenarioEditorTest, EveryKeyRoundTripsThroughTheFields) {
  auto window = makeWindow();
  auto* editor = window->findChild<armlab::gui::ScenarioEditor*>();
  ASSERT_NE(editor, nullptr);
  std::vector<armlab::Scenario> scenarios;
  for (const std::string& name : armlab::presetNames()) scenarios.push_back(armlab::loadPreset(name));
  armlab::Scenario every = armlab::parseScenario(R"({
    "name": "every key", "description": "all of them",
    "robot": {"kind": "two_link", "gravity": false, "parameter_form": "physical", "parameters": {"m1": 12.5, "I2": 0.7}},
    "controllers": [{"kind": "smc_sat", "label": "S", "parameters": {"k": [40, 30]}}, {"kind": "pid"}],
    "trajectory": {"kind": "sines", "offset": [0.1, -0.2], "amplitude": 0.25, "frequency": [1.5, 2], "phase": [0, 0.3]},
    "perturbations": {"mass_percent": 12.5, "link_mass_percent": [5, -10], "viscous_percent": 20, "coulomb_percent": -5,
                      "payload": {"mass": 0.75, "from": 1.5}, "noise": {"position": 0.015, "velocity": 0.02},
                      "disturbance": {"kind": "sine", "terms": [{"amplitude": 3, "frequency": 1, "phase": 0.5, "start": 0},
                                                                {"amplitude": 5, "frequency": 3, "phase": 0, "start": 2}]}},
    "initial_condition": {"kind": "rest", "position": [0.1, 0.2]},
    "simulation": {"integrator": "dopri45", "step": 0.002, "duration": 3.5, "controller_mode": "sampled",
                   "control_period": 0.004, "relative_tolerance": 1e-6, "absolute_tolerance": 1e-8,
                   "minimum_step": 1e-10, "state_bound": 5000, "record_every": 2},
    "metrics": {"settling_time": 0.5, "error_tolerance": 0.002}, "seed": 42})");
  scenarios.push_back(every);
  armlab::Scenario expressions = every;
  expressions.trajectory = {};
  expressions.trajectory.kind = "expression";
  expressions.trajectory.expressions = {"0.3 + 0.1*sin(t)", "min(t, 1)"};
  expressions.perturbations.disturbance = {};
  expressions.perturbations.disturbance.kind = "expression";
  expressions.perturbations.disturbance.expressions = {"2*sin(3*t)", "0"};
  expressions.robot.parameterForm = "lumped";
  expressions.robot.parameters = {{"alpha", 22.2}};
  expressions.perturbations.uncertainty.linkMassPercent.clear();
  expressions.simulation.scheme = armlab::IntegratorScheme::SemiImplicitEuler;  // each integrator once
  scenarios.push_back(armlab::parseScenario(armlab::serializeScenario(expressions)));
  for (const armlab::Scenario& scenario : scenarios) {
    ASSERT_TRUE(window->setScenario(scenario)) << scenario.name << ": " << window->lastError().toStdString();
    EXPECT_TRUE(editor->problem().isEmpty()) << scenario.name << ": " << editor->problem().toStdString();
    EXPECT_EQ(armlab::serializeScenario(editor->edited(scenario)), armlab::serializeScenario(scenario)) << scenario.name;
  }
  // Saved back to the same JSON through the window.
  QTemporaryDir dir;
  ASSERT_TRUE(window->setScenario(every));
  window->findChild<QPushButton*>("applyScenario")->click();
  ASSERT_TRUE(window->saveScenarioFile(dir.filePath("every.json")));
  EXPECT_EQ(armlab::serializeScenario(armlab::loadScenario(dir.filePath("every.json").toStdString())),
            armlab::serializeScenario(every));
}

// Issue 11, item 2: validated as typed. An expression that does not parse is marked at once, naming the problem;
// Apply waits for a scenario that builds; the fixed expression runs.
TEST(ScenarioEditorTest, ExpressionThatDoesNotParseIsMarkedAtOnce) {
  auto window = makeWindow();
  auto* editor = window->findChild<armlab::gui::ScenarioEditor*>();
  auto* kind = editor->findChild<QComboBox*>("trajectory");
  kind->setCurrentIndex(kind->findData("expression"));
  auto* field = editor->findChild<QLineEdit*>("trajectoryExpressions");
  auto* apply = editor->findChild<QPushButton*>("applyScenario");
  field->setText("0.3 + sin(t");
  EXPECT_FALSE(editor->problem().isEmpty());
  EXPECT_TRUE(editor->problem().contains("trajectory expression 1")) << editor->problem().toStdString();
  EXPECT_TRUE(field->property("problem").toString().contains("parenthes", Qt::CaseInsensitive)) << field->property("problem").toString().toStdString();
  EXPECT_FALSE(apply->isEnabled());
  EXPECT_TRUE(editor->findChild<QLabel*>("scenarioProblem")->isVisibleTo(editor));
  field->setText("0.3 + sin(t)");  // parses, but one expression for two joints
  EXPECT_TRUE(field->property("problem").toString().isEmpty());
  EXPECT_TRUE(editor->problem().contains("joints")) << editor->problem().toStdString();
  EXPECT_FALSE(apply->isEnabled());
  field->setText("0.3 + sin(t); 0.1*cos(2*t)");
  EXPECT_TRUE(editor->problem().isEmpty()) << editor->problem().toStdString();
  ASSERT_TRUE(apply->isEnabled());
  apply->click();
  EXPECT_EQ(window->scenario().trajectory.kind, "expression");
  ASSERT_EQ(window->scenario().trajectory.expressions.size(), 2u);
  EXPECT_EQ(window->scenario().trajectory.expressions[1], "0.1*cos(2*t)");
}

// Issue 15 item 1: the editor chooses the estimator and edits its noise settings (it used to pass the file's through).
// Each kind enables the fields it reads; a value the scenario refuses is named by its key and blocks Apply; the
// applied scenario carries the edited estimator.
TEST(ScenarioEditorTest, EstimatorKindAndNoiseSettingsAreEditedInTheFields) {
  auto window = makeWindow();
  ASSERT_TRUE(window->setScenario(armlab::loadPreset("s4_6_2_noise")));
  auto* editor = window->findChild<armlab::gui::ScenarioEditor*>();
  auto* kind = editor->findChild<QComboBox*>("estimatorKind");
  auto* sigma = editor->findChild<QLineEdit*>("measurementStd");
  auto* process = editor->findChild<QLineEdit*>("processNoise");
  auto* epsilon = editor->findChild<QLineEdit*>("observerEpsilon");
  auto* alpha = editor->findChild<QLineEdit*>("observerAlpha");
  auto* every = editor->findChild<QSpinBox*>("jacobianEvery");
  auto* apply = editor->findChild<QPushButton*>("applyScenario");
  ASSERT_TRUE(kind && sigma && process && epsilon && alpha && every && apply);
  EXPECT_EQ(kind->currentData().toString(), "none");
  EXPECT_FALSE(sigma->isEnabled());

  kind->setCurrentIndex(kind->findData("ekf"));
  EXPECT_TRUE(sigma->isEnabled());
  EXPECT_TRUE(every->isEnabled());
  EXPECT_FALSE(epsilon->isEnabled());
  sigma->setText("0");  // R = 0: the parser's range (0, 10]
  EXPECT_TRUE(editor->problem().contains("estimator.measurement_std")) << editor->problem().toStdString();
  EXPECT_FALSE(apply->isEnabled());
  sigma->setText("abc");
  EXPECT_FALSE(sigma->property("problem").toString().isEmpty());
  sigma->setText("0.0087");
  process->setText("25");
  every->setValue(10);
  ASSERT_TRUE(editor->problem().isEmpty()) << editor->problem().toStdString();
  apply->click();
  const armlab::EstimatorSpec& ekf = window->scenario().estimator;
  EXPECT_EQ(ekf.kind, "ekf");
  EXPECT_EQ(ekf.measurementStd, 0.0087);
  EXPECT_EQ(ekf.processNoise, 25.0);
  EXPECT_EQ(ekf.jacobianEvery, 10);

  kind->setCurrentIndex(kind->findData("high_gain"));
  EXPECT_FALSE(sigma->isEnabled());
  EXPECT_TRUE(epsilon->isEnabled());
  alpha->setText("3");
  EXPECT_TRUE(editor->problem().contains("observer α")) << editor->problem().toStdString();
  alpha->setText("3, 2");
  epsilon->setText("0.02");
  ASSERT_TRUE(editor->problem().isEmpty()) << editor->problem().toStdString();
  apply->click();
  EXPECT_EQ(window->scenario().estimator.kind, "high_gain");
  EXPECT_EQ(window->scenario().estimator.epsilon, 0.02);
  EXPECT_EQ(window->scenario().estimator.alpha1, 3.0);
  EXPECT_EQ(window->scenario().estimator.alpha2, 2.0);

  kind->setCurrentIndex(kind->findData("sliding_mode"));
  auto* bound = editor->findChild<QLineEdit*>("accelerationBound");
  ASSERT_TRUE(bound);
  EXPECT_TRUE(bound->isEnabled());
  EXPECT_FALSE(epsilon->isEnabled());
  bound->setText("-1");
  EXPECT_TRUE(editor->problem().contains("estimator.acceleration_bound")) << editor->problem().toStdString();
  bound->setText("24.6");
  ASSERT_TRUE(editor->problem().isEmpty()) << editor->problem().toStdString();
  apply->click();
  EXPECT_EQ(window->scenario().estimator.kind, "sliding_mode");
  EXPECT_EQ(window->scenario().estimator.accelerationBound, 24.6);

  kind->setCurrentIndex(kind->findData("none"));
  apply->click();
  EXPECT_EQ(armlab::serializeScenario(window->scenario()), armlab::serializeScenario(armlab::loadPreset("s4_6_2_noise")));
}

// Issue 11, item 2: the presets are listed with their descriptions.
TEST(ScenarioEditorTest, PresetsAreListedWithTheirDescriptions) {
  auto window = makeWindow();
  auto* presets = window->findChild<QComboBox*>("preset");
  ASSERT_NE(presets, nullptr);
  EXPECT_EQ(presets->count(), static_cast<int>(armlab::presetNames().size()) + 1);
  for (int i = 1; i < presets->count(); ++i)
    EXPECT_EQ(presets->itemData(i, Qt::ToolTipRole).toString().toStdString(),
              armlab::loadPreset(presets->itemData(i).toString().toStdString()).description);
  ASSERT_TRUE(window->setScenario(armlab::loadPreset("s4_6_2_noise")));
  EXPECT_EQ(window->findChild<QLabel*>("presetDescription")->text().toStdString(), armlab::loadPreset("s4_6_2_noise").description);
  // The combo names the preset shown, and goes back to its "choose" entry for a scenario that is not one.
  EXPECT_EQ(presets->currentData().toString(), "s4_6_2_noise");
  armlab::Scenario own = armlab::loadPreset("s4_6_2_noise");
  own.name = "my experiment";
  ASSERT_TRUE(window->setScenario(own));
  EXPECT_EQ(presets->currentIndex(), 0);
}

// Issue 11, state cues: the error banner can be dismissed, and it does not stay over another tab.
TEST(WorkbenchWindow, ErrorBannerCanBeDismissedAndLeavesWithItsTab) {
  auto window = makeWindow();
  auto* banner = window->findChild<QLabel*>("errorBanner");
  window->showError("something failed");
  EXPECT_TRUE(banner->isVisibleTo(window.get()));
  window->findChild<QToolButton*>("dismissError")->click();
  EXPECT_FALSE(banner->isVisibleTo(window.get()));
  window->showError("again");
  EXPECT_TRUE(banner->isVisibleTo(window.get()));
  window->showTab(2);
  EXPECT_FALSE(banner->isVisibleTo(window.get()));
  EXPECT_EQ(window->lastError(), "again");
}

// Issue 11, state cues: the IK drag moved the SCARA's target 16 m for 36 px (the view was framed to the 15 m
// stroke); it follows the arm's size now. And the figures read as named quantities with units.
TEST(WorkbenchWindow, IkDragSpeedFollowsTheRobotsReachAndFiguresHaveUnits) {
  auto window = makeWindow(true);
  ASSERT_TRUE(QTest::qWaitForWindowExposed(window.get()));
  window->showTab(1);
  armlab::gui::IkTab* tab = window->ikTab();
  auto* model = tab->findChild<QComboBox*>("ikDragModel");
  model->setCurrentIndex(model->findData("scara"));
  tab->findChild<QCheckBox*>("ikDragTarget")->setChecked(true);
  ASSERT_TRUE(tab->dragMode());
  ASSERT_EQ(tab->dragChain()->name(), "scara");
  QCoreApplication::processEvents();
  auto* view = window->findChild<armlab::gui::OsgViewWidget*>("view3d");
  const Eigen::Vector3d start = tab->dragTarget();
  const QPoint from = view->widgetPosition(osg::Vec3d(start.x(), start.y(), start.z())).toPoint();
  QTest::mousePress(view, Qt::LeftButton, {}, from);
  QTest::mouseMove(view, from + QPoint(18, 0));
  QTest::mouseMove(view, from + QPoint(36, 0));
  QTest::mouseRelease(view, Qt::LeftButton, {}, from + QPoint(36, 0));
  const double moved = (tab->dragTarget() - start).norm();
  const double reach = armlab::gui::dragReach(*tab->dragChain());
  EXPECT_GT(moved, 0.0);
  EXPECT_LT(moved, 0.5 * reach) << "36 px moved the target " << moved << " m, reach " << reach << " m";
  EXPECT_LT(reach, 0.5 * tab->dragChain()->reachBound());  // 6.2 m: links 3.1 m, stroke counted as 3.1 of 15 m
  const armlab::KinematicChain scara = armlab::makeKinematicModel("scara");
  EXPECT_EQ(armlab::gui::figureName("smc_pd.iae_x", scara), "smc_pd: IAE of x [m·s]");
  EXPECT_EQ(armlab::gui::figureName("dls.max_abs_rate_d3", scara), "dls: max |q̇| of d3 [m/s]");
  EXPECT_EQ(armlab::gui::figureName("dls.max_abs_rate_theta1", scara), "dls: max |q̇| of theta1 [rad/s]");
  EXPECT_EQ(armlab::gui::figureName("dls.time_to_converge_s", scara), "dls: time to converge [s]");
  // Issue 15's run labels hold dots; the figure is what follows the last one.
  EXPECT_EQ(armlab::gui::figureName("singular_pass.dls_fuzzy.max_abs_rate_d3", scara),
            "singular_pass.dls_fuzzy: max |q̇| of d3 [m/s]");
  EXPECT_EQ(armlab::gui::figureName("noisy.type2_fou0.1.iae_x", scara), "noisy.type2_fou0.1: IAE of x [m·s]");
  EXPECT_EQ(armlab::gui::figureName("near_reach.dls_nakamura.max_damping", scara),
            "near_reach.dls_nakamura: DLS damping λ, max over the run");
}

// Issue 11, item 3 of Build: signals beyond q, e, τ, chosen per chart. An error chart switched to ė draws the
// recording's ė (within its range, not e's), a position chart switched to q̇ has the desired velocity dashed.
TEST(WorkbenchWindow, AChartCanShowVelocityOrErrorRate) {
  auto window = makeWindow();
  armlab::Scenario s = defaultScenario(2.0);
  s.initialCondition.kind = "rest";  // a start off the trajectory: e and ė differ clearly
  ASSERT_TRUE(window->setScenario(s));
  window->setSpeed(0.0);
  window->play();
  ASSERT_TRUE(waitUntil([&] { return window->latestTime() >= 2.0 - 1e-9 && !window->runner().playing(); }));
  armlab::gui::ChartArea* area = window->chartArea();
  auto* picker = window->findChild<QComboBox*>("signal:error:1");
  ASSERT_NE(picker, nullptr);
  picker->setCurrentIndex(picker->findData(static_cast<int>(armlab::gui::ChartSignal::ErrorRate)));
  emit picker->activated(picker->currentIndex());
  area->setSignal(ChartQuantity::Position, 1, armlab::gui::ChartSignal::Velocity);
  window->setFollowing(false);
  window->setFollowing(true);
  ASSERT_TRUE(waitUntil([&] { return window->chart(ChartQuantity::Error, 0)->series(0)->count() > 10; }));
  armlab::widgets::TimeSeriesChart* rate = window->chart(ChartQuantity::Error, 0);
  EXPECT_TRUE(rate->chart()->title().contains("ė"));
  EXPECT_TRUE(rate->valueAxis()->titleText().contains("[rad/s]"));
  const armlab::Recording recording = window->runner().copyRecordings().front();
  const auto& de = recording.column(recording.errorRateColumn(0)).values;
  const auto& e = recording.column(recording.errorColumn(0)).values;
  const auto [deLow, deHigh] = std::minmax_element(de.begin(), de.end());
  double shownLow = 1e300, shownHigh = -1e300;
  for (QLineSeries* part : {rate->series(0), rate->liveSeries(0)})  // settled and live parts
    for (const QPointF& p : part->points()) shownLow = std::min(shownLow, p.y()), shownHigh = std::max(shownHigh, p.y());
  // Within a pixel: the display decimation draws a column flat within half a pixel as one point.
  EXPECT_NEAR(shownLow, *deLow, rate->valuePerPixel());
  EXPECT_NEAR(shownHigh, *deHigh, rate->valuePerPixel());
  // The checks above hold within a pixel: e's extreme must lie more than two pixels from ė's for them to tell the
  // two apart (the value axis' scale depends on the chart's height and its 1-2-5 ticks).
  EXPECT_GT(std::abs(*deHigh - *std::max_element(e.begin(), e.end())), 2 * rate->valuePerPixel()) << "e and ė would not be told apart";
  EXPECT_EQ(window->chart(ChartQuantity::Position, 1)->seriesCount(), 2) << "CTC and the desired velocity";
  EXPECT_TRUE(window->chart(ChartQuantity::Position, 1)->valueAxis()->titleText().contains("q̇2"));
}

TEST(WorkbenchWindow, SliderChangesTheGainOfTheRunningControllerAndTheTorqueResponds) {
  auto window = makeWindow();
  // A plant unlike the model, so CTC has an error for its gain to act on (the slider's top is now 1.41 × the
  // default, not 1e6).
  armlab::Scenario scenario = defaultScenario(60.0);
  scenario.perturbations.uncertainty.massPercent = 30.0;
  ASSERT_TRUE(window->setScenario(scenario));
  window->setSpeed(2.0);  // paced, so the run is still going when the slider moves
  window->play();
  ASSERT_TRUE(waitUntil([&] { return window->latestTime() > 0.3; }));

  // The first gain of the controller, moved to the top of its slider while the run goes on.
  QSlider* slider = window->gainPanel()->widget(0)->findChildren<QSlider*>().value(0);
  ASSERT_NE(slider, nullptr);
  const QString name = slider->objectName().section(':', 2);
  slider->setValue(armlab::widgets::GainPanel::kSliderSteps);
  ASSERT_TRUE(waitUntil([&] { return !window->appliedParameters().empty(); }));
  const armlab::gui::AppliedParameter applied = window->appliedParameters().front();
  EXPECT_EQ(applied.name, name.toStdString());
  ASSERT_TRUE(waitUntil([&] { return window->latestTime() > applied.simulatedTime + 0.5; }));
  window->pause();
  // The torque chart has shown samples computed with the new gain.
  ASSERT_TRUE(waitUntil([&] { return !window->timings().sliderToChart.empty(); }));
  const armlab::Recording live = window->runner().copyRecordings().front();

  // An independent re-run with the gain changed at the same simulated time reproduces the live torque; one without
  // the change does not.
  const auto rerun = [&](bool change) {
    armlab::Simulator simulator(armlab::buildSimulation(scenario, 0));
    const double dt = scenario.simulation.step;
    while (simulator.time() < applied.simulatedTime - 0.5 * dt) simulator.step();
    if (change) simulator.controller().parameters().set(applied.name, applied.value);
    while (simulator.recording().rowCount() < live.rowCount()) simulator.step();
    return simulator.recording();
  };
  const armlab::Recording withChange = rerun(true);
  const armlab::Recording without = rerun(false);
  double differenceFromChanged = 0, differenceFromUnchanged = 0;
  for (int j = 0; j < live.dof(); ++j) {
    const auto& tau = live.column(live.torqueColumn(j)).values;
    for (std::size_t r = 0; r < live.rowCount(); ++r) {
      differenceFromChanged = std::max(differenceFromChanged, std::abs(tau[r] - withChange.column(live.torqueColumn(j)).values[r]));
      differenceFromUnchanged = std::max(differenceFromUnchanged, std::abs(tau[r] - without.column(live.torqueColumn(j)).values[r]));
    }
  }
  EXPECT_LT(differenceFromChanged, 1e-9);
  EXPECT_GT(differenceFromUnchanged, 1e-3) << "the gain change did not change the torque";
  // The scenario follows the sliders, so a reset or a saved file keeps the tuned gain.
  EXPECT_EQ(window->scenario().controllers[0].parameters.at(applied.name).front(), applied.value);
}

TEST(WorkbenchWindow, ExportsWriteValidPngSvgPdfCsvAndMat) {
  auto window = makeWindow();
  ASSERT_TRUE(window->setScenario(defaultScenario(2.0)));
  window->setSpeed(0.0);
  window->play();
  ASSERT_TRUE(waitUntil([&] { return window->latestTime() >= 2.0 - 1e-9; }));
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());

  const QString png = dir.filePath("torque.png"), svg = dir.filePath("torque.svg"), pdf = dir.filePath("torque.pdf");
  ASSERT_TRUE(window->exportChart(ChartQuantity::Torque, 0, png)) << window->lastError().toStdString();
  ASSERT_TRUE(window->exportChart(ChartQuantity::Torque, 0, svg)) << window->lastError().toStdString();
  ASSERT_TRUE(window->exportChart(ChartQuantity::Torque, 0, pdf)) << window->lastError().toStdString();
  const QImage image(png);
  EXPECT_FALSE(image.isNull());
  EXPECT_GT(image.width(), 100);
  QSvgRenderer svgRenderer(svg);
  EXPECT_TRUE(svgRenderer.isValid());
  EXPECT_LT(QFileInfo(svg).size(), 400 * 1024) << "the vector export is not decimated";
  const QByteArray pdfBytes = readAll(pdf);
  EXPECT_TRUE(pdfBytes.startsWith("%PDF-"));
  EXPECT_TRUE(pdfBytes.trimmed().endsWith("%%EOF"));

  const QString csv = dir.filePath("run.csv");
  ASSERT_TRUE(window->exportCsv(csv, false)) << window->lastError().toStdString();
  const armlab::Recording recording = window->runner().copyRecordings().front();
  QFile csvFile(csv);
  ASSERT_TRUE(csvFile.open(QIODevice::ReadOnly));
  QTextStream csvText(&csvFile);
  const QStringList header = csvText.readLine().split(',');
  EXPECT_EQ(header.size(), recording.columnCount());
  EXPECT_TRUE(header.front().startsWith("t")) << header.front().toStdString();
  std::size_t rows = 0;
  double lastTime = -1;
  while (!csvText.atEnd()) {
    const QStringList cells = csvText.readLine().split(',');
    ASSERT_EQ(cells.size(), recording.columnCount());
    bool ok = false;
    lastTime = cells.front().toDouble(&ok);
    ASSERT_TRUE(ok);
    ++rows;
  }
  EXPECT_EQ(rows, recording.rowCount());
  EXPECT_NEAR(lastTime, 2.0, 1e-9);

  // Zoomed range: only rows inside the charts' time axis.
  window->chart(ChartQuantity::Position, 0)->timeAxis()->setRange(0.5, 1.0);
  window->setFollowing(false);
  const QString zoomed = dir.filePath("zoomed.csv");
  ASSERT_TRUE(window->exportCsv(zoomed, true));
  QFile zoomedFile(zoomed);
  ASSERT_TRUE(zoomedFile.open(QIODevice::ReadOnly));
  QTextStream zoomedText(&zoomedFile);
  zoomedText.readLine();
  std::size_t zoomedRows = 0;
  while (!zoomedText.atEnd()) {
    const double t = zoomedText.readLine().section(',', 0, 0).toDouble();
    EXPECT_GE(t, 0.5 - 1e-12);
    EXPECT_LE(t, 1.0 + 1e-12);
    ++zoomedRows;
  }
  EXPECT_NEAR(static_cast<double>(zoomedRows), 0.5 / window->scenario().simulation.step + 1, 1.0);

  // MAT-file read back through matio: the torque column equals the recording.
  const QString mat = dir.filePath("run.mat");
  ASSERT_TRUE(window->exportMat(mat)) << window->lastError().toStdString();
  mat_t* file = Mat_Open(mat.toLocal8Bit().constData(), MAT_ACC_RDONLY);
  ASSERT_NE(file, nullptr);
  matvar_t* tau = Mat_VarRead(file, "CTC_tau1");
  ASSERT_NE(tau, nullptr);
  ASSERT_EQ(tau->dims[0], recording.rowCount());
  const double* values = static_cast<const double*>(tau->data);
  const auto& expected = recording.column(recording.torqueColumn(0)).values;
  for (std::size_t r = 0; r < recording.rowCount(); r += 97) EXPECT_EQ(values[r], expected[r]);
  Mat_VarFree(tau);
  Mat_Close(file);

  const QString report = dir.filePath("report");
  ASSERT_TRUE(window->writeReport(report)) << window->lastError().toStdString();
  for (const char* name : {"report.md", "metrics.csv", "scenario.json", "torque_q2.svg", "position_q1.png"})
    EXPECT_TRUE(QFileInfo::exists(QDir(report).filePath(name))) << name;
  EXPECT_NO_THROW(armlab::loadScenario(QDir(report).filePath("scenario.json").toStdString()));
}

TEST(WorkbenchWindow, FailedExportNamesTheProblemAndLeavesNoFile) {
  auto window = makeWindow();
  EXPECT_FALSE(window->exportChart(ChartQuantity::Error, 0, "/nonexistent-folder/chart.png"));
  EXPECT_TRUE(window->lastError().contains("/nonexistent-folder/chart.png")) << window->lastError().toStdString();
  QTemporaryDir dir;
  EXPECT_FALSE(window->exportChart(ChartQuantity::Error, 0, dir.filePath("chart.bmpx")));
  EXPECT_TRUE(window->lastError().contains(".bmpx"));
  EXPECT_FALSE(QFileInfo::exists(dir.filePath("chart.bmpx")));
}

TEST(WorkbenchWindow, BadScenarioFileShowsAnErrorAndKeepsTheCurrentScenario) {
  auto window = makeWindow();
  QTemporaryDir dir;
  const QString broken = dir.filePath("broken.json");
  {
    QFile file(broken);
    ASSERT_TRUE(file.open(QIODevice::WriteOnly));
    file.write("{ \"robot\": { \"kind\": \"two_link\" }, \"controllers\": [ { \"kind\": ");
  }
  const QString unknown = dir.filePath("unknown.json");
  {
    armlab::Scenario s;
    s.controllers[0].kind = "no_such_controller";
    QFile file(unknown);
    ASSERT_TRUE(file.open(QIODevice::WriteOnly));
    file.write(QByteArray::fromStdString(armlab::serializeScenario(s)));
  }
  const std::string before = armlab::serializeScenario(window->scenario());
  EXPECT_FALSE(window->loadScenarioFile(broken));
  EXPECT_TRUE(window->lastError().contains("broken.json")) << window->lastError().toStdString();
  EXPECT_TRUE(window->findChild<QLabel*>("errorBanner")->isVisibleTo(window.get()));
  EXPECT_FALSE(window->loadScenarioFile(unknown));
  EXPECT_TRUE(window->lastError().contains("no_such_controller")) << window->lastError().toStdString();
  EXPECT_FALSE(window->loadScenarioFile(dir.filePath("missing.json")));
  EXPECT_EQ(armlab::serializeScenario(window->scenario()), before);
  // The window still runs.
  window->setSpeed(0.0);
  window->play();
  EXPECT_TRUE(waitUntil([&] { return window->latestTime() > 0.1; }));
}

TEST(WorkbenchWindow, DivergingRunShowsTheMessageAndKeepsTheRecordedData) {
  auto window = makeWindow();
  armlab::Scenario s = defaultScenario(5.0);
  s.simulation.stateBound = 1.6;  // q̇ along (4.103) starts at 1.19 rad/s and leaves this bound later in the run
  ASSERT_TRUE(window->setScenario(s));
  window->setSpeed(0.0);
  window->play();
  ASSERT_TRUE(waitUntil([&] { return window->lastError().contains("diverged"); })) << window->lastError().toStdString();
  const armlab::Recording kept = window->runner().copyRecordings().front();
  EXPECT_GT(kept.rowCount(), 10u);
  EXPECT_EQ(window->history(0).size(), kept.rowCount()) << "the charts lost samples recorded before the stop";
  QTemporaryDir dir;
  EXPECT_TRUE(window->exportCsv(dir.filePath("kept.csv"), false));
}

TEST(WorkbenchWindow, LongRunKeepsTheDisplayMemoryBounded) {
  auto window = makeWindow();
  ASSERT_TRUE(window->setScenario(defaultScenario(120.0)));
  window->setSpeed(0.0);
  window->play();
  ASSERT_TRUE(waitUntil([&] { return window->latestTime() > 40.0; }, 60000));
  const std::size_t bytesAt40 = window->history(0).memoryBytes();
  ASSERT_TRUE(waitUntil([&] { return window->latestTime() >= 120.0 - 1e-9; }, 120000));
  ASSERT_TRUE(waitUntil([&] { return !window->runner().playing(); }));
  const auto& history = window->history(0);
  EXPECT_LE(history.size(), history.capacity());
  EXPECT_EQ(history.memoryBytes(), bytesAt40);  // 40 s at 1 kHz already filled the bins; nothing grew since
  EXPECT_GT(history.samplesPerBin(), 1u);
  // What the charts hold stays at about two points per pixel column (once redrawn: while streaming, a chart's
  // settled part may still be the one decimated for its previous width).
  window->setFollowing(false);
  auto* chart = window->chart(ChartQuantity::Torque, 0);
  chart->timeAxis()->setRange(0, 120);
  bool redrawn = false;
  QObject::connect(window.get(), &MainWindow::redrawn, [&] { redrawn = true; });
  window->setFollowing(false);
  ASSERT_TRUE(waitUntil([&] { return redrawn && chart->series(0)->count() > 0; }));
  EXPECT_LE(chart->series(0)->count(), 2 * chart->plotColumns() + 8);
}

// Issue 3: a long run's full-rate recording moves to disk as it goes, so the runner's memory stays bounded, and the
// export still holds every row, equal to a headless run of the same scenario.
TEST(WorkbenchWindow, LongRunSpillsTheRecordingToDiskAndStillExportsEveryRow) {
  auto window = makeWindow();
  const armlab::Scenario scenario = defaultScenario(120.0);
  ASSERT_TRUE(window->setScenario(scenario));
  window->setSpeed(0.0);
  window->play();
  std::size_t mostInMemory = 0;
  ASSERT_TRUE(waitUntil([&] {
    mostInMemory = std::max(mostInMemory, window->recordingBytes());
    return window->latestTime() >= 120.0 - 1e-9 && !window->runner().playing();
  }, 180000));

  armlab::Simulator headless(armlab::buildSimulation(scenario, 0));
  while (headless.status() == armlab::SimulationStatus::Running) headless.step();
  const armlab::Recording& expected = headless.recording();
  const std::size_t rowBytes = static_cast<std::size_t>(expected.columnCount()) * sizeof(double);
  // Bounded: the spill threshold plus what arrives between two hand-offs (bursts of at most kMaxStepsPerBurst
  // steps; bounded by 8 ms of wall time alone, a burst grew with the machine's and the model's speed and broke this
  // bound once the 2-link run passed 6,000× real time), far below 120 s of rows.
  static_assert(armlab::gui::SimulationRunner::kMaxStepsPerBurst * 4 <= 20000);
  EXPECT_LE(mostInMemory, (armlab::gui::SimulationRunner::kDefaultSpillThresholdRows + 20000) * rowBytes);
  EXPECT_LT(mostInMemory, expected.rowCount() * rowBytes / 3);
  EXPECT_GT(window->spilledRecordingBytes(), expected.rowCount() * rowBytes / 2) << "nothing was spilled";

  const armlab::Recording whole = window->runner().copyRecordings().front();
  const double dt = scenario.simulation.step;
  ASSERT_EQ(whole.rowCount(), static_cast<std::size_t>(std::llround(120.0 / dt)) + 1);
  ASSERT_EQ(whole.rowCount(), expected.rowCount());
  ASSERT_EQ(whole.columnCount(), expected.columnCount());
  for (int c = 0; c < whole.columnCount(); ++c)
    ASSERT_EQ(whole.column(c).values, expected.column(c).values) << "column " << whole.column(c).name;

  // The CSV export reads the spilled rows back too: every row, the values as recorded.
  QTemporaryDir dir;
  const QString csv = dir.filePath("long.csv");
  ASSERT_TRUE(window->exportCsv(csv, false)) << window->lastError().toStdString();
  QFile file(csv);
  ASSERT_TRUE(file.open(QIODevice::ReadOnly));
  QTextStream text(&file);
  text.readLine();
  std::size_t rows = 0;
  const auto& tau = expected.column(expected.torqueColumn(0)).values;
  while (!text.atEnd()) {
    const QStringList cells = text.readLine().split(',');
    ASSERT_EQ(cells.size(), expected.columnCount());
    if (rows % 9973 == 0) {
      EXPECT_EQ(cells[expected.torqueColumn(0)].toDouble(), tau[rows]) << "row " << rows;
    }
    ++rows;
  }
  EXPECT_EQ(rows, expected.rowCount());
}

TEST(WorkbenchWindow, InverseKinematicsTabRunsAThesisExperimentAndShowsItsSolution) {
  auto window = makeWindow();
  window->showTab(1);
  armlab::gui::IkTab* tab = window->ikTab();
  tab->runPreset("two_link_fuzzy_vs_dls");
  ASSERT_TRUE(waitUntil([&] { return !tab->busy() && tab->result().has_value(); }, 60000)) << window->lastError().toStdString();
  const armlab::IkPresetResult& result = *tab->result();
  ASSERT_EQ(result.runs.size(), 2u);
  // The joint chart shows the solution of the selected solver, ending where the run ends.
  auto* jointChart = tab->findChildren<armlab::widgets::TimeSeriesChart*>().value(0);
  ASSERT_NE(jointChart, nullptr);
  ASSERT_EQ(jointChart->seriesCount(), 2);
  const auto points = jointChart->series(0)->points();
  ASSERT_FALSE(points.isEmpty());
  EXPECT_NEAR(points.back().y(), result.runs[0].run.q.back()[0], 1e-12);
  tab->runPreset("no_such_experiment");
  ASSERT_TRUE(waitUntil([&] { return !tab->busy(); }, 10000));
  EXPECT_TRUE(window->lastError().contains("no_such_experiment")) << window->lastError().toStdString();
}

// Issue 14 item 4: the IK tab's scenario editor reaches every constant. It starts from the 2-link §3.2.1 template
// (the preset's PD-fuzzy run, same numbers); a changed constant (ke) changes the run; an unknown key is refused by its
// path and nothing runs; a SCARA SMC+PD template with another β runs that method there.
TEST(WorkbenchWindow, IkScenarioEditorRunsAnyConstantAndRefusesBadKeysByName) {
  auto window = makeWindow();
  window->showTab(1);
  armlab::gui::IkTab* tab = window->ikTab();
  QDialog* editor = tab->scenarioEditor();
  auto* text = editor->findChild<QPlainTextEdit*>("ikScenarioText");
  auto* run = editor->findChild<QPushButton*>("ikScenarioRun");
  auto* message = editor->findChild<QLabel*>("ikScenarioMessage");
  ASSERT_TRUE(text && run && message);
  const auto runAndWait = [&] {
    run->click();
    return waitUntil([&] { return !tab->busy() && tab->result().has_value(); }, 60000);
  };
  const auto figure = [&](const std::string& key) {
    for (const auto& [name, value] : tab->result()->figures)
      if (name == key) return value;
    return std::nan("");
  };
  ASSERT_TRUE(text->toPlainText().contains("\"ke\": 0.3")) << text->toPlainText().toStdString();
  ASSERT_TRUE(runAndWait()) << message->text().toStdString();
  ASSERT_EQ(tab->result()->runs.size(), 1u);
  EXPECT_EQ(tab->result()->runs.front().label, "fuzzy_pd");
  const double defaultIae = figure("fuzzy_pd.iae_x");
  bool compared = false;
  for (const auto& [name, value] : armlab::runIkPreset("two_link_fuzzy_vs_dls").figures)
    if (name == "fuzzy_pd.iae_x") {
      EXPECT_EQ(defaultIae, value);
      compared = true;
    }
  EXPECT_TRUE(compared);

  text->setPlainText(text->toPlainText().replace("\"ke\": 0.3", "\"ke\": 0.45"));
  ASSERT_TRUE(runAndWait()) << message->text().toStdString();
  EXPECT_GT(std::abs(figure("fuzzy_pd.iae_x") - defaultIae), 1e-6);

  text->setPlainText(text->toPlainText().replace("\"ke\":", "\"kee\":"));
  run->click();
  EXPECT_FALSE(tab->busy());
  EXPECT_TRUE(message->text().contains("fuzzy.kee")) << message->text().toStdString();

  auto* model = editor->findChild<QComboBox*>("ikScenarioModel");
  auto* method = editor->findChild<QComboBox*>("ikScenarioMethod");
  model->setCurrentIndex(model->findData("scara"));
  method->setCurrentIndex(method->findData("smc_pd"));
  for (QPushButton* button : editor->findChildren<QPushButton*>())
    if (button->text() == "Template") button->click();
  ASSERT_TRUE(text->toPlainText().contains("scara_3_56")) << text->toPlainText().toStdString();
  text->setPlainText(text->toPlainText().replace("\"duration\": 10.0", "\"duration\": 0.5").replace("\"beta\": 50.0", "\"beta\": 20.0"));
  ASSERT_TRUE(text->toPlainText().contains("\"beta\": 20.0")) << text->toPlainText().toStdString();
  ASSERT_TRUE(runAndWait()) << message->text().toStdString();
  EXPECT_EQ(tab->result()->model, "scara");
  EXPECT_EQ(tab->result()->runs.front().label, "smc_pd");
  EXPECT_NEAR(tab->result()->runs.front().run.time.back(), 0.5, 1e-9);
}

// Issue 3: in the IK tab's drag mode, a mouse drag in the 3D view moves the target on the plane through it and the
// solver follows: FK of the solution at the new target when reachable, a clear "unreachable" beyond the reach.
TEST(WorkbenchWindow, DraggingTheIkTargetInTheViewReSolvesLive) {
  auto window = makeWindow(true);
  ASSERT_TRUE(QTest::qWaitForWindowExposed(window.get()));
  window->showTab(1);
  armlab::gui::IkTab* tab = window->ikTab();
  auto* view = window->findChild<armlab::gui::OsgViewWidget*>("view3d");
  ASSERT_NE(view, nullptr);
  auto* toggle = tab->findChild<QCheckBox*>("ikDragTarget");
  ASSERT_NE(toggle, nullptr);
  toggle->setChecked(true);
  ASSERT_TRUE(tab->dragMode());
  ASSERT_EQ(tab->dragChain()->name(), "planar_2link");  // the first model: links of 1 m, reach 2 m
  ASSERT_TRUE(tab->dragResult().has_value());
  QCoreApplication::processEvents();
  EXPECT_TRUE(view->planeDrag());
  const Eigen::Vector3d start = tab->dragTarget();
  const armlab::Vector startQ = tab->dragResult()->q;

  // Drag from the current target to a reachable point of the plane z = start.z, through a midpoint.
  const auto screen = [&](const Eigen::Vector3d& p) { return view->widgetPosition(osg::Vec3d(p.x(), p.y(), p.z())).toPoint(); };
  const Eigen::Vector3d reachable(0.6, 1.3, start.z());
  const QPoint from = screen(start), to = screen(reachable);
  ASSERT_TRUE(view->rect().contains(from) && view->rect().contains(to)) << "points off the view";
  QTest::mousePress(view, Qt::LeftButton, {}, from);
  QTest::mouseMove(view, (from + to) / 2);
  QTest::mouseMove(view, to);
  QTest::mouseRelease(view, Qt::LeftButton, {}, to);
  const Eigen::Vector3d moved = tab->dragTarget();
  EXPECT_NEAR(moved.z(), start.z(), 1e-9) << "the target left its plane";
  EXPECT_LT((moved - reachable).norm(), 0.03) << "the target is not under the mouse";  // about a pixel
  const armlab::IkResult& solved = *tab->dragResult();
  EXPECT_EQ(solved.status, armlab::IkStatus::converged) << armlab::toString(solved.status);
  const Eigen::Vector3d reached = armlab::forwardKinematics(*tab->dragChain(), solved.q).translation();
  EXPECT_LT((reached - moved).norm(), 1e-5);
  EXPECT_GT((solved.q - startQ).norm(), 0.1) << "the joints did not follow the target";
  EXPECT_TRUE(tab->findChild<QLabel*>("ikDragStatus")->text().contains("converged"));

  // Beyond the 2 m reach: the closest point, stretched towards the target, and the status says so.
  const Eigen::Vector3d far(2.3, 0.8, start.z());
  QTest::mousePress(view, Qt::LeftButton, {}, to);
  QTest::mouseMove(view, screen(far));
  QTest::mouseRelease(view, Qt::LeftButton, {}, screen(far));
  const armlab::IkResult& out = *tab->dragResult();
  EXPECT_EQ(out.status, armlab::IkStatus::unreachable) << armlab::toString(out.status);
  const Eigen::Vector3d target = tab->dragTarget();
  const Eigen::Vector3d closest = 2.0 * target / target.norm();
  EXPECT_LT((out.achieved.translation() - closest).norm(), 1e-3);
  EXPECT_TRUE(tab->findChild<QLabel*>("ikDragStatus")->text().contains("unreachable"));

  // Leaving drag mode gives the left button back to the orbit.
  toggle->setChecked(false);
  EXPECT_FALSE(view->planeDrag());
}

// Ctrl + left drag moves the IK target up and down the vertical line through it (the horizontal plane cannot
// change its height): on the SCARA the stroke d3 follows; the next plain drag moves on the plane at the new height.
TEST(WorkbenchWindow, CtrlDraggingTheIkTargetChangesItsHeight) {
  auto window = makeWindow(true);
  ASSERT_TRUE(QTest::qWaitForWindowExposed(window.get()));
  window->showTab(1);
  armlab::gui::IkTab* tab = window->ikTab();
  auto* view = window->findChild<armlab::gui::OsgViewWidget*>("view3d");
  auto* model = tab->findChild<QComboBox*>("ikDragModel");
  ASSERT_TRUE(view && model);
  model->setCurrentIndex(model->findData("scara"));
  tab->findChild<QCheckBox*>("ikDragTarget")->setChecked(true);
  ASSERT_TRUE(tab->dragMode());
  ASSERT_EQ(tab->dragChain()->name(), "scara");
  QCoreApplication::processEvents();
  const Eigen::Vector3d start = tab->dragTarget();
  const armlab::Vector startQ = tab->dragResult()->q;
  const auto screen = [&](const Eigen::Vector3d& p) { return view->widgetPosition(osg::Vec3d(p.x(), p.y(), p.z())).toPoint(); };

  // The height 3 m of stroke away (the view is framed to the arm with its stroke counted as long as the links).
  armlab::Vector strokeMoved = startQ;
  strokeMoved[2] += 3.0;
  const Eigen::Vector3d raised = armlab::forwardKinematics(*tab->dragChain(), strokeMoved).translation();
  ASSERT_NEAR((raised - start).head<2>().norm(), 0.0, 1e-9) << "the stroke is not vertical";
  // Grab a little beside the target (a relative drag: the target must not jump to the mouse), then drag.
  const QPoint grab = screen(start) + QPoint(6, 0);
  const QPoint to = screen(raised) + QPoint(6, 0);
  const double pixels = (to - grab).manhattanLength();
  ASSERT_GT(pixels, 6) << "3 m is too few pixels to test";
  const double metresPerPixel = std::abs(raised.z() - start.z()) / pixels;
  QTest::mousePress(view, Qt::LeftButton, Qt::ControlModifier, grab);
  EXPECT_LT((tab->dragTarget() - start).norm(), 1e-12) << "a Ctrl press moved the target";
  QTest::mouseMove(view, (grab + to) / 2, Qt::ControlModifier);
  QTest::mouseMove(view, to, Qt::ControlModifier);
  QTest::mouseRelease(view, Qt::LeftButton, Qt::ControlModifier, to);
  const Eigen::Vector3d moved = tab->dragTarget();
  EXPECT_NEAR(moved.x(), start.x(), 1e-9) << "a vertical drag moved the target across";
  EXPECT_NEAR(moved.y(), start.y(), 1e-9);
  // Integer mouse positions: within a pixel of the height dragged to.
  EXPECT_NEAR(moved.z(), raised.z(), metresPerPixel) << "the height does not follow the mouse";
  const armlab::IkResult& solved = *tab->dragResult();
  ASSERT_EQ(solved.status, armlab::IkStatus::converged) << armlab::toString(solved.status);
  EXPECT_LT((armlab::forwardKinematics(*tab->dragChain(), solved.q).translation() - moved).norm(), 1e-5);
  EXPECT_NEAR(solved.q[2], strokeMoved[2], metresPerPixel) << "the stroke d3 did not take the height";

  // A plain drag now moves on the horizontal plane at the new height.
  const Eigen::Vector3d acrossFar = moved + Eigen::Vector3d(0.6, -0.6, 0);  // inside the view framed to the arm
  ASSERT_TRUE(view->rect().contains(screen(acrossFar)));
  QTest::mousePress(view, Qt::LeftButton, {}, screen(moved));
  QTest::mouseMove(view, screen(acrossFar));
  QTest::mouseRelease(view, Qt::LeftButton, {}, screen(acrossFar));
  EXPECT_NEAR(tab->dragTarget().z(), moved.z(), 1e-9) << "the plane did not follow the new height";
  // Under the mouse, within a pixel or two on screen (the plane at the new height is seen at a grazing angle, so a
  // pixel there spans more than on the vertical line).
  EXPECT_LE((screen(tab->dragTarget()) - screen(acrossFar)).manhattanLength(), 2);
}

TEST(WorkbenchWindow, LmiGainsReachTheHybridControllerOfTheNextRun) {
  auto window = makeWindow();
  armlab::Scenario s = defaultScenario(1.0);
  s.controllers = {armlab::ControllerSpec{"ctc", "", {}}, armlab::ControllerSpec{"hybrid", "", {}}};
  ASSERT_TRUE(window->setScenario(s));
  armlab::gui::LmiTab* tab = window->lmiTab();
  tab->compute();
  ASSERT_TRUE(waitUntil([&] { return !tab->busy() && tab->synthesis().has_value(); }, 60000)) << window->lastError().toStdString();
  const armlab::lmi::GainSynthesis& synthesis = *tab->synthesis();
  if (synthesis.status != armlab::lmi::SdpStatus::Optimal) GTEST_SKIP() << "no SDP solver in this build: " << synthesis.message;
  // γ grows with the bound (E14) over the computed curve.
  double previous = 0;
  for (const armlab::lmi::TradeOffPoint& p : tab->curve())
    if (p.status == armlab::lmi::SdpStatus::Optimal) {
      EXPECT_GE(p.gamma, previous - 1e-6);
      previous = p.gamma;
    }
  const std::vector<double> kp(synthesis.kp.data(), synthesis.kp.data() + synthesis.kp.size());
  const std::vector<double> kv(synthesis.kv.data(), synthesis.kv.data() + synthesis.kv.size());
  ASSERT_EQ(window->applyLmiGains(kp, kv), 1);
  // The hybrid's sliders (and the scenario) now carry the synthesized gains; CTC's are untouched.
  EXPECT_EQ(window->scenario().controllers[1].parameters.at("kp"), kp);
  EXPECT_EQ(window->scenario().controllers[1].parameters.at("kv"), kv);
  EXPECT_EQ(window->scenario().controllers[0].parameters.count("kp"), 0u);
  EXPECT_NEAR(window->gainPanel()->spinBox(1, "kp1")->value(), kp[0], 1e-3 * std::max(1.0, kp[0]));
}

// The final metrics table (every metric of metricDescriptors for four controllers) fits the panel's width: it
// scrolled sideways when each metric was a column.
TEST(MetricsPanelTest, FinalMetricsTableFitsThePanelWidth) {
  application();
  armlab::widgets::MetricsPanel panel;
  panel.resize(430, 420);
  panel.setControllers({"CTC", "SMC (sat)", "P-SMC", "Hybrid CTC-SMC"}, {Qt::blue, Qt::red, Qt::green, Qt::darkYellow}, 2);
  std::vector<armlab::RunMetrics> metrics(4);
  for (std::size_t c = 0; c < metrics.size(); ++c) {
    metrics[c].joints.resize(2);
    for (auto& joint : metrics[c].joints) joint.iae = 0.0081412 * static_cast<double>(c + 1), joint.chattering = 123.456;
  }
  panel.setFinalMetrics(metrics);
  panel.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  QCoreApplication::processEvents();
  QTableWidget* table = panel.table();
  EXPECT_EQ(table->columnCount(), 5);  // metric, then one per controller
  EXPECT_EQ(table->rowCount(), static_cast<int>(armlab::metricDescriptors().size()) * 2);
  EXPECT_EQ(table->horizontalScrollBar()->maximum(), 0) << "the table scrolls sideways";
  // Each controller's name is on its header, one word per line, every line within its column.
  const QFontMetrics headerMetrics(table->horizontalHeader()->font());
  for (int c = 1; c < table->columnCount(); ++c) {
    const QString text = table->horizontalHeaderItem(c)->text();
    EXPECT_EQ(QString(text).replace('\n', ' '), table->horizontalHeaderItem(c)->toolTip());
    for (const QString& line : text.split('\n'))
      EXPECT_LE(headerMetrics.horizontalAdvance(line), table->columnWidth(c)) << line.toStdString();
  }
  // The numbers are not elided: each value column is wider than its widest number.
  for (int c = 1; c < table->columnCount(); ++c)
    for (int r = 0; r < table->rowCount(); ++r) {
      if (const QTableWidgetItem* item = table->item(r, c)) {
        EXPECT_GE(table->columnWidth(c), QFontMetrics(table->font()).horizontalAdvance(item->text()) + 4) << r << "," << c;
      }
    }
}

// The live IAE table's numbers change at 4 Hz without re-measuring its columns (fixed widths that fit any number),
// and wait when the caller says its frame is busy.
TEST(MetricsPanelTest, LiveIaeTableKeepsItsColumnWidthsAndCanWait) {
  application();
  armlab::widgets::MetricsPanel panel;
  panel.resize(430, 420);
  panel.setControllers({"CTC", "P-SMC"}, {Qt::blue, Qt::green}, 2);
  panel.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  QTableWidget* table = panel.table();
  std::vector<int> widths;
  for (int c = 0; c < table->columnCount(); ++c) widths.push_back(table->columnWidth(c));
  panel.setLiveIae({{0.00123456, 0.2}, {12.3456, 0.9}});
  QCoreApplication::processEvents();
  EXPECT_TRUE(panel.lastLiveIaeChange().tableChanged);
  EXPECT_EQ(table->item(1, 2)->text(), "12.35");
  for (int c = 0; c < table->columnCount(); ++c) EXPECT_EQ(table->columnWidth(c), widths[static_cast<std::size_t>(c)]) << c;
  for (int c = 2; c < table->columnCount(); ++c)
    EXPECT_GE(table->columnWidth(c), QFontMetrics(table->font()).horizontalAdvance("8.888e-08"));
  QTest::qWait(300);  // past the 4 Hz period
  panel.setLiveIae({{0.002, 0.3}, {13.0, 1.0}}, false);
  EXPECT_FALSE(panel.lastLiveIaeChange().tableChanged);
  EXPECT_EQ(table->item(1, 2)->text(), "12.35");
  panel.setLiveIae({{0.002, 0.3}, {13.0, 1.0}});
  EXPECT_EQ(table->item(1, 2)->text(), "13");
}

// While streaming, a frame does at most one of the periodic extras (a chart rebuild, the IAE table's numbers, the
// status texts): frames with two of them went over 16 ms several times as often. The rule is checked over however
// many frames the machine draws until each extra has happened several times (issue 18: asserting a frame count in
// a window of wall time measured the machine, and failed under the sanitizers at 34 frames).
TEST(WorkbenchWindow, StreamingFramesDoAtMostOnePeriodicExtra) {
  auto window = makeWindow();
  armlab::Scenario s = defaultScenario(600.0);  // long enough never to end before the extras have been seen
  s.controllers.resize(2);
  s.controllers[1].kind = "smc_sat";
  ASSERT_TRUE(window->setScenario(s));
  window->setTimingMode(armlab::gui::TimingMode::NaturalFlush);
  window->play();
  constexpr std::size_t kSkipped = 10;  // the first frames fill the charts' first settled parts
  int rebuilds = 0, tables = 0, statuses = 0;
  std::size_t checked = kSkipped;
  const auto& frames = window->timings().detail;
  const auto check = [&] {
    for (; checked < frames.size(); ++checked) {
      const armlab::gui::FrameDetail& f = frames[checked];
      const bool rebuilt = !f.settledCharts.isEmpty() || !f.valueAxisFits.isEmpty();
      rebuilds += rebuilt, tables += f.iaeTableChanged, statuses += f.statusTextChanged;
      EXPECT_LE(int(rebuilt) + int(f.iaeTableChanged) + int(f.statusTextChanged), 1)
          << "frame " << checked << ": settled [" << f.settledCharts.toStdString() << "] fits ["
          << f.valueAxisFits.toStdString() << "] table " << f.iaeTableChanged << " status " << f.statusTextChanged;
    }
    // Each still happens (the charts step their time axis every simulated second, the table at 4 Hz, the status
    // at 10 Hz): it yields to the others, but is never starved.
    return rebuilds > 6 && tables > 6 && statuses > 15;
  };
  EXPECT_TRUE(waitUntil(check, 300000)) << frames.size() << " frames: " << rebuilds << " rebuilds, " << tables
                                        << " table updates, " << statuses << " status updates";
  window->pause();
}

// The IAE bars' log axis keeps a label at both end decades: Qt Charts labels whole powers from ceil(log10(min)) on,
// and log10(0.001) rounds to just above -3, so a range from exactly 0.001 lost its "0.001".
TEST(MetricsPanelTest, IaeLogAxisLabelsItsLowestAndHighestDecade) {
  application();
  armlab::widgets::MetricsPanel panel;
  panel.setControllers({"CTC", "P-SMC"}, {Qt::blue, Qt::green}, 2);
  const auto labelledDecades = [&](int& lowest, int& highest) {
    const QLogValueAxis* axis = panel.iaeAxis();
    lowest = static_cast<int>(std::ceil(std::log10(axis->min())));
    highest = static_cast<int>(std::floor(std::log10(axis->max())));
  };
  int lowest = 0, highest = 0;
  labelledDecades(lowest, highest);
  EXPECT_EQ(lowest, -3);  // the initial 0.001 … 1
  EXPECT_EQ(highest, 0);
  panel.setLiveIae({{0.004, 0.2}, {9.9, 0.9}});
  labelledDecades(lowest, highest);
  EXPECT_EQ(lowest, -3);
  EXPECT_EQ(highest, 1);
}

// The status texts (time and real-time factor at 10 Hz) change without laying the status bar out again.
TEST(WorkbenchWindow, StatusTextsDoNotReLayOutTheStatusBar) {
  auto window = makeWindow();
  ASSERT_TRUE(window->setScenario(defaultScenario(30.0)));
  struct LayoutCounter : QObject {
    int requests = 0;
    bool eventFilter(QObject*, QEvent* event) override {
      if (event->type() == QEvent::LayoutRequest) ++requests;
      return false;
    }
  } counter;
  window->play();
  ASSERT_TRUE(waitUntil([&] { return window->latestTime() > 0.2; }));
  QCoreApplication::processEvents();
  window->statusBar()->installEventFilter(&counter);
  const double from = window->latestTime();
  ASSERT_TRUE(waitUntil([&] { return window->latestTime() > from + 0.6; }));  // six status updates at 10 Hz
  window->pause();
  window->statusBar()->removeEventFilter(&counter);
  EXPECT_EQ(counter.requests, 0);
}

// The experiment row's solver picker lists the solvers of the last experiment run; before a run (drag mode opens
// without one) it says so instead of being an empty box.
TEST(WorkbenchWindow, IkSolverPickerSaysWhatItListsBeforeAnExperimentRuns) {
  auto window = makeWindow();
  window->showTab(1);
  armlab::gui::IkTab* tab = window->ikTab();
  tab->setDragMode(true);
  auto* runs = tab->findChild<QComboBox*>("ikRunSolver");
  ASSERT_NE(runs, nullptr);
  EXPECT_EQ(runs->count(), 0);
  EXPECT_FALSE(runs->isEnabled());
  EXPECT_FALSE(runs->placeholderText().isEmpty());
  tab->setDragMode(false);
  tab->runPreset("two_link_fuzzy_vs_dls");
  ASSERT_TRUE(waitUntil([&] { return !tab->busy() && tab->result().has_value(); }, 60000));
  EXPECT_EQ(runs->count(), 2);
  EXPECT_TRUE(runs->isEnabled());
}

// The benchmark's paint breakdown charges an event its own time: a registered widget's paint (children included)
// to that widget, and the window's update request, less the paints inside it, to the backing store and flush.
TEST(FrameProfilerTest, ChargesEachEventItsOwnTimeToItsPart) {
  application();
  QWidget window;
  auto* chart = new QWidget(&window);
  auto* viewport = new QWidget(chart);
  armlab::gui::FrameProfiler profiler;
  profiler.registerWidget(chart, "chart");
  const auto busy = [](int ms) {
    QElapsedTimer clock;
    clock.start();
    while (clock.elapsed() < ms) {
    }
  };
  QEvent updateRequest(QEvent::UpdateRequest);
  QPaintEvent paint(QRect(0, 0, 10, 10));
  // The test's own clocks around the same work: the profiler's parts are compared with them, not with fixed
  // limits (a loaded machine may stretch any section; issue 18).
  QElapsedTimer outerClock, innerClock;
  double outerMs = 0, innerMs = 0;
  profiler.beginFrame();
  outerClock.start();
  profiler.timed(&window, &updateRequest, [&] {
    busy(4);
    innerClock.start();
    profiler.timed(viewport, &paint, [&] {
      busy(20);
      return true;
    });
    innerMs = innerClock.nsecsElapsed() * 1e-6;
    return true;
  });
  outerMs = outerClock.nsecsElapsed() * 1e-6;
  const std::vector<double> parts = profiler.endFrame();
  const QStringList names = profiler.partNames();
  ASSERT_EQ(static_cast<int>(parts.size()), names.size());
  const double chartMs = parts[static_cast<std::size_t>(names.indexOf("chart"))];
  const double flushMs = parts[static_cast<std::size_t>(names.indexOf("backing_store_flush"))];
  EXPECT_GE(chartMs, 20.0);
  EXPECT_LE(chartMs, innerMs + 0.5) << "more than the paint's own time";
  EXPECT_GE(flushMs, 4.0);
  // Charged once: the two parts together are the update request's time, not more (the paint counted twice
  // would add its 20 ms again).
  EXPECT_LE(chartMs + flushMs, outerMs + 0.5) << "the paint inside the update request was charged twice";
  // Outside a frame nothing is charged.
  profiler.timed(viewport, &paint, [&] { return true; });
  profiler.beginFrame();
  for (double ms : profiler.endFrame()) EXPECT_EQ(ms, 0.0);
}
