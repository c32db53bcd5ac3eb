#pragma once
// Terrain: flat, or a height field of posts with bilinear interpolation between them.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "mavoid/geometry/vec.hpp"

namespace mavoid::world {

using geometry::Box2;
using geometry::Vec2;
using geometry::Vec3;

// A regular grid of height posts in the local (north, east) frame. Row 0 is the northern-most
// row, as in raster files; columns run east. Post (r, c) sits at
//   north = north_of_row0_m - r * spacing_north_m,  east = east_of_col0_m + c * spacing_east_m.
struct HeightGrid {
  double north_of_row0_m = 0.0;
  double east_of_col0_m = 0.0;
  double spacing_north_m = 1.0;
  double spacing_east_m = 1.0;
  std::size_t rows = 0;
  std::size_t cols = 0;
  std::vector<double> heights_m;  // rows * cols, row-major, altitude up (metres)

  [[nodiscard]] double at(std::size_t r, std::size_t c) const { return heights_m[r * cols + c]; }
  [[nodiscard]] Box2 extent() const;
};

// Why a HeightGrid cannot be used, or empty when it can.
std::string validate(const HeightGrid& grid);

// Continuous coordinates in a HeightGrid: u along columns, v along rows; post (r, c) is at
// (u, v) = (c, r).
struct GridCoord {
  double u = 0.0;
  double v = 0.0;
};

// Where a raster's posts lie in the local frame when the raster keeps its own grid (a DEM in
// its own CRS: geographic degrees, UTM metres), so that no post is moved or re-interpolated.
// A square lattice of control nodes in the local frame holds, at each node, the raster's
// continuous grid coordinates there (computed exactly through the CRS transform). Between
// nodes the map is affine on two triangles per lattice cell, split along the diagonal from
// the cell's south-west to its north-east node: a straight leg then stays straight in grid
// coordinates piece by piece, so every exact query of Terrain still holds. Beyond the lattice
// the nearest cell's triangles extend. The io layer picks the step so that the map is within
// a millimetre of the exact transform (docs/architecture.md, "Terrain from a raster").
struct GridPlacement {
  double south_m = 0.0;  // local north of lattice row 0 (the southern-most)
  double west_m = 0.0;   // local east of lattice column 0
  double step_m = 1.0;
  std::size_t rows = 0;  // lattice nodes north-south
  std::size_t cols = 0;  // lattice nodes west-east
  std::vector<GridCoord> nodes;  // rows * cols, row-major
  // The local box over which every point has raster posts around it (the raster's area in the
  // local frame is not a box: this is the largest one inside it that the loader found).
  Box2 extent;
  // How far, at most, the lattice puts a point from where the exact transform puts it (m).
  double max_error_m = 0.0;

  [[nodiscard]] const GridCoord& node(std::size_t r, std::size_t c) const { return nodes[r * cols + c]; }
};

// Why a GridPlacement cannot be used with a grid of that many posts, or empty when it can.
std::string validate(const GridPlacement& placement);

// The placement's map: grid coordinates of a local (north, east) point (not clamped).
GridCoord grid_coord(const GridPlacement& placement, const Vec2& north_east);

class Terrain {
 public:
  // Flat ground at the given altitude.
  static Terrain flat(double height_m = 0.0);
  // Throws std::invalid_argument when validate(grid) is not empty.
  static Terrain from_grid(HeightGrid grid);
  // A raster kept in its own grid, placed in the local frame by `placement`; the grid's
  // north_of_row0_m, east_of_col0_m and spacings are then only nominal (the local position of
  // post (0, 0) and the post spacing in metres, for messages). Throws std::invalid_argument
  // when either does not validate.
  static Terrain from_raster(HeightGrid grid, GridPlacement placement);

  [[nodiscard]] bool is_flat() const { return grid_.rows == 0; }
  [[nodiscard]] const HeightGrid& grid() const { return grid_; }
  [[nodiscard]] const std::optional<GridPlacement>& placement() const { return placement_; }
  // Continuous grid coordinates of a local (north, east) point (not clamped to the grid).
  [[nodiscard]] GridCoord grid_coord(const Vec2& north_east) const;
  [[nodiscard]] double flat_height_m() const { return flat_height_m_; }
  // Area covered by posts; unbounded for flat terrain.
  [[nodiscard]] Box2 extent() const;

  // Bilinear height; positions outside the grid take the height of the nearest edge.
  [[nodiscard]] double height_at(const Vec2& north_east) const;

  // True when every point of the straight segment a-b (NED) is at least margin_m above the
  // surface. Exact: the surface along the segment is a quadratic within each grid cell.
  [[nodiscard]] bool segment_clear(const Vec3& a, const Vec3& b, double margin_m) const;

  // Distance along the ray from origin (NED) to where it first goes below the surface, or
  // nullopt when it does not within max_range_m; 0 when the origin is below it. direction
  // need not be unit length: the distance is in metres, as for World::raycast. A point on
  // the surface counts as clear (as in segment_clear with margin 0), so a ray that only
  // touches the surface misses. Outside the grid the surface is the clamped one of
  // height_at. Exact: within a grid cell the surface along the ray is a quadratic.
  [[nodiscard]] std::optional<double> raycast(const Vec3& origin, const Vec3& direction,
                                              double max_range_m) const;

  // Bounds of the surface height over a horizontal box (exact for the bilinear surface, whose
  // extremes over a cell lie at its posts).
  [[nodiscard]] double max_height_in(const Box2& box) const;
  [[nodiscard]] double min_height_in(const Box2& box) const;

  // Largest |dh/ds| of the surface along the horizontal segment a-b (exact: within a cell the
  // slope along a line is linear, so its extremes are at the cell crossings).
  [[nodiscard]] double max_grade_along(const Vec2& a, const Vec2& b) const;

  // Lowest and highest surface height along the horizontal segment a-b.
  [[nodiscard]] std::pair<double, double> height_range_along(const Vec2& a, const Vec2& b) const;

 private:
  // A piece [t0, t1] of the segment a-b over which the local-to-grid map is one affine map,
  // with the grid coordinates that map gives a and b (so a point at t is ga + t (gb - ga)).
  struct MapPiece {
    double t0, t1;
    GridCoord ga, gb;
  };
  void map_pieces(const Vec2& a, const Vec2& b, std::vector<MapPiece>& out) const;
  // Calls fn(t0, t1, col, row, ga, gb) for each grid cell the segment crosses, in order.
  template <class Fn>
  void for_each_cell_piece(const Vec2& a, const Vec2& b, Fn&& fn) const;
  // The ray walk of raycast over [s_begin, s_end] where grid coordinates are g0 + s (du, dv).
  [[nodiscard]] std::optional<double> raycast_piece(const GridCoord& g0, double du, double dv, double alt0,
                                                    double climb, double s_begin, double s_end) const;
  template <class Pick>
  [[nodiscard]] double extreme_in(const Box2& box, double init, Pick pick) const;

  double flat_height_m_ = 0.0;
  HeightGrid grid_;
  std::optional<GridPlacement> placement_;
};

// An axis-aligned grid in the local frame, posts spacing_m apart over t.extent(), that bounds
// t from above everywhere in that box: each post is the highest point of t over the (up to
// four) cells around it, so each cell's bilinear surface, a mean of its posts, lies above
// every point of t in the cell. A planner that keeps its margin over this grid keeps it over
// t. t must not be flat; the grid is at most max_posts posts (throws std::invalid_argument).
HeightGrid upper_bound_grid(const Terrain& t, double spacing_m, double max_posts);

}  // namespace mavoid::world
