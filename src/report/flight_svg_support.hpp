#pragma once
// What the two pictures of a simulated flight share (the ground track of ground_track_svg.cpp
// and the altitude profile of altitude_profile_svg.cpp): their colours, the text of their title
// lines, the pop-ups as with_popups makes them, distance along the track, and the legend symbols
// both draw. Private to the report library.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mavoid/io/path_export.hpp"
#include "mavoid/report/flight_pictures.hpp"
#include "svg_support.hpp"

namespace mavoid::report::flight_svg_detail {

using namespace svg_detail;
using io::FlightInfo;

inline constexpr const char* kTrackColour = "#d81b60";     // flown track: magenta over blue roofs
inline constexpr const char* kPlannedColour = "#f26b1d";   // planned kappa-trajectory, as in plan.svg
inline constexpr const char* kCommandColour = "#2b7a0b";   // commanded altitude
inline constexpr const char* kCollisionColour = "#e00000";
inline constexpr const char* kClearanceColour = "#ffb703";
inline constexpr const char* kWindColour = "#1565c0";
inline constexpr const char* kGroundFill = "#cdbb97";
// The reactive planner's record.
inline constexpr const char* kPopupFill = "#ff9f1c";       // pop-ups: orange boxes, dark outline
inline constexpr const char* kPopupStroke = "#4a2500";
inline constexpr const char* kAvoidColour = "#6a00c8";     // the side flown, its r, the decisions
inline constexpr const char* kAvoidingColour = "#00897b";  // the track flown while avoiding
inline constexpr const char* kSideColour = "#263238";      // triangle sides weighed
inline constexpr const char* kBeamColour = "#2f6db5";      // laser beams, faint
inline constexpr const char* kHitObstacleColour = "#e00000";
inline constexpr const char* kHitKnownColour = "#7a7a7a";
inline constexpr const char* kHitBelowColour = "#4fc3f7";
inline constexpr const char* kResumeColour = "#1b7f3a";
inline constexpr const char* kReplanColour = "#00a86b";    // a mission replanned in flight
inline constexpr const char* kPrismColour = "#c2185b";     // the prisms round laser points it planned round
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The labels at the markers: bold, with a white halo that keeps them legible over the track.
inline constexpr const char* kMarkerLabelStyle =
    ".marker-label{font-size:12px;font-weight:bold;fill:#111;stroke:#fff;stroke-width:3px;paint-order:stroke}";

// A number for the text of a picture, or "n/a" when not finite (no "nan" in a picture).
inline std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

// Indices of the telemetry samples to draw: every stride-th and the last, at most about max.
inline std::vector<std::size_t> decimated(std::size_t n, std::size_t max_points) {
  std::vector<std::size_t> idx;
  if (n == 0) return idx;
  const std::size_t cap = std::max<std::size_t>(max_points, 2);
  const std::size_t stride = (n + cap - 1) / cap;
  for (std::size_t i = 0; i < n; i += std::max<std::size_t>(stride, 1)) idx.push_back(i);
  if (idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}

// The summary line shared by both pictures.
inline std::string flight_summary_text(const sim::FlightResult& r, std::size_t waypoint_count) {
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
inline double wind_from_deg(const Vec3& w) {
  return geometry::rad_to_deg(geometry::wrap_two_pi(std::atan2(w.y(), w.x()) + kPi));
}

// The setup line: model, airspeed, wind, gusts, step, seed and the plan flown.
inline std::string setup_text(const FlightInfo& i) {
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

// The setup line when there is an info to tell it.
inline std::optional<std::string> setup_line(const std::optional<FlightInfo>& info) {
  return info ? std::optional<std::string>(setup_text(*info)) : std::nullopt;
}

// Whether the info gives a steady wind to draw (else the picture shows the telemetry's mean).
inline bool has_steady_wind(const std::optional<FlightInfo>& info) {
  return info && finite(info->wind_steady_ned_mps) && info->wind_steady_ned_mps.head<2>().norm() > 0.0;
}

// The wind to draw: the info's steady wind, else the telemetry's mean (gusts only).
inline Vec3 wind_to_draw(const sim::FlightResult& r, const std::optional<FlightInfo>& info) {
  if (has_steady_wind(info)) return info->wind_steady_ned_mps;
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

// The picture drawn in place of one that threw: the renderers never throw.
inline std::string svg_failed(const char* what) {
  return fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"400\" height=\"60\">"
                     "<text x=\"10\" y=\"30\">{} could not be drawn</text></svg>\n",
                     what);
}

// The first title line: the user's title, else the picture's name and the scenario flown.
inline std::string picture_heading(const std::string& title, const std::optional<FlightInfo>& info, const char* picture) {
  if (!title.empty()) return title;
  return info && !info->scenario.empty() ? picture + std::string(": ") + info->scenario : std::string(picture);
}

// The title lines at x: the heading, the flight in numbers, and the setup when there is one.
inline void draw_title_lines(std::string& out, double x_px, double heading_y_px, double summary_y_px, double setup_y_px,
                             const std::string& heading, const std::string& summary, const std::optional<std::string>& setup) {
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"title\">{}</text>\n", x_px, heading_y_px, xml_escape(heading));
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"summary\">{}</text>\n", x_px, summary_y_px, xml_escape(summary));
  if (setup)
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"params\">{}</text>\n", x_px, setup_y_px, xml_escape(*setup));
}

// Cumulative horizontal distance along the telemetry (non-finite steps add nothing).
inline std::vector<double> along_track_m(const std::vector<sim::TelemetrySample>& t) {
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
inline double distance_at(const std::vector<sim::TelemetrySample>& t, const std::vector<double>& d, double t_s) {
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
inline bool drawable(const sim::PopupBox& p) {
  return finite(p.center_ne_m) && std::isfinite(p.width_n_m) && std::isfinite(p.width_e_m) && p.width_n_m > 0.0 &&
         p.width_e_m > 0.0 && p.width_n_m < 1e7 && p.width_e_m < 1e7;
}

inline std::string popup_name(const sim::PopupBox& p, std::size_t i) {
  return p.id.empty() ? fmt::format("popup {}", i + 1) : p.id;
}

// The pop-ups' ground and roof as with_popups makes them: the lowest ground under the box,
// and height_m above the ground at its centre.
struct PopupRoof {
  double base = kNaN, roof = kNaN;
};
inline PopupRoof popup_roof(const world::World& w, const sim::PopupBox& p) {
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

inline bool inside(const sim::PopupBox& p, const Vec2& q) {
  return std::abs(q.x() - p.center_ne_m.x()) <= 0.5 * p.width_n_m && std::abs(q.y() - p.center_ne_m.y()) <= 0.5 * p.width_e_m;
}

inline const char* decision_class(flight::ReactiveDecision::Kind k) {
  switch (k) {
    case flight::ReactiveDecision::Kind::kAvoid: return "avoid";
    case flight::ReactiveDecision::Kind::kSwitch: return "switch";
    case flight::ReactiveDecision::Kind::kResume: return "resume";
    case flight::ReactiveDecision::Kind::kUntrackable: return "untrackable";
    case flight::ReactiveDecision::Kind::kBlocked: return "blocked";
    case flight::ReactiveDecision::Kind::kReplan: return "replan";
    case flight::ReactiveDecision::Kind::kEscape: return "escape";
    case flight::ReactiveDecision::Kind::kClimb: return "climb";
  }
  return "other";
}

// The legend's symbol of the least clearance: the marker's diamond, a little smaller.
inline std::string least_clearance_symbol(const Legend& lg) {
  return fmt::format("<path d=\"M {0:.1f} {1:.1f} L {2:.1f} {3:.1f} L {0:.1f} {4:.1f} L {5:.1f} {3:.1f} Z\" fill=\"{6}\" "
                     "stroke=\"#333\" stroke-width=\"1.2\"/>\n",
                     lg.sx + 15.0, lg.ly - 7.0, lg.sx + 22.0, lg.ly, lg.ly + 7.0, lg.sx + 8.0, kClearanceColour);
}

// The legend's symbol of the collision: the marker's cross.
inline std::string collision_symbol(const Legend& lg) {
  return fmt::format("<path d=\"M {0:.1f} {1:.1f} L {2:.1f} {3:.1f} M {0:.1f} {3:.1f} L {2:.1f} {1:.1f}\" stroke=\"{4}\" "
                     "stroke-width=\"3\"/>\n",
                     lg.sx + 8.0, lg.ly - 7.0, lg.sx + 22.0, lg.ly + 7.0, kCollisionColour);
}

}  // namespace mavoid::report::flight_svg_detail
