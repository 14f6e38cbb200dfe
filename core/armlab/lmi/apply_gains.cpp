#include "armlab/lmi/apply_gains.hpp"

#include <sstream>

#include "armlab/control/registry.hpp"
#include "armlab/util/error.hpp"

namespace armlab::lmi {

namespace {

std::vector<double> toValues(const Vector& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// The derivative-gain group of a parameter set, or empty.
std::string derivativeGroup(const ParameterSet& parameters) {
  for (const char* name : {"kv", "kd"}) {
    if (parameters.hasGroup(name)) return name;
  }
  return {};
}

int groupSize(const ParameterSet& parameters, const std::string& group) {
  int count = 0;
  for (const ParameterSpec& spec : parameters.specs()) count += spec.group == group ? 1 : 0;
  return count;
}

AppliedGains plan(const GainSynthesis& result, const ParameterSet& parameters, std::string& derivative) {
  require(result.status == SdpStatus::Optimal,
          std::string("lmi: the synthesis is ") + toString(result.status) + ", there is no gain to apply");
  require(parameters.hasGroup("kp"), "lmi: the controller has no \"kp\" gain to receive the synthesized gains");
  const int joints = groupSize(parameters, "kp");
  require(joints == result.kp.size(), "lmi: the synthesis is for " + std::to_string(result.kp.size()) +
                                          " joints but the controller has " + std::to_string(joints));
  AppliedGains applied;
  applied.groups.push_back("kp");
  derivative = derivativeGroup(parameters);
  if (derivative.empty()) {
    std::ostringstream note;
    note << "kv = [";
    for (int i = 0; i < result.kv.size(); ++i) note << (i ? ", " : "") << result.kv[i];
    note << "] not applied: this controller has no derivative gain (P-SMC; thesis E13: a P gain alone is never "
            "Hurwitz, the sliding term supplies the damping)";
    applied.note = note.str();
  } else {
    applied.groups.push_back(derivative);
  }
  return applied;
}

}  // namespace

AppliedGains applyGains(const GainSynthesis& result, ParameterSet& parameters) {
  std::string derivative;
  AppliedGains applied = plan(result, parameters, derivative);
  parameters.setGroup("kp", toValues(result.kp));
  if (!derivative.empty()) parameters.setGroup(derivative, toValues(result.kv));
  return applied;
}

AppliedGains applyGains(const GainSynthesis& result, ControllerSpec& controller) {
  const std::unique_ptr<Controller> probe = makeController(controller.kind, static_cast<int>(result.kp.size()));
  std::string derivative;
  AppliedGains applied = plan(result, probe->parameters(), derivative);
  // Validate against the controller's ranges before touching the spec.
  probe->parameters().setGroup("kp", toValues(result.kp));
  if (!derivative.empty()) probe->parameters().setGroup(derivative, toValues(result.kv));
  controller.parameters["kp"] = toValues(result.kp);
  if (!derivative.empty()) controller.parameters[derivative] = toValues(result.kv);
  return applied;
}

}  // namespace armlab::lmi
