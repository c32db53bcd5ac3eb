#include "mavoid/ground/cockpit.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "mavoid/link/mav_enums.hpp"
#include "mavoid/planning/constraints.hpp"
#include "mavoid/planning/kappa.hpp"

namespace mavoid::ground {

using geometry::Vec2;
using geometry::Vec3;
using nlohmann::json;
namespace mav = link::mav;

std::string validate(const CockpitParams& p) {
  if (std::string why = link::validate(p.link); !why.empty()) return why;
  if (std::string why = planning::validate(p.planner); !why.empty()) return why;
  if (p.max_track_points < 10 || p.max_laser_points < 10) return "cockpit: max_track_points and max_laser_points must be at least 10";
  return {};
}

json terrain_view(const world::World& map, std::size_t max_posts_per_side) {
  const world::Terrain& terrain = map.terrain();
  if (terrain.is_flat()) return {{"type", "none"}, {"height_m", terrain.flat_height_m()}};
  max_posts_per_side = std::clamp<std::size_t>(max_posts_per_side, 2, 4097);
  const geometry::Box2& area = map.bounds().horizontal;
  const Vec2 size = area.max - area.min;
  const world::HeightGrid& g = terrain.grid();
  const double raster_step_m = std::min(std::abs(g.spacing_north_m), std::abs(g.spacing_east_m));
  const double step_m = std::max(size.maxCoeff() / static_cast<double>(max_posts_per_side - 1), raster_step_m);
  const auto posts = [&](double length_m) { return static_cast<std::size_t>(std::floor(length_m / step_m + 1e-9)) + 1; };
  const std::size_t rows = posts(size.x()), cols = posts(size.y());
  std::vector<double> heights;
  heights.reserve(rows * cols);
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < cols; ++c) {
      const Vec2 at{area.min.x() + static_cast<double>(r) * step_m, area.min.y() + static_cast<double>(c) * step_m};
      heights.push_back(std::round(terrain.height_at(at) * 100.0) / 100.0);  // centimetres are enough to draw
    }
  return {{"type", "grid"}, {"north_min_m", area.min.x()}, {"east_min_m", area.min.y()}, {"step_m", step_m}, {"rows", rows},
          {"cols", cols}, {"heights_m", std::move(heights)}, {"min_m", terrain.min_height_in(area)},
          {"max_m", terrain.max_height_in(area)}};
}

namespace {

// A vehicle this far from its mission's leg is taken as off the plan (a pop-up "ahead" is then
// dropped on its course): beyond a side's offset and a replan's start.
constexpr double kOnPlanM = 60.0;

// The page's fields, checked one by one: a number in [lo, hi], or the message that says which
// field and what is allowed.
struct Fields {
  const json& body;
  std::string error;
  std::optional<double> number(const char* key, double lo, double hi, bool required) {
    if (!body.contains(key)) {
      if (required && error.empty()) error = fmt::format("'{}' is missing (a number in [{}, {}])", key, lo, hi);
      return std::nullopt;
    }
    const json& v = body.at(key);
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < lo || v.get<double>() > hi) {
      if (error.empty()) error = fmt::format("'{}' must be a number in [{}, {}]", key, lo, hi);
      return std::nullopt;
    }
    return v.get<double>();
  }
  std::optional<Vec2> point(const char* key, const geometry::Box2& within, bool required) {
    if (!body.contains(key)) {
      if (required && error.empty()) error = fmt::format("'{}' is missing ([north, east] in metres)", key);
      return std::nullopt;
    }
    const json& v = body.at(key);
    const bool ok = v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number() &&
                    std::isfinite(v[0].get<double>()) && std::isfinite(v[1].get<double>());
    if (!ok) {
      if (error.empty()) error = fmt::format("'{}' must be [north, east], two numbers in metres", key);
      return std::nullopt;
    }
    const Vec2 p{v[0].get<double>(), v[1].get<double>()};
    if (!within.contains(p)) {
      if (error.empty())
        error = fmt::format("'{}' [{:.0f}, {:.0f}] is outside the map (north [{:.0f}, {:.0f}], east [{:.0f}, {:.0f}])", key,
                            p.x(), p.y(), within.min.x(), within.max.x(), within.min.y(), within.max.y());
      return std::nullopt;
    }
    return p;
  }
  // Fields other than these are refused: a misspelt one would otherwise be silently ignored.
  bool only(std::initializer_list<const char*> keys) {
    for (const auto& item : body.items()) {
      const std::string& key = item.key();
      if (std::none_of(keys.begin(), keys.end(), [&](const char* a) { return key == a; })) {
        if (error.empty()) error = fmt::format("'{}' is not a field of this request", key);
        return false;
      }
    }
    return true;
  }
};

json fail(const std::string& why) { return {{"ok", false}, {"error", why}}; }

json vec3_json(const Vec3& ned) { return json::array({ned.x(), ned.y(), -ned.z()}); }  // north, east, altitude up

const char* mode_name(std::uint32_t custom_mode) {
  switch (custom_mode) {
    case 0: return "auto";
    case 1: return "loiter";
    case 2: return "return";
    default: return "other";
  }
}

}  // namespace

Cockpit::Cockpit(const world::World& map, const world::LocalFrame& frame, const CockpitParams& params)
    : map_(map), frame_(frame), p_(params), link_(params.link) {
  link_.on_message = [this](const link::Message& m) { on_message(m); };
}

void Cockpit::emit(json event) {
  if (on_event) on_event(event);
}

double Cockpit::home_alt_amsl_m() const {
  const auto& home = link_.vehicle().home;
  return home ? home->altitude * 1e-3 : frame_.origin().alt_m;
}

std::optional<Vec3> Cockpit::vehicle_ned() const {
  const auto& pos = link_.vehicle().position;
  if (!pos) return std::nullopt;
  return frame_.to_ned(pos->lat * 1e-7, pos->lon * 1e-7, pos->alt * 1e-3);
}

void Cockpit::receive(const link::Frame& frame, double now_s) {
  now_s_ = now_s;
  link_.receive(frame, now_s);
}

void Cockpit::tick(double now_s) {
  now_s_ = now_s;
  link_.tick(now_s);
  for (const link::CommandOutcome& o : link_.take_command_outcomes()) {
    emit({{"type", "command"}, {"command", o.command},
          {"result", o.result ? json(*o.result) : json(nullptr)},
          {"accepted", o.result && *o.result == mav::kResultAccepted}});
  }
  const auto transfer = link_.transfer();
  if (transfer != last_transfer_ && (transfer == link::GroundLink::Transfer::kDone || transfer == link::GroundLink::Transfer::kFailed)) {
    json e{{"type", "mission"}, {"ok", transfer == link::GroundLink::Transfer::kDone}, {"error", link_.transfer_failure()}};
    if (!link_.downloaded().empty()) {
      json items = json::array();
      for (const link::MissionItemInt& it : link_.downloaded()) {
        const double alt_amsl = it.frame == mav::kFrameGlobalInt || it.frame == mav::kFrameGlobal ? it.z : home_alt_amsl_m() + it.z;
        items.push_back(vec3_json(frame_.to_ned(it.x * 1e-7, it.y * 1e-7, alt_amsl)));
      }
      e["downloaded"] = items;
    }
    emit(e);
  }
  last_transfer_ = transfer;
}

void Cockpit::on_message(const link::Message& message) {
  std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, link::GlobalPositionInt>) {
          ++positions_heard_;
          if (const auto p = vehicle_ned()) {
            track_.push_back(*p);
            if (track_.size() > p_.max_track_points) track_.pop_front();
          }
        } else if constexpr (std::is_same_v<M, link::MavoidLaserPoint>) {
          const Vec3 p(m.x, m.y, m.z);
          points_.push_back(p);
          if (points_.size() > p_.max_laser_points) points_.pop_front();
          emit({{"type", "point"}, {"at", vec3_json(p)}, {"stored", m.stored}});
        } else if constexpr (std::is_same_v<M, link::DistanceSensor>) {
          const auto from = vehicle_ned();
          const auto& att = link_.vehicle().attitude;
          if (!from || !att) return;
          // The quaternion turns the body x axis onto the beam; the attitude, the body into NED.
          const Eigen::Quaterniond q(m.quaternion[0], m.quaternion[1], m.quaternion[2], m.quaternion[3]);
          if (!(std::abs(q.norm() - 1.0) < 1e-3)) return;
          const Eigen::Matrix3d body_to_ned = (Eigen::AngleAxisd(att->yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(att->pitch, Vec3::UnitY()) *
                                               Eigen::AngleAxisd(att->roll, Vec3::UnitX()))
                                                  .toRotationMatrix();
          const Vec3 direction = body_to_ned * (q.normalized().toRotationMatrix() * Vec3::UnitX());
          const bool hit = m.signal_quality != 1 && m.current_distance < m.max_distance;
          const double range_m = (hit ? m.current_distance : m.max_distance) * 0.01;
          emit({{"type", "beam"}, {"from", vec3_json(*from)}, {"to", vec3_json(*from + range_m * direction)}, {"hit", hit}});
        } else if constexpr (std::is_same_v<M, link::MavoidDecision>) {
          static constexpr const char* kKinds[] = {"avoid", "switch", "resume", "untrackable", "blocked", "replan", "escape", "climb"};
          decision_ = {{"type", "decision"}, {"decision", m.decision}, {"kind", m.kind < std::size(kKinds) ? kKinds[m.kind] : "other"},
                       {"at", json::array({m.x, m.y})}, {"course_rad", m.course}, {"desired_course_rad", m.desired_course},
                       {"points_considered", m.points_considered}, {"sides_weighed", m.sides},
                       {"chosen", m.chosen == link::kNoSideChosen ? json(nullptr) : json(m.chosen)},
                       {"side_map_clear", m.side_map_clear != 0}, {"sides", json::array()}};
          // The decision is two-dimensional; the page draws it at the altitude flown then.
          if (const auto here = vehicle_ned()) decision_["alt_m"] = -here->z();
          if (m.sides == 0) {
            last_decision_ = decision_;
            emit(decision_);
          }
        } else if constexpr (std::is_same_v<M, link::MavoidSide>) {
          if (decision_.is_null() || decision_["decision"] != m.decision) return;
          json& sides = decision_["sides"];
          if (sides.size() >= p_.max_sides) return;
          sides.push_back({{"apex", json::array({m.apex_x, m.apex_y})}, {"end", json::array({m.end_x, m.end_y})},
                           {"track", json::array({m.track_x, m.track_y})}, {"cost_m", m.cost}, {"side", m.side},
                           {"crossed", (m.flags & link::kSideCrossed) != 0}, {"trackable", (m.flags & link::kSideTrackable) != 0},
                           {"chosen", (m.flags & link::kSideChosen) != 0}});
          if (sides.size() == decision_["sides_weighed"].get<std::size_t>()) {
            last_decision_ = decision_;
            emit(decision_);
          }
        } else if constexpr (std::is_same_v<M, link::Statustext>) {
          if (!link_.vehicle().texts.empty())
            emit({{"type", "text"}, {"severity", m.severity}, {"id", m.id}, {"text", link_.vehicle().texts.back()}});
        }
      },
      message);
}

json Cockpit::state(double now_s) const {
  const link::VehicleView& v = link_.vehicle();
  const auto age = link_.link_age_s(now_s);
  json s{{"t", now_s},
         {"link", {{"heard", v.id.has_value()}, {"lost", link_.link_lost(now_s)}, {"age_s", age ? json(*age) : json(nullptr)},
                   {"frames_from_others", link_.frames_from_others()}}}};
  if (!v.id) {
    s["vehicle"] = nullptr;
    return s;
  }
  json veh{{"system_id", v.id->system_id}, {"mavoid", v.mavoid.has_value()}, {"simulated", v.mavoid && v.mavoid->simulated != 0}};
  if (v.heartbeat) {
    veh["mode"] = mode_name(v.heartbeat->custom_mode);
    veh["armed"] = (v.heartbeat->base_mode & mav::kModeFlagSafetyArmed) != 0;
    veh["system_status"] = v.heartbeat->system_status;
  }
  if (const auto p = vehicle_ned()) {
    veh["position"] = vec3_json(*p);
    veh["lat_lon"] = json::array({v.position->lat * 1e-7, v.position->lon * 1e-7});
    veh["altitude_amsl_m"] = v.position->alt * 1e-3;
    veh["relative_altitude_m"] = v.position->relative_alt * 1e-3;
    veh["velocity_ned_mps"] = json::array({v.position->vx * 0.01, v.position->vy * 0.01, v.position->vz * 0.01});
  }
  if (v.attitude) veh["attitude_rad"] = {{"roll", v.attitude->roll}, {"pitch", v.attitude->pitch}, {"yaw", v.attitude->yaw}};
  if (v.hud)
    veh["hud"] = {{"airspeed_mps", v.hud->airspeed}, {"groundspeed_mps", v.hud->groundspeed}, {"heading_deg", v.hud->heading},
                  {"climb_mps", v.hud->climb}, {"throttle_pct", v.hud->throttle}};
  if (v.mission_current)
    veh["mission"] = {{"item", v.mission_current->seq},
                      {"items", v.mission_current->total == 65535 ? json(nullptr) : json(v.mission_current->total)}};
  if (v.home) veh["home"] = vec3_json(frame_.to_ned(v.home->latitude * 1e-7, v.home->longitude * 1e-7, v.home->altitude * 1e-3));
  s["vehicle"] = veh;
  return s;
}

json Cockpit::history() const {
  json track = json::array(), points = json::array(), plan = json::array(), trajectory = json::array();
  for (const Vec3& p : track_) track.push_back(vec3_json(p));
  for (const Vec3& p : points_) points.push_back(vec3_json(p));
  for (const Vec3& p : plan_) plan.push_back(vec3_json(p));
  for (const Vec2& p : plan_trajectory_) trajectory.push_back(json::array({p.x(), p.y()}));
  return {{"track", track}, {"points", points}, {"plan", plan}, {"trajectory", trajectory},
          {"decision", last_decision_.is_null() ? json(nullptr) : last_decision_}};
}

json Cockpit::command(std::uint16_t cmd, const std::array<float, 7>& params, double now_s, const char* what) {
  if (std::string why = link_.send_command(cmd, params, now_s); !why.empty()) return fail(std::string(what) + ": " + why);
  return {{"ok", true}, {"sent", what}, {"command", cmd}};
}

json Cockpit::make_plan(const json& body) {
  Fields f{body, {}};
  if (!f.only({"op", "start", "goal", "via", "altitude_m"})) return fail(f.error);
  const geometry::Box2& area = map_.bounds().horizontal;
  std::optional<Vec2> start = f.point("start", area, false);
  const std::optional<Vec2> goal = f.point("goal", area, true);
  const std::optional<double> altitude = f.number("altitude_m", map_.bounds().min_alt_m, map_.bounds().max_alt_m, false);
  // Waypoints clicked on the page, flown through in order before the goal: each leg planned
  // in turn, leaving each waypoint on the course the leg before arrived on.
  std::vector<Vec2> via;
  if (body.contains("via")) {
    const json& v = body.at("via");
    if (!v.is_array() || v.size() > kMaxVia) {
      if (f.error.empty()) f.error = fmt::format("'via' must be a list of at most {} points [north, east]", kMaxVia);
    } else {
      for (std::size_t i = 0; i < v.size() && f.error.empty(); ++i) {
        const std::string key = fmt::format("via[{}]", i);
        const json one{{key, v[i]}};
        Fields each{one, {}};
        if (const auto p = each.point(key.c_str(), area, true)) via.push_back(*p);
        f.error = each.error;
      }
    }
  }
  if (!f.error.empty()) return fail(f.error);
  const auto here = vehicle_ned();
  if (!start) {
    if (!here) return fail("'start' is missing, and no vehicle position is known to start from");
    start = here->head<2>();
  }
  const double alt_m = altitude ? *altitude : here ? -here->z() : p_.planner.flight.altitude_m;
  planning::PlannerParams params = p_.planner;
  if (here && !body.contains("start")) {
    // From the aircraft: its course is the path's first heading.
    const auto& pos = *link_.vehicle().position;
    if (std::hypot(pos.vx, pos.vy) > 100.0) params.flight.start_heading_rad = std::atan2(pos.vy, pos.vx);
  }
  std::vector<Vec2> stops = via;
  stops.push_back(*goal);
  // One budget for the whole plan, however many legs: the planner runs under the server's
  // lock, and the link waits meanwhile. Each leg takes what the legs before it left. A join
  // that breaks a rule (a leg's last segment too short for the corner there) is tried again
  // with the next draws of the same generator, while budget is left.
  geometry::Rng rng(p_.planner_seed);
  const std::size_t budget = p_.planner.max_iterations;
  std::size_t used = 0;
  planning::PlanResult r;
  json failure;
  constexpr int kJoinAttempts = 3;
  for (int attempt = 0; attempt < kJoinAttempts; ++attempt) {
    planning::PlannerParams leg_params = params;
    Vec3 from(start->x(), start->y(), -alt_m);
    failure = nullptr;
    r = {};
    for (std::size_t leg = 0; leg < stops.size() && failure.is_null(); ++leg) {
      leg_params.max_iterations = budget - used;
      planning::PlanResult piece;
      if (leg_params.max_iterations > 0)
        piece = planning::plan_path(map_, from, Vec3(stops[leg].x(), stops[leg].y(), -alt_m), leg_params, rng);
      used += piece.iterations;
      if (!piece.found()) {
        const std::string why = leg_params.max_iterations == 0 ? "the planner's budget was spent on the legs before"
                                : piece.message.empty()        ? planning::to_string(piece.status)
                                                               : piece.message;
        failure = {{"ok", false}, {"status", planning::to_string(piece.status)}, {"message", piece.message}};
        failure["error"] = stops.size() == 1 ? why
                           : leg + 1 < stops.size()
                               ? fmt::format("leg {} (to waypoint {} [{:.0f}, {:.0f}]): {}", leg + 1, leg + 1, stops[leg].x(),
                                             stops[leg].y(), why)
                               : fmt::format("leg {} (to the goal): {}", leg + 1, why);
        break;
      }
      if (leg == 0) {
        r = std::move(piece);
      } else {
        r.waypoints.insert(r.waypoints.end(), piece.waypoints.begin() + 1, piece.waypoints.end());
        r.length_m += piece.length_m;
      }
      const std::size_t n = r.waypoints.size();
      from = r.waypoints.back();
      const Vec2 arrival = (r.waypoints[n - 1] - r.waypoints[n - 2]).head<2>();
      leg_params.flight.start_heading_rad = std::atan2(arrival.y(), arrival.x());
    }
    r.iterations = used;
    if (!failure.is_null()) return failure;  // a leg with no way: another draw is no likelier to find one
    if (stops.size() == 1) break;
    // Each leg kept the rules on its own; the joins are checked as one path.
    const auto v = planning::PathRules(map_, r.flight).check(r.waypoints);
    if (!v) break;
    if (attempt + 1 == kJoinAttempts || used >= budget)
      return fail(fmt::format("the legs joined at the waypoints break a rule ({} tries): {}", attempt + 1, v->message));
  }
  json out{{"ok", true}, {"status", planning::to_string(r.status)}, {"message", r.message}};
  plan_ = r.waypoints;
  plan_trajectory_.clear();
  for (const planning::FlownPiece& piece : planning::flown_path(r.waypoints, r.flight.turn_radius_m, r.flight.kappa)) {
    const int samples = piece.is_arc ? std::max(2, static_cast<int>(piece.length_m() / 5.0)) : 1;
    for (int i = 0; i < samples; ++i) {
      const double s = static_cast<double>(i) / samples;
      plan_trajectory_.push_back(piece.is_arc ? piece.arc.at(s) : piece.segment.at(s));
    }
  }
  if (!r.waypoints.empty()) plan_trajectory_.push_back(r.waypoints.back().head<2>());
  json waypoints = json::array(), trajectory = json::array();
  for (const Vec3& p : plan_) waypoints.push_back(vec3_json(p));
  for (const Vec2& p : plan_trajectory_) trajectory.push_back(json::array({p.x(), p.y()}));
  out["waypoints"] = waypoints;
  out["trajectory"] = trajectory;
  out["length_m"] = r.length_m;
  out["iterations"] = r.iterations;
  emit({{"type", "plan"}, {"waypoints", waypoints}, {"trajectory", trajectory}});
  return out;
}

json Cockpit::request(const json& body, double now_s) {
  now_s_ = now_s;
  if (!body.is_object() || !body.contains("op") || !body.at("op").is_string())
    return fail("a request is a JSON object with an 'op': plan, upload, download, start, pause, resume, loiter, auto, home or popup");
  const std::string op = body.at("op").get<std::string>();
  Fields f{body, {}};
  if (op == "plan") return make_plan(body);
  if (op == "popup") {
    if (!f.only({"op", "at", "ahead_m", "size_m", "height_m"})) return fail(f.error);
    const auto at = f.point("at", map_.bounds().horizontal, false);
    const auto ahead = f.number("ahead_m", 20.0, 2000.0, false);
    const double size = f.number("size_m", 1.0, 500.0, false).value_or(20.0);
    const double height = f.number("height_m", 1.0, 2000.0, false).value_or(80.0);
    if (!f.error.empty()) return fail(f.error);
    if (at.has_value() == ahead.has_value()) return fail("give one of 'at' ([north, east]) and 'ahead_m' (metres ahead of the aircraft)");
    Vec2 centre = at.value_or(Vec2::Zero());
    if (ahead) {
      const auto here = vehicle_ned();
      const auto& pos = link_.vehicle().position;
      if (!here || !pos) return fail("no vehicle position is known to put the pop-up ahead of");
      // Along the plan the vehicle flies, when it is on it: dropped ahead on the course in a
      // turn, the pop-up stood off the path, or where the path turned onto it late. The plan
      // uploaded last, while the vehicle's mission has its items (not one planned since, nor
      // another station's).
      std::optional<Vec2> on_plan;
      if (const auto& current = link_.vehicle().mission_current;
          current && uploaded_plan_.size() >= 2 && current->total + 1u == uploaded_plan_.size()) {
        std::vector<Vec2> legs;
        for (const Vec3& p : uploaded_plan_) legs.push_back(p.head<2>());
        on_plan = geometry::point_ahead_on_polyline(legs, current->seq, here->head<2>(), *ahead, kOnPlanM);
      }
      const double course = std::hypot(pos->vx, pos->vy) > 100.0 ? std::atan2(pos->vy, pos->vx) : pos->hdg * 0.01 * M_PI / 180.0;
      centre = on_plan.value_or(Vec2(here->head<2>() + *ahead * geometry::unit_from_heading(course)));
    }
    json out = command(link::kMavCmdMavoidAddPopup,
                       {static_cast<float>(centre.x()), static_cast<float>(centre.y()), static_cast<float>(size),
                        static_cast<float>(size), static_cast<float>(height), 0, 0},
                       now_s, "pop-up");
    if (out["ok"]) out["at"] = json::array({centre.x(), centre.y()});
    return out;
  }
  if (!f.only({"op"})) return fail(f.error);
  if (op == "upload") {
    if (plan_.size() < 2) return fail("no plan to upload: plan one first");
    // Item 0 is the first waypoint after the start (the vehicle flies from where it is).
    std::vector<link::MissionItemInt> items;
    const double home_alt = home_alt_amsl_m();
    for (std::size_t i = 1; i < plan_.size(); ++i) {
      const world::Geodetic g = frame_.to_geodetic(plan_[i]);
      link::MissionItemInt it;
      it.x = static_cast<std::int32_t>(std::lround(g.lat_deg * 1e7));
      it.y = static_cast<std::int32_t>(std::lround(g.lon_deg * 1e7));
      it.z = static_cast<float>(g.alt_m - home_alt);
      it.command = mav::kCmdNavWaypoint;
      it.frame = mav::kFrameGlobalRelativeAltInt;
      it.autocontinue = 1;
      items.push_back(it);
    }
    if (std::string why = link_.upload_mission(items, now_s); !why.empty()) return fail("upload: " + why);
    uploaded_plan_ = plan_;
    return {{"ok", true}, {"sent", "upload"}, {"items", items.size()}};
  }
  if (op == "download") {
    if (std::string why = link_.download_mission(now_s); !why.empty()) return fail("download: " + why);
    return {{"ok", true}, {"sent", "download"}};
  }
  if (op == "start") return command(mav::kCmdMissionStart, {0, 0, 0, 0, 0, 0, 0}, now_s, "start");
  if (op == "pause") return command(mav::kCmdDoPauseContinue, {0, 0, 0, 0, 0, 0, 0}, now_s, "pause");
  if (op == "resume") return command(mav::kCmdDoPauseContinue, {1, 0, 0, 0, 0, 0, 0}, now_s, "resume");
  if (op == "loiter") return command(mav::kCmdDoSetMode, {1, 1, 0, 0, 0, 0, 0}, now_s, "loiter");
  if (op == "auto") return command(mav::kCmdDoSetMode, {1, 0, 0, 0, 0, 0, 0}, now_s, "auto");
  if (op == "home") return command(mav::kCmdNavReturnToLaunch, {0, 0, 0, 0, 0, 0, 0}, now_s, "home");
  return fail("'op' " + op + " is none of plan, upload, download, start, pause, resume, loiter, auto, home, popup");
}

}  // namespace mavoid::ground
