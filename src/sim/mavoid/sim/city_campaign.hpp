#pragma once
// Flights through random paper cities (§VI.B, §VII.A): does a found plan, flown in wind and
// gusts by the aircraft it was planned for, stay clear of the roofs and walls, and how far does
// the aircraft stray from it? Each case is one city with a wind from a random direction; each
// is flown by every aircraft and autopilot asked for, so the comparison is paired:
//  - kHolding: today's autopilot (climb-rate feedback in the altitude loop), planned with at
//    least the turn radius the aircraft holds downwind in that wind (holdable_turn_radius_m)
//    and a clearance that covers the errors its tracking trial measured (fly_tracking_trial);
//  - kBook: the book's PI altitude loop (climb_rate_feedback 0, e_theta^max 10 deg), planned
//    with the radius asked, as mavoid flew before it planned for the aircraft.
// Pure: no threads, clocks or files (the city-campaign command runs the cases on every core).
#include <cstdint>
#include <string>
#include <vector>

#include "mavoid/sim/simulation.hpp"
#include "mavoid/world/city.hpp"

namespace mavoid::sim {

struct CityCampaignParams {
  std::size_t cities = 200;
  double turn_radius_m = 50.0;      // asked (§VII.A)
  double wind_speed_mps = 6.0;      // steady, from a random direction per city (30 % of 20 m/s)
  std::string gusts = "light";      // Dryden preset (aircraft::dryden_preset): light, moderate or off
  double altitude_m = 50.0;         // constant-altitude flight, start and goal at opposite corners
  double clearance_m = 5.0;
  std::size_t max_iterations = 20000;  // the planner's budget (an iteration count: no clock)
  world::CityParams city;           // the paper's city; its seed is each case's
  std::uint64_t seed = 1;
};

std::string validate(const CityCampaignParams& p);
// The ranges both city campaigns hold their flight setup to (turn radius asked, wind, gusts
// preset, altitude, clearance asked, the planner's iterations): the field named, or empty.
std::string validate_city_flight(double turn_radius_m, double wind_speed_mps, const std::string& gusts, double altitude_m,
                                 double clearance_m, std::size_t max_iterations);

enum class CityAutopilot { kHolding, kBook };
const char* to_string(CityAutopilot a);  // "holding", "book"

struct CityAircraft {
  aircraft::Airframe airframe;
  double airspeed_mps = 20.0;
};

struct CityCase {
  std::size_t index = 0;
  std::uint64_t city_seed = 0;
  Vec3 wind_ned_mps{Vec3::Zero()};
  std::uint64_t planner_seed = 0, flight_seed = 0;
};

// The case of this index: drawn from the campaign seed and the index alone.
CityCase city_case(const CityCampaignParams& p, std::size_t index);

struct CityOutcome {
  CityCase c;
  std::string airframe;
  double airspeed_mps = 0.0;
  CityAutopilot autopilot = CityAutopilot::kHolding;
  bool planned = false;               // false: the planner found no path (no flight)
  double turn_radius_m = 0.0;         // planned with
  double clearance_m = 0.0;           // planned with
  double trial_max_cross_track_m = 0.0, trial_max_altitude_error_m = 0.0;  // holding: its tracking trial's
  SimStatus status = SimStatus::kOk;
  std::string message;
  bool collided = false;
  std::string obstacle;
  bool completed = false;
  bool tracking_held = false;
  double max_altitude_error_m = 0.0;
  double max_cross_track_m = 0.0;     // outside avoidances (none here): FlightSummary::max_cross_track_tracking_m
  double max_navigation_error_m = 0.0;
  double min_clearance_m = 0.0;
  double flight_time_s = 0.0;
};

// Plans the case's city for this aircraft and autopilot, and flies it (6-DOF).
CityOutcome run_city_case(const CityCampaignParams& p, const CityCase& c, const CityAircraft& aircraft,
                          CityAutopilot autopilot);

// One aircraft and autopilot's flights, each flight by its largest error: counts, and the
// planned-with and error values of the flights planned, sorted (for nearest-rank quantiles).
struct CityFlightsSummary {
  std::size_t flights = 0;        // planned and flown
  std::size_t unplanned = 0;      // no path found: not flown
  std::size_t collisions = 0;
  std::size_t tracking_held = 0;
  std::vector<double> turn_radius_m, clearance_m, max_altitude_error_m, max_cross_track_m;
};
CityFlightsSummary summarize_city_flights(const std::vector<const CityOutcome*>& flights);

}  // namespace mavoid::sim
