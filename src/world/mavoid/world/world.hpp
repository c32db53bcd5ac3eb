#pragma once
// The world model of the a priori planner and the simulator: bounds, terrain, buildings,
// a spatial index over the buildings, and exact collision and clearance queries.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mavoid/geometry/arc.hpp"
#include "mavoid/world/building.hpp"
#include "mavoid/world/terrain.hpp"

namespace mavoid::world {

// WGS-84 point that the local NED frame's (0, 0, 0) is tied to.
struct GeoOrigin {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_m = 0.0;  // height above mean sea level of the local frame's zero altitude
};

struct WorldBounds {
  Box2 horizontal;  // (north, east), metres
  double min_alt_m = 0.0;
  double max_alt_m = 1000.0;
  [[nodiscard]] bool contains(const Vec3& ned) const {
    const double alt = geometry::altitude_of(ned);
    return horizontal.contains(geometry::horizontal(ned)) && alt >= min_alt_m && alt <= max_alt_m;
  }
};

// Altitude along a flown piece: exactly linear from start to end, or only known to lie
// within [low, high] (turning arcs, or height-above-ground legs over terrain).
struct AltitudeSpan {
  double start_alt_m = 0.0;
  double end_alt_m = 0.0;
  bool linear = true;
  static AltitudeSpan linear_from(double a, double b) { return {a, b, true}; }
  static AltitudeSpan within(double low, double high) { return {low, high, false}; }
  [[nodiscard]] double low() const { return std::min(start_alt_m, end_alt_m); }
  [[nodiscard]] double high() const { return std::max(start_alt_m, end_alt_m); }
};

// What an obstacle query found in the way.
struct Obstruction {
  enum class Kind { kBuilding, kTerrain, kOutOfBounds } kind = Kind::kBuilding;
  std::size_t building_index = 0;  // for kBuilding
};

class World {
 public:
  World() = default;
  World(WorldBounds bounds, Terrain terrain, std::vector<Building> buildings,
        std::optional<GeoOrigin> origin = std::nullopt);
  // This world with more buildings: the terrain is shared, not copied (a DEM's posts can be
  // tens of megabytes), so the aircraft's in-flight replanner and the simulator's pop-ups can
  // build one cheaply.
  [[nodiscard]] World with_buildings(const std::vector<Building>& extra) const;
  // ... and with other horizontal bounds (the altitude bounds kept).
  [[nodiscard]] World with_buildings(const std::vector<Building>& extra, const Box2& horizontal) const;

  [[nodiscard]] const WorldBounds& bounds() const { return bounds_; }
  [[nodiscard]] const Terrain& terrain() const { return *terrain_; }
  [[nodiscard]] const std::vector<Building>& buildings() const { return buildings_; }
  [[nodiscard]] const std::optional<GeoOrigin>& origin() const { return origin_; }

  // First obstruction within margin_m of the point, if any (buildings, terrain, bounds).
  [[nodiscard]] std::optional<Obstruction> point_obstruction(const Vec3& ned, double margin_m) const;

  // Exact tests: a building obstructs a piece when the piece comes within margin_m of its
  // prism (the prism grown by margin_m sideways and up and down: a cylinder-swept prism, a
  // slight superset of the true margin_m-neighbourhood at its top edges). Terrain obstructs
  // when the piece comes closer than margin_m vertically.
  [[nodiscard]] std::optional<Obstruction> segment_obstruction(const Vec3& a, const Vec3& b,
                                                               double margin_m) const;
  // include_terrain = false skips the terrain: for pieces flown at a height above ground,
  // whose clearance over the terrain the altitude hold keeps.
  [[nodiscard]] std::optional<Obstruction> segment_obstruction(const geometry::Segment2& s,
                                                               const AltitudeSpan& alt,
                                                               double margin_m,
                                                               bool include_terrain = true) const;
  [[nodiscard]] std::optional<Obstruction> arc_obstruction(const geometry::Arc2& arc,
                                                           const AltitudeSpan& alt,
                                                           double margin_m,
                                                           bool include_terrain = true) const;
  [[nodiscard]] bool segment_free(const Vec3& a, const Vec3& b, double margin_m) const {
    return !segment_obstruction(a, b, margin_m).has_value();
  }

  // Distance from the point to the nearest building prism or to the terrain below it,
  // searching no further than max_search_m (returned when nothing is nearer).
  [[nodiscard]] double clearance_m(const Vec3& ned, double max_search_m) const;

  // Distance along the ray to the first building or terrain surface, or nullopt within
  // max_range_m. direction need not be unit length: the distance is in metres. Exact, with
  // the contact rules of segment_obstruction at margin 0: a prism is closed (touching a wall
  // or skimming a roof is a hit; from inside or on it, 0), the terrain is hit only where the
  // ray goes below it (Terrain::raycast). nullopt also for a zero or non-finite direction,
  // origin or range.
  [[nodiscard]] std::optional<double> raycast(const Vec3& origin_ned, const Vec3& direction,
                                              double max_range_m) const;

  // Calls fn(index) once for each building whose footprint bounds overlap box.
  template <class Fn>
  void for_each_building_in(const Box2& box, Fn&& fn) const;

 private:
  struct Index;
  void build_index();
  // Buildings whose grown bounds might meet the region swept by s widened by margin_m, each
  // once, sorted; cells holding nothing between alt_low_m and alt_high_m are skipped.
  void candidates_along(const geometry::Segment2& s, double margin_m, double alt_low_m,
                        double alt_high_m, std::vector<std::uint32_t>& out) const;
  void candidates_in(const Box2& box, std::vector<std::uint32_t>& out, double alt_low_m = -kHuge,
                     double alt_high_m = kHuge) const;
  static constexpr double kHuge = 1e300;

  WorldBounds bounds_;
  std::shared_ptr<const Terrain> terrain_ = std::make_shared<const Terrain>(Terrain::flat());
  std::vector<Building> buildings_;
  std::vector<Box2> building_boxes_;
  std::optional<GeoOrigin> origin_;
  std::shared_ptr<const Index> index_;
};

// Why the world cannot be used (empty when it can): degenerate or self-crossing footprints,
// top below base, NaN values, terrain not covering the bounds.
std::string validate(const World& world);

template <class Fn>
void World::for_each_building_in(const Box2& box, Fn&& fn) const {
  std::vector<std::uint32_t> ids;
  candidates_in(box, ids);
  for (std::uint32_t i : ids) {
    if (building_boxes_[i].overlaps(box)) fn(static_cast<std::size_t>(i));
  }
}

}  // namespace mavoid::world
