#include "armlab/control/parameter.hpp"

#include <cmath>
#include <sstream>

#include "armlab/util/error.hpp"

namespace armlab {

int ParameterSet::addPerJoint(const std::string& group, int dof, const std::string& unit, double defaultValue,
                              double minimum, double maximum, const std::string& description) {
  const int first = size();
  for (int j = 0; j < dof; ++j) {
    specs_.push_back({group + std::to_string(j + 1), group, j, unit, defaultValue, minimum, maximum, description});
    values_.push_back(defaultValue);
  }
  return first;
}

int ParameterSet::addScalar(const std::string& name, const std::string& unit, double defaultValue, double minimum,
                            double maximum, const std::string& description) {
  specs_.push_back({name, name, -1, unit, defaultValue, minimum, maximum, description});
  values_.push_back(defaultValue);
  return size() - 1;
}

int ParameterSet::addStructural(const std::string& name, int defaultValue, int minimum, int maximum,
                                const std::string& description) {
  const int index = addScalar(name, "", defaultValue, minimum, maximum, description);
  specs_[static_cast<std::size_t>(index)].structural = true;
  return index;
}

int ParameterSet::find(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (specs_[i].name == name) return i;
  return -1;
}

double ParameterSet::value(const std::string& name) const {
  const int index = find(name);
  require(index >= 0, "unknown parameter " + quoteInput(name));
  return values_[index];
}

void ParameterSet::set(int index, double value) {
  require(index >= 0 && index < size(), "parameter index " + std::to_string(index) + " out of range");
  const ParameterSpec& spec = specs_[index];
  if (!std::isfinite(value) || value < spec.minimum || value > spec.maximum) {
    std::ostringstream message;
    message << "parameter " << spec.name << " = " << value << " is outside its range [" << spec.minimum << ", "
            << spec.maximum << "]" << (spec.unit.empty() ? "" : " " + spec.unit);
    throw InputError(message.str());
  }
  if (spec.structural && value != std::round(value)) {
    std::ostringstream message;
    message << "parameter " << spec.name << " = " << value << " must be a whole number";
    throw InputError(message.str());
  }
  values_[index] = value;
}

void ParameterSet::set(const std::string& name, double value) {
  const int index = find(name);
  require(index >= 0, "unknown parameter " + quoteInput(name));
  set(index, value);
}

bool ParameterSet::hasGroup(const std::string& group) const {
  for (const auto& spec : specs_)
    if (spec.group == group) return true;
  return false;
}

void ParameterSet::setGroup(const std::string& group, double value) { setGroup(group, std::vector<double>{value}); }

void ParameterSet::setGroup(const std::string& group, const std::vector<double>& values) {
  std::vector<int> members;
  for (int i = 0; i < size(); ++i)
    if (specs_[i].group == group || specs_[i].name == group) members.push_back(i);
  if (members.empty()) {
    std::string known;
    for (const auto& spec : specs_)
      if (known.find(spec.group) == std::string::npos) known += (known.empty() ? "" : ", ") + spec.group;
    throw InputError("unknown parameter " + quoteInput(group) + " (known: " + known + ")");
  }
  require(values.size() == 1 || values.size() == members.size(),
          "parameter " + group + " needs 1 or " + std::to_string(members.size()) + " values, got " +
              std::to_string(values.size()));
  // Validate all before changing any, so a failed update leaves the set unchanged.
  ParameterSet trial = *this;
  for (std::size_t k = 0; k < members.size(); ++k) trial.set(members[k], values.size() == 1 ? values[0] : values[k]);
  *this = std::move(trial);
}

}  // namespace armlab
