#pragma once
// The Theorem V.1 campaign's records as files: one row per flight (runs.csv) and its collision
// rates per condition and ratio (rates.csv, and the "rates" array of rates.json).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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

}  // namespace mavoid::io
