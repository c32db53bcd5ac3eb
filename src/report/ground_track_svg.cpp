// The ground track of a simulated flight on the map, in the look of render_plan_svg (through
// svg_support.hpp). Each layer draws itself and returns what it drew, and the legend lists that.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "flight_svg_support.hpp"
#include "mavoid/report/flight_pictures.hpp"

namespace mavoid::report {

namespace {

using namespace flight_svg_detail;

constexpr std::size_t kAllDecisionsUpTo = 20;       // more than this: details for the first few only
constexpr std::size_t kDetailedDecisions = 6;

// Everything that must be in view: the waypoints, the drawn track samples, the pop-ups, and
// the laser beams only where they lie inside the world's bounds: a 400 m beam into the
// distance is not a reason to shrink the map.
std::vector<Vec2> points_in_view(const world::World& w, const sim::FlightResult& r, const std::vector<Vec3>& waypoints,
                                 const std::vector<std::size_t>& track_samples, const std::vector<sim::PopupBox>& popups) {
  std::vector<Vec2> points;
  for (const Vec3& p : waypoints) points.push_back(geometry::horizontal(p));
  for (std::size_t i : track_samples) points.push_back(geometry::horizontal(r.telemetry[i].position_ned_m));
  for (const sim::PopupBox& p : popups)
    if (drawable(p)) {
      const Vec2 half(0.5 * p.width_n_m, 0.5 * p.width_e_m);
      points.push_back(p.center_ne_m - half);
      points.push_back(p.center_ne_m + half);
    }
  const Box2 bounds = w.bounds().horizontal;
  if (!bounds.empty() && finite(bounds.min) && finite(bounds.max))
    for (const sim::LaserRecord& l : r.laser)
      for (const Vec3& q : {l.origin_ned_m, l.end_ned_m}) {
        const Vec2 h = geometry::horizontal(q);
        if (finite(h) && bounds.contains(h)) points.push_back(h);
      }
  return points;
}

// The area the map shows: the world's, or when the flight left the world's bounds, all of it
// with a little room round it.
Box2 map_area(const world::World& w, const std::vector<Vec2>& in_view) {
  const Box2 area = world_area(w, in_view);
  Box2 grown = area;
  for (const Vec2& p : in_view)
    if (finite(p) && p.cwiseAbs().maxCoeff() < 1e8) grown.extend(p);
  if (grown.min.isApprox(area.min) && grown.max.isApprox(area.max)) return area;
  const double pad_m = 0.03 * std::max((grown.max - grown.min).maxCoeff(), 1.0);
  return usable_area(grown.inflated(pad_m));
}

// How many legend entries the reactive planner's record may add: the page is made tall enough
// for them.
std::size_t reactive_legend_entries(const sim::FlightResult& r, const std::vector<std::size_t>& track_samples,
                                    const std::vector<sim::PopupBox>& popups) {
  bool any_avoiding = false;
  for (std::size_t i : track_samples) any_avoiding = any_avoiding || r.telemetry[i].avoiding;
  const bool any_popup = std::any_of(popups.begin(), popups.end(), [](const sim::PopupBox& p) { return drawable(p); });
  return (any_avoiding ? 1 : 0) + (any_popup ? 1 : 0) + (r.laser.empty() ? 0 : 4) + (r.decisions.empty() ? 0 : 6);
}

// The page: the map under the title lines, the legend column right of it.
struct GroundTrackPage {
  MapView map;
  double margin_px = 0.0;
  double legend_x_px = 0.0;
  double width_px = 0.0, height_px = 0.0;
};

GroundTrackPage lay_out_page(const world::World& w, const sim::FlightResult& r, const std::vector<Vec3>& waypoints,
                             const GroundTrackOptions& opt, const std::vector<std::size_t>& track_samples,
                             const std::string& summary, const std::optional<std::string>& setup) {
  const double map_size_px = std::isfinite(opt.map_size_px) && opt.map_size_px > 50.0 ? opt.map_size_px : 1000.0;
  const double title_height_px = 78.0;
  const double legend_width_px = 250.0;
  GroundTrackPage page;
  page.margin_px = std::isfinite(opt.margin_px) && opt.margin_px >= 0.0 ? opt.margin_px : 40.0;
  const double margin = page.margin_px;
  const Box2 area = map_area(w, points_in_view(w, r, waypoints, track_samples, opt.popups));
  page.map = place_map(area, map_size_px, margin, margin + title_height_px);
  page.legend_x_px = page.map.x0 + page.map.width_px + 28.0;
  // Wide enough for the title lines when the map is narrow.
  page.width_px = std::max({page.legend_x_px + legend_width_px + margin, 2.0 * margin + text_width_px(summary, 14.0),
                            2.0 * margin + text_width_px(setup.value_or(""), 12.0)});
  const std::size_t reactive_entries = reactive_legend_entries(r, track_samples, opt.popups);
  page.height_px = std::max(page.map.y0 + page.map.height_px + 44.0 + margin,
                            page.map.y0 + 760.0 + 22.0 * static_cast<double>(reactive_entries));
  return page;
}

// The terrain and buildings as drawn, for the legend.
struct TerrainAndBuildingsDrawn {
  Range terrain_heights_m;  // empty when flat
  Range roof_altitudes_m;
  bool buildings = false;
  std::size_t overflown_buildings = 0;
  double clearance_m = 0.0;
  double flight_altitude_m = kNaN;
};

// Terrain and the map's buildings, those the aircraft may overfly (roof plus clearance below
// the flight altitude) pale and hatched.
TerrainAndBuildingsDrawn draw_terrain_and_buildings(std::string& out, const world::World& w, const MapView& v,
                                                    const GroundTrackOptions& opt) {
  TerrainAndBuildingsDrawn drawn;
  drawn.flight_altitude_m = opt.flight_altitude_m;
  drawn.clearance_m = std::isfinite(opt.clearance_m) ? opt.clearance_m : 0.0;
  auto overflown = [&](const world::Building& b) {
    return std::isfinite(drawn.flight_altitude_m) && b.top_alt_m + drawn.clearance_m < drawn.flight_altitude_m;
  };
  for (const world::Building& b : w.buildings()) drawn.roof_altitudes_m.add(b.top_alt_m);
  drawn.buildings = !w.buildings().empty();
  drawn.terrain_heights_m = draw_terrain(out, w, v, opt.max_terrain_cells);
  drawn.overflown_buildings = draw_buildings(out, w, v, drawn.roof_altitudes_m, overflown);
  return drawn;
}

// Pop-ups, over the map's buildings: the truth the map did not have. Returns whether any was
// drawn.
bool draw_popups(std::string& out, const world::World& w, const MapView& v, const std::vector<sim::PopupBox>& popups) {
  bool drew = false;
  for (std::size_t i = 0; i < popups.size(); ++i) {
    const sim::PopupBox& p = popups[i];
    if (!drawable(p)) continue;
    if (!drew) out += "<g id=\"popups\" stroke-linejoin=\"round\">\n";
    drew = true;
    const double x0 = px(v.x(p.center_ne_m.y() - 0.5 * p.width_e_m)), x1 = px(v.x(p.center_ne_m.y() + 0.5 * p.width_e_m));
    const double y0 = px(v.y(p.center_ne_m.x() + 0.5 * p.width_n_m)), y1 = px(v.y(p.center_ne_m.x() - 0.5 * p.width_n_m));
    const PopupRoof roof = popup_roof(w, p);
    out += fmt::format("<rect class=\"popup\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" "
                       "fill-opacity=\"0.9\" stroke=\"{}\" stroke-width=\"1.6\"><title>{}: pop-up (not on the map), "
                       "{} x {} m, roof {} m</title></rect>\n",
                       x0, y0, std::max(x1 - x0, 1.0), std::max(y1 - y0, 1.0), kPopupFill, kPopupStroke,
                       xml_escape(popup_name(p, i)), num(p.width_n_m, 1), num(p.width_e_m, 1), num(roof.roof, 1));
  }
  if (drew) out += "</g>\n";
  return drew;
}

// A return's class and colour by what the aircraft took it for; no class for a miss.
struct ReturnLook {
  const char* kind = nullptr;
  const char* colour = nullptr;
};
ReturnLook return_look(flight::ReturnKind seen_as) {
  switch (seen_as) {
    case flight::ReturnKind::kObstacle: return {"obstacle", kHitObstacleColour};
    case flight::ReturnKind::kKnown: return {"known", kHitKnownColour};
    case flight::ReturnKind::kBelow: return {"below", kHitBelowColour};
    case flight::ReturnKind::kMiss: break;
  }
  return {};
}

// The laser shots as drawn: whether any beam, and how many returns of each kind.
struct LaserDrawn {
  bool beams = false;
  std::size_t obstacle_returns = 0, map_returns = 0, below_returns = 0;
};

// Laser shots: the beams faint, decimated when there are many; the returns as dots by what
// the aircraft took them for. Every return taken for an obstacle is drawn.
LaserDrawn draw_laser(std::string& out, const MapView& v, const std::vector<sim::LaserRecord>& laser, std::size_t max_beams) {
  LaserDrawn drawn;
  if (laser.empty()) return drawn;
  const std::size_t cap = std::max<std::size_t>(max_beams, 1);
  const std::size_t stride = (laser.size() + cap - 1) / cap;
  std::string beams, dots;
  for (std::size_t i = 0; i < laser.size(); ++i) {
    const sim::LaserRecord& l = laser[i];
    const Vec2 a = geometry::horizontal(l.origin_ned_m);
    const Vec2 b = geometry::horizontal(l.end_ned_m);
    const bool sampled = i % stride == 0;
    if (sampled && finite(a) && finite(b)) {
      beams += fmt::format("<line class=\"laser-beam{}\" x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\"{}/>\n",
                           l.dropout ? " dropout" : "", px(v.x(a.y())), px(v.y(a.x())), px(v.x(b.y())), px(v.y(b.x())),
                           l.dropout ? " stroke-dasharray=\"2 3\"" : "");
      drawn.beams = true;
    }
    if (!l.hit || l.dropout || !finite(b)) continue;
    const ReturnLook look = return_look(l.seen_as);
    if (look.kind == nullptr) continue;
    const bool obstacle = l.seen_as == flight::ReturnKind::kObstacle;
    if (!obstacle && !sampled) continue;
    (obstacle ? drawn.obstacle_returns : l.seen_as == flight::ReturnKind::kKnown ? drawn.map_returns : drawn.below_returns) += 1;
    dots += fmt::format("<circle class=\"laser-hit {}\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{}\" fill=\"{}\"/>\n", look.kind,
                        px(v.x(b.y())), px(v.y(b.x())), obstacle ? 2.6 : 2.0, look.colour);
  }
  if (!beams.empty())
    out += fmt::format("<g id=\"laser-beams\" stroke=\"{}\" stroke-width=\"0.6\" stroke-opacity=\"0.2\">\n{}</g>\n",
                       kBeamColour, beams);
  if (!dots.empty()) out += "<g id=\"laser-hits\" stroke=\"#ffffff\" stroke-width=\"0.5\">\n" + dots + "</g>\n";
  return drawn;
}

struct PlannedDrawn {
  bool legs = false, trajectory = false;
};

// Planned: the waypoint legs (dashed) and the kappa-trajectory the autopilot was to fly.
PlannedDrawn draw_planned(std::string& out, const MapView& v, const std::vector<Vec3>& waypoints,
                          const std::vector<planning::FlownPiece>& trajectory) {
  PlannedDrawn drawn;
  std::string legs;
  for (const Vec3& p : waypoints)
    if (finite(geometry::horizontal(p))) legs += (legs.empty() ? "" : " ") + v.xy(geometry::horizontal(p));
  drawn.legs = waypoints.size() > 1 && !legs.empty();
  if (drawn.legs)
    out += fmt::format("<polyline id=\"planned-legs\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.2\" "
                       "stroke-dasharray=\"6 4\" stroke-opacity=\"0.85\"/>\n",
                       legs, kLegColour);
  const std::string trajectory_d = flown_path_d(v, trajectory);
  drawn.trajectory = !trajectory_d.empty();
  if (drawn.trajectory)
    out += fmt::format("<path id=\"planned-trajectory\" d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"3.2\" "
                       "stroke-opacity=\"0.6\" stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n",
                       trajectory_d, kPlannedColour);
  return drawn;
}

// Flown: one polyline per run of finite samples, points closer than 0.1 px merged. Returns
// whether any was drawn.
bool draw_flown_track(std::string& out, const MapView& v, const std::vector<sim::TelemetrySample>& telemetry,
                      const std::vector<std::size_t>& track_samples) {
  bool drew = false;
  std::string pts;
  std::string last;
  auto flush = [&] {
    if (pts.find(' ') != std::string::npos) {
      out += fmt::format("<polyline {}class=\"track\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\" "
                         "stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n",
                         drew ? "" : "id=\"track\" ", pts, kTrackColour);
      drew = true;
    }
    pts.clear();
    last.clear();
  };
  for (std::size_t i : track_samples) {
    const Vec2 p = geometry::horizontal(telemetry[i].position_ned_m);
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
  return drew;
}

// Flown while avoiding: the same track over again in the avoidance colour, each run from the
// sample before it so that a short run still shows. Returns whether any run was drawn.
bool draw_track_while_avoiding(std::string& out, const MapView& v, const std::vector<sim::TelemetrySample>& telemetry,
                               const std::vector<std::size_t>& track_samples) {
  bool drew = false;
  std::string pts;
  std::size_t count = 0;
  auto flush = [&] {
    if (count > 1)
      out += fmt::format("<polyline class=\"track-avoiding\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"3.2\" "
                         "stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n",
                         pts, kAvoidingColour);
    drew = drew || count > 1;
    pts.clear();
    count = 0;
  };
  for (std::size_t k = 0; k < track_samples.size(); ++k) {
    const sim::TelemetrySample& t = telemetry[track_samples[k]];
    const Vec2 p = geometry::horizontal(t.position_ned_m);
    if (!t.avoiding || !finite(p)) {
      flush();
      continue;
    }
    if (count == 0 && k > 0) {
      const Vec2 q = geometry::horizontal(telemetry[track_samples[k - 1]].position_ned_m);
      if (finite(q)) {
        pts += v.xy(q);
        ++count;
      }
    }
    pts += (pts.empty() ? "" : " ") + v.xy(p);
    ++count;
  }
  flush();
  return drew;
}

// Whether decision i of decision_count gets its details (the sides weighed, a label): all do
// when there are few, the first few when there are many.
bool detailed(std::size_t i, std::size_t decision_count) {
  return decision_count <= kAllDecisionsUpTo || i < kDetailedDecisions;
}

// A line's end points on the map, as the attributes of an SVG line.
std::string line_ends(const MapView& v, const Vec2& a, const Vec2& b) {
  return fmt::format("x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\"", px(v.x(a.y())), px(v.y(a.x())), px(v.x(b.y())),
                     px(v.y(b.x())));
}

bool same_side(const reactive::AvoidanceSide& a, const reactive::AvoidanceSide& b) {
  return a.point == b.point && a.side == b.side && (a.apex - b.apex).norm() < 1e-6 && (a.end - b.end).norm() < 1e-6;
}

// A side weighed at the decision at t_s, faint when crossed, dashed when not trackable.
std::string weighed_side_line(const MapView& v, double t_s, const reactive::AvoidanceSide& side) {
  const char* what = side.crossed ? " crossed" : !side.trackable ? " untrackable" : "";
  const char* look = side.crossed ? " stroke-opacity=\"0.2\""
                                  : !side.trackable ? " stroke-opacity=\"0.7\" stroke-dasharray=\"4 3\""
                                                    : " stroke-opacity=\"0.7\"";
  return fmt::format("<line class=\"avoid-side{}\" {}{}><title>t = {} s: point {}, {} side{}{}, r at {} m</title></line>\n", what,
                     line_ends(v, side.apex, side.end), look, num(t_s, 1), side.point, side.side < 0 ? "left" : "right",
                     side.crossed ? ", crossed" : "", !side.crossed && !side.trackable ? ", not trackable" : "",
                     num(side.cost_m, 1));
}

// The side a decision chose, to be drawn bold.
std::string flown_side_line(const MapView& v, const flight::ReactiveDecision& d) {
  const reactive::AvoidanceSide& side = d.side;
  return fmt::format("<line class=\"avoid-side chosen\" {}><title>t = {} s: {}, point {}, {} side flown, r at {} m"
                     "</title></line>\n",
                     line_ends(v, side.apex, side.end), num(d.t_s, 1), decision_class(d.kind), side.point,
                     side.side < 0 ? "left" : "right", num(side.cost_m, 1));
}

// The triangle sides as drawn: weighed (trackable), crossed, not trackable, flown.
struct SidesDrawn {
  bool weighed = false, crossed = false, untrackable = false, flown = false;
};

// The triangles weighed at each decision: every side (faint when crossed by another triangle,
// dashed when it cannot be tracked in time), then the side flown, bold.
SidesDrawn draw_triangle_sides(std::string& out, const MapView& v, const std::vector<sim::DecisionRecord>& decisions) {
  SidesDrawn drawn;
  std::string weighed, flown;
  for (std::size_t i = 0; i < decisions.size(); ++i) {
    const sim::DecisionRecord& d = decisions[i];
    if (d.decision.kind == flight::ReactiveDecision::Kind::kResume) continue;
    const bool has_flown = d.decision.has_side && finite(d.decision.side.apex) && finite(d.decision.side.end);
    if (detailed(i, decisions.size())) {
      for (const reactive::AvoidanceSide& side : d.sides) {
        if (!finite(side.apex) || !finite(side.end)) continue;
        if (has_flown && same_side(side, d.decision.side)) continue;
        weighed += weighed_side_line(v, d.decision.t_s, side);
        drawn.weighed = drawn.weighed || (!side.crossed && side.trackable);
        drawn.crossed = drawn.crossed || side.crossed;
        drawn.untrackable = drawn.untrackable || (!side.crossed && !side.trackable);
      }
    }
    if (has_flown) {
      flown += flown_side_line(v, d.decision);
      drawn.flown = true;
    }
  }
  if (!weighed.empty())
    out += fmt::format("<g id=\"avoid-sides\" stroke=\"{}\" stroke-width=\"1.1\" stroke-linecap=\"round\">\n{}</g>\n", kSideColour,
                       weighed);
  if (!flown.empty())
    out += fmt::format("<g id=\"avoid-chosen\" stroke=\"{}\" stroke-width=\"3.4\" stroke-linecap=\"round\">\n{}</g>\n",
                       kAvoidColour, flown);
  return drawn;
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

// The waypoints, numbered when asked. Returns whether there were any (the legend lists them
// even when none could be drawn).
bool draw_waypoints(std::string& out, const MapView& v, const std::vector<Vec3>& waypoints, bool numbered) {
  if (waypoints.empty()) return false;
  out += "<g id=\"waypoints\">\n";
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Vec2 p = geometry::horizontal(waypoints[i]);
    if (!finite(p)) continue;
    out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"#ffffff\" stroke=\"{}\" stroke-width=\"1.5\">"
                       "<title>WP {}: north {} m, east {} m, altitude {} m</title></circle>\n",
                       v.x(p.y()), v.y(p.x()), kLegColour, i + 1, num(p.x(), 1), num(p.y(), 1),
                       num(geometry::altitude_of(waypoints[i]), 1));
    if (numbered)
      out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"wp-label\">{}</text>\n", v.x(p.y()) + 6.0, v.y(p.x()) - 6.0, i + 1);
  }
  out += "</g>\n";
  return true;
}

// Start and end of the flown track: its first and last finite samples. Returns whether there
// were any.
bool draw_track_ends(std::string& out, const MapView& v, const std::vector<sim::TelemetrySample>& telemetry) {
  const sim::TelemetrySample* first = nullptr;
  const sim::TelemetrySample* last = nullptr;
  for (const sim::TelemetrySample& t : telemetry)
    if (finite(geometry::horizontal(t.position_ned_m))) {
      if (first == nullptr) first = &t;
      last = &t;
    }
  if (first == nullptr) return false;
  const Vec2 a = geometry::horizontal(first->position_ned_m);
  const Vec2 b = geometry::horizontal(last->position_ned_m);
  out += fmt::format("<circle id=\"track-start\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"7\" fill=\"{}\" stroke=\"#ffffff\" stroke-width=\"2\">"
                     "<title>start, t = {} s</title></circle>\n",
                     v.x(a.y()), v.y(a.x()), kStartColour, num(first->t_s, 2));
  out += fmt::format("<rect id=\"track-end\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"11\" height=\"11\" fill=\"{}\" stroke=\"#ffffff\" "
                     "stroke-width=\"2\"><title>end, t = {} s</title></rect>\n",
                     v.x(b.y()) - 5.5, v.y(b.x()) - 5.5, kTrackColour, num(last->t_s, 2));
  return true;
}

// The least clearance: a diamond where it was, labelled with it. Returns whether it was drawn.
bool draw_least_clearance(std::string& out, const MapView& v, const sim::FlightResult& r) {
  const sim::FlightSummary& s = r.summary;
  if (r.telemetry.empty() || !std::isfinite(s.min_clearance_m) || !finite(geometry::horizontal(s.min_clearance_position_ned_m)))
    return false;
  const Vec2 p = geometry::horizontal(s.min_clearance_position_ned_m);
  const double cx = px(v.x(p.y())), cy = px(v.y(p.x()));
  out += fmt::format("<g id=\"min-clearance\"><path d=\"M {0:.1f} {1:.1f} L {2:.1f} {3:.1f} L {0:.1f} {4:.1f} L {5:.1f} {3:.1f} Z\" "
                     "fill=\"{6}\" stroke=\"#333\" stroke-width=\"1.2\"><title>least clearance {7} m at t = {8} s, altitude {9} m"
                     "</title></path>",
                     cx, cy - 8.0, cx + 8.0, cy, cy + 8.0, cx - 8.0, kClearanceColour, num(s.min_clearance_m, 2),
                     num(s.min_clearance_t_s, 1), num(geometry::altitude_of(s.min_clearance_position_ned_m), 1));
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"marker-label\">{} m</text></g>\n", cx + 11.0, cy + 16.0,
                     num(s.min_clearance_m, 1));
  return true;
}

// The collision: a red cross on a white one where it was, labelled with what was hit.
// Returns whether it was drawn.
bool draw_collision(std::string& out, const MapView& v, const sim::FlightSummary& s) {
  if (!s.collided || !s.collision.has_value() || !finite(geometry::horizontal(s.collision->position_ned_m))) return false;
  const sim::Collision& c = *s.collision;
  const Vec2 p = geometry::horizontal(c.position_ned_m);
  const double cx = px(v.x(p.y())), cy = px(v.y(p.x()));
  const double k = 9.0;  // half the cross's size, px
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
  return true;
}

// The tracking point r of the side a decision chose.
std::string track_point_marker(const MapView& v, const flight::ReactiveDecision& d) {
  return fmt::format("<circle class=\"track-point\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.6\" fill=\"{}\" stroke=\"#ffffff\" "
                     "stroke-width=\"1.2\"><title>r of the side flown from t = {} s ({})</title></circle>\n",
                     px(v.x(d.side.track_point.y())), px(v.y(d.side.track_point.x())), kAvoidColour, num(d.t_s, 1),
                     d.side.case_one ? "on the turn circle" : "projected onto the side");
}

// Where the aircraft decided, at (cx, cy) px.
std::string decision_marker(double cx, double cy, const flight::ReactiveDecision& d) {
  const bool resume = d.kind == flight::ReactiveDecision::Kind::kResume;
  const char* kind = decision_class(d.kind);
  return fmt::format("<circle class=\"decision {}\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"5\" fill=\"#ffffff\" stroke=\"{}\" "
                     "stroke-width=\"2.6\"><title>{} at t = {} s: {} points considered, course {}\u00b0, \u03c8d {}\u00b0"
                     "</title></circle>\n",
                     kind, cx, cy, resume ? kResumeColour : kAvoidColour, kind, num(d.t_s, 2), d.points_considered,
                     num(geometry::rad_to_deg(d.course_rad), 0), num(geometry::rad_to_deg(d.psi_d_rad), 0));
}

// The label of the decision marked at (cx, cy) px. Empty when it would overprint a label
// already placed (its marker keeps the tooltip); else its anchor joins placed.
std::string decision_label(double cx, double cy, const flight::ReactiveDecision& d, std::vector<Vec2>& placed) {
  const bool resume = d.kind == flight::ReactiveDecision::Kind::kResume;
  // Right of the course on the screen is (cos c, sin c).
  const double c = std::isfinite(d.course_rad) ? d.course_rad : 0.0;
  const double away = (!resume && d.has_side && d.side.side < 0) ? -1.0 : 1.0;
  const double dx = away * std::cos(c), dy = away * std::sin(c);
  const char* anchor = dx > 0.35 ? "start" : dx < -0.35 ? "end" : "middle";
  const Vec2 at(cx + 11.0 * dx, cy + 11.0 * dy + 4.0 + 4.0 * dy);
  if (std::any_of(placed.begin(), placed.end(),
                  [&](const Vec2& q) { return std::abs(q.x() - at.x()) < 70.0 && std::abs(q.y() - at.y()) < 13.0; }))
    return {};
  placed.push_back(at);
  return fmt::format("<text class=\"marker-label decision-label\" x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"{}\" fill=\"{}\">{} {} s"
                     "</text>\n",
                     at.x(), at.y(), anchor, resume ? kResumeColour : kAvoidColour,
                     d.kind == flight::ReactiveDecision::Kind::kSwitch ? "switch" : decision_class(d.kind), num(d.t_s, 1));
}

// The decisions as drawn: any other than resume, any resume.
struct DecisionsDrawn {
  bool decisions = false, resumes = false;
};

// Where the aircraft decided, and the tracking point r of the side it chose; over the other
// markers, labelled on the side flown (away from the obstacle ahead).
DecisionsDrawn draw_decisions(std::string& out, const MapView& v, const std::vector<sim::DecisionRecord>& decisions) {
  DecisionsDrawn drawn;
  if (decisions.empty()) return drawn;
  std::string marks, labels;
  std::vector<Vec2> placed;  // label anchors drawn so far: a label that would overprint one is left out
  for (std::size_t i = 0; i < decisions.size(); ++i) {
    const flight::ReactiveDecision& d = decisions[i].decision;
    const bool resume = d.kind == flight::ReactiveDecision::Kind::kResume;
    if (!resume && d.has_side && finite(d.side.track_point)) marks += track_point_marker(v, d);
    if (!finite(d.position_ne_m)) continue;
    const double cx = px(v.x(d.position_ne_m.y())), cy = px(v.y(d.position_ne_m.x()));
    marks += decision_marker(cx, cy, d);
    (resume ? drawn.resumes : drawn.decisions) = true;
    if (detailed(i, decisions.size())) labels += decision_label(cx, cy, d, placed);
  }
  if (!marks.empty() || !labels.empty()) out += "<g id=\"decisions\">\n" + marks + labels + "</g>\n";
  return drawn;
}

// Wind arrow beside the north arrow, pointing where the air goes; "(mean)" when it is the
// telemetry's mean rather than the setup's steady wind.
void draw_wind_arrow(std::string& out, double legend_x, double map_top, const sim::FlightResult& r,
                     const std::optional<FlightInfo>& info) {
  const Vec3 wind = wind_to_draw(r, info);
  if (!finite(wind) || !(wind.head<2>().norm() > 0.0)) return;
  const double cx = legend_x + 110.0;
  const double cy = map_top + 18.0;
  const Vec2 dir = wind.head<2>().normalized();  // (north, east)
  const double dx = dir.y(), dy = -dir.x();      // on screen
  const double half_length = 16.0;               // px
  const double tx = cx + half_length * dx, ty = cy + half_length * dy;
  const double bx = cx - half_length * dx, by = cy - half_length * dy;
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
                     num(wind_from_deg(wind), 0), has_steady_wind(info) ? "" : " (mean)");
  out += "</g>\n";
}

// What every layer drew, for the legend.
struct GroundTrackDrawn {
  TerrainAndBuildingsDrawn terrain_and_buildings;
  bool popups = false;
  LaserDrawn laser;
  PlannedDrawn planned;
  bool track = false, track_avoiding = false;
  SidesDrawn sides;
  ReplanDrawn replans;
  bool waypoints = false, track_start = false, least_clearance = false, collision = false;
  DecisionsDrawn decisions;
};

// The legend's entries for the flight: its start, the tracks flown and planned, its markers.
void legend_flight_entries(Legend& lg, const GroundTrackDrawn& drawn, double least_clearance_m) {
  if (drawn.track_start) lg.entry(lg.dot_symbol(kStartColour, 7, "#ffffff"), "start of the flight");
  if (drawn.track) lg.entry(lg.line_symbol(kTrackColour, 2.0, ""), "flown ground track");
  if (drawn.track_avoiding) lg.entry(lg.line_symbol(kAvoidingColour, 3.2, ""), "flown while avoiding");
  if (drawn.planned.trajectory) lg.entry(lg.line_symbol(kPlannedColour, 3.2, ""), "planned trajectory (\u03ba-corners)");
  if (drawn.planned.legs) lg.entry(lg.line_symbol(kLegColour, 1.2, "6 4"), "planned waypoint legs");
  if (drawn.waypoints) lg.entry(lg.dot_symbol("#ffffff", 4, kLegColour), "waypoint (numbered)");
  if (drawn.least_clearance)
    lg.entry(least_clearance_symbol(lg), fmt::format("least clearance ({} m)", num(least_clearance_m, 1)));
  if (drawn.collision) lg.entry(collision_symbol(lg), "collision");
}

// The legend's entries for the reactive planner's record: decisions, sides, replans, laser.
void legend_reactive_entries(Legend& lg, const GroundTrackDrawn& drawn) {
  if (drawn.decisions.decisions) lg.entry(lg.dot_symbol("#ffffff", 5, kAvoidColour), "decision (kind, time)");
  if (drawn.sides.flown) {
    lg.entry(lg.line_symbol(kAvoidColour, 3.4, "") +
                 fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.6\" fill=\"{}\" stroke=\"#ffffff\" stroke-width=\"1.2\"/>\n",
                             lg.sx + 30.0, lg.ly, kAvoidColour),
             "side flown, \u2022 its point r");
  }
  if (drawn.sides.weighed) lg.entry(lg.line_symbol(kSideColour, 1.1, ""), "triangle side weighed");
  if (drawn.sides.untrackable) lg.entry(lg.line_symbol(kSideColour, 1.1, "4 3"), "side not trackable in time");
  if (drawn.sides.crossed)
    lg.entry(fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"1.1\" "
                         "stroke-opacity=\"0.3\"/>\n",
                         lg.sx, lg.ly, lg.sx + 30.0, lg.ly, kSideColour),
             "side crossed by a triangle");
  if (drawn.decisions.resumes) lg.entry(lg.dot_symbol("#ffffff", 5, kResumeColour), "resume the mission");
  if (drawn.replans.paths) lg.entry(lg.line_symbol(kReplanColour, 2.6, ""), "mission replanned in flight");
  if (drawn.replans.left) lg.entry(lg.line_symbol(kLegColour, 1.2, "2 3"), "mission it replaced");
  if (drawn.replans.prisms)
    lg.entry(fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"30\" height=\"14\" fill=\"{}\" fill-opacity=\"0.08\" stroke=\"{}\" "
                         "stroke-width=\"0.8\"/>\n",
                         lg.sx, lg.ly - 7.0, kPrismColour, kPrismColour),
             "laser point grown for the replan");
  if (drawn.laser.beams)
    lg.entry(fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"1\" "
                         "stroke-opacity=\"0.5\"/>\n",
                         lg.sx, lg.ly, lg.sx + 30.0, lg.ly, kBeamColour),
             "laser beam");
  if (drawn.laser.obstacle_returns > 0)
    lg.entry(lg.dot_symbol(kHitObstacleColour, 3, "none"), fmt::format("return: new obstacle ({})", drawn.laser.obstacle_returns));
  if (drawn.laser.map_returns > 0) lg.entry(lg.dot_symbol(kHitKnownColour, 3, "none"), "return: on the map");
  if (drawn.laser.below_returns > 0) lg.entry(lg.dot_symbol(kHitBelowColour, 3, "none"), "return: below flight");
}

// The legend's entries for the map: pop-ups, buildings, the overflown ones and the rule that
// made them so, then the colour bars of roofs and terrain.
void legend_map_entries(Legend& lg, const TerrainAndBuildingsDrawn& map, bool popups) {
  if (popups)
    lg.entry(fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"30\" height=\"14\" fill=\"{}\" stroke=\"{}\" stroke-width=\"1.6\"/>\n",
                         lg.sx, lg.ly - 7.0, kPopupFill, kPopupStroke),
             "pop-up (not on the map)");
  if (map.buildings) lg.entry(lg.box_symbol(hex(ramp(kRoofRamp, 0.6))), "building");
  if (map.overflown_buildings > 0) {
    lg.entry(lg.hatched_box_symbol(), fmt::format("below flight altitude ({})", map.overflown_buildings));
    lg.out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"params\">roof + {} m clearance under {} m</text>\n", lg.tx,
                          lg.ly - 4.0, num(map.clearance_m, 1), num(map.flight_altitude_m, 1));
    lg.ly += 16.0;
  }
  lg.ly += 14.0;
  if (!map.roof_altitudes_m.empty())
    lg.ly += colour_bar(lg.out, lg.sx, lg.ly, "roof-ramp", kRoofRamp, map.roof_altitudes_m, "roof altitude (m)");
  if (!map.terrain_heights_m.empty())
    colour_bar(lg.out, lg.sx, lg.ly, "terrain-ramp", kTerrainRamp, map.terrain_heights_m, "terrain height (m)");
}

void draw_legend(std::string& out, double legend_x, double map_top, const GroundTrackDrawn& drawn, const sim::FlightSummary& s) {
  out += "<g id=\"legend\">\n";
  Legend lg{out, legend_x, legend_x + 40.0};
  lg.heading(map_top + 64.0);
  legend_flight_entries(lg, drawn, s.min_clearance_m);
  legend_reactive_entries(lg, drawn);
  legend_map_entries(lg, drawn.terrain_and_buildings, drawn.popups);
  out += "</g>\n";
}

}  // namespace

std::string render_ground_track_svg(const world::World& w, const sim::FlightResult& r, const std::vector<Vec3>& waypoints,
                                    const GroundTrackOptions& opt) try {
  const std::vector<std::size_t> track_samples = decimated(r.telemetry.size(), opt.max_track_points);
  const std::string summary = flight_summary_text(r, waypoints.size());
  const std::optional<std::string> setup = setup_line(opt.info);
  const GroundTrackPage page = lay_out_page(w, r, waypoints, opt, track_samples, summary, setup);
  const MapView& v = page.map;

  std::string out;
  out.reserve(1 << 20);
  open_svg(out, page.width_px, page.height_px);
  out += fmt::format("<style>{}</style>\n", kMarkerLabelStyle);
  map_defs(out, v, page.width_px, page.height_px);
  const double title_top = page.margin_px + 4.0;
  draw_title_lines(out, page.margin_px, title_top + 14.0, title_top + 38.0, title_top + 58.0,
                   picture_heading(opt.title, opt.info, "Flight"), summary, setup);

  GroundTrackDrawn drawn;
  out += "<g id=\"map\" clip-path=\"url(#map-clip)\">\n";
  drawn.terrain_and_buildings = draw_terrain_and_buildings(out, w, v, opt);
  drawn.popups = draw_popups(out, w, v, opt.popups);
  drawn.laser = draw_laser(out, v, r.laser, opt.max_laser_beams);
  drawn.planned = draw_planned(out, v, waypoints, r.planned_trajectory);
  drawn.track = draw_flown_track(out, v, r.telemetry, track_samples);
  drawn.track_avoiding = draw_track_while_avoiding(out, v, r.telemetry, track_samples);
  drawn.sides = draw_triangle_sides(out, v, r.decisions);
  drawn.replans = draw_replans(out, v, r);
  out += "</g>\n";  // map
  frame_map(out, v);

  // Waypoints, markers and labels outside the clip, so that labels at the edge stay whole.
  drawn.waypoints = draw_waypoints(out, v, waypoints, opt.number_waypoints);
  drawn.track_start = draw_track_ends(out, v, r.telemetry);
  drawn.least_clearance = draw_least_clearance(out, v, r);
  drawn.collision = draw_collision(out, v, r.summary);
  drawn.decisions = draw_decisions(out, v, r.decisions);
  draw_scale_bar(out, v);
  draw_north_arrow(out, page.legend_x_px, v.y0);
  draw_wind_arrow(out, page.legend_x_px, v.y0, r, opt.info);
  draw_legend(out, page.legend_x_px, v.y0, drawn, r.summary);
  out += "</svg>\n";
  return out;
} catch (const std::exception&) {
  return svg_failed("the ground track");
}

}  // namespace mavoid::report
