// armlab: the desktop workbench (issue 3). With no arguments it opens ready to run the thesis's 2-link arm under
// CTC on trajectory (4.103). Options preset a scenario and start it, and --bench runs the timing mode used for
// the frame-time, latency and memory figures in docs/gui-engineering.md.
#include <QApplication>
#include <QCommandLineParser>
#include <QSlider>
#include <QTimer>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "armlab/control/registry.hpp"
#include "armlab/ik/ik_presets.hpp"
#include "armlab/scenario/presets.hpp"
#include "armlab/scenario/robot_defaults.hpp"
#include "armlab/util/error.hpp"
#include "armlab/util/process_memory.hpp"
#include "armlab/widgets/gain_panel.hpp"
#include "benchmark_mode.hpp"
#include "frame_profiler.hpp"
#include "ik_tab.hpp"
#include "lmi_tab.hpp"
#include "scenario_editor.hpp"
#include "tune_tab.hpp"
#include "main_window.hpp"

namespace {

/// Every robot kind the scenario format knows, from the registry (so a robot added there is listed here).
QString robotHelp() {
  QStringList kinds;
  for (const armlab::RobotInfo& info : armlab::robotKinds()) kinds << QString::fromStdString(info.kind);
  return "move the scenario to this robot (" + kinds.join(", ") +
         ") with defaults that run on it, as picking it in the window does";
}

/// The command line's options: one list for the help printed without a display and for the window's run.
struct CommandLine {
  QCommandLineOption preset{"preset", "open the named preset", "name"};
  QCommandLineOption robot{"robot", robotHelp(), "kind"};
  QCommandLineOption controllers{"controllers", "compare these controller kinds (comma separated)", "kinds"};
  QCommandLineOption disturbance{"disturbance", "disturbance kind (none, thesis_4_59, staged_c11)", "kind"};
  QCommandLineOption duration{"duration", "run duration (s)", "seconds"};
  QCommandLineOption run{"run", "start running at once"};
  QCommandLineOption ikPreset{"ik", "open the inverse-kinematics tab and run this chapter-3 experiment", "name"};
  QCommandLineOption ikDrag{"ik-drag", "open the inverse-kinematics tab with a target to drag in the 3D view"};
  QCommandLineOption lmi{"lmi", "open the LMI tab and synthesize gains"};
  QCommandLineOption tune{"tune", "open the Tune tab and tune the last controller's first two gains (100 runs)"};
  QCommandLineOption tuneIk{"tune-ik",
                            "open the Tune tab on the IK tab's scenario (at first the PD-fuzzy template) and tune its "
                            "membership peaks (100 runs, joint-rate weight 0.05)"};
  QCommandLineOption tuneRobust{"tune-robust",
                                "as --tune, robust over the draws of this tuning spec's \"robust\" object "
                                "(e.g. resources/tuning/s4_14_from_rest_ctc_robust.json)",
                                "spec"};
  QCommandLineOption scenarioTab{"scenario-tab",
                                 "open the scenario editor on this tab (" +
                                     armlab::gui::ScenarioEditor::tabNames().join(", ") + ")",
                                 "name"};
  QCommandLineOption no3d{"no-3d", "no embedded 3D view (machines without OpenGL)"};
  QCommandLineOption speed{"speed", "real-time factor (0: as fast as possible)", "factor"};
  QCommandLineOption bench{"bench", "timing mode: run this many seconds of wall time, then report and quit", "seconds"};
  QCommandLineOption benchReport{"bench-report", "write the timing report (JSON) here", "file"};
  QCommandLineOption benchRepaint{"bench-repaint",
                                  "timing mode: 'natural' (the paint each frame causes, default) or 'full' "
                                  "(every chart and view repainted in full each frame)", "how", "natural"};
  void addTo(QCommandLineParser& parser) const {
    parser.setApplicationDescription("ArmLab: robotic arm control workbench");
    parser.addHelpOption();
    parser.addPositionalArgument("scenario", "scenario JSON file to open");
    parser.addOptions({ikPreset, ikDrag, lmi, tune, tuneIk, tuneRobust, preset, robot, controllers, disturbance, duration, run, scenarioTab,
                       no3d, speed, bench, benchReport, benchRepaint});
  }
};

/// -h / --help / --help-all: printed from a QCoreApplication, so they need no display (a QApplication aborts in
/// the xcb plugin without one, issue 11).
bool asksForHelp(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help" || arg == "-help" || arg == "--help-all" || arg == "-?") return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const CommandLine options;
  if (asksForHelp(argc, argv)) {
    QCoreApplication helpOnly(argc, argv);
    QCoreApplication::setApplicationName("armlab");
    QCommandLineParser parser;
    options.addTo(parser);
    parser.process(helpOnly);  // prints the help and exits
    return 0;
  }
  // Mesa's software renderer (llvmpipe, e.g. under Xvfb) rasterizes on worker threads by default; the 3D view's
  // read-back waits for them every frame, and on a busy 2-core machine each wait can become a scheduling delay of
  // several ms (OSG frame max 95 ms vs 11 ms in 30 s benchmark runs, docs/gui-engineering.md). The view is small enough to
  // rasterize on its own render thread (osg_view_widget.hpp). Only if the user has not chosen; ignored by hardware
  // drivers.
  if (!qEnvironmentVariableIsSet("LP_NUM_THREADS")) qputenv("LP_NUM_THREADS", "0");
  armlab::keepFreedMemoryForReuse();  // runs are reset and re-run: reuse their memory (armlab/util/process_memory.hpp)
  armlab::gui::TimedApplication app(argc, argv);  // a QApplication that can time each frame's paint (--bench)
  QApplication::setApplicationName("armlab");
  QApplication::setOrganizationName("ArmLab");
  QCommandLineParser parser;
  options.addTo(parser);
  parser.process(app);
  const auto& [preset, robot, controllers, disturbance, duration, run, ikPreset, ikDrag, lmi, tune, tuneIk, tuneRobust,
               scenarioTab,
               no3d, speed, bench, benchReport, benchRepaint] = options;

  // Every option is checked before the window opens: a bad value is one line on stderr and exit 2 (a negative
  // --bench once became a negative timer interval that never fired).
  const auto fail = [](const std::string& message) {
    std::cerr << "armlab: error: " << message << "\n";
    std::exit(armlab::kExitBadInput);
  };
  const auto number = [&](const QCommandLineOption& option, double minimum, double maximum) {
    bool parsed = false;
    const double value = parser.value(option).toDouble(&parsed);
    const std::string name = "--" + option.names().first().toStdString();
    if (!parsed || !std::isfinite(value) || value < minimum || value > maximum)
      fail("option " + name + ": " + armlab::quoteInput(parser.value(option).toStdString()) + " is not a number in [" +
           QString::number(minimum).toStdString() + ", " + QString::number(maximum).toStdString() + "]");
    return value;
  };
  if (parser.isSet(bench)) number(bench, 0.1, 86400.0);
  if (parser.isSet(speed)) number(speed, 0.0, 1e6);
  if (parser.isSet(duration)) number(duration, 1e-6, 1e6);
  if (parser.isSet(scenarioTab) && !armlab::gui::ScenarioEditor::tabNames().contains(parser.value(scenarioTab).toLower()))
    fail("option --scenario-tab: " + armlab::quoteInput(parser.value(scenarioTab).toStdString()) + " is not one of: " +
         armlab::gui::ScenarioEditor::tabNames().join(", ").toStdString());
  if (parser.isSet(benchRepaint) && parser.value(benchRepaint) != "natural" && parser.value(benchRepaint) != "full")
    fail("option --bench-repaint: " + armlab::quoteInput(parser.value(benchRepaint).toStdString()) +
         " is not 'natural' or 'full'");
  if (parser.isSet(ikPreset)) {
    const std::string name = parser.value(ikPreset).toStdString();
    std::string known;
    bool found = false;
    for (const armlab::IkPresetInfo& info : armlab::ikPresets()) {
      found = found || info.name == name;
      known += (known.empty() ? "" : ", ") + info.name;
    }
    if (!found) fail("option --ik: unknown experiment " + armlab::quoteInput(name) + " (known: " + known + ")");
  }

  armlab::gui::MainWindow::Options windowOptions;
  windowOptions.with3dView = QGuiApplication::platformName() != "offscreen" && !parser.isSet(no3d);
  armlab::gui::MainWindow window(windowOptions);

  bool ok = true;
  if (!parser.positionalArguments().isEmpty()) ok = window.loadScenarioFile(parser.positionalArguments().first());
  armlab::Scenario scenario = window.scenario();
  bool changed = false;
  try {
    if (parser.isSet(preset)) scenario = armlab::loadPreset(parser.value(preset).toStdString()), changed = true;
  } catch (const std::exception& e) {
    // In the window's banner too, not only on stderr (issue 11: --preset nosuch reached stderr only).
    std::cerr << "armlab: " << e.what() << "\n";
    window.showError(QString::fromUtf8(e.what()));
    ok = false;
  }
  if (parser.isSet(controllers)) {
    scenario.controllers.clear();
    for (const QString& kind : parser.value(controllers).split(',', Qt::SkipEmptyParts)) {
      armlab::ControllerSpec spec;
      spec.kind = kind.trimmed().toStdString();
      scenario.controllers.push_back(spec);
    }
    changed = true;
  }
  if (parser.isSet(disturbance)) scenario.perturbations.disturbance.kind = parser.value(disturbance).toStdString(), changed = true;
  if (parser.isSet(duration)) scenario.simulation.duration = parser.value(duration).toDouble(), changed = true;
  try {
    // Last, so that the controllers asked for get the robot's gains.
    if (parser.isSet(robot)) scenario = armlab::scenarioForRobot(scenario, parser.value(robot).toStdString()), changed = true;
  } catch (const std::exception& e) {
    std::cerr << "armlab: " << e.what() << "\n";
    window.showError(QString::fromUtf8(e.what()));
    ok = false;
  }
  if (changed) ok = window.setScenario(scenario) && ok;
  if (parser.isSet(speed)) window.setSpeed(parser.value(speed).toDouble());
  // Shown once the scenario is in place (setting it after show laid out and painted the window twice), and drawn
  // once off screen before: that lays the window out and fills the glyph caches, so the first frame on screen costs
  // about what a later full repaint does. (The 3D view's first frame is drawn meanwhile on its render thread.)
  window.grab();
  window.show();
  if (!ok && parser.isSet(bench)) {
    std::cerr << "armlab: " << window.lastError().toStdString() << "\n";
    return 2;
  }
  if (parser.isSet(bench)) {
    const auto timing = parser.value(benchRepaint) == "full" ? armlab::gui::TimingMode::FullRepaint
                                                             : armlab::gui::TimingMode::NaturalFlush;
    auto* benchmark = new armlab::gui::BenchmarkMode(window, parser.value(bench).toDouble(), parser.value(benchReport), timing);
    QObject::connect(benchmark, &armlab::gui::BenchmarkMode::finished, &app, [&app](int code) { app.exit(code); });
    benchmark->start();
  } else if (parser.isSet(run)) {
    QTimer::singleShot(0, &window, [&window] { window.play(); });
  }
  if (parser.isSet(scenarioTab)) window.findChild<armlab::gui::ScenarioEditor*>()->showTab(parser.value(scenarioTab));
  if (parser.isSet(ikPreset)) {
    window.showTab(1);
    window.ikTab()->runPreset(parser.value(ikPreset));
  } else if (parser.isSet(ikDrag)) {
    window.showTab(1);
    window.ikTab()->setDragMode(true);
  } else if (parser.isSet(lmi)) {
    window.showTab(2);
    window.lmiTab()->compute();
  } else if (parser.isSet(tune) || parser.isSet(tuneRobust)) {
    window.showTab(4);
    window.tuneTab()->selectController(static_cast<int>(window.scenario().controllers.size()) - 1);
    // A spec that does not load leaves the tab's message on its status line and nothing running.
    if (!parser.isSet(tuneRobust) || window.tuneTab()->loadRobustFrom(parser.value(tuneRobust))) window.tuneTab()->run();
  } else if (parser.isSet(tuneIk)) {
    window.showTab(4);  // shown, the tab takes the IK tab's scenario
    window.tuneTab()->setTarget(armlab::gui::TuneTab::Target::Ik);
    window.tuneTab()->setJointRateWeight(0.05);  // resources/tuning/ik_two_link_fuzzy_membership.json's weight
    window.tuneTab()->run();
  }
  return app.exec();
}
