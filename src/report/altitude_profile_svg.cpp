// The altitude profile of a simulated flight: altitude against distance along the ground track.
// Each layer draws itself and returns what it drew, and the legend lists that.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "flight_svg_support.hpp"
#include "mavoid/report/flight_pictures.hpp"

namespace mavoid::report {

namespace {

using namespace flight_svg_detail;

constexpr std::size_t kNoBuilding = std::numeric_limits<std::size_t>::max();

// The page and the plot on it, px.
struct PlotFrame {
  double width_px = 0.0, height_px = 0.0;  // the page
  double left_px = 0.0, right_px = 0.0, top_px = 0.0, bottom_px = 0.0;  // the plot's edges
};

// The plot inside margins, the legend right of it; the page wide enough for the title lines.
PlotFrame place_plot(const AltitudeProfileOptions& opt, const std::string& summary, const std::optional<std::string>& setup) {
  const double left_margin_px = 80.0, right_margin_px = 260.0, top_margin_px = 100.0, bottom_margin_px = 64.0;
  PlotFrame f;
  f.width_px = std::max({std::isfinite(opt.width_px) && opt.width_px >= 400.0 ? opt.width_px : 1200.0,
                         left_margin_px + 40.0 + text_width_px(summary, 14.0),
                         left_margin_px + 40.0 + text_width_px(setup.value_or(""), 12.0)});
  f.height_px = std::isfinite(opt.height_px) && opt.height_px >= 300.0 ? opt.height_px : 560.0;
  f.left_px = left_margin_px;
  f.right_px = f.width_px - right_margin_px;
  f.top_px = top_margin_px;
  f.bottom_px = f.height_px - bottom_margin_px;
  return f;
}

// Per drawn sample: distance, flown and commanded altitude, terrain, and the building under it.
struct ProfileRow {
  double distance_m, altitude_m, commanded_altitude_m, terrain_height_m, roof_alt_m, base_alt_m;
  std::size_t building;  // index into the map's buildings, then the pop-ups after them
  bool avoiding;
};

// Takes into row the highest roof whose footprint holds p: of the map's buildings, then of the
// pop-ups.
void take_roof_under(ProfileRow& row, const Vec2& p, const world::World& w, const std::vector<sim::PopupBox>& popups,
                     const std::vector<PopupRoof>& popup_roofs) {
  if (!w.buildings().empty()) {  // a default-made World has no index to ask
    const Box2 here{p, p};
    w.for_each_building_in(here, [&](std::size_t k) {
      const world::Building& b = w.buildings()[k];
      if (!std::isfinite(b.top_alt_m) || !geometry::contains(b.footprint, p)) return;
      if (!std::isfinite(row.roof_alt_m) || b.top_alt_m > row.roof_alt_m) {
        row.roof_alt_m = b.top_alt_m;
        row.base_alt_m = b.base_alt_m;
        row.building = k;
      }
    });
  }
  for (std::size_t k = 0; k < popups.size(); ++k) {
    const double roof = popup_roofs[k].roof;
    if (!std::isfinite(roof) || !inside(popups[k], p)) continue;
    if (!std::isfinite(row.roof_alt_m) || roof > row.roof_alt_m) {
      row.roof_alt_m = roof;
      row.base_alt_m = popup_roofs[k].base;
      row.building = w.buildings().size() + k;
    }
  }
}

std::vector<ProfileRow> profile_rows(const world::World& w, const std::vector<sim::TelemetrySample>& telemetry,
                                     const std::vector<double>& along_m, const std::vector<std::size_t>& samples,
                                     const std::vector<sim::PopupBox>& popups) {
  std::vector<PopupRoof> popup_roofs;
  for (const sim::PopupBox& p : popups) popup_roofs.push_back(popup_roof(w, p));
  std::vector<ProfileRow> rows;
  rows.reserve(samples.size());
  for (std::size_t i : samples) {
    const sim::TelemetrySample& s = telemetry[i];
    const Vec2 p = geometry::horizontal(s.position_ned_m);
    ProfileRow row{along_m[i], -s.position_ned_m.z(), s.altitude_cmd_m, s.terrain_height_m, kNaN, kNaN, kNoBuilding, s.avoiding};
    if (!std::isfinite(row.terrain_height_m) && finite(p)) row.terrain_height_m = w.terrain().height_at(p);
    if (finite(p)) take_roof_under(row, p, w, popups, popup_roofs);
    rows.push_back(row);
  }
  return rows;
}

// Whether the collision has an altitude to be marked at.
bool collision_markable(const sim::FlightSummary& s) {
  return s.collided && s.collision.has_value() && std::isfinite(s.collision->position_ned_m.z());
}

// Distance along the track from 0 to the last sample's, at least 100 m.
Range distance_range(const std::vector<ProfileRow>& rows) {
  Range distance_m;
  for (const ProfileRow& row : rows) distance_m.add(row.distance_m);
  if (distance_m.empty() || !(distance_m.hi > distance_m.lo))
    distance_m = Range{0.0, std::max(distance_m.empty() ? 100.0 : distance_m.hi, 100.0)};
  distance_m.lo = 0.0;
  return distance_m;
}

// The altitudes of everything drawn, with room below and more above.
Range altitude_range(const std::vector<ProfileRow>& rows, const std::vector<Vec3>& waypoints, const sim::FlightSummary& s) {
  Range altitude_m;
  for (const ProfileRow& row : rows) {
    altitude_m.add(row.altitude_m);
    altitude_m.add(row.commanded_altitude_m);
    altitude_m.add(row.terrain_height_m);
    altitude_m.add(row.roof_alt_m);
  }
  for (const Vec3& p : waypoints) altitude_m.add(geometry::altitude_of(p));
  if (collision_markable(s)) altitude_m.add(geometry::altitude_of(s.collision->position_ned_m));
  if (altitude_m.empty()) altitude_m = Range{0.0, 100.0};
  const double span_m = std::max(altitude_m.hi - altitude_m.lo, 10.0);
  altitude_m.lo -= 0.06 * span_m;
  altitude_m.hi += 0.08 * span_m;
  if (!(std::isfinite(altitude_m.lo) && std::isfinite(altitude_m.hi) && altitude_m.hi > altitude_m.lo))
    altitude_m = Range{0.0, 100.0};
  return altitude_m;
}

// The plot's scales: distance along the track across, altitude up.
struct ProfileAxes {
  PlotFrame frame;
  Range distance_m, altitude_m;
  [[nodiscard]] double x(double d) const {
    return px(frame.left_px + (d - distance_m.lo) / (distance_m.hi - distance_m.lo) * (frame.right_px - frame.left_px));
  }
  [[nodiscard]] double y(double a) const {
    return px(frame.bottom_px - (a - altitude_m.lo) / (altitude_m.hi - altitude_m.lo) * (frame.bottom_px - frame.top_px));
  }
};

// Ticks at 1, 2 or 5 x 10^k across the range, about approx_count of them (at most twice as
// many, and 40).
std::vector<double> axis_ticks(const Range& rg, double approx_count) {
  std::vector<double> ticks;
  const double span = rg.hi - rg.lo;
  double step = nice_at_most(span / approx_count);
  if (!(step > 0.0) || !std::isfinite(step)) return ticks;
  while (span / step > 2.0 * approx_count) step *= 2.0;
  for (double v = std::ceil(rg.lo / step) * step; v <= rg.hi + 1e-9 * span && ticks.size() < 40; v += step)
    ticks.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
  return ticks;
}

struct ProfileTicks {
  std::vector<double> distance_m, altitude_m;
};

// The opening tag and the style sheet, the plot's clip path, and a white page.
void open_profile_svg(std::string& out, const PlotFrame& f) {
  open_svg(out, f.width_px, f.height_px);
  out += "<style>.axis{font-size:12px;fill:#222}.axis-label{font-size:13px;fill:#111}";
  out += kMarkerLabelStyle;
  out += "</style>\n";
  out += fmt::format("<defs><clipPath id=\"plot-clip\"><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\"/></clipPath></defs>\n",
                     f.left_px, f.top_px, f.right_px - f.left_px, f.bottom_px - f.top_px);
  out += fmt::format("<rect x=\"0\" y=\"0\" width=\"{:.0f}\" height=\"{:.0f}\" fill=\"#ffffff\"/>\n", f.width_px, f.height_px);
}

// The plot's background and the grid lines at the ticks.
void draw_grid(std::string& out, const ProfileAxes& axes, const ProfileTicks& ticks) {
  const PlotFrame& f = axes.frame;
  out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#f7fafc\"/>\n", f.left_px, f.top_px,
                     f.right_px - f.left_px, f.bottom_px - f.top_px);
  out += "<g id=\"grid\" stroke=\"#dde3ea\" stroke-width=\"1\">\n";
  for (double d : ticks.distance_m)
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\"/>\n", axes.x(d), f.top_px, f.bottom_px);
  for (double a : ticks.altitude_m)
    out += fmt::format("<line x1=\"{1:.1f}\" y1=\"{0:.1f}\" x2=\"{2:.1f}\" y2=\"{0:.1f}\"/>\n", axes.y(a), f.left_px, f.right_px);
  out += "</g>\n";
}

// The distances a run of rows first..last reaches: halfway to the neighbouring samples.
struct RunReach {
  double from_m, to_m;
};
RunReach run_reach(const std::vector<ProfileRow>& rows, std::size_t first, std::size_t last) {
  const double from_m = first > 0 ? 0.5 * (rows[first - 1].distance_m + rows[first].distance_m) : rows[first].distance_m;
  const double to_m = last + 1 < rows.size() ? 0.5 * (rows[last].distance_m + rows[last + 1].distance_m) : rows[last].distance_m;
  return {from_m, to_m};
}

// Stretches flown while avoiding, shaded behind everything, reaching halfway to the
// neighbouring samples. Returns whether any was drawn.
bool draw_avoiding_stretches(std::string& out, const ProfileAxes& axes, const std::vector<ProfileRow>& rows) {
  bool drew = false;
  for (std::size_t i = 0; i < rows.size();) {
    if (!rows[i].avoiding) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < rows.size() && rows[j + 1].avoiding) ++j;
    const RunReach reach = run_reach(rows, i, j);
    if (std::isfinite(reach.from_m) && std::isfinite(reach.to_m)) {
      out += fmt::format("<rect class=\"avoiding\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" "
                         "fill-opacity=\"0.13\"/>\n",
                         axes.x(reach.from_m), axes.frame.top_px, std::max(axes.x(reach.to_m) - axes.x(reach.from_m), 1.0),
                         axes.frame.bottom_px - axes.frame.top_px, kAvoidingColour);
      drew = true;
    }
    i = j + 1;
  }
  return drew;
}

// Terrain under the aircraft, filled down to the bottom of the plot; one polygon per run.
// Returns whether any was drawn.
bool draw_terrain_profile(std::string& out, const ProfileAxes& axes, const std::vector<ProfileRow>& rows) {
  const double bottom_px = axes.frame.bottom_px;
  bool drew = false;
  std::string pts;
  double first_x = 0.0, last_x = 0.0;
  auto flush = [&] {
    if (!pts.empty()) {
      out += fmt::format("<polygon {}class=\"terrain\" points=\"{:.1f},{:.1f} {} {:.1f},{:.1f}\" fill=\"{}\" stroke=\"#8a7650\" "
                         "stroke-width=\"1\"/>\n",
                         drew ? "" : "id=\"terrain\" ", first_x, bottom_px, pts, last_x, bottom_px, kGroundFill);
      drew = true;
    }
    pts.clear();
  };
  for (const ProfileRow& row : rows) {
    if (!std::isfinite(row.terrain_height_m) || !std::isfinite(row.distance_m)) {
      flush();
      continue;
    }
    if (pts.empty()) first_x = axes.x(row.distance_m);
    last_x = axes.x(row.distance_m);
    pts += fmt::format("{}{:.1f},{:.1f}", pts.empty() ? "" : " ", axes.x(row.distance_m), axes.y(row.terrain_height_m));
  }
  flush();
  return drew;
}

struct RoofsDrawn {
  bool buildings = false, popups = false;
};

// Buildings under the track: one block per run of samples over the same building, reaching
// halfway to the neighbouring samples.
RoofsDrawn draw_roofs_under_track(std::string& out, const ProfileAxes& axes, const std::vector<ProfileRow>& rows,
                                  const world::World& w, const std::vector<sim::PopupBox>& popups) {
  RoofsDrawn drawn;
  Range roof_altitudes_m;
  for (const world::Building& b : w.buildings()) roof_altitudes_m.add(b.top_alt_m);
  const double lowest_m = axes.altitude_m.lo;
  std::string blocks;
  std::size_t i = 0;
  while (i < rows.size()) {
    const ProfileRow& row = rows[i];
    if (row.building == kNoBuilding || !std::isfinite(row.roof_alt_m)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < rows.size() && rows[j + 1].building == row.building) ++j;
    const RunReach reach = run_reach(rows, i, j);
    const double base_m = std::isfinite(row.base_alt_m) ? row.base_alt_m : lowest_m;
    const double xa = axes.x(reach.from_m), xb = axes.x(reach.to_m);
    const double ya = axes.y(row.roof_alt_m), yb = axes.y(std::max(base_m, lowest_m));
    if (row.building < w.buildings().size()) {
      const world::Building& b = w.buildings()[row.building];
      blocks += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" stroke=\"#1b2a3a\" "
                            "stroke-width=\"0.8\"><title>{}</title></rect>\n",
                            xa, ya, std::max(xb - xa, 1.0), std::max(yb - ya, 0.0),
                            hex(ramp(kRoofRamp, roof_altitudes_m.t(row.roof_alt_m))),
                            xml_escape(fmt::format("{}: roof {} m", b.id.empty() ? "building" : b.id, num(row.roof_alt_m, 1))));
      drawn.buildings = true;
    } else {
      const std::size_t k = row.building - w.buildings().size();
      blocks += fmt::format("<rect class=\"popup-roof\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" "
                            "stroke=\"{}\" stroke-width=\"1.2\"><title>{}</title></rect>\n",
                            xa, ya, std::max(xb - xa, 1.0), std::max(yb - ya, 0.0), kPopupFill, kPopupStroke,
                            xml_escape(fmt::format("{}: pop-up, roof {} m", popup_name(popups[k], k), num(row.roof_alt_m, 1))));
      drawn.popups = true;
    }
    i = j + 1;
  }
  if (!blocks.empty()) out += "<g id=\"roofs\">\n" + blocks + "</g>\n";
  return drawn;
}

struct SeriesLook {
  const char* id;
  const char* colour;
  double width_px;
  const char* dash;  // stroke-dasharray, "" for solid
};

// A series as polylines, broken where values are missing. Returns whether any was drawn.
bool draw_series(std::string& out, const ProfileAxes& axes, const std::vector<ProfileRow>& rows, double ProfileRow::*altitude_m,
                 const SeriesLook& look) {
  std::string pts;
  bool drew = false;
  auto flush = [&] {
    if (pts.find(' ') != std::string::npos) {
      out += fmt::format("<polyline {}points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\"{}/>\n",
                         drew ? "" : fmt::format("id=\"{}\" ", look.id), pts, look.colour, look.width_px,
                         look.dash[0] != '\0' ? fmt::format(" stroke-dasharray=\"{}\"", look.dash) : "");
      drew = true;
    }
    pts.clear();
  };
  for (const ProfileRow& row : rows) {
    const double a = row.*altitude_m;
    if (!std::isfinite(a) || !std::isfinite(row.distance_m)) {
      flush();
      continue;
    }
    pts += fmt::format("{}{:.1f},{:.1f}", pts.empty() ? "" : " ", axes.x(row.distance_m), axes.y(a));
  }
  flush();
  return drew;
}

// Waypoint switches: where the aircraft turned to fly towards the next waypoint. Returns how
// many were drawn.
std::size_t draw_waypoint_switches(std::string& out, const ProfileAxes& axes, const sim::FlightResult& r,
                                   const std::vector<double>& along_m) {
  const PlotFrame& f = axes.frame;
  std::size_t switches = 0;
  for (const sim::Event& e : r.events) {
    if (e.kind != sim::EventKind::kWaypointSwitch) continue;
    const double d = distance_at(r.telemetry, along_m, e.t_s);
    if (!std::isfinite(d)) continue;
    if (switches++ == 0) out += "<g id=\"waypoint-switches\" stroke=\"#666\" stroke-width=\"1\" stroke-dasharray=\"2 3\">\n";
    // Labels right of the line, or left of it near the plot's right edge.
    const bool near_edge = axes.x(d) + 30.0 > f.right_px;
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\"/>"
                       "<text x=\"{3:.1f}\" y=\"{4:.1f}\" class=\"axis\" stroke=\"none\"{5}>\u2192{6}</text>\n",
                       axes.x(d), f.top_px, f.bottom_px, near_edge ? axes.x(d) - 3.0 : axes.x(d) + 3.0, f.top_px + 12.0,
                       near_edge ? " text-anchor=\"end\"" : "", e.waypoint + 1);
  }
  if (switches > 0) out += "</g>\n";
  return switches;
}

// The least clearance: a diamond where it was along the track, labelled with it. Returns
// whether the flight has one (listed in the legend even when it could not be placed).
bool draw_least_clearance(std::string& out, const ProfileAxes& axes, const sim::FlightResult& r, const std::vector<double>& along_m) {
  const sim::FlightSummary& s = r.summary;
  if (r.telemetry.empty() || !std::isfinite(s.min_clearance_m) || !std::isfinite(s.min_clearance_position_ned_m.z())) return false;
  const double d = distance_at(r.telemetry, along_m, s.min_clearance_t_s);
  if (!std::isfinite(d)) return true;
  const double cx = axes.x(d), cy = axes.y(geometry::altitude_of(s.min_clearance_position_ned_m));
  out += fmt::format("<g id=\"min-clearance\"><path d=\"M {0:.1f} {1:.1f} L {2:.1f} {3:.1f} L {0:.1f} {4:.1f} L {5:.1f} {3:.1f} Z\" "
                     "fill=\"{6}\" stroke=\"#333\" stroke-width=\"1.2\"/><text x=\"{7:.1f}\" y=\"{8:.1f}\" class=\"marker-label\">"
                     "{9} m</text></g>\n",
                     cx, cy - 7.0, cx + 7.0, cy, cy + 7.0, cx - 7.0, kClearanceColour, cx + 10.0, cy + 20.0, num(s.min_clearance_m, 1));
  return true;
}

// The collision: a red cross where it was along the track (at the end when its time is not
// on it), labelled with what was hit. Returns whether it was drawn.
bool draw_collision(std::string& out, const ProfileAxes& axes, const sim::FlightResult& r, const std::vector<double>& along_m) {
  if (!collision_markable(r.summary)) return false;
  const sim::Collision& c = *r.summary.collision;
  double d = distance_at(r.telemetry, along_m, c.t_s);
  if (!std::isfinite(d)) d = axes.distance_m.hi;
  const double cx = axes.x(d), cy = axes.y(geometry::altitude_of(c.position_ned_m));
  const double k = 8.0;  // half the cross's size, px
  out += fmt::format("<g id=\"collision\"><path d=\"M {0:.1f} {1:.1f} L {2:.1f} {3:.1f} M {0:.1f} {3:.1f} L {2:.1f} {1:.1f}\" "
                     "stroke=\"{4}\" stroke-width=\"3.5\" stroke-linecap=\"round\"/>"
                     "<text x=\"{5:.1f}\" y=\"{6:.1f}\" class=\"marker-label\" fill=\"{4}\">collision: {7}</text></g>\n",
                     cx - k, cy - k, cx + k, cy + k, kCollisionColour, cx + 10.0, cy - 10.0,
                     xml_escape(c.obstacle.empty() ? "obstacle" : c.obstacle));
  return true;
}

// The plot's frame, the ticks with their values, and the axis labels.
void draw_axes(std::string& out, const ProfileAxes& axes, const ProfileTicks& ticks) {
  const PlotFrame& f = axes.frame;
  out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#333\" stroke-width=\"1\"/>\n",
                     f.left_px, f.top_px, f.right_px - f.left_px, f.bottom_px - f.top_px);
  out += "<g id=\"axes\">\n";
  for (double d : ticks.distance_m)
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#333\"/>"
                       "<text x=\"{0:.1f}\" y=\"{3:.1f}\" class=\"axis\" text-anchor=\"middle\">{4:g}</text>\n",
                       axes.x(d), f.bottom_px, f.bottom_px + 5.0, f.bottom_px + 19.0, d);
  for (double a : ticks.altitude_m)
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#333\"/>"
                       "<text x=\"{3:.1f}\" y=\"{4:.1f}\" class=\"axis\" text-anchor=\"end\">{5:g}</text>\n",
                       f.left_px - 5.0, axes.y(a), f.left_px, f.left_px - 8.0, axes.y(a) + 4.0, a);
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"axis-label\" text-anchor=\"middle\">distance along the ground track (m)</text>\n",
                     0.5 * (f.left_px + f.right_px), f.bottom_px + 44.0);
  out += fmt::format("<text x=\"{0:.1f}\" y=\"{1:.1f}\" class=\"axis-label\" text-anchor=\"middle\" transform=\"rotate(-90 {0:.1f} {1:.1f})\">"
                     "altitude (m)</text>\n",
                     f.left_px - 52.0, 0.5 * (f.top_px + f.bottom_px));
  out += "</g>\n";
}

// What every layer drew, for the legend.
struct ProfileDrawn {
  bool avoiding = false, terrain = false;
  RoofsDrawn roofs;
  bool commanded_altitude = false, flown_altitude = false;
  std::size_t waypoint_switches = 0;
  bool least_clearance = false, collision = false;
};

void draw_legend(std::string& out, const PlotFrame& f, const ProfileDrawn& drawn) {
  out += "<g id=\"legend\">\n";
  Legend lg{out, f.right_px + 28.0, f.right_px + 68.0};
  lg.heading(f.top_px);
  if (drawn.flown_altitude) lg.entry(lg.line_symbol(kTrackColour, 2.2, ""), "flown altitude");
  if (drawn.commanded_altitude) lg.entry(lg.line_symbol(kCommandColour, 1.6, "7 4"), "commanded altitude");
  if (drawn.terrain)
    lg.entry(fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"30\" height=\"14\" fill=\"{}\" stroke=\"#8a7650\"/>\n", lg.sx,
                         lg.ly - 7.0, kGroundFill),
             "terrain under the aircraft");
  if (drawn.roofs.buildings) lg.entry(lg.box_symbol(hex(ramp(kRoofRamp, 0.6))), "building under the track");
  if (drawn.roofs.popups)
    lg.entry(fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"30\" height=\"14\" fill=\"{}\" stroke=\"{}\" stroke-width=\"1.2\"/>\n",
                         lg.sx, lg.ly - 7.0, kPopupFill, kPopupStroke),
             "pop-up under the track");
  if (drawn.avoiding)
    lg.entry(fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"30\" height=\"14\" fill=\"{}\" fill-opacity=\"0.13\" "
                         "stroke=\"#bbb\" stroke-width=\"0.6\"/>\n",
                         lg.sx, lg.ly - 7.0, kAvoidingColour),
             "flown while avoiding");
  if (drawn.waypoint_switches > 0) lg.entry(lg.line_symbol("#666", 1.0, "2 3"), "waypoint switch (\u2192 next)");
  if (drawn.least_clearance) lg.entry(least_clearance_symbol(lg), "least clearance");
  if (drawn.collision) lg.entry(collision_symbol(lg), "collision");
  out += "</g>\n";
}

}  // namespace

std::string render_altitude_profile_svg(const world::World& w, const sim::FlightResult& r, const std::vector<Vec3>& waypoints,
                                        const AltitudeProfileOptions& opt) try {
  const std::string summary = flight_summary_text(r, waypoints.size());
  const std::optional<std::string> setup = setup_line(opt.info);
  const PlotFrame frame = place_plot(opt, summary, setup);
  const std::vector<double> along_m = along_track_m(r.telemetry);
  const std::vector<ProfileRow> rows =
      profile_rows(w, r.telemetry, along_m, decimated(r.telemetry.size(), opt.max_points), opt.popups);
  const ProfileAxes axes{frame, distance_range(rows), altitude_range(rows, waypoints, r.summary)};
  const ProfileTicks ticks{axis_ticks(axes.distance_m, 8.0), axis_ticks(axes.altitude_m, 6.0)};

  std::string out;
  out.reserve(1 << 18);
  open_profile_svg(out, frame);
  const double title_y = 44.0;
  draw_title_lines(out, frame.left_px, title_y - 10.0, title_y + 14.0, title_y + 34.0,
                   picture_heading(opt.title, opt.info, "Altitude profile"), summary, setup);
  draw_grid(out, axes, ticks);

  ProfileDrawn drawn;
  out += "<g id=\"plot\" clip-path=\"url(#plot-clip)\">\n";
  drawn.avoiding = draw_avoiding_stretches(out, axes, rows);
  drawn.terrain = draw_terrain_profile(out, axes, rows);
  drawn.roofs = draw_roofs_under_track(out, axes, rows, w, opt.popups);
  drawn.commanded_altitude =
      draw_series(out, axes, rows, &ProfileRow::commanded_altitude_m, {"altitude-cmd", kCommandColour, 1.6, "7 4"});
  drawn.flown_altitude = draw_series(out, axes, rows, &ProfileRow::altitude_m, {"altitude", kTrackColour, 2.2, ""});
  out += "</g>\n";  // plot
  drawn.waypoint_switches = draw_waypoint_switches(out, axes, r, along_m);
  drawn.least_clearance = draw_least_clearance(out, axes, r, along_m);
  drawn.collision = draw_collision(out, axes, r, along_m);
  draw_axes(out, axes, ticks);
  draw_legend(out, frame, drawn);
  out += "</svg>\n";
  return out;
} catch (const std::exception&) {
  return svg_failed("the altitude profile");
}

}  // namespace mavoid::report
