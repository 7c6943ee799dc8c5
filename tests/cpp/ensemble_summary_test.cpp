// SPDX-License-Identifier: MIT
// ensemble_statistics / ensemble_json / ensemble_members_csv on hand-made member summaries.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "dda/ensemble_summary.h"
#include "dda/errors.h"

using namespace dda;

namespace {
std::string member(double phi, double q, bool elastic, const char* model_or_null) {
  return nlohmann::json{{"peak", {{"phi_deg", phi}, {"q_Pa", q}}},
                        {"loops", {{{"elastic_above_sigma3", elastic}}}},
                        {"vs_paper", {{{"quantity", "peak friction angle (deg)"}, {"paper", 46},
                                       {"model", model_or_null ? nlohmann::json(std::stod(model_or_null)) : nlohmann::json(nullptr)}}}}}
      .dump();
}
}  // namespace

TEST(EnsembleSummary, StatisticsOfEveryNumericFigure) {
  const std::vector<std::string> m = {member(40, 1e6, true, "40"), member(44, 2e6, false, "44"), member(48, 3e6, true, "48"),
                                      member(52, 4e6, true, nullptr)};
  const std::vector<EnsembleStatistic> s = ensemble_statistics(m);
  ASSERT_EQ(s.size(), 3u);  // peak.phi_deg, peak.q_Pa, loops.0.elastic_above_sigma3 (vs_paper apart)
  EXPECT_EQ(s[0].quantity, "loops.0.elastic_above_sigma3");  // nlohmann orders an object's keys
  EXPECT_DOUBLE_EQ(s[0].mean, 0.75);                         // the share of members for which it holds
  const EnsembleStatistic& phi = s[1];
  EXPECT_EQ(phi.quantity, "peak.phi_deg");
  EXPECT_EQ(phi.members, 4);
  EXPECT_DOUBLE_EQ(phi.mean, 46);
  EXPECT_NEAR(phi.std, std::sqrt(80.0 / 3), 1e-12);  // deviations -6, -2, 2, 6
  EXPECT_DOUBLE_EQ(phi.min, 40);
  EXPECT_DOUBLE_EQ(phi.max, 52);
  // type 7 quantiles: h = 3 p, so 2.5 % is 40 + 0.075 x 4 and 97.5 % is 48 + 0.925 x 4
  EXPECT_NEAR(phi.interval_low, 40.3, 1e-12);
  EXPECT_NEAR(phi.interval_high, 51.7, 1e-12);
  // t(0.975, 3) = 3.18245
  const double half = (phi.mean_high - phi.mean_low) / 2;
  EXPECT_NEAR(half / (phi.std / 2), 3.18245, 1e-4);
  // 41 members: t(0.975, 40) = 2.02108 from the expansion
  const std::vector<std::string> many(41, member(40, 1, true, "40"));
  std::vector<std::string> varied = many;
  varied[0] = member(41, 1, true, "41");
  const EnsembleStatistic wide = ensemble_statistics(varied)[1];
  EXPECT_NEAR((wide.mean_high - wide.mean) / (wide.std / std::sqrt(41.0)), 2.02108, 1e-4);
}

TEST(EnsembleSummary, PaperRowsSayWhetherThePaperIsInside) {
  const std::vector<std::string> m = {member(40, 1e6, true, "40"), member(44, 2e6, true, "44"), member(47, 3e6, true, "47"),
                                      member(52, 4e6, true, nullptr)};
  const nlohmann::json j = nlohmann::json::parse(ensemble_json({"a", "b", "c", "d"}, m, {{"e", "exit code 3"}}));
  ASSERT_EQ(j["vs_paper"].size(), 1u);
  const auto& row = j["vs_paper"][0];
  EXPECT_EQ(row["members"], 3);  // the null model value is left out
  EXPECT_EQ(row["paper"], 46);
  EXPECT_TRUE(row["paper_inside_interval"].get<bool>());
  EXPECT_EQ(j["failed"][0]["name"], "e");
  EXPECT_EQ(j["statistics"]["peak.q_Pa"]["max"], 4e6);
  const std::vector<std::string> high = {member(30, 1, true, "30"), member(31, 1, true, "31")};
  EXPECT_FALSE(nlohmann::json::parse(ensemble_json({"a", "b"}, high))["vs_paper"][0]["paper_inside_interval"].get<bool>());
}

TEST(EnsembleSummary, MembersCsvHasOneRowPerMember) {
  const std::string csv = ensemble_members_csv({"m0", "m1"}, {member(40, 1e6, true, "40"), member(44, 2e6, false, "44")});
  EXPECT_EQ(csv, "member,loops.0.elastic_above_sigma3,peak.phi_deg,peak.q_Pa\nm0,1,40,1000000\nm1,0,44,2000000\n");
}

TEST(EnsembleSummary, BadMembersAreNamed) {
  try {
    ensemble_statistics({member(40, 1, true, "40"), "{not json"});
    FAIL() << "accepted a member that is not JSON";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("member 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ensemble_json({"a"}, {}), InputError);
}
