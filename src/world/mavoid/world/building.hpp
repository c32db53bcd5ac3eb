#pragma once
// Buildings: vertical prisms with a polygon footprint, a base and a top altitude.
#include <string>

#include "mavoid/geometry/polygon.hpp"

namespace mavoid::world {

struct Building {
  geometry::Polygon2 footprint;  // (north, east) vertices, metres
  double base_alt_m = 0.0;
  double top_alt_m = 0.0;
  std::string id;  // free text kept from the source (an OSM id, "block 3,4", ...)
};

}  // namespace mavoid::world
