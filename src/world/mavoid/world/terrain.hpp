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

class Terrain {
 public:
  // Flat ground at the given altitude.
  static Terrain flat(double height_m = 0.0);
  // Throws std::invalid_argument when validate(grid) is not empty.
  static Terrain from_grid(HeightGrid grid);

  [[nodiscard]] bool is_flat() const { return grid_.rows == 0; }
  [[nodiscard]] const HeightGrid& grid() const { return grid_; }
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
  // Calls fn(t0, t1, row, col) for each grid cell the segment crosses, in order.
  template <class Fn>
  void for_each_cell_piece(const Vec2& a, const Vec2& b, Fn&& fn) const;

  double flat_height_m_ = 0.0;
  HeightGrid grid_;
};

}  // namespace mavoid::world
