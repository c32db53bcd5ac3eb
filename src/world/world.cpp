#include "mavoid/world/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace mavoid::world {

using geometry::Arc2;
using geometry::Segment2;

// Uniform grid over the buildings' footprint bounds: each cell lists the buildings whose
// bounds overlap it. A uniform grid suits cities (footprints of similar size, spread evenly)
// and makes a segment query cost the cells it crosses, independent of the building count.
struct World::Index {
  Box2 area;
  double cell_m = 1.0;
  int cols = 0;  // along north
  int rows = 0;  // along east
  std::vector<std::uint32_t> cell_start;  // CSR layout: cell i owns [start[i], start[i+1])
  std::vector<std::uint32_t> items;
  // Lowest base and highest top of the buildings in each cell: a flight level above every roof
  // in a cell skips the cell without touching its buildings.
  std::vector<double> cell_low;
  std::vector<double> cell_high;

  [[nodiscard]] int col_of(double north) const {
    return std::clamp(static_cast<int>(std::floor((north - area.min.x()) / cell_m)), 0, cols - 1);
  }
  [[nodiscard]] int row_of(double east) const {
    return std::clamp(static_cast<int>(std::floor((east - area.min.y()) / cell_m)), 0, rows - 1);
  }
  template <class Fn>
  void visit_cell(int c, int r, double low, double high, Fn&& fn) const {
    const std::size_t i = static_cast<std::size_t>(c) * static_cast<std::size_t>(rows) + static_cast<std::size_t>(r);
    if (cell_high[i] < low || cell_low[i] > high) return;
    for (std::uint32_t k = cell_start[i]; k < cell_start[i + 1]; ++k) fn(items[k]);
  }
};

World::World(WorldBounds bounds, Terrain terrain, std::vector<Building> buildings,
             std::optional<GeoOrigin> origin)
    : bounds_(bounds), terrain_(std::make_shared<const Terrain>(std::move(terrain))), buildings_(std::move(buildings)), origin_(origin) {
  build_index();
}

World World::with_buildings(const std::vector<Building>& extra) const {
  return with_buildings(extra, bounds_.horizontal);
}

World World::with_buildings(const std::vector<Building>& extra, const Box2& horizontal) const {
  World w;
  w.bounds_ = bounds_;
  w.bounds_.horizontal = horizontal;
  w.terrain_ = terrain_;
  w.origin_ = origin_;
  w.buildings_.reserve(buildings_.size() + extra.size());
  w.buildings_ = buildings_;
  w.buildings_.insert(w.buildings_.end(), extra.begin(), extra.end());
  w.build_index();
  return w;
}

void World::build_index() {
  building_boxes_.clear();
  building_boxes_.reserve(buildings_.size());
  auto index = std::make_shared<Index>();
  for (const Building& b : buildings_) {
    building_boxes_.push_back(b.footprint.bounds());
    if (building_boxes_.back().min.allFinite() && building_boxes_.back().max.allFinite())
      index->area.extend(building_boxes_.back());
  }
  if (!index->area.empty()) {
    // Cell size: about the mean footprint extent, so that a building spans a few cells.
    double mean_extent = 0.0;
    std::size_t finite = 0;
    for (const Box2& b : building_boxes_) {
      if (!b.min.allFinite() || !b.max.allFinite()) continue;
      mean_extent += (b.max - b.min).maxCoeff();
      ++finite;
    }
    mean_extent /= static_cast<double>(finite);
    const Vec2 size = index->area.max - index->area.min;
    index->cell_m = std::max({mean_extent, 1.0, size.maxCoeff() / 1024.0});
    index->cols = std::max(1, static_cast<int>(std::ceil(size.x() / index->cell_m)));
    index->rows = std::max(1, static_cast<int>(std::ceil(size.y() / index->cell_m)));
    const std::size_t n_cells = static_cast<std::size_t>(index->cols) * static_cast<std::size_t>(index->rows);
    std::vector<std::uint32_t> counts(n_cells + 1, 0);
    auto for_cells = [&](const Box2& b, auto&& fn) {
      // A non-finite footprint (which validate() reports) is left out of the index rather
      // than cast to a cell number.
      if (!b.min.allFinite() || !b.max.allFinite()) return;
      for (int c = index->col_of(b.min.x()); c <= index->col_of(b.max.x()); ++c)
        for (int r = index->row_of(b.min.y()); r <= index->row_of(b.max.y()); ++r)
          fn(static_cast<std::size_t>(c) * static_cast<std::size_t>(index->rows) + static_cast<std::size_t>(r));
    };
    for (const Box2& b : building_boxes_) for_cells(b, [&](std::size_t i) { ++counts[i + 1]; });
    for (std::size_t i = 1; i <= n_cells; ++i) counts[i] += counts[i - 1];
    index->cell_start = counts;
    index->items.resize(counts[n_cells]);
    std::vector<std::uint32_t> fill(counts.begin(), counts.end() - 1);
    index->cell_low.assign(n_cells, std::numeric_limits<double>::infinity());
    index->cell_high.assign(n_cells, -std::numeric_limits<double>::infinity());
    for (std::uint32_t k = 0; k < building_boxes_.size(); ++k) {
      for_cells(building_boxes_[k], [&](std::size_t i) {
        index->items[fill[i]++] = k;
        index->cell_low[i] = std::min(index->cell_low[i], buildings_[k].base_alt_m);
        index->cell_high[i] = std::max(index->cell_high[i], buildings_[k].top_alt_m);
      });
    }
  }
  index_ = std::move(index);
}

void World::candidates_in(const Box2& box, std::vector<std::uint32_t>& out, double low, double high) const {
  out.clear();
  if (!index_ || index_->cols == 0 || !box.overlaps(index_->area)) return;
  const Index& ix = *index_;
  for (int c = ix.col_of(box.min.x()); c <= ix.col_of(box.max.x()); ++c)
    for (int r = ix.row_of(box.min.y()); r <= ix.row_of(box.max.y()); ++r)
      ix.visit_cell(c, r, low, high, [&](std::uint32_t k) { out.push_back(k); });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

void World::candidates_along(const Segment2& s, double margin_m, double low, double high,
                             std::vector<std::uint32_t>& out) const {
  out.clear();
  if (!index_ || index_->cols == 0) return;
  const Box2 box = s.bounds().inflated(margin_m);
  if (!box.overlaps(index_->area)) return;
  const Index& ix = *index_;
  const Vec2 d = s.b - s.a;
  // For each column of cells (a slab in north), the east range the widened segment covers.
  for (int c = ix.col_of(box.min.x()); c <= ix.col_of(box.max.x()); ++c) {
    const double n0 = std::max(box.min.x(), ix.area.min.x() + c * ix.cell_m);
    const double n1 = std::min(box.max.x(), ix.area.min.x() + (c + 1) * ix.cell_m);
    double e_lo = box.min.y();
    double e_hi = box.max.y();
    if (std::abs(d.x()) > 1e-12) {
      // Segment's east at the slab's north edges, clamped to the segment, widened by the margin
      // (measured across the slab, a margin along north widens the slab by margin too).
      const double ta = std::clamp((n0 - margin_m - s.a.x()) / d.x(), 0.0, 1.0);
      const double tb = std::clamp((n1 + margin_m - s.a.x()) / d.x(), 0.0, 1.0);
      const double ea = s.a.y() + ta * d.y();
      const double eb = s.a.y() + tb * d.y();
      e_lo = std::max(e_lo, std::min(ea, eb) - margin_m);
      e_hi = std::min(e_hi, std::max(ea, eb) + margin_m);
    }
    if (e_lo > e_hi) continue;
    for (int r = ix.row_of(e_lo); r <= ix.row_of(e_hi); ++r)
      ix.visit_cell(c, r, low, high, [&](std::uint32_t k) { out.push_back(k); });
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

namespace {
// The part [t0, t1] of a piece whose linear altitude lies within [lo, hi]; empty when t0 > t1.
std::pair<double, double> altitude_window(const AltitudeSpan& alt, double lo, double hi) {
  if (!alt.linear) {
    if (alt.high() < lo || alt.low() > hi) return {1.0, 0.0};
    return {0.0, 1.0};
  }
  const double a = alt.start_alt_m;
  const double da = alt.end_alt_m - alt.start_alt_m;
  if (std::abs(da) < 1e-12) {
    if (a < lo || a > hi) return {1.0, 0.0};
    return {0.0, 1.0};
  }
  double t_lo = (lo - a) / da;
  double t_hi = (hi - a) / da;
  if (t_lo > t_hi) std::swap(t_lo, t_hi);
  return {std::max(0.0, t_lo), std::min(1.0, t_hi)};
}
thread_local std::vector<std::uint32_t> g_candidates;
}  // namespace

std::optional<Obstruction> World::segment_obstruction(const Segment2& s, const AltitudeSpan& alt,
                                                      double margin_m, bool include_terrain) const {
  // Terrain first on flat ground (cheap), buildings next.
  if (include_terrain && terrain_->is_flat()) {
    if (alt.low() - margin_m < terrain_->flat_height_m()) return Obstruction{Obstruction::Kind::kTerrain};
  }
  std::vector<std::uint32_t>& cand = g_candidates;
  candidates_along(s, margin_m, alt.low() - margin_m, alt.high() + margin_m, cand);
  for (std::uint32_t k : cand) {
    const Building& b = buildings_[k];
    if (alt.low() > b.top_alt_m + margin_m || alt.high() < b.base_alt_m - margin_m) continue;
    if (!building_boxes_[k].inflated(margin_m).overlaps(s.bounds())) continue;
    const auto [t0, t1] = altitude_window(alt, b.base_alt_m - margin_m, b.top_alt_m + margin_m);
    if (t0 > t1) continue;
    const Segment2 part{s.at(t0), s.at(t1)};
    const double gap = geometry::distance(b.footprint, part);
    if (gap < margin_m || gap == 0.0) return Obstruction{Obstruction::Kind::kBuilding, k};
  }
  if (include_terrain && !terrain_->is_flat()) {
    if (alt.linear) {
      if (!terrain_->segment_clear(Vec3(s.a.x(), s.a.y(), -alt.start_alt_m),
                                  Vec3(s.b.x(), s.b.y(), -alt.end_alt_m), margin_m))
        return Obstruction{Obstruction::Kind::kTerrain};
    } else if (terrain_->height_range_along(s.a, s.b).second + margin_m > alt.low()) {
      return Obstruction{Obstruction::Kind::kTerrain};
    }
  }
  return std::nullopt;
}

std::optional<Obstruction> World::segment_obstruction(const Vec3& a, const Vec3& b, double margin_m) const {
  return segment_obstruction(Segment2{geometry::horizontal(a), geometry::horizontal(b)},
                             AltitudeSpan::linear_from(geometry::altitude_of(a), geometry::altitude_of(b)),
                             margin_m);
}

std::optional<Obstruction> World::arc_obstruction(const Arc2& arc, const AltitudeSpan& alt,
                                                  double margin_m, bool include_terrain) const {
  if (include_terrain && terrain_->is_flat() && alt.low() - margin_m < terrain_->flat_height_m())
    return Obstruction{Obstruction::Kind::kTerrain};
  const Box2 box = arc.bounds();
  std::vector<std::uint32_t>& cand = g_candidates;
  candidates_in(box.inflated(margin_m), cand, alt.low() - margin_m, alt.high() + margin_m);
  for (std::uint32_t k : cand) {
    const Building& b = buildings_[k];
    if (alt.low() > b.top_alt_m + margin_m || alt.high() < b.base_alt_m - margin_m) continue;
    if (!building_boxes_[k].inflated(margin_m).overlaps(box)) continue;
    const double gap = geometry::distance(arc, b.footprint);
    if (gap < margin_m || gap == 0.0) return Obstruction{Obstruction::Kind::kBuilding, k};
  }
  if (include_terrain && !terrain_->is_flat() && terrain_->max_height_in(box) + margin_m > alt.low())
    return Obstruction{Obstruction::Kind::kTerrain};
  return std::nullopt;
}

std::optional<Obstruction> World::point_obstruction(const Vec3& p, double margin_m) const {
  if (!bounds_.contains(p)) return Obstruction{Obstruction::Kind::kOutOfBounds};
  return segment_obstruction(p, p, margin_m);
}

double World::clearance_m(const Vec3& p, double max_search_m) const {
  const Vec2 ne = geometry::horizontal(p);
  const double alt = geometry::altitude_of(p);
  // Terrain counts by its height straight below: the clearance an altitude hold keeps.
  double best = std::min(max_search_m, std::max(0.0, alt - terrain_->height_at(ne)));
  std::vector<std::uint32_t>& cand = g_candidates;
  candidates_in(Box2{ne, ne}.inflated(best), cand);
  for (std::uint32_t k : cand) {
    const Building& b = buildings_[k];
    const double dh = geometry::distance(b.footprint, ne);
    const double dv = alt > b.top_alt_m ? alt - b.top_alt_m : (alt < b.base_alt_m ? b.base_alt_m - alt : 0.0);
    best = std::min(best, std::hypot(dh, dv));
  }
  return best;
}

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Parameter range [s_lo, s_hi] narrowed to where o + s d lies in the closed box, padded by
// pad against rounding; s_lo > s_hi when it never does.
void clip_to_box(const Vec2& o, const Vec2& d, const Box2& box, double pad, double& s_lo, double& s_hi) {
  for (int i = 0; i < 2; ++i) {
    const double lo = box.min[i] - pad;
    const double hi = box.max[i] + pad;
    if (d[i] == 0.0) {
      if (o[i] < lo || o[i] > hi) s_lo = kInf;
      continue;
    }
    double ta = (lo - o[i]) / d[i];
    double tb = (hi - o[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    s_lo = std::max(s_lo, ta);
    s_hi = std::min(s_hi, tb);
  }
}

// Smallest s in [s_lo, s_hi] at which o + s d meets the closed edge a-b (2-D), or +inf.
double ray_meets_edge(const Vec2& o, const Vec2& d, const Vec2& a, const Vec2& b, double s_lo, double s_hi) {
  const Vec2 e = b - a;
  const Vec2 w = a - o;
  const double den = geometry::cross2(d, e);
  const double d_norm = d.norm();
  if (std::abs(den) > 1e-12 * d_norm * e.norm()) {
    // o + s d = a + u e.
    const double s = geometry::cross2(w, e) / den;
    const double u = geometry::cross2(w, d) / den;
    constexpr double kEnds = 1e-10;  // a hit through a vertex counts for both of its edges
    if (u >= -kEnds && u <= 1.0 + kEnds && s >= s_lo && s <= s_hi) return s;
    return kInf;
  }
  // Parallel: only a collinear edge meets the ray, over the span between its ends.
  if (std::abs(geometry::cross2(d, w)) > 1e-9 * d_norm) return kInf;
  const double dd = d.squaredNorm();
  const double sa = w.dot(d) / dd;
  const double sb = (b - o).dot(d) / dd;
  const double first = std::max(std::min(sa, sb), s_lo);
  return first <= std::min(std::max(sa, sb), s_hi) ? first : kInf;
}

// Smallest s in [s_lo, s_hi] at which the ray o + s d (NED, d unit) is in the closed prism of
// the building (footprint bounds box), or +inf. The ray is in the altitude band over one
// parameter interval; within it, it is in the prism first either at the interval's start
// (inside the footprint there: through the roof or floor, or starting inside) or where its
// horizontal path first crosses the footprint's boundary (through a wall).
double ray_meets_prism(const Building& b, const Box2& box, const Vec3& o, const Vec3& d, double s_lo,
                       double s_hi) {
  const double alt0 = geometry::altitude_of(o);
  const double climb = -d.z();
  if (climb == 0.0) {
    if (alt0 < b.base_alt_m || alt0 > b.top_alt_m) return kInf;
  } else {
    double ta = (b.base_alt_m - alt0) / climb;
    double tb = (b.top_alt_m - alt0) / climb;
    if (ta > tb) std::swap(ta, tb);
    s_lo = std::max(s_lo, ta);
    s_hi = std::min(s_hi, tb);
  }
  if (s_lo > s_hi) return kInf;
  const Vec2 oh = geometry::horizontal(o);
  const Vec2 dh = geometry::horizontal(d);
  // Quick reject by the footprint's bounds (padded against rounding; the pad only widens the
  // search range, the answer comes from the exact tests below).
  double box_lo = s_lo;
  double box_hi = s_hi;
  clip_to_box(oh, dh, box, 1e-9, box_lo, box_hi);
  if (box_lo > box_hi) return kInf;
  if (box_lo <= s_lo && geometry::contains(b.footprint, oh + s_lo * dh)) return s_lo;
  if (dh.x() == 0.0 && dh.y() == 0.0) return kInf;  // vertical: the footprint point never changes
  double best = kInf;
  for (std::size_t i = 0; i < b.footprint.size(); ++i) {
    const Segment2 e = b.footprint.edge(i);
    best = std::min(best, ray_meets_edge(oh, dh, e.a, e.b, box_lo, std::min(box_hi, best)));
  }
  return best;
}
thread_local std::vector<std::uint32_t> g_tested;
}  // namespace

std::optional<double> World::raycast(const Vec3& origin, const Vec3& direction, double max_range_m) const {
  const double norm = direction.norm();
  if (!(norm > 0.0) || !std::isfinite(norm) || !(max_range_m > 0.0) || !std::isfinite(max_range_m) ||
      !origin.allFinite())
    return std::nullopt;
  const Vec3 d = direction / norm;
  const std::optional<double> ground = terrain_->raycast(origin, d, max_range_m);
  double best = ground ? *ground : max_range_m;
  bool building_hit = false;
  if (!index_ || index_->cols == 0) return ground;
  const Index& ix = *index_;
  const Vec2 o = geometry::horizontal(origin);
  const Vec2 dh = geometry::horizontal(d);
  double s0 = 0.0;
  double s1 = best;
  clip_to_box(o, dh, ix.area, 1e-9, s0, s1);
  if (s0 > s1) return ground;

  // 2-D DDA over the index cells the horizontal path crosses, in order of the ray parameter.
  // Each building met is tested exactly over the whole ray (once); the walk stops at the
  // first cell entered beyond the best hit.
  std::vector<std::uint32_t>& tested = g_tested;
  tested.clear();
  const double alt0 = geometry::altitude_of(origin);
  const double climb = -d.z();
  const auto visit = [&](int c, int r, double s_in, double s_out) {
    if (c < 0 || c >= ix.cols || r < 0 || r >= ix.rows) return;
    const double a_in = alt0 + s_in * climb;
    const double a_out = alt0 + s_out * climb;
    ix.visit_cell(c, r, std::min(a_in, a_out) - 1e-9, std::max(a_in, a_out) + 1e-9, [&](std::uint32_t k) {
      if (std::find(tested.begin(), tested.end(), k) != tested.end()) return;
      tested.push_back(k);
      const double s = ray_meets_prism(buildings_[k], building_boxes_[k], origin, d, 0.0, best);
      if (s <= best) {
        best = s;
        building_hit = true;
      }
    });
  };
  const Vec2 p0 = o + s0 * dh;
  int c = ix.col_of(p0.x());
  int r = ix.row_of(p0.y());
  const int step_c = dh.x() > 0.0 ? 1 : -1;
  const int step_r = dh.y() > 0.0 ? 1 : -1;
  // Ray parameter where the path leaves column c (row r), or +inf.
  const auto next_c = [&](int col) {
    if (dh.x() == 0.0) return kInf;
    const double edge = ix.area.min.x() + (dh.x() > 0.0 ? col + 1 : col) * ix.cell_m;
    return (edge - o.x()) / dh.x();
  };
  const auto next_r = [&](int row) {
    if (dh.y() == 0.0) return kInf;
    const double edge = ix.area.min.y() + (dh.y() > 0.0 ? row + 1 : row) * ix.cell_m;
    return (edge - o.y()) / dh.y();
  };
  double sc = next_c(c);
  double sr = next_r(r);
  double s_in = s0;
  while (s_in <= best) {
    const double s_out = std::min({sc, sr, s1});
    visit(c, r, s_in, s_out);
    if (s_out >= s1 || best <= s_out) break;
    if (std::isfinite(sc) && std::isfinite(sr) && std::abs(sc - sr) <= 1e-9 * (1.0 + std::abs(sc))) {
      // Through (or within rounding of) a cell corner: the diagonal step skips a neighbour the
      // path may touch.
      visit(c + step_c, r, s_out, s_out);
      visit(c, r + step_r, s_out, s_out);
    }
    if (sc <= sr) {
      c += step_c;
      sc = next_c(c);
    } else {
      r += step_r;
      sr = next_r(r);
    }
    if (c < 0 || c >= ix.cols || r < 0 || r >= ix.rows) break;
    s_in = s_out;
  }
  if (building_hit) return best;
  return ground;
}

std::string validate(const World& w) {
  const WorldBounds& b = w.bounds();
  if (b.horizontal.empty() || !std::isfinite(b.horizontal.min.x()) || !std::isfinite(b.horizontal.max.x()) ||
      !std::isfinite(b.horizontal.min.y()) || !std::isfinite(b.horizontal.max.y())) {
    return "bounds: the horizontal box must be finite with min <= max";
  }
  if (!(b.min_alt_m < b.max_alt_m)) {
    return fmt::format("bounds: min_alt_m ({}) must be below max_alt_m ({})", b.min_alt_m, b.max_alt_m);
  }
  if (!w.terrain().is_flat()) {
    const Box2 ext = w.terrain().extent();
    if (!(ext.contains(b.horizontal.min) && ext.contains(b.horizontal.max))) {
      return fmt::format("terrain: the height grid covers north {}..{} m, east {}..{} m, not all of the bounds",
                         ext.min.x(), ext.max.x(), ext.min.y(), ext.max.y());
    }
  }
  for (std::size_t i = 0; i < w.buildings().size(); ++i) {
    const Building& bd = w.buildings()[i];
    for (const Vec2& v : bd.footprint.vertices) {
      if (!std::isfinite(v.x()) || !std::isfinite(v.y()))
        return fmt::format("buildings[{}].footprint: vertex is not a finite number", i);
    }
    if (bd.footprint.size() < 3) return fmt::format("buildings[{}].footprint: needs at least 3 vertices", i);
    if (!geometry::is_simple(bd.footprint))
      return fmt::format("buildings[{}].footprint: edges cross each other or repeat a vertex", i);
    if (!std::isfinite(bd.top_alt_m) || !std::isfinite(bd.base_alt_m) || !(bd.top_alt_m > bd.base_alt_m))
      return fmt::format("buildings[{}]: top_alt_m ({}) must be finite and above base_alt_m ({})", i,
                         bd.top_alt_m, bd.base_alt_m);
  }
  return {};
}

}  // namespace mavoid::world
