#pragma once
// The random city of paper §VI.A: a square grid of blocks separated by streets, each block
// holding one rectangular building of random height, on flat ground.
#include <cstdint>
#include <string>

#include "mavoid/world/world.hpp"

namespace mavoid::world {

struct CityParams {
  double street_width_m = 30.0;    // paper §VI.B: 30 m streets
  double building_width_m = 50.0;  // not stated in the paper; chosen, see docs/paper-readings.md
  double mean_height_m = 60.0;
  double height_sd_m = 35.0;
  int blocks_per_side = 10;
  double built_fraction = 1.0;   // probability that a block holds a building
  double min_height_m = 3.0;     // heights are drawn from the normal, truncated below here
  std::uint64_t seed = 1;
  double headroom_m = 150.0;     // bounds' max altitude above the tallest building
};

// Why the parameters cannot make a city (field and allowed range), or empty.
std::string validate(const CityParams& params);

// Origin (0, 0) is the centre of the south-west corner intersection; intersection centres sit
// at multiples of (street + building) in north and east, the north-east one at
// n * (street + building). Streets run round the edge; the bounds end at the outer edge of the
// outer streets. The same seed gives the same city on any machine: the generator uses
// std::mt19937_64 (fully specified) and its own uniform and normal transforms, never the
// implementation-defined std:: distributions.
World generate_city(const CityParams& params);

// City pitch: distance between neighbouring intersection centres.
inline double city_pitch_m(const CityParams& p) { return p.street_width_m + p.building_width_m; }

// The paper's mission through a generated city (§VI.B, "corner to corner"): from the centre of
// the south-west intersection to the north-east one, at 50 m. `mavoid plan` and `mavoid fly`
// fly it when no start or goal is given.
inline constexpr double kCityMissionAltitudeM = 50.0;
inline Vec3 city_default_start(const CityParams& /*p*/) { return geometry::ned_from(0.0, 0.0, kCityMissionAltitudeM); }
inline Vec3 city_default_goal(const CityParams& p) {
  const double far = p.blocks_per_side * city_pitch_m(p);
  return geometry::ned_from(far, far, kCityMissionAltitudeM);
}

}  // namespace mavoid::world
