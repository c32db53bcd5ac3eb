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
    : bounds_(bounds), terrain_(std::move(terrain)), buildings_(std::move(buildings)), origin_(origin) {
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
  if (index_->cols == 0 || !box.overlaps(index_->area)) return;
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
  if (index_->cols == 0) return;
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
  if (include_terrain && terrain_.is_flat()) {
    if (alt.low() - margin_m < terrain_.flat_height_m()) return Obstruction{Obstruction::Kind::kTerrain};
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
  if (include_terrain && !terrain_.is_flat()) {
    if (alt.linear) {
      if (!terrain_.segment_clear(Vec3(s.a.x(), s.a.y(), -alt.start_alt_m),
                                  Vec3(s.b.x(), s.b.y(), -alt.end_alt_m), margin_m))
        return Obstruction{Obstruction::Kind::kTerrain};
    } else if (terrain_.height_range_along(s.a, s.b).second + margin_m > alt.low()) {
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
  if (include_terrain && terrain_.is_flat() && alt.low() - margin_m < terrain_.flat_height_m())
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
  if (include_terrain && !terrain_.is_flat() && terrain_.max_height_in(box) + margin_m > alt.low())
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
  double best = std::min(max_search_m, std::max(0.0, alt - terrain_.height_at(ne)));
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

std::optional<double> World::raycast(const Vec3& origin, const Vec3& direction, double max_range_m) const {
  const double norm = direction.norm();
  if (!(norm > 0.0) || !(max_range_m > 0.0)) return std::nullopt;
  const Vec3 end = origin + direction * (max_range_m / norm);
  // Bisection on the exact segment test: the first contact lies where the prefix of the ray
  // stops being free. 40 halvings resolve 400 m to well under a micrometre.
  if (segment_free(origin, end, 0.0)) return std::nullopt;
  if (!segment_free(origin, origin, 0.0)) return 0.0;
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (segment_free(origin, origin + (end - origin) * mid, 0.0)) lo = mid; else hi = mid;
  }
  return hi * max_range_m;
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
