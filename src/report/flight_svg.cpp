// Pictures of a simulated flight: the ground track on the map (the look of render_plan_svg,
// through svg_support.hpp) and the altitude profile along the track.
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "mavoid/io/path_export.hpp"
#include "mavoid/report/flight_pictures.hpp"
#include "svg_support.hpp"

namespace mavoid::report {

namespace {

using namespace svg_detail;
using io::FlightInfo;

constexpr const char* kTrackColour = "#d81b60";     // flown track: magenta over blue roofs
constexpr const char* kPlannedColour = "#f26b1d";   // planned kappa-trajectory, as in plan.svg
constexpr const char* kCommandColour = "#2b7a0b";   // commanded altitude
constexpr const char* kCollisionColour = "#e00000";
constexpr const char* kClearanceColour = "#ffb703";
constexpr const char* kWindColour = "#1565c0";
constexpr const char* kGroundFill = "#cdbb97";
// The reactive planner's record.
constexpr const char* kPopupFill = "#ff9f1c";       // pop-ups: orange boxes, dark outline
constexpr const char* kPopupStroke = "#4a2500";
constexpr const char* kAvoidColour = "#6a00c8";     // the side flown, its r, the decisions
constexpr const char* kAvoidingColour = "#00897b";  // the track flown while avoiding
constexpr const char* kSideColour = "#263238";      // triangle sides weighed
constexpr const char* kBeamColour = "#2f6db5";      // laser beams, faint
constexpr const char* kHitObstacleColour = "#e00000";
constexpr const char* kHitKnownColour = "#7a7a7a";
constexpr const char* kHitBelowColour = "#4fc3f7";
constexpr const char* kResumeColour = "#1b7f3a";
constexpr const char* kReplanColour = "#00a86b";    // a mission replanned in flight
constexpr const char* kPrismColour = "#c2185b";     // the prisms round laser points it planned round
constexpr std::size_t kAllDecisionsUpTo = 20;       // more than this: details for the first few only
constexpr std::size_t kDetailedDecisions = 6;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A number for the text of a picture, or "n/a" when not finite (no "nan" in a picture).
std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}


// Indices of the telemetry samples to draw: every stride-th and the last, at most about max.
std::vector<std::size_t> decimated(std::size_t n, std::size_t max_points) {
  std::vector<std::size_t> idx;
  if (n == 0) return idx;
  const std::size_t cap = std::max<std::size_t>(max_points, 2);
  const std::size_t stride = (n + cap - 1) / cap;
  for (std::size_t i = 0; i < n; i += std::max<std::size_t>(stride, 1)) idx.push_back(i);
  if (idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}

// The summary line shared by both pictures.
std::string flight_summary_text(const sim::FlightResult& r, std::size_t waypoint_count) {
  const sim::FlightSummary& s = r.summary;
  if (r.status != sim::SimStatus::kOk)
    return fmt::format("{}{}", sim::to_string(r.status), r.message.empty() ? "" : ": " + r.message);
  std::string text;
  if (s.collided) {
    text = "COLLISION";
    if (s.collision)
      text += fmt::format(" with {} at t = {} s", s.collision->obstacle.empty() ? "an obstacle" : s.collision->obstacle,
                          num(s.collision->t_s, 1));
    text += " \u2014 ";
  } else if (!s.end_reason.empty()) {
    text = s.end_reason + ": ";
  }
  text += fmt::format("{} m flown in {} s, {} waypoint{} reached", num(s.distance_flown_m, 1), num(s.flight_time_s, 1),
                      s.waypoints_reached, s.waypoints_reached == 1 ? "" : "s");
  if (waypoint_count > 0) text += fmt::format(" of {}", waypoint_count);
  text += fmt::format(", least clearance {} m, cross-track max {} m (rms {} m)", num(s.min_clearance_m, 1),
                      num(s.max_cross_track_m, 2), num(s.rms_cross_track_m, 2));
  return text;
}

// Direction the wind blows from, degrees from north (meteorological convention).
double wind_from_deg(const Vec3& w) {
  return geometry::rad_to_deg(geometry::wrap_two_pi(std::atan2(w.y(), w.x()) + kPi));
}

std::string setup_text(const FlightInfo& i) {
  std::string text = fmt::format("{} model, airspeed {} m/s", i.model.empty() ? std::string("?") : i.model, num(i.airspeed_mps, 1));
  const Vec3& w = i.wind_steady_ned_mps;
  const double speed = finite(w) ? w.head<2>().norm() : kNaN;
  if (finite(w) && w.norm() > 0.0) {
    text += fmt::format(", wind {} m/s from {}\u00b0", num(speed, 1), num(wind_from_deg(w), 0));
    if (w.z() != 0.0) text += fmt::format(" ({} m/s down)", num(w.z(), 1));
  } else {
    text += ", no steady wind";
  }
  if (i.gusts) text += fmt::format(", {} gusts", i.gusts_preset.empty() || i.gusts_preset == "off" ? "Dryden" : i.gusts_preset);
  text += fmt::format(", dt {} s, seed {}", num(i.dt_s, 3), i.seed);
  if (std::isfinite(i.planned_path_length_m))
    text += fmt::format(", planned {} m over {} waypoints", num(i.planned_path_length_m, 1), i.waypoint_count);
  return text;
}

// The wind to draw: the info's steady wind, else the telemetry's mean (gusts only).
Vec3 wind_to_draw(const sim::FlightResult& r, const std::optional<FlightInfo>& info) {
  if (info && finite(info->wind_steady_ned_mps) && info->wind_steady_ned_mps.head<2>().norm() > 0.0) return info->wind_steady_ned_mps;
  Vec3 sum = Vec3::Zero();
  std::size_t n = 0;
  for (const sim::TelemetrySample& s : r.telemetry)
    if (finite(s.wind_ned_mps)) {
      sum += s.wind_ned_mps;
      ++n;
    }
  if (n == 0) return Vec3::Zero();
  const Vec3 mean = sum / static_cast<double>(n);
  return mean.head<2>().norm() > 0.05 ? mean : Vec3::Zero();
}

std::string svg_failed(const char* what) {
  return fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"400\" height=\"60\">"
                     "<text x=\"10\" y=\"30\">{} could not be drawn</text></svg>\n",
                     what);
}

// Cumulative horizontal distance along the telemetry (non-finite steps add nothing).
std::vector<double> along_track_m(const std::vector<sim::TelemetrySample>& t) {
  std::vector<double> d(t.size(), 0.0);
  for (std::size_t i = 1; i < t.size(); ++i) {
    const Vec2 a = geometry::horizontal(t[i - 1].position_ned_m);
    const Vec2 b = geometry::horizontal(t[i].position_ned_m);
    const double step = (finite(a) && finite(b)) ? (b - a).norm() : 0.0;
    d[i] = d[i - 1] + (std::isfinite(step) ? step : 0.0);
  }
  return d;
}

// Distance along the track at time t_s (telemetry sorted by time), interpolated.
double distance_at(const std::vector<sim::TelemetrySample>& t, const std::vector<double>& d, double t_s) {
  if (t.empty() || !std::isfinite(t_s)) return kNaN;
  const auto it = std::lower_bound(t.begin(), t.end(), t_s, [](const sim::TelemetrySample& s, double v) { return s.t_s < v; });
  if (it == t.begin()) return d.front();
  if (it == t.end()) return d.back();
  const std::size_t i = static_cast<std::size_t>(it - t.begin());
  const double t0 = t[i - 1].t_s, t1 = t[i].t_s;
  const double f = t1 > t0 ? (t_s - t0) / (t1 - t0) : 1.0;
  return d[i - 1] + std::clamp(f, 0.0, 1.0) * (d[i] - d[i - 1]);
}

// A pop-up that can be drawn: finite, with positive sizes.
bool drawable(const sim::PopupBox& p) {
  return finite(p.center_ne_m) && std::isfinite(p.width_n_m) && std::isfinite(p.width_e_m) && p.width_n_m > 0.0 &&
         p.width_e_m > 0.0 && p.width_n_m < 1e7 && p.width_e_m < 1e7;
}

std::string popup_name(const sim::PopupBox& p, std::size_t i) {
  return p.id.empty() ? fmt::format("popup {}", i + 1) : p.id;
}

// The pop-ups' ground and roof as with_popups makes them: the lowest ground under the box,
// and height_m above the ground at its centre.
struct PopupRoof {
  double base = kNaN, roof = kNaN;
};
PopupRoof popup_roof(const world::World& w, const sim::PopupBox& p) {
  PopupRoof out;
  if (!drawable(p)) return out;
  const double centre = w.terrain().height_at(p.center_ne_m);
  double ground = centre;
  for (const double dn : {-0.5, 0.5})
    for (const double de : {-0.5, 0.5})
      ground = std::min(ground, w.terrain().height_at(p.center_ne_m + Vec2(dn * p.width_n_m, de * p.width_e_m)));
  out.base = ground;
  out.roof = centre + p.height_m;
  return out;
}

bool inside(const sim::PopupBox& p, const Vec2& q) {
  return std::abs(q.x() - p.center_ne_m.x()) <= 0.5 * p.width_n_m && std::abs(q.y() - p.center_ne_m.y()) <= 0.5 * p.width_e_m;
}

const char* decision_class(flight::ReactiveDecision::Kind k) {
  switch (k) {
    case flight::ReactiveDecision::Kind::kAvoid: return "avoid";
    case flight::ReactiveDecision::Kind::kSwitch: return "switch";
    case flight::ReactiveDecision::Kind::kResume: return "resume";
    case flight::ReactiveDecision::Kind::kUntrackable: return "untrackable";
    case flight::ReactiveDecision::Kind::kBlocked: return "blocked";
    case flight::ReactiveDecision::Kind::kReplan: return "replan";
    case flight::ReactiveDecision::Kind::kEscape: return "escape";
  }
  return "other";
}

// The replans in flight: the prisms each planned round (outlined), the mission it left (thin,
// dashed) and the one it flew (bold), from the decision on. Returns what it drew.
struct ReplanDrawn {
  bool prisms = false, paths = false, left = false;
};
ReplanDrawn draw_replans(std::string& out, const MapView& v, const sim::FlightResult& r) {
  ReplanDrawn drawn;
  std::string prisms, left, flown;
  auto polyline = [&](const std::vector<Vec3>& w) {
    std::string pts;
    for (const Vec3& p : w)
      if (finite(geometry::horizontal(p))) pts += (pts.empty() ? "" : " ") + v.xy(geometry::horizontal(p));
    return pts;
  };
  for (const sim::DecisionRecord& d : r.decisions) {
    if (!d.decision.replan_tried) continue;
    for (const world::Building& b : d.replan_obstacles) {
      std::string pts;
      for (const Vec2& q : b.footprint.vertices)
        if (finite(q)) pts += (pts.empty() ? "" : " ") + v.xy(q);
      if (pts.empty()) continue;
      prisms += fmt::format("<polygon class=\"replan-prism\" points=\"{}\"/>\n", pts);
      drawn.prisms = true;
    }
    if (d.mission_after.size() >= 2) {
      left += fmt::format("<polyline class=\"replan-left\" points=\"{}\"><title>t = {} s: the mission before the replan"
                          "</title></polyline>\n",
                          polyline(d.mission_before), num(d.decision.t_s, 1));
      flown += fmt::format("<polyline class=\"replan-path\" points=\"{}\"><title>t = {} s: replanned round {} laser points, "
                           "{} waypoints</title></polyline>\n",
                           polyline(d.mission_after), num(d.decision.t_s, 1), d.replan_obstacles.size(), d.mission_after.size());
      drawn.paths = drawn.left = true;
    }
  }
  if (!prisms.empty())
    out += fmt::format("<g id=\"replan-prisms\" fill=\"{0}\" fill-opacity=\"0.08\" stroke=\"{0}\" stroke-width=\"0.8\" "
                       "stroke-opacity=\"0.6\">\n{1}</g>\n",
                       kPrismColour, prisms);
  if (!left.empty())
    out += fmt::format("<g id=\"replan-left\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.2\" stroke-dasharray=\"2 3\">\n{}</g>\n",
                       kLegColour, left);
  if (!flown.empty())
    out += fmt::format("<g id=\"replan-paths\" fill=\"none\" stroke=\"{}\" stroke-width=\"2.6\" stroke-opacity=\"0.85\" "
                       "stroke-linejoin=\"round\">\n{}</g>\n",
                       kReplanColour, flown);
  return drawn;
}

bool same_side(const reactive::AvoidanceSide& a, const reactive::AvoidanceSide& b) {
  return a.point == b.point && a.side == b.side && (a.apex - b.apex).norm() < 1e-6 && (a.end - b.end).norm() < 1e-6;
}

}  // namespace

std::string render_ground_track_svg(const world::World& w, const sim::FlightResult& r, const std::vector<Vec3>& waypoints,
                                    const GroundTrackOptions& opt) try {
  const double map_size = std::isfinite(opt.map_size_px) && opt.map_size_px > 50.0 ? opt.map_size_px : 1000.0;
  const double margin = std::isfinite(opt.margin_px) && opt.margin_px >= 0.0 ? opt.margin_px : 40.0;
  const double title_h = 78.0;
  const double legend_w = 250.0;

  // The track decimated, and everything that must be in view.
  const std::vector<std::size_t> idx = decimated(r.telemetry.size(), opt.max_track_points);
  std::vector<Vec2> extra;
  for (const Vec3& p : waypoints) extra.push_back(geometry::horizontal(p));
  for (std::size_t i : idx) extra.push_back(geometry::horizontal(r.telemetry[i].position_ned_m));
  for (const sim::PopupBox& p : opt.popups)
    if (drawable(p)) {
      const Vec2 half(0.5 * p.width_n_m, 0.5 * p.width_e_m);
      extra.push_back(p.center_ne_m - half);
      extra.push_back(p.center_ne_m + half);
    }
  {
    // Laser beams only where they lie inside the world's bounds: a 400 m beam into the
    // distance is not a reason to shrink the map.
    const Box2 bounds = w.bounds().horizontal;
    if (!bounds.empty() && finite(bounds.min) && finite(bounds.max))
      for (const sim::LaserRecord& l : r.laser)
        for (const Vec3& q : {l.origin_ned_m, l.end_ned_m}) {
          const Vec2 h = geometry::horizontal(q);
          if (finite(h) && bounds.contains(h)) extra.push_back(h);
        }
  }
  Box2 area = world_area(w, extra);
  {
    Box2 grown = area;
    for (const Vec2& p : extra)
      if (finite(p) && p.cwiseAbs().maxCoeff() < 1e8) grown.extend(p);
    if (!grown.min.isApprox(area.min) || !grown.max.isApprox(area.max)) {
      // The flight left the world's bounds: show it all, with a little room round it.
      const double pad = 0.03 * std::max((grown.max - grown.min).maxCoeff(), 1.0);
      area = usable_area(grown.inflated(pad));
    }
  }
  const MapView v = place_map(area, map_size, margin, margin + title_h);
  const double legend_x = v.x0 + v.width_px + 28.0;
  const std::string summary = flight_summary_text(r, waypoints.size());
  const std::string setup = opt.info ? setup_text(*opt.info) : std::string();
  // Wide enough for the title lines when the map is narrow.
  const double width = std::max({legend_x + legend_w + margin, 2.0 * margin + text_width_px(summary, 14.0),
                                 2.0 * margin + text_width_px(setup, 12.0)});
  // What the reactive planner's record adds to the picture, and so to the legend.
  bool any_avoiding = false;
  for (std::size_t i : idx) any_avoiding = any_avoiding || r.telemetry[i].avoiding;
  const bool any_popup = std::any_of(opt.popups.begin(), opt.popups.end(), [](const sim::PopupBox& p) { return drawable(p); });
  const std::size_t reactive_entries = (any_avoiding ? 1 : 0) + (any_popup ? 1 : 0) + (r.laser.empty() ? 0 : 4) +
                                 (r.decisions.empty() ? 0 : 6);
  const double height = std::max(v.y0 + v.height_px + 44.0 + margin, v.y0 + 760.0 + 22.0 * static_cast<double>(reactive_entries));

  const double flight_alt = opt.flight_altitude_m;
  const double clearance = std::isfinite(opt.clearance_m) ? opt.clearance_m : 0.0;
  auto overflown = [&](const world::Building& b) { return std::isfinite(flight_alt) && b.top_alt_m + clearance < flight_alt; };
  Range roofs;
  for (const world::Building& b : w.buildings()) roofs.add(b.top_alt_m);

  const sim::FlightSummary& s = r.summary;
  const bool collided = s.collided && s.collision.has_value() && finite(geometry::horizontal(s.collision->position_ned_m));
  const bool has_min_clearance = !r.telemetry.empty() && std::isfinite(s.min_clearance_m) &&
                                 finite(geometry::horizontal(s.min_clearance_position_ned_m));

  std::string out;
  out.reserve(1 << 20);
  open_svg(out, width, height);
  out += "<style>.marker-label{font-size:12px;font-weight:bold;fill:#111;stroke:#fff;stroke-width:3px;paint-order:stroke}</style>\n";
  map_defs(out, v, width, height);

  // Title: the user's line, the flight in numbers, the setup.
  {
    const double ty = margin + 4.0;
    const std::string head = opt.title.empty() ? (opt.info && !opt.info->scenario.empty() ? "Flight: " + opt.info->scenario
                                                                                            : std::string("Flight"))
                                               : opt.title;
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"title\">{}</text>\n", margin, ty + 14.0, xml_escape(head));
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"summary\">{}</text>\n", margin, ty + 38.0, xml_escape(summary));
    if (opt.info)
      out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"params\">{}</text>\n", margin, ty + 58.0, xml_escape(setup));
  }

  out += "<g id=\"map\" clip-path=\"url(#map-clip)\">\n";
  const Range terrain_range = draw_terrain(out, w, v, opt.max_terrain_cells);
  const std::size_t overflown_count = draw_buildings(out, w, v, roofs, overflown);

  // Pop-ups, over the map's buildings: the truth the map did not have.
  bool drew_popups = false;
  for (std::size_t i = 0; i < opt.popups.size(); ++i) {
    const sim::PopupBox& p = opt.popups[i];
    if (!drawable(p)) continue;
    if (!drew_popups) out += "<g id=\"popups\" stroke-linejoin=\"round\">\n";
    drew_popups = true;
    const double x0 = px(v.x(p.center_ne_m.y() - 0.5 * p.width_e_m)), x1 = px(v.x(p.center_ne_m.y() + 0.5 * p.width_e_m));
    const double y0 = px(v.y(p.center_ne_m.x() + 0.5 * p.width_n_m)), y1 = px(v.y(p.center_ne_m.x() - 0.5 * p.width_n_m));
    const PopupRoof roof = popup_roof(w, p);
    out += fmt::format("<rect class=\"popup\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" "
                       "fill-opacity=\"0.9\" stroke=\"{}\" stroke-width=\"1.6\"><title>{}: pop-up (not on the map), "
                       "{} x {} m, roof {} m</title></rect>\n",
                       x0, y0, std::max(x1 - x0, 1.0), std::max(y1 - y0, 1.0), kPopupFill, kPopupStroke,
                       xml_escape(popup_name(p, i)), num(p.width_n_m, 1), num(p.width_e_m, 1), num(roof.roof, 1));
  }
  if (drew_popups) out += "</g>\n";

  // Laser shots: the beams faint, decimated when there are many; the returns as dots by what
  // the aircraft took them for. Every return taken for an obstacle is drawn.
  bool drew_beams = false;
  std::size_t hits_obstacle = 0, hits_known = 0, hits_below = 0;
  if (!r.laser.empty()) {
    const std::size_t cap = std::max<std::size_t>(opt.max_laser_beams, 1);
    const std::size_t stride = (r.laser.size() + cap - 1) / cap;
    std::string beams, dots;
    for (std::size_t i = 0; i < r.laser.size(); ++i) {
      const sim::LaserRecord& l = r.laser[i];
      const Vec2 a = geometry::horizontal(l.origin_ned_m);
      const Vec2 b = geometry::horizontal(l.end_ned_m);
      const bool sampled = i % stride == 0;
      if (sampled && finite(a) && finite(b)) {
        beams += fmt::format("<line class=\"laser-beam{}\" x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\"{}/>\n",
                             l.dropout ? " dropout" : "", px(v.x(a.y())), px(v.y(a.x())), px(v.x(b.y())), px(v.y(b.x())),
                             l.dropout ? " stroke-dasharray=\"2 3\"" : "");
        drew_beams = true;
      }
      if (!l.hit || l.dropout || !finite(b)) continue;
      const char* kind = nullptr;
      const char* colour = nullptr;
      switch (l.seen_as) {
        case flight::ReturnKind::kObstacle:
          kind = "obstacle";
          colour = kHitObstacleColour;
          break;
        case flight::ReturnKind::kKnown:
          kind = "known";
          colour = kHitKnownColour;
          break;
        case flight::ReturnKind::kBelow:
          kind = "below";
          colour = kHitBelowColour;
          break;
        case flight::ReturnKind::kMiss:
          break;
      }
      if (kind == nullptr) continue;
      const bool obstacle = l.seen_as == flight::ReturnKind::kObstacle;
      if (!obstacle && !sampled) continue;
      (obstacle ? hits_obstacle : l.seen_as == flight::ReturnKind::kKnown ? hits_known : hits_below) += 1;
      dots += fmt::format("<circle class=\"laser-hit {}\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{}\" fill=\"{}\"/>\n", kind,
                          px(v.x(b.y())), px(v.y(b.x())), obstacle ? 2.6 : 2.0, colour);
    }
    if (!beams.empty())
      out += fmt::format("<g id=\"laser-beams\" stroke=\"{}\" stroke-width=\"0.6\" stroke-opacity=\"0.2\">\n{}</g>\n",
                         kBeamColour, beams);
    if (!dots.empty()) out += "<g id=\"laser-hits\" stroke=\"#ffffff\" stroke-width=\"0.5\">\n" + dots + "</g>\n";
  }

  // Planned: the waypoint legs (dashed) and the kappa-trajectory the autopilot was to fly.
  std::string legs;
  for (const Vec3& p : waypoints)
    if (finite(geometry::horizontal(p))) legs += (legs.empty() ? "" : " ") + v.xy(geometry::horizontal(p));
  const bool drew_legs = waypoints.size() > 1 && !legs.empty();
  if (drew_legs)
    out += fmt::format("<polyline id=\"planned-legs\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.2\" "
                       "stroke-dasharray=\"6 4\" stroke-opacity=\"0.85\"/>\n",
                       legs, kLegColour);
  const std::string planned_d = flown_path_d(v, r.planned_trajectory);
  if (!planned_d.empty())
    out += fmt::format("<path id=\"planned-trajectory\" d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"3.2\" "
                       "stroke-opacity=\"0.6\" stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n",
                       planned_d, kPlannedColour);

  // Flown: one polyline per run of finite samples, points closer than 0.1 px merged.
  bool drew_track = false;
  {
    std::string pts;
    std::string last;
    auto flush = [&] {
      if (pts.find(' ') != std::string::npos) {
        out += fmt::format("<polyline {}class=\"track\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\" "
                           "stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n",
                           drew_track ? "" : "id=\"track\" ", pts, kTrackColour);
        drew_track = true;
      }
      pts.clear();
      last.clear();
    };
    for (std::size_t i : idx) {
      const Vec2 p = geometry::horizontal(r.telemetry[i].position_ned_m);
      if (!finite(p)) {
        flush();
        continue;
      }
      const std::string q = v.xy(p);
      if (q == last) continue;
      pts += (pts.empty() ? "" : " ") + q;
      last = q;
    }
    flush();
  }
  // Flown while avoiding: the same track over again in the avoidance colour, each run from the
  // sample before it so that a short run still shows.
  bool drew_avoiding = false;
  {
    std::string pts;
    std::size_t count = 0;
    auto flush = [&] {
      if (count > 1)
        out += fmt::format("<polyline class=\"track-avoiding\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"3.2\" "
                           "stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n",
                           pts, kAvoidingColour);
      drew_avoiding = drew_avoiding || count > 1;
      pts.clear();
      count = 0;
    };
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const sim::TelemetrySample& t = r.telemetry[idx[k]];
      const Vec2 p = geometry::horizontal(t.position_ned_m);
      if (!t.avoiding || !finite(p)) {
        flush();
        continue;
      }
      if (count == 0 && k > 0) {
        const Vec2 q = geometry::horizontal(r.telemetry[idx[k - 1]].position_ned_m);
        if (finite(q)) {
          pts += v.xy(q);
          ++count;
        }
      }
      pts += (pts.empty() ? "" : " ") + v.xy(p);
      ++count;
    }
    flush();
  }

  // The triangles weighed at each decision: every side (faint when crossed by another triangle,
  // dashed when it cannot be tracked in time), then the side flown, bold.
  const bool all_detailed = r.decisions.size() <= kAllDecisionsUpTo;
  auto detailed = [&](std::size_t i) { return all_detailed || i < kDetailedDecisions; };
  auto segment = [&](const Vec2& a, const Vec2& b) {
    return fmt::format("x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\"", px(v.x(a.y())), px(v.y(a.x())), px(v.x(b.y())),
                       px(v.y(b.x())));
  };
  bool drew_sides = false, drew_crossed = false, drew_untrackable = false, drew_chosen = false;
  {
    std::string sides, chosen;
    for (std::size_t i = 0; i < r.decisions.size(); ++i) {
      const sim::DecisionRecord& d = r.decisions[i];
      if (d.decision.kind == flight::ReactiveDecision::Kind::kResume) continue;
      const bool has_chosen = d.decision.has_side && finite(d.decision.side.apex) && finite(d.decision.side.end);
      if (detailed(i)) {
        for (const reactive::AvoidanceSide& side : d.sides) {
          if (!finite(side.apex) || !finite(side.end)) continue;
          if (has_chosen && same_side(side, d.decision.side)) continue;
          const char* what = side.crossed ? " crossed" : !side.trackable ? " untrackable" : "";
          const char* look = side.crossed ? " stroke-opacity=\"0.2\""
                                          : !side.trackable ? " stroke-opacity=\"0.7\" stroke-dasharray=\"4 3\""
                                                            : " stroke-opacity=\"0.7\"";
          sides += fmt::format("<line class=\"avoid-side{}\" {}{}><title>t = {} s: point {}, {} side{}{}, r at {} m</title></line>\n",
                               what, segment(side.apex, side.end), look, num(d.decision.t_s, 1), side.point,
                               side.side < 0 ? "left" : "right", side.crossed ? ", crossed" : "",
                               !side.crossed && !side.trackable ? ", not trackable" : "", num(side.cost_m, 1));
          drew_sides = drew_sides || (!side.crossed && side.trackable);
          drew_crossed = drew_crossed || side.crossed;
          drew_untrackable = drew_untrackable || (!side.crossed && !side.trackable);
        }
      }
      if (has_chosen) {
        const reactive::AvoidanceSide& side = d.decision.side;
        chosen += fmt::format("<line class=\"avoid-side chosen\" {}><title>t = {} s: {}, point {}, {} side flown, r at {} m"
                              "</title></line>\n",
                              segment(side.apex, side.end), num(d.decision.t_s, 1), decision_class(d.decision.kind), side.point,
                              side.side < 0 ? "left" : "right", num(side.cost_m, 1));
        drew_chosen = true;
      }
    }
    if (!sides.empty())
      out += fmt::format("<g id=\"avoid-sides\" stroke=\"{}\" stroke-width=\"1.1\" stroke-linecap=\"round\">\n{}</g>\n", kSideColour,
                         sides);
    if (!chosen.empty())
      out += fmt::format("<g id=\"avoid-chosen\" stroke=\"{}\" stroke-width=\"3.4\" stroke-linecap=\"round\">\n{}</g>\n",
                         kAvoidColour, chosen);
  }
  const ReplanDrawn replans = draw_replans(out, v, r);
  out += "</g>\n";  // map
  frame_map(out, v);

  // Waypoints, markers and labels outside the clip, so that labels at the edge stay whole.
  if (!waypoints.empty()) {
    out += "<g id=\"waypoints\">\n";
    for (std::size_t i = 0; i < waypoints.size(); ++i) {
      const Vec2 p = geometry::horizontal(waypoints[i]);
      if (!finite(p)) continue;
      out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"#ffffff\" stroke=\"{}\" stroke-width=\"1.5\">"
                         "<title>WP {}: north {} m, east {} m, altitude {} m</title></circle>\n",
                         v.x(p.y()), v.y(p.x()), kLegColour, i + 1, num(p.x(), 1), num(p.y(), 1),
                         num(geometry::altitude_of(waypoints[i]), 1));
      if (opt.number_waypoints)
        out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"wp-label\">{}</text>\n", v.x(p.y()) + 6.0, v.y(p.x()) - 6.0, i + 1);
    }
    out += "</g>\n";
  }
  // Start and end of the flown track.
  const sim::TelemetrySample* first = nullptr;
  const sim::TelemetrySample* last = nullptr;
  for (const sim::TelemetrySample& t : r.telemetry)
    if (finite(geometry::horizontal(t.position_ned_m))) {
      if (first == nullptr) first = &t;
      last = &t;
    }
  if (first != nullptr) {
    const Vec2 a = geometry::horizontal(first->position_ned_m);
    const Vec2 b = geometry::horizontal(last->position_ned_m);
    out += fmt::format("<circle id=\"track-start\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"7\" fill=\"{}\" stroke=\"#ffffff\" stroke-width=\"2\">"
                       "<title>start, t = {} s</title></circle>\n",
                       v.x(a.y()), v.y(a.x()), kStartColour, num(first->t_s, 2));
    out += fmt::format("<rect id=\"track-end\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"11\" height=\"11\" fill=\"{}\" stroke=\"#ffffff\" "
                       "stroke-width=\"2\"><title>end, t = {} s</title></rect>\n",
                       v.x(b.y()) - 5.5, v.y(b.x()) - 5.5, kTrackColour, num(last->t_s, 2));
  }
  if (has_min_clearance) {
    const Vec2 p = geometry::horizontal(s.min_clearance_position_ned_m);
    const double cx = px(v.x(p.y())), cy = px(v.y(p.x()));
    out += fmt::format("<g id=\"min-clearance\"><path d=\"M {0:.1f} {1:.1f} L {2:.1f} {3:.1f} L {0:.1f} {4:.1f} L {5:.1f} {3:.1f} Z\" "
                       "fill=\"{6}\" stroke=\"#333\" stroke-width=\"1.2\"><title>least clearance {7} m at t = {8} s, altitude {9} m"
                       "</title></path>",
                       cx, cy - 8.0, cx + 8.0, cy, cy + 8.0, cx - 8.0, kClearanceColour, num(s.min_clearance_m, 2),
                       num(s.min_clearance_t_s, 1), num(geometry::altitude_of(s.min_clearance_position_ned_m), 1));
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"marker-label\">{} m</text></g>\n", cx + 11.0, cy + 16.0,
                       num(s.min_clearance_m, 1));
  }
  if (collided) {
    const sim::Collision& c = *s.collision;
    const Vec2 p = geometry::horizontal(c.position_ned_m);
    const double cx = px(v.x(p.y())), cy = px(v.y(p.x()));
    const double k = 9.0;
    out += fmt::format("<g id=\"collision\"><path d=\"M {:.1f} {:.1f} L {:.1f} {:.1f} M {:.1f} {:.1f} L {:.1f} {:.1f}\" stroke=\"#ffffff\" "
                       "stroke-width=\"7\" stroke-linecap=\"round\"/>",
                       cx - k, cy - k, cx + k, cy + k, cx - k, cy + k, cx + k, cy - k);
    out += fmt::format("<path d=\"M {:.1f} {:.1f} L {:.1f} {:.1f} M {:.1f} {:.1f} L {:.1f} {:.1f}\" stroke=\"{}\" stroke-width=\"3.5\" "
                       "stroke-linecap=\"round\"><title>collision with {} at t = {} s, altitude {} m</title></path>",
                       cx - k, cy - k, cx + k, cy + k, cx - k, cy + k, cx + k, cy - k, kCollisionColour,
                       xml_escape(c.obstacle.empty() ? "an obstacle" : c.obstacle), num(c.t_s, 2),
                       num(geometry::altitude_of(c.position_ned_m), 1));
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"marker-label\" fill=\"{}\">collision: {}</text></g>\n", cx + 12.0,
                       cy - 10.0, kCollisionColour, xml_escape(c.obstacle.empty() ? "obstacle" : c.obstacle));
  }

  // Where the aircraft decided, and the tracking point r of the side it chose; over the other
  // markers, labelled on the side flown (away from the obstacle ahead).
  bool drew_decision = false, drew_resume = false;
  if (!r.decisions.empty()) {
    std::string marks, labels;
    std::vector<Vec2> placed;  // label anchors drawn so far: a label that would overprint one is left out
    for (std::size_t i = 0; i < r.decisions.size(); ++i) {
      const flight::ReactiveDecision& d = r.decisions[i].decision;
      const bool resume = d.kind == flight::ReactiveDecision::Kind::kResume;
      if (!resume && d.has_side && finite(d.side.track_point)) {
        marks += fmt::format("<circle class=\"track-point\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.6\" fill=\"{}\" stroke=\"#ffffff\" "
                             "stroke-width=\"1.2\"><title>r of the side flown from t = {} s ({})</title></circle>\n",
                             px(v.x(d.side.track_point.y())), px(v.y(d.side.track_point.x())), kAvoidColour, num(d.t_s, 1),
                             d.side.case_one ? "on the turn circle" : "projected onto the side");
      }
      if (!finite(d.position_ne_m)) continue;
      const double cx = px(v.x(d.position_ne_m.y())), cy = px(v.y(d.position_ne_m.x()));
      const char* kind = decision_class(d.kind);
      marks += fmt::format("<circle class=\"decision {}\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"5\" fill=\"#ffffff\" stroke=\"{}\" "
                           "stroke-width=\"2.6\"><title>{} at t = {} s: {} points considered, course {}\u00b0, \u03c8d {}\u00b0"
                           "</title></circle>\n",
                           kind, cx, cy, resume ? kResumeColour : kAvoidColour, kind, num(d.t_s, 2), d.points_considered,
                           num(geometry::rad_to_deg(d.course_rad), 0), num(geometry::rad_to_deg(d.psi_d_rad), 0));
      (resume ? drew_resume : drew_decision) = true;
      if (!detailed(i)) continue;
      // Right of the course on the screen is (cos c, sin c).
      const double c = std::isfinite(d.course_rad) ? d.course_rad : 0.0;
      const double away = (!resume && d.has_side && d.side.side < 0) ? -1.0 : 1.0;
      const double dx = away * std::cos(c), dy = away * std::sin(c);
      const char* anchor = dx > 0.35 ? "start" : dx < -0.35 ? "end" : "middle";
      const Vec2 at(cx + 11.0 * dx, cy + 11.0 * dy + 4.0 + 4.0 * dy);
      if (std::any_of(placed.begin(), placed.end(), [&](const Vec2& q) {
            return std::abs(q.x() - at.x()) < 70.0 && std::abs(q.y() - at.y()) < 13.0;
          }))
        continue;  // its marker keeps the tooltip
      placed.push_back(at);
      labels += fmt::format("<text class=\"marker-label decision-label\" x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"{}\" fill=\"{}\">{} {} s"
                            "</text>\n",
                            cx + 11.0 * dx, cy + 11.0 * dy + 4.0 + 4.0 * dy, anchor, resume ? kResumeColour : kAvoidColour,
                            d.kind == flight::ReactiveDecision::Kind::kSwitch ? "switch" : kind, num(d.t_s, 1));
    }
    if (!marks.empty() || !labels.empty()) out += "<g id=\"decisions\">\n" + marks + labels + "</g>\n";
  }
  draw_scale_bar(out, v);
  draw_north_arrow(out, legend_x, v.y0);

  // Wind arrow beside the north arrow, pointing where the air goes.
  const Vec3 wind = wind_to_draw(r, opt.info);
  const bool drew_wind = finite(wind) && wind.head<2>().norm() > 0.0;
  if (drew_wind) {
    const double cx = legend_x + 110.0;
    const double cy = v.y0 + 18.0;
    const Vec2 dir = wind.head<2>().normalized();  // (north, east)
    const double dx = dir.y(), dy = -dir.x();      // on screen
    const double L = 16.0;
    const double tx = cx + L * dx, ty = cy + L * dy;
    const double bx = cx - L * dx, by = cy - L * dy;
    out += "<g id=\"wind-arrow\">\n";
    out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"21\" fill=\"#ffffff\" stroke=\"#bbb\" stroke-width=\"0.8\"/>\n", cx, cy);
    out += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"2.5\"/>\n", px(bx),
                       px(by), px(tx - 6.0 * dx), px(ty - 6.0 * dy), kWindColour);
    out += fmt::format("<path d=\"M {:.1f} {:.1f} L {:.1f} {:.1f} L {:.1f} {:.1f} Z\" fill=\"{}\"/>\n", px(tx), px(ty),
                       px(tx - 9.0 * dx - 5.0 * dy), px(ty - 9.0 * dy + 5.0 * dx), px(tx - 9.0 * dx + 5.0 * dy),
                       px(ty - 9.0 * dy - 5.0 * dx), kWindColour);
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"legend\">wind {} m/s</text>\n", cx + 27.0, cy - 2.0,
                       num(wind.head<2>().norm(), 1));
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"params\">from {}\u00b0{}</text>\n", cx + 27.0, cy + 13.0,
                       num(wind_from_deg(wind), 0),
                       opt.info && finite(opt.info->wind_steady_ned_mps) && opt.info->wind_steady_ned_mps.head<2>().norm() > 0.0
                           ? ""
                           : " (mean)");
    out += "</g>\n";
  }

  out += "<g id=\"legend\">\n";
  {
    Legend lg{out, legend_x, legend_x + 40.0};
    lg.heading(v.y0 + 64.0);
    if (first != nullptr) lg.entry(lg.dot_symbol(kStartColour, 7, "#ffffff"), "start of the flight");
    if (drew_track) lg.entry(lg.line_symbol(kTrackColour, 2.0, ""), "flown ground track");
    if (drew_avoiding) lg.entry(lg.line_symbol(kAvoidingColour, 3.2, ""), "flown while avoiding");
    if (!planned_d.empty()) lg.entry(lg.line_symbol(kPlannedColour, 3.2, ""), "planned trajectory (\u03ba-corners)");
    if (drew_legs) lg.entry(lg.line_symbol(kLegColour, 1.2, "6 4"), "planned waypoint legs");
    if (!waypoints.empty()) lg.entry(lg.dot_symbol("#ffffff", 4, kLegColour), "waypoint (numbered)");
    if (has_min_clearance)
      lg.entry(fmt::format("<path d=\"M {0:.1f} {1:.1f} L {2:.1f} {3:.1f} L {0:.1f} {4:.1f} L {5:.1f} {3:.1f} Z\" fill=\"{6}\" "
                           "stroke=\"#333\" stroke-width=\"1.2\"/>\n",
                           lg.sx + 15.0, lg.ly - 7.0, lg.sx + 22.0, lg.ly, lg.ly + 7.0, lg.sx + 8.0, kClearanceColour),
               fmt::format("least clearance ({} m)", num(s.min_clearance_m, 1)));
    if (collided)
      lg.entry(fmt::format("<path d=\"M {0:.1f} {1:.1f} L {2:.1f} {3:.1f} M {0:.1f} {3:.1f} L {2:.1f} {1:.1f}\" stroke=\"{4}\" "
                           "stroke-width=\"3\"/>\n",
                           lg.sx + 8.0, lg.ly - 7.0, lg.sx + 22.0, lg.ly + 7.0, kCollisionColour),
               "collision");
    if (drew_decision) lg.entry(lg.dot_symbol("#ffffff", 5, kAvoidColour), "decision (kind, time)");
    if (drew_chosen) {
      lg.entry(lg.line_symbol(kAvoidColour, 3.4, "") +
                   fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.6\" fill=\"{}\" stroke=\"#ffffff\" stroke-width=\"1.2\"/>\n",
                               lg.sx + 30.0, lg.ly, kAvoidColour),
               "side flown, \u2022 its point r");
    }
    if (drew_sides) lg.entry(lg.line_symbol(kSideColour, 1.1, ""), "triangle side weighed");
    if (drew_untrackable) lg.entry(lg.line_symbol(kSideColour, 1.1, "4 3"), "side not trackable in time");
    if (drew_crossed)
      lg.entry(fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"1.1\" "
                           "stroke-opacity=\"0.3\"/>\n",
                           lg.sx, lg.ly, lg.sx + 30.0, lg.ly, kSideColour),
               "side crossed by a triangle");
    if (drew_resume) lg.entry(lg.dot_symbol("#ffffff", 5, kResumeColour), "resume the mission");
    if (replans.paths) lg.entry(lg.line_symbol(kReplanColour, 2.6, ""), "mission replanned in flight");
    if (replans.left) lg.entry(lg.line_symbol(kLegColour, 1.2, "2 3"), "mission it replaced");
    if (replans.prisms)
      lg.entry(fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"30\" height=\"14\" fill=\"{}\" fill-opacity=\"0.08\" stroke=\"{}\" "
                           "stroke-width=\"0.8\"/>\n",
                           lg.sx, lg.ly - 7.0, kPrismColour, kPrismColour),
               "laser point grown for the replan");
    if (drew_beams)
      lg.entry(fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"1\" "
                           "stroke-opacity=\"0.5\"/>\n",
                           lg.sx, lg.ly, lg.sx + 30.0, lg.ly, kBeamColour),
               "laser beam");
    if (hits_obstacle > 0) lg.entry(lg.dot_symbol(kHitObstacleColour, 3, "none"), fmt::format("return: new obstacle ({})", hits_obstacle));
    if (hits_known > 0) lg.entry(lg.dot_symbol(kHitKnownColour, 3, "none"), "return: on the map");
    if (hits_below > 0) lg.entry(lg.dot_symbol(kHitBelowColour, 3, "none"), "return: below flight");
    if (drew_popups)
      lg.entry(fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"30\" height=\"14\" fill=\"{}\" stroke=\"{}\" stroke-width=\"1.6\"/>\n",
                           lg.sx, lg.ly - 7.0, kPopupFill, kPopupStroke),
               "pop-up (not on the map)");
    if (!w.buildings().empty()) lg.entry(lg.box_symbol(hex(ramp(kRoofRamp, 0.6))), "building");
    if (overflown_count > 0) {
      lg.entry(lg.hatched_box_symbol(), fmt::format("below flight altitude ({})", overflown_count));
      out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"params\">roof + {} m clearance under {} m</text>\n", lg.tx,
                         lg.ly - 4.0, num(clearance, 1), num(flight_alt, 1));
      lg.ly += 16.0;
    }
    lg.ly += 14.0;
    if (!roofs.empty()) lg.ly += colour_bar(out, lg.sx, lg.ly, "roof-ramp", kRoofRamp, roofs, "roof altitude (m)");
    if (!terrain_range.empty()) colour_bar(out, lg.sx, lg.ly, "terrain-ramp", kTerrainRamp, terrain_range, "terrain height (m)");
  }
  out += "</g>\n";
  out += "</svg>\n";
  return out;
} catch (const std::exception&) {
  return svg_failed("the ground track");
}

std::string render_altitude_profile_svg(const world::World& w, const sim::FlightResult& r, const std::vector<Vec3>& waypoints,
                                        const AltitudeProfileOptions& opt) try {
  const std::string summary = flight_summary_text(r, waypoints.size());
  const std::string setup = opt.info ? setup_text(*opt.info) : std::string();
  const double left = 80.0, right = 260.0, top = 100.0, bottom = 64.0;
  const double width = std::max({std::isfinite(opt.width_px) && opt.width_px >= 400.0 ? opt.width_px : 1200.0,
                                 left + 40.0 + text_width_px(summary, 14.0), left + 40.0 + text_width_px(setup, 12.0)});
  const double height = std::isfinite(opt.height_px) && opt.height_px >= 300.0 ? opt.height_px : 560.0;
  const double X0 = left, X1 = width - right, Y0 = top, Y1 = height - bottom;

  const std::vector<sim::TelemetrySample>& t = r.telemetry;
  const std::vector<double> dist = along_track_m(t);
  const std::vector<std::size_t> idx = decimated(t.size(), opt.max_points);

  // Per drawn sample: distance, flown and commanded altitude, terrain, and the building under it.
  struct Row {
    double d, alt, cmd, ground, roof, base;
    std::size_t building;  // index into the map's buildings, then the pop-ups after them
    bool avoiding;
  };
  std::vector<PopupRoof> popup_roofs;
  for (const sim::PopupBox& p : opt.popups) popup_roofs.push_back(popup_roof(w, p));
  const std::size_t map_buildings = w.buildings().size();
  std::vector<Row> rows;
  rows.reserve(idx.size());
  Range xr, yr, roofs;
  for (const world::Building& b : w.buildings()) roofs.add(b.top_alt_m);
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  for (std::size_t i : idx) {
    const sim::TelemetrySample& s = t[i];
    const Vec2 p = geometry::horizontal(s.position_ned_m);
    Row row{dist[i], -s.position_ned_m.z(), s.altitude_cmd_m, s.terrain_height_m, kNaN, kNaN, kNone, s.avoiding};
    if (!std::isfinite(row.ground) && finite(p)) row.ground = w.terrain().height_at(p);
    if (finite(p) && !w.buildings().empty()) {  // a default-made World has no index to ask
      const Box2 here{p, p};
      w.for_each_building_in(here, [&](std::size_t k) {
        const world::Building& b = w.buildings()[k];
        if (!std::isfinite(b.top_alt_m) || !geometry::contains(b.footprint, p)) return;
        if (!std::isfinite(row.roof) || b.top_alt_m > row.roof) {
          row.roof = b.top_alt_m;
          row.base = b.base_alt_m;
          row.building = k;
        }
      });
    }
    if (finite(p)) {
      for (std::size_t k = 0; k < opt.popups.size(); ++k) {
        const double roof = popup_roofs[k].roof;
        if (!std::isfinite(roof) || !inside(opt.popups[k], p)) continue;
        if (!std::isfinite(row.roof) || roof > row.roof) {
          row.roof = roof;
          row.base = popup_roofs[k].base;
          row.building = map_buildings + k;
        }
      }
    }
    xr.add(row.d);
    yr.add(row.alt);
    yr.add(row.cmd);
    yr.add(row.ground);
    yr.add(row.roof);
    rows.push_back(row);
  }
  for (const Vec3& p : waypoints) yr.add(geometry::altitude_of(p));
  const sim::FlightSummary& s = r.summary;
  const bool collided = s.collided && s.collision.has_value() && std::isfinite(s.collision->position_ned_m.z());
  if (collided) yr.add(geometry::altitude_of(s.collision->position_ned_m));

  if (xr.empty() || !(xr.hi > xr.lo)) xr = Range{0.0, std::max(xr.empty() ? 100.0 : xr.hi, 100.0)};
  xr.lo = 0.0;
  if (yr.empty()) yr = Range{0.0, 100.0};
  {
    const double span = std::max(yr.hi - yr.lo, 10.0);
    yr.lo -= 0.06 * span;
    yr.hi += 0.08 * span;
    if (!(std::isfinite(yr.lo) && std::isfinite(yr.hi) && yr.hi > yr.lo)) yr = Range{0.0, 100.0};
  }
  auto X = [&](double d) { return px(X0 + (d - xr.lo) / (xr.hi - xr.lo) * (X1 - X0)); };
  auto Y = [&](double a) { return px(Y1 - (a - yr.lo) / (yr.hi - yr.lo) * (Y1 - Y0)); };

  std::string out;
  out.reserve(1 << 18);
  open_svg(out, width, height);
  out += "<style>.axis{font-size:12px;fill:#222}.axis-label{font-size:13px;fill:#111}"
         ".marker-label{font-size:12px;font-weight:bold;fill:#111;stroke:#fff;stroke-width:3px;paint-order:stroke}</style>\n";
  out += fmt::format("<defs><clipPath id=\"plot-clip\"><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\"/></clipPath></defs>\n",
                     X0, Y0, X1 - X0, Y1 - Y0);
  out += fmt::format("<rect x=\"0\" y=\"0\" width=\"{:.0f}\" height=\"{:.0f}\" fill=\"#ffffff\"/>\n", width, height);

  {
    const double ty = 44.0;
    const std::string head = opt.title.empty() ? (opt.info && !opt.info->scenario.empty() ? "Altitude profile: " + opt.info->scenario
                                                                                            : std::string("Altitude profile"))
                                               : opt.title;
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"title\">{}</text>\n", X0, ty - 10.0, xml_escape(head));
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"summary\">{}</text>\n", X0, ty + 14.0, xml_escape(summary));
    if (opt.info) out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"params\">{}</text>\n", X0, ty + 34.0, xml_escape(setup));
  }

  // Grid and ticks.
  auto ticks = [](const Range& rg, double approx_count) {
    std::vector<double> out_ticks;
    const double span = rg.hi - rg.lo;
    double step = nice_at_most(span / approx_count);
    if (!(step > 0.0) || !std::isfinite(step)) return out_ticks;
    while (span / step > 2.0 * approx_count) step *= 2.0;
    for (double v = std::ceil(rg.lo / step) * step; v <= rg.hi + 1e-9 * span && out_ticks.size() < 40; v += step)
      out_ticks.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
    return out_ticks;
  };
  out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#f7fafc\"/>\n", X0, Y0, X1 - X0, Y1 - Y0);
  out += "<g id=\"grid\" stroke=\"#dde3ea\" stroke-width=\"1\">\n";
  const std::vector<double> xt = ticks(xr, 8.0), yt = ticks(yr, 6.0);
  for (double d : xt) out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\"/>\n", X(d), Y0, Y1);
  for (double a : yt) out += fmt::format("<line x1=\"{1:.1f}\" y1=\"{0:.1f}\" x2=\"{2:.1f}\" y2=\"{0:.1f}\"/>\n", Y(a), X0, X1);
  out += "</g>\n";

  out += "<g id=\"plot\" clip-path=\"url(#plot-clip)\">\n";
  // Stretches flown while avoiding, shaded behind everything, reaching halfway to the
  // neighbouring samples.
  bool drew_avoiding = false;
  for (std::size_t i = 0; i < rows.size();) {
    if (!rows[i].avoiding) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < rows.size() && rows[j + 1].avoiding) ++j;
    const double d0 = i > 0 ? 0.5 * (rows[i - 1].d + rows[i].d) : rows[i].d;
    const double d1 = j + 1 < rows.size() ? 0.5 * (rows[j].d + rows[j + 1].d) : rows[j].d;
    if (std::isfinite(d0) && std::isfinite(d1)) {
      out += fmt::format("<rect class=\"avoiding\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" "
                         "fill-opacity=\"0.13\"/>\n",
                         X(d0), Y0, std::max(X(d1) - X(d0), 1.0), Y1 - Y0, kAvoidingColour);
      drew_avoiding = true;
    }
    i = j + 1;
  }
  // Terrain under the aircraft, filled down to the bottom of the plot; one polygon per run.
  bool drew_ground = false;
  {
    std::string pts;
    double first_x = 0.0, last_x = 0.0;
    auto flush = [&] {
      if (!pts.empty()) {
        out += fmt::format("<polygon {}class=\"terrain\" points=\"{:.1f},{:.1f} {} {:.1f},{:.1f}\" fill=\"{}\" stroke=\"#8a7650\" "
                           "stroke-width=\"1\"/>\n",
                           drew_ground ? "" : "id=\"terrain\" ", first_x, Y1, pts, last_x, Y1, kGroundFill);
        drew_ground = true;
      }
      pts.clear();
    };
    for (const Row& row : rows) {
      if (!std::isfinite(row.ground) || !std::isfinite(row.d)) {
        flush();
        continue;
      }
      if (pts.empty()) first_x = X(row.d);
      last_x = X(row.d);
      pts += fmt::format("{}{:.1f},{:.1f}", pts.empty() ? "" : " ", X(row.d), Y(row.ground));
    }
    flush();
  }
  // Buildings under the track: one block per run of samples over the same building, reaching
  // halfway to the neighbouring samples.
  bool drew_roofs = false, drew_popup_roofs = false;
  {
    std::string blocks;
    std::size_t i = 0;
    while (i < rows.size()) {
      if (rows[i].building == kNone || !std::isfinite(rows[i].roof)) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j + 1 < rows.size() && rows[j + 1].building == rows[i].building) ++j;
      const double d0 = i > 0 ? 0.5 * (rows[i - 1].d + rows[i].d) : rows[i].d;
      const double d1 = j + 1 < rows.size() ? 0.5 * (rows[j].d + rows[j + 1].d) : rows[j].d;
      const double base = std::isfinite(rows[i].base) ? rows[i].base : yr.lo;
      const double xa = X(d0), xb = X(d1), ya = Y(rows[i].roof), yb = Y(std::max(base, yr.lo));
      if (rows[i].building < map_buildings) {
        const world::Building& b = w.buildings()[rows[i].building];
        blocks += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" stroke=\"#1b2a3a\" "
                              "stroke-width=\"0.8\"><title>{}</title></rect>\n",
                              xa, ya, std::max(xb - xa, 1.0), std::max(yb - ya, 0.0), hex(ramp(kRoofRamp, roofs.t(rows[i].roof))),
                              xml_escape(fmt::format("{}: roof {} m", b.id.empty() ? "building" : b.id, num(rows[i].roof, 1))));
        drew_roofs = true;
      } else {
        const std::size_t k = rows[i].building - map_buildings;
        blocks += fmt::format("<rect class=\"popup-roof\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" "
                              "stroke=\"{}\" stroke-width=\"1.2\"><title>{}</title></rect>\n",
                              xa, ya, std::max(xb - xa, 1.0), std::max(yb - ya, 0.0), kPopupFill, kPopupStroke,
                              xml_escape(fmt::format("{}: pop-up, roof {} m", popup_name(opt.popups[k], k), num(rows[i].roof, 1))));
        drew_popup_roofs = true;
      }
      i = j + 1;
    }
    if (!blocks.empty()) out += "<g id=\"roofs\">\n" + blocks + "</g>\n";
  }
  // A series as polylines, broken where values are missing.
  auto series = [&](const char* id, double Row::*field, const char* colour, double width_px, const char* dash) {
    std::string pts;
    bool drew = false;
    auto flush = [&] {
      if (pts.find(' ') != std::string::npos) {
        out += fmt::format("<polyline {}points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\"{}/>\n",
                           drew ? "" : fmt::format("id=\"{}\" ", id), pts, colour, width_px,
                           dash[0] != '\0' ? fmt::format(" stroke-dasharray=\"{}\"", dash) : "");
        drew = true;
      }
      pts.clear();
    };
    for (const Row& row : rows) {
      const double a = row.*field;
      if (!std::isfinite(a) || !std::isfinite(row.d)) {
        flush();
        continue;
      }
      pts += fmt::format("{}{:.1f},{:.1f}", pts.empty() ? "" : " ", X(row.d), Y(a));
    }
    flush();
    return drew;
  };
  const bool drew_cmd = series("altitude-cmd", &Row::cmd, kCommandColour, 1.6, "7 4");
  const bool drew_alt = series("altitude", &Row::alt, kTrackColour, 2.2, "");
  out += "</g>\n";  // plot

  // Waypoint switches: where the aircraft turned to fly towards the next waypoint.
  std::size_t switches = 0;
  for (const sim::Event& e : r.events) {
    if (e.kind != sim::EventKind::kWaypointSwitch) continue;
    const double d = distance_at(t, dist, e.t_s);
    if (!std::isfinite(d)) continue;
    if (switches++ == 0) out += "<g id=\"waypoint-switches\" stroke=\"#666\" stroke-width=\"1\" stroke-dasharray=\"2 3\">\n";
    // Labels right of the line, or left of it near the plot's right edge.
    const bool near_edge = X(d) + 30.0 > X1;
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\"/>"
                       "<text x=\"{3:.1f}\" y=\"{4:.1f}\" class=\"axis\" stroke=\"none\"{5}>\u2192{6}</text>\n",
                       X(d), Y0, Y1, near_edge ? X(d) - 3.0 : X(d) + 3.0, Y0 + 12.0, near_edge ? " text-anchor=\"end\"" : "",
                       e.waypoint + 1);
  }
  if (switches > 0) out += "</g>\n";

  // The least clearance and the collision.
  const bool has_min_clearance = !t.empty() && std::isfinite(s.min_clearance_m) && std::isfinite(s.min_clearance_position_ned_m.z());
  if (has_min_clearance) {
    const double d = distance_at(t, dist, s.min_clearance_t_s);
    if (std::isfinite(d)) {
      const double cx = X(d), cy = Y(geometry::altitude_of(s.min_clearance_position_ned_m));
      out += fmt::format("<g id=\"min-clearance\"><path d=\"M {0:.1f} {1:.1f} L {2:.1f} {3:.1f} L {0:.1f} {4:.1f} L {5:.1f} {3:.1f} Z\" "
                         "fill=\"{6}\" stroke=\"#333\" stroke-width=\"1.2\"/><text x=\"{7:.1f}\" y=\"{8:.1f}\" class=\"marker-label\">"
                         "{9} m</text></g>\n",
                         cx, cy - 7.0, cx + 7.0, cy, cy + 7.0, cx - 7.0, kClearanceColour, cx + 10.0, cy + 20.0,
                         num(s.min_clearance_m, 1));
    }
  }
  if (collided) {
    const sim::Collision& c = *s.collision;
    double d = distance_at(t, dist, c.t_s);
    if (!std::isfinite(d)) d = xr.hi;
    const double cx = X(d), cy = Y(geometry::altitude_of(c.position_ned_m));
    const double k = 8.0;
    out += fmt::format("<g id=\"collision\"><path d=\"M {0:.1f} {1:.1f} L {2:.1f} {3:.1f} M {0:.1f} {3:.1f} L {2:.1f} {1:.1f}\" "
                       "stroke=\"{4}\" stroke-width=\"3.5\" stroke-linecap=\"round\"/>"
                       "<text x=\"{5:.1f}\" y=\"{6:.1f}\" class=\"marker-label\" fill=\"{4}\">collision: {7}</text></g>\n",
                       cx - k, cy - k, cx + k, cy + k, kCollisionColour, cx + 10.0, cy - 10.0,
                       xml_escape(c.obstacle.empty() ? "obstacle" : c.obstacle));
  }

  // Axes.
  out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#333\" stroke-width=\"1\"/>\n",
                     X0, Y0, X1 - X0, Y1 - Y0);
  out += "<g id=\"axes\">\n";
  for (double d : xt)
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#333\"/>"
                       "<text x=\"{0:.1f}\" y=\"{3:.1f}\" class=\"axis\" text-anchor=\"middle\">{4:g}</text>\n",
                       X(d), Y1, Y1 + 5.0, Y1 + 19.0, d);
  for (double a : yt)
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#333\"/>"
                       "<text x=\"{3:.1f}\" y=\"{4:.1f}\" class=\"axis\" text-anchor=\"end\">{5:g}</text>\n",
                       X0 - 5.0, Y(a), X0, X0 - 8.0, Y(a) + 4.0, a);
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"axis-label\" text-anchor=\"middle\">distance along the ground track (m)</text>\n",
                     0.5 * (X0 + X1), Y1 + 44.0);
  out += fmt::format("<text x=\"{0:.1f}\" y=\"{1:.1f}\" class=\"axis-label\" text-anchor=\"middle\" transform=\"rotate(-90 {0:.1f} {1:.1f})\">"
                     "altitude (m)</text>\n",
                     X0 - 52.0, 0.5 * (Y0 + Y1));
  out += "</g>\n";

  out += "<g id=\"legend\">\n";
  {
    Legend lg{out, X1 + 28.0, X1 + 68.0};
    lg.heading(Y0);
    if (drew_alt) lg.entry(lg.line_symbol(kTrackColour, 2.2, ""), "flown altitude");
    if (drew_cmd) lg.entry(lg.line_symbol(kCommandColour, 1.6, "7 4"), "commanded altitude");
    if (drew_ground)
      lg.entry(fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"30\" height=\"14\" fill=\"{}\" stroke=\"#8a7650\"/>\n", lg.sx,
                           lg.ly - 7.0, kGroundFill),
               "terrain under the aircraft");
    if (drew_roofs) lg.entry(lg.box_symbol(hex(ramp(kRoofRamp, 0.6))), "building under the track");
    if (drew_popup_roofs)
      lg.entry(fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"30\" height=\"14\" fill=\"{}\" stroke=\"{}\" stroke-width=\"1.2\"/>\n",
                           lg.sx, lg.ly - 7.0, kPopupFill, kPopupStroke),
               "pop-up under the track");
    if (drew_avoiding)
      lg.entry(fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"30\" height=\"14\" fill=\"{}\" fill-opacity=\"0.13\" "
                           "stroke=\"#bbb\" stroke-width=\"0.6\"/>\n",
                           lg.sx, lg.ly - 7.0, kAvoidingColour),
               "flown while avoiding");
    if (switches > 0) lg.entry(lg.line_symbol("#666", 1.0, "2 3"), "waypoint switch (\u2192 next)");
    if (has_min_clearance)
      lg.entry(fmt::format("<path d=\"M {0:.1f} {1:.1f} L {2:.1f} {3:.1f} L {0:.1f} {4:.1f} L {5:.1f} {3:.1f} Z\" fill=\"{6}\" "
                           "stroke=\"#333\" stroke-width=\"1.2\"/>\n",
                           lg.sx + 15.0, lg.ly - 7.0, lg.sx + 22.0, lg.ly, lg.ly + 7.0, lg.sx + 8.0, kClearanceColour),
               "least clearance");
    if (collided)
      lg.entry(fmt::format("<path d=\"M {0:.1f} {1:.1f} L {2:.1f} {3:.1f} M {0:.1f} {3:.1f} L {2:.1f} {1:.1f}\" stroke=\"{4}\" "
                           "stroke-width=\"3\"/>\n",
                           lg.sx + 8.0, lg.ly - 7.0, lg.sx + 22.0, lg.ly + 7.0, kCollisionColour),
               "collision");
  }
  out += "</g>\n";
  out += "</svg>\n";
  return out;
} catch (const std::exception&) {
  return svg_failed("the altitude profile");
}

}  // namespace mavoid::report
