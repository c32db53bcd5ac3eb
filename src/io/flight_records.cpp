#include "mavoid/io/flight_records.hpp"

#include <cmath>
#include <string_view>

#include <fmt/format.h>

#include "mavoid/planning/rrt.hpp"

namespace mavoid::io {

namespace {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;
using geometry::rad_to_deg;
using geometry::Vec2;

ojson number(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }

ojson point(double t_s, const Vec3& ned) {
  ojson o;
  o["t_s"] = number(t_s);
  o["north_m"] = number(ned.x());
  o["east_m"] = number(ned.y());
  o["alt_m"] = number(-ned.z());
  return o;
}

// Fixed decimals; a non-finite value is an empty cell, and "-0.000" is written "0.000".
void cell(std::string& out, double v, int decimals) {
  if (!std::isfinite(v)) return;
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  out += s;
}

std::string dump(const ojson& j) { return j.dump(-1, ' ', false, ojson::error_handler_t::replace); }

}  // namespace

// The simulator's own names, so that the files and its messages agree.
FlightInfo flight_info(const Scenario& s, const std::vector<Vec3>& waypoints) {
  FlightInfo i;
  i.scenario = s.name;
  i.model = aircraft::to_string(s.sim.model);
  i.seed = s.seed;
  i.airspeed_mps = s.sim.autopilot.airspeed_mps;
  i.wind_steady_ned_mps = s.sim.wind.steady_ned_mps;
  i.gusts = s.sim.wind.gusts.enabled;
  i.gusts_preset = s.gusts;
  i.dt_s = s.sim.dt_s;
  i.planned_path_length_m = waypoints.size() > 1 ? planning::path_length_m(waypoints) : 0.0;
  i.waypoint_count = waypoints.size();
  return i;
}

std::string telemetry_csv(const sim::FlightResult& r) {
  std::string out =
      "t_s,north_m,east_m,alt_m,airspeed_mps,groundspeed_mps,course_deg,heading_deg,roll_deg,pitch_deg,climb_rate_mps,"
      "throttle,cross_track_m,altitude_cmd_m,active_waypoint,path_kind,clearance_m,terrain_m,wind_n_mps,wind_e_mps,"
      "wind_d_mps,avoiding,alpha_deg,sideslip_deg,elevator_deg,aileron_deg,rudder_deg\n";
  out.reserve(out.size() + r.telemetry.size() * 180);
  for (const sim::TelemetrySample& s : r.telemetry) {
    const double values[] = {s.t_s, s.position_ned_m.x(), s.position_ned_m.y(), -s.position_ned_m.z(), s.airspeed_mps,
                             s.groundspeed_mps, rad_to_deg(s.course_rad), rad_to_deg(s.heading_rad), rad_to_deg(s.roll_rad),
                             rad_to_deg(s.pitch_rad), s.climb_rate_mps, s.throttle, s.cross_track_m, s.altitude_cmd_m};
    const int decimals[] = {3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 4, 3, 3};
    for (std::size_t k = 0; k < std::size(values); ++k) {
      cell(out, values[k], decimals[k]);
      out += ',';
    }
    out += fmt::format("{},{},", s.active_waypoint, flight::to_string(s.path_kind));
    cell(out, s.clearance_m, 3);
    out += ',';
    cell(out, s.terrain_height_m, 3);
    for (int k = 0; k < 3; ++k) {
      out += ',';
      cell(out, s.wind_ned_mps[k], 3);
    }
    out += s.avoiding ? ",1" : ",0";
    for (const double angle_rad : {s.alpha_rad, s.beta_rad, s.elevator_rad, s.aileron_rad, s.rudder_rad}) {
      out += ',';
      cell(out, rad_to_deg(angle_rad), 2);
    }
    out += '\n';
  }
  return out;
}

namespace {

ojson ne(const Vec2& v) { return ojson::array({number(v.x()), number(v.y())}); }
ojson ned_alt(const Vec3& v) { return ojson::array({number(v.x()), number(v.y()), number(-v.z())}); }

// The structured part of a laser or avoidance event: enough to redraw why the aircraft turned.
void add_record(ojson& o, const sim::Event& e, const sim::FlightResult& r) {
  if (e.record == sim::kNoRecord) return;
  if (e.kind == sim::EventKind::kLaserShot && e.record < r.laser.size()) {
    const sim::LaserRecord& l = r.laser[e.record];
    o["origin_nea_m"] = ned_alt(l.origin_ned_m);
    o["end_nea_m"] = ned_alt(l.end_ned_m);
    o["hit"] = l.hit;
    o["dropout"] = l.dropout;
    o["scan"] = l.probe ? "probe" : (l.dimension_scan ? "dimension" : "trajectory");
    o["seen_as"] = to_string(l.seen_as);
  } else if (e.kind == sim::EventKind::kAvoidance && e.record < r.decisions.size()) {
    const sim::DecisionRecord& d = r.decisions[e.record];
    o["decision"] = to_string(d.decision.kind);
    o["course_deg"] = number(rad_to_deg(d.decision.course_rad));
    o["psi_d_deg"] = number(rad_to_deg(d.decision.psi_d_rad));
    o["points_considered"] = d.decision.points_considered;
    ojson points = ojson::array();
    for (const Vec2& p : d.points) points.push_back(ne(p));
    o["points_ne_m"] = std::move(points);
    ojson sides = ojson::array();
    for (const reactive::AvoidanceSide& s : d.sides) {
      ojson side;
      side["point"] = s.point;
      side["side"] = s.side < 0 ? "left" : "right";
      side["apex_ne_m"] = ne(s.apex);
      side["end_ne_m"] = ne(s.end);
      side["crossed"] = s.crossed;
      side["trackable"] = s.trackable;
      if (!s.crossed) {
        side["track_point_ne_m"] = ne(s.track_point);
        side["cost_m"] = number(s.cost_m);
        side["case"] = s.case_one ? 1 : 2;
      }
      sides.push_back(std::move(side));
    }
    o["sides"] = std::move(sides);
    if (d.decision.has_side) {
      ojson chosen;
      chosen["side"] = d.decision.side.side < 0 ? "left" : "right";
      chosen["apex_ne_m"] = ne(d.decision.side.apex);
      chosen["end_ne_m"] = ne(d.decision.side.end);
      chosen["track_point_ne_m"] = ne(d.decision.side.track_point);
      chosen["cost_m"] = number(d.decision.side.cost_m);
      chosen["trackable"] = d.decision.side.trackable;
      chosen["map_clear"] = d.decision.side_map_clear;
      o["chosen"] = std::move(chosen);
    } else {
      o["chosen"] = nullptr;
    }
    if (d.decision.kind == flight::ReactiveDecision::Kind::kEscape) {
      ojson way;
      way["turn_deg"] = number(geometry::rad_to_deg(d.decision.escape_turn_rad));
      way["free_m"] = d.decision.escape_orbit ? ojson(nullptr) : number(d.decision.escape_free_m);
      way["orbit"] = d.decision.escape_orbit;
      o["escape"] = std::move(way);
    }
    if (d.decision.kind == flight::ReactiveDecision::Kind::kClimb) {
      o["climb_altitude_m"] = number(d.decision.climb_altitude_m);
      o["climb_over"] = d.decision.climb_over;
      o["probed_top_m"] = d.decision.climb_over ? number(d.decision.probed_top_m) : ojson(nullptr);
    }
    if (d.decision.replan_tried) {
      // The replan in flight: the prisms round the laser points, the mission before and the
      // one found (null when none was).
      ojson replan;
      replan["cause"] = to_string(d.decision.replan_cause);
      replan["status"] = to_string(d.decision.replan_status);
      replan["iterations"] = d.decision.replan_iterations;
      replan["deep"] = d.decision.replan_deep;  // the deeper second pass ran (ReplanParams)
      auto path = [](const std::vector<Vec3>& w) {
        ojson a = ojson::array();
        for (const Vec3& p : w) a.push_back(ned_alt(p));
        return a;
      };
      replan["mission_before_nea_m"] = path(d.mission_before);
      replan["mission_after_nea_m"] = d.mission_after.empty() ? ojson(nullptr) : path(d.mission_after);
      ojson prisms = ojson::array();
      for (const world::Building& b : d.replan_obstacles) {
        ojson footprint = ojson::array();
        for (const Vec2& v : b.footprint.vertices) footprint.push_back(ne(v));
        prisms.push_back(std::move(footprint));
      }
      replan["obstacle_footprints_ne_m"] = std::move(prisms);
      o["replan"] = std::move(replan);
    }
  }
}

}  // namespace

std::string events_jsonl(const sim::FlightResult& r) {
  std::string out;
  for (const sim::Event& e : r.events) {
    ojson o;
    o["t_s"] = number(e.t_s);
    o["event"] = sim::to_string(e.kind);
    o["north_m"] = number(e.position_ned_m.x());
    o["east_m"] = number(e.position_ned_m.y());
    o["alt_m"] = number(-e.position_ned_m.z());
    o["waypoint"] = e.waypoint;
    o["detail"] = e.detail;
    add_record(o, e, r);
    out += dump(o);
    out += '\n';
  }
  return out;
}

nlohmann::json summary_json(const sim::FlightResult& r, const FlightInfo& info) {
  const sim::FlightSummary& s = r.summary;
  ojson o;
  o["scenario"] = info.scenario;
  o["model"] = info.model;
  o["seed"] = info.seed;
  o["airspeed_mps"] = number(info.airspeed_mps);
  o["wind_steady_ned_mps"] = ojson::array({number(info.wind_steady_ned_mps.x()), number(info.wind_steady_ned_mps.y()),
                                           number(info.wind_steady_ned_mps.z())});
  o["gusts"] = info.gusts;
  o["gusts_preset"] = info.gusts_preset.empty() ? (info.gusts ? "on" : "off") : info.gusts_preset;
  o["dt_s"] = number(info.dt_s);
  o["planned_path_length_m"] = number(info.planned_path_length_m);
  o["waypoint_count"] = info.waypoint_count;
  o["status"] = sim::to_string(r.status);
  o["message"] = r.message;
  o["completed"] = s.completed;
  o["end_reason"] = s.end_reason;
  o["collided"] = s.collided;
  if (s.collision) {
    ojson c = point(s.collision->t_s, s.collision->position_ned_m);
    c["obstacle"] = s.collision->obstacle;
    o["collision"] = c;
  } else {
    o["collision"] = nullptr;
  }
  o["min_clearance_m"] = number(s.min_clearance_m);
  o["min_clearance_at"] = point(s.min_clearance_t_s, s.min_clearance_position_ned_m);
  o["max_cross_track_m"] = number(s.max_cross_track_m);
  o["rms_cross_track_m"] = number(s.rms_cross_track_m);
  o["max_altitude_error_m"] = number(s.max_altitude_error_m);
  o["max_airspeed_error_mps"] = number(s.max_airspeed_error_mps);
  o["min_airspeed_mps"] = number(s.min_airspeed_mps);
  // Beside "collided": whether the aircraft flew the plan at all (a flight blown 1 900 m up by
  // an updraft did not collide, and did not fly the plan either).
  ojson tracking;
  tracking["held"] = s.tracking_held;
  tracking["max_cross_track_m"] = number(s.max_cross_track_tracking_m);  // without rejoins after avoidances
  tracking["exceeded"] = s.tracking_exceeded;
  tracking["bounds"] = {{"cross_track_m", number(s.cross_track_bound_m)},
                        {"altitude_m", number(s.altitude_bound_m)},
                        {"airspeed_mps", number(s.airspeed_bound_mps)}};
  o["tracking"] = tracking;
  // Where the flight left what was planned, episode by episode (the events hold each one).
  ojson envelope;
  envelope["stalls"] = s.stalls;
  envelope["stall_time_s"] = number(s.stall_time_s);
  envelope["max_alpha_deg"] = number(geometry::rad_to_deg(s.max_alpha_rad));
  envelope["saturations"] = s.saturations;
  envelope["saturation_time_s"] = number(s.saturation_time_s);
  envelope["altitude_excursions"] = s.altitude_excursions;
  envelope["altitude_excursion_time_s"] = number(s.altitude_excursion_time_s);
  o["envelope"] = envelope;
  o["flight_time_s"] = number(s.flight_time_s);
  o["distance_flown_m"] = number(s.distance_flown_m);
  o["waypoints_reached"] = s.waypoints_reached;
  o["laser_shots"] = s.laser_shots;
  o["obstacle_returns"] = s.obstacle_returns;
  o["avoidances"] = s.avoidances;
  o["resumes"] = s.resumes;
  o["untrackable_avoidances"] = s.untrackable;
  o["untrackable_switches"] = s.untrackable_switches;
  o["blocked_decisions"] = s.blocked;
  o["replans"] = s.replans;
  o["replans_failed"] = s.replans_failed;
  o["escapes"] = s.escapes;
  o["climbs"] = s.climbs;
  o["climbs_over_popups"] = s.climbs_over_popups;
  o["probe_shots"] = s.probe_shots;
  o["max_avoidance_offset_m"] = number(s.max_avoidance_offset_m);
  o["max_outside_bounds_m"] = number(s.max_outside_bounds_m);
  o["replan_bounds_margin_m"] = number(s.bounds_margin_m);
  o["time_avoiding_s"] = number(s.time_avoiding_s);
  o["telemetry_samples"] = r.telemetry.size();
  o["events"] = r.events.size();
  // Round-trip through text: the caller gets a plain json (its keys sorted on output), and
  // any string that is not UTF-8 has been replaced rather than left to throw on dump.
  return json::parse(dump(o));
}

}  // namespace mavoid::io
