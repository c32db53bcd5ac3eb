#pragma once
// The campaigns' records as files: the Theorem V.1 campaign's flights (runs.csv) and collision
// rates per condition and ratio (rates.csv, the "rates" of rates.json); the city and pop-up
// campaigns' flights (runs.csv).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mavoid/sim/city_campaign.hpp"
#include "mavoid/sim/popup_campaign.hpp"
#include "mavoid/sim/theorem_campaign.hpp"

namespace mavoid::io {

// Header
//   condition,ratio,placement,leg_heading_deg,approach_deg,distance_m,lateral_m,width_m,
//   wind_n_mps,wind_e_mps,collided,completed,avoidances,untrackable_avoidances,
//   first_decision_distance_m,avoidance_began_beyond_length,min_clearance_m,flight_time_s,
//   flight_seed,planned,replans
// then a row per flight; avoidance_began_beyond_length is 1 when the first side was flown at
// least ratio x turn_radius_m from the tower.
std::string theorem_runs_csv(const std::vector<sim::TheoremOutcome>& outcomes, double turn_radius_m);

// Header
//   condition,ratio,flights,collisions,rate,ci_low,ci_high,flights_beyond_length,
//   collisions_beyond_length,rate_beyond_length,ci_low_beyond_length,ci_high_beyond_length
// then a row per condition and ratio; ci: the 95 % Wilson interval.
std::string theorem_rates_csv(const std::vector<sim::TheoremRate>& rates);

// [{"condition", "ratio", "flights", "collisions", "rate", "ci95": [low, high],
//   "flights_beyond_length", "collisions_beyond_length", "rate_beyond_length",
//   "ci95_beyond_length": [low, high]}, ...]
nlohmann::ordered_json theorem_rates_json(const std::vector<sim::TheoremRate>& rates);

// The city campaign's runs.csv: a row per aircraft, autopilot and city, with the header
//   airframe,airspeed_mps,autopilot,city,city_seed,wind_n_mps,wind_e_mps,planned,turn_radius_m,
//   clearance_m,trial_max_cross_track_m,trial_max_altitude_error_m,collided,obstacle,completed,
//   tracking_held,max_altitude_error_m,max_cross_track_m,max_navigation_error_m,
//   min_clearance_m,flight_time_s
std::string city_runs_csv(const std::vector<sim::CityOutcome>& outcomes);

// The pop-up campaign's runs.csv: a row per tower and condition, with the header
//   city,street_width_m,fraction,width_m,tower_n_m,tower_e_m,condition,flown,collided,hit_tower,
//   obstacle,completed,first_detection_m,first_sight_m,way_round_from_sight,min_clearance_m,
//   avoidances,replans,replans_failed,escapes,climbs_over,flight_time_s
std::string popup_runs_csv(const std::vector<sim::PopupOutcome>& outcomes);

}  // namespace mavoid::io
