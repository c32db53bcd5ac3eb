// The navigation filter from sensor readings alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "mavoid/flight/navigation.hpp"
#include "mavoid/geometry/random.hpp"

namespace mavoid::flight {
namespace {

// The navigator starts from the mean of its barometer samples, not one raw reading: over many
// seeds, the altitude estimate after 5 samples is off by about sigma / sqrt(5), not sigma.
TEST(Navigator, AltitudeStartsFromTheMeanOfItsSamples) {
  const double sigma = 0.8, dt = 0.01;
  double sq_first = 0.0, sq_fifth = 0.0;
  const int seeds = 2000;
  for (int seed = 1; seed <= seeds; ++seed) {
    geometry::Rng rng(static_cast<std::uint64_t>(seed));
    Navigator nav;
    SensorReadings r;
    r.airspeed_mps = 20.0;
    for (int k = 1; k <= 5; ++k) {
      r.time_s = k * dt;
      r.baro_altitude_m = 100.0 + sigma * geometry::standard_normal(rng);
      const double err = nav.update(r, dt).altitude_m() - 100.0;
      if (k == 1) sq_first += err * err;
      if (k == 5) sq_fifth += err * err;
    }
  }
  const double sd_first = std::sqrt(sq_first / seeds), sd_fifth = std::sqrt(sq_fifth / seeds);
  EXPECT_NEAR(sd_first, sigma, 0.05);
  EXPECT_NEAR(sd_fifth, sigma / std::sqrt(5.0), 0.03);
}

}  // namespace
}  // namespace mavoid::flight
