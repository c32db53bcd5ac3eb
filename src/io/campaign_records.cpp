#include "mavoid/io/campaign_records.hpp"

#include <fmt/format.h>

#include "mavoid/geometry/vec.hpp"

namespace mavoid::io {

std::string theorem_runs_csv(const std::vector<sim::TheoremOutcome>& outcomes, double turn_radius_m) {
  std::string out =
      "condition,ratio,placement,leg_heading_deg,approach_deg,distance_m,lateral_m,width_m,wind_n_mps,wind_e_mps,"
      "collided,completed,avoidances,untrackable_avoidances,first_decision_distance_m,avoidance_began_beyond_length,"
      "min_clearance_m,flight_time_s,flight_seed,planned,replans\n";
  for (const sim::TheoremOutcome& o : outcomes) {
    const sim::TheoremCase& c = o.c;
    const bool beyond = o.first_decision_distance_m >= c.ratio * turn_radius_m;
    out += fmt::format("{},{:.3f},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{},{},{},{},{:.3f},{},{:.3f},{:.3f},{},{},{}\n",
                       sim::to_string(c.condition), c.ratio, c.index, geometry::rad_to_deg(c.leg_heading_rad),
                       geometry::rad_to_deg(c.approach_rad), c.distance_m, c.lateral_m, c.width_m, c.wind_ned_mps.x(),
                       c.wind_ned_mps.y(), o.collided ? 1 : 0, o.completed ? 1 : 0, o.avoidances, o.untrackable,
                       o.first_decision_distance_m, beyond ? 1 : 0, o.min_clearance_m, o.flight_time_s, c.flight_seed,
                       o.planned ? 1 : 0, o.replans);
  }
  return out;
}

std::string theorem_rates_csv(const std::vector<sim::TheoremRate>& rates) {
  std::string out =
      "condition,ratio,flights,collisions,rate,ci_low,ci_high,flights_beyond_length,collisions_beyond_length,"
      "rate_beyond_length,ci_low_beyond_length,ci_high_beyond_length\n";
  for (const sim::TheoremRate& r : rates) {
    const sim::RateInterval a = r.all.interval(), h = r.beyond_length.interval();
    out += fmt::format("{},{:.3f},{},{},{:.5f},{:.5f},{:.5f},{},{},{:.5f},{:.5f},{:.5f}\n", sim::to_string(r.condition), r.ratio,
                       r.all.runs, r.all.events, r.all.rate(), a.low, a.high, r.beyond_length.runs, r.beyond_length.events,
                       r.beyond_length.rate(), h.low, h.high);
  }
  return out;
}

nlohmann::ordered_json theorem_rates_json(const std::vector<sim::TheoremRate>& rates) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const sim::TheoremRate& r : rates) {
    const sim::RateInterval a = r.all.interval(), h = r.beyond_length.interval();
    out.push_back({{"condition", sim::to_string(r.condition)},
                   {"ratio", r.ratio},
                   {"flights", r.all.runs},
                   {"collisions", r.all.events},
                   {"rate", r.all.rate()},
                   {"ci95", {a.low, a.high}},
                   {"flights_beyond_length", r.beyond_length.runs},
                   {"collisions_beyond_length", r.beyond_length.events},
                   {"rate_beyond_length", r.beyond_length.rate()},
                   {"ci95_beyond_length", {h.low, h.high}}});
  }
  return out;
}

}  // namespace mavoid::io
