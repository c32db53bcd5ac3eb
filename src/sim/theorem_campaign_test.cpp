// The Theorem V.1 campaign's cases: paired placements, the theorem's geometry, determinism,
// and the finding itself over many placements.
#include <gtest/gtest.h>

#include "mavoid/sim/city_campaign.hpp"
#include "mavoid/sim/theorem_campaign.hpp"

namespace mavoid::sim {
namespace {

TEST(TheoremCampaign, EveryRatioAndConditionFliesTheSamePlacements) {
  TheoremCampaignParams p;
  for (std::size_t i = 0; i < 200; ++i) {
    const TheoremCase a = theorem_case(p, i, 1.0, TheoremCondition::kExact);
    const TheoremCase b = theorem_case(p, i, 3.5, TheoremCondition::kWindAndNoise);
    EXPECT_EQ(a.leg_heading_rad, b.leg_heading_rad);
    EXPECT_EQ(a.approach_rad, b.approach_rad);
    EXPECT_EQ(a.width_m, b.width_m);
    EXPECT_EQ(a.lateral_m, b.lateral_m);
    EXPECT_EQ(a.flight_seed, b.flight_seed);
    EXPECT_NEAR(b.distance_m - a.distance_m, 2.5 * p.turn_radius_m, 1e-9);
    // The theorem's geometry: at least triangle_length away, on the leg, within the approach limit.
    EXPECT_GE(a.distance_m, 1.0 * p.turn_radius_m);
    EXPECT_LE(a.distance_m, 1.0 * p.turn_radius_m + p.max_extra_distance_m);
    EXPECT_LE(std::abs(a.lateral_m), 0.5 * a.width_m);
    EXPECT_LE(std::abs(a.approach_rad), p.max_approach_rad);
    EXPECT_GE(a.width_m, p.min_width_m);
    EXPECT_LE(a.width_m, p.max_width_m);
    EXPECT_EQ(a.wind_ned_mps, Vec3::Zero());
    EXPECT_NEAR(b.wind_ned_mps.norm(), p.wind_fraction * p.airspeed_mps, 1e-9);
  }
  // Different placements differ.
  EXPECT_NE(theorem_case(p, 0, 1.0, TheoremCondition::kExact).leg_heading_rad,
            theorem_case(p, 1, 1.0, TheoremCondition::kExact).leg_heading_rad);
  p.seed = 2;
  EXPECT_NE(theorem_case(p, 0, 1.0, TheoremCondition::kExact).leg_heading_rad,
            theorem_case(TheoremCampaignParams{}, 0, 1.0, TheoremCondition::kExact).leg_heading_rad);
}

TEST(TheoremCampaign, ACaseFliesTheSameTwice) {
  const TheoremCampaignParams p;
  const TheoremCase c = theorem_case(p, 7, 2.0, TheoremCondition::kWindAndNoise);
  const TheoremOutcome a = run_theorem_case(p, c), b = run_theorem_case(p, c);
  ASSERT_EQ(a.status, SimStatus::kOk) << a.message;
  EXPECT_EQ(a.collided, b.collided);
  EXPECT_EQ(a.flight_time_s, b.flight_time_s);
  EXPECT_EQ(a.min_clearance_m, b.min_clearance_m);
  EXPECT_EQ(a.first_decision_distance_m, b.first_decision_distance_m);
}

// The finding, on 60 placements: with the theorem's assumptions (no wind, exact laser, and the
// avoidance begun at least triangle_length from the tower) nothing collides at
// triangle_length = 3 r_t or 4 r_t; at r_t the same placements do collide, so the experiment
// can see a failure. (mavoid campaign runs the full sweep; docs/reactive.md has its table.)
TEST(TheoremCampaign, WithTheTheoremsAssumptionsNothingCollidesFromThreeTurnRadii) {
  const TheoremCampaignParams p;
  for (const double ratio : {3.0, 4.0}) {
    std::size_t held = 0;
    for (std::size_t i = 0; i < 60; ++i) {
      const TheoremOutcome o = run_theorem_case(p, theorem_case(p, i, ratio, TheoremCondition::kExact));
      ASSERT_EQ(o.status, SimStatus::kOk) << o.message;
      EXPECT_GE(o.avoidances, 1u) << "placement " << i << " ratio " << ratio;
      if (o.first_decision_distance_m < ratio * p.turn_radius_m) continue;
      ++held;
      EXPECT_FALSE(o.collided) << "placement " << i << " ratio " << ratio;
      EXPECT_EQ(o.untrackable, 0u) << "placement " << i << " ratio " << ratio;
    }
    EXPECT_GE(held, 20u) << ratio;
  }
  std::size_t collisions = 0;
  for (std::size_t i = 0; i < 60; ++i)
    collisions += run_theorem_case(p, theorem_case(p, i, 1.0, TheoremCondition::kExact)).collided ? 1 : 0;
  EXPECT_GE(collisions, 5u);
}

// Steep approaches with the fast-turning small airframe: the avoidance is often decided while
// the aircraft is still on the start corner's arc. With psi_d taken from the arc's own course
// the triangles pointed where it was turning away from, and 67 of 355 such flights at
// 2.5-4 r_t hit the tower (docs/reactive.md); psi_d is now the course toward the leg after
// the corner. Placement 212 at 4 r_t (approach -75 deg) was one of them.
TEST(TheoremCampaign, AvoidanceDecidedOnTheStartCornerClearsTheTowerOnSteepApproaches) {
  TheoremCampaignParams p;
  p.model = aircraft::ModelKind::kSixDof;
  p.airframe = aircraft::ultrastick25e_airframe();
  p.airspeed_mps = 17.0;
  p.turn_radius_m = 35.0;
  const TheoremOutcome o212 = run_theorem_case(p, theorem_case(p, 212, 4.0, TheoremCondition::kExact));
  ASSERT_EQ(o212.status, SimStatus::kOk) << o212.message;
  EXPECT_LT(o212.c.approach_rad, geometry::deg_to_rad(-70.0));
  EXPECT_FALSE(o212.collided);
  std::size_t steep = 0;
  for (std::size_t i = 0; i < 400 && steep < 40; ++i) {
    const TheoremCase c = theorem_case(p, i, 3.0, TheoremCondition::kExact);
    if (std::abs(c.approach_rad) < geometry::deg_to_rad(60.0)) continue;
    const TheoremOutcome o = run_theorem_case(p, c);
    ASSERT_EQ(o.status, SimStatus::kOk) << o.message;
    if (o.first_decision_distance_m < 3.0 * p.turn_radius_m) continue;  // seen late: outside the theorem
    ++steep;
    EXPECT_FALSE(o.collided) << "placement " << i << ", approach " << geometry::rad_to_deg(c.approach_rad) << " deg";
  }
  EXPECT_GE(steep, 40u);
}

TEST(TheoremCampaign, BadParametersAreNamed) {
  TheoremCampaignParams p;
  EXPECT_EQ(validate(p), "");
  p.ratios = {};
  EXPECT_EQ(validate(p), "ratios: at least one triangle_length / r_t is needed");
  p = {};
  p.ratios = {1.0, -2.0};
  EXPECT_EQ(validate(p), "ratios: -2 is out of range (0, 20]");
  p = {};
  p.placements = 0;
  EXPECT_EQ(validate(p), "placements = 0 is out of range [1, 1000000]");
  p = {};
  p.min_width_m = 30.0;
  p.max_width_m = 20.0;
  EXPECT_NE(validate(p).find("tower widths"), std::string::npos);
  // The 6-DOF model flies the campaign's airframe, within its envelope.
  p = {};
  p.model = aircraft::ModelKind::kSixDof;
  p.airframe = aircraft::ultrastick25e_airframe();
  p.airspeed_mps = 30.0;
  EXPECT_NE(validate(p).find("outside the envelope [12, 22] of airframe 'ultrastick25e'"), std::string::npos) << validate(p);
  p.airspeed_mps = 17.0;
  EXPECT_EQ(validate(p), "");
  p.model = aircraft::ModelKind::kGuidance;  // the airframe is not flown
  p.airspeed_mps = 30.0;
  EXPECT_EQ(validate(p), "");
}

// A campaign case flown by the 6-DOF model flies the campaign's airframe.
TEST(TheoremCampaign, SixDofCasesFlyTheCampaignsAirframe) {
  TheoremCampaignParams p;
  p.model = aircraft::ModelKind::kSixDof;
  p.airframe = aircraft::ultrastick25e_airframe();
  p.airspeed_mps = 17.0;
  p.turn_radius_m = 35.0;
  const TheoremOutcome o = run_theorem_case(p, theorem_case(p, 0, 3.0, TheoremCondition::kExact));
  EXPECT_EQ(o.status, SimStatus::kOk);
  EXPECT_FALSE(o.collided);
  EXPECT_GE(o.avoidances, 1u);
}

}  // namespace
}  // namespace mavoid::sim

namespace {

using namespace mavoid;

// Flights made by hand: who collided, how far from the tower the avoidance began.
sim::TheoremOutcome flight(sim::TheoremCondition condition, double ratio, bool collided, double first_decision_m,
                           bool planned = true) {
  sim::TheoremOutcome o;
  o.c.condition = condition;
  o.c.ratio = ratio;
  o.collided = collided;
  o.first_decision_distance_m = first_decision_m;
  o.planned = planned;
  return o;
}

TEST(TheoremRates, CountPlannedFlightsPerConditionAndRatioAndThoseBegunBeyondTheTrianglesLength) {
  using C = sim::TheoremCondition;
  const double r_t = 30.0;
  // At ratio 2, triangle_length is 60 m.
  const std::vector<sim::TheoremOutcome> flights{
      flight(C::kExact, 2.0, true, 40.0),       flight(C::kExact, 2.0, false, 60.0), flight(C::kExact, 2.0, true, 75.0),
      flight(C::kExact, 2.0, true, 80.0, false),  // not planned: not flown, not counted
      flight(C::kExact, 3.0, false, 95.0),      flight(C::kWindAndNoise, 2.0, true, -1.0)};
  const std::vector<sim::TheoremRate> rates =
      sim::theorem_rates(flights, {C::kExact, C::kWindAndNoise}, {2.0, 3.0}, r_t);
  ASSERT_EQ(rates.size(), 4u);
  EXPECT_EQ(rates[0].condition, C::kExact);
  EXPECT_EQ(rates[0].ratio, 2.0);
  EXPECT_EQ(rates[0].all.runs, 3u);
  EXPECT_EQ(rates[0].all.events, 2u);
  EXPECT_EQ(rates[0].beyond_length.runs, 2u);
  EXPECT_EQ(rates[0].beyond_length.events, 1u);
  EXPECT_DOUBLE_EQ(rates[0].all.rate(), 2.0 / 3.0);
  EXPECT_EQ(rates[1].ratio, 3.0);
  EXPECT_EQ(rates[1].all.runs, 1u);
  EXPECT_EQ(rates[1].beyond_length.runs, 1u);
  EXPECT_EQ(rates[2].condition, C::kWindAndNoise);
  EXPECT_EQ(rates[2].all.events, 1u);
  EXPECT_EQ(rates[2].beyond_length.runs, 0u);  // it never decided
  EXPECT_EQ(rates[3].all.runs, 0u);
  EXPECT_EQ(rates[3].all.rate(), 0.0);
  EXPECT_EQ(rates[3].all.interval().high, 1.0);
}

}  // namespace

namespace {

TEST(CityFlightsSummary, CountsThePlannedFlightsAndSortsTheirValues) {
  std::vector<sim::CityOutcome> flights(4);
  const double alt[] = {3.0, 1.0, 9.0, 2.0};
  for (std::size_t i = 0; i < flights.size(); ++i) {
    flights[i].planned = i != 2;  // the third found no path: its 9 m is not counted
    flights[i].max_altitude_error_m = alt[i];
    flights[i].max_cross_track_m = 10.0 - alt[i];
    flights[i].turn_radius_m = 50.0 + static_cast<double>(i);
    flights[i].clearance_m = 5.0;
    flights[i].collided = i == 3;
    flights[i].tracking_held = i != 0;
  }
  std::vector<const sim::CityOutcome*> group;
  for (const sim::CityOutcome& f : flights) group.push_back(&f);
  const sim::CityFlightsSummary s = sim::summarize_city_flights(group);
  EXPECT_EQ(s.flights, 3u);
  EXPECT_EQ(s.unplanned, 1u);
  EXPECT_EQ(s.collisions, 1u);
  EXPECT_EQ(s.tracking_held, 2u);
  EXPECT_EQ(s.max_altitude_error_m, (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(s.max_cross_track_m, (std::vector<double>{7.0, 8.0, 9.0}));
  EXPECT_EQ(s.turn_radius_m, (std::vector<double>{50.0, 51.0, 53.0}));
  EXPECT_EQ(sim::nearest_rank_quantile(s.max_altitude_error_m, 0.5), 2.0);
  EXPECT_EQ(sim::summarize_city_flights({}).flights, 0u);
}

}  // namespace
