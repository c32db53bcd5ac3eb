#include "mavoid/world/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace mavoid::world {

Box2 HeightGrid::extent() const {
  Box2 box;
  box.extend(Vec2(north_of_row0_m, east_of_col0_m));
  box.extend(Vec2(north_of_row0_m - static_cast<double>(rows - 1) * spacing_north_m,
                  east_of_col0_m + static_cast<double>(cols - 1) * spacing_east_m));
  return box;
}

std::string validate(const HeightGrid& g) {
  if (g.rows < 2 || g.cols < 2) {
    return fmt::format("height grid has {} x {} posts; at least 2 x 2 are needed", g.rows, g.cols);
  }
  if (g.heights_m.size() != g.rows * g.cols) {
    return fmt::format("height grid has {} values for {} x {} posts", g.heights_m.size(), g.rows,
                       g.cols);
  }
  if (!(g.spacing_north_m > 0.0) || !(g.spacing_east_m > 0.0) || !std::isfinite(g.spacing_north_m) ||
      !std::isfinite(g.spacing_east_m)) {
    return fmt::format("height grid spacing ({}, {}) m must be positive and finite",
                       g.spacing_north_m, g.spacing_east_m);
  }
  if (!std::isfinite(g.north_of_row0_m) || !std::isfinite(g.east_of_col0_m)) {
    return "height grid origin is not finite";
  }
  for (std::size_t i = 0; i < g.heights_m.size(); ++i) {
    if (!std::isfinite(g.heights_m[i])) {
      return fmt::format("height grid post (row {}, col {}) is not a finite number", i / g.cols,
                         i % g.cols);
    }
  }
  return {};
}

std::string validate(const GridPlacement& p) {
  if (p.rows < 2 || p.cols < 2) return fmt::format("grid placement has {} x {} lattice nodes; at least 2 x 2 are needed", p.rows, p.cols);
  if (p.nodes.size() != p.rows * p.cols)
    return fmt::format("grid placement has {} nodes for a {} x {} lattice", p.nodes.size(), p.rows, p.cols);
  if (!(p.step_m > 0.0) || !std::isfinite(p.step_m)) return fmt::format("grid placement step {} m must be positive and finite", p.step_m);
  if (!std::isfinite(p.south_m) || !std::isfinite(p.west_m)) return "grid placement origin is not finite";
  for (std::size_t i = 0; i < p.nodes.size(); ++i)
    if (!std::isfinite(p.nodes[i].u) || !std::isfinite(p.nodes[i].v))
      return fmt::format("grid placement node (row {}, col {}) is not finite", i / p.cols, i % p.cols);
  if (!p.extent.min.allFinite() || !p.extent.max.allFinite() || !(p.extent.max.x() > p.extent.min.x()) ||
      !(p.extent.max.y() > p.extent.min.y()))
    return "grid placement extent is empty or not finite";
  if (!(p.max_error_m >= 0.0) || !std::isfinite(p.max_error_m)) return "grid placement error bound is not finite";
  return {};
}

Terrain Terrain::flat(double height_m) {
  Terrain t;
  t.flat_height_m_ = height_m;
  return t;
}

Terrain Terrain::from_grid(HeightGrid grid) {
  if (std::string why = validate(grid); !why.empty()) throw std::invalid_argument(why);
  Terrain t;
  t.grid_ = std::move(grid);
  return t;
}

Terrain Terrain::from_raster(HeightGrid grid, GridPlacement placement) {
  if (std::string why = validate(grid); !why.empty()) throw std::invalid_argument(why);
  if (std::string why = validate(placement); !why.empty()) throw std::invalid_argument(why);
  Terrain t;
  t.grid_ = std::move(grid);
  t.placement_ = std::move(placement);
  return t;
}

Box2 Terrain::extent() const {
  if (is_flat()) {
    const double inf = std::numeric_limits<double>::infinity();
    return Box2{Vec2(-inf, -inf), Vec2(inf, inf)};
  }
  return placement_ ? placement_->extent : grid_.extent();
}

namespace {
// Grid coordinates of an axis-aligned grid: u along columns (east), v along rows (south).
GridCoord to_grid(const HeightGrid& g, const Vec2& ne) {
  return {(ne.y() - g.east_of_col0_m) / g.spacing_east_m, (g.north_of_row0_m - ne.x()) / g.spacing_north_m};
}

// One triangle's affine map of a GridPlacement: grid coordinates of a local point.
struct Affine2 {
  double u0, un, ue, v0, vn, ve;
  [[nodiscard]] GridCoord at(const Vec2& ne) const {
    return {u0 + un * ne.x() + ue * ne.y(), v0 + vn * ne.x() + ve * ne.y()};
  }
};

// Lattice coordinates (x along rows, northwards; y along columns, eastwards) of a local point.
struct LatticeCoord {
  double x, y;
};
LatticeCoord to_lattice(const GridPlacement& p, const Vec2& ne) {
  return {(ne.x() - p.south_m) / p.step_m, (ne.y() - p.west_m) / p.step_m};
}

// The triangle holding lattice point (x, y): its cell, clamped onto the lattice, and which
// half (the one south-east of the diagonal, holding nodes 00, 01, 11, when y' >= x'; node 01
// is one step east of node 00, node 10 one step north).
Affine2 triangle_affine(const GridPlacement& p, double x, double y) {
  const std::size_t i = static_cast<std::size_t>(std::clamp(std::floor(x), 0.0, static_cast<double>(p.rows - 2)));
  const std::size_t j = static_cast<std::size_t>(std::clamp(std::floor(y), 0.0, static_cast<double>(p.cols - 2)));
  const double xa = std::clamp(x - static_cast<double>(i), 0.0, 1.0);
  const double yb = std::clamp(y - static_cast<double>(j), 0.0, 1.0);
  const GridCoord& n00 = p.node(i, j);
  const GridCoord& n01 = p.node(i, j + 1);
  const GridCoord& n10 = p.node(i + 1, j);
  const GridCoord& n11 = p.node(i + 1, j + 1);
  // Within the cell, with alpha north and beta east in [0, 1]:
  //   south-east triangle (beta >= alpha): P = n00 + beta (n01 - n00) + alpha (n11 - n01)
  //   north-west triangle:                 P = n00 + alpha (n10 - n00) + beta (n11 - n10)
  const bool upper = yb >= xa;
  const double du_a = upper ? n11.u - n01.u : n10.u - n00.u;
  const double dv_a = upper ? n11.v - n01.v : n10.v - n00.v;
  const double du_b = upper ? n01.u - n00.u : n11.u - n10.u;
  const double dv_b = upper ? n01.v - n00.v : n11.v - n10.v;
  const double north_i = p.south_m + static_cast<double>(i) * p.step_m;
  const double east_j = p.west_m + static_cast<double>(j) * p.step_m;
  const double inv = 1.0 / p.step_m;
  return {n00.u - (du_a * north_i + du_b * east_j) * inv, du_a * inv, du_b * inv,
          n00.v - (dv_a * north_i + dv_b * east_j) * inv, dv_a * inv, dv_b * inv};
}
// Bilinear patch of cell (r, c): h = h00 + a u + b v + d u v with local u, v in [0, 1].
struct Patch {
  double h00, a, b, d;
  [[nodiscard]] double at(double u, double v) const { return h00 + a * u + b * v + d * u * v; }
};
Patch patch(const HeightGrid& g, std::size_t r, std::size_t c) {
  const double h00 = g.at(r, c);
  const double h01 = g.at(r, c + 1);
  const double h10 = g.at(r + 1, c);
  const double h11 = g.at(r + 1, c + 1);
  return {h00, h01 - h00, h10 - h00, h11 - h01 - h10 + h00};
}
std::size_t clamp_cell(double x, std::size_t n_posts) {
  const double max_cell = static_cast<double>(n_posts - 2);
  return static_cast<std::size_t>(std::clamp(std::floor(x), 0.0, max_cell));
}
}  // namespace

GridCoord grid_coord(const GridPlacement& p, const Vec2& ne) {
  const LatticeCoord l = to_lattice(p, ne);
  return triangle_affine(p, l.x, l.y).at(ne);
}

GridCoord Terrain::grid_coord(const Vec2& ne) const {
  return placement_ ? world::grid_coord(*placement_, ne) : to_grid(grid_, ne);
}

void Terrain::map_pieces(const Vec2& a, const Vec2& b, std::vector<MapPiece>& out) const {
  out.clear();
  if (!placement_) {
    out.push_back({0.0, 1.0, to_grid(grid_, a), to_grid(grid_, b)});
    return;
  }
  const GridPlacement& p = *placement_;
  const LatticeCoord la = to_lattice(p, a);
  const LatticeCoord lb = to_lattice(p, b);
  const double last_x = static_cast<double>(p.rows - 1);
  const double last_y = static_cast<double>(p.cols - 1);
  thread_local std::vector<double> ts;
  ts.clear();
  ts.push_back(0.0);
  ts.push_back(1.0);
  // Where the segment crosses a lattice line x = k or y = k within the lattice (beyond it the
  // cell is clamped, so crossings there change nothing), or a diagonal x - y = k inside it.
  const auto add = [&](double p0, double p1, double lo_k, double hi_k, bool diagonal) {
    if (p0 == p1) return;
    const double lo = std::max(std::ceil(std::min(p0, p1)), lo_k);
    const double hi = std::min(std::floor(std::max(p0, p1)), hi_k);
    for (double k = lo; k <= hi; k += 1.0) {
      const double t = (k - p0) / (p1 - p0);
      if (!(t > 0.0 && t < 1.0)) continue;
      if (diagonal) {
        const double x = la.x + t * (lb.x - la.x), y = la.y + t * (lb.y - la.y);
        if (x < 0.0 || x > last_x || y < 0.0 || y > last_y) continue;
      }
      ts.push_back(t);
    }
  };
  add(la.x, lb.x, 0.0, last_x, false);
  add(la.y, lb.y, 0.0, last_y, false);
  add(la.x - la.y, lb.x - lb.y, -last_y, last_x, true);
  std::sort(ts.begin(), ts.end());
  for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
    const double t0 = ts[k], t1 = ts[k + 1];
    if (t1 <= t0) continue;
    const double tm = 0.5 * (t0 + t1);
    const Affine2 m = triangle_affine(p, la.x + tm * (lb.x - la.x), la.y + tm * (lb.y - la.y));
    out.push_back({t0, t1, m.at(a), m.at(b)});
  }
}

double Terrain::height_at(const Vec2& ne) const {
  if (is_flat()) return flat_height_m_;
  GridCoord gc = grid_coord(ne);
  gc.u = std::clamp(gc.u, 0.0, static_cast<double>(grid_.cols - 1));
  gc.v = std::clamp(gc.v, 0.0, static_cast<double>(grid_.rows - 1));
  const std::size_t c = clamp_cell(gc.u, grid_.cols);
  const std::size_t r = clamp_cell(gc.v, grid_.rows);
  return patch(grid_, r, c).at(gc.u - static_cast<double>(c), gc.v - static_cast<double>(r));
}

template <class Fn>
void Terrain::for_each_cell_piece(const Vec2& a, const Vec2& b, Fn&& fn) const {
  // Parameters where the segment crosses grid lines, then one piece per cell between them,
  // within each piece of the local-to-grid map. Outside the grid the surface is the clamped
  // edge value, i.e. still bilinear in the clamped coordinates, so pieces outside are clamped
  // onto the border cells.
  thread_local std::vector<MapPiece> pieces;
  map_pieces(a, b, pieces);
  thread_local std::vector<double> ts;
  for (const MapPiece& piece : pieces) {
    const GridCoord ga = piece.ga;
    const GridCoord gb = piece.gb;
    ts.clear();
    ts.push_back(piece.t0);
    ts.push_back(piece.t1);
    // Only the grid lines crossed within this piece (p0 + t (p1 - p0) for t in [t0, t1]).
    auto add_crossings = [&](double p0, double p1, std::size_t n_posts) {
      if (p0 == p1) return;
      const double q0 = p0 + piece.t0 * (p1 - p0), q1 = p0 + piece.t1 * (p1 - p0);
      const double lo = std::max(std::ceil(std::min(q0, q1)), 0.0);
      const double hi = std::min(std::floor(std::max(q0, q1)), static_cast<double>(n_posts - 1));
      for (double k = lo; k <= hi; k += 1.0) {
        const double t = (k - p0) / (p1 - p0);
        if (t > piece.t0 && t < piece.t1) ts.push_back(t);
      }
    };
    add_crossings(ga.u, gb.u, grid_.cols);
    add_crossings(ga.v, gb.v, grid_.rows);
    std::sort(ts.begin(), ts.end());
    for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
      const double t0 = ts[i];
      const double t1 = ts[i + 1];
      if (t1 <= t0) continue;
      const double tm = 0.5 * (t0 + t1);
      const double um = ga.u + tm * (gb.u - ga.u);
      const double vm = ga.v + tm * (gb.v - ga.v);
      fn(t0, t1, clamp_cell(um, grid_.cols), clamp_cell(vm, grid_.rows), ga, gb);
    }
  }
}

namespace {
// Height along the segment within one cell as a quadratic in t: h(t) = q0 + q1 t + q2 t^2,
// with the grid coordinates clamped to the grid (constant outside it).
struct Quadratic {
  double q0, q1, q2;
  [[nodiscard]] double at(double t) const { return q0 + (q1 + q2 * t) * t; }
  [[nodiscard]] double slope(double t) const { return q1 + 2.0 * q2 * t; }
};
Quadratic along(const HeightGrid& g, std::size_t c, std::size_t r, const GridCoord& ga,
                const GridCoord& gb, double t0, double t1) {
  const Patch p = patch(g, r, c);
  // Local coordinates u(t) = u0 + du t, v(t) = v0 + dv t; clamp outside the grid by freezing
  // the coordinate that leaves it (then it is constant over the piece).
  double u0 = ga.u - static_cast<double>(c);
  double du = gb.u - ga.u;
  double v0 = ga.v - static_cast<double>(r);
  double dv = gb.v - ga.v;
  const double tm = 0.5 * (t0 + t1);
  if (u0 + du * tm < 0.0 || u0 + du * tm > 1.0) {
    u0 = std::clamp(u0 + du * tm, 0.0, 1.0);
    du = 0.0;
  }
  if (v0 + dv * tm < 0.0 || v0 + dv * tm > 1.0) {
    v0 = std::clamp(v0 + dv * tm, 0.0, 1.0);
    dv = 0.0;
  }
  // h = h00 + a u + b v + d u v, substituting the linear u(t), v(t).
  return {p.at(u0, v0), p.a * du + p.b * dv + p.d * (u0 * dv + v0 * du), p.d * du * dv};
}
double min_on(const Quadratic& q, double t0, double t1, double neg) {
  // Minimum of (linear - q) handled by the caller through neg = -1 ; here min of neg*q.
  double best = std::min(neg * q.at(t0), neg * q.at(t1));
  if (q.q2 != 0.0) {
    const double tv = -q.q1 / (2.0 * q.q2);
    if (tv > t0 && tv < t1) best = std::min(best, neg * q.at(tv));
  }
  return best;
}
}  // namespace

bool Terrain::segment_clear(const Vec3& a, const Vec3& b, double margin_m) const {
  const double alt_a = geometry::altitude_of(a);
  const double alt_b = geometry::altitude_of(b);
  if (is_flat()) return std::min(alt_a, alt_b) - margin_m >= flat_height_m_;
  bool clear = true;
  for_each_cell_piece(geometry::horizontal(a), geometry::horizontal(b),
                      [&](double t0, double t1, std::size_t c, std::size_t r, const GridCoord& ga,
                          const GridCoord& gb) {
                        if (!clear) return;
                        Quadratic q = along(grid_, c, r, ga, gb, t0, t1);
                        // gap(t) = alt(t) - h(t) - margin, a quadratic too.
                        const Quadratic gap{alt_a - margin_m - q.q0, (alt_b - alt_a) - q.q1, -q.q2};
                        if (min_on(gap, t0, t1, 1.0) < 0.0) clear = false;
                      });
  return clear;
}

namespace {
// Smallest tau in [0, len] at which g(tau) = a + b tau + c tau^2 goes below zero (g < 0 at
// tau or just after it), or -1 when g stays >= 0 on [0, len]. Roots by the stable form of the
// quadratic formula (no cancellation between b and the square root).
double first_descent(double a, double b, double c, double len) {
  if (a < 0.0) return 0.0;
  double t = -1.0;
  if (c == 0.0) {
    if (b < 0.0) t = -a / b;
  } else {
    const double disc = b * b - 4.0 * a * c;
    if (disc < 0.0) return -1.0;  // no real root: g keeps the sign of g(0) >= 0
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    if (q == 0.0) {
      t = c < 0.0 ? 0.0 : -1.0;  // b = a = 0: g = c tau^2
    } else {
      double r1 = q / c;
      double r2 = a / q;
      if (r1 > r2) std::swap(r1, r2);
      if (c > 0.0) {
        // Below zero strictly between the roots, which share a sign since g(0) >= 0; a double
        // root only touches.
        if (disc > 0.0 && r1 >= 0.0) t = r1;
      } else {
        t = r2;  // below zero beyond the larger root; r1 <= 0 <= r2 since g(0) >= 0
      }
    }
  }
  return (t >= 0.0 && t <= len) ? t : -1.0;
}
}  // namespace

std::optional<double> Terrain::raycast(const Vec3& origin, const Vec3& direction,
                                       double max_range_m) const {
  const double norm = direction.norm();
  if (!(norm > 0.0) || !std::isfinite(norm) || !(max_range_m >= 0.0) || !std::isfinite(max_range_m) ||
      !origin.allFinite())
    return std::nullopt;
  const Vec3 d = direction / norm;
  const double alt0 = geometry::altitude_of(origin);
  const double climb = -d.z();  // altitude gained per metre along the ray
  if (is_flat()) {
    const double t = first_descent(alt0 - flat_height_m_, climb, 0.0, max_range_m);
    if (t < 0.0) return std::nullopt;
    return t;
  }
  if (!placement_) {
    const GridCoord g0 = to_grid(grid_, geometry::horizontal(origin));
    return raycast_piece(g0, d.y() / grid_.spacing_east_m, -d.x() / grid_.spacing_north_m, alt0, climb, 0.0,
                         max_range_m);
  }
  // Piece by piece of the local-to-grid map, each affine, so the ray is straight in each.
  thread_local std::vector<MapPiece> pieces;
  const Vec2 h0 = geometry::horizontal(origin);
  map_pieces(h0, h0 + geometry::horizontal(d) * max_range_m, pieces);
  for (const MapPiece& piece : pieces) {
    const double du = max_range_m > 0.0 ? (piece.gb.u - piece.ga.u) / max_range_m : 0.0;
    const double dv = max_range_m > 0.0 ? (piece.gb.v - piece.ga.v) / max_range_m : 0.0;
    if (const auto hit = raycast_piece(piece.ga, du, dv, alt0, climb, piece.t0 * max_range_m, piece.t1 * max_range_m))
      return hit;
  }
  return std::nullopt;
}

std::optional<double> Terrain::raycast_piece(const GridCoord& g0, double du, double dv, double alt0, double climb,
                                             double s_begin, double s_end) const {
  // Walk the cells along the ray in continuous grid coordinates. Along each axis the cells
  // are: -1 before the first post, 0 .. n-2 between posts, n-1 past the last post. In the
  // outer ones the surface is the clamped one of height_at: the coordinate freezes at the
  // border of the nearest patch.
  const HeightGrid& g = grid_;
  using Idx = std::ptrdiff_t;
  const Idx last_u = static_cast<Idx>(g.cols) - 1;
  const Idx last_v = static_cast<Idx>(g.rows) - 1;
  const auto cell_of = [](double x, Idx last) -> Idx {
    if (!(x >= 0.0)) return -1;
    if (x >= static_cast<double>(last)) return last;
    return static_cast<Idx>(std::floor(x));
  };
  const double inf = std::numeric_limits<double>::infinity();
  // Ray parameter where the coordinate x0 + s dx leaves cell k, or +inf when it never does.
  const auto next_cross = [inf](double x0, double dx, Idx k, Idx last) {
    if (dx > 0.0 && k + 1 <= last) return (static_cast<double>(k + 1) - x0) / dx;
    if (dx < 0.0 && k >= 0) return (static_cast<double>(k) - x0) / dx;
    return inf;
  };
  Idx ku = cell_of(g0.u + s_begin * du, last_u);
  Idx kv = cell_of(g0.v + s_begin * dv, last_v);
  double su = next_cross(g0.u, du, ku, last_u);
  double sv = next_cross(g0.v, dv, kv, last_v);
  double s_in = s_begin;
  while (true) {
    // Never before s_in: a crossing computed a rounding error short of the piece's start.
    const double s_out = std::max(s_in, std::min({su, sv, s_end}));
    const std::size_t pc = static_cast<std::size_t>(std::clamp<Idx>(ku, 0, last_u - 1));
    const std::size_t pr = static_cast<std::size_t>(std::clamp<Idx>(kv, 0, last_v - 1));
    const double alt_in = alt0 + s_in * climb;
    const double alt_low = std::min(alt_in, alt0 + s_out * climb);
    const double post_high = std::max({g.at(pr, pc), g.at(pr, pc + 1), g.at(pr + 1, pc), g.at(pr + 1, pc + 1)});
    // The bilinear patch lies within its posts' range: a ray above the highest post is clear.
    if (alt_low < post_high) {
      const Patch p = patch(g, pr, pc);
      double ul = 0.0;
      double dul = 0.0;
      if (ku == last_u) {
        ul = 1.0;
      } else if (ku >= 0) {
        ul = std::clamp(g0.u + s_in * du - static_cast<double>(pc), 0.0, 1.0);
        dul = du;
      }
      double vl = 0.0;
      double dvl = 0.0;
      if (kv == last_v) {
        vl = 1.0;
      } else if (kv >= 0) {
        vl = std::clamp(g0.v + s_in * dv - static_cast<double>(pr), 0.0, 1.0);
        dvl = dv;
      }
      // gap(tau) = altitude - surface at s = s_in + tau: the bilinear patch along a line.
      const double h1 = p.a * dul + p.b * dvl + p.d * (ul * dvl + vl * dul);
      const double h2 = p.d * dul * dvl;
      const double tau = first_descent(alt_in - p.at(ul, vl), climb - h1, -h2, s_out - s_in);
      if (tau >= 0.0) return std::min(s_in + tau, s_end);
    }
    if (s_out >= s_end) return std::nullopt;
    if (su <= s_out) {
      ku += du > 0.0 ? 1 : -1;
      su = next_cross(g0.u, du, ku, last_u);
    }
    if (sv <= s_out) {
      kv += dv > 0.0 ? 1 : -1;
      sv = next_cross(g0.v, dv, kv, last_v);
    }
    s_in = s_out;
  }
}

std::pair<double, double> Terrain::height_range_along(const Vec2& a, const Vec2& b) const {
  if (is_flat()) return {flat_height_m_, flat_height_m_};
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for_each_cell_piece(a, b, [&](double t0, double t1, std::size_t c, std::size_t r,
                                const GridCoord& ga, const GridCoord& gb) {
    const Quadratic q = along(grid_, c, r, ga, gb, t0, t1);
    lo = std::min(lo, min_on(q, t0, t1, 1.0));
    hi = std::max(hi, -min_on(q, t0, t1, -1.0));
  });
  return {lo, hi};
}

double Terrain::max_grade_along(const Vec2& a, const Vec2& b) const {
  const double len = (b - a).norm();
  if (is_flat() || len <= 0.0) return 0.0;
  double worst = 0.0;
  for_each_cell_piece(a, b, [&](double t0, double t1, std::size_t c, std::size_t r,
                                const GridCoord& ga, const GridCoord& gb) {
    const Quadratic q = along(grid_, c, r, ga, gb, t0, t1);
    worst = std::max({worst, std::abs(q.slope(t0)), std::abs(q.slope(t1))});
  });
  return worst / len;
}

template <class Pick>
double Terrain::extreme_in(const Box2& box, double init, Pick pick) const {
  const HeightGrid& g = grid_;
  // The grid-coordinate bounds of the box's image. Under the axis-aligned map that is its
  // corners'; under a placement, the image of each triangle's part of the box is the convex
  // hull of the images of that part's vertices (box corners, lattice nodes inside the box,
  // and the points where the box's edges cross the lattice's lines), all gathered here.
  double u_lo = std::numeric_limits<double>::infinity(), u_hi = -u_lo, v_lo = u_lo, v_hi = -u_lo;
  const auto take = [&](const GridCoord& c) {
    u_lo = std::min(u_lo, c.u);
    u_hi = std::max(u_hi, c.u);
    v_lo = std::min(v_lo, c.v);
    v_hi = std::max(v_hi, c.v);
  };
  if (!box.min.allFinite() || !box.max.allFinite()) {
    take({0.0, 0.0});
    take({static_cast<double>(g.cols - 1), static_cast<double>(g.rows - 1)});
  } else if (!placement_) {
    take(to_grid(g, Vec2(box.max.x(), box.min.y())));  // north-west corner
    take(to_grid(g, Vec2(box.min.x(), box.max.y())));  // south-east corner
  } else {
    const GridPlacement& p = *placement_;
    const Vec2 corners[4] = {box.min, Vec2(box.min.x(), box.max.y()), box.max, Vec2(box.max.x(), box.min.y())};
    thread_local std::vector<MapPiece> pieces;
    for (int k = 0; k < 4; ++k) {
      map_pieces(corners[k], corners[(k + 1) % 4], pieces);
      for (const MapPiece& m : pieces) {
        take({m.ga.u + m.t0 * (m.gb.u - m.ga.u), m.ga.v + m.t0 * (m.gb.v - m.ga.v)});
        take({m.ga.u + m.t1 * (m.gb.u - m.ga.u), m.ga.v + m.t1 * (m.gb.v - m.ga.v)});
      }
    }
    const LatticeCoord lo = to_lattice(p, box.min);
    const LatticeCoord hi = to_lattice(p, box.max);
    const double i0 = std::max(std::ceil(lo.x), 0.0), i1 = std::min(std::floor(hi.x), static_cast<double>(p.rows - 1));
    const double j0 = std::max(std::ceil(lo.y), 0.0), j1 = std::min(std::floor(hi.y), static_cast<double>(p.cols - 1));
    for (double i = i0; i <= i1; i += 1.0)
      for (double j = j0; j <= j1; j += 1.0) take(p.node(static_cast<std::size_t>(i), static_cast<std::size_t>(j)));
  }
  const auto clamp_post = [](double x, std::size_t n) {
    return static_cast<std::size_t>(std::clamp(x, 0.0, static_cast<double>(n - 1)));
  };
  const std::size_t c0 = clamp_post(std::floor(u_lo), g.cols);
  const std::size_t c1 = clamp_post(std::ceil(u_hi), g.cols);
  const std::size_t r0 = clamp_post(std::floor(v_lo), g.rows);
  const std::size_t r1 = clamp_post(std::ceil(v_hi), g.rows);
  double best = init;
  for (std::size_t r = r0; r <= r1; ++r) {
    for (std::size_t c = c0; c <= c1; ++c) best = pick(best, g.at(r, c));
  }
  return best;
}

double Terrain::max_height_in(const Box2& box) const {
  if (is_flat()) return flat_height_m_;
  return extreme_in(box, -std::numeric_limits<double>::infinity(),
                    [](double x, double y) { return std::max(x, y); });
}

double Terrain::min_height_in(const Box2& box) const {
  if (is_flat()) return flat_height_m_;
  return extreme_in(box, std::numeric_limits<double>::infinity(),
                    [](double x, double y) { return std::min(x, y); });
}

HeightGrid upper_bound_grid(const Terrain& t, double spacing_m, double max_posts) {
  if (t.is_flat()) throw std::invalid_argument("upper_bound_grid: the terrain is flat");
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m))
    throw std::invalid_argument(fmt::format("upper_bound_grid: spacing {} m must be positive and finite", spacing_m));
  const Box2 ext = t.extent();
  const double rows_d = std::ceil((ext.max.x() - ext.min.x()) / spacing_m) + 1.0;
  const double cols_d = std::ceil((ext.max.y() - ext.min.y()) / spacing_m) + 1.0;
  if (rows_d * cols_d > max_posts)
    throw std::invalid_argument(fmt::format("upper_bound_grid: {:.0f} x {:.0f} posts is more than {:.0e}", rows_d, cols_d, max_posts));
  HeightGrid g;
  g.rows = static_cast<std::size_t>(std::max(rows_d, 2.0));
  g.cols = static_cast<std::size_t>(std::max(cols_d, 2.0));
  g.spacing_north_m = g.spacing_east_m = spacing_m;
  g.north_of_row0_m = ext.max.x();
  g.east_of_col0_m = ext.min.y();
  // The highest point of t over each cell (bilinear extremes lie at t's posts, which
  // max_height_in finds), then each post the highest of the cells around it.
  std::vector<double> cell_max((g.rows - 1) * (g.cols - 1));
  for (std::size_t r = 0; r + 1 < g.rows; ++r) {
    for (std::size_t c = 0; c + 1 < g.cols; ++c) {
      const double north = g.north_of_row0_m - static_cast<double>(r) * spacing_m;
      const double east = g.east_of_col0_m + static_cast<double>(c) * spacing_m;
      Box2 cell;
      cell.extend(Vec2(north, east));
      cell.extend(Vec2(north - spacing_m, east + spacing_m));
      cell_max[r * (g.cols - 1) + c] = t.max_height_in(cell);
    }
  }
  g.heights_m.assign(g.rows * g.cols, -std::numeric_limits<double>::infinity());
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      double& h = g.heights_m[r * g.cols + c];
      for (std::size_t cr = (r > 0 ? r - 1 : 0); cr <= std::min(r, g.rows - 2); ++cr)
        for (std::size_t cc = (c > 0 ? c - 1 : 0); cc <= std::min(c, g.cols - 2); ++cc)
          h = std::max(h, cell_max[cr * (g.cols - 1) + cc]);
    }
  }
  return g;
}

}  // namespace mavoid::world
