#include "mavoid/io/path_export.hpp"
#include "mavoid/planning/terrain_legs.hpp"
#include "mavoid/io/input_file.hpp"

#include <fstream>
#include <sstream>

#include <cmath>

#include <fmt/format.h>

namespace mavoid::io {

namespace {

using ojson = nlohmann::ordered_json;
using geometry::Vec3;

// Messages and extra fields may carry bytes that are not UTF-8 (file names); replacing them
// keeps dump() from throwing.
std::string dump(const ojson& j, int indent) { return j.dump(indent, ' ', false, ojson::error_handler_t::replace); }

ojson point_json(const Vec3& ned) {
  return {{"north_m", ned.x()}, {"east_m", ned.y()}, {"alt_m", geometry::altitude_of(ned)}};
}

ojson points_json(const std::vector<Vec3>& pts) {
  ojson a = ojson::array();
  for (const Vec3& p : pts) a.push_back(point_json(p));
  return a;
}

void add_flight(ojson& o, const planning::FlightConstraints& c) {
  o["mode"] = planning::to_string(c.mode);
  o["turn_radius_m"] = c.turn_radius_m;
  o["kappa"] = c.kappa;
  o["max_turn_rad"] = c.max_turn_rad;
  o["max_climb_rad"] = c.max_climb_rad;
  o["max_descent_rad"] = c.max_descent_rad;
  o["clearance_m"] = c.clearance_m;
  o["altitude_m"] = c.altitude_m;
  o["height_agl_m"] = c.height_agl_m;
  o["start_heading_rad"] = c.has_start_heading() ? ojson(c.start_heading_rad) : ojson(nullptr);
}

// Coordinates for KML: lon,lat,alt with 1e-9 deg (0.1 mm) and millimetre resolution.
std::string kml_coord(const world::Geodetic& g, double alt_m) {
  return fmt::format("{:.9f},{:.9f},{:.3f}", g.lon_deg, g.lat_deg, alt_m);
}

}  // namespace

const char* status_name(planning::PlanStatus status) {
  switch (status) {
    case planning::PlanStatus::kFound: return "found";
    case planning::PlanStatus::kNoPathWithinBudget: return "no-path-within-budget";
    case planning::PlanStatus::kStartInvalid: return "start-invalid";
    case planning::PlanStatus::kGoalInvalid: return "goal-invalid";
    case planning::PlanStatus::kInvalidParameters: return "invalid-parameters";
  }
  return "unknown";
}

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 §2.2 allows only tab, newline and carriage return below 0x20.
        if (static_cast<unsigned char>(ch) < 0x20 && ch != '\t' && ch != '\n' && ch != '\r') {
          out += '?';
        } else {
          out += ch;
        }
    }
  }
  return out;
}

std::string path_json(const planning::PlanResult& r, const planning::PlannerParams& params,
                      const nlohmann::json& extra) {
  try {
    ojson j;
    j["status"] = status_name(r.status);
    j["message"] = r.message;
    j["waypoints"] = points_json(r.waypoints);
    j["raw_waypoints"] = points_json(r.raw_waypoints);
    j["start"] = point_json(r.start);
    j["goal"] = point_json(r.goal);
    ojson p;
    p["step_m"] = params.step_m;
    p["goal_bias"] = params.goal_bias;
    p["max_iterations"] = params.max_iterations;
    p["anytime"] = params.anytime;
    p["smooth"] = params.smooth;
    add_flight(p, params.flight);
    j["parameters"] = std::move(p);
    ojson used;
    add_flight(used, r.flight);
    j["flight_used"] = std::move(used);
    j["tree_size"] = r.tree.size();
    j["iterations"] = r.iterations;
    j["first_path_iteration"] = r.first_path_iteration;
    j["paths_found"] = r.paths_found;
    j["length_m"] = r.length_m;
    j["waypoints_before_smoothing"] = r.raw_waypoints.size();
    j["waypoints_after_smoothing"] = r.waypoints.size();
    if (extra.is_object()) {
      for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = ojson(it.value());
    } else if (!extra.is_null()) {
      j["extra"] = ojson(extra);
    }
    return dump(j, 2) + "\n";
  } catch (const std::exception&) {
    return {};
  }
}

std::string waypoint_out_of_range(double north_m, double east_m, double alt_m) {
  if (!(std::abs(north_m) <= kMaxWaypointOffsetM && std::abs(east_m) <= kMaxWaypointOffsetM))
    return fmt::format("north {:g} m, east {:g} m is out of range: |N| and |E| at most {:g} m", north_m, east_m,
                       kMaxWaypointOffsetM);
  if (!(alt_m >= kMinWaypointAltM && alt_m <= kMaxWaypointAltM))
    return fmt::format("altitude {:g} m is out of range [{:g}, {:g}] m", alt_m, kMinWaypointAltM, kMaxWaypointAltM);
  return "";
}

PathRead parse_path_json(const std::string& text, const std::string& label) {
  PathRead out;
  auto fail = [&](const std::string& what) {
    out = {};
    out.error = label + ": " + what;
    return out;
  };
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return fail("not a JSON object (expected path.json as mavoid plan writes it)");
  if (j.contains("status") && j["status"] != "found")
    return fail(fmt::format("status: the plan found no path ({})", j["status"].dump()));
  if (!j.contains("waypoints") || !j["waypoints"].is_array()) return fail("waypoints: missing or not an array");
  if (j.contains("origin")) {
    // Not used to fly (the world's origin is), but a wrong one is a sign of a damaged file.
    const auto& o = j["origin"];
    auto angle = [&](const char* key, double limit) {
      return o.is_object() && o.contains(key) && o[key].is_number() && std::abs(o[key].get<double>()) <= limit;
    };
    if (!angle("lat_deg", 90.0) || !angle("lon_deg", 180.0))
      return fail(fmt::format("origin: expected lat_deg in [-90, 90] and lon_deg in [-180, 180], got {}", o.dump()));
  }
  std::size_t i = 0;
  for (const auto& w : j["waypoints"]) {
    for (const char* key : {"north_m", "east_m", "alt_m"}) {
      if (!w.is_object() || !w.contains(key) || !w[key].is_number() || !std::isfinite(w[key].get<double>()))
        return fail(fmt::format("waypoints[{}].{}: expected a finite number", i, key));
    }
    const double n = w["north_m"].get<double>(), e = w["east_m"].get<double>(), a = w["alt_m"].get<double>();
    if (std::string why = waypoint_out_of_range(n, e, a); !why.empty())
      return fail(fmt::format("waypoints[{}]: {}", i, why));
    out.waypoints.push_back(geometry::ned_from(n, e, a));
    ++i;
  }
  if (out.waypoints.size() < 2) return fail(fmt::format("waypoints: {} given, at least 2 needed", out.waypoints.size()));
  const char* section = j.contains("flight_used") ? "flight_used" : "parameters";
  if (j.contains(section) && j[section].is_object()) {
    const auto& f = j[section];
    auto number = [&](const char* key, double& into) -> bool {
      if (!f.contains(key)) return true;
      if (!f[key].is_number() || !std::isfinite(f[key].get<double>())) return false;
      into = f[key].get<double>();
      return true;
    };
    planning::FlightConstraints& c = out.flight;
    for (auto [key, into] : std::initializer_list<std::pair<const char*, double*>>{
             {"turn_radius_m", &c.turn_radius_m}, {"kappa", &c.kappa}, {"max_turn_rad", &c.max_turn_rad},
             {"max_climb_rad", &c.max_climb_rad}, {"max_descent_rad", &c.max_descent_rad},
             {"clearance_m", &c.clearance_m}, {"altitude_m", &c.altitude_m}, {"height_agl_m", &c.height_agl_m}}) {
      if (!number(key, *into)) return fail(fmt::format("{}.{}: expected a finite number", section, key));
    }
    // path.json writes null for "no start heading" (NaN); anything else must be an angle.
    if (f.contains("start_heading_rad") && !f["start_heading_rad"].is_null()) {
      if (!f["start_heading_rad"].is_number() || !std::isfinite(f["start_heading_rad"].get<double>()))
        return fail(fmt::format("{}.start_heading_rad: expected a finite angle in radians or null", section));
      c.start_heading_rad = f["start_heading_rad"].get<double>();
    }
    if (f.contains("mode")) {
      const std::string mode = f["mode"].is_string() ? f["mode"].get<std::string>() : "";
      const std::optional<planning::AltitudeMode> m = planning::altitude_mode_from_name(mode);
      if (!m) return fail(fmt::format("{}.mode: '{}' is not an altitude mode ({})", section, mode, planning::altitude_mode_names()));
      c.mode = *m;
    }
    if (std::string why = planning::validate(c); !why.empty()) return fail(std::string(section) + ": " + why);
  }
  return out;
}

PathRead read_path_json(const std::string& path) {
  std::string text;
  PathRead out;
  if (!read_input_file(path, kMaxSmallFileBytes, &text, &out.error)) return out;
  return parse_path_json(text, path);
}

std::string qgc_plan_json(const std::vector<Vec3>& waypoints, const world::LocalFrame& frame, const QgcPlanOptions& o) {
  try {
    const bool terrain_frame = o.altitudes == QgcPlanOptions::Altitudes::kTerrain;
    if (waypoints.empty() || (terrain_frame && o.terrain == nullptr)) return {};
    ojson items = ojson::array();
    const Vec3 launch(waypoints.front().x(), waypoints.front().y(), -o.home_alt_m);
    const world::Geodetic h = frame.to_geodetic(launch);
    ojson home = ojson::array({h.lat_deg, h.lon_deg, h.alt_m});
    for (std::size_t i = 0; i < waypoints.size(); ++i) {
      const world::Geodetic g = frame.to_geodetic(waypoints[i]);
      const double alt_m =
          terrain_frame ? geometry::altitude_of(waypoints[i]) - o.terrain->height_at(geometry::horizontal(waypoints[i])) : g.alt_m;
      ojson item;
      item["AMSLAltAboveTerrain"] = nullptr;
      item["Altitude"] = alt_m;
      item["AltitudeMode"] = terrain_frame ? 4 : 2;  // QGroundControl's TerrainFrame, Absolute
      item["autoContinue"] = true;
      item["command"] = 16;  // MAV_CMD_NAV_WAYPOINT
      item["doJumpId"] = i + 1;
      item["frame"] = terrain_frame ? 10 : 0;  // MAV_FRAME_GLOBAL_TERRAIN_ALT, MAV_FRAME_GLOBAL
      // param4 is the yaw angle; NaN (keep the current heading) is written as null.
      item["params"] = ojson::array({o.hold_s, o.acceptance_radius_m, o.pass_radius_m, nullptr, g.lat_deg,
                                     g.lon_deg, alt_m});
      item["type"] = "SimpleItem";
      items.push_back(std::move(item));
    }
    ojson mission;
    mission["cruiseSpeed"] = o.cruise_speed_mps;
    mission["firmwareType"] = static_cast<int>(o.firmware);
    mission["globalPlanAltitudeMode"] = terrain_frame ? 4 : 2;
    mission["hoverSpeed"] = o.hover_speed_mps;
    mission["items"] = std::move(items);
    mission["plannedHomePosition"] = std::move(home);
    mission["vehicleType"] = 1;  // MAV_TYPE_FIXED_WING
    mission["version"] = 2;
    ojson plan;
    plan["fileType"] = "Plan";
    plan["geoFence"] = {{"circles", ojson::array()}, {"polygons", ojson::array()}, {"version", 2}};
    plan["groundStation"] = "QGroundControl";
    plan["mission"] = std::move(mission);
    plan["rallyPoints"] = {{"points", ojson::array()}, {"version", 2}};
    plan["version"] = 1;
    return dump(plan, 4) + "\n";
  } catch (const std::exception&) {
    return {};
  }
}

std::string path_kml(const std::vector<Vec3>& waypoints, const world::LocalFrame& frame, const KmlOptions& o) {
  try {
    const bool relative = o.altitude == KmlOptions::Altitude::kRelativeToGround;
    const char* mode = relative ? "relativeToGround" : "absolute";
    auto alt_of = [&](const Vec3& ned, const world::Geodetic& g) {
      if (!relative) return g.alt_m;
      const double ground = o.terrain != nullptr ? o.terrain->height_at(geometry::horizontal(ned)) : 0.0;
      return geometry::altitude_of(ned) - ground;
    };
    std::string coords;
    std::string marks;
    for (std::size_t i = 0; i < waypoints.size(); ++i) {
      const world::Geodetic g = frame.to_geodetic(waypoints[i]);
      const std::string c = kml_coord(g, alt_of(waypoints[i], g));
      coords += (i == 0 ? "" : " ") + c;
      marks += fmt::format(
          "    <Placemark>\n      <name>WP {}</name>\n      <description>north {:.1f} m, east {:.1f} m, "
          "altitude {:.1f} m</description>\n      <styleUrl>#waypoint</styleUrl>\n      <Point>\n"
          "        <altitudeMode>{}</altitudeMode>\n        <coordinates>{}</coordinates>\n      </Point>\n"
          "    </Placemark>\n",
          i + 1, waypoints[i].x(), waypoints[i].y(), geometry::altitude_of(waypoints[i]), mode, c);
    }
    std::string out;
    out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out += "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n  <Document>\n";
    out += fmt::format("    <name>{}</name>\n", xml_escape(o.name));
    // KML colours are aabbggrr.
    out += "    <Style id=\"path\">\n      <LineStyle>\n        <color>ff0c59e8</color>\n"
           "        <width>3</width>\n      </LineStyle>\n    </Style>\n";
    out += "    <Style id=\"waypoint\">\n      <IconStyle>\n        <scale>0.6</scale>\n"
           "      </IconStyle>\n    </Style>\n";
    out += fmt::format(
        "    <Placemark>\n      <name>{}</name>\n      <styleUrl>#path</styleUrl>\n      <LineString>\n"
        "        <tessellate>0</tessellate>\n        <altitudeMode>{}</altitudeMode>\n"
        "        <coordinates>{}</coordinates>\n      </LineString>\n    </Placemark>\n",
        xml_escape(o.name), mode, coords);
    out += marks;
    out += "  </Document>\n</kml>\n";
    return out;
  } catch (const std::exception&) {
    return {};
  }
}

MissionFiles mission_files(const std::vector<Vec3>& waypoints, const planning::FlightConstraints& flight,
                           const world::Terrain& terrain, const world::LocalFrame& frame, QgcPlanOptions qgc) {
  MissionFiles out;
  if (waypoints.empty()) return out;
  qgc.home_alt_m = terrain.height_at(geometry::horizontal(waypoints.front()));
  if (flight.mode != planning::AltitudeMode::kConstantHeight) {
    qgc.altitudes = QgcPlanOptions::Altitudes::kAmsl;
    out.plan = qgc_plan_json(waypoints, frame, qgc);
    out.kml = path_kml(waypoints, frame);
    return out;
  }
  QgcPlanOptions terrain_items = qgc;
  terrain_items.altitudes = QgcPlanOptions::Altitudes::kTerrain;
  terrain_items.terrain = &terrain;
  out.plan = qgc_plan_json(waypoints, frame, terrain_items);
  std::vector<geometry::Vec2> track;
  for (const Vec3& w : waypoints) track.push_back(geometry::horizontal(w));
  planning::TerrainLegsParams legs;
  legs.height_agl_m = flight.height_agl_m;
  legs.min_clearance_m = flight.clearance_m;
  const planning::TerrainLegsResult dense = planning::straight_legs_over_terrain(terrain, track, legs);
  out.amsl_points_added = dense.added;
  out.amsl_legs_lifted = dense.lifted;
  qgc.altitudes = QgcPlanOptions::Altitudes::kAmsl;
  out.plan_amsl = qgc_plan_json(dense.waypoints, frame, qgc);
  out.kml = path_kml(dense.waypoints, frame);
  return out;
}

}  // namespace mavoid::io
