#pragma once
// URDF robots as serial chains (serial_chain_dynamics.hpp), read with urdfdom, and DH chains written as URDF.
//
// A URDF chain (joint origins with arbitrary xyz/rpy, arbitrary joint axes) is re-expressed as a standard DH table
// (3.12) with a base transform: every serial chain of joint lines has one. Frame i−1 gets z along joint i's axis
// (same direction, so q keeps its sign and zero), its x along the common normal to joint i+1's axis; frame n sits
// at the tip link's origin. Each moving body's inertia (its URDF link plus every link fixed to it, combined by the
// parallel-axis theorem) is then expressed in its DH frame, gravity in DH frame 0. M, N, G and the RNEA torques
// do not depend on the frames they are computed in, so the whole existing chain dynamics (CRBA, RNEA, Christoffel
// N), the controllers and the IK solvers work on an imported robot unchanged. docs/serial_chains.md, "URDF".
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "armlab/model/serial_chain_dynamics.hpp"

namespace armlab {

struct UrdfImportOptions {
  /// Link where the chain ends; empty: the tree must not branch into more than one moving subtree.
  std::string tip;
  /// Gravity in the URDF root link's frame (URDF itself has none; ROS and Gazebo use −9.81 along z).
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  bool gravityOn = true;
  /// Name of the model; empty: the URDF's robot name.
  std::string name;
};

/// One visual element of the URDF, attached to DH frame `frame` (0 = the base, i = the body moved by joint i).
struct UrdfVisual {
  enum class Shape { box, cylinder, sphere, mesh };
  Shape shape = Shape::box;
  int frame = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< in DH frame `frame`
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          ///< box: edges; cylinder: (r, r, length) along z; sphere: (r, r, r)
  Eigen::Vector3d meshScale = Eigen::Vector3d::Ones();
  std::string meshFile;  ///< absolute path (package:// and relative names resolved against the URDF's folder)
  Eigen::Vector4d colour = Eigen::Vector4d(0.7, 0.7, 0.72, 1.0);  ///< rgba, the material's when it has one
  std::string link;      ///< the URDF link it belongs to
};

/// What the import found and built.
struct UrdfRobot {
  explicit UrdfRobot(SerialChainDynamics model) : dynamics(std::move(model)) {}
  SerialChainDynamics dynamics;
  /// Pose of DH frame 0 in the URDF root link's frame: world = base · (the chain's own frames).
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  /// Pose of the tip link's frame in DH frame n (its origin coincides with frame n's; the axes may differ).
  Eigen::Isometry3d tipInLastFrame = Eigen::Isometry3d::Identity();
  std::string rootLink, tipLink;
  std::vector<std::string> jointNames;       ///< the movable joints of the chain, base to tip
  std::vector<std::string> bodyLinks;        ///< the URDF link moved by each joint (its fixed children merged into it)
  std::vector<std::string> lockedJoints;     ///< movable joints off the base–tip path, held at 0 (their mass counted)
  std::vector<double> effortLimits, velocityLimits;  ///< per joint, from <limit> (0 where the file gives none)
  std::vector<UrdfVisual> visuals;
  /// Notes that do not stop the import, e.g. an inertia violating the triangle inequality (docs/serial_chains.md).
  std::vector<std::string> warnings;
};

/// Parses URDF text. `sourceFolder` resolves relative mesh names; `sourceName` names the file in messages.
/// Throws InputError naming the link or joint for anything unsupported or non-physical (docs/serial_chains.md).
UrdfRobot importUrdf(const std::string& xml, const UrdfImportOptions& options = {},
                     const std::string& sourceName = "URDF", const std::filesystem::path& sourceFolder = {});
/// Reads and parses a file (InputError if it cannot be read).
UrdfRobot importUrdfFile(const std::filesystem::path& path, const UrdfImportOptions& options = {});

/// The chain as URDF text: links base_link, link1…linkn and a fixed "tool" link at DH frame n; link i's frame sits
/// on joint i's axis (DH frame i−1 turned by joint i), so joint origins carry the DH parameters; inertias about the
/// centre of mass with the full tensor; friction as <dynamics damping friction>; the armature (rotor inertia) on
/// each joint's <transmission> as Drake's <drake:rotor_inertia> with gear ratio 1, which importUrdf reads back, or
/// left out with `dropArmature` (then the file's comment says what was left out).
std::string dhChainToUrdf(const SerialChainDynamics& model, const std::string& robotName, bool dropArmature = false);
/// dhChainToUrdf written atomically.
void saveDhChainAsUrdf(const SerialChainDynamics& model, const std::string& robotName, const std::string& path,
                       bool dropArmature = false);

}  // namespace armlab
