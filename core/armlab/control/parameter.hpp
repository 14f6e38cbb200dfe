#pragma once
// Named, bounded controller parameters (style.md §3): a GUI generates sliders from these, a scenario sets them by
// name, and a running simulation changes them between steps.
#include <string>
#include <vector>

namespace armlab {

struct ParameterSpec {
  std::string name;         ///< unique key, e.g. "kp1" (joint 1) or "phi"
  std::string group;        ///< per-joint family, e.g. "kp"; equal to name for scalars
  int joint = -1;           ///< 0-based joint index, −1 for a scalar
  std::string unit;         ///< SI unit, e.g. "1/s²", "N·m"
  double defaultValue = 0;  ///< value the thesis (or thesis-notes) gives, or our stated default
  double minimum = 0;       ///< inclusive lower bound accepted from a user
  double maximum = 0;       ///< inclusive upper bound accepted from a user
  std::string description;  ///< one line for tooltips, citing the thesis equation
  /// A whole number that fixes the controller's state size (the RBF node count): set before a run, never while one
  /// runs — a running simulation refuses it, and the gain panel rebuilds the run to change it.
  bool structural = false;
};

/// Holds the specs and the current values of a controller's parameters; validates every change.
class ParameterSet {
 public:
  /// Adds one parameter per joint (names group1, group2, …) and returns the index of the first.
  int addPerJoint(const std::string& group, int dof, const std::string& unit, double defaultValue, double minimum,
                  double maximum, const std::string& description);
  /// Adds a scalar parameter and returns its index.
  int addScalar(const std::string& name, const std::string& unit, double defaultValue, double minimum, double maximum,
                const std::string& description);

  /// Adds a structural scalar (ParameterSpec::structural): a whole number in [minimum, maximum], no unit.
  int addStructural(const std::string& name, int defaultValue, int minimum, int maximum, const std::string& description);

  const std::vector<ParameterSpec>& specs() const { return specs_; }
  int size() const { return static_cast<int>(specs_.size()); }
  /// Index of `name`, or −1.
  int find(const std::string& name) const;
  double value(int index) const { return values_[index]; }
  double value(const std::string& name) const;
  /// Sets a value; throws InputError naming the parameter and its range if `value` is NaN or out of range, or not a
  /// whole number for a structural parameter.
  void set(int index, double value);
  void set(const std::string& name, double value);
  /// Sets every parameter of a per-joint group (or a scalar) to `value`.
  void setGroup(const std::string& group, double value);
  /// Sets a group from one value per joint (or a single value for all).
  void setGroup(const std::string& group, const std::vector<double>& values);
  bool hasGroup(const std::string& group) const;

 private:
  std::vector<ParameterSpec> specs_;
  std::vector<double> values_;
};

}  // namespace armlab
