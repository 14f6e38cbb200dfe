#include "armlab/model/robot_library.hpp"

#include <array>
#include <cmath>

#include "armlab/kinematics/models.hpp"
#include "armlab/util/error.hpp"

namespace armlab {

namespace {

// A solid bar of length `length` along x, section width (y) × height (z), its centre of mass at `centre`.
LinkInertia solidBarAlongX(double mass, double length, double width, double height, const Eigen::Vector3d& centre) {
  LinkInertia link;
  link.mass = mass;
  link.centreOfMass = centre;
  link.inertia = Eigen::Vector3d(mass * (width * width + height * height) / 12.0,
                                 mass * (length * length + height * height) / 12.0,
                                 mass * (length * length + width * width) / 12.0)
                     .asDiagonal();
  return link;
}

// A solid cylinder of radius r and length h along z, its centre of mass at `centre`.
LinkInertia solidCylinderAlongZ(double mass, double radius, double length, const Eigen::Vector3d& centre) {
  LinkInertia link;
  link.mass = mass;
  link.centreOfMass = centre;
  const double across = mass * (3.0 * radius * radius + length * length) / 12.0;
  link.inertia = Eigen::Vector3d(across, across, 0.5 * mass * radius * radius).asDiagonal();
  return link;
}

// One link of Corke's mdl_puma560: I = [Ixx, Iyy, Izz] about the centre of mass (products of inertia are zero),
// r the centre of mass in the link's DH frame; motor inertia Jm, gear ratio G, viscous B and Coulomb Tc± at the motor.
struct PumaLink {
  double mass;
  std::array<double, 3> centre;
  std::array<double, 3> inertia;
  double motorInertia, gearRatio, motorViscous, coulombPositive, coulombNegative;
};

}  // namespace

SerialChainDynamics makePlanarTwoLinkChain(const TwoLinkPhysicalParameters& p, bool gravity) {
  // Validates the lengths (InputError) before anything else uses them.
  KinematicChain chain = makePlanarTwoLink(p.length[0], p.length[1], "planar_2link_chain");
  SerialChainInertialParameters parameters;
  for (int i = 0; i < 2; ++i) {
    LinkInertia link;
    link.mass = p.mass[i];
    // DH frame i sits at the end of link i (x along the link), so the centre of mass lc_i from joint i is at
    // lc_i − l_i. Only the inertia about z enters the planar motion; a slender rod along x (Ixx = 0, Iyy = Izz)
    // keeps the tensor physical.
    link.centreOfMass = Eigen::Vector3d(p.centreOfMass[i] - p.length[i], 0.0, 0.0);
    link.inertia = Eigen::Vector3d(0.0, p.inertia[i], p.inertia[i]).asDiagonal();
    parameters.links.push_back(link);
  }
  parameters.viscous = Eigen::Vector2d(p.viscous[0], p.viscous[1]);
  parameters.coulomb = Eigen::Vector2d(p.coulomb[0], p.coulomb[1]);
  // (2.30): angles from the horizontal x axis, gravity along −y (G has cos q1).
  parameters.gravity = Eigen::Vector3d(0.0, -p.g, 0.0);
  return SerialChainDynamics("planar_2link_chain", std::move(chain), std::move(parameters), gravity);
}

SerialChainDynamics makeScaraDynamics(bool gravity) {
  const ScaraParameters geometry;  // Table 3.2, §3.3.5: a1 = 1, d1 = 0.1, a2 = 1, d4 = 1 (m)
  KinematicChain chain = makeScara(geometry);
  SerialChainInertialParameters parameters;
  const double section = 0.1;  // 0.1 m × 0.1 m bars
  // Links 1 and 2: uniform bars from their joint to the next, i.e. centred at −a/2 along x of their DH frame.
  parameters.links.push_back(
      solidBarAlongX(10.0, geometry.l11, section, section, Eigen::Vector3d(-0.5 * geometry.l11, 0.0, 0.0)));
  parameters.links.push_back(
      solidBarAlongX(6.0, geometry.l2, section, section, Eigen::Vector3d(-0.5 * geometry.l2, 0.0, 0.0)));
  // Link 3 (d3) carries nothing of its own: on a ball-screw spline the quill both slides with d3 and turns with θ4,
  // so it belongs to link 4, the last body moved by both joints.
  parameters.links.push_back(LinkInertia{});
  // Link 4, frame 4 at the end effector with z4 pointing down (α3 = π): the quill (2 kg, radius 2 cm) spans the
  // length d4 = L4 up to frame 3; the tool (1 kg, radius 5 cm, 10 cm long) hangs below the flange.
  const LinkInertia quill =
      solidCylinderAlongZ(2.0, 0.02, geometry.l4, Eigen::Vector3d(0.0, 0.0, -0.5 * geometry.l4));
  const LinkInertia tool = solidCylinderAlongZ(1.0, 0.05, 0.1, Eigen::Vector3d(0.0, 0.0, 0.05));
  parameters.links.push_back(combineInertias(quill, tool));
  // The thesis gives no SCARA friction; Table 2.2's v = p = 1 per joint (N·m·s/rad, N·m; N·s/m, N for d3).
  parameters.viscous = Vector::Ones(4);
  parameters.coulomb = Vector::Ones(4);
  parameters.gravity = Eigen::Vector3d(0.0, 0.0, -9.8);  // the thesis's g (Table 2.2); z0 points up (thesis E10)
  return SerialChainDynamics("scara", std::move(chain), std::move(parameters), gravity);
}

SerialChainDynamics makePuma560Dynamics(bool gravity, bool includeDrives) {
  // Corke & Armstrong-Hélouvry, "A search for consensus among model parameters reported for the PUMA 560 robot",
  // ICRA 1994, in the Robotics Toolbox's mdl_puma560 (parameters of 8/95). Link 1's mass is 0 there: Armstrong
  // found none and it does not enter τ1 once its inertia is taken about the link frame.
  static const std::array<PumaLink, 6> table = {{
      {0.0, {0.0, 0.0, 0.0}, {0.0, 0.35, 0.0}, 200e-6, -62.6111, 1.48e-3, 0.395, -0.435},
      {17.4, {-0.3638, 0.006, 0.2275}, {0.13, 0.524, 0.539}, 200e-6, 107.815, 0.817e-3, 0.126, -0.071},
      {4.8, {-0.0203, -0.0141, 0.070}, {0.066, 0.086, 0.0125}, 200e-6, -53.7063, 1.38e-3, 0.132, -0.105},
      {0.82, {0.0, 0.019, 0.0}, {1.8e-3, 1.3e-3, 1.8e-3}, 33e-6, 76.0364, 71.2e-6, 11.2e-3, -16.9e-3},
      {0.34, {0.0, 0.0, 0.0}, {0.3e-3, 0.4e-3, 0.3e-3}, 33e-6, 71.923, 82.6e-6, 9.26e-3, -14.5e-3},
      {0.09, {0.0, 0.0, 0.032}, {0.15e-3, 0.15e-3, 0.04e-3}, 33e-6, 76.686, 36.7e-6, 3.96e-3, -10.5e-3},
  }};
  SerialChainInertialParameters parameters;
  parameters.viscous = Vector::Zero(6);
  parameters.coulomb = Vector::Zero(6);
  parameters.armature = Vector::Zero(6);
  for (int i = 0; i < 6; ++i) {
    const PumaLink& row = table[static_cast<std::size_t>(i)];
    LinkInertia link;
    link.mass = row.mass;
    link.centreOfMass = Eigen::Vector3d(row.centre[0], row.centre[1], row.centre[2]);
    link.inertia = Eigen::Vector3d(row.inertia[0], row.inertia[1], row.inertia[2]).asDiagonal();
    parameters.links.push_back(link);
    if (includeDrives) {
      // Motor-side values referred to the joint through the gear ratio G.
      const double gearSquared = row.gearRatio * row.gearRatio;
      parameters.armature[i] = row.motorInertia * gearSquared;
      parameters.viscous[i] = row.motorViscous * gearSquared;
      parameters.coulomb[i] =
          std::abs(row.gearRatio) * 0.5 * (std::abs(row.coulombPositive) + std::abs(row.coulombNegative));
    }
  }
  parameters.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  // the toolbox's gravity, z0 up
  return SerialChainDynamics("puma560", makePuma560(), std::move(parameters), gravity);
}

namespace {

const std::vector<std::string> kDhRobotNames = {"planar_2link_chain", "scara", "puma560"};

std::string kindOfFile(const std::string& fileName) {
  for (const std::string& name : kDhRobotNames)
    if (name == fileName) return fileName + "_urdf";
  return fileName;
}

}  // namespace

std::vector<std::string> shippedUrdfRobotNames() {
  std::vector<std::string> names;
  for (const EmbeddedRobotFile& file : embeddedRobotFiles()) names.push_back(kindOfFile(file.name));
  return names;
}

std::string shippedUrdfRobot(const std::string& kind) {
  std::string known;
  for (const EmbeddedRobotFile& file : embeddedRobotFiles()) {
    if (kindOfFile(file.name) == kind) return file.urdf;
    known += (known.empty() ? "" : ", ") + kindOfFile(file.name);
  }
  throw InputError("unknown shipped robot '" + kind + "' (known: " + known + ")");
}

UrdfRobot importShippedUrdfRobot(const std::string& kind, bool gravity) {
  UrdfImportOptions options;
  options.gravityOn = gravity;
  options.name = kind;
  return importUrdf(shippedUrdfRobot(kind), options, "resources/robots/" + kind);
}

std::vector<std::string> dynamicRobotNames() {
  std::vector<std::string> names = kDhRobotNames;
  for (const std::string& name : shippedUrdfRobotNames()) names.push_back(name);
  return names;
}

std::unique_ptr<DynamicsModel> makeDynamicRobot(const std::string& name, bool gravity) {
  if (name == "planar_2link_chain")
    return std::make_unique<SerialChainDynamics>(
        makePlanarTwoLinkChain(TwoLinkPhysicalParameters::thesisEquivalent(), gravity));
  if (name == "scara") return std::make_unique<SerialChainDynamics>(makeScaraDynamics(gravity));
  if (name == "puma560") return std::make_unique<SerialChainDynamics>(makePuma560Dynamics(gravity));
  for (const std::string& shipped : shippedUrdfRobotNames())
    if (name == shipped) return std::make_unique<SerialChainDynamics>(importShippedUrdfRobot(name, gravity).dynamics);
  std::string known;
  for (const std::string& candidate : dynamicRobotNames()) known += (known.empty() ? "" : ", ") + candidate;
  throw InputError("unknown dynamic robot " + quoteInput(name) + " (known: " + known + ")");
}

}  // namespace armlab
