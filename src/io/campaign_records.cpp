#include "mavoid/io/campaign_records.hpp"

#include <fmt/format.h>

#include "mavoid/geometry/vec.hpp"

namespace mavoid::io {

namespace {
// A CSV field in quotes, its quotes doubled (RFC 4180): building names come from users' files.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}
}  // namespace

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

std::string city_runs_csv(const std::vector<sim::CityOutcome>& outcomes) {
  std::string runs =
      "airframe,airspeed_mps,autopilot,city,city_seed,wind_n_mps,wind_e_mps,planned,turn_radius_m,clearance_m,"
      "trial_max_cross_track_m,trial_max_altitude_error_m,collided,obstacle,"
      "completed,tracking_held,max_altitude_error_m,max_cross_track_m,max_navigation_error_m,min_clearance_m,flight_time_s\n";
  for (const sim::CityOutcome& f : outcomes)
    runs += fmt::format("{},{:.1f},{},{},{},{:.3f},{:.3f},{},{:.1f},{:.1f},{:.3f},{:.3f},{},{},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.2f}\n",
                        f.airframe, f.airspeed_mps, sim::to_string(f.autopilot), f.c.index, f.c.city_seed, f.c.wind_ned_mps.x(),
                        f.c.wind_ned_mps.y(), f.planned ? 1 : 0, f.turn_radius_m, f.clearance_m, f.trial_max_cross_track_m,
                        f.trial_max_altitude_error_m, f.collided ? 1 : 0, quoted(f.obstacle),
                        f.completed ? 1 : 0, f.tracking_held ? 1 : 0, f.max_altitude_error_m, f.max_cross_track_m,
                        f.max_navigation_error_m, f.min_clearance_m, f.flight_time_s);
  return runs;
}

std::string popup_runs_csv(const std::vector<sim::PopupOutcome>& outcomes) {
  std::string runs =
      "city,street_width_m,fraction,width_m,tower_n_m,tower_e_m,condition,flown,collided,hit_tower,obstacle,completed,"
      "first_detection_m,first_sight_m,way_round_from_sight,min_clearance_m,avoidances,replans,replans_failed,escapes,climbs_over,flight_time_s\n";
  for (const sim::PopupOutcome& f : outcomes)
    runs += fmt::format("{},{:.1f},{:g},{:g},{:.1f},{:.1f},{},{},{},{},{},{},{:.1f},{:.1f},{},{:.2f},{},{},{},{},{},{:.1f}\n", f.city,
                        f.street_width_m, f.fraction, f.width_m, f.tower_ne_m.x(), f.tower_ne_m.y(), sim::to_string(f.condition),
                        f.flown ? 1 : 0, f.collided ? 1 : 0, f.hit_tower ? 1 : 0, quoted(f.obstacle), f.completed ? 1 : 0,
                        f.first_detection_m, f.first_sight_m, sim::to_string(f.way_from_sight), f.min_clearance_m, f.avoidances, f.replans, f.replans_failed, f.escapes, f.climbs_over, f.flight_time_s);
  return runs;
}

}  // namespace mavoid::io
