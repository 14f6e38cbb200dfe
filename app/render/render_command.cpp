// armlab-cli render SCENARIO --at T --png FILE: runs a scenario to time T and renders the arm scene headless
// through OSMesa (issue 3, item 6). SCENARIO is a scenario file or a preset name. Built into armlab-render, which
// armlab-cli runs for `render` (app/cli/render_launcher.cpp), so that armlab-cli loads no 3D libraries (issue 16).
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "armlab/scenario/presets.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/scenes/arm_scene.hpp"
#include "armlab/scenes/headless_renderer.hpp"
#include "armlab/scenes/robot_pose.hpp"
#include "armlab/scenes/urdf_visuals.hpp"
#include "armlab/util/atomic_file.hpp"
#include "armlab/util/error.hpp"
#include "cli_command.hpp"
#include "cli_options.hpp"
#include "render_usage.hpp"

namespace armlab::cli {
namespace {

int runRender(const std::vector<std::string>& args) {
  std::string scenarioName, pngPath, viewName = "home";
  double at = -1.0;
  int width = 800, height = 600, controllerIndex = 0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> const std::string& {
      require(i + 1 < args.size(), "render: " + a + " needs a value");
      return args[++i];
    };
    if (a == "--at") at = parseNumber(value(), a, 0.0, 1e6);
    else if (a == "--png") pngPath = parsePath(value(), a);
    else if (a == "--width") width = static_cast<int>(parseInteger(value(), a, 16, 8192));
    else if (a == "--height") height = static_cast<int>(parseInteger(value(), a, 16, 8192));
    else if (a == "--controller") controllerIndex = static_cast<int>(parseInteger(value(), a, 0, 1000));
    else if (a == "--view") viewName = value();
    else if (!a.empty() && a[0] == '-') throw InputError("render: unknown option " + quoteInput(a));
    else if (scenarioName.empty()) scenarioName = a;
    else throw InputError("render: unexpected argument " + quoteInput(a));
  }
  require(!scenarioName.empty(), "render: missing SCENARIO (a scenario file or a preset name)");
  require(!pngPath.empty(), "render: missing --png FILE");
  require(at >= 0.0, "render: missing --at T (seconds, ≥ 0)");
  require(viewName == "home" || viewName == "front", "render: --view must be 'home' or 'front', got " + quoteInput(viewName));
  checkOutputTarget(pngPath);

  const Scenario scenario =
      std::filesystem::exists(scenarioName) ? loadScenario(scenarioName) : loadPreset(scenarioName);
  require(controllerIndex >= 0 && controllerIndex < static_cast<int>(scenario.controllers.size()),
          "render: --controller " + std::to_string(controllerIndex) + " is outside 0…" +
              std::to_string(scenario.controllers.size() - 1));
  Simulator simulator(buildSimulation(scenario, controllerIndex));
  const DynamicsModel& plant = *simulator.setup().plant;
  require(scenes::canDraw(plant), "render: the robot '" + plant.name() + "' has no link geometry to draw");
  simulator.advanceTo(std::min(at, scenario.simulation.duration));
  if (simulator.status() == SimulationStatus::Diverged || simulator.status() == SimulationStatus::Failed)
    std::cerr << "render: " << simulator.message() << " (drawing the last state)\n";

  scenes::ArmScene scene;
  const scenes::ChainPose actual = scenes::robotPose(plant, simulator.position());
  scene.setReach(scenes::chainReach(actual));
  scene.setPose(actual, scenes::robotPose(plant, simulator.desired().position));
  // A URDF robot is drawn from its own visual elements when it has any (its DH frames otherwise).
  const std::optional<UrdfRobot> urdf = urdfRobotOf(scenario.robot);
  std::optional<scenes::UrdfVisuals> visuals;
  if (urdf && !urdf->visuals.empty()) {
    visuals.emplace(*urdf);
    visuals->setPose(simulator.position());
    scene.setRobotBody(visuals->root());
  }
  // The trail: the end effector over the last 5 s of the run.
  const Recording& recording = simulator.recording();
  const int dof = recording.dof();
  Vector q(dof);
  const std::size_t rows = recording.rowCount();
  const std::size_t stride = std::max<std::size_t>(1, rows / 2000);
  for (std::size_t r = 0; r < rows; r += stride) {
    if (recording.column(Recording::kTime).values[r] < simulator.time() - 5.0) continue;
    for (int j = 0; j < dof; ++j) q[j] = recording.column(recording.positionColumn(j)).values[r];
    scene.appendTrailPoint(scenes::robotPose(plant, q).endEffector.translation());
  }

  osg::Matrixd view, projection;
  if (viewName == "front") {
    scene.frontView(width, height, view, projection);
  } else {
    osg::Vec3d eye, center, up;
    scene.homeView(eye, center, up);
    view.makeLookAt(eye, center, up);
    projection.makePerspective(35.0, static_cast<double>(width) / height, 0.05 * scene.reach(), 20.0 * scene.reach());
  }
  scenes::HeadlessRenderer renderer(width, height);
  scenes::writePng(renderer.render(scene.root(), view, projection, scenes::ScenePalette::background), pngPath);
  std::cout << "rendered " << scenario.name << " at t = " << simulator.time() << " s to " << pngPath << "\n";
  return 0;
}

const CommandRegistrar registrar{CliCommand{"render", kRenderSummary, kRenderUsage, runRender}};

}  // namespace
}  // namespace armlab::cli
