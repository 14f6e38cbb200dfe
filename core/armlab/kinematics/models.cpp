#include "armlab/kinematics/models.hpp"

#include <cmath>
#include <numbers>

#include "armlab/util/error.hpp"

namespace armlab {

namespace {

constexpr double kPi = std::numbers::pi;

double degrees(double value) { return value * kPi / 180.0; }

DhJoint revolute(double d, double a, double alpha, double lower, double upper, std::string name) {
  DhJoint joint;
  joint.type = JointType::revolute;
  joint.dOffset = d;
  joint.a = a;
  joint.alpha = alpha;
  joint.lowerLimit = lower;
  joint.upperLimit = upper;
  joint.name = std::move(name);
  return joint;
}

TaskWeights task(double x, double y, double z, double rx, double ry, double rz) {
  TaskWeights weights;
  weights << x, y, z, rx, ry, rz;
  return weights;
}

}  // namespace

KinematicChain makePlanarTwoLink(double length1, double length2, const std::string& name) {
  require(std::isfinite(length1) && length1 > 0, "planar 2-link arm: link length L1 must be positive");
  require(std::isfinite(length2) && length2 > 0, "planar 2-link arm: link length L2 must be positive");
  // §3.2.1: −π ≤ q1 ≤ π, −3π/2 ≤ q2 ≤ 3π/2.
  return KinematicChain(name,
                        {revolute(0, length1, 0, -kPi, kPi, "q1"), revolute(0, length2, 0, -1.5 * kPi, 1.5 * kPi, "q2")},
                        task(1, 1, 0, 0, 0, 0));
}

KinematicChain makeScara(const ScaraParameters& p) {
  require(std::isfinite(p.l11) && std::isfinite(p.l12) && std::isfinite(p.l2) && std::isfinite(p.l4),
          "SCARA: lengths must be finite");
  require(p.strokeMin <= p.strokeMax, "SCARA: strokeMin exceeds strokeMax");
  // Table 3.2. The thesis gives no revolute limits; ±π keeps every configuration of (3.49)–(3.58) inside.
  DhJoint stroke;
  stroke.type = JointType::prismatic;
  stroke.thetaOffset = 0;
  stroke.dOffset = 0;
  stroke.a = 0;
  stroke.alpha = kPi;
  stroke.lowerLimit = p.strokeMin;
  stroke.upperLimit = p.strokeMax;
  stroke.name = "d3";
  return KinematicChain("scara",
                        {revolute(p.l12, p.l11, 0, -kPi, kPi, "theta1"), revolute(0, p.l2, 0, -kPi, kPi, "theta2"), stroke,
                         revolute(p.l4, 0, 0, -kPi, kPi, "theta4")},
                        task(1, 1, 1, 0, 0, 1));
}

KinematicChain makePuma560() {
  return KinematicChain("puma560",
                        {revolute(0, 0, kPi / 2, degrees(-160), degrees(160), "q1"),
                         revolute(0, 0.4318, 0, degrees(-45), degrees(225), "q2"),
                         revolute(0.15005, 0.0203, -kPi / 2, degrees(-225), degrees(45), "q3"),
                         revolute(0.4318, 0, kPi / 2, degrees(-110), degrees(170), "q4"),
                         revolute(0, 0, -kPi / 2, degrees(-100), degrees(100), "q5"),
                         revolute(0, 0, 0, degrees(-266), degrees(266), "q6")});
}

std::vector<std::string> kinematicModelNames() { return {"planar_2link", "dynamic_arm_2link", "scara", "puma560"}; }

KinematicChain makeKinematicModel(const std::string& name) {
  if (name == "planar_2link") return makePlanarTwoLink();
  // The chapter-2 dynamic arm: l1 = ε/e1 = 0.8857 m, l2 = 3β/(2 e1) = 1.711 m (two_link_arm.hpp).
  if (name == "dynamic_arm_2link") return makePlanarTwoLink(7.75 / 8.75, 3.0 * 9.98 / (2.0 * 8.75), name);
  if (name == "scara") return makeScara();
  if (name == "puma560") return makePuma560();
  std::string known;
  for (const std::string& candidate : kinematicModelNames()) known += (known.empty() ? "" : ", ") + candidate;
  throw InputError("unknown kinematic model '" + name + "' (known: " + known + ")");
}

}  // namespace armlab
