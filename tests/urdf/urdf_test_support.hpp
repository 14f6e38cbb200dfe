#pragma once
// Random URDF chains for the cross-checks: joint origins with arbitrary xyz and rpy, arbitrary unit axes, revolute,
// continuous and prismatic joints, full inertia tensors in rotated <inertial> frames, fixed links with their own
// mass between moving bodies and after the tip joint, damping and friction. What the importer must handle,
// written out as a file that KDL (kdl_parser) and DART read themselves.
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

namespace armlab::testing {

inline std::string formatNumber(double value) {
  std::ostringstream out;
  out << std::setprecision(17) << value;
  return out.str();
}

struct RandomUrdfOptions {
  int joints = 6;
  bool fixedLinks = true;  ///< a massive fixed child after every second joint
};

/// Writes `<inertial>` with a random mass, centre, rotated frame and a physical (triangle-inequality) tensor.
inline std::string randomInertial(std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.02, 0.2);
  const double a = positive(random), b = positive(random);
  std::uniform_real_distribution<double> third(std::abs(a - b) + 1e-3, a + b - 1e-3);
  const double c = third(random);
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(unit(random) * 3, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(unit(random) * 1.5, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(unit(random) * 3, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Matrix3d tensor = rotation * Eigen::Vector3d(a, b, c).asDiagonal() * rotation.transpose();
  std::ostringstream out;
  out << "<inertial><origin xyz=\"" << formatNumber(0.2 * unit(random)) << " " << formatNumber(0.2 * unit(random))
      << " " << formatNumber(0.2 * unit(random)) << "\" rpy=\"" << formatNumber(unit(random)) << " "
      << formatNumber(unit(random)) << " " << formatNumber(unit(random)) << "\"/><mass value=\""
      << formatNumber(0.5 + 4.0 * positive(random)) << "\"/><inertia ixx=\"" << formatNumber(tensor(0, 0))
      << "\" ixy=\"" << formatNumber(tensor(0, 1)) << "\" ixz=\"" << formatNumber(tensor(0, 2)) << "\" iyy=\""
      << formatNumber(tensor(1, 1)) << "\" iyz=\"" << formatNumber(tensor(1, 2)) << "\" izz=\""
      << formatNumber(tensor(2, 2)) << "\"/></inertial>";
  return out.str();
}

inline std::string randomOrigin(std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::ostringstream out;
  out << "<origin xyz=\"" << formatNumber(0.4 * unit(random)) << " " << formatNumber(0.4 * unit(random)) << " "
      << formatNumber(0.4 * unit(random)) << "\" rpy=\"" << formatNumber(3 * unit(random)) << " "
      << formatNumber(1.5 * unit(random)) << " " << formatNumber(3 * unit(random)) << "\"/>";
  return out.str();
}

/// A serial URDF from "base" to "tip". Joint k is named "j{k}" and moves link "l{k}".
inline std::string randomUrdf(unsigned seed, const RandomUrdfOptions& options = {}) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<robot name=\"random" << seed << "\">\n<link name=\"base\"/>\n";
  std::string parent = "base";
  for (int k = 1; k <= options.joints; ++k) {
    const std::string link = "l" + std::to_string(k);
    out << "<link name=\"" << link << "\">" << randomInertial(random) << "</link>\n";
    const int kind = static_cast<int>(random() % 5);  // 0-2 revolute, 3 continuous, 4 prismatic
    const char* type = kind <= 2 ? "revolute" : kind == 3 ? "continuous" : "prismatic";
    Eigen::Vector3d axis(unit(random), unit(random), unit(random));
    axis.normalize();
    out << "<joint name=\"j" << k << "\" type=\"" << type << "\"><parent link=\"" << parent << "\"/><child link=\""
        << link << "\"/>" << randomOrigin(random) << "<axis xyz=\"" << formatNumber(axis.x()) << " "
        << formatNumber(axis.y()) << " " << formatNumber(axis.z()) << "\"/>";
    if (kind != 3) out << "<limit lower=\"-2\" upper=\"2\" effort=\"100\" velocity=\"3\"/>";
    out << "<dynamics damping=\"" << formatNumber(0.5 + unit(random) * 0.4) << "\" friction=\""
        << formatNumber(0.3 + unit(random) * 0.2) << "\"/></joint>\n";
    parent = link;
    if (options.fixedLinks && k % 2 == 0) {
      // A massive part bolted onto the moving link: merged into it.
      const std::string part = link + "_part";
      out << "<link name=\"" << part << "\">" << randomInertial(random) << "</link>\n<joint name=\"" << part
          << "_fixed\" type=\"fixed\"><parent link=\"" << link << "\"/><child link=\"" << part << "\"/>"
          << randomOrigin(random) << "</joint>\n";
      parent = part;
    }
  }
  out << "<link name=\"tip\">" << randomInertial(random)
      << "</link>\n<joint name=\"tip_fixed\" type=\"fixed\"><parent link=\"" << parent
      << "\"/><child link=\"tip\"/>" << randomOrigin(random) << "</joint>\n</robot>\n";
  return out.str();
}

}  // namespace armlab::testing
