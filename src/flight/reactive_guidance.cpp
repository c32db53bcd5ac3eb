#include "mavoid/flight/reactive_guidance.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "mavoid/geometry/gimbal.hpp"

namespace mavoid::flight {

namespace {

constexpr double kNoSide = std::numeric_limits<double>::infinity();

// The last resort's free ways (ReactiveParams::escape): arcs turning by up to 150 deg in steps
// of 15 deg, flown as polygons of 30 deg corners whose fillets trace the arc, and two full
// circles for an orbit; sampled every 5 m.
constexpr double kEscapeMaxTurnRad = geometry::deg_to_rad(150.0);
constexpr double kEscapeFanStepRad = geometry::deg_to_rad(15.0);
constexpr double kEscapeCornerRad = geometry::deg_to_rad(30.0);
constexpr int kOrbitLoops = 2;
constexpr double kFreeSampleM = 5.0;
// Whatever the aircraft has now, a free way keeps at least this from buildings and points
// (with no margin at all, a way through a building would count as free).
constexpr double kFreeFloorM = 0.5;
// The arc's circle is this much wider than the turn radius the fillets are flown at, so that
// every leg of its polygon is longer than the two fillets on it.
constexpr double kEscapeCircleScale = 1.02;
constexpr std::size_t kEscapeWaypoints = 2 + kOrbitLoops * 12 + 2;
// The last resort's climb: the way flown before the climb is under way (the pitch-up), counted
// as level at this many seconds of flight.
constexpr double kClimbLagS = 2.0;
// ... and it is given up once the aircraft is this close to the mission path again.
constexpr double kOnMissionM = 10.0;
// The elevation probe: its columns stand on the mission path where it passes a point; a stored
// point near the path (within map_clearance_m + 2 m of it, as the mission kept) within this of a
// column along the path shares its top (the shots along the path meet a face at places a few
// metres apart as the aircraft wanders off the path and back). A probe beam that passed further
// than kProbeAimM from its column (a gimbal stop, the attitude changed) says nothing of it.
constexpr double kColumnAlongM = 5.0;
constexpr double kProbeAimM = 3.0;
// The time the probes of a column take (three at every other shot of a 3 Hz laser), counted
// before the climb begins, so that a top found at the highest altitude in reach is still in
// reach when the climb is decided.
constexpr double kProbeLeadS = 2.0;
// The climb over is flown only where the aircraft is on the mission and along it.
constexpr double kClimbOverCourseRad = geometry::deg_to_rad(45.0);

// The speed the aircraft covers ground at: the GPS groundspeed, else the airspeed (at least 1 m/s).
double speed_over_ground_mps(const reactive::AircraftPose& pose) {
  return std::isfinite(pose.groundspeed_mps) && pose.groundspeed_mps > 1.0 ? pose.groundspeed_mps
                                                                           : std::max(pose.airspeed_mps, 1.0);
}

// The point s along a turn by turn_rad (positive right) at radius r from p on course, then
// straight on.
Vec2 along_turn(const Vec2& p, double course_rad, double r, double turn_rad, double s) {
  const double sign = turn_rad >= 0.0 ? 1.0 : -1.0;
  const double arc = r * std::abs(turn_rad);
  const Vec2 centre = p + sign * r * geometry::right_normal(geometry::unit_from_heading(course_rad));
  const double along = std::min(s, arc);
  const double heading = course_rad + sign * along / r;
  const Vec2 q = centre - sign * r * geometry::right_normal(geometry::unit_from_heading(heading));
  return s <= arc ? q : Vec2(q + (s - arc) * geometry::unit_from_heading(course_rad + turn_rad));
}

// The point of the path being followed nearest to q: the planned path's side of an obstacle.
Vec2 nearest_on(const FollowPath& path, const Vec2& q) {
  if (path.kind == PathKind::kOrbit) {
    const Vec2 d = q - path.center_ne_m;
    const double r = d.norm();
    return r > 1e-9 ? Vec2(path.center_ne_m + path.radius_m / r * d) : path.center_ne_m;
  }
  return path.origin_ne_m + (q - path.origin_ne_m).dot(path.direction_ne) * path.direction_ne;
}

}  // namespace

std::string validate(const ReactiveParams& p) {
  auto check = [](const char* field, double v, double lo, double hi) -> std::string {
    if (std::isfinite(v) && v > lo && v <= hi) return {};
    return fmt::format("reactive.{} = {} is out of range ({}, {}]", field, v, lo, hi);
  };
  for (const std::string& m : {check("triangle_length_m", p.avoidance.triangle_length_m, 0.0, 2000.0),
                               check("triangle_width_m", p.avoidance.triangle_width_m, 0.0, 1000.0),
                               check("turn_radius_m", p.avoidance.turn_radius_m, 0.0, 1000.0),
                               check("map_tolerance_m", p.map_tolerance_m, 0.0, 50.0),
                               check("below_margin_m", p.below_margin_m, 0.0, 1000.0)}) {
    if (!m.empty()) return m;
  }
  if (!std::isfinite(p.map_clearance_m) || p.map_clearance_m > 100.0)
    return fmt::format("reactive.map_clearance_m = {} is out of range (negative for the mission's, up to 100]", p.map_clearance_m);
  if (!(std::isfinite(p.map_tolerance_per_m) && p.map_tolerance_per_m >= 0.0 && p.map_tolerance_per_m <= 0.2))
    return fmt::format("reactive.map_tolerance_per_m = {} is out of range [0, 0.2]", p.map_tolerance_per_m);
  if (!(std::isfinite(p.climb_angle_rad) && p.climb_angle_rad < 0.5 * geometry::kPi))
    return fmt::format("reactive.climb_angle_rad = {} is out of range (negative for none, up to pi/2)", p.climb_angle_rad);
  if (std::string m = check("max_climb_m", p.max_climb_m, 0.0, 1000.0); !m.empty()) return m;
  if (!(std::isfinite(p.climb_step_m) && p.climb_step_m >= 0.5 && p.climb_step_m <= 100.0))
    return fmt::format("reactive.climb_step_m = {} is out of range [0.5, 100]", p.climb_step_m);
  if (std::string m = validate(p.replan); !m.empty()) return m;
  if (!std::isfinite(p.probe_depth_m) || p.probe_depth_m > 1000.0)
    return fmt::format("reactive.probe_depth_m = {} is out of range (negative for triangle_width, up to 1000]", p.probe_depth_m);
  if (p.probe_columns < 1 || p.probe_columns > 10000)
    return fmt::format("reactive.probe_columns = {} is out of range [1, 10000]", p.probe_columns);
  if (p.point_capacity < 1 || p.point_capacity > 100000)
    return fmt::format("reactive.point_capacity = {} is out of range [1, 100000]", p.point_capacity);
  if (!std::isfinite(p.resume_margin_m) || p.resume_margin_m > 1000.0)
    return fmt::format("reactive.resume_margin_m = {} is out of range (negative for triangle_width/2, up to 1000]",
                       p.resume_margin_m);
  return {};
}

const char* to_string(ReturnKind kind) {
  switch (kind) {
    case ReturnKind::kMiss: return "miss";
    case ReturnKind::kObstacle: return "obstacle";
    case ReturnKind::kKnown: return "known";
    case ReturnKind::kBelow: return "below";
  }
  return "?";
}

const char* to_string(ReactiveDecision::Kind kind) {
  switch (kind) {
    case ReactiveDecision::Kind::kAvoid: return "avoid";
    case ReactiveDecision::Kind::kSwitch: return "switch_side";
    case ReactiveDecision::Kind::kResume: return "resume";
    case ReactiveDecision::Kind::kUntrackable: return "untrackable";
    case ReactiveDecision::Kind::kBlocked: return "blocked";
    case ReactiveDecision::Kind::kReplan: return "replan";
    case ReactiveDecision::Kind::kEscape: return "escape";
    case ReactiveDecision::Kind::kClimb: return "climb";
  }
  return "?";
}

const char* to_string(ReactiveDecision::ReplanCause cause) {
  switch (cause) {
    case ReactiveDecision::ReplanCause::kNone: return "none";
    case ReactiveDecision::ReplanCause::kStreet: return "street";
    case ReactiveDecision::ReplanCause::kNoSide: return "no_side";
    case ReactiveDecision::ReplanCause::kRejoin: return "rejoin";
  }
  return "?";
}

ReactiveGuidance::ReactiveGuidance(const ReactiveParams& params, std::uint64_t seed, const world::World* map)
    : p_(params),
      map_(map),
      scheduler_([&] {
        reactive::ScanParams scan = params.scan;
        scan.triangle_width_m = params.avoidance.triangle_width_m;
        // Points the resume test still needs are not forgotten before it is done with them.
        const double resume = params.resume_margin_m < 0.0 ? 0.5 * params.avoidance.triangle_width_m : params.resume_margin_m;
        scan.behind_margin_m = std::max(scan.behind_margin_m, resume + 1.0);
        return scan;
      }(), seed),
      memory_(params.point_capacity),
      kept_hits_(std::max<std::size_t>(params.replan.kept_hits, 1)),
      planner_(params.avoidance, params.point_capacity) {
  if (p_.resume_margin_m < 0.0) p_.resume_margin_m = 0.5 * p_.avoidance.triangle_width_m;
  if (p_.map_clearance_m < 0.0) p_.map_clearance_m = 5.0;
  spare_path_.reserve(kEscapeWaypoints);
  avoidance_path_.reserve(kEscapeWaypoints);
  avoidance_waypoints_.reserve(kEscapeWaypoints);
  points_.reserve(params.point_capacity);
  path_ahead_.resize(static_cast<std::size_t>(std::max(scheduler_.params().look_ahead_steps, 1)));
  columns_.reserve(p_.probe_columns);
  probe_depth_m_ = p_.probe_depth_m < 0.0 ? p_.avoidance.triangle_width_m : p_.probe_depth_m;
  // The prisms' sizes are resolved whether or not this guidance replans: the flight computer's
  // own way to a new mission or home plans round the same points with these params.
  ReplanParams& replan = p_.replan;
  if (replan.obstacle_half_width_m < 0.0)
    replan.obstacle_half_width_m = std::max(0.5 * p_.avoidance.triangle_width_m + 1.0 - p_.map_clearance_m, 2.0);
  if (replan.obstacle_depth_m < 0.0) replan.obstacle_depth_m = std::max(p_.resume_margin_m, 1.0);
  // Kept hits further apart than a prism's half width would leave gaps between their prisms.
  replan.kept_hit_spacing_m = std::min(replan.kept_hit_spacing_m, replan.obstacle_half_width_m);
  if (map_ && replan.enabled) replanner_.emplace(replan, *map_, geometry::derive_seed(seed, 7));
}

reactive::ScanAim ReactiveGuidance::aim(const reactive::AircraftPose& pose, const PathManager* mission) {
  const bool on_mission = mission && !mission->pieces().empty() && !mission->finished();
  const FollowPath* path = on_mission ? &mission->current().path : nullptr;
  int preferred_side = 0;
  if (path) {
    // The side of the nearest stored obstacle point's line of sight that the planned path lies on.
    const Vec2 a = pose.position_ned_m.head<2>();
    double best = kNoSide;
    for (std::size_t i = 0; i < memory_.size(); ++i) {
      if (!memory_[i].hit) continue;
      const Vec2 q = memory_[i].position_ned_m.head<2>();
      const double d = (q - a).squaredNorm();
      if (d < best) {
        best = d;
        const double c = geometry::cross2(q - a, nearest_on(*path, q) - a);
        preferred_side = c > 0.0 ? 1 : (c < 0.0 ? -1 : 0);
      }
    }
  }
  if (reactive::ScanAim probe; on_mission && probe_aim(pose, *mission, &probe)) return probe;
  const PathManager* followed = avoiding_ ? &avoidance_path_ : (on_mission ? mission : nullptr);
  if (followed && !followed->finished()) {
    const Vec2 here = pose.position_ned_m.head<2>();
    for (std::size_t k = 0; k < path_ahead_.size(); ++k) {
      if (!followed->point_ahead(here, scheduler_.look_ahead_m(static_cast<int>(k)), &path_ahead_[k]))
        path_ahead_[k] = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
    }
    return scheduler_.next(pose, memory_, preferred_side, path_ahead_.data());
  }
  return scheduler_.next(pose, memory_, preferred_side);
}

ReturnKind ReactiveGuidance::record(const reactive::AircraftPose& pose, const LaserReturn& laser,
                                    double altitude_cmd_m) {
  if (pending_probe_.valid) {
    pending_probe_.valid = false;
    probe_result(pose, laser);
    // A probe's miss passed above the plane flown in: it shows nothing free there.
    if (!laser.hit) {
      fresh_hit_ = false;
      return ReturnKind::kMiss;
    }
  }
  const double range = laser.hit ? laser.range_m : scheduler_.params().laser.range_m;
  reactive::ScanPoint point;
  point.origin_ned_m = pose.position_ned_m;
  point.position_ned_m =
      geometry::beam_point_ned(pose.position_ned_m, laser.fired, pose.roll_rad, pose.pitch_rad, pose.yaw_rad, range);
  point.t_s = laser.t_s;
  point.shot = laser.shot;
  ReturnKind kind = ReturnKind::kMiss;
  if (laser.hit) {
    kind = ReturnKind::kObstacle;
    const double tolerance = p_.map_tolerance_m + p_.map_tolerance_per_m * range;
    if (map_ && map_->clearance_m(point.position_ned_m, 2.0 * tolerance) <= tolerance)
      kind = ReturnKind::kKnown;
    else if (geometry::altitude_of(point.position_ned_m) < judged_altitude_m(pose, altitude_cmd_m) - p_.below_margin_m)
      kind = ReturnKind::kBelow;
  }
  // Known and low returns are stored as free beams up to the return: nothing new in the way there.
  point.hit = kind == ReturnKind::kObstacle;
  memory_.add(point);
  if (point.hit && p_.replan.kept_hits > 0) keep_for_replan(point);
  fresh_hit_ = point.hit;
  if (point.hit) last_hit_ = point.position_ned_m.head<2>();
  return kind;
}

void ReactiveGuidance::keep_for_replan(const reactive::ScanPoint& point) {
  const double spacing2 = p_.replan.kept_hit_spacing_m * p_.replan.kept_hit_spacing_m;
  for (std::size_t i = 0; i < kept_hits_.size(); ++i)
    if ((kept_hits_[i].position_ned_m.head<2>() - point.position_ned_m.head<2>()).squaredNorm() < spacing2) return;
  kept_hits_.add(point);
}

void ReactiveGuidance::gather() {
  points_.clear();
  for (std::size_t i = 0; i < memory_.size(); ++i) {
    if (memory_[i].hit) points_.push_back(memory_[i].position_ned_m.head<2>());
  }
}

bool ReactiveGuidance::threat_ahead(const Vec2& position, const Vec2& ahead, const PathManager& mission,
                                    double behind_m) const {
  const double reach = 1.25 * p_.avoidance.triangle_length_m;
  const double half_width = 0.5 * p_.avoidance.triangle_width_m;
  for (std::size_t i = 0; i < memory_.size(); ++i) {
    if (!memory_[i].hit) continue;
    const Vec2 q = memory_[i].position_ned_m.head<2>();
    const Vec2 d = q - position;
    if (d.dot(ahead) < -behind_m || d.squaredNorm() > (reach + behind_m) * (reach + behind_m)) continue;
    if (mission.distance_ahead_m(q, position, reach + behind_m) <= half_width) return true;
  }
  return false;
}

bool ReactiveGuidance::mission_clear_of_points(const Vec2& position, const PathManager& mission) const {
  const double reach = 1.25 * p_.avoidance.triangle_length_m;
  const double keep_m = kept_clear_m();
  for (std::size_t i = 0; i < memory_.size(); ++i) {
    if (!memory_[i].hit) continue;
    const Vec2 q = memory_[i].position_ned_m.head<2>();
    if ((q - position).squaredNorm() > reach * reach) continue;
    if (mission.distance_ahead_m(q, position, reach) <= keep_m) return false;
  }
  return true;
}

bool ReactiveGuidance::fly_side(const reactive::AvoidanceSide& side) {
  const Vec2 u = geometry::unit_from_heading(held_psi_d_rad_);
  const Vec2 beyond = side.end + 3.0 * p_.avoidance.triangle_length_m * u;
  avoidance_waypoints_.clear();
  avoidance_waypoints_.push_back({side.apex.x(), side.apex.y(), 0.0});
  avoidance_waypoints_.push_back({side.end.x(), side.end.y(), 0.0});
  avoidance_waypoints_.push_back({beyond.x(), beyond.y(), 0.0});
  // kappa 0 flies over the base corner, never inside it: the side's full offset is kept. Loaded
  // into the spare manager first, so that a failure leaves the path flown as it was; a side
  // too short for the corner is flown straight on instead.
  if (!spare_path_.load(avoidance_waypoints_, p_.avoidance.turn_radius_m, 0.0).empty()) {
    const Vec2 straight = side.end + 3.0 * p_.avoidance.triangle_length_m * (side.end - side.apex).normalized();
    avoidance_waypoints_.pop_back();
    avoidance_waypoints_.back() = {straight.x(), straight.y(), 0.0};
    if (!spare_path_.load(avoidance_waypoints_, p_.avoidance.turn_radius_m, 0.0).empty()) return false;
  }
  std::swap(avoidance_path_, spare_path_);
  escaping_ = false;
  flown_ = side;
  flown_point_ = point_of(side);
  beyond_ = geometry::horizontal(avoidance_waypoints_.back());
  return true;
}

Vec2 ReactiveGuidance::point_of(const reactive::AvoidanceSide& side) const {
  const Vec2 n = geometry::right_normal(geometry::unit_from_heading(planner_psi_d_rad_));
  return side.end - side.side * 0.5 * p_.avoidance.triangle_width_m * n;
}

bool ReactiveGuidance::continuation_clear(const reactive::AvoidanceSide& side) const {
  const Vec2 u = geometry::unit_from_heading(planner_psi_d_rad_);
  return !planner_.crosses_triangle(side.end, side.end + 3.0 * p_.avoidance.triangle_length_m * u, point_of(side));
}

Vec2 ReactiveGuidance::past_end(const reactive::AvoidanceSide& side) const {
  return side.end + (p_.avoidance.triangle_width_m + p_.resume_margin_m) * geometry::unit_from_heading(planner_psi_d_rad_);
}

bool ReactiveGuidance::map_clear(const reactive::AvoidanceSide& side, const Vec2& position, double altitude_m) const {
  if (!map_) return true;
  const Vec2 past = past_end(side);
  const world::AltitudeSpan level = world::AltitudeSpan::linear_from(altitude_m, altitude_m);
  // Buildings only: the altitude hold keeps the terrain (and constant height follows it). From
  // the aircraft to where it meets the side, along the side, and past its end.
  const double margin = p_.map_clearance_m;
  return !map_->segment_obstruction(geometry::Segment2{position, side.track_point}, level, margin, false) &&
         !map_->segment_obstruction(geometry::Segment2{side.apex, side.end}, level, margin, false) &&
         !map_->segment_obstruction(geometry::Segment2{side.end, past}, level, margin, false);
}

bool ReactiveGuidance::among_buildings(const Vec2& q, double altitude_m) const {
  if (!map_) return false;
  // Only buildings the aircraft cannot fly over (paper Fig. 12's low roofs are open ground):
  // a prism grown by w reaches w above its roof, so the point raised by w - map_clearance_m is
  // within w of exactly those whose roof stands above altitude_m - map_clearance_m. (The
  // world's queries keep their scratch space: nothing is allocated in the loop.)
  const double w = p_.avoidance.triangle_width_m;
  const double probe_m = altitude_m - p_.map_clearance_m + w;
  return map_->segment_obstruction(geometry::Segment2{q, q}, world::AltitudeSpan::linear_from(probe_m, probe_m), w, false)
      .has_value();
}

bool ReactiveGuidance::street_blocked(const Vec2& position, const Vec2& q, double altitude_m) const {
  if (!map_) return false;
  const Vec2 sight = q - position;
  if (sight.norm() < 1e-6) return false;
  const Vec2 u = sight.normalized();
  const Vec2 n = geometry::right_normal(u);
  const double half_width = 0.5 * p_.avoidance.triangle_width_m;
  const Vec2 apex = q - p_.avoidance.triangle_length_m * u;
  const world::AltitudeSpan level = world::AltitudeSpan::linear_from(altitude_m, altitude_m);
  for (const double sign : {-1.0, 1.0}) {
    // The side's apex, its base corner, and on past it as map_clear() asks of a side.
    const Vec2 end = q + sign * half_width * n;
    const Vec2 past = end + (p_.avoidance.triangle_width_m + p_.resume_margin_m) * u;
    if (!map_->segment_obstruction(geometry::Segment2{apex, end}, level, p_.map_clearance_m, false) &&
        !map_->segment_obstruction(geometry::Segment2{end, past}, level, p_.map_clearance_m, false))
      return false;
  }
  return true;
}

bool ReactiveGuidance::rejoin_clear(const Vec2& position, const PathManager& mission, double altitude_m,
                                     double course_rad) const {
  if (!map_ || mission.finished()) return true;
  // The follower meets a line it is d off within about d plus two turn radii of flight
  // (it turns in at up to chi_inf and out again): that point, or the path's end if sooner.
  Vec2 on_path, rejoin;
  if (!mission.point_ahead(position, 0.0, &on_path)) return true;
  const double reach_m = (on_path - position).norm() + 2.0 * p_.avoidance.turn_radius_m;
  if (!mission.point_ahead(position, reach_m, &rejoin)) rejoin = on_path;  // near its end: straight to it
  const world::AltitudeSpan level = world::AltitudeSpan::linear_from(altitude_m, altitude_m);
  if (map_->segment_obstruction(geometry::Segment2{position, rejoin}, level, p_.map_clearance_m, false)) return false;
  if (!std::isfinite(course_rad)) return true;
  // On the course flown, the way back is a turn at the turn radius towards that point, then
  // the tangent to it: heading away from a street's path the turn swings out a radius beyond
  // the straight line (the pop-up campaign's seed 2, --case 31:0.1:20: back into a corner block
  // after passing a tower at the city's edge).
  const std::optional<geometry::Arc2> turn = geometry::turn_towards(position, course_rad, p_.avoidance.turn_radius_m, rejoin);
  // Within the turn's circle (the point is nearer than a turn radius, so within a radius of the
  // mission's end or of a path the aircraft is almost on) no turn-then-tangent reaches it: the
  // straight line, checked above, is what is left to judge.
  if (!turn) return true;
  return !map_->arc_obstruction(*turn, level, p_.map_clearance_m, false) &&
         !map_->segment_obstruction(geometry::Segment2{turn->end(), rejoin}, level, p_.map_clearance_m, false);
}

bool ReactiveGuidance::free_at(const Vec2& q, double altitude_m) const {
  if (map_ && map_->clearance_m(Vec3(q.x(), q.y(), -altitude_m), escape_map_margin_m_) < escape_map_margin_m_) return false;
  const double r2 = escape_point_margin_m_ * escape_point_margin_m_;
  for (std::size_t i = 0; i < memory_.size(); ++i)
    if (memory_[i].hit && (memory_[i].position_ned_m.head<2>() - q).squaredNorm() < r2) return false;
  return true;
}

void ReactiveGuidance::set_free_margins(const Vec2& position, double altitude_m) {
  // Already inside a margin (beside a wall in a street, beside the obstacle): the way out need
  // not keep more than the aircraft has now.
  escape_map_margin_m_ = p_.map_clearance_m;
  if (map_) {
    const double here = map_->clearance_m(Vec3(position.x(), position.y(), -altitude_m), p_.map_clearance_m);
    escape_map_margin_m_ = std::clamp(here - 1.0, kFreeFloorM, std::max(p_.map_clearance_m, kFreeFloorM));
  }
  escape_point_margin_m_ = 0.5 * p_.avoidance.triangle_width_m;
  for (std::size_t i = 0; i < memory_.size(); ++i)
    if (memory_[i].hit)
      escape_point_margin_m_ =
          std::min(escape_point_margin_m_,
                   std::max((memory_[i].position_ned_m.head<2>() - position).norm() - 1.0, kFreeFloorM));
}

ReactiveGuidance::FreeWay ReactiveGuidance::longest_free_way(const Vec2& position, double course_rad,
                                                             double altitude_m) {
  set_free_margins(position, altitude_m);
  const double r = kEscapeCircleScale * p_.avoidance.turn_radius_m;
  const double horizon_m = scheduler_.params().laser.range_m;
  auto run = [&](double turn_rad, double length_m) {
    double s = kFreeSampleM;
    for (; s <= length_m; s += kFreeSampleM)
      if (!free_at(along_turn(position, course_rad, r, turn_rad, s), altitude_m)) return s - kFreeSampleM;
    return length_m;
  };
  FreeWay best;
  // An orbit over clear ground first: the aircraft can hold it until a replan is found.
  const double circle_m = 2.0 * geometry::kPi * r;
  for (const double sign : {1.0, -1.0}) {
    if (run(sign * 2.0 * geometry::kPi, circle_m) >= circle_m) {
      best.turn_rad = sign * 2.0 * geometry::kPi;
      best.free_m = std::numeric_limits<double>::infinity();
      best.orbit = true;
      return best;
    }
  }
  best.free_m = -1.0;
  // Else the turn that runs furthest clear, within the laser's range; the smallest turn of equals.
  for (double magnitude = 0.0; magnitude <= kEscapeMaxTurnRad + 1e-9; magnitude += kEscapeFanStepRad) {
    for (const double sign : {1.0, -1.0}) {
      if (magnitude == 0.0 && sign < 0.0) continue;
      const double free_m = run(sign * magnitude, horizon_m);
      if (free_m > best.free_m + 1e-9) {
        best.turn_rad = sign * magnitude;
        best.free_m = free_m;
      }
    }
  }
  return best;
}

bool ReactiveGuidance::fly_free_way(const Vec2& position, double course_rad, const FreeWay& way) {
  const double r = kEscapeCircleScale * p_.avoidance.turn_radius_m;
  const double horizon_m = scheduler_.params().laser.range_m;
  avoidance_waypoints_.clear();
  avoidance_waypoints_.push_back({position.x(), position.y(), 0.0});
  double heading = course_rad;
  if (std::abs(way.turn_rad) < 1e-9) {
    const Vec2 on = position + horizon_m * geometry::unit_from_heading(heading);
    avoidance_waypoints_.push_back({on.x(), on.y(), 0.0});
  } else {
    // The polygon round the arc's circle: its 30 deg corners, flown as fillets at the turn
    // radius, trace the arc.
    const double turn = way.orbit ? (way.turn_rad > 0.0 ? 1.0 : -1.0) * kOrbitLoops * 2.0 * geometry::kPi : way.turn_rad;
    const int corners = static_cast<int>(std::ceil(std::abs(turn) / kEscapeCornerRad - 1e-9));
    const double step = turn / corners;
    const double half_leg = r * std::tan(0.5 * std::abs(step));
    Vec2 vertex = position + (half_leg + 1.0) * geometry::unit_from_heading(heading);
    avoidance_waypoints_.push_back({vertex.x(), vertex.y(), 0.0});
    for (int i = 1; i < corners; ++i) {
      heading += step;
      vertex += 2.0 * half_leg * geometry::unit_from_heading(heading);
      avoidance_waypoints_.push_back({vertex.x(), vertex.y(), 0.0});
    }
    heading += step;
    const Vec2 out = vertex + horizon_m * geometry::unit_from_heading(heading);
    avoidance_waypoints_.push_back({out.x(), out.y(), 0.0});
  }
  if (!spare_path_.load(avoidance_waypoints_, p_.avoidance.turn_radius_m, 1.0).empty()) return false;
  std::swap(avoidance_path_, spare_path_);
  avoiding_ = true;
  escaping_ = true;
  return true;
}

double ReactiveGuidance::free_ahead_m(const Vec2& position, double altitude_m, double horizon_m) const {
  Vec2 q;
  for (double s = kFreeSampleM; s <= horizon_m; s += kFreeSampleM)
    if (!avoidance_path_.point_ahead(position, s, &q) || !free_at(q, altitude_m)) return s - kFreeSampleM;
  return horizon_m;
}

bool ReactiveGuidance::try_replan(const reactive::AircraftPose& pose, double course_rad, double altitude_m, double t_s,
                                  const ReplanRequest& plan, const PathManager& mission,
                                  ReactiveDecision::ReplanCause cause) {
  if (!replanner_ || t_s < next_replan_t_s_) return false;
  ReplanRequest request = plan;
  request.followed = avoiding_ ? &avoidance_path_ : &mission;
  request.position_ned_m = pose.position_ned_m;
  request.position_ned_m.z() = -altitude_m;
  request.course_rad = course_rad;
  // A constant-altitude mission left at 0 ("the start's altitude") is flown at its command.
  if (request.flight.mode == planning::AltitudeMode::kConstantAltitude && request.flight.altitude_m == 0.0)
    request.flight.altitude_m = altitude_m;
  // The new mission's first leg runs on (along the path followed, or the course) for the time
  // it takes to roll out of the present bank and more (Replanner).
  const double v = speed_over_ground_mps(pose);
  request.lead_m = v * (p_.replan.lead_s + std::abs(pose.roll_rad) / p_.replan.roll_rate_radps);
  request.deep_allowed = t_s >= next_deep_replan_t_s_;
  replan_ = replanner_->replan(request, memory_, &kept_hits_);
  ++replans_run_;
  replan_tried_ = true;
  replan_cause_ = cause;
  // Not again before the retry interval (ReplanParams: after a found one, and sooner after one
  // that found nothing).
  next_replan_t_s_ = t_s + p_.replan.retry_interval_s;
  const bool deep_found_nothing = replan_.deep && !replan_.found();
  // The path manager must take it (it allocates here, at the replan, not in the loop).
  if (replan_.found() &&
      !spare_mission_.load(replan_.waypoints, request.flight.turn_radius_m, request.flight.kappa, course_rad).empty()) {
    replan_.status = ReplanResult::Status::kNoPath;
    replan_.message = "the path manager cannot fly the replanned mission";
  }
  if (!replan_.found()) {
    next_replan_t_s_ = t_s + p_.replan.retry_failed_s;
    if (deep_found_nothing) next_deep_replan_t_s_ = t_s + p_.replan.deep_retry_failed_s;
    return false;
  }
  next_deep_replan_t_s_ = -std::numeric_limits<double>::infinity();
  new_mission_ = true;
  stop_probing();  // its columns stood on the mission left
  avoiding_ = false;
  escaping_ = false;
  blocked_said_ = false;
  return true;
}

const std::vector<Vec3>* ReactiveGuidance::take_new_mission() {
  if (!new_mission_) return nullptr;
  new_mission_ = false;
  return &replan_.waypoints;
}

const reactive::AvoidanceSide* ReactiveGuidance::choose(int sign, const Vec2& position, double altitude_m) const {
  // Ranked: clear of the map's buildings, then trackable in time (step 5), then with its
  // continuation clear of the triangles, then the cheapest (step 6).
  const reactive::AvoidanceSide* best = nullptr;
  int best_rank = 0;
  for (const reactive::AvoidanceSide& s : planner_.sides()) {
    if (s.crossed || (sign != 0 && s.side != sign)) continue;
    const int rank = (map_clear(s, position, altitude_m) ? 0 : 4) + (s.trackable ? 0 : 2) + (continuation_clear(s) ? 0 : 1);
    if (!best || rank < best_rank || (rank == best_rank && s.cost_m < best->cost_m)) {
      best = &s;
      best_rank = rank;
    }
  }
  return best;
}

bool ReactiveGuidance::escape(const reactive::AircraftPose& pose, double course_rad, double altitude_m, double t_s,
                              std::size_t considered, double at_least_m) {
  if (!p_.escape || !map_) return false;
  const Vec2 position = pose.position_ned_m.head<2>();
  const FreeWay way = longest_free_way(position, course_rad, altitude_m);
  if (way.free_m < at_least_m || !fly_free_way(position, course_rad, way)) return false;
  open_decision(ReactiveDecision::Kind::kEscape, position, course_rad, t_s, considered);
  decision_.escape_turn_rad = way.turn_rad;
  decision_.escape_free_m = way.free_m;
  decision_.escape_orbit = way.orbit;
  return true;
}

bool ReactiveGuidance::on_mission(const Vec2& position, const PathManager& mission) const {
  Vec2 on;
  return mission.finished() || !mission.point_ahead(position, 0.0, &on) || (on - position).norm() <= kOnMissionM;
}

double ReactiveGuidance::judged_altitude_m(const reactive::AircraftPose& pose, double altitude_cmd_m) const {
  if (!std::isfinite(climb_altitude_m_)) return altitude_cmd_m;
  return std::max(altitude_cmd_m, std::min(climb_altitude_m_, geometry::altitude_of(pose.position_ned_m)));
}

std::size_t ReactiveGuidance::column_at(const Vec2& q, const Vec2& along) const {
  const double keep_m = kept_clear_m();
  std::size_t found = columns_.size();
  for (std::size_t k = 0; k < columns_.size(); ++k)
    if (std::abs((q - columns_[k].position_ne_m).dot(along)) <= kColumnAlongM &&
        std::abs(geometry::cross2(along, q - columns_[k].position_ne_m)) <= keep_m &&
        (found == columns_.size() || columns_[k].t_s >= columns_[found].t_s))
      found = k;
  return found;
}

ReactiveGuidance::OverPath ReactiveGuidance::over_path(const reactive::AircraftPose& pose, const PathManager& mission,
                                                       double lag_s, double behind_m, double tolerance_m) const {
  OverPath out;
  if (mission.finished()) return out;
  const Vec2 position = pose.position_ned_m.head<2>();
  const Vec2 ahead = mission.tangent_at(position);
  const double horizon_m = scheduler_.params().laser.range_m + behind_m;
  const double keep_m = kept_clear_m();
  const double now_m = geometry::altitude_of(pose.position_ned_m);
  const double v = speed_over_ground_mps(pose);
  const double tan_climb = std::tan(std::max(p_.climb_angle_rad, 0.0));
  auto near_path = [&](const Vec2& q) {
    const Vec2 d = q - position;
    return d.dot(ahead) >= -behind_m && d.squaredNorm() <= horizon_m * horizon_m &&
           mission.distance_ahead_m(q, position, horizon_m) <= keep_m;
  };
  for (std::size_t i = 0; i < memory_.size(); ++i) {
    if (!memory_[i].hit || !near_path(memory_[i].position_ned_m.head<2>())) continue;
    ++out.points;
    const std::size_t k = column_at(memory_[i].position_ned_m.head<2>(), ahead);
    if (k < columns_.size() && columns_[k].clears >= kProbeClears && !columns_[k].too_high) {
      // A hit above the cap (a probe met nearer, a shot on the way up) says the cap is wrong.
      if (geometry::altitude_of(memory_[i].position_ned_m) <= columns_[k].top_below_m()) continue;
      out.too_high = true;
    }
    out.all_capped = false;
    out.too_high = out.too_high || (k < columns_.size() && columns_[k].too_high);
    out.nearest_uncapped_m = std::min(out.nearest_uncapped_m, (memory_[i].position_ned_m.head<2>() - position).norm());
  }
  // The tops by the columns, which outlive the points (the memory forgets them sooner than
  // probe_depth behind): the climb is held over the whole depth probed.
  for (const ProbeColumn& c : columns_) {
    if (!near_path(c.position_ne_m)) continue;
    if (c.too_high) {  // whether or not a stored point still falls in it
      out.too_high = true;
      out.all_capped = false;
      continue;
    }
    if (c.clears < kProbeClears) continue;
    ++out.columns;
    const double needed_m = c.top_below_m() + p_.map_clearance_m;
    out.needed_m = std::max(out.needed_m, needed_m);
    out.top_m = std::max(out.top_m, c.top_below_m());
    // Straight to the column is no longer than along the path to it: the reach is not overstated.
    // One reached already is over or behind: giving the climb up there would only descend onto it.
    const Vec2 d = c.position_ne_m - position;
    if (d.dot(ahead) <= 0.0) continue;
    const double run_m = std::max(d.norm() - v * lag_s, 0.0);
    if (now_m + run_m * tan_climb < needed_m - tolerance_m) out.in_reach = false;
  }
  return out;
}

bool ReactiveGuidance::probe_aim(const reactive::AircraftPose& pose, const PathManager& mission, reactive::ScanAim* aim) {
  pending_probe_.valid = false;
  if (!probing_ || !climbs_over() || mission.finished()) return false;
  probe_turn_ = !probe_turn_;
  if (!probe_turn_) return false;
  const Vec2 here = pose.position_ned_m.head<2>();
  const Vec2 ahead = mission.tangent_at(here);
  // Columns well behind are done with (the climb is held until its points are probe_depth behind).
  const double behind_m = probe_depth_m_ + scheduler_.params().behind_margin_m;
  columns_.erase(std::remove_if(columns_.begin(), columns_.end(),
                                [&](const ProbeColumn& c) { return (c.position_ne_m - here).dot(ahead) < -behind_m; }),
                 columns_.end());
  const double range_m = scheduler_.params().laser.range_m;
  const double keep_m = kept_clear_m();
  // The beam over a column this far off: map_clearance_m below the highest altitude the climb
  // reaches before it once the probes are done (or, under a climb over held, below its
  // altitude), so that a clear beam caps the top where that climb keeps the clearance.
  const double now_m = geometry::altitude_of(pose.position_ned_m);
  const double v = speed_over_ground_mps(pose);
  const double highest_m = climb_ceiling_m((std::isfinite(mission_altitude_m_) ? mission_altitude_m_ : now_m) + p_.max_climb_m);
  auto beam_m = [&](double distance_m) {
    if (std::isfinite(over_altitude_m_)) return over_altitude_m_ - p_.map_clearance_m;
    const double run_m = std::max(distance_m - v * (kClimbLagS + kProbeLeadS), 0.0);
    return std::min(now_m + run_m * std::tan(p_.climb_angle_rad), highest_m) - p_.map_clearance_m;
  };
  // The nearest point on the path whose column is not settled (no top found yet that a climb
  // in reach clears); none once one is too high (no climb over this obstacle: the shots go back
  // to the scans).
  std::size_t best = memory_.size();
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < memory_.size(); ++i) {
    if (!memory_[i].hit) continue;
    const Vec2 q = memory_[i].position_ned_m.head<2>();
    const Vec2 d = q - here;
    if (d.dot(ahead) <= 0.0 || d.squaredNorm() > range_m * range_m) continue;
    if (mission.distance_ahead_m(q, here, range_m) > keep_m) continue;
    const std::size_t k = column_at(q, ahead);
    if (k < columns_.size() && columns_[k].too_high) return false;
    // A beam can show clear only out to the laser's range: beyond it less the depth, not yet.
    if (d.norm() + probe_depth_m_ > range_m) continue;
    if (k < columns_.size() && columns_[k].clears >= kProbeClears && columns_[k].top_below_m() <= beam_m(d.norm())) continue;
    if (d.squaredNorm() < best_d2) {
      best = i;
      best_d2 = d.squaredNorm();
    }
  }
  if (best == memory_.size()) return false;
  const reactive::ScanPoint& point = memory_[best];
  // Probed over the mission path where it passes the point: the way the climb would fly.
  Vec2 q = point.position_ned_m.head<2>();
  if (Vec2 on; mission.point_ahead(here, (q - here).dot(ahead), &on)) q = on;
  std::size_t k = column_at(q, ahead);
  if (k == columns_.size()) {
    if (columns_.size() == p_.probe_columns) {
      // The one furthest behind, or with none behind the farthest ahead: the nearest columns
      // are the climb's.
      auto behind_first = [&](const ProbeColumn& c) {
        const double along = (c.position_ne_m - here).dot(ahead);
        return along < 0.0 ? along : -1e9 - along;
      };
      k = static_cast<std::size_t>(std::min_element(columns_.begin(), columns_.end(),
                                                    [&](const ProbeColumn& a, const ProbeColumn& b) {
                                                      return behind_first(a) < behind_first(b);
                                                    }) -
                                   columns_.begin());
      columns_[k] = ProbeColumn{};
    } else {
      columns_.emplace_back();  // within the capacity reserved: no allocation
    }
    columns_[k].position_ne_m = q;
    columns_[k].t_s = point.t_s;
  }
  q = columns_[k].position_ne_m;  // each probe of a column over the same place
  const double distance_m = std::max((q - here).norm(), 1.0);
  const double beam = beam_m(distance_m);
  if (beam <= geometry::altitude_of(point.position_ned_m) + 0.5) {
    columns_[k].too_high = true;  // no climb in reach clears even the point seen
    return false;
  }
  const Vec2 far = q + probe_depth_m_ / distance_m * (q - here);
  *aim = scheduler_.aim_probe(Vec3{far.x(), far.y(), -beam}, pose, memory_);
  pending_probe_ = {true, k, q};
  return true;
}

void ReactiveGuidance::probe_result(const reactive::AircraftPose& pose, const LaserReturn& laser) {
  if (pending_probe_.column >= columns_.size() ||
      (columns_[pending_probe_.column].position_ne_m - pending_probe_.point).squaredNorm() > 1e-6)
    return;  // the column was dropped meanwhile
  ProbeColumn& column = columns_[pending_probe_.column];
  const Vec3 origin = pose.position_ned_m;
  const Vec3 dir = geometry::beam_point_ned(origin, laser.fired, pose.roll_rad, pose.pitch_rad, pose.yaw_rad, 1.0) - origin;
  const double horizontal = dir.head<2>().norm();
  if (horizontal < 0.1) return;
  const Vec2 u = dir.head<2>() / horizontal;
  const Vec2 rel = pending_probe_.point - origin.head<2>();
  const double along_m = rel.dot(u);
  if (along_m <= 0.0 || std::abs(geometry::cross2(u, rel)) > kProbeAimM) return;  // aimed elsewhere
  const double needed_m = along_m + probe_depth_m_;
  const double clear_m = (laser.hit ? laser.range_m : scheduler_.params().laser.range_m) * horizontal;
  if (clear_m >= needed_m) {
    // The top is under the beam over the column's stretch of the path and its depth: the beam's
    // higher end there (the far one when it rises, the near one when it is aimed down from a
    // climb).
    const double rise_per_m = -dir.z() / horizontal;
    const double near_m = std::max(along_m - kColumnAlongM, 0.0);
    const double top_m = geometry::altitude_of(origin) + std::max(rise_per_m * near_m, rise_per_m * needed_m);
    // Any of the clear beams may be a dropout's: the top is taken to be under the highest of
    // the kProbeClears lowest (ProbeColumn).
    std::array<double, kProbeClears>& lowest = column.lowest_clear_m;
    double value = top_m;
    for (int j = 0; j < kProbeClears; ++j)
      if (value < lowest[j]) std::swap(value, lowest[j]);
    ++column.clears;
  } else if (laser.hit && clear_m >= along_m - kColumnAlongM) {
    column.too_high = true;  // met at the point or behind it, under the beam
  }
  // Met nearer: something else stands in the way; the column is probed again.
}

bool ReactiveGuidance::take_climb_over(const reactive::AircraftPose& pose, double course_rad, const PathManager& mission,
                                       double ceiling_m, double t_s) {
  if (!probing_ || std::isfinite(over_altitude_m_) || !climbs_over() || mission.finished()) return false;
  const OverPath over = over_path(pose, mission, kClimbLagS, 0.0, 0.0);
  if (over.points == 0) {
    stop_probing();  // nothing left on the path ahead
    return false;
  }
  const Vec2 position = pose.position_ned_m.head<2>();
  if (!over.all_capped || over.columns == 0 || !over.in_reach || !on_mission(position, mission)) return false;
  if (std::abs(geometry::wrap_pi(course_rad - geometry::heading_of(mission.tangent_at(position)))) > kClimbOverCourseRad)
    return false;
  const double highest_m = climb_ceiling_m(ceiling_m);
  if (over.needed_m > highest_m + 1e-9) return false;
  avoiding_ = false;
  escaping_ = false;
  over_altitude_m_ = climb_altitude_m_ = std::isfinite(climb_altitude_m_) ? std::max(over.needed_m, climb_altitude_m_) : over.needed_m;
  open_decision(ReactiveDecision::Kind::kClimb, position, course_rad, t_s, over.points);
  decision_.climb_altitude_m = over_altitude_m_;
  decision_.climb_over = true;
  decision_.probed_top_m = over.top_m;
  return true;
}

bool ReactiveGuidance::hold_climb_over(const reactive::AircraftPose& pose, const PathManager& mission, double ceiling_m) {
  const Vec2 position = pose.position_ned_m.head<2>();
  // 1 m of tolerance: the aircraft follows the ramp a little behind its command.
  const OverPath over = over_path(pose, mission, 0.0, probe_depth_m_, 1.0);
  const double highest_m = climb_ceiling_m(ceiling_m);
  // A point near the path not probed yet (another face of the obstacle, a new shot's) is left to
  // the probe while it is far enough for its probes and the rest of the climb.
  const double v = speed_over_ground_mps(pose);
  const double still_to_climb_m = std::max(over_altitude_m_ - geometry::altitude_of(pose.position_ned_m), 0.0);
  const bool time_to_probe = over.nearest_uncapped_m >= v * kProbeLeadS + still_to_climb_m / std::tan(p_.climb_angle_rad);
  if (over.columns > 0 && over.in_reach && over.needed_m <= highest_m + 1e-9 && !avoiding_ && !over.too_high &&
      time_to_probe && on_mission(position, mission)) {
    // Raised where a column found later (probed at the climb's altitude) is higher.
    over_altitude_m_ = climb_altitude_m_ = std::max(over_altitude_m_, over.needed_m);
    return true;
  }
  // Passed (its points probe_depth behind): back down to the mission's altitude. Else something
  // near the path that is not capped, or no longer in reach: the avoidance weighs every point
  // again, at the altitude climbed to, held as the climb over the map's buildings is (given up
  // once back on the mission with its way clear), not dropped over the roof.
  if (over.points == 0 && over.columns == 0) {
    end_climb();
    stop_probing();
  } else {
    over_altitude_m_ = std::numeric_limits<double>::quiet_NaN();
  }
  return false;
}

bool ReactiveGuidance::climb(const reactive::AircraftPose& pose, double course_rad, double altitude_m, double highest_m,
                             double t_s, int sign, const PathManager& mission, std::size_t considered) {
  if (!p_.escape || !map_ || !(p_.climb_angle_rad > 0.0)) return false;
  // The last resort reached: the probe looks for a way over the points ahead too.
  probing_ = probing_ || climbs_over();
  const Vec2 position = pose.position_ned_m.head<2>();
  const double now_m = geometry::altitude_of(pose.position_ned_m);
  const double ceiling_m = climb_ceiling_m(highest_m);
  const double v = speed_over_ground_mps(pose);
  const double tan_climb = std::tan(p_.climb_angle_rad);
  const double margin = p_.map_clearance_m;
  // How far the way onto the side and along it runs clear of the map's buildings at the present
  // altitude (buildings only, as map_clear(): the altitude hold keeps the terrain).
  const world::AltitudeSpan level = world::AltitudeSpan::linear_from(now_m, now_m);
  auto clear_run_m = [&](const reactive::AvoidanceSide& side) {
    const Vec2 corners[4] = {position, side.track_point, side.end, past_end(side)};
    double run_m = 0.0;
    for (int k = 0; k + 1 < 4; ++k) {
      const Vec2 leg = corners[k + 1] - corners[k];
      const double length = leg.norm();
      for (double s = 0.0; s < length; s += kFreeSampleM) {
        const double e = std::min(s + kFreeSampleM, length);
        const geometry::Segment2 piece{corners[k] + (s / length) * leg, corners[k] + (e / length) * leg};
        if (map_->segment_obstruction(piece, level, margin, false)) return run_m + s;
      }
      run_m += length;
    }
    return run_m;
  };
  for (double h = altitude_m + p_.climb_step_m; h <= ceiling_m + 1e-9; h += p_.climb_step_m) {
    const reactive::AvoidanceSide* side = sign != 0 ? choose(sign, position, h) : nullptr;
    if (!side || !map_clear(*side, position, h)) side = choose(0, position, h);
    if (!side || !map_clear(*side, position, h)) continue;
    if (h - now_m > std::max(clear_run_m(*side) - v * kClimbLagS, 0.0) * tan_climb) continue;  // out of reach
    // And the way back to the mission from past the side's end clear at that altitude too: the
    // climb is held until it is clear at the mission's own.
    if (!rejoin_clear(past_end(*side), mission, h, planner_psi_d_rad_)) continue;
    if (!fly_side(*side)) continue;
    avoiding_ = true;
    climb_altitude_m_ = h;
    open_decision(ReactiveDecision::Kind::kClimb, position, course_rad, t_s, considered);
    decision_.has_side = true;
    decision_.side = *side;
    decision_.side_map_clear = true;
    decision_.climb_altitude_m = h;
    return true;
  }
  return false;
}

void ReactiveGuidance::open_decision(ReactiveDecision::Kind kind, const Vec2& position, double course_rad, double t_s,
                                     std::size_t considered) {
  decision_ = {};
  decision_.kind = kind;
  decision_.t_s = t_s;
  decision_.position_ne_m = position;
  decision_.course_rad = course_rad;
  decision_.psi_d_rad = held_psi_d_rad_;
  decision_.points_considered = considered;
  if (replan_tried_) {
    decision_.replan_tried = true;
    decision_.replan_cause = replan_cause_;
    decision_.replan_status = replan_.status;
    decision_.replan_iterations = replan_.iterations;
    decision_.replan_deep = replan_.deep;
  }
  ++decisions_;
}

bool ReactiveGuidance::decide(const reactive::AircraftPose& pose, double course_rad, double psi_d_rad,
                              const PathManager& mission, double altitude_m, double t_s, const ReplanRequest* plan) {
  const bool fresh_hit = fresh_hit_;
  fresh_hit_ = false;
  replan_tried_ = false;
  if (!p_.avoid) return false;
  const Vec2 position = pose.position_ned_m.head<2>();
  // The climb held: everything is judged at the altitude climbed to so far (a new side taken
  // on the way up is checked from there, climb() included).
  const double mission_altitude_m = altitude_m;
  mission_altitude_m_ = altitude_m;
  altitude_m = judged_altitude_m(pose, altitude_m);
  auto note = [&](ReactiveDecision::Kind kind, const reactive::AvoidanceSide* side, std::size_t considered) {
    open_decision(kind, position, course_rad, t_s, considered);
    if (side) {
      decision_.has_side = true;
      decision_.side = *side;
      decision_.side_map_clear = map_clear(*side, position, altitude_m);
    }
    return true;
  };

  auto replan = [&](ReactiveDecision::ReplanCause cause) {
    return plan && try_replan(pose, course_rad, altitude_m, t_s, *plan, mission, cause);
  };

  if (mission.finished()) {
    // Past the last waypoint the mission's final orbit is flown, obstacles or not.
    end_climb();
    stop_probing();
    if (!avoiding_) return false;
    avoiding_ = false;
    escaping_ = false;
    return note(ReactiveDecision::Kind::kResume, nullptr, 0);
  }
  if (!avoiding_ && std::isfinite(climb_altitude_m_) && !std::isfinite(over_altitude_m_) && on_mission(position, mission) &&
      rejoin_clear(position, mission, mission_altitude_m) && !threat_ahead(position, mission.tangent_at(position), mission, 0.0)) {
    // Back on the mission, its way ahead clear at its own altitude: the climb is given up
    // (not in the turn back to it: descending in a steep bank stalled the aircraft).
    climb_altitude_m_ = std::numeric_limits<double>::quiet_NaN();
    altitude_m = mission_altitude_m;
  }
  const double ceiling_m = mission_altitude_m + p_.max_climb_m;
  // Over a pop-up whose top the probe found: the mission flown on at the climb's altitude while
  // nothing else near its path is in the way; else the avoidance as below.
  if (std::isfinite(over_altitude_m_) && hold_climb_over(pose, mission, ceiling_m)) return false;
  if (take_climb_over(pose, course_rad, mission, ceiling_m, t_s)) return true;
  if (!avoiding_) {
    // A street: replanned at first sight, up to the laser's range away, while there is room to
    // turn; the triangles would only see it from 1.25 triangle_length. A street is where the
    // obstacle stands among the map's buildings, or where neither triangle side clears them:
    // a side over a low roof that looked clear at first sight was often crossed later. Not on
    // open ground, where the triangles do better than a plan round the few points seen first
    // (docs/reactive.md, "Replanning in flight": the pop-up and Theorem V.1 campaigns).
    if (const Vec2& hit = last_hit_;
        fresh_hit && plan &&
        mission.distance_ahead_m(hit, position, scheduler_.params().laser.range_m) <= 0.5 * p_.avoidance.triangle_width_m &&
        (among_buildings(hit, altitude_m) || street_blocked(position, hit, altitude_m))) {
      if (replan(ReactiveDecision::ReplanCause::kStreet)) {
        gather();
        return note(ReactiveDecision::Kind::kReplan, nullptr, points_.size());
      }
      // No way round found at first sight (a replan run that found none, or no replanner): the
      // probe looks for one over, while the climb to it still fits before the obstacle. Not
      // while the replan waits for its retry: a way found a moment ago is being flown.
      if (!replanner_ || replan_tried_) probing_ = probing_ || climbs_over();
    }
    // Ahead along the mission path, not the course: rejoining it, the course swings toward the
    // path and the points just passed would be "ahead" of it again.
    if (!threat_ahead(position, mission.tangent_at(position), mission, 0.0)) {
      blocked_said_ = false;
      return false;
    }
    held_psi_d_rad_ = psi_d_rad;
    gather();
    const reactive::AvoidanceDecision d = planner_.plan(position, course_rad, psi_d_rad, points_.data(), points_.size());
    if (d.status == reactive::AvoidanceDecision::Status::kClear) return false;  // the threat lies behind the course
    planner_psi_d_rad_ = psi_d_rad;
    const reactive::AvoidanceSide* side = choose(0, position, altitude_m);
    const bool side_map_clear = side && map_clear(*side, position, altitude_m);
    // A side both clear of the map and trackable in time: the triangles can pass; else a replan.
    if (!(side_map_clear && side->trackable) && replan(ReactiveDecision::ReplanCause::kNoSide))
      return note(ReactiveDecision::Kind::kReplan, nullptr, d.points_considered);
    // A side into the map's buildings is not flown while a climb over them is within reach, nor
    // while a free way is left.
    if (!side_map_clear && (climb(pose, course_rad, altitude_m, ceiling_m, t_s, 0, mission, d.points_considered) ||
                            escape(pose, course_rad, altitude_m, t_s, d.points_considered, p_.avoidance.turn_radius_m)))
      return true;
    // Nor while the mission itself (planned clear of the map) keeps clear of every stored point:
    // inside the threat band but outside the clearance, it is a better way than a side into a
    // wall; the replan is tried again at the next return. Part of the last resort (escape).
    if (p_.escape && plan && !side_map_clear && mission_clear_of_points(position, mission)) return false;
    if (!side || !fly_side(*side)) {
      // Said once per approach: the decision is re-run at every return, and stays blocked.
      if (blocked_said_) return false;
      blocked_said_ = true;
      return note(ReactiveDecision::Kind::kBlocked, nullptr, d.points_considered);
    }
    avoiding_ = true;
    return note(side->trackable ? ReactiveDecision::Kind::kAvoid : ReactiveDecision::Kind::kUntrackable, side,
                d.points_considered);
  }

  // Avoiding: resume once the obstacles on the mission path are behind.
  const Vec2 u = geometry::unit_from_heading(held_psi_d_rad_);
  if (!threat_ahead(position, u, mission, p_.resume_margin_m)) {
    // Beside a street's obstacle the mission path can lie behind a block, or the turn back to
    // it swing into one: back to it by a replan then (from the side flown), else straight back
    // as the paper does.
    if (!rejoin_clear(position, mission, altitude_m, course_rad)) {
      if (replan(ReactiveDecision::ReplanCause::kRejoin)) {
        gather();
        return note(ReactiveDecision::Kind::kReplan, nullptr, points_.size());
      }
      // Part of the last resort: not straight back into a building while the path flown runs
      // free ahead; the replan is tried again at the next return.
      if (p_.escape && map_) {
        const double needed_m = 2.0 * p_.avoidance.turn_radius_m;
        set_free_margins(position, altitude_m);
        if (free_ahead_m(position, altitude_m, needed_m) >= needed_m) return false;
        gather();
        if (escape(pose, course_rad, altitude_m, t_s, points_.size(), p_.avoidance.turn_radius_m)) return true;
      }
    }
    avoiding_ = false;
    escaping_ = false;
    blocked_said_ = false;
    return note(ReactiveDecision::Kind::kResume, nullptr, 0);
  }
  if (escaping_) {
    // On the last resort's free way: out by the first replan found, or onto a new free way
    // when this one has less than two turn radii clear ahead: one a turn radius long, or where
    // none is, any that runs further clear than this one (flying on along it went into the
    // points it ran out at; docs/reactive.md, "The last resort").
    probing_ = probing_ || climbs_over();
    if (replan(ReactiveDecision::ReplanCause::kNoSide)) {
      gather();
      return note(ReactiveDecision::Kind::kReplan, nullptr, points_.size());
    }
    const double needed_m = 2.0 * p_.avoidance.turn_radius_m;
    // Measured with the margins a new way would be weighed with (longest_free_way sets them
    // here), or a way would look longer only for being measured more loosely.
    set_free_margins(position, altitude_m);
    const double free_now_m = free_ahead_m(position, altitude_m, needed_m);
    if (free_now_m >= needed_m) return false;
    gather();
    return escape(pose, course_rad, altitude_m, t_s, points_.size(),
                  std::min(p_.avoidance.turn_radius_m, free_now_m + kFreeSampleM));
  }
  gather();
  const reactive::AvoidanceDecision d = planner_.plan(position, course_rad, held_psi_d_rad_, points_.data(), points_.size());
  planner_psi_d_rad_ = held_psi_d_rad_;
  if (d.status == reactive::AvoidanceDecision::Status::kClear) return false;
  // Keep the side flown while no newly seen triangle crosses it (its own tracking point lies
  // beyond its end once the aircraft is on it, so step 5 says nothing about it).
  if (!planner_.crosses_triangle(flown_.apex, flown_.end, flown_point_) &&
      !planner_.crosses_triangle(flown_.end, beyond_, flown_point_))
    return false;
  // Beside the obstacle already, turning back across its front is worse than a late side of the
  // same sign: the other sign is taken only when every side of this one is crossed.
  const reactive::AvoidanceSide* side = choose(flown_.side, position, altitude_m);
  if (!side) side = choose(0, position, altitude_m);
  // Beside the obstacle a new side's tracking point lies beyond its end (step 5 says no), and on
  // open ground the paper's switch is right; a side into the map, none, or a late side with
  // mapped buildings within triangle_width (a street) asks for a replan.
  const bool street = map_ && map_->clearance_m(Vec3(position.x(), position.y(), -altitude_m),
                                                p_.avoidance.triangle_width_m) < p_.avoidance.triangle_width_m;
  const bool side_map_clear = side && map_clear(*side, position, altitude_m);
  if ((!side_map_clear || (!side->trackable && street)) && replan(ReactiveDecision::ReplanCause::kNoSide))
    return note(ReactiveDecision::Kind::kReplan, nullptr, d.points_considered);
  if (!side_map_clear &&
      (climb(pose, course_rad, altitude_m, ceiling_m, t_s, flown_.side, mission, d.points_considered) ||
       escape(pose, course_rad, altitude_m, t_s, d.points_considered, p_.avoidance.turn_radius_m)))
    return true;
  if (!side) {
    // Every side crossed (the paper's triangles always leave the outermost two; kept honest):
    // stay on the side flown, and say so once.
    if (blocked_said_) return false;
    blocked_said_ = true;
    return note(ReactiveDecision::Kind::kBlocked, nullptr, d.points_considered);
  }
  if ((side->apex - flown_.apex).norm() < 0.5 && (side->end - flown_.end).norm() < 0.5) return false;  // the same side
  if (!fly_side(*side)) return false;
  return note(ReactiveDecision::Kind::kSwitch, side, d.points_considered);
}

void ReactiveGuidance::advance(const Vec2& position_ne_m, double lead_m) {
  if (avoiding_) avoidance_path_.update(position_ne_m, lead_m);
}

}  // namespace mavoid::flight
