// armlab-cli urdf info FILE [--tip LINK] | urdf export ROBOT FILE [--drop-armature]: what the URDF importer makes
// of a file (the chain, its DH table, the masses, the warnings), and a DH-coded robot written as URDF (issue 13).
#include <iomanip>
#include <sstream>
#include <iostream>

#include "armlab/model/robot_library.hpp"
#include "armlab/model/urdf_import.hpp"
#include "armlab/util/error.hpp"
#include "cli_command.hpp"

namespace armlab::cli {
namespace {

const char* kUsage =
    "armlab-cli urdf info FILE [--tip LINK]\n"
    "  the serial chain read from FILE (root to LINK, or the file's single chain): joints, limits, friction,\n"
    "  armature (rotor inertia from <transmission>), the equivalent DH table, each moving body's mass, and\n"
    "  warnings (e.g. the triangle inequality)\n"
    "armlab-cli urdf export ROBOT FILE [--drop-armature]\n"
    "  writes the DH-coded robot ROBOT (planar_2link_chain, scara, puma560) as URDF, atomically; a rotor inertia\n"
    "  (armature) goes on the joint's <transmission> as Drake's <drake:rotor_inertia> (read back by the importer),\n"
    "  or is left out with --drop-armature\n"
    "In scenarios: \"robot\": {\"kind\": \"urdf\", \"file\": \"arm.urdf\", \"tip\": \"tool0\"} (file relative to the\n"
    "scenario's folder).";

int runInfo(const std::vector<std::string>& args) {
  std::string file;
  UrdfImportOptions options;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--tip") {
      require(i + 1 < args.size(), "urdf info: --tip needs a link name");
      options.tip = args[++i];
    } else if (!args[i].empty() && args[i][0] == '-') {
      throw InputError("urdf info: unknown option '" + args[i] + "'");
    } else {
      require(file.empty(), "urdf info: unexpected argument '" + args[i] + "'");
      file = args[i];
    }
  }
  require(!file.empty(), "urdf info: missing FILE");
  const UrdfRobot robot = importUrdfFile(file, options);
  const SerialChainDynamics& model = robot.dynamics;
  std::cout << "robot " << model.name() << ": " << model.dof() << " joints from '" << robot.rootLink << "' to '"
            << robot.tipLink << "'\n";
  std::cout << std::left << std::setw(16) << "joint" << std::setw(10) << "type" << std::setw(22) << "limits"
            << std::setw(16) << "moves link" << std::setw(11) << "mass [kg]" << std::setw(9) << "v" << std::setw(9)
            << "p" << std::setw(11) << "armature" << "DH (theta0 d a alpha)\n";
  for (int j = 0; j < model.dof(); ++j) {
    const DhJoint& joint = model.chain().joint(j);
    const auto index = static_cast<std::size_t>(j);
    std::ostringstream limits, dh;
    limits << std::setprecision(4) << joint.lowerLimit << " .. " << joint.upperLimit;
    dh << std::setprecision(5) << joint.thetaOffset << " " << joint.dOffset << " " << joint.a << " " << joint.alpha;
    std::cout << std::setw(16) << robot.jointNames[index] << std::setw(10)
              << (joint.type == JointType::revolute ? "revolute" : "prismatic") << std::setw(22) << limits.str()
              << std::setw(16) << robot.bodyLinks[index] << std::setw(11) << model.parameters().links[index].mass
              << std::setw(9) << model.parameters().viscous[j] << std::setw(9) << model.parameters().coulomb[j]
              << std::setw(11) << model.parameters().armature[j] << dh.str() << "\n";
  }
  for (const std::string& locked : robot.lockedJoints)
    std::cout << "locked at 0 (off the chain, its mass counted): " << locked << "\n";
  for (const std::string& warning : robot.warnings) std::cout << "warning: " << warning << "\n";
  return 0;
}

int runExport(const std::vector<std::string>& args) {
  std::vector<std::string> positional;
  bool dropArmature = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--drop-armature") dropArmature = true;
    else if (!args[i].empty() && args[i][0] == '-') throw InputError("urdf export: unknown option '" + args[i] + "'");
    else positional.push_back(args[i]);
  }
  require(positional.size() == 2, "urdf export: needs ROBOT and FILE");
  const auto robot = makeDynamicRobot(positional[0]);
  const auto* chain = dynamic_cast<const SerialChainDynamics*>(robot.get());
  require(chain != nullptr, "urdf export: '" + positional[0] + "' is not a serial chain");
  saveDhChainAsUrdf(*chain, positional[0], positional[1], dropArmature);
  std::cout << "wrote " << positional[1] << " (" << chain->dof() << " joints)\n";
  return 0;
}

int runUrdf(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h" ||
      (args.size() > 1 && (args[1] == "--help" || args[1] == "-h"))) {
    std::cout << kUsage << "\n";
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "info") return runInfo(args);
  if (args[0] == "export") return runExport(args);
  throw InputError("urdf: unknown subcommand '" + args[0] + "' (info, export)");
}

const CommandRegistrar registrar{
    CliCommand{"urdf", "read a URDF robot (info) or write a DH robot as URDF (export)", kUsage, runUrdf}};

}  // namespace
}  // namespace armlab::cli
