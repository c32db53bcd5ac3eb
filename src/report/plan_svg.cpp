#include "mavoid/report/plan_svg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "mavoid/io/path_export.hpp"
#include "mavoid/planning/kappa.hpp"
#include "svg_support.hpp"

namespace mavoid::report {

namespace {

using io::status_name;

using namespace svg_detail;

Box2 view_area(const world::World& w, const planning::PlanResult& r) {
  std::vector<Vec2> extra;
  for (const Vec3& p : r.waypoints) extra.push_back(geometry::horizontal(p));
  return world_area(w, extra);
}

}  // namespace

std::string render_plan_svg(const world::World& w, const planning::PlanResult& r,
                            const planning::FlightConstraints& flight, const SvgOptions& opt) try {
  const double map_size = std::isfinite(opt.map_size_px) && opt.map_size_px > 50.0 ? opt.map_size_px : 1000.0;
  const double margin = std::isfinite(opt.margin_px) && opt.margin_px >= 0.0 ? opt.margin_px : 40.0;
  const double title_h = 78.0;
  const double legend_w = 250.0;

  const MapView v = place_map(view_area(w, r), map_size, margin, margin + title_h);
  const double legend_x = v.x0 + v.width_px + 28.0;
  const double width = legend_x + legend_w + margin;
  const double scale_bar_h = 44.0;
  const double height = std::max(v.y0 + v.height_px + scale_bar_h + margin, v.y0 + 700.0);

  // The altitude that constant-altitude flight holds, for the overfly shading.
  // NaN when the aircraft flies no single altitude (a plain double: GCC 12 -O3 misreads optional here).
  double flight_alt = std::numeric_limits<double>::quiet_NaN();
  if (flight.mode == planning::AltitudeMode::kConstantAltitude) {
    if (flight.altitude_m != 0.0) {
      flight_alt = flight.altitude_m;
    } else if (!r.waypoints.empty()) {
      flight_alt = geometry::altitude_of(r.waypoints.front());
    } else {
      flight_alt = geometry::altitude_of(r.start);
    }
  }
  const double clearance = std::isfinite(flight.clearance_m) ? flight.clearance_m : 0.0;
  auto overflown = [&](const world::Building& b) {
    return std::isfinite(flight_alt) && b.top_alt_m + clearance < flight_alt;
  };

  Range roofs;
  for (const world::Building& b : w.buildings()) roofs.add(b.top_alt_m);

  std::string out;
  out.reserve(1 << 20);
  open_svg(out, width, height);
  map_defs(out, v, width, height);

  // Title: the user's line, then the plan in numbers, then the parameters that shaped it.
  {
    double ty = margin + 4.0;
    std::string head = opt.title.empty() ? std::string("RRT plan") : opt.title;
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"title\">{}</text>\n", margin, ty + 14.0, xml_escape(head));
    std::string summary = fmt::format("{}: length {:.1f} m, {} waypoints ({} before smoothing), tree {} nodes, {} iterations",
                                      status_name(r.status), r.length_m, r.waypoints.size(), r.raw_waypoints.size(),
                                      r.tree.size(), r.iterations);
    if (!r.found() && !r.message.empty()) summary += " \u2014 " + r.message;
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"summary\">{}</text>\n", margin, ty + 38.0, xml_escape(summary));
    std::string params = fmt::format("{}", planning::to_string(flight.mode));
    if (std::isfinite(flight_alt)) params += fmt::format(" at {:.1f} m", flight_alt);
    params += fmt::format(", turn radius {:g} m, \u03ba = {:g}, clearance {:g} m, {} buildings", flight.turn_radius_m,
                          flight.kappa, flight.clearance_m, w.buildings().size());
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"params\">{}</text>\n", margin, ty + 58.0, xml_escape(params));
  }

  out += "<g id=\"map\" clip-path=\"url(#map-clip)\">\n";

  const Range terrain_range = draw_terrain(out, w, v, opt.max_terrain_cells);

  const std::size_t overflown_count = draw_buildings(out, w, v, roofs, overflown);

  // The RRT tree, parent to child, as one path to keep the file small.
  if (opt.draw_tree && r.tree.size() > 1) {
    std::string d;
    std::size_t edges = 0;
    for (const planning::TreeNode& n : r.tree) {
      if (edges >= opt.max_tree_edges) break;
      if (n.parent < 0 || static_cast<std::size_t>(n.parent) >= r.tree.size()) continue;
      const Vec2 a = geometry::horizontal(r.tree[static_cast<std::size_t>(n.parent)].position);
      const Vec2 b = geometry::horizontal(n.position);
      if (!finite(a) || !finite(b)) continue;
      d += fmt::format("M{}L{}", v.xy_sp(a), v.xy_sp(b));
      ++edges;
    }
    if (!d.empty())
      out += fmt::format("<path id=\"tree\" d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"0.6\" stroke-opacity=\"0.75\"/>\n",
                         d, kTreeColour);
  }

  auto polyline = [&](const std::vector<Vec3>& pts) {
    std::string s;
    for (const Vec3& p : pts)
      if (finite(geometry::horizontal(p))) s += (s.empty() ? "" : " ") + v.xy(geometry::horizontal(p));
    return s;
  };
  if (opt.draw_raw_path && r.raw_waypoints.size() > 1) {
    out += fmt::format("<polyline id=\"raw-path\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.6\" "
                       "stroke-dasharray=\"7 5\"/>\n",
                       polyline(r.raw_waypoints), kRawColour);
  }
  if (r.waypoints.size() > 1) {
    out += fmt::format("<polyline id=\"waypoint-legs\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.1\" "
                       "stroke-opacity=\"0.8\"/>\n",
                       polyline(r.waypoints), kLegColour);
  }

  // The trajectory flown through kappa-corners (paper §III.C).
  bool drew_flown = false;
  if (r.waypoints.size() > 1 && std::isfinite(flight.turn_radius_m) && flight.turn_radius_m > 0.0 &&
      std::isfinite(flight.kappa)) {
    try {
      const std::string d = flown_path_d(v, planning::flown_path(r.waypoints, flight.turn_radius_m, flight.kappa));
      if (!d.empty()) {
        out += fmt::format("<path id=\"flown\" class=\"flown\" d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"3.2\" "
                           "stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n",
                           d, kFlownColour);
        drew_flown = true;
      }
    } catch (const std::exception&) {
      // A path the corner geometry rejects is still drawn as its waypoint legs.
    }
  }

  out += "</g>\n";  // map
  frame_map(out, v);

  // Waypoints and markers outside the clip, so that labels at the map's edge stay whole.
  if (!r.waypoints.empty()) {
    out += "<g id=\"waypoints\">\n";
    for (std::size_t i = 0; i < r.waypoints.size(); ++i) {
      const Vec2 p = geometry::horizontal(r.waypoints[i]);
      if (!finite(p)) continue;
      out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"#ffffff\" stroke=\"{}\" stroke-width=\"1.5\">"
                         "<title>WP {}: north {:.1f} m, east {:.1f} m, altitude {:.1f} m</title></circle>\n",
                         v.x(p.y()), v.y(p.x()), kLegColour, i + 1, p.x(), p.y(), geometry::altitude_of(r.waypoints[i]));
      if (opt.number_waypoints)
        out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"wp-label\">{}</text>\n", v.x(p.y()) + 6.0, v.y(p.x()) - 6.0,
                           i + 1);
    }
    out += "</g>\n";
  }

  auto marker = [&](const Vec3& p, const char* colour, const char* label) {
    const Vec2 q = geometry::horizontal(p);
    if (!finite(q)) return;
    out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"8\" fill=\"{}\" stroke=\"#ffffff\" stroke-width=\"2\">"
                       "<title>{}: north {:.1f} m, east {:.1f} m, altitude {:.1f} m</title></circle>\n",
                       v.x(q.y()), v.y(q.x()), colour, label, q.x(), q.y(), geometry::altitude_of(p));
  };
  marker(r.start, kStartColour, "start");
  marker(r.goal, kGoalColour, "goal");

  draw_scale_bar(out, v);
  draw_north_arrow(out, legend_x, v.y0);

  // Legend.
  out += "<g id=\"legend\">\n";
  {
    Legend lg{out, legend_x, legend_x + 40.0};
    lg.heading(v.y0 + 64.0);
    lg.entry(lg.dot_symbol(kStartColour, 7, "#ffffff"), "start");
    lg.entry(lg.dot_symbol(kGoalColour, 7, "#ffffff"), "goal");
    if (drew_flown) lg.entry(lg.line_symbol(kFlownColour, 3.2, ""), "flown trajectory (\u03ba-corners)");
    lg.entry(lg.dot_symbol("#ffffff", 4, kLegColour), "waypoint (numbered)");
    lg.entry(lg.line_symbol(kLegColour, 1.1, ""), "waypoint legs");
    if (opt.draw_raw_path && r.raw_waypoints.size() > 1) lg.entry(lg.line_symbol(kRawColour, 1.6, "7 5"), "path before smoothing");
    if (opt.draw_tree && r.tree.size() > 1)
      lg.entry(lg.line_symbol(kTreeColour, 0.8, ""), fmt::format("RRT tree ({} nodes)", r.tree.size()));
    if (!w.buildings().empty()) lg.entry(lg.box_symbol(hex(ramp(kRoofRamp, 0.6))), "building (blocks the path)");
    if (overflown_count > 0) {
      lg.entry(lg.hatched_box_symbol(), fmt::format("below flight altitude ({})", overflown_count));
      out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"params\">roof + {:g} m clearance under {:.1f} m</text>\n", lg.tx,
                         lg.ly - 4.0, clearance, flight_alt);
      lg.ly += 16.0;
    }
    lg.ly += 14.0;
    if (!roofs.empty()) {
      lg.ly += colour_bar(out, lg.sx, lg.ly, "roof-ramp", kRoofRamp, roofs, "roof altitude (m)");
    }
    if (!terrain_range.empty()) {
      colour_bar(out, lg.sx, lg.ly, "terrain-ramp", kTerrainRamp, terrain_range, "terrain height (m)");
    }
  }
  out += "</g>\n";
  out += "</svg>\n";
  return out;
} catch (const std::exception&) {
  return {};
}

}  // namespace mavoid::report
