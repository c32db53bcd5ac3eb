// The pop-up campaign's cases (sim::PopupCampaignParams): drawn from the seed and the index
// alone, and the comparison it exists for: in a street the triangles cannot pass, the replan in
// flight takes the aircraft round the tower, as an oracle that knew it does.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mavoid/sim/popup_campaign.hpp"

namespace mavoid::sim {
namespace {

TEST(PopupCampaign, CitiesAreDrawnFromTheSeedAndTheIndexAlone) {
  PopupCampaignParams p;
  PopupCampaignParams more = p;
  more.cities = 500;
  for (std::size_t i = 0; i < 12; ++i) {
    const PopupCity a = popup_city(p, i), b = popup_city(more, i);
    EXPECT_EQ(a.city_seed, b.city_seed);
    EXPECT_EQ(a.flight_seed, b.flight_seed);
    EXPECT_NEAR(a.wind_ned_mps.head<2>().norm(), p.wind_speed_mps, 1e-9);
    if (i % 2 == 0) {
      EXPECT_EQ(a.street_width_m, p.city.street_width_m);
    } else {
      EXPECT_GE(a.street_width_m, p.narrow_street_m);
      EXPECT_LT(a.street_width_m, p.city.street_width_m);
    }
  }
  EXPECT_NE(popup_city(p, 0).city_seed, popup_city(p, 1).city_seed);
  PopupCampaignParams bad = p;
  bad.fractions = {0.5, 1.0};
  EXPECT_NE(validate(bad).find("fractions: 1 is out of range"), std::string::npos);
  bad = p;
  bad.narrow_street_m = 40.0;
  EXPECT_NE(validate(bad).find("narrow_street_m"), std::string::npos);
  bad = p;
  bad.replan_bounds_margin_m = -1.0;
  EXPECT_NE(validate(bad).find("replan-margin = -1 m is out of range"), std::string::npos);
}

TEST(PopupCampaign, AMarginBeyondTheBoundsIsGivenAlikeToTheAircraftsReplansAndTheOracle) {
  // City 0 of seed 1: a tower in the outer street near the goal leaves no way round inside the
  // city's bounds, which end at that street; 150 m beyond them, the oracle and the aircraft's
  // replan both go round outside.
  PopupCampaignParams p;
  EXPECT_EQ(p.replan_bounds_margin_m, 150.0);  // the campaign's cities stand on open ground
  p.replan_bounds_margin_m = 0.0;
  const PopupCityPlan fenced = plan_popup_city(p, 0);
  ASSERT_TRUE(fenced.planned) << fenced.message;
  EXPECT_EQ(fenced.sim.reactive.replan.bounds_margin_m, 0.0);
  const PopupOutcome no_way = run_popup_case(p, fenced, 0.9, 20.0, PopupCondition::kOracle);
  EXPECT_FALSE(no_way.flown);
  EXPECT_NE(no_way.message.find("no path round the tower"), std::string::npos);
  p.replan_bounds_margin_m = 150.0;
  const PopupCityPlan open = plan_popup_city(p, 0);
  ASSERT_TRUE(open.planned) << open.message;
  EXPECT_EQ(open.sim.reactive.replan.bounds_margin_m, 150.0);
  const PopupOutcome oracle = run_popup_case(p, open, 0.9, 20.0, PopupCondition::kOracle);
  ASSERT_TRUE(oracle.flown) << oracle.message;
  EXPECT_FALSE(oracle.collided);
  EXPECT_TRUE(oracle.completed);
  const PopupOutcome replan = run_popup_case(p, open, 0.9, 20.0, PopupCondition::kReplan);
  ASSERT_TRUE(replan.flown) << replan.message;
  EXPECT_FALSE(replan.collided);
  EXPECT_GE(replan.replans, 1u);
}

TEST(PopupCampaign, TheReplanTakesTheAircraftRoundTowersInStreetsTheTrianglesCannotPass) {
  // City 0 of seed 1 (30 m streets, 6 m/s of wind): towers on the planned path where the
  // paper's triangles hit a wall beside the street.
  PopupCampaignParams p;
  const PopupCityPlan plan = plan_popup_city(p, 0);
  ASSERT_TRUE(plan.planned) << plan.message;
  std::size_t paper = 0, replan = 0, oracle = 0, replans = 0;
  for (const double fraction : {0.2, 0.3, 0.5, 0.6}) {
    const PopupOutcome a = run_popup_case(p, plan, fraction, 20.0, PopupCondition::kPaper);
    const PopupOutcome b = run_popup_case(p, plan, fraction, 20.0, PopupCondition::kReplan);
    const PopupOutcome c = run_popup_case(p, plan, fraction, 20.0, PopupCondition::kOracle);
    ASSERT_TRUE(a.flown && b.flown && c.flown) << fraction;
    EXPECT_EQ(a.replans, 0u);
    EXPECT_GT(b.first_detection_m, 0.0);
    paper += a.collided ? 1 : 0;
    replan += b.collided ? 1 : 0;
    oracle += c.collided ? 1 : 0;
    replans += b.replans;
    EXPECT_EQ(popup_tower(plan, fraction, 20.0, 100.0).center_ne_m, a.tower_ne_m);
  }
  EXPECT_GE(paper, 3u);
  EXPECT_LE(replan, 1u);
  EXPECT_EQ(oracle, 0u);
  EXPECT_GE(replans, 3u);
}

TEST(PopupCampaign, ACollisionIsJudgedByWhetherAWayRoundExistedFromWhereTheTowerWasFirstSeen) {
  PopupCampaignParams p;
  const PopupCityPlan plan = plan_popup_city(p, 0);
  ASSERT_TRUE(plan.planned) << plan.message;
  // The paper's triangles hit walls in this city's streets where the replan passes: each such
  // collision is judged, from a first sight within the laser's range, before the collision.
  std::size_t judged = 0, exists = 0;
  for (const double fraction : {0.2, 0.3, 0.5, 0.6}) {
    FlightResult flight;
    const PopupOutcome a = run_popup_case(p, plan, fraction, 20.0, PopupCondition::kPaper, &flight);
    const PopupOutcome b = run_popup_case(p, plan, fraction, 20.0, PopupCondition::kReplan);
    if (!a.collided) {
      EXPECT_EQ(a.way_from_sight, PopupOutcome::SightWay::kNotJudged);
      continue;
    }
    ++judged;
    ASSERT_NE(a.way_from_sight, PopupOutcome::SightWay::kNotJudged);
    ASSERT_NE(a.way_from_sight, PopupOutcome::SightWay::kNeverSeen) << fraction;
    EXPECT_GT(a.first_sight_m, 0.0);
    EXPECT_LE(a.first_sight_m, plan.sim.laser.reach.range_m);
    EXPECT_LE(a.first_sight_t_s, a.flight_time_s);
    exists += a.way_from_sight == PopupOutcome::SightWay::kExists && !b.collided ? 1 : 0;
  }
  EXPECT_GE(judged, 3u);
  EXPECT_GE(exists, 2u);

  // A tower over the goal: no way round from anywhere, whatever was seen (the paper's aircraft
  // flies into it; the replanning one, free beyond the bounds, keeps clear until the timeout).
  const PopupBox over_goal = popup_tower(plan, 0.95, 400.0, p.tower_height_m);
  const world::World truth = with_popups(plan.map, {over_goal});
  FlightResult flight;
  const PopupOutcome c = run_popup_case(p, plan, 0.95, 400.0, PopupCondition::kPaper, &flight);
  ASSERT_TRUE(c.collided);
  double t_s = -1.0, range_m = -1.0;
  EXPECT_EQ(way_round_from_sight(plan, truth, over_goal, flight, &t_s, &range_m), PopupOutcome::SightWay::kNone);
  const PopupOutcome kept_clear = run_popup_case(p, plan, 0.95, 400.0, PopupCondition::kReplan);
  EXPECT_TRUE(kept_clear.flown);
  EXPECT_FALSE(kept_clear.collided);
  EXPECT_FALSE(kept_clear.completed);
  // A flight whose laser never hit it: never seen.
  flight.laser.clear();
  EXPECT_EQ(way_round_from_sight(plan, truth, over_goal, flight, &t_s, &range_m), PopupOutcome::SightWay::kNeverSeen);
}

TEST(PopupCampaign, AnAircraftThatKnowsEveryBuildingTakesNoneOfItsReturnsForANewObstacle) {
  // The oracle flies with the tower on its map, so every return is the map's. In these cities
  // (seed, city) the navigation's drift put returns from mapped walls at 30-60 m more than
  // 3 m + 2 % of the range off the map (reactive.map_tolerance_m and _per_m before 2026-12-25)
  // and they were taken for new obstacles; the tolerance now covers the drift near and is
  // tighter far (docs/reactive.md, "Known obstacles").
  for (const auto& [seed, city] : {std::pair<std::uint64_t, std::size_t>{2, 26}, {3, 15}, {4, 4}, {1, 0}, {1, 1}}) {
    PopupCampaignParams p;
    p.seed = seed;
    const PopupCityPlan plan = plan_popup_city(p, city);
    ASSERT_TRUE(plan.planned) << plan.message;
    for (const double fraction : {0.3, 0.5}) {
      const PopupOutcome o = run_popup_case(p, plan, fraction, 20.0, PopupCondition::kOracle);
      ASSERT_TRUE(o.flown) << o.message;
      EXPECT_FALSE(o.collided) << "seed " << seed << " city " << city << " at " << fraction;
      EXPECT_LT(o.first_detection_m, 0.0) << "seed " << seed << " city " << city << " at " << fraction;
    }
  }
}

TEST(PopupCampaign, AfterADeepReplanThatFoundNothingTheNextDeepOneWaitsWhileTheFirstPassGoesOn) {
  // City 0 of seed 1, a 20 m tower at 0.4: in its street no replan is found for seconds
  // (the benchmark's last-resort flight). Deeper passes are spaced by deep_retry_failed_s; the
  // first pass is still tried in between, and one of them, or a later deep one, finds the way.
  PopupCampaignParams p;
  p.judge_collisions = false;
  PopupCityPlan plan = plan_popup_city(p, 0);
  ASSERT_TRUE(plan.planned) << plan.message;
  auto deep_gaps = [&](double spacing_s, std::size_t* first_pass_between, bool* found) {
    plan.sim.reactive.replan.deep_retry_failed_s = spacing_s;
    FlightResult r;
    const PopupOutcome o = run_popup_case(p, plan, 0.4, 20.0, PopupCondition::kReplan, &r);
    EXPECT_TRUE(o.flown) << o.message;
    EXPECT_FALSE(o.collided) << spacing_s;
    double least_gap_s = std::numeric_limits<double>::infinity();
    double last_failed_deep_s = -std::numeric_limits<double>::infinity();
    *first_pass_between = 0;
    *found = false;
    for (const DecisionRecord& d : r.decisions) {
      const flight::ReactiveDecision& c = d.decision;
      if (!c.replan_tried) continue;
      const bool ok = c.replan_status == flight::ReplanResult::Status::kFound;
      *found = *found || ok;
      if (c.replan_deep) {
        least_gap_s = std::min(least_gap_s, c.t_s - last_failed_deep_s);
        if (!ok) last_failed_deep_s = c.t_s;
      } else if (std::isfinite(last_failed_deep_s) && c.t_s - last_failed_deep_s < spacing_s) {
        ++*first_pass_between;
      }
    }
    return least_gap_s;
  };
  std::size_t between = 0;
  bool found = false;
  EXPECT_GE(deep_gaps(1.0, &between, &found), 1.0 - 1e-9);
  EXPECT_GE(between, 2u);
  EXPECT_TRUE(found);
  // Without the spacing the deep passes follow each other at every laser shot.
  EXPECT_LT(deep_gaps(0.0, &between, &found), 0.5);
}

}  // namespace
}  // namespace mavoid::sim

namespace {

using namespace mavoid;

// A tower flown under three conditions by hand: who flew, collided, and whether the oracle
// found a way round, which decides the towers counted in the rate.
sim::PopupOutcome popup_flight(sim::PopupCondition c, bool flown, bool collided, double detection_m = -1.0) {
  sim::PopupOutcome o;
  o.condition = c;
  o.flown = flown;
  o.collided = collided;
  o.hit_tower = collided;
  o.first_detection_m = detection_m;
  o.replans = collided ? 1 : 0;
  return o;
}

TEST(PopupConditionSummary, TheRateCountsOnlyTowersTheOracleFoundAWayRound) {
  using C = sim::PopupCondition;
  const std::vector<C> conditions{C::kPaper, C::kReplan, C::kOracle};
  const std::vector<sim::PopupOutcome> outcomes{
      // tower 0: a way round exists; paper collides, replan does not
      popup_flight(C::kPaper, true, true, 120.0), popup_flight(C::kReplan, true, false, 150.0), popup_flight(C::kOracle, true, false),
      // tower 1: the oracle found none; both collide, and neither counts in the rate
      popup_flight(C::kPaper, true, true), popup_flight(C::kReplan, true, true, 90.0), popup_flight(C::kOracle, false, false),
      // tower 2: a way round; replan collides
      popup_flight(C::kPaper, false, false), popup_flight(C::kReplan, true, true, 60.0), popup_flight(C::kOracle, true, false)};
  const std::vector<sim::PopupConditionSummary> s = sim::summarize_popup_conditions(outcomes, conditions);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].condition, C::kPaper);
  EXPECT_EQ(s[0].flown, 2u);
  EXPECT_EQ(s[0].collisions, 2u);
  EXPECT_EQ(s[0].where_a_way_round_exists.runs, 1u);
  EXPECT_EQ(s[0].where_a_way_round_exists.events, 1u);
  EXPECT_EQ(s[1].flown, 3u);
  EXPECT_EQ(s[1].collisions, 2u);
  EXPECT_EQ(s[1].where_a_way_round_exists.runs, 2u);
  EXPECT_EQ(s[1].where_a_way_round_exists.events, 1u);
  EXPECT_EQ(s[1].collided_with_a_way_round, (std::vector<std::size_t>{7}));
  EXPECT_EQ(s[1].first_detection_m, (std::vector<double>{150.0, 90.0, 60.0}));
  EXPECT_EQ(s[1].replans, 2u);
  EXPECT_EQ(s[2].flown, 2u);
  EXPECT_EQ(s[2].where_a_way_round_exists.runs, 2u);
  // Without an oracle every tower flown counts.
  const std::vector<sim::PopupOutcome> no_oracle{popup_flight(C::kPaper, true, true), popup_flight(C::kPaper, true, false)};
  const std::vector<sim::PopupConditionSummary> p = sim::summarize_popup_conditions(no_oracle, {C::kPaper});
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].where_a_way_round_exists.runs, 2u);
  EXPECT_EQ(p[0].where_a_way_round_exists.events, 1u);
  EXPECT_TRUE(sim::summarize_popup_conditions(outcomes, {}).empty());
}

}  // namespace
