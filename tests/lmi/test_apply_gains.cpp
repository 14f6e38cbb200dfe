// Synthesized gains into the hybrid CTC-SMC, CTC and P-SMC controllers (issue 5: one-call path).
#include <gtest/gtest.h>

#include "armlab/control/registry.hpp"
#include "armlab/lmi/apply_gains.hpp"
#include "armlab/util/error.hpp"

namespace armlab::lmi {
namespace {

GainSynthesis synthesized() {
  SynthesisOptions options;
  options.gainBound = 10.0;
  GainSynthesis result = synthesizeGains(options);
  EXPECT_EQ(result.status, SdpStatus::Optimal) << result.message;
  return result;
}

TEST(ApplyGains, WritesKpAndKvIntoTheHybridController) {
  const GainSynthesis result = synthesized();
  auto hybrid = makeController("hybrid", 2);
  const double robustGain = hybrid->parameters().value("k1");
  const AppliedGains applied = applyGains(result, hybrid->parameters());
  EXPECT_EQ(applied.groups, (std::vector<std::string>{"kp", "kv"}));
  EXPECT_TRUE(applied.note.empty());
  EXPECT_DOUBLE_EQ(hybrid->parameters().value("kp1"), result.kp[0]);
  EXPECT_DOUBLE_EQ(hybrid->parameters().value("kv2"), result.kv[1]);
  EXPECT_DOUBLE_EQ(hybrid->parameters().value("k1"), robustGain);  // untouched
}

TEST(ApplyGains, UsesKdForTheComputedTorqueController) {
  const GainSynthesis result = synthesized();
  auto ctc = makeController("ctc", 2);
  EXPECT_EQ(applyGains(result, ctc->parameters()).groups, (std::vector<std::string>{"kp", "kd"}));
  EXPECT_DOUBLE_EQ(ctc->parameters().value("kd1"), result.kv[0]);
}

TEST(ApplyGains, PsmcGetsKpOnlyAndSaysWhy) {
  const GainSynthesis result = synthesized();
  auto psmc = makeController("psmc", 2);
  const AppliedGains applied = applyGains(result, psmc->parameters());
  EXPECT_EQ(applied.groups, (std::vector<std::string>{"kp"}));
  EXPECT_NE(applied.note.find("E13"), std::string::npos);
  EXPECT_DOUBLE_EQ(psmc->parameters().value("kp2"), result.kp[1]);
}

TEST(ApplyGains, IntoAScenarioControllerSpec) {
  const GainSynthesis result = synthesized();
  ControllerSpec spec;
  spec.kind = "hybrid";
  spec.parameters["k"] = {5.0};
  applyGains(result, spec);
  ASSERT_EQ(spec.parameters.at("kp").size(), 2u);
  EXPECT_DOUBLE_EQ(spec.parameters.at("kv")[1], result.kv[1]);
  EXPECT_EQ(spec.parameters.at("k"), std::vector<double>{5.0});
}

TEST(ApplyGains, RefusesNonOptimalOrMismatchedResults) {
  GainSynthesis failed;
  failed.status = SdpStatus::Infeasible;
  auto hybrid = makeController("hybrid", 2);
  EXPECT_THROW(applyGains(failed, hybrid->parameters()), InputError);
  const GainSynthesis result = synthesized();
  auto threeJoints = makeController("hybrid", 3);
  EXPECT_THROW(applyGains(result, threeJoints->parameters()), InputError);
  auto pid = makeController("hji_nn", 2);  // no "kp" group
  EXPECT_THROW(applyGains(result, pid->parameters()), InputError);
}

}  // namespace
}  // namespace armlab::lmi
