#include "mavoid/flight/autopilot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>


namespace mavoid::flight {

std::string validate(const AutopilotGains& g) {
  for (const auto& [name, value] : {
       std::pair{"kp_roll", g.kp_roll},
       std::pair{"kd_roll", g.kd_roll},
       std::pair{"ki_roll", g.ki_roll},
       std::pair{"kp_course", g.kp_course},
       std::pair{"ki_course", g.ki_course},
       std::pair{"kp_pitch", g.kp_pitch},
       std::pair{"kd_pitch", g.kd_pitch},
       std::pair{"pitch_dc_gain", g.pitch_dc_gain},
       std::pair{"kp_altitude", g.kp_altitude},
       std::pair{"ki_altitude", g.ki_altitude},
       std::pair{"kd_altitude", g.kd_altitude},
       std::pair{"kp_throttle", g.kp_throttle},
       std::pair{"ki_throttle", g.ki_throttle},
       std::pair{"k_yaw_damper", g.k_yaw_damper},
       std::pair{"rudder_limit_rad", g.rudder_limit_rad},
       std::pair{"trim_pitch_rad", g.trim_pitch_rad},
       std::pair{"alpha_per_load_rad", g.alpha_per_load_rad},
       std::pair{"elevator_limit_rad", g.elevator_limit_rad},
       std::pair{"aileron_limit_rad", g.aileron_limit_rad},
       std::pair{"elevator_min_rad", g.elevator_min_rad},
       std::pair{"elevator_max_rad", g.elevator_max_rad},
       std::pair{"trim.elevator_rad", g.trim.elevator_rad},
       std::pair{"trim.aileron_rad", g.trim.aileron_rad},
       std::pair{"trim.rudder_rad", g.trim.rudder_rad},
       std::pair{"trim.throttle", g.trim.throttle}})
    if (!std::isfinite(value)) return fmt::format("gains.{} = {} is not a finite number", name, value);
  for (const auto& [name, value] : {std::pair{"rudder_limit_rad", g.rudder_limit_rad}, std::pair{"elevator_limit_rad", g.elevator_limit_rad},
                                    std::pair{"aileron_limit_rad", g.aileron_limit_rad}})
    if (value < 0.0) return fmt::format("gains.{} = {} must not be negative", name, value);
  return {};
}

std::string validate(const AutopilotParams& p) {
  auto check = [](const char* field, double v, double lo, double hi, bool open_lo) -> std::string {
    const bool ok = std::isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi;
    if (ok) return {};
    return fmt::format("autopilot.{} = {} is out of range {}{}, {}]", field, v, open_lo ? "(" : "[", lo, hi);
  };
  const double deg = geometry::kPi / 180.0;
  for (const std::string& m : {
           check("airspeed_mps", p.airspeed_mps, 0.0, 60.0, true),
           check("roll_limit_rad", p.roll_limit_rad, 0.0, 80.0 * deg, true),
           check("pitch_limit_rad", p.pitch_limit_rad, 0.0, 45.0 * deg, true),
           check("roll_error_max_rad", p.roll_error_max_rad, 0.0, 90.0 * deg, true),
           check("roll_damping", p.roll_damping, 0.0, 5.0, true),
           check("course_bandwidth_separation", p.course_bandwidth_separation, 1.0, 100.0, false),
           check("course_damping", p.course_damping, 0.0, 5.0, true),
           check("pitch_error_max_rad", p.pitch_error_max_rad, 0.0, 45.0 * deg, true),
           check("pitch_damping", p.pitch_damping, 0.0, 5.0, true),
           check("altitude_bandwidth_separation", p.altitude_bandwidth_separation, 1.0, 100.0, false),
           check("altitude_damping", p.altitude_damping, 0.0, 5.0, true),
           check("climb_rate_feedback", p.climb_rate_feedback, 0.0, 10.0, false),
           check("course_max_natural_freq_radps", p.course_max_natural_freq_radps, 0.0, 50.0, true),
           check("altitude_max_natural_freq_radps", p.altitude_max_natural_freq_radps, 0.0, 50.0, true),
           check("airspeed_natural_freq_radps", p.airspeed_natural_freq_radps, 0.0, 50.0, true),
           check("airspeed_damping", p.airspeed_damping, 0.0, 5.0, true),
           check("dutch_roll_damping_min", p.dutch_roll_damping_min, 0.0, 2.0, false),
           check("yaw_damper_washout_s", p.yaw_damper_washout_s, 0.0, 100.0, true),
           check("stall_margin_rad", p.stall_margin_rad, 0.0, 10.0 * deg, false),
           check("switch_lead_s", p.switch_lead_s, 0.0, 5.0, false),
           check("turn_bank_reserve_rad", p.turn_bank_reserve_rad, 0.0, 30.0 * deg, false),
           check("follower.course_inf_rad", p.follower.course_inf_rad, 0.0, 90.0 * deg, true),
           check("follower.k_line_per_m", p.follower.k_line_per_m, 0.0, 10.0, true),
           check("follower.k_orbit", p.follower.k_orbit, 0.0, 100.0, true),
       }) {
    if (!m.empty()) return m;
  }
  if (!(p.turn_bank_reserve_rad < p.roll_limit_rad - 5.0 * deg))
    return fmt::format("autopilot.turn_bank_reserve_rad = {:.1f} deg leaves less than 5 deg of the {:.1f} deg roll limit to turn with",
                       p.turn_bank_reserve_rad / deg, p.roll_limit_rad / deg);
  if (p.follower.course_inf_rad >= geometry::kPi / 2.0)
    return "autopilot.follower.course_inf_rad must be below 90 deg (Nelson et al. 2007)";
  return {};
}

double turn_radius_needed_m(double airspeed_mps, double wind_speed_mps, double bank_rad) {
  const double groundspeed = airspeed_mps + std::abs(wind_speed_mps);
  return groundspeed * groundspeed / (geometry::kGravityMps2 * std::tan(bank_rad));
}

Autopilot::Autopilot(const AutopilotParams& params, const AutopilotGains& gains)
    : p_(params), g_(gains), follower_(params.follower) {}

std::string Autopilot::set_gains(const AutopilotGains& gains) {
  if (std::string why = validate(gains); !why.empty()) return why;
  g_ = gains;
  return {};
}

std::string Autopilot::set_airspeed(double airspeed_mps) {
  AutopilotParams changed = p_;
  changed.airspeed_mps = airspeed_mps;
  if (std::string why = validate(changed); !why.empty()) return why;
  p_ = changed;
  return {};
}

const char* to_string(FlightMode mode) {
  switch (mode) {
    case FlightMode::kAuto: return "auto";
    case FlightMode::kLoiter: return "loiter";
    case FlightMode::kReturn: return "return";
  }
  return "?";
}

std::string Autopilot::load_mission(const std::vector<Vec3>& waypoints,
                                    const planning::FlightConstraints& flight) {
  if (std::string why = planning::validate(flight); !why.empty()) return why;
  if (flight.mode == planning::AltitudeMode::kConstantHeight && !(flight.height_agl_m > 0.0))
    return "constant-height flight needs a positive height above ground";
  if (in_flight()) {
    // Replaced in flight: from here, on the course flown, towards the new mission's item 1.
    if (waypoints.size() < 2) return fmt::format("a mission needs at least 2 waypoints, not {}", waypoints.size());
    std::vector<std::size_t> items(waypoints.size());
    for (std::size_t k = 0; k < items.size(); ++k) items[k] = k;
    if (std::string m = take_up(waypoints, std::move(items), flight, FlightMode::kAuto); !m.empty()) return m;
    loaded_mission_ = waypoints;
    status_.mission_items = waypoints.size();
    return {};
  }
  PathManager fresh;
  if (std::string m = fresh.load(waypoints, flight.turn_radius_m, flight.kappa,
                                 flight.has_start_heading() ? flight.start_heading_rad
                                                            : std::numeric_limits<double>::quiet_NaN());
      !m.empty())
    return m;
  flight_ = flight;
  manager_ = std::move(fresh);
  const AutopilotStatus before = status_;
  status_ = {};
  status_.mission_version = before.mission_version + 1;
  status_.armed = before.armed;
  status_.mission_items = waypoints.size();
  status_.altitude_cmd_m = geometry::altitude_of(waypoints.front());  // until the first step commands one
  course_integral_ = altitude_integral_ = throttle_integral_ = yaw_rate_lowpass_ = 0.0;
  mission_waypoints_ = waypoints;
  loaded_mission_ = waypoints;
  item_of_flown_.resize(waypoints.size());
  for (std::size_t k = 0; k < waypoints.size(); ++k) item_of_flown_[k] = k;
  if (!home_ned_m_) home_ned_m_ = waypoints.front();
  return {};
}

std::string Autopilot::take_up(std::vector<Vec3> waypoints, std::vector<std::size_t> items,
                               const planning::FlightConstraints& flight, FlightMode mode) {
  const NavigationEstimate& e = nav_.estimate();
  waypoints.front() = {e.position_ned_m.x(), e.position_ned_m.y(), waypoints[1].z()};
  const double course = e.course_rad();
  PathManager fresh;
  // Straight means every piece from the aircraft up to and round waypoint 1 clear of the map:
  // the turn onto the leg from the course flown, the leg and the corner there (the corners
  // beyond are the ground's plan); and clear by the clearance of the prisms a replan would plan
  // round what the laser found, the hits the memory has forgotten too: the way to an item behind
  // the aircraft, or home, turns back past a tower it has passed. (On a command, not in the loop:
  // the footprints may allocate.)
  const auto near_a_hit = [&](const ManagedPiece& piece, const reactive::PointMemory& points) {
    const ReplanParams& rp = reactive_->params().replan;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!points[i].hit) continue;
      const geometry::Polygon2 prism =
          obstacle_footprint(points[i].position_ned_m, points[i].origin_ned_m, rp.obstacle_half_width_m, rp.obstacle_depth_m);
      if ((piece.is_arc ? geometry::distance(piece.arc, prism) : geometry::distance(prism, piece.segment)) <
          flight.clearance_m)
        return true;
    }
    return false;
  };
  const auto first_pieces_clear = [&](bool of_hits) {
    for (const ManagedPiece& piece : fresh.pieces()) {
      if (piece.leg > 1) break;
      if (of_hits) {
        if (reactive_ && (near_a_hit(piece, reactive_->memory()) || near_a_hit(piece, reactive_->kept_hits())))
          return false;
        continue;
      }
      if (!map_) continue;
      const auto span = world::AltitudeSpan::linear_from(piece.start_alt_m, piece.end_alt_m);
      const bool terrain = flight.mode != planning::AltitudeMode::kConstantHeight;
      const auto hit = piece.is_arc ? map_->arc_obstruction(piece.arc, span, flight.clearance_m, terrain)
                                    : map_->segment_obstruction(piece.segment, span, flight.clearance_m, terrain);
      if (hit) return false;
    }
    return true;
  };
  // Flyable straight but for the laser's hits: if no way round them is found, flown as it is
  // (a command, the way home above all, is not refused for them; the reactive planner meets
  // them again on the way).
  const bool straight_but_hits = fresh.load(waypoints, flight.turn_radius_m, flight.kappa, course).empty() &&
                                 first_pieces_clear(false);
  if (!straight_but_hits || !first_pieces_clear(true)) {
    // Not straight from here (behind the aircraft, or across the map): planned as a replan in
    // flight, round the map and what the laser has stored, or over open ground with no map.
    world::World open_ground;
    if (!map_) {
      world::WorldBounds bounds;
      double lowest = e.altitude_m();
      for (const Vec3& w : waypoints) {
        bounds.horizontal.extend(geometry::horizontal(w) + Vec2::Constant(10.0 * flight.turn_radius_m + 1000.0));
        bounds.horizontal.extend(geometry::horizontal(w) - Vec2::Constant(10.0 * flight.turn_radius_m + 1000.0));
        lowest = std::min(lowest, geometry::altitude_of(w));
      }
      bounds.min_alt_m = lowest - 1000.0;
      bounds.max_alt_m = std::max(e.altitude_m(), lowest) + 10000.0;
      open_ground = world::World(bounds, world::Terrain::flat(lowest - 500.0), {});
    }
    Replanner planner(reactive_ ? reactive_->params().replan : ReplanParams{}, map_ ? *map_ : open_ground, 1);
    ReplanRequest rq;
    rq.position_ned_m = waypoints.front();
    rq.course_rad = course;
    rq.lead_m = e.groundspeed_mps();
    rq.mission = &waypoints;
    rq.next_waypoint = 1;
    rq.flight = flight;
    const reactive::PointMemory none(1);
    // Round what the laser found, the hits the memory has forgotten too: a new mission, or the
    // way home, often turns back past a tower.
    const ReplanResult r =
        planner.replan(rq, reactive_ ? reactive_->memory() : none, reactive_ ? &reactive_->kept_hits() : nullptr);
    const std::string target = mode == FlightMode::kReturn ? std::string("home") : fmt::format("mission item {}", items[1]);
    PathManager planned;
    if (r.found() && planned.load(r.waypoints, flight.turn_radius_m, flight.kappa, course).empty()) {
      // The plan's own points lead to the waypoint it rejoins; the rest are the mission's.
      const std::size_t tail = waypoints.size() - r.rejoin_waypoint;
      std::vector<std::size_t> planned_items(r.waypoints.size(), items[r.rejoin_waypoint]);
      for (std::size_t k = 0; k < tail; ++k) planned_items[r.waypoints.size() - tail + k] = items[r.rejoin_waypoint + k];
      waypoints = r.waypoints;
      items = std::move(planned_items);
      fresh = std::move(planned);
    } else if (!straight_but_hits) {
      if (!r.found()) return fmt::format("no way from the aircraft to {}: {}", target, r.message);
      return fmt::format("no way from the aircraft to {} at the turn radius {:.0f} m", target, flight.turn_radius_m);
    }
  }
  flight_ = flight;
  manager_ = std::move(fresh);
  mission_waypoints_ = std::move(waypoints);
  item_of_flown_ = std::move(items);
  ++status_.mission_version;
  status_.mode = mode;
  status_.paused = false;
  status_.finished = false;
  if (mode == FlightMode::kAuto) status_.mission_item = item_of_flown_[1];
  // The triangle side flown round an obstacle belonged to the path left; the new one is
  // judged afresh at the next return.
  if (reactive_) reactive_->drop_avoidance();
  return {};
}

std::string Autopilot::fly_mission_from(std::size_t first_item) {
  std::vector<Vec3> from_here{loaded_mission_[first_item]};  // its first is replaced by the aircraft's position
  std::vector<std::size_t> items{first_item};
  for (std::size_t k = first_item; k < loaded_mission_.size(); ++k) {
    from_here.push_back(loaded_mission_[k]);
    items.push_back(k);
  }
  return take_up(std::move(from_here), std::move(items), flight_, FlightMode::kAuto);
}

std::string Autopilot::set_current_item(std::size_t item) {
  if (loaded_mission_.empty()) return "no mission loaded";
  if (item < 1 || item >= loaded_mission_.size())
    return fmt::format("mission item {} is out of range [1, {}]", item, loaded_mission_.size() - 1);
  if (!in_flight()) return "the aircraft's position is not known yet";
  return fly_mission_from(item);
}

Autopilot::CircleChoice Autopilot::choose_circle() const {
  const NavigationEstimate& e = nav_.estimate();
  const Vec2 p = e.position_ned_m.head<2>();
  const double radius = flight_.turn_radius_m;
  const Vec2 along = geometry::unit_from_heading(e.course_rad());
  const double altitude = status_.altitude_cmd_m;  // in flight, update() has set it
  const auto circle_for = [&](int direction) {
    FollowPath c;
    c.kind = PathKind::kOrbit;
    c.center_ne_m = p + direction * radius * Vec2{-along.y(), along.x()};  // right of the course for +1
    c.radius_m = radius;
    c.orbit_direction = direction;
    return c;
  };
  // Clear of the map by the mission's clearance, and of the laser's stored hits (obstacles the
  // map does not hold) by half the triangles' width, as the reactive planner keeps them.
  const auto clear = [&](const FollowPath& c) {
    if (reactive_) {
      const double margin = std::max(flight_.clearance_m, 0.5 * reactive_->params().avoidance.triangle_width_m);
      const reactive::PointMemory& memory = reactive_->memory();
      for (std::size_t i = 0; i < memory.size(); ++i) {
        const reactive::ScanPoint& q = memory[i];
        if (q.hit && std::abs((q.position_ned_m.head<2>() - c.center_ne_m).norm() - radius) < margin) return false;
      }
    }
    if (!map_) return true;
    geometry::Arc2 whole{c.center_ne_m, radius, 0.0, 2.0 * geometry::kPi};
    return !map_->arc_obstruction(whole, world::AltitudeSpan::within(altitude, altitude), flight_.clearance_m, false)
                .has_value();
  };
  CircleChoice choice{circle_for(1), false, altitude};
  choice.clear = clear(choice.circle);
  if (!choice.clear && clear(circle_for(-1))) choice = {circle_for(-1), true, altitude};
  return choice;
}

void Autopilot::start_circle(const CircleChoice& choice) {
  circle_ = choice.circle;
  status_.circle_clear = choice.clear;
  circle_altitude_m_ = choice.altitude_m;
  if (reactive_) reactive_->drop_avoidance();  // its side was round the path left
}

std::string Autopilot::no_clear_circle() const {
  return fmt::format("no circle at the {:.0f} m turn radius through the aircraft keeps clear of the map and the "
                     "obstacles found here; it flies on as it was (ask again further on)",
                     flight_.turn_radius_m);
}

std::string Autopilot::set_mode(FlightMode mode) {
  if (!in_flight()) return "the aircraft's position is not known yet";
  switch (mode) {
    case FlightMode::kAuto: {
      if (status_.mode == FlightMode::kAuto) return status_.paused ? resume() : std::string();
      // Back to the mission at the item it was flying towards when it left it.
      const std::size_t item = std::clamp<std::size_t>(status_.mission_item, 1, loaded_mission_.size() - 1);
      return fly_mission_from(item);
    }
    case FlightMode::kLoiter: {
      const CircleChoice circle = choose_circle();
      if (!circle.clear) return no_clear_circle();
      status_.mode = FlightMode::kLoiter;
      status_.paused = false;
      start_circle(circle);
      return {};
    }
    case FlightMode::kReturn: {
      if (!home_ned_m_) return "no home set";
      // Items of the way home count as the mission's item to go back to, which they keep.
      const std::size_t back_to = status_.mission_item;
      return take_up({*home_ned_m_, *home_ned_m_}, {back_to, back_to}, flight_, FlightMode::kReturn);
    }
  }
  return "unknown mode";
}

std::string Autopilot::pause() {
  if (status_.mode != FlightMode::kAuto) return fmt::format("pause is for the auto mode, not {}", to_string(status_.mode));
  if (!in_flight()) return "the aircraft's position is not known yet";
  if (status_.paused) return {};
  const CircleChoice circle = choose_circle();
  if (!circle.clear) return no_clear_circle();
  status_.paused = true;
  start_circle(circle);
  return {};
}

std::string Autopilot::resume() {
  if (status_.mode != FlightMode::kAuto || !status_.paused) return "not paused";
  const std::size_t item = std::clamp<std::size_t>(status_.mission_item, 1, loaded_mission_.size() - 1);
  return fly_mission_from(item);
}

std::string Autopilot::set_home(const Vec3& home_ned_m) {
  if (!home_ned_m.allFinite()) return "home must be finite";
  home_ned_m_ = home_ned_m;
  return {};
}

std::string Autopilot::arm(bool armed) {
  if (!armed && nav_.estimate().initialised && status_.armed)
    return "disarming in flight is refused: the motor keeps running";
  status_.armed = armed;
  return {};
}

bool Autopilot::replace_mission(const std::vector<Vec3>& waypoints, std::size_t rejoin_waypoint, double course_rad) {
  PathManager fresh;
  if (!fresh.load(waypoints, flight_.turn_radius_m, flight_.kappa, course_rad).empty()) return false;
  manager_ = std::move(fresh);
  // The replan's own waypoints lead to the one it rejoins; the rest are the old mission's.
  if (!item_of_flown_.empty() && rejoin_waypoint < mission_waypoints_.size() &&
      mission_waypoints_.size() - rejoin_waypoint <= waypoints.size()) {
    const std::size_t tail = mission_waypoints_.size() - rejoin_waypoint;
    std::vector<std::size_t> items(waypoints.size(), item_of_flown_[rejoin_waypoint]);
    for (std::size_t k = 0; k < tail; ++k) items[waypoints.size() - tail + k] = item_of_flown_[rejoin_waypoint + k];
    item_of_flown_ = std::move(items);
  }
  mission_waypoints_ = waypoints;
  ++status_.mission_version;
  return true;
}

// Step 1's psi_d. On a leg it is the vector field's course toward it. On a corner's arc that
// course turns with the arc, and a triangle laid along it points where the aircraft is turning
// away from: the course toward the leg after the corner is taken instead, the direction the
// aircraft is about to fly (docs/reactive.md, "Theorem V.1 by experiment").
double Autopilot::desired_course_for_avoidance(const FollowCommand& fc, const Vec2& position_ne_m,
                                               const NavigationEstimate& e) const {
  if (manager_.finished() || !manager_.current().is_arc) return fc.course_cmd_rad;
  for (std::size_t i = manager_.index() + 1; i < manager_.pieces().size(); ++i) {
    const ManagedPiece& next = manager_.pieces()[i];
    if (next.is_arc) continue;
    return follower_.follow(next.path, position_ne_m, e.course_rad(), e.groundspeed_mps()).course_cmd_rad;
  }
  return fc.course_cmd_rad;
}

void Autopilot::enable_reactive(const ReactiveParams& params, std::uint64_t seed, const world::World* map) {
  map_ = map;
  ReactiveParams p = params;
  if (p.avoidance.turn_radius_m == 0.0) p.avoidance.turn_radius_m = flight_.turn_radius_m;
  if (p.map_clearance_m < 0.0) p.map_clearance_m = flight_.clearance_m;
  reactive_.emplace(p, seed, map);
}

reactive::AircraftPose Autopilot::pose() const {
  const NavigationEstimate& e = nav_.estimate();
  reactive::AircraftPose pose;
  pose.position_ned_m = e.position_ned_m;
  pose.roll_rad = e.roll_rad;
  pose.pitch_rad = e.pitch_rad;
  pose.yaw_rad = e.yaw_rad;
  pose.airspeed_mps = e.airspeed_mps;
  pose.course_rad = e.course_rad();
  pose.groundspeed_mps = e.groundspeed_mps();
  return pose;
}

std::optional<DecisionReport> Autopilot::decision_report() const {
  if (!reactive_) return std::nullopt;
  return DecisionReport{reactive_->decision_count(), reactive_->replans_run(), reactive_->last_decision(), reactive_->points(),
                        reactive_->sides(), reactive_->last_replan()};
}

reactive::ScanAim Autopilot::laser_aim() {
  if (!reactive_) return {};
  return reactive_->aim(pose(), &manager_);
}

ActuatorCommands Autopilot::update(const SensorReadings& r, double dt_s) {
  const NavigationEstimate& e = nav_.update(r, dt_s);
  const Vec2 p = e.position_ned_m.head<2>();
  const double lead_m = p_.switch_lead_s * e.groundspeed_mps();
  const bool circling_on_command = on_commanded_circle();
  // Circling on command, the mission's pieces wait where the aircraft left them.
  if (!circling_on_command) status_.switches += static_cast<std::uint32_t>(manager_.update(p, lead_m));

  // What to follow: the current piece, or after the last waypoint an orbit round it.
  FollowPath path;
  double gradient = 0.0;
  double altitude_cmd = e.altitude_m();
  if (circling_on_command) {
    path = circle_;
    altitude_cmd = circle_altitude_m_;
    status_.corner_piece = -1;
  } else if (!manager_.pieces().empty()) {
    if (!manager_.finished()) {
      const ManagedPiece& piece = manager_.current();
      path = piece.path;
      altitude_cmd = manager_.altitude_cmd_m(p, &gradient);
      status_.leg = piece.leg;
      status_.corner_piece = piece.corner_piece;
    } else {
      const ManagedPiece& last = manager_.pieces().back();
      path.kind = PathKind::kOrbit;
      path.center_ne_m = last.end_ne_m;
      path.radius_m = flight_.turn_radius_m;
      path.orbit_direction = 1;
      altitude_cmd = last.end_alt_m;
      status_.finished = true;
      status_.corner_piece = -1;
    }
  }
  status_.path_kind = path.kind;
  if (flight_.mode == planning::AltitudeMode::kConstantHeight && e.agl_valid) {
    // §III.D constant height above ground: hold the rangefinder's height, not the map's.
    altitude_cmd = e.altitude_m() + (flight_.height_agl_m - e.agl_m);
    gradient = 0.0;
  }
  FollowCommand fc = follower_.follow(path, p, e.course_rad(), e.groundspeed_mps());
  if (reactive_) {
    // Paper §IV: each fresh return is stored, then the avoidance decision runs with psi_d the
    // course just commanded toward the mission path (step 1).
    if (r.laser.fresh) status_.last_return = reactive_->record(pose(), r.laser, altitude_cmd);
    // Circling on command, the mission is not flown, and nothing on it is avoided.
    if (r.laser.fresh && !circling_on_command) {
      ReplanRequest plan;
      plan.mission = &mission_waypoints_;
      // On a corner's arc, `leg` is the waypoint turned round, already reached: the next one is
      // the first the aircraft could rejoin.
      plan.next_waypoint = manager_.finished() ? mission_waypoints_.size()
                                               : manager_.current().leg + (manager_.current().corner_piece >= 0 ? 1 : 0);
      plan.flight = flight_;
      reactive_->decide(pose(), e.course_rad(), desired_course_for_avoidance(fc, p, e), manager_, altitude_cmd,
                        r.laser.t_s, &plan);
      if (const std::vector<Vec3>* replanned = reactive_->take_new_mission();
          replanned && replace_mission(*replanned, reactive_->last_replan().rejoin_waypoint, e.course_rad()) && !manager_.finished()) {
        // The new mission from this step on: its first piece is the corner from the course.
        path = manager_.current().path;
        altitude_cmd = flight_.mode == planning::AltitudeMode::kConstantHeight && e.agl_valid
                           ? altitude_cmd
                           : manager_.altitude_cmd_m(p, &gradient);
        status_.leg = manager_.current().leg;
        status_.corner_piece = manager_.current().corner_piece;
        fc = follower_.follow(path, p, e.course_rad(), e.groundspeed_mps());
      }
    }
    // The last resort's climb over the map's buildings: the higher of it and the mission's,
    // reached by a ramp at the climb angle the planner counted on (with its feed-forward, as a
    // climbing leg is flown: a step of tens of metres winds the altitude hold up and stalls the
    // aircraft when the climb ends), and left by one down to the mission's at half that angle.
    const double climb = !manager_.finished() && !circling_on_command ? reactive_->climb_altitude_m()
                                                                      : std::numeric_limits<double>::quiet_NaN();
    if (std::isfinite(climb) || std::isfinite(climb_ramp_m_)) {
      const double ramp_m = e.groundspeed_mps() * std::tan(reactive_->params().climb_angle_rad) * dt_s;
      if (!std::isfinite(climb_ramp_m_)) climb_ramp_m_ = std::max(altitude_cmd, e.altitude_m());
      const double target = std::isfinite(climb) ? std::max(climb, altitude_cmd) : altitude_cmd;
      const double before = climb_ramp_m_;
      climb_ramp_m_ = std::clamp(target, climb_ramp_m_ - 0.5 * ramp_m, climb_ramp_m_ + ramp_m);
      if (!std::isfinite(climb) && climb_ramp_m_ <= altitude_cmd) {
        climb_ramp_m_ = std::numeric_limits<double>::quiet_NaN();  // back on the mission's altitude
      } else if (climb_ramp_m_ > altitude_cmd) {
        gradient = dt_s > 0.0 ? (climb_ramp_m_ - before) / (e.groundspeed_mps() * dt_s + 1e-9) : 0.0;
        altitude_cmd = climb_ramp_m_;
      }
    }
    status_.avoiding = reactive_->avoiding() && !manager_.finished() && !circling_on_command;
    if (status_.avoiding) {
      reactive_->advance(p, lead_m);
      path = reactive_->avoidance_path().current().path;
      status_.path_kind = path.kind;
      fc = follower_.follow(path, p, e.course_rad(), e.groundspeed_mps());
    }
  }

  ActuatorCommands out;
  // Course hold -> roll command (PI with anti-windup, plus the orbit's feed-forward bank).
  const double course_error = geometry::wrap_pi(fc.course_cmd_rad - e.course_rad());
  double roll_cmd = fc.roll_ff_rad + g_.kp_course * course_error + g_.ki_course * course_integral_;
  const double roll_limited = std::clamp(roll_cmd, -p_.roll_limit_rad, p_.roll_limit_rad);
  if (roll_limited == roll_cmd) course_integral_ += course_error * dt_s;
  roll_cmd = roll_limited;
  // Roll hold -> aileron.
  const double aileron = std::clamp(
      g_.trim.aileron_rad + g_.kp_roll * (roll_cmd - e.roll_rad) - g_.kd_roll * e.body_rates_radps.x(),
      -g_.aileron_limit_rad, g_.aileron_limit_rad);
  // Altitude hold -> pitch command, with the climb along the leg as feed-forward.
  const double climb_ff = gradient * e.groundspeed_mps();
  const double altitude_error = altitude_cmd - e.altitude_m();
  const double gamma_ff = std::asin(std::clamp(climb_ff / std::max(e.airspeed_mps, 1.0), -0.9, 0.9));
  const double bank = std::min(std::abs(e.roll_rad), 1.2);
  const double turn_ff = g_.alpha_per_load_rad * (1.0 / std::cos(bank) - 1.0);
  // (the estimated climb rate is -v_down; the commanded one the leg's)
  // Not over terrain at constant height: there the command moves with the ground under the
  // aircraft, whose rate the autopilot does not know, and damping the climb would lag the hills.
  const double flight_path_error = flight_.mode == planning::AltitudeMode::kConstantHeight
                                       ? 0.0
                                       : (climb_ff + e.velocity_ned_mps.z()) / std::max(e.airspeed_mps, 1.0);
  double pitch_cmd = g_.trim_pitch_rad + gamma_ff + turn_ff + g_.kp_altitude * altitude_error +
                     g_.ki_altitude * altitude_integral_ + g_.kd_altitude * flight_path_error;
  const double pitch_limited = std::clamp(pitch_cmd, -p_.pitch_limit_rad, p_.pitch_limit_rad);
  if (pitch_limited == pitch_cmd) altitude_integral_ += altitude_error * dt_s;
  pitch_cmd = pitch_limited;
  // Pitch hold -> elevator.
  const double elevator = std::clamp(
      g_.trim.elevator_rad + g_.kp_pitch * (pitch_cmd - e.pitch_rad) - g_.kd_pitch * e.body_rates_radps.y(),
      g_.elevator_min_rad, g_.elevator_max_rad);
  // Airspeed hold -> throttle.
  const double airspeed_error = p_.airspeed_mps - e.airspeed_mps;
  double throttle = g_.trim.throttle + g_.kp_throttle * airspeed_error + g_.ki_throttle * throttle_integral_;
  const double throttle_limited = std::clamp(throttle, 0.0, 1.0);
  if (throttle_limited == throttle && status_.armed) throttle_integral_ += airspeed_error * dt_s;
  throttle = status_.armed ? throttle_limited : 0.0;

  // Yaw damper: the yaw rate less its low-passed part, so that a steady turn's rate is not
  // opposed.
  double rudder = g_.trim.rudder_rad;
  if (g_.k_yaw_damper != 0.0) {
    const double r_rate = e.body_rates_radps.z();
    yaw_rate_lowpass_ += (r_rate - yaw_rate_lowpass_) * std::min(1.0, dt_s / p_.yaw_damper_washout_s);
    rudder = std::clamp(rudder + g_.k_yaw_damper * (r_rate - yaw_rate_lowpass_), -g_.rudder_limit_rad,
                        g_.rudder_limit_rad);
  }

  out.surfaces = {elevator, aileron, rudder, throttle};
  out.roll_cmd_rad = roll_cmd;
  out.pitch_cmd_rad = pitch_cmd;
  out.airspeed_cmd_mps = p_.airspeed_mps;
  out.altitude_cmd_m = altitude_cmd;
  out.climb_rate_cmd_mps = climb_ff;

  status_.cross_track_m = fc.cross_track_m;
  status_.altitude_error_m = altitude_error;
  status_.course_cmd_rad = fc.course_cmd_rad;
  status_.roll_cmd_rad = roll_cmd;
  status_.pitch_cmd_rad = pitch_cmd;
  status_.altitude_cmd_m = altitude_cmd;
  status_.circling = circling_on_command || status_.finished;
  // On a corner's arc `leg` is the waypoint turned round; the item flown towards is the next.
  // Away from the mission (loiter, return, paused) it stays the item to go back to.
  if (status_.mode == FlightMode::kAuto && !status_.paused && !item_of_flown_.empty()) {
    const std::size_t towards = std::min(status_.leg + (status_.corner_piece >= 0 ? 1 : 0), item_of_flown_.size() - 1);
    status_.mission_item = item_of_flown_[towards];
  }
  return out;
}

}  // namespace mavoid::flight
