#include "armlab/model/urdf_import.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include "armlab/util/atomic_file.hpp"
#include "armlab/util/error.hpp"

namespace armlab {

namespace {

constexpr double kPi = std::numbers::pi;
// Below this, two joint axes count as parallel and a common normal as of zero length (m, or sin of the angle).
constexpr double kGeometryTolerance = 1e-10;

// urdfdom reports why a file does not parse only through console_bridge; collect those lines for the InputError.
class CollectingOutputHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) lines += (lines.empty() ? "" : "; ") + text;
  }
  std::string lines;
};

urdf::ModelInterfaceSharedPtr parseWithMessages(const std::string& xml, std::string& messages) {
  // console_bridge's handler is global: one parse at a time.
  static std::mutex parseMutex;
  const std::lock_guard<std::mutex> lock(parseMutex);
  CollectingOutputHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (...) {
    console_bridge::restorePreviousOutputHandler();
    throw;
  }
  console_bridge::restorePreviousOutputHandler();
  messages = handler.lines;
  return model;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z).normalized().toRotationMatrix();
  transform.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return transform;
}

bool isMovable(const urdf::Joint& joint) {
  return joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS ||
         joint.type == urdf::Joint::PRISMATIC;
}

/// A link's inertia moved into another frame: `transform` maps the link's coordinates into the target frame.
LinkInertia transformed(const LinkInertia& link, const Eigen::Isometry3d& transform) {
  LinkInertia result;
  result.mass = link.mass;
  result.centreOfMass = transform * link.centreOfMass;
  result.inertia = transform.linear() * link.inertia * transform.linear().transpose();
  return result;
}

Eigen::Matrix3d frameFromZX(const Eigen::Vector3d& z, const Eigen::Vector3d& x) {
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return r;
}

/// A unit vector perpendicular to z, as close as possible to `preferred` (or to another axis if parallel).
Eigen::Vector3d perpendicularTo(const Eigen::Vector3d& z, const Eigen::Vector3d& preferred) {
  Eigen::Vector3d x = preferred - preferred.dot(z) * z;
  if (x.norm() < 1e-6) {
    const Eigen::Vector3d other = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    x = other - other.dot(z) * z;
  }
  return x.normalized();
}

double signedAngle(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const Eigen::Vector3d& about) {
  return std::atan2(from.cross(to).dot(about), from.dot(to));
}

struct DhFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
};

/// The DH row that carries frame `previous` to the frame with z along `nextAxis` through `nextPoint` (a joint
/// line), or, for the last frame (`last`), to the frame at `nextPoint` with the same z. Returns the new frame.
DhFrame dhStepTo(const DhFrame& previous, const Eigen::Vector3d& nextPoint, const Eigen::Vector3d& nextAxis, bool last,
                 DhJoint& row) {
  const Eigen::Vector3d z0 = previous.rotation.col(2), x0 = previous.rotation.col(0);
  const Eigen::Vector3d z1 = last ? z0 : nextAxis;
  const Eigen::Vector3d normal = z0.cross(z1);
  Eigen::Vector3d x1, origin;
  double d = 0.0;
  if (normal.norm() < kGeometryTolerance) {
    // Parallel (or the last frame): place the frame at the given point; x along the perpendicular from z0 to it.
    d = (nextPoint - previous.origin).dot(z0);
    const Eigen::Vector3d radial = nextPoint - previous.origin - d * z0;
    x1 = radial.norm() > kGeometryTolerance ? Eigen::Vector3d(radial.normalized()) : x0;
    origin = nextPoint;
  } else {
    // Closest points of the lines p0 + s z0 and p1 + t z1 (the common normal).
    const Eigen::Vector3d w = previous.origin - nextPoint;
    const double b = z0.dot(z1), dd = z0.dot(w), e = z1.dot(w);
    const double denominator = 1.0 - b * b;
    const double s = (b * e - dd) / denominator;
    const double t = (e - b * dd) / denominator;
    const Eigen::Vector3d onPrevious = previous.origin + s * z0;
    const Eigen::Vector3d onNext = nextPoint + t * z1;
    const Eigen::Vector3d between = onNext - onPrevious;
    d = s;
    if (between.norm() > kGeometryTolerance) {
      x1 = between.normalized();
    } else {
      // Intersecting axes: x along ±z0 × z1, the sign closer to the previous x (smaller θ offset).
      x1 = normal.normalized();
      if (x1.dot(x0) < 0.0) x1 = -x1;
    }
    origin = onNext;
  }
  row.a = (origin - previous.origin - d * z0).dot(x1);
  row.dOffset = d;
  row.thetaOffset = signedAngle(x0, x1, z0);
  row.alpha = signedAngle(z0, z1, x1);
  DhFrame next;
  next.rotation = frameFromZX(z1, x1);
  next.origin = origin;
  return next;
}

std::string linkNamesOf(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& name : names) list += (list.empty() ? "'" : ", '") + name + "'";
  return list;
}

struct ImportContext {
  std::string source;
  std::string where(const std::string& what) const { return "URDF " + source + ": " + what; }
};

/// The link's own <inertial> in its frame, checked. `warnings` gets triangle-inequality notes.
LinkInertia readInertial(const urdf::Link& link, const ImportContext& context, std::vector<std::string>& warnings) {
  const urdf::Inertial& inertial = *link.inertial;
  const std::string where = context.where("link '" + link.name + "'");
  require(std::isfinite(inertial.mass), where + ": <mass> is not a finite number");
  require(inertial.mass >= 0.0, where + ": negative mass " + std::to_string(inertial.mass) + " kg");
  Eigen::Matrix3d tensor;
  tensor << inertial.ixx, inertial.ixy, inertial.ixz,
            inertial.ixy, inertial.iyy, inertial.iyz,
            inertial.ixz, inertial.iyz, inertial.izz;
  require(tensor.allFinite(), where + ": <inertia> has a non-finite entry");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(tensor);
  const Eigen::Vector3d moments = solver.eigenvalues();  // ascending
  const double scale = std::max(moments.cwiseAbs().maxCoeff(), 1e-300);
  if (moments[0] < -1e-12 * scale) {
    std::ostringstream message;
    message << where << ": <inertia> is not positive semi-definite (principal moments " << moments[0] << ", "
            << moments[1] << ", " << moments[2] << " kg·m²)";
    throw InputError(message.str());
  }
  if (inertial.mass > 0.0 && moments[0] + moments[1] < moments[2] * (1.0 - 1e-9)) {
    std::ostringstream message;
    message << "link '" << link.name << "': principal moments " << moments[0] << " + " << moments[1] << " < "
            << moments[2] << " kg·m² (the triangle inequality of a rigid body does not hold; kept as given)";
    warnings.push_back(message.str());
  }
  if (inertial.mass == 0.0 && moments[2] == 0.0) return {};
  const Eigen::Isometry3d frame = toIsometry(inertial.origin);
  LinkInertia result;
  result.mass = inertial.mass;
  result.centreOfMass = frame.translation();
  result.inertia = frame.linear() * tensor * frame.linear().transpose();
  return result;
}

Eigen::Vector4d colourOf(const urdf::Visual& visual) {
  if (visual.material && visual.material->texture_filename.empty())
    return {visual.material->color.r, visual.material->color.g, visual.material->color.b, visual.material->color.a};
  return {0.7, 0.7, 0.72, 1.0};
}

std::filesystem::path resolveMesh(const std::string& filename, const std::filesystem::path& folder) {
  std::string name = filename;
  for (const std::string prefix : {"file://", "package://"}) {
    if (name.rfind(prefix, 0) == 0) {
      name = name.substr(prefix.size());
      if (prefix == "package://") {
        // package://PKG/sub/file: without ROS, look for sub/file beside the URDF, then PKG/sub/file.
        const auto slash = name.find('/');
        const std::filesystem::path inPackage = slash == std::string::npos ? name : name.substr(slash + 1);
        if (std::filesystem::exists(folder / inPackage)) return folder / inPackage;
      }
    }
  }
  const std::filesystem::path path(name);
  return path.is_absolute() ? path : folder / path;
}

/// The value of `actuator`'s child `name`: its "value" attribute (Drake's form, <drake:rotor_inertia value="…"/>) or
/// its text (ROS's <mechanicalReduction>62.6</mechanicalReduction>); nullopt if absent.
std::optional<double> actuatorNumber(const tinyxml2::XMLElement& actuator, const char* name, const std::string& where) {
  const tinyxml2::XMLElement* element = actuator.FirstChildElement(name);
  if (!element) return std::nullopt;
  const char* text = element->Attribute("value") ? element->Attribute("value") : element->GetText();
  double value = std::numeric_limits<double>::quiet_NaN();
  if (text) {
    std::istringstream in(text);
    in >> value;
    if (in.fail() || !(in >> std::ws).eof()) value = std::numeric_limits<double>::quiet_NaN();
  }
  require(std::isfinite(value), where + ": <" + name + "> must be a finite number, got '" + (text ? text : "") + "'");
  return value;
}

/// Reflected rotor inertia per joint from the file's <transmission> elements. URDF's own model has no rotor
/// inertia; Drake's URDF extension puts it on the transmission's actuator, <drake:rotor_inertia value="J_m"/> with
/// <drake:gear_ratio value="G"/> (or ROS's <mechanicalReduction>G</mechanicalReduction>), and the joint then sees
/// J_m G² added to M_jj: the armature of serial_chain_dynamics.hpp. A transmission without a rotor inertia adds
/// nothing (ROS's transmissions describe hardware interfaces only). urdfdom skips <transmission>, so it is read here.
std::map<std::string, double> transmissionArmature(const std::string& xml, const ImportContext& context) {
  std::map<std::string, double> armature;
  tinyxml2::XMLDocument document;
  if (document.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) return armature;  // urdfdom has judged it
  const tinyxml2::XMLElement* robot = document.FirstChildElement("robot");
  if (!robot) return armature;
  for (const tinyxml2::XMLElement* transmission = robot->FirstChildElement("transmission"); transmission;
       transmission = transmission->NextSiblingElement("transmission")) {
    const std::string name = transmission->Attribute("name") ? transmission->Attribute("name") : "";
    const std::string where = context.where("transmission '" + name + "'");
    const tinyxml2::XMLElement* actuator = transmission->FirstChildElement("actuator");
    if (!actuator) continue;
    const std::optional<double> rotorInertia = actuatorNumber(*actuator, "drake:rotor_inertia", where);
    if (!rotorInertia) continue;
    std::optional<double> gear = actuatorNumber(*actuator, "drake:gear_ratio", where);
    if (!gear) gear = actuatorNumber(*actuator, "mechanicalReduction", where);
    require(*rotorInertia >= 0.0, where + ": <drake:rotor_inertia> must be ≥ 0 (kg·m²)");
    const tinyxml2::XMLElement* joint = transmission->FirstChildElement("joint");
    const char* jointName = joint ? joint->Attribute("name") : nullptr;
    require(jointName != nullptr, where + ": a rotor inertia needs the <joint name=…> it drives");
    require(joint->NextSiblingElement("joint") == nullptr,
            where + ": drives more than one joint (only simple transmissions, one joint each, carry a rotor inertia)");
    require(armature.count(jointName) == 0, where + ": joint '" + jointName + "' already has a rotor inertia");
    armature[jointName] = *rotorInertia * (gear ? *gear * *gear : 1.0);
  }
  return armature;
}

}  // namespace

UrdfRobot importUrdf(const std::string& xml, const UrdfImportOptions& options, const std::string& sourceName,
                     const std::filesystem::path& sourceFolder) {
  ImportContext context{sourceName};
  std::string parserMessages;
  const urdf::ModelInterfaceSharedPtr model = parseWithMessages(xml, parserMessages);
  if (!model) {
    // urdfdom builds the tree itself and refuses, among others, a link with two parents (a closed loop) and a
    // file whose links do not all hang from one root.
    std::string message = parserMessages.empty() ? std::string("not a valid URDF") : parserMessages;
    if (message.find("multiple parents") != std::string::npos || message.find("has no parent") != std::string::npos)
      message += " (closed kinematic loops are not supported: a serial chain needs a tree)";
    throw InputError(context.where(message));
  }

  // Every joint: supported types only, each child reached by one joint (urdfdom keeps the last of two).
  std::map<std::string, std::string> parentJointOfLink;
  for (const auto& [name, joint] : model->joints_) {
    require(joint->type != urdf::Joint::FLOATING && joint->type != urdf::Joint::PLANAR,
            context.where("joint '" + name + "' is " +
                          (joint->type == urdf::Joint::FLOATING ? "floating" : "planar") +
                          ": only revolute, continuous, prismatic and fixed joints (a fixed-base serial chain)"));
    require(joint->type != urdf::Joint::UNKNOWN, context.where("joint '" + name + "' has an unknown type"));
    require(!joint->mimic, context.where("joint '" + name + "' mimics joint '" +
                                         (joint->mimic ? joint->mimic->joint_name : std::string()) +
                                         "': mimic joints are not supported"));
    const auto [it, inserted] = parentJointOfLink.emplace(joint->child_link_name, name);
    require(inserted, context.where("link '" + joint->child_link_name + "' is the child of joints '" + it->second +
                                    "' and '" + name + "': a closed kinematic loop (not supported)"));
  }

  const urdf::LinkConstSharedPtr root = model->getRoot();
  require(root != nullptr, context.where("no root link"));

  // Poses at q = 0 in the root frame, depth first.
  std::map<std::string, Eigen::Isometry3d> linkPose;
  std::function<void(const urdf::Link&, const Eigen::Isometry3d&)> walk = [&](const urdf::Link& link,
                                                                               const Eigen::Isometry3d& pose) {
    linkPose[link.name] = pose;
    for (const auto& joint : link.child_joints) {
      const urdf::LinkConstSharedPtr child = model->getLink(joint->child_link_name);
      walk(*child, pose * toIsometry(joint->parent_to_joint_origin_transform));
    }
  };
  walk(*root, Eigen::Isometry3d::Identity());

  std::function<bool(const urdf::Link&)> hasMovableBelow = [&](const urdf::Link& link) {
    for (const auto& joint : link.child_joints)
      if (isMovable(*joint) || hasMovableBelow(*model->getLink(joint->child_link_name))) return true;
    return false;
  };

  // The path root → tip as a list of links.
  std::vector<std::string> path;
  if (!options.tip.empty()) {
    require(model->getLink(options.tip) != nullptr,
            context.where("tip link '" + options.tip + "' is not in the file"));
    for (std::string name = options.tip;;) {
      path.insert(path.begin(), name);
      const auto parent = parentJointOfLink.find(name);
      if (parent == parentJointOfLink.end()) break;
      name = model->getJoint(parent->second)->parent_link_name;
    }
  } else {
    const urdf::Link* link = root.get();
    path.push_back(link->name);
    for (;;) {
      std::vector<std::string> moving;
      for (const auto& joint : link->child_joints) {
        const urdf::LinkConstSharedPtr child = model->getLink(joint->child_link_name);
        if (isMovable(*joint) || hasMovableBelow(*child)) moving.push_back(child->name);
      }
      require(moving.size() <= 1, context.where("link '" + link->name + "' branches into " + linkNamesOf(moving) +
                                                ": choose a tip link (\"tip\")"));
      if (moving.empty()) {
        // Past the last movable joint: follow a single line of fixed links (a flange, a tool frame) to its end.
        while (link->child_joints.size() == 1) {
          link = model->getLink(link->child_joints.front()->child_link_name).get();
          path.push_back(link->name);
        }
        break;
      }
      link = model->getLink(moving.front()).get();
      path.push_back(link->name);
    }
  }
  const std::set<std::string> onPath(path.begin(), path.end());

  // Bodies: 0 is the base (the root and everything rigidly attached to it); body i the one moved by joint i.
  std::vector<urdf::JointConstSharedPtr> chainJoints;
  std::map<std::string, int> bodyOfLink;
  std::vector<std::string> lockedJoints;
  std::function<void(const urdf::Link&, int)> assign = [&](const urdf::Link& link, int body) {
    bodyOfLink[link.name] = body;
    for (const auto& joint : link.child_joints) {
      const urdf::LinkConstSharedPtr child = model->getLink(joint->child_link_name);
      if (isMovable(*joint) && onPath.count(child->name)) {
        chainJoints.push_back(joint);
        assign(*child, static_cast<int>(chainJoints.size()));
      } else {
        if (isMovable(*joint)) lockedJoints.push_back(joint->name);
        assign(*child, body);
      }
    }
  };
  assign(*root, 0);
  const int n = static_cast<int>(chainJoints.size());
  require(n > 0, context.where("no revolute, continuous or prismatic joint between the root link '" + root->name +
                               "' and the tip link '" + path.back() + "'"));

  // Joint lines at q = 0 in the root frame: the joint frame's origin and its axis (URDF: in the child's frame).
  std::vector<Eigen::Vector3d> axisPoint(static_cast<std::size_t>(n)), axisDirection(static_cast<std::size_t>(n));
  std::vector<std::string> bodyLinks;
  for (int j = 0; j < n; ++j) {
    const urdf::Joint& joint = *chainJoints[static_cast<std::size_t>(j)];
    const Eigen::Isometry3d& childPose = linkPose.at(joint.child_link_name);
    const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
    require(axis.allFinite() && axis.norm() > 1e-12, context.where("joint '" + joint.name + "' has a zero <axis>"));
    axisPoint[static_cast<std::size_t>(j)] = childPose.translation();
    axisDirection[static_cast<std::size_t>(j)] = childPose.linear() * axis.normalized();
    bodyLinks.push_back(joint.child_link_name);
  }

  // DH frames 0..n at q = 0 (root coordinates) and the table.
  std::vector<DhFrame> frames(static_cast<std::size_t>(n + 1));
  {
    const Eigen::Vector3d z0 = axisDirection[0];
    const Eigen::Vector3d foot = axisPoint[0] - axisPoint[0].dot(z0) * z0;  // closest point of axis 1 to the root
    frames[0].rotation = frameFromZX(z0, perpendicularTo(z0, Eigen::Vector3d::UnitX()));
    frames[0].origin = foot;
  }
  std::vector<DhJoint> rows(static_cast<std::size_t>(n));
  const Eigen::Vector3d tipPoint = linkPose.at(path.back()).translation();
  for (int j = 0; j < n; ++j) {
    const auto index = static_cast<std::size_t>(j);
    const urdf::Joint& joint = *chainJoints[index];
    DhJoint& row = rows[index];
    const bool last = j == n - 1;
    frames[index + 1] = dhStepTo(frames[index], last ? tipPoint : axisPoint[index + 1],
                                 last ? Eigen::Vector3d::Zero() : axisDirection[index + 1], last, row);
    row.name = joint.name;
    row.type = joint.type == urdf::Joint::PRISMATIC ? JointType::prismatic : JointType::revolute;
    if (joint.type == urdf::Joint::CONTINUOUS) {
      // No limit: two turns either way, so that IK and sampling can wrap through ±π (docs/serial_chains.md).
      row.lowerLimit = -2.0 * kPi;
      row.upperLimit = 2.0 * kPi;
    } else {
      require(joint.limits != nullptr, context.where("joint '" + joint.name + "' has no <limit>"));
      row.lowerLimit = joint.limits->lower;
      row.upperLimit = joint.limits->upper;
      require(std::isfinite(row.lowerLimit) && std::isfinite(row.upperLimit) && row.lowerLimit <= row.upperLimit,
              context.where("joint '" + joint.name + "': <limit> lower must not exceed upper"));
    }
  }
  // The chain's own frames start at frame 0 = identity; check the table reproduces the constructed frames.
  const Eigen::Isometry3d base = [&] {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = frames[0].rotation;
    pose.translation() = frames[0].origin;
    return pose;
  }();
  {
    Eigen::Isometry3d pose = base;
    for (int j = 0; j < n; ++j) {
      pose = pose * dhTransform(rows[static_cast<std::size_t>(j)], 0.0);
      const DhFrame& expected = frames[static_cast<std::size_t>(j + 1)];
      if ((pose.translation() - expected.origin).norm() > 1e-9 || (pose.linear() - expected.rotation).norm() > 1e-9)
        throw std::logic_error("importUrdf: DH table does not reproduce frame " + std::to_string(j + 1));
    }
  }

  UrdfImportOptions used = options;
  std::vector<std::string> warnings;
  SerialChainInertialParameters parameters;
  parameters.links.assign(static_cast<std::size_t>(n), LinkInertia{});
  parameters.viscous = Vector::Zero(n);
  parameters.coulomb = Vector::Zero(n);
  parameters.armature = Vector::Zero(n);
  std::vector<bool> bodyHasInertial(static_cast<std::size_t>(n + 1), false);
  std::vector<UrdfVisual> visuals;
  auto frameInverse = [&](int body) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = frames[static_cast<std::size_t>(body)].rotation;
    pose.translation() = frames[static_cast<std::size_t>(body)].origin;
    return pose.inverse();
  };
  for (const auto& [name, body] : bodyOfLink) {
    const urdf::LinkConstSharedPtr link = model->getLink(name);
    const Eigen::Isometry3d linkInFrame = frameInverse(body) * linkPose.at(name);
    if (link->inertial) {
      const LinkInertia own = readInertial(*link, context, warnings);
      if (body > 0) {
        LinkInertia& target = parameters.links[static_cast<std::size_t>(body - 1)];
        target = combineInertias(target, transformed(own, linkInFrame));
        bodyHasInertial[static_cast<std::size_t>(body)] = true;
      }
    }
    std::vector<urdf::VisualSharedPtr> elements = link->visual_array;
    if (elements.empty() && link->visual) elements.push_back(link->visual);
    for (const auto& element : elements) {
      if (!element || !element->geometry) continue;
      UrdfVisual visual;
      visual.frame = body;
      visual.link = name;
      visual.pose = linkInFrame * toIsometry(element->origin);
      visual.colour = colourOf(*element);
      if (!element->material && !element->material_name.empty()) {
        const urdf::MaterialSharedPtr material = model->getMaterial(element->material_name);
        if (material)
          visual.colour = {material->color.r, material->color.g, material->color.b, material->color.a};
      }
      switch (element->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& box = static_cast<const urdf::Box&>(*element->geometry);
          visual.shape = UrdfVisual::Shape::box;
          visual.size = {box.dim.x, box.dim.y, box.dim.z};
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cylinder = static_cast<const urdf::Cylinder&>(*element->geometry);
          visual.shape = UrdfVisual::Shape::cylinder;
          visual.size = {cylinder.radius, cylinder.radius, cylinder.length};
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& sphere = static_cast<const urdf::Sphere&>(*element->geometry);
          visual.shape = UrdfVisual::Shape::sphere;
          visual.size = Eigen::Vector3d::Constant(sphere.radius);
          break;
        }
        case urdf::Geometry::MESH: {
          const auto& mesh = static_cast<const urdf::Mesh&>(*element->geometry);
          visual.shape = UrdfVisual::Shape::mesh;
          visual.meshFile = resolveMesh(mesh.filename, sourceFolder).lexically_normal().string();
          visual.meshScale = {mesh.scale.x, mesh.scale.y, mesh.scale.z};
          break;
        }
      }
      visuals.push_back(visual);
    }
  }
  for (int body = 1; body <= n; ++body) {
    std::vector<std::string> members;
    for (const auto& [name, b] : bodyOfLink)
      if (b == body) members.push_back(name);
    require(bodyHasInertial[static_cast<std::size_t>(body)],
            context.where("link " + linkNamesOf(members) + " (moved by joint '" +
                          chainJoints[static_cast<std::size_t>(body - 1)]->name +
                          "') has no <inertial>: a moving body needs a mass and an inertia"));
  }
  std::map<std::string, double> armature = transmissionArmature(xml, context);
  std::vector<double> effort, velocity;
  for (int j = 0; j < n; ++j) {
    const urdf::Joint& joint = *chainJoints[static_cast<std::size_t>(j)];
    if (const auto found = armature.find(joint.name); found != armature.end()) {
      parameters.armature[j] = found->second;
      armature.erase(found);
    }
    if (joint.dynamics) {
      require(std::isfinite(joint.dynamics->damping) && joint.dynamics->damping >= 0.0,
              context.where("joint '" + joint.name + "': <dynamics damping> must be finite and ≥ 0"));
      require(std::isfinite(joint.dynamics->friction) && joint.dynamics->friction >= 0.0,
              context.where("joint '" + joint.name + "': <dynamics friction> must be finite and ≥ 0"));
      parameters.viscous[j] = joint.dynamics->damping;   // thesis C2: v_j q̇_j
      parameters.coulomb[j] = joint.dynamics->friction;  // thesis C2: p_j sgn(q̇_j)
    }
    effort.push_back(joint.limits ? joint.limits->effort : 0.0);
    velocity.push_back(joint.limits ? joint.limits->velocity : 0.0);
  }
  for (const auto& [jointName, value] : armature)
    require(model->getJoint(jointName) != nullptr,
            context.where("a <transmission> drives joint '" + jointName + "', which the file does not have"));
  // (A rotor inertia on a joint off the chain, locked or fixed, moves nothing: ignored.)
  require(options.gravity.allFinite(), context.where("gravity must be finite"));
  parameters.gravity = base.linear().transpose() * options.gravity;

  const std::string name = options.name.empty() ? model->getName() : options.name;
  KinematicChain chain(name, std::move(rows));
  std::optional<SerialChainDynamics> dynamics;
  try {
    dynamics.emplace(name, std::move(chain), std::move(parameters), options.gravityOn);
  } catch (const InputError& error) {
    throw InputError(context.where(std::string(error.what()) + " (bodies, base to tip: " + linkNamesOf(bodyLinks) +
                                   ")"));
  }
  UrdfRobot robot(std::move(*dynamics));
  robot.base = base;
  Eigen::Isometry3d lastFrame = Eigen::Isometry3d::Identity();
  lastFrame.linear() = frames.back().rotation;
  lastFrame.translation() = frames.back().origin;
  robot.tipInLastFrame = lastFrame.inverse() * linkPose.at(path.back());
  robot.rootLink = root->name;
  robot.tipLink = path.back();
  for (const auto& joint : chainJoints) robot.jointNames.push_back(joint->name);
  robot.bodyLinks = std::move(bodyLinks);
  robot.lockedJoints = std::move(lockedJoints);
  robot.effortLimits = std::move(effort);
  robot.velocityLimits = std::move(velocity);
  robot.visuals = std::move(visuals);
  robot.warnings = std::move(warnings);
  return robot;
}

UrdfRobot importUrdfFile(const std::filesystem::path& path, const UrdfImportOptions& options) {
  std::ifstream in(path, std::ios::binary);
  require(static_cast<bool>(in), "URDF: cannot open " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return importUrdf(text.str(), options, path.filename().string(), path.parent_path());
}

namespace {

std::string number(double value) {
  std::ostringstream out;
  out << std::setprecision(17) << value;
  return out.str();
}

std::string vector3(const Eigen::Vector3d& v) { return number(v.x()) + " " + number(v.y()) + " " + number(v.z()); }

std::string originElement(const Eigen::Isometry3d& pose) {
  return "<origin xyz=\"" + vector3(pose.translation()) + "\" rpy=\"" +
         vector3(rollPitchYaw(pose.linear())) + "\"/>";
}

}  // namespace

std::string dhChainToUrdf(const SerialChainDynamics& model, const std::string& robotName, bool dropArmature) {
  const KinematicChain& chain = model.chain();
  const SerialChainInertialParameters& p = model.parameters();
  const int n = chain.dof();
  const bool hasArmature = p.armature.size() > 0 && p.armature.cwiseAbs().maxCoeff() > 0.0;
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<!-- Written by ArmLab from the DH chain '" << model.name()
      << "' (docs/serial_chains.md). Link i's frame sits on joint i's axis (DH frame i-1 turned by joint i); the "
         "fixed link 'tool' is DH frame n. Gravity is not part of URDF: the chain's is "
      << vector3(p.gravity) << " m/s^2 in the base frame.";
  if (hasArmature && dropArmature)
    out << " Armature (rotor inertia) left out: " << p.armature.transpose().format(Eigen::IOFormat(17));
  else if (hasArmature)
    out << " The armature (reflected rotor inertia J_m G^2) is on each joint's <transmission>, in Drake's URDF"
           " extension (drake:rotor_inertia with gear ratio 1: the DH model knows the product only).";
  out << " Effort and velocity limits are not known to the DH model: 0 means not given. -->\n";
  out << "<robot name=\"" << robotName << "\"" << (hasArmature && !dropArmature ? " xmlns:drake=\"http://drake.mit.edu\"" : "")
      << ">\n  <link name=\"base_link\"/>\n";
  auto afterJoint = [&](int i) {  // Tx(a_i) Rx(α_i): from link i's frame to DH frame i
    const DhJoint& joint = chain.joint(i);
    return Eigen::Isometry3d(Eigen::Translation3d(joint.a, 0.0, 0.0) *
                             Eigen::AngleAxisd(joint.alpha, Eigen::Vector3d::UnitX()));
  };
  for (int i = 0; i < n; ++i) {
    const DhJoint& joint = chain.joint(i);
    const auto index = static_cast<std::size_t>(i);
    // Inertia: from DH frame i to link i's frame.
    const LinkInertia inLink = transformed(p.links[index], afterJoint(i));
    out << "  <link name=\"link" << i + 1 << "\">\n    <inertial>\n      <origin xyz=\""
        << vector3(inLink.centreOfMass) << "\" rpy=\"0 0 0\"/>\n      <mass value=\"" << number(inLink.mass)
        << "\"/>\n      <inertia ixx=\"" << number(inLink.inertia(0, 0)) << "\" ixy=\"" << number(inLink.inertia(0, 1))
        << "\" ixz=\"" << number(inLink.inertia(0, 2)) << "\" iyy=\"" << number(inLink.inertia(1, 1)) << "\" iyz=\""
        << number(inLink.inertia(1, 2)) << "\" izz=\"" << number(inLink.inertia(2, 2))
        << "\"/>\n    </inertial>\n  </link>\n";
    const Eigen::Isometry3d previous = i == 0 ? Eigen::Isometry3d::Identity() : afterJoint(i - 1);
    const Eigen::Isometry3d origin =
        previous * Eigen::AngleAxisd(joint.thetaOffset, Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(0.0, 0.0, joint.dOffset);
    out << "  <joint name=\"" << (joint.name.empty() ? "joint" + std::to_string(i + 1) : joint.name) << "\" type=\""
        << (joint.type == JointType::revolute ? "revolute" : "prismatic") << "\">\n    <parent link=\""
        << (i == 0 ? std::string("base_link") : "link" + std::to_string(i)) << "\"/>\n    <child link=\"link"
        << i + 1 << "\"/>\n    " << originElement(origin) << "\n    <axis xyz=\"0 0 1\"/>\n    <limit lower=\""
        << number(joint.lowerLimit) << "\" upper=\"" << number(joint.upperLimit)
        << "\" effort=\"0\" velocity=\"0\"/>\n";
    const double viscous = p.viscous.size() > 0 ? p.viscous[i] : 0.0;
    const double coulomb = p.coulomb.size() > 0 ? p.coulomb[i] : 0.0;
    if (viscous != 0.0 || coulomb != 0.0)
      out << "    <dynamics damping=\"" << number(viscous) << "\" friction=\"" << number(coulomb) << "\"/>\n";
    out << "  </joint>\n";
  }
  out << "  <link name=\"tool\"/>\n  <joint name=\"tool_fixed\" type=\"fixed\">\n    <parent link=\"link" << n
      << "\"/>\n    <child link=\"tool\"/>\n    " << originElement(afterJoint(n - 1)) << "\n  </joint>\n";
  for (int i = 0; i < n && hasArmature && !dropArmature; ++i) {
    const std::string jointName = chain.joint(i).name.empty() ? "joint" + std::to_string(i + 1) : chain.joint(i).name;
    out << "  <transmission name=\"" << jointName << "_transmission\">\n"
        << "    <type>transmission_interface/SimpleTransmission</type>\n    <joint name=\"" << jointName << "\"/>\n"
        << "    <actuator name=\"" << jointName << "_motor\"><drake:rotor_inertia value=\"" << number(p.armature[i])
        << "\"/><drake:gear_ratio value=\"1\"/></actuator>\n  </transmission>\n";
  }
  out << "</robot>\n";
  return out.str();
}

void saveDhChainAsUrdf(const SerialChainDynamics& model, const std::string& robotName, const std::string& path,
                       bool dropArmature) {
  const std::string text = dhChainToUrdf(model, robotName, dropArmature);
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace armlab
