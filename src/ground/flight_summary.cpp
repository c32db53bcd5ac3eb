#include "mavoid/ground/flight_summary.hpp"

#include <fmt/format.h>

namespace mavoid::ground {

nlohmann::json flight_summary_json(const sim::FlightResult& result, const io::FlightInfo& info, const sim::SimParams& sc,
                                   const FlightSetup& setup) {
  using nlohmann::json;
  json summary = io::summary_json(result, info);
  summary["wall_time_s"] = setup.wall_time_s;
  summary["plan_beyond_aircraft"] = setup.plan_beyond_aircraft;
  summary["turn_radius_m"] = setup.flight.turn_radius_m;
  summary["turn_radius_asked_m"] = setup.turn_radius_asked_m ? json(*setup.turn_radius_asked_m) : json(nullptr);
  summary["clearance_m"] = setup.flight.clearance_m;
  summary["clearance_asked_m"] = setup.clearance_asked_m ? json(*setup.clearance_asked_m) : json(nullptr);
  const sim::TrackingTrial& trial = setup.trial;
  summary["tracking_trial"] = {{"flights", trial.flights},
                               {"max_cross_track_m", trial.max_cross_track_m},
                               {"max_altitude_error_m", trial.max_altitude_error_m},
                               {"needed_clearance_m", trial.needed_clearance_m}};
  summary["max_navigation_error_m"] = result.summary.max_navigation_error_m;
  summary["airframe"] = sc.model == aircraft::ModelKind::kSixDof ? sc.airframe.name : "none (guidance model)";
  json popups = json::array();
  for (std::size_t i = 0; i < setup.popups.size(); ++i) {
    const sim::PopupBox& b = setup.popups[i];
    popups.push_back({{"id", b.id.empty() ? fmt::format("popup {}", i + 1) : b.id},
                      {"center_ne_m", {b.center_ne_m.x(), b.center_ne_m.y()}},
                      {"size_m", {b.width_n_m, b.width_e_m}},
                      {"height_m", b.height_m}});
  }
  summary["popups"] = popups;
  const aircraft::LaserParams& l = sc.laser;
  summary["laser"] = sc.laser_enabled ? json{{"rate_hz", l.rate_hz},
                                             {"range_m", l.reach.range_m},
                                             {"fixed_forward", l.fixed_forward},
                                             {"range_sigma_m", l.range_sigma_m},
                                             {"dropout_probability", l.dropout_probability}}
                                      : json(nullptr);
  const flight::ReactiveParams& r = sc.reactive;
  summary["reactive"] = sc.laser_enabled ? json{{"enabled", r.avoid},
                                                {"triangle_length_m", r.avoidance.triangle_length_m},
                                                {"triangle_width_m", r.avoidance.triangle_width_m},
                                                {"turn_radius_m", r.avoidance.turn_radius_m > 0.0 ? r.avoidance.turn_radius_m
                                                                                                  : setup.flight.turn_radius_m}}
                                         : json(nullptr);
  return summary;
}

}  // namespace mavoid::ground
