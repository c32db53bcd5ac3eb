#pragma once
// Theorem V.1 tested by experiment (paper §V): "Given a MAV with turning radius r_t,
// triangle_length >= 3 r_t, and assuming (1) no wind, (2) sufficient points have been detected
// on a given obstacle, and (3) that the MAV is triangle_length distance away from the obstacle,
// the MAV can successfully track the waypoint path generated around that obstacle."
// A campaign sweeps triangle_length / r_t over many random pop-up placements and approach
// angles and counts collisions: once as the theorem assumes (no wind, exact laser and sensors),
// once with wind, gusts, laser noise and dropouts and sensor noise. Each case is one flight:
//  - a straight mission leg on a random heading from the start, flat open ground, no map;
//  - one square pop-up tower (random width, 100 m tall against a 50 m flight) whose near face
//    is triangle_length plus a random extra distance from the start, centred on the leg up to
//    half its width off it (the leg always meets it);
//  - the aircraft starts at the leg's start on a heading up to max_approach off the leg's (the
//    approach angle: Fig. 8's worst case is a turn of about 90 deg toward the path), and flies
//    the corner onto the leg.
// Placements are drawn from the campaign seed and the case's index alone, so every ratio and
// both conditions fly the same placements (a paired design); the flights' noise has its own seed.
// Pure: no threads, clocks or files (the campaign command runs the cases on every core).
#include <cstdint>
#include <string>
#include <vector>

#include "mavoid/sim/simulation.hpp"
#include "mavoid/sim/statistics.hpp"
#include "mavoid/geometry/vec.hpp"

namespace mavoid::sim {

struct TheoremCampaignParams {
  std::vector<double> ratios{1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0};  // triangle_length / r_t
  std::size_t placements = 200;        // cases per ratio and condition
  double turn_radius_m = 30.0;         // r_t (Fig. 10)
  double triangle_width_m = 35.0;      // Fig. 10
  double airspeed_mps = 20.0;
  double altitude_m = 50.0;
  aircraft::ModelKind model = aircraft::ModelKind::kGuidance;
  aircraft::Airframe airframe = aircraft::aerosonde_airframe();  // flown when model is 6-DOF
  double min_width_m = 10.0, max_width_m = 25.0;  // the tower's side
  double max_extra_distance_m = 100.0;  // the near face: triangle_length + U(0, this) from the start
  double max_approach_rad = geometry::deg_to_rad(90.0);
  double wind_fraction = 0.3;           // windy condition: steady wind this fraction of the airspeed (§VII.A)
  std::uint64_t seed = 1;
};

std::string validate(const TheoremCampaignParams& p);

// kExact and kWindAndNoise fly mavoid's aircraft (the path scan and the replan in flight beside
// the triangles); kExactPaper the paper's reactive planner alone (eq. 7's scan, no replan);
// kExactOracle an aircraft that knew the tower: the mission planned round it a priori.
enum class TheoremCondition { kExact, kWindAndNoise, kExactPaper, kExactOracle };
const char* to_string(TheoremCondition c);  // "exact", "wind-noise", "exact-paper", "exact-oracle"

struct TheoremCase {
  std::size_t index = 0;          // the placement
  double ratio = 0.0;
  TheoremCondition condition = TheoremCondition::kExact;
  double leg_heading_rad = 0.0;
  double approach_rad = 0.0;      // start heading minus the leg's
  double distance_m = 0.0;        // start to the tower's near face, along the leg
  double lateral_m = 0.0;         // the tower's centre off the leg (right positive)
  double width_m = 0.0;
  Vec3 wind_ned_mps{Vec3::Zero()};
  std::uint64_t flight_seed = 0;
};

// The case of this placement index, ratio and condition.
TheoremCase theorem_case(const TheoremCampaignParams& p, std::size_t index, double ratio, TheoremCondition condition);

struct TheoremOutcome {
  TheoremCase c;
  bool planned = true;                  // false: the oracle found no path round the tower (not flown)
  SimStatus status = SimStatus::kOk;
  std::string message;
  bool collided = false;
  bool completed = false;
  std::size_t avoidances = 0;
  std::size_t untrackable = 0;          // decisions that found no side trackable in time
  std::size_t replans = 0;              // missions replanned in flight
  double min_clearance_m = 0.0;
  // Along the leg, from the aircraft to the tower's near face when the first side was flown (-1: none).
  double first_decision_distance_m = -1.0;
  double flight_time_s = 0.0;
};

// What one case's flight drew on, for its pictures (`mavoid campaign --case`).
struct TheoremFlight {
  FlightResult result;
  // What the aircraft carried (open ground, or the tower too for the oracle), cut down to the
  // start, the tower and the goal with 4 r_t round them: the campaign's map is far wider.
  world::World view;
  PopupBox tower;
  Mission mission;      // as flown from the start (the oracle's is planned round the tower)
};

// Flies one case. flight: when given, the whole flight and what it flew on.
TheoremOutcome run_theorem_case(const TheoremCampaignParams& p, const TheoremCase& c, TheoremFlight* flight = nullptr);

// The collisions of one condition at one ratio, over the flights planned: all of them, and
// those whose avoidance began at least triangle_length (ratio x turn_radius_m) from the tower,
// the theorem's assumption 3.
struct TheoremRate {
  TheoremCondition condition = TheoremCondition::kExact;
  double ratio = 0.0;
  RateCount all;
  RateCount beyond_length;
};
// One per condition and ratio, conditions outer, in the order given.
std::vector<TheoremRate> theorem_rates(const std::vector<TheoremOutcome>& outcomes, const std::vector<TheoremCondition>& conditions,
                                       const std::vector<double>& ratios, double turn_radius_m);

}  // namespace mavoid::sim
