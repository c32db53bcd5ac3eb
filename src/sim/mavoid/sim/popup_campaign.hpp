#pragma once
// Pop-ups in city streets (docs/reactive.md, "Pop-ups in the city"): random cities of the
// paper's kind and with narrower streets, a path planned through each for the aircraft in its
// wind, and one pop-up tower put on that path at each of several fractions of its length, in
// several sizes. Each case is flown under every condition asked for, so the comparison is paired:
//  - kPaper: the paper's reactive planner alone (the triangles; eq. 7's trajectory scan);
//  - kScan: the triangles with the trajectory scan along the path followed;
//  - kReplan: mavoid's aircraft: the path scan, the replan in flight and the last resort;
//  - kOracle: the same mission planned a priori with the tower on the map (a path round it found
//    within the planner's budget tells that one exists), flown with the tower known.
// The collision rate of kReplan less kOracle's is the cost of not knowing the tower.
// Pure: no threads, clocks or files (the popup-campaign command runs the cities on every core).
#include <cstdint>
#include <string>
#include <vector>

#include "mavoid/sim/simulation.hpp"
#include "mavoid/sim/statistics.hpp"
#include "mavoid/world/city.hpp"

namespace mavoid::sim {

struct PopupCampaignParams {
  std::size_t cities = 20;
  std::vector<double> fractions{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};  // of the planned path
  std::vector<double> widths_m{20.0, 40.0};   // square towers
  double tower_height_m = 100.0;
  // Street width: the paper's (city.street_width_m) in even cities, drawn from
  // [narrow_street_m, the paper's) in odd ones.
  double narrow_street_m = 20.0;
  double turn_radius_m = 50.0;      // asked; raised to what the aircraft holds in the wind
  double wind_speed_mps = 6.0;      // 30 % of 20 m/s, from a random direction per city
  std::string gusts = "light";
  double altitude_m = 50.0;
  double clearance_m = 5.0;         // asked; raised to what the tracking trial needs
  std::size_t max_iterations = 20000;
  double triangle_length_m = 120.0;  // the default job's (paper-city-popups.yaml)
  double triangle_width_m = 35.0;
  // How far beyond the city's bounds the aircraft's replans, the oracle's plan and the judge
  // may go (flight::ReplanParams::bounds_margin_m): the same for all three, or the oracle
  // would count ways round that the aircraft may not take. The generated city's bounds run
  // along the middle of its outer street, not along a fence: the campaign's cities stand on
  // open ground, two of the Aerosonde's turn radii of it taken as free (0: fenced at the
  // bounds; four 40-city campaigns: 245 collisions fenced, 126 with 150 m, docs/reactive.md).
  double replan_bounds_margin_m = 150.0;
  // Judge each collision by way_round_from_sight (it replans with a large budget, four times:
  // off where only the flights are timed).
  bool judge_collisions = true;
  world::CityParams city;
  std::uint64_t seed = 1;
};
std::string validate(const PopupCampaignParams& p);

enum class PopupCondition { kPaper, kScan, kReplan, kOracle };
const char* to_string(PopupCondition c);  // "paper", "scan", "replan", "oracle"

struct PopupCity {
  std::size_t index = 0;
  std::uint64_t city_seed = 0;
  double street_width_m = 30.0;
  Vec3 wind_ned_mps{Vec3::Zero()};
  std::uint64_t planner_seed = 0, flight_seed = 0;
};
// The city of this index: drawn from the campaign seed and the index alone.
PopupCity popup_city(const PopupCampaignParams& p, std::size_t index);

// One city made ready: its map, the mission planned through it for the aircraft, and the
// simulation setup its flights share.
struct PopupCityPlan {
  PopupCity city;
  world::World map;
  bool planned = false;
  std::string message;
  Mission mission;
  SimParams sim;
  planning::PlannerParams planner;
};
PopupCityPlan plan_popup_city(const PopupCampaignParams& p, std::size_t index);

struct PopupOutcome {
  std::size_t city = 0;
  double street_width_m = 0.0;
  double fraction = 0.0, width_m = 0.0;
  Vec2 tower_ne_m{Vec2::Zero()};
  PopupCondition condition = PopupCondition::kReplan;
  bool flown = false;               // false: no mission (the city's or, for the oracle, round the tower)
  std::string message;
  bool collided = false;
  bool hit_tower = false;           // the collision was with the pop-up
  std::string obstacle;
  bool completed = false;
  double first_detection_m = -1.0;  // range of the first return taken for a new obstacle (-1: none)
  // The first laser return from the tower itself: its time and range (-1: never seen).
  double first_sight_t_s = -1.0, first_sight_m = -1.0;
  // For a collision: whether a way round the tower existed from where the aircraft first saw
  // it (way_round_from_sight()); kNotJudged for flights that did not collide (and where the
  // flight's record does not allow it).
  enum class SightWay { kNotJudged, kNeverSeen, kExists, kNone } way_from_sight = SightWay::kNotJudged;
  double min_clearance_m = 0.0;
  std::size_t avoidances = 0, replans = 0, replans_failed = 0, escapes = 0;
  std::size_t climbs_over = 0;  // of the last resorts, climbs over the tower (its top probed within reach)
  double flight_time_s = 0.0;
};

const char* to_string(PopupOutcome::SightWay w);  // "", "never-seen", "exists", "none"

// Whether a way round the tower existed from the aircraft's state when its laser first hit
// the tower (the flight's record): the mission left from there (as replanned by then) planned
// to again by the aircraft's Replanner with the tower on the map and a budget far beyond the
// one in flight, from straight ahead and from along the path followed, with two seeds. A
// collision where none exists was decided by when the tower could be seen (a tower just past
// a corner onto a street, at a turn radius no cross street can take), not by what the aircraft
// did after; one where a way exists is the avoidance's to answer for.
PopupOutcome::SightWay way_round_from_sight(const PopupCityPlan& plan, const world::World& truth, const PopupBox& tower,
                                            const FlightResult& flight, double* sight_t_s, double* sight_m);

// The tower of this fraction and width on the city's mission, as a pop-up.
PopupBox popup_tower(const PopupCityPlan& plan, double fraction, double width_m, double height_m);
// Flies one tower under one condition. result: when given, the whole flight (for pictures).
PopupOutcome run_popup_case(const PopupCampaignParams& p, const PopupCityPlan& plan, double fraction, double width_m,
                            PopupCondition condition, FlightResult* result = nullptr);

// Per condition, over the towers flown. A tower "has a way round" when the oracle, knowing
// it, found a path (the target set; every tower when no oracle was flown).
// outcomes: one per tower and condition, the conditions in the order given within each tower.
struct PopupConditionSummary {
  PopupCondition condition = PopupCondition::kPaper;
  std::size_t flown = 0;
  std::size_t collisions = 0;
  std::size_t collisions_with_tower = 0;
  RateCount where_a_way_round_exists;            // towers with a way round, and collisions there
  std::size_t collisions_with_a_way_from_first_sight = 0;  // of those, a way round from where it was first seen
  std::vector<double> first_detection_m;         // of the flights that detected the tower
  std::size_t replans = 0, replans_failed = 0, escapes = 0, climbs_over = 0;
  std::vector<std::size_t> collided_with_a_way_round;  // indices into outcomes, in order
};
std::vector<PopupConditionSummary> summarize_popup_conditions(const std::vector<PopupOutcome>& outcomes,
                                                              const std::vector<PopupCondition>& conditions);

}  // namespace mavoid::sim
