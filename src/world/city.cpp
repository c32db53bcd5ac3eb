#include "mavoid/world/city.hpp"

#include <cmath>
#include <random>

#include "mavoid/geometry/random.hpp"

#include <fmt/format.h>

namespace mavoid::world {

std::string validate(const CityParams& p) {
  auto bad = [](const char* field, double v, const char* range) {
    return fmt::format("{} = {} is out of range: {}", field, v, range);
  };
  if (!(p.street_width_m > 0.0) || !std::isfinite(p.street_width_m)) return bad("street_width_m", p.street_width_m, "must be > 0");
  if (!(p.building_width_m > 0.0) || !std::isfinite(p.building_width_m)) return bad("building_width_m", p.building_width_m, "must be > 0");
  if (!(p.mean_height_m > 0.0) || !std::isfinite(p.mean_height_m)) return bad("mean_height_m", p.mean_height_m, "must be > 0");
  if (!(p.height_sd_m >= 0.0) || !std::isfinite(p.height_sd_m)) return bad("height_sd_m", p.height_sd_m, "must be >= 0");
  if (p.blocks_per_side < 1 || p.blocks_per_side > 1000) return bad("blocks_per_side", p.blocks_per_side, "1 to 1000");
  if (!(p.built_fraction >= 0.0 && p.built_fraction <= 1.0)) return bad("built_fraction", p.built_fraction, "0 to 1");
  if (!(p.min_height_m > 0.0) || !std::isfinite(p.min_height_m)) return bad("min_height_m", p.min_height_m, "must be > 0");
  if (!(p.headroom_m > 0.0) || !std::isfinite(p.headroom_m)) return bad("headroom_m", p.headroom_m, "must be > 0");
  return {};
}

using geometry::standard_normal;
using geometry::uniform01;

World generate_city(const CityParams& p) {
  geometry::Rng rng(p.seed);
  const double pitch = city_pitch_m(p);
  const double half_street = 0.5 * p.street_width_m;
  std::vector<Building> buildings;
  double tallest = 0.0;
  for (int i = 0; i < p.blocks_per_side; ++i) {    // north index
    for (int j = 0; j < p.blocks_per_side; ++j) {  // east index
      // Both draws happen for every block so that built_fraction does not shift the heights
      // of the other blocks: the same seed keeps the same skyline as blocks are emptied.
      const double built_draw = uniform01(rng);
      double height = p.mean_height_m + p.height_sd_m * standard_normal(rng);
      if (height < p.min_height_m) height = p.min_height_m;
      if (built_draw >= p.built_fraction) continue;
      const Vec2 lo(i * pitch + half_street, j * pitch + half_street);
      const Vec2 hi = lo + Vec2(p.building_width_m, p.building_width_m);
      buildings.push_back(Building{geometry::make_rectangle(lo, hi), 0.0, height,
                                   fmt::format("block {},{}", i, j)});
      tallest = std::max(tallest, height);
    }
  }
  WorldBounds bounds;
  bounds.horizontal.extend(Vec2(-half_street, -half_street));
  const double far = p.blocks_per_side * pitch + half_street;
  bounds.horizontal.extend(Vec2(far, far));
  bounds.min_alt_m = 0.0;
  bounds.max_alt_m = tallest + p.headroom_m;
  return World(bounds, Terrain::flat(0.0), std::move(buildings));
}

}  // namespace mavoid::world
