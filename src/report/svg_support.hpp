#pragma once
// Drawing helpers shared by the SVG maps of report (the plan of plan_svg.cpp, the ground track
// of ground_track_svg.cpp, the altitude profile of altitude_profile_svg.cpp), so that every
// map has the same look: north up at one
// scale, terrain underneath with a hillshade, buildings shaded by roof altitude, a scale bar,
// a north arrow and a legend column. Private to the report library.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "mavoid/io/path_export.hpp"
#include "mavoid/planning/kappa.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::report::svg_detail {

using geometry::Box2;
using geometry::kPi;
using geometry::Vec2;
using geometry::Vec3;
using io::xml_escape;

inline bool finite(const Vec2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }
inline bool finite(const Vec3& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

// A pixel coordinate, always finite.
inline double px(double v) { return std::isfinite(v) ? std::clamp(v, -1e6, 1e6) : 0.0; }

// Code points of UTF-8 text.
inline std::size_t code_points(std::string_view text) {
  std::size_t n = 0;
  for (const char c : text) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return n;
}

// Rough width of a line of text in px (Helvetica at the font size; UTF-8 counted by code point).
inline double text_width_px(std::string_view text, double font_px) {
  return 0.55 * font_px * static_cast<double>(code_points(text));
}

struct Rgb {
  double r, g, b;  // 0..255
};

inline std::string hex(const Rgb& c) {
  auto ch = [](double v) {
    if (!std::isfinite(v)) v = 0.0;
    return static_cast<int>(std::lround(std::clamp(v, 0.0, 255.0)));
  };
  return fmt::format("#{:02x}{:02x}{:02x}", ch(c.r), ch(c.g), ch(c.b));
}

template <std::size_t N>
Rgb ramp(const std::array<Rgb, N>& stops, double t) {
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
  const double x = t * static_cast<double>(N - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(x), N - 2);
  const double f = x - static_cast<double>(i);
  const Rgb& a = stops[i];
  const Rgb& b = stops[i + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

// Roofs: light to dark blue, so that taller reads darker and the orange flown path stands out.
inline constexpr std::array<Rgb, 5> kRoofRamp{{{237, 243, 248}, {188, 211, 230}, {127, 168, 207}, {74, 120, 176}, {35, 69, 122}}};
// Terrain: a pale hypsometric ramp from lowland green to upland brown, kept light so that the
// buildings and paths on top stay legible.
inline constexpr std::array<Rgb, 5> kTerrainRamp{{{228, 238, 220}, {206, 222, 178}, {226, 214, 168}, {202, 180, 145}, {170, 150, 130}}};

inline constexpr const char* kFlownColour = "#f26b1d";
inline constexpr const char* kRawColour = "#7b3294";
inline constexpr const char* kLegColour = "#222222";
inline constexpr const char* kTreeColour = "#8c8c8c";
inline constexpr const char* kStartColour = "#2b9348";
inline constexpr const char* kGoalColour = "#d62828";

// Largest of 1, 2, 5 x 10^k not above limit.
inline double nice_at_most(double limit) {
  if (!(limit > 0.0) || !std::isfinite(limit)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(limit)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * p <= limit) return m * p;
  }
  return p;
}

inline std::string length_label(double m) {
  if (m >= 1000.0) return fmt::format("{:g} km", m / 1000.0);
  return fmt::format("{:g} m", m);
}

// Map placement: north up, x = east, y = -north, one scale on both axes.
struct MapView {
  Box2 area;  // (north, east) metres shown
  double scale = 1.0;  // px per metre
  double x0 = 0.0, y0 = 0.0;  // top-left corner of the map, px
  double width_px = 0.0, height_px = 0.0;
  [[nodiscard]] double x(double east_m) const { return x0 + (east_m - area.min.y()) * scale; }
  [[nodiscard]] double y(double north_m) const { return y0 + (area.max.x() - north_m) * scale; }
  [[nodiscard]] std::string xy(const Vec2& ne) const { return fmt::format("{:.1f},{:.1f}", x(ne.y()), y(ne.x())); }
  [[nodiscard]] std::string xy_sp(const Vec2& ne) const { return fmt::format("{:.1f} {:.1f}", x(ne.y()), y(ne.x())); }
};

// A box fit to be shown: a fallback when empty or not finite, and a degenerate axis given the
// other's size so that the scale stays finite.
inline Box2 usable_area(Box2 box) {
  if (box.empty() || !finite(box.min) || !finite(box.max)) box = Box2{Vec2(-1, -1), Vec2(1, 1)};
  const Vec2 size = box.max - box.min;
  const double side = std::max({size.x(), size.y(), 1.0});
  if (size.x() <= 0.0) box = Box2{Vec2(box.min.x() - 0.5 * side, box.min.y()), Vec2(box.min.x() + 0.5 * side, box.max.y())};
  if (size.y() <= 0.0) box = Box2{Vec2(box.min.x(), box.min.y() - 0.5 * side), Vec2(box.max.x(), box.min.y() + 0.5 * side)};
  return box;
}

// The world's bounds when usable, else the box round its buildings and the extra points.
inline Box2 world_area(const world::World& w, const std::vector<Vec2>& extra) {
  Box2 box = w.bounds().horizontal;
  const bool usable = !box.empty() && finite(box.min) && finite(box.max);
  if (!usable) {
    box = Box2{};
    for (const world::Building& b : w.buildings())
      for (const Vec2& v : b.footprint.vertices)
        if (finite(v)) box.extend(v);
    for (const Vec2& p : extra)
      if (finite(p)) box.extend(p);
  }
  return usable_area(box);
}

// Places a map of the area, map_size px along its longer side, with its top-left corner at
// (x0, y0).
inline MapView place_map(const Box2& area, double map_size, double x0, double y0) {
  MapView v;
  v.area = area;
  const Vec2 size = v.area.max - v.area.min;
  v.scale = map_size / std::max(size.x(), size.y());
  v.width_px = size.y() * v.scale;
  v.height_px = size.x() * v.scale;
  v.x0 = x0;
  v.y0 = y0;
  return v;
}

// SVG arcs for one circular arc. A circle's heading-like angle (atan2(east, north)) grows
// clockwise seen from above; with north up on screen that is clockwise on screen too, which
// is SVG's positive-angle direction (its y axis points down), so a positive sweep takes
// sweep-flag 1. Pieces of at most a quarter turn keep large-arc-flag 0 unambiguous and
// let a full circle be drawn.
inline void append_arc(std::string& d, const MapView& v, const geometry::Arc2& arc) {
  const int pieces = std::max(1, static_cast<int>(std::ceil(std::abs(arc.sweep_rad) / (0.5 * kPi) - 1e-9)));
  const double r_px = arc.radius_m * v.scale;
  const int sweep_flag = arc.sweep_rad > 0.0 ? 1 : 0;
  for (int i = 1; i <= pieces; ++i) {
    const Vec2 end = arc.at(static_cast<double>(i) / pieces);
    d += fmt::format(" A {:.2f} {:.2f} 0 0 {} {}", r_px, r_px, sweep_flag, v.xy_sp(end));
  }
}

// Path data of a kappa-trajectory's pieces; pieces with non-finite numbers are left out.
inline std::string flown_path_d(const MapView& v, const std::vector<planning::FlownPiece>& pieces) {
  std::string d;
  std::optional<Vec2> pen;
  for (const planning::FlownPiece& p : pieces) {
    const Vec2 start = p.is_arc ? p.arc.start() : p.segment.a;
    const Vec2 end = p.is_arc ? p.arc.end() : p.segment.b;
    if (!finite(start) || !finite(end) || (p.is_arc && !(std::isfinite(p.arc.radius_m) && std::isfinite(p.arc.sweep_rad))))
      continue;
    if (!pen) {
      d += "M " + v.xy_sp(start);
    } else if ((*pen - start).norm() * v.scale > 0.05) {
      d += " L " + v.xy_sp(start);
    }
    if (p.is_arc && std::abs(p.arc.sweep_rad) > 0.0 && p.arc.radius_m > 0.0) {
      append_arc(d, v, p.arc);
    } else {
      d += " L " + v.xy_sp(end);
    }
    pen = end;
  }
  return d;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double x) {
    if (std::isfinite(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  [[nodiscard]] bool empty() const { return !(lo <= hi); }
  [[nodiscard]] double t(double x) const { return hi > lo ? (x - lo) / (hi - lo) : 0.5; }
};

// Vertical colour bar with ticks; returns the height used.
template <std::size_t N>
double colour_bar(std::string& out, double x, double y, const char* id, const std::array<Rgb, N>& stops,
                  const Range& range, const std::string& label) {
  const double bar_h = 160.0;
  const double bar_w = 16.0;
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"legend-head\">{}</text>\n", x, y, xml_escape(label));
  const double top = y + 10.0;
  out += fmt::format("<defs><linearGradient id=\"{}\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">", id);
  for (std::size_t i = 0; i < N; ++i) {
    out += fmt::format("<stop offset=\"{:.3f}\" stop-color=\"{}\"/>", static_cast<double>(i) / static_cast<double>(N - 1),
                       hex(stops[i]));
  }
  out += "</linearGradient></defs>\n";
  out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"url(#{})\" "
                     "stroke=\"#555\" stroke-width=\"0.6\"/>\n",
                     x, top, bar_w, bar_h, id);
  const double span = range.hi - range.lo;
  const double step = span > 0.0 ? nice_at_most(span / 4.0) : 1.0;
  std::vector<double> ticks;
  if (span > 0.0) {
    for (double t = std::ceil(range.lo / step) * step; t <= range.hi + 1e-9 * span && ticks.size() < 12; t += step)
      ticks.push_back(t);
  }
  if (ticks.empty()) ticks.push_back(range.lo);
  for (double t : ticks) {
    if (std::abs(t) < 1e-9 * step) t = 0.0;  // no "-0" label
    const double ty = top + bar_h * (1.0 - range.t(t));
    out += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#333\" stroke-width=\"0.8\"/>"
                       "<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"legend\">{:g}</text>\n",
                       x + bar_w, ty, x + bar_w + 5.0, ty, x + bar_w + 8.0, ty + 4.0, t);
  }
  return bar_h + 34.0;
}

// The opening tag and the style sheet of every map.
inline void open_svg(std::string& out, double width, double height) {
  out += fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{0:.0f}\" height=\"{1:.0f}\" "
      "viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"Helvetica, Arial, sans-serif\">\n",
      width, height);
  out += "<style>"
         ".title{font-size:19px;font-weight:bold;fill:#111}"
         ".summary{font-size:14px;fill:#222}"
         ".params{font-size:12px;fill:#555}"
         ".legend{font-size:12px;fill:#222}"
         ".legend-head{font-size:13px;font-weight:bold;fill:#111}"
         ".wp-label{font-size:11px;font-weight:bold;fill:#111;stroke:#fff;stroke-width:3px;paint-order:stroke}"
         "</style>\n";
}

// The map's clip path and the hatch of overflown buildings, then a white page.
inline void map_defs(std::string& out, const MapView& v, double width, double height) {
  out += "<defs>\n";
  out += fmt::format("<clipPath id=\"map-clip\"><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\"/></clipPath>\n",
                     v.x0, v.y0, v.width_px, v.height_px);
  out += "<pattern id=\"hatch\" patternUnits=\"userSpaceOnUse\" width=\"7\" height=\"7\" patternTransform=\"rotate(45)\">"
         "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"7\" stroke=\"#7a8a99\" stroke-width=\"1.4\"/></pattern>\n";
  out += "</defs>\n";
  out += fmt::format("<rect x=\"0\" y=\"0\" width=\"{:.0f}\" height=\"{:.0f}\" fill=\"#ffffff\"/>\n", width, height);
}

// Terrain underneath: sampled at cell centres, with a hillshade lit from the north-west so
// that relief reads without a second legend for slope; a plain ground colour when flat.
// Returns the range of heights drawn (empty when flat).
inline Range draw_terrain(std::string& out, const world::World& w, const MapView& v, std::size_t max_terrain_cells) {
  Range terrain_range;
  const Vec2 size = v.area.max - v.area.min;
  if (!w.terrain().is_flat()) {
    // Sampled finer than the posts when the cap allows: the surface is bilinear between them,
    // and posts drawn as flat squares look blockier than the terrain is.
    const double cap = static_cast<double>(std::max<std::size_t>(max_terrain_cells, 2));
    const double longer = std::max(size.x(), size.y());
    const std::size_t nc = std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil(cap * size.y() / longer)));
    const std::size_t nr = std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil(cap * size.x() / longer)));
    const double ce = size.y() / static_cast<double>(nc);
    const double cn = size.x() / static_cast<double>(nr);
    std::vector<double> h(nr * nc);
    for (std::size_t i = 0; i < nr; ++i)
      for (std::size_t j = 0; j < nc; ++j) {
        const Vec2 p(v.area.max.x() - (static_cast<double>(i) + 0.5) * cn, v.area.min.y() + (static_cast<double>(j) + 0.5) * ce);
        h[i * nc + j] = w.terrain().height_at(p);
        terrain_range.add(h[i * nc + j]);
      }
    const Vec3 light = Vec3(-1.0, 1.0, std::sqrt(2.0)).normalized();  // (east, north, up)
    out += "<g id=\"terrain\" shape-rendering=\"crispEdges\">\n";
    for (std::size_t i = 0; i < nr; ++i) {
      std::string run_colour;
      std::size_t run_start = 0;
      auto flush = [&](std::size_t end) {
        if (run_colour.empty()) return;
        out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"/>\n",
                           v.x0 + static_cast<double>(run_start) * ce * v.scale, v.y0 + static_cast<double>(i) * cn * v.scale,
                           static_cast<double>(end - run_start) * ce * v.scale + 0.3, cn * v.scale + 0.3, run_colour);
      };
      for (std::size_t j = 0; j < nc; ++j) {
        const double hij = h[i * nc + j];
        const double dzde = (h[i * nc + std::min(j + 1, nc - 1)] - h[i * nc + (j > 0 ? j - 1 : 0)]) /
                            (ce * static_cast<double>(std::min(j + 1, nc - 1) - (j > 0 ? j - 1 : 0)));
        const double dzdn = (h[(i > 0 ? i - 1 : 0) * nc + j] - h[std::min(i + 1, nr - 1) * nc + j]) /
                            (cn * static_cast<double>(std::min(i + 1, nr - 1) - (i > 0 ? i - 1 : 0)));
        const Vec3 normal = Vec3(-dzde, -dzdn, 1.0).normalized();
        double shade = normal.dot(light) / light.z();
        if (!std::isfinite(shade)) shade = 1.0;
        // Quantised (64 height bands, 128 shade levels) so that runs of equal colour merge
        // into one rect: a 200 x 200 raster shrinks about twofold with no visible banding.
        const double f = std::round(128.0 * std::clamp(0.7 + 0.3 * shade, 0.6, 1.12)) / 128.0;
        Rgb c = ramp(kTerrainRamp, std::round(64.0 * terrain_range.t(hij)) / 64.0);
        c = {c.r * f, c.g * f, c.b * f};
        const std::string colour = hex(c);
        if (colour != run_colour) {
          flush(j);
          run_colour = colour;
          run_start = j;
        }
      }
      flush(nc);
    }
    out += "</g>\n";
  } else {
    out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#f3f1ec\"/>\n", v.x0, v.y0,
                       v.width_px, v.height_px);
  }
  return terrain_range;
}

// Buildings shaded by roof altitude, the overflown ones (pale and hatched) first so that
// blocking ones are never hidden beneath them. Returns how many were drawn as overflown.
inline std::size_t draw_buildings(std::string& out, const world::World& w, const MapView& v, const Range& roofs,
                                  const std::function<bool(const world::Building&)>& overflown,
                                  const char* below_note = " (below flight altitude)") {
  std::size_t overflown_count = 0;
  out += "<g id=\"buildings\" stroke-linejoin=\"round\">\n";
  for (int pass = 0; pass < 2; ++pass) {
    for (const world::Building& b : w.buildings()) {
      const bool low = overflown(b);
      if (low != (pass == 0)) continue;
      std::string pts;
      for (const Vec2& p : b.footprint.vertices)
        if (finite(p)) pts += (pts.empty() ? "" : " ") + v.xy(p);
      if (pts.empty()) continue;
      const std::string fill = hex(ramp(kRoofRamp, roofs.t(b.top_alt_m)));
      const std::string tip = xml_escape(fmt::format("{}: base {:.1f} m, roof {:.1f} m{}", b.id.empty() ? "building" : b.id,
                                                     b.base_alt_m, b.top_alt_m, low ? below_note : ""));
      if (low) {
        ++overflown_count;
        out += fmt::format("<polygon points=\"{}\" fill=\"{}\" fill-opacity=\"0.4\" stroke=\"#8796a5\" stroke-width=\"0.7\" "
                           "stroke-dasharray=\"3 2\"><title>{}</title></polygon>\n",
                           pts, fill, tip);
        out += fmt::format("<polygon points=\"{}\" fill=\"url(#hatch)\" stroke=\"none\" pointer-events=\"none\"/>\n", pts);
      } else {
        out += fmt::format("<polygon points=\"{}\" fill=\"{}\" stroke=\"#1b2a3a\" stroke-width=\"0.8\"><title>{}</title></polygon>\n",
                           pts, fill, tip);
      }
    }
  }
  out += "</g>\n";
  return overflown_count;
}

// The map's frame.
inline void frame_map(std::string& out, const MapView& v) {
  out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#333\" stroke-width=\"1\"/>\n",
                     v.x0, v.y0, v.width_px, v.height_px);
}

// Scale bar below the map's bottom-left corner (inside it would hide a start placed in the
// corner, as the paper's city runs have): about a quarter of the map's width.
inline void draw_scale_bar(std::string& out, const MapView& v) {
  const Vec2 size = v.area.max - v.area.min;
  const double len_m = nice_at_most(0.25 * size.y());
  const double len_px = len_m * v.scale;
  const double bx = v.x0;
  const double by = v.y0 + v.height_px + 30.0;
  out += "<g id=\"scale-bar\">\n";
  out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"6\" fill=\"#222\"/>"
                     "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"6\" fill=\"#ffffff\" stroke=\"#222\" stroke-width=\"1\"/>\n",
                     bx, by, 0.5 * len_px, bx + 0.5 * len_px, by, 0.5 * len_px);
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"legend\" text-anchor=\"middle\">0</text>"
                     "<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"legend\" text-anchor=\"middle\">{}</text>\n",
                     bx, by - 5.0, bx + len_px, by - 5.0, length_label(len_m));
  out += "</g>\n";
}

// North arrow at the head of the legend column, clear of the map.
inline void draw_north_arrow(std::string& out, double legend_x, double map_top) {
  const double ax = legend_x + 20.0;
  const double ay = map_top + 2.0;
  out += "<g id=\"north-arrow\">\n";
  out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"19\" fill=\"#ffffff\" fill-opacity=\"0.85\"/>\n", ax, ay + 16.0);
  out += fmt::format("<path d=\"M {0:.1f} {1:.1f} L {2:.1f} {3:.1f} L {0:.1f} {4:.1f} Z\" fill=\"#222\"/>"
                     "<path d=\"M {0:.1f} {1:.1f} L {5:.1f} {3:.1f} L {0:.1f} {4:.1f} Z\" fill=\"#ffffff\" stroke=\"#222\" stroke-width=\"1\"/>\n",
                     ax, ay + 4.0, ax + 7.0, ay + 30.0, ay + 24.0, ax - 7.0);
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"legend-head\" text-anchor=\"middle\">N</text>\n", ax, ay + 2.0);
  out += "</g>\n";
}

// The legend column's entries: a symbol 30 px wide at sx, its label at tx, one per 22 px.
struct Legend {
  std::string& out;
  double sx = 0.0;
  double tx = 0.0;
  double ly = 0.0;

  void heading(double y) {
    ly = y;
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"legend-head\">Legend</text>\n", sx, ly + 8.0);
    ly += 28.0;
  }
  void entry(const std::string& symbol, const std::string& label) {
    out += symbol;
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"legend\">{}</text>\n", tx, ly + 4.0, xml_escape(label));
    ly += 22.0;
  }
  [[nodiscard]] std::string line_symbol(const char* colour, double width_px, const char* dash) const {
    return fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"{}\"{}/>\n", sx,
                       ly, sx + 30.0, ly, colour, width_px, dash[0] != '\0' ? fmt::format(" stroke-dasharray=\"{}\"", dash) : "");
  }
  [[nodiscard]] std::string dot_symbol(const char* colour, double radius, const char* stroke) const {
    return fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{}\" fill=\"{}\" stroke=\"{}\" stroke-width=\"1.5\"/>\n", sx + 15.0,
                       ly, radius, colour, stroke);
  }
  [[nodiscard]] std::string box_symbol(const std::string& fill) const {
    return fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"30\" height=\"14\" fill=\"{}\" stroke=\"#1b2a3a\" stroke-width=\"0.8\"/>\n",
                       sx, ly - 7.0, fill);
  }
  [[nodiscard]] std::string hatched_box_symbol() const {
    const std::string light = hex(ramp(kRoofRamp, 0.3));
    return fmt::format("<rect x=\"{0:.1f}\" y=\"{1:.1f}\" width=\"30\" height=\"14\" fill=\"{2}\" fill-opacity=\"0.4\" "
                       "stroke=\"#8796a5\" stroke-dasharray=\"3 2\"/><rect x=\"{0:.1f}\" y=\"{1:.1f}\" width=\"30\" height=\"14\" "
                       "fill=\"url(#hatch)\"/>\n",
                       sx, ly - 7.0, light);
  }
};

}  // namespace mavoid::report::svg_detail
