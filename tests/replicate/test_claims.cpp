// The claims' rules (replicate/claims.hpp): each relation decides from the numbers it is given, a missing number
// makes a claim undecidable, and the embedded claims file parses with every variant.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "armlab/replicate/claims.hpp"
#include "armlab/util/error.hpp"

namespace armlab::replicate {
namespace {

/// Numbers by "controller|joint".
Measure table(const std::map<std::string, double>& values) {
  return [values](const MeasureQuery& q) -> std::optional<double> {
    const auto found = values.find(q.controller + "|" + q.joint);
    if (found == values.end()) return std::nullopt;
    return found->second;
  };
}

ClaimRule rule(const std::string& relation, std::vector<std::string> others = {"B", "C"}) {
  ClaimRule r;
  r.experiment = "e";
  r.metric = "m";
  r.subject = "A";
  r.others = std::move(others);
  r.joints = {"1", "2"};
  r.relation = relation;
  return r;
}

TEST(Claims, BelowByFactorCountsEveryJointAndComparator) {
  ClaimRule r = rule("below_by_factor");
  r.factor = 1.5;
  const std::map<std::string, double> all = {{"A|1", 1}, {"B|1", 2}, {"C|1", 3}, {"A|2", 1}, {"B|2", 2}, {"C|2", 3}};
  EXPECT_EQ(evaluate(r, table(all)).verdict, Verdict::holds);
  std::map<std::string, double> some = all;
  some["B|2"] = 1.2;  // 1 × 1.5 > 1.2: this comparison fails, the other three pass
  const Evaluation part = evaluate(r, table(some));
  EXPECT_EQ(part.verdict, Verdict::holdsInPart);
  EXPECT_EQ(part.checks.size(), 4u);
  std::map<std::string, double> none = {{"A|1", 9}, {"B|1", 2}, {"C|1", 3}, {"A|2", 9}, {"B|2", 2}, {"C|2", 3}};
  EXPECT_EQ(evaluate(r, table(none)).verdict, Verdict::doesNotHold);
}

TEST(Claims, MissingNumberCannotBeDecided) {
  const Evaluation e = evaluate(rule("below_by_factor"), table({{"A|1", 1}, {"B|1", 2}}));
  EXPECT_EQ(e.verdict, Verdict::cannotBeDecided);
  EXPECT_NE(e.reason.find("was not measured"), std::string::npos) << e.reason;
}

TEST(Claims, AllWithinFactorIsTheSpreadPerJoint) {
  ClaimRule r = rule("all_within_factor");
  r.factor = 2;
  EXPECT_EQ(evaluate(r, table({{"A|1", 1}, {"B|1", 1.5}, {"C|1", 1.9}, {"A|2", 1}, {"B|2", 1}, {"C|2", 2.1}})).verdict,
            Verdict::holdsInPart);
}

TEST(Claims, NeverComesLastInAnOrderAndFailsNearValues) {
  const double never = std::nan("");
  ClaimRule order = rule("ordered");
  order.joints = {"1"};
  EXPECT_EQ(evaluate(order, table({{"A|1", 0.1}, {"B|1", 0.2}, {"C|1", never}})).verdict, Verdict::holds);
  EXPECT_EQ(evaluate(order, table({{"A|1", never}, {"B|1", 0.2}, {"C|1", 0.3}})).verdict, Verdict::doesNotHold);
  ClaimRule near = rule("near_values");
  near.joints = {"1"};
  near.values = {0.06, 0.2, 6.5};
  near.factor = 2;
  const Evaluation e = evaluate(near, table({{"A|1", never}, {"B|1", 0.3}, {"C|1", 20}}));
  EXPECT_EQ(e.verdict, Verdict::holdsInPart);  // only B is within a factor 2 of its printed time
  ASSERT_EQ(e.checks.size(), 3u);
  EXPECT_TRUE(e.checks[1].passed);
}

TEST(Claims, RatioInAndAtMost) {
  ClaimRule ratio = rule("ratio_in", {"B"});
  ratio.low = 0.2, ratio.high = 0.4;
  EXPECT_EQ(evaluate(ratio, table({{"A|1", 0.3}, {"B|1", 1}, {"A|2", 0.5}, {"B|2", 1}})).verdict, Verdict::holdsInPart);
  ClaimRule limit = rule("at_most", {});
  limit.limit = 5;
  EXPECT_EQ(evaluate(limit, table({{"A|1", 4.9}, {"A|2", 5.1}})).verdict, Verdict::holdsInPart);
}

TEST(Claims, EmbeddedFileParsesWithItsVariants) {
  const std::vector<Claim> claims = parseClaims(embeddedClaimsText());
  ASSERT_GE(claims.size(), 10u);
  const auto found = std::find_if(claims.begin(), claims.end(), [](const Claim& c) { return c.id == "c4_6_1_steady_state"; });
  ASSERT_NE(found, claims.end());
  ASSERT_FALSE(found->sensitivity.empty());
  // A variant overrides one key and keeps the rest of the claim's rule.
  EXPECT_EQ(found->sensitivity[0].rule.settlingTime.value_or(0), 5.0);
  EXPECT_EQ(found->sensitivity[0].rule.metric, found->rule.metric);
}

TEST(Claims, AStoredVerdictOrAnUnknownRelationIsRefused) {
  const std::string base =
      R"({"claims": [{"id": "x", "section": "s", "thesis": "t", "thesis_number": "n", "figure": "f",
                      "rule": {"experiment": "e", "metric": "m", "subject": "A", "others": ["B"], "relation": "REL"}EXTRA}]})";
  const auto with = [&](const std::string& relation, const std::string& extra) {
    std::string text = base;
    text.replace(text.find("REL"), 3, relation);
    text.replace(text.find("EXTRA"), 5, extra);
    return text;
  };
  EXPECT_NO_THROW(parseClaims(with("below_by_factor", "")));
  EXPECT_THROW(parseClaims(with("bigger", "")), InputError);
  EXPECT_THROW(parseClaims(with("below_by_factor", R"(, "verdict": "holds")")), InputError);
}

}  // namespace
}  // namespace armlab::replicate
