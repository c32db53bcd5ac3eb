// The Theorem V.1 campaign's files (campaign_records.hpp): the rows say what the flights and
// rates were, the CSV and JSON rates agree.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mavoid/io/campaign_records.hpp"

namespace {

using namespace mavoid;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(CampaignRecords, RunsCsvHasARowPerFlightSayingWhetherTheAvoidanceBeganBeyondTheLength) {
  sim::TheoremOutcome near, far;
  near.c.condition = sim::TheoremCondition::kExact;
  near.c.ratio = 2.0;
  near.c.index = 3;
  near.collided = true;
  near.first_decision_distance_m = 59.0;
  far = near;
  far.collided = false;
  far.first_decision_distance_m = 60.0;
  far.replans = 2;
  const std::vector<std::string> rows = lines(io::theorem_runs_csv({near, far}, 30.0));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].rfind("condition,ratio,placement,", 0), 0u);
  EXPECT_EQ(rows[1].rfind("exact,2.000,3,", 0), 0u) << rows[1];
  // collided, ..., avoidance_began_beyond_length: the 15th and 16th columns.
  auto column = [](const std::string& row, int k) {
    std::istringstream in(row);
    std::string cell;
    for (int i = 0; i <= k; ++i) std::getline(in, cell, ',');
    return cell;
  };
  EXPECT_EQ(column(rows[1], 10), "1");
  EXPECT_EQ(column(rows[1], 15), "0");
  EXPECT_EQ(column(rows[2], 10), "0");
  EXPECT_EQ(column(rows[2], 15), "1");
  EXPECT_EQ(column(rows[2], 20), "2");
}

TEST(CampaignRecords, RatesCsvAndJsonAgree) {
  sim::TheoremRate r;
  r.condition = sim::TheoremCondition::kWindAndNoise;
  r.ratio = 3.0;
  r.all = {200, 12};
  r.beyond_length = {150, 3};
  sim::TheoremRate empty;
  empty.ratio = 1.0;
  const std::vector<sim::TheoremRate> rates{r, empty};
  const std::vector<std::string> rows = lines(io::theorem_rates_csv(rates));
  ASSERT_EQ(rows.size(), 3u);
  const sim::RateInterval ci = sim::wilson_interval(12, 200);
  EXPECT_EQ(rows[1], fmt::format("wind-noise,3.000,200,12,0.06000,{:.5f},{:.5f},150,3,0.02000,{:.5f},{:.5f}", ci.low, ci.high,
                                 sim::wilson_interval(3, 150).low, sim::wilson_interval(3, 150).high));
  EXPECT_EQ(rows[2], "exact,1.000,0,0,0.00000,0.00000,1.00000,0,0,0.00000,0.00000,1.00000");
  const nlohmann::ordered_json j = io::theorem_rates_json(rates);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["condition"], "wind-noise");
  EXPECT_EQ(j[0]["flights"], 200);
  EXPECT_EQ(j[0]["collisions_beyond_length"], 3);
  EXPECT_DOUBLE_EQ(j[0]["rate"].get<double>(), 0.06);
  EXPECT_DOUBLE_EQ(j[0]["ci95"][0].get<double>(), ci.low);
  EXPECT_DOUBLE_EQ(j[1]["ci95_beyond_length"][1].get<double>(), 1.0);
}

}  // namespace

namespace {

TEST(CampaignRecords, CityAndPopupRunsQuoteObstacleNamesAsCsvDoes) {
  sim::CityOutcome city;
  city.airframe = "aerosonde";
  city.airspeed_mps = 20.0;
  city.planned = true;
  city.collided = true;
  city.obstacle = "building \"B7\", east";
  const std::vector<std::string> c = lines(io::city_runs_csv({city}));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].rfind("airframe,airspeed_mps,autopilot,", 0), 0u);
  EXPECT_NE(c[1].find(",1,\"building \"\"B7\"\", east\","), std::string::npos) << c[1];

  sim::PopupOutcome popup;
  popup.condition = sim::PopupCondition::kReplan;
  popup.flown = true;
  popup.obstacle = "popup 1";
  const std::vector<std::string> t = lines(io::popup_runs_csv({popup, popup}));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].rfind("city,street_width_m,fraction,", 0), 0u);
  EXPECT_NE(t[1].find(",replan,1,0,0,\"popup 1\","), std::string::npos) << t[1];
  EXPECT_EQ(t[1], t[2]);
}

}  // namespace
