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

Box2 Terrain::extent() const {
  if (is_flat()) {
    const double inf = std::numeric_limits<double>::infinity();
    return Box2{Vec2(-inf, -inf), Vec2(inf, inf)};
  }
  return grid_.extent();
}

namespace {
// Continuous grid coordinates: u along columns (east), v along rows (south).
struct GridCoord {
  double u;
  double v;
};
GridCoord to_grid(const HeightGrid& g, const Vec2& ne) {
  return {(ne.y() - g.east_of_col0_m) / g.spacing_east_m, (g.north_of_row0_m - ne.x()) / g.spacing_north_m};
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

double Terrain::height_at(const Vec2& ne) const {
  if (is_flat()) return flat_height_m_;
  GridCoord gc = to_grid(grid_, ne);
  gc.u = std::clamp(gc.u, 0.0, static_cast<double>(grid_.cols - 1));
  gc.v = std::clamp(gc.v, 0.0, static_cast<double>(grid_.rows - 1));
  const std::size_t c = clamp_cell(gc.u, grid_.cols);
  const std::size_t r = clamp_cell(gc.v, grid_.rows);
  return patch(grid_, r, c).at(gc.u - static_cast<double>(c), gc.v - static_cast<double>(r));
}

template <class Fn>
void Terrain::for_each_cell_piece(const Vec2& a, const Vec2& b, Fn&& fn) const {
  // Parameters where the segment crosses grid lines, then one piece per cell between them.
  // Outside the grid the surface is the clamped edge value, i.e. still bilinear in the
  // clamped coordinates, so pieces outside are clamped onto the border cells.
  const GridCoord ga = to_grid(grid_, a);
  const GridCoord gb = to_grid(grid_, b);
  thread_local std::vector<double> ts;
  ts.clear();
  ts.push_back(0.0);
  ts.push_back(1.0);
  auto add_crossings = [&](double p0, double p1, std::size_t n_posts) {
    if (p0 == p1) return;
    const double lo = std::max(std::ceil(std::min(p0, p1)), 0.0);
    const double hi = std::min(std::floor(std::max(p0, p1)), static_cast<double>(n_posts - 1));
    for (double k = lo; k <= hi; k += 1.0) {
      const double t = (k - p0) / (p1 - p0);
      if (t > 0.0 && t < 1.0) ts.push_back(t);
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
  // Walk the cells along the ray in continuous grid coordinates. Along each axis the cells
  // are: -1 before the first post, 0 .. n-2 between posts, n-1 past the last post. In the
  // outer ones the surface is the clamped one of height_at: the coordinate freezes at the
  // border of the nearest patch.
  const HeightGrid& g = grid_;
  const GridCoord g0 = to_grid(g, geometry::horizontal(origin));
  const double du = d.y() / g.spacing_east_m;
  const double dv = -d.x() / g.spacing_north_m;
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
  Idx ku = cell_of(g0.u, last_u);
  Idx kv = cell_of(g0.v, last_v);
  double su = next_cross(g0.u, du, ku, last_u);
  double sv = next_cross(g0.v, dv, kv, last_v);
  double s_in = 0.0;
  while (true) {
    const double s_out = std::min({su, sv, max_range_m});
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
      if (tau >= 0.0) return std::min(s_in + tau, max_range_m);
    }
    if (s_out >= max_range_m) return std::nullopt;
    if (su == s_out) {
      ku += du > 0.0 ? 1 : -1;
      su = next_cross(g0.u, du, ku, last_u);
    }
    if (sv == s_out) {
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

namespace {
template <class Pick>
double extreme_in(const HeightGrid& g, const Box2& box, double init, Pick pick) {
  const GridCoord lo = to_grid(g, Vec2(box.max.x(), box.min.y()));  // north-west corner
  const GridCoord hi = to_grid(g, Vec2(box.min.x(), box.max.y()));  // south-east corner
  const auto clamp_post = [](double x, std::size_t n) {
    return static_cast<std::size_t>(std::clamp(x, 0.0, static_cast<double>(n - 1)));
  };
  const std::size_t c0 = clamp_post(std::floor(lo.u), g.cols);
  const std::size_t c1 = clamp_post(std::ceil(hi.u), g.cols);
  const std::size_t r0 = clamp_post(std::floor(lo.v), g.rows);
  const std::size_t r1 = clamp_post(std::ceil(hi.v), g.rows);
  double best = init;
  for (std::size_t r = r0; r <= r1; ++r) {
    for (std::size_t c = c0; c <= c1; ++c) best = pick(best, g.at(r, c));
  }
  return best;
}
}  // namespace

double Terrain::max_height_in(const Box2& box) const {
  if (is_flat()) return flat_height_m_;
  return extreme_in(grid_, box, -std::numeric_limits<double>::infinity(),
                    [](double x, double y) { return std::max(x, y); });
}

double Terrain::min_height_in(const Box2& box) const {
  if (is_flat()) return flat_height_m_;
  return extreme_in(grid_, box, std::numeric_limits<double>::infinity(),
                    [](double x, double y) { return std::min(x, y); });
}

}  // namespace mavoid::world
