// Wind (steady plus Dryden gusts) and the simulated sensors: exactness without noise,
// determinism by seed, and the noise statistics against their theory over many seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "mavoid/geometry/random.hpp"
#include "mavoid/aircraft/sensors.hpp"
#include "mavoid/aircraft/wind.hpp"

namespace mavoid::aircraft {
namespace {

using geometry::kPi;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// Running sums for a mean and a (population) standard deviation.
struct Moments {
  double n = 0.0, sum = 0.0, sum2 = 0.0;
  void add(double x) {
    n += 1.0;
    sum += x;
    sum2 += x * x;
  }
  [[nodiscard]] double mean() const { return sum / n; }
  [[nodiscard]] double stddev() const { return std::sqrt(sum2 / n - mean() * mean()); }
};

WindParams gusty(double sigma_u, double sigma_v, double sigma_w) {
  WindParams p;
  p.gusts.enabled = true;
  p.gusts.sigma_u_mps = sigma_u;
  p.gusts.sigma_v_mps = sigma_v;
  p.gusts.sigma_w_mps = sigma_w;
  return p;
}

// ---------------------------------------------------------------------------------------------
// Wind

TEST(Wind, SteadyOnlyReturnsTheSteadyVectorExactly) {
  WindParams p;
  p.steady_ned_mps = Vec3{3.25, -4.5, 0.125};
  WindModel wind(p, 7);
  EXPECT_EQ(wind.current_ned_mps(), p.steady_ned_mps);
  geometry::Rng attitude(99);
  for (int i = 0; i < 1000; ++i) {
    const double roll = geometry::uniform(attitude, -1.0, 1.0);
    const double pitch = geometry::uniform(attitude, -0.5, 0.5);
    const double yaw = geometry::uniform(attitude, -kPi, kPi);
    const Vec3 w = wind.step(0.01 * (i % 5), 5.0 + i % 20, roll, pitch, yaw);
    ASSERT_EQ(w, p.steady_ned_mps);
    ASSERT_EQ(wind.current_ned_mps(), p.steady_ned_mps);
    ASSERT_EQ(wind.gust_body_mps(), Vec3::Zero());
  }
}

TEST(Wind, SameSeedSameGustsDifferentSeedDifferentGusts) {
  WindParams p = gusty(1.06, 1.06, 0.7);
  p.steady_ned_mps = Vec3{2.0, 1.0, 0.0};
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    WindModel a(p, seed), b(p, seed), c(p, seed + 1000);
    int differing = 0;
    for (int i = 0; i < 200; ++i) {
      const double yaw = 0.01 * i;
      const Vec3 wa = a.step(0.02, 15.0, 0.1, 0.05, yaw);
      const Vec3 wb = b.step(0.02, 15.0, 0.1, 0.05, yaw);
      const Vec3 wc = c.step(0.02, 15.0, 0.1, 0.05, yaw);
      ASSERT_EQ(wa, wb) << "seed " << seed << " step " << i;
      if (wa != wc) ++differing;
    }
    EXPECT_EQ(differing, 200) << "seed " << seed;
  }
}

// Over 2000 s (150 correlation times of the u filter) at 50 Hz and ten seeds, the body gusts
// have the Dryden standard deviations, zero mean and the Dryden autocorrelations at lag
// tau = L / Va: exp(-1) for u and exp(-1) (1 - 1/2) for v and w (R_v(tau) / sigma^2 =
// (1 - Va tau / 2L) exp(-Va tau / L)). Over 40 other sets of ten seeds the worst deviations
// were 4 % (std), 0.07 sigma (mean) and 0.05 (correlation), well inside the tolerances.
TEST(Wind, GustStatisticsMatchDryden) {
  const double dt = 0.02, va = 15.0;
  const int steps = 100000;
  const int seeds = 10;
  const WindParams p = gusty(1.06, 1.06, 0.7);
  const double sigma[3] = {1.06, 1.06, 0.7};
  const double length[3] = {200.0, 200.0, 50.0};
  Moments pooled[3];
  double corr_sum[3] = {0.0, 0.0, 0.0};
  std::vector<double> series[3];
  for (auto& s : series) s.resize(steps);
  std::size_t lag[3];
  double expected_corr[3];
  for (int k = 0; k < 3; ++k) {
    lag[k] = static_cast<std::size_t>(std::lround(length[k] / va / dt));
    const double x = static_cast<double>(lag[k]) * dt * va / length[k];  // about 1
    expected_corr[k] = k == 0 ? std::exp(-x) : std::exp(-x) * (1.0 - 0.5 * x);
  }
  for (int seed = 0; seed < seeds; ++seed) {
    WindModel wind(p, 5000 + static_cast<std::uint64_t>(seed));
    Moments m[3];
    for (int i = 0; i < steps; ++i) {
      wind.step(dt, va, 0.0, 0.0, 0.0);
      const Vec3 g = wind.gust_body_mps();
      for (int k = 0; k < 3; ++k) {
        series[k][i] = g[k];
        m[k].add(g[k]);
        pooled[k].add(g[k]);
      }
    }
    for (int k = 0; k < 3; ++k) {
      // One seed alone: within 30 % (its standard error is about 6 % for u).
      EXPECT_NEAR(m[k].stddev(), sigma[k], 0.3 * sigma[k]) << "axis " << k << " seed " << seed;
      double r0 = 0.0, rl = 0.0;
      for (std::size_t i = 0; i + lag[k] < series[k].size(); ++i) {
        r0 += series[k][i] * series[k][i];
        rl += series[k][i] * series[k][i + lag[k]];
      }
      corr_sum[k] += rl / r0;
    }
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(pooled[k].stddev(), sigma[k], 0.08 * sigma[k]) << "axis " << k;
    EXPECT_NEAR(pooled[k].mean(), 0.0, 0.12 * sigma[k]) << "axis " << k;
    EXPECT_NEAR(corr_sum[k] / seeds, expected_corr[k], 0.07) << "axis " << k;
  }
}

// The discretisation is exact, so a coarse step and an airspeed that changes every step still
// give the Dryden intensities.
TEST(Wind, IntensityIndependentOfStepAndAirspeedChanges) {
  const WindParams p = gusty(2.12, 2.12, 1.4);
  const double sigma[3] = {2.12, 2.12, 1.4};
  struct Case {
    double dt;
    bool varying;
  };
  for (const Case c : {Case{0.25, false}, Case{0.05, true}}) {
    Moments m[3];
    for (std::uint64_t seed = 0; seed < 8; ++seed) {
      WindModel wind(p, 77 + seed);
      const int steps = static_cast<int>(2000.0 / c.dt);
      for (int i = 0; i < steps; ++i) {
        const double va = c.varying ? (i % 2 == 0 ? 8.0 : 30.0) : 25.0;
        wind.step(c.dt, va, 0.0, 0.0, 0.0);
        const Vec3 g = wind.gust_body_mps();
        for (int k = 0; k < 3; ++k) m[k].add(g[k]);
      }
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(m[k].stddev(), sigma[k], 0.08 * sigma[k]) << "dt " << c.dt << " axis " << k;
    }
  }
}

// With a short length scale (L / Va = 1.7 s) 2000 s hold over a thousand correlation times, so
// the second-order filters' intensity and correlation are checked tightly (3 % and 0.035;
// worst over 40 other seed sets: 1.5 % and 0.021), at a fine step and at a coarse one that is
// a third of the correlation time.
TEST(Wind, SecondOrderFiltersAreExactAtAnyStep) {
  WindParams p = gusty(2.0, 2.0, 2.0);
  p.gusts.length_u_m = p.gusts.length_v_m = p.gusts.length_w_m = 50.0;
  const double va = 30.0;
  for (const double dt : {0.05, 0.5}) {
    const int steps = static_cast<int>(2000.0 / dt);
    const std::size_t lag = dt < 0.1 ? 33 : 2;
    const double x = static_cast<double>(lag) * dt * va / 50.0;
    const double expected_corr[3] = {std::exp(-x), std::exp(-x) * (1.0 - 0.5 * x),
                                     std::exp(-x) * (1.0 - 0.5 * x)};
    double r0[3] = {0.0, 0.0, 0.0}, rl[3] = {0.0, 0.0, 0.0}, n = 0.0;
    std::vector<Vec3> g(static_cast<std::size_t>(steps));
    for (std::uint64_t seed = 0; seed < 8; ++seed) {
      WindModel wind(p, 300 + seed);
      for (auto& gi : g) {
        wind.step(dt, va, 0.0, 0.0, 0.0);
        gi = wind.gust_body_mps();
      }
      for (std::size_t i = 0; i < g.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
          r0[k] += g[i][k] * g[i][k];
          if (i + lag < g.size()) rl[k] += g[i][k] * g[i + lag][k];
        }
      }
      n += static_cast<double>(steps);
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(std::sqrt(r0[k] / n), 2.0, 0.03 * 2.0) << "dt " << dt << " axis " << k;
      EXPECT_NEAR(rl[k] / r0[k], expected_corr[k], 0.035) << "dt " << dt << " axis " << k;
    }
  }
}

TEST(Wind, AirspeedBelowOneIsTakenAsOne) {
  const WindParams p = gusty(1.06, 1.06, 0.7);
  WindModel slow(p, 3), one(p, 3), faster(p, 3);
  bool any_difference_from_faster = false;
  for (int i = 0; i < 100; ++i) {
    const Vec3 a = slow.step(0.1, 0.2, 0.0, 0.0, 0.0);
    const Vec3 b = one.step(0.1, 1.0, 0.0, 0.0, 0.0);
    const Vec3 c = faster.step(0.1, 2.0, 0.0, 0.0, 0.0);
    ASSERT_EQ(a, b);
    ASSERT_TRUE(a.allFinite());
    if (a != c) any_difference_from_faster = true;
  }
  EXPECT_TRUE(any_difference_from_faster);
  WindModel nan_speed(p, 3), one_again(p, 3);
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(nan_speed.step(0.1, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, 0.0),
              one_again.step(0.1, 1.0, 0.0, 0.0, 0.0));
  }
}

TEST(Wind, BodyToNedRotation) {
  const auto expect_vec = [](const Vec3& got, const Vec3& want) {
    EXPECT_LT((got - want).norm(), 1e-12) << got.transpose() << " vs " << want.transpose();
  };
  const double right = 0.5 * kPi;
  expect_vec(body_to_ned({1, 0, 0}, 0, 0, 0), {1, 0, 0});
  expect_vec(body_to_ned({1, 0, 0}, 0, 0, right), {0, 1, 0});     // nose east
  expect_vec(body_to_ned({0, 1, 0}, 0, 0, right), {-1, 0, 0});    // right wing south
  expect_vec(body_to_ned({1, 0, 0}, 0, right, 0), {0, 0, -1});    // nose up
  expect_vec(body_to_ned({0, 1, 0}, right, 0, 0), {0, 0, 1});     // right wing down
  expect_vec(body_to_ned({0, 0, 1}, right, 0, 0), {0, -1, 0});    // belly west
  // Yaw then pitch then roll composes: at yaw 90 and pitch 90 the nose points up.
  expect_vec(body_to_ned({1, 0, 0}, 0.3, right, right), {0, 0, -1});
  // A rotation keeps lengths and angles.
  geometry::Rng rng(11);
  for (int i = 0; i < 200; ++i) {
    const double f = geometry::uniform(rng, -kPi, kPi), t = geometry::uniform(rng, -1.5, 1.5),
                 s = geometry::uniform(rng, -kPi, kPi);
    const Vec3 a{geometry::standard_normal(rng), geometry::standard_normal(rng),
                 geometry::standard_normal(rng)};
    const Vec3 b{geometry::standard_normal(rng), geometry::standard_normal(rng),
                 geometry::standard_normal(rng)};
    const Vec3 ra = body_to_ned(a, f, t, s), rb = body_to_ned(b, f, t, s);
    EXPECT_NEAR(ra.norm(), a.norm(), 1e-12);
    EXPECT_NEAR(ra.dot(rb), a.dot(b), 1e-12);
    expect_vec(ra.cross(rb), body_to_ned(a.cross(b), f, t, s));  // proper (det +1)
  }
}

// A pure body-u gust (sigma_v = sigma_w = 0) flying north is north wind; the same gusts flying
// east (yaw 90 deg) are east wind.
TEST(Wind, BodyUGustAtYaw90IsEastWind) {
  WindParams p = gusty(1.5, 0.0, 0.0);
  p.steady_ned_mps = Vec3{1.0, 2.0, 0.0};
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    WindModel north(p, seed), east(p, seed);
    double largest = 0.0;
    for (int i = 0; i < 500; ++i) {
      const Vec3 gn = north.step(0.02, 15.0, 0.0, 0.0, 0.0) - p.steady_ned_mps;
      const Vec3 ge = east.step(0.02, 15.0, 0.0, 0.0, 0.5 * kPi) - p.steady_ned_mps;
      ASSERT_EQ(gn.y(), 0.0);
      ASSERT_EQ(gn.z(), 0.0);
      ASSERT_NEAR(ge.y(), gn.x(), 1e-12);
      ASSERT_NEAR(ge.x(), 0.0, 1e-12);
      ASSERT_NEAR(ge.z(), 0.0, 1e-12);
      largest = std::max(largest, std::abs(gn.x()));
    }
    EXPECT_GT(largest, 0.1) << "seed " << seed;  // the gust is really there
  }
}

TEST(Wind, ValidateNamesTheField) {
  EXPECT_EQ(validate(WindParams{}), "");
  EXPECT_EQ(validate(gusty(10.0, 0.0, 3.0)), "");
  {
    WindParams p = gusty(-1.0, 1.0, 1.0);
    EXPECT_EQ(validate(p), "wind.gusts.sigma_u_mps = -1 is out of range [0, 10]");
    p.gusts.enabled = false;  // checked even when disabled
    EXPECT_FALSE(validate(p).empty());
  }
  EXPECT_TRUE(contains(validate(gusty(1.0, 10.5, 1.0)), "wind.gusts.sigma_v_mps = 10.5"));
  EXPECT_TRUE(contains(validate(gusty(1.0, 1.0, std::numeric_limits<double>::quiet_NaN())),
                       "wind.gusts.sigma_w_mps"));
  {
    WindParams p = gusty(1.0, 1.0, 1.0);
    p.gusts.length_u_m = 0.0;
    EXPECT_EQ(validate(p), "wind.gusts.length_u_m = 0 is out of range (0, 2000]");
    p.gusts.length_u_m = 2000.0;
    EXPECT_EQ(validate(p), "");
    p.gusts.length_v_m = 2500.0;
    EXPECT_TRUE(contains(validate(p), "wind.gusts.length_v_m = 2500"));
    p.gusts.length_v_m = 100.0;
    p.gusts.length_w_m = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(contains(validate(p), "wind.gusts.length_w_m"));
  }
  {
    WindParams p;
    p.steady_ned_mps = Vec3{30.0, 0.0, 0.0};
    EXPECT_EQ(validate(p), "");
    p.steady_ned_mps = Vec3{30.0, 1.0, 0.0};
    EXPECT_TRUE(contains(validate(p), "wind.steady_ned_mps"));
    EXPECT_TRUE(contains(validate(p), "[0, 30]"));
    p.steady_ned_mps = Vec3{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
    EXPECT_TRUE(contains(validate(p), "wind.steady_ned_mps"));
  }
  EXPECT_THROW(WindModel(gusty(-1.0, 1.0, 1.0), 1), std::invalid_argument);
}

TEST(Wind, DrydenPresetsFollowTable41) {
  bool ok = false;
  GustParams g = dryden_preset("light", 50.0, &ok);
  EXPECT_TRUE(ok);
  EXPECT_TRUE(g.enabled);
  EXPECT_EQ(g.sigma_u_mps, 1.06);
  EXPECT_EQ(g.sigma_v_mps, 1.06);
  EXPECT_EQ(g.sigma_w_mps, 0.7);
  EXPECT_EQ(g.length_u_m, 200.0);
  EXPECT_EQ(g.length_v_m, 200.0);
  EXPECT_EQ(g.length_w_m, 50.0);
  g = dryden_preset("moderate", 120.0, &ok);
  EXPECT_TRUE(ok);
  EXPECT_EQ(g.sigma_u_mps, 2.12);
  EXPECT_EQ(g.sigma_v_mps, 2.12);
  EXPECT_EQ(g.sigma_w_mps, 1.4);
  EXPECT_EQ(g.length_w_m, 50.0);
  g = dryden_preset("light", 300.0, &ok);  // 300 m and above: medium altitude
  EXPECT_TRUE(ok);
  EXPECT_EQ(g.sigma_u_mps, 1.5);
  EXPECT_EQ(g.sigma_w_mps, 1.5);
  EXPECT_EQ(g.length_u_m, 533.0);
  EXPECT_EQ(g.length_w_m, 533.0);
  g = dryden_preset("moderate", 600.0, &ok);
  EXPECT_TRUE(ok);
  EXPECT_EQ(g.sigma_u_mps, 3.0);
  EXPECT_EQ(g.sigma_v_mps, 3.0);
  EXPECT_EQ(g.sigma_w_mps, 3.0);
  for (const char* name : {"light", "moderate"}) {
    for (double alt : {0.0, 299.0, 300.0, 5000.0}) {
      WindParams p;
      p.gusts = dryden_preset(name, alt, &ok);
      EXPECT_TRUE(ok);
      EXPECT_EQ(validate(p), "") << name << " " << alt;
    }
  }
  g = dryden_preset("severe", 50.0, &ok);
  EXPECT_FALSE(ok);
  EXPECT_FALSE(g.enabled);
  dryden_preset("light", std::numeric_limits<double>::quiet_NaN(), &ok);
  EXPECT_FALSE(ok);
  EXPECT_TRUE(dryden_preset("light", 50.0).enabled);  // ok may be omitted
}

// ---------------------------------------------------------------------------------------------
// Sensors

SensorParams perfect_sensors() {
  SensorParams p;
  p.gps_sigma_ne_m = p.gps_sigma_d_m = p.gps_velocity_sigma_mps = 0.0;
  p.gyro_sigma_radps = p.attitude_sigma_rad = 0.0;
  p.pitot_sigma_pa = p.baro_sigma_pa = p.rangefinder_sigma_m = 0.0;
  return p;
}

AircraftState level_flight(double t) {
  AircraftState s;
  s.time_s = t;
  s.position_ned_m = Vec3{15.0 * t, 3.0, -100.0};
  s.velocity_ned_mps = Vec3{15.0, 0.0, 0.0};
  s.airspeed_mps = 15.0;
  return s;
}

TEST(Sensors, ZeroNoiseReadingsEqualTruth) {
  SensorSuite suite(perfect_sensors(), 42);
  geometry::Rng rng(5);
  for (int i = 0; i < 500; ++i) {
    AircraftState s;
    s.time_s = 0.01 * i;
    s.position_ned_m = Vec3{geometry::uniform(rng, -500, 500), geometry::uniform(rng, -500, 500),
                            -geometry::uniform(rng, 20, 140)};
    s.velocity_ned_mps = Vec3{geometry::uniform(rng, -20, 20), geometry::uniform(rng, -20, 20),
                              geometry::uniform(rng, -3, 3)};
    s.roll_rad = geometry::uniform(rng, -1, 1);
    s.pitch_rad = geometry::uniform(rng, -0.5, 0.5);
    s.yaw_rad = geometry::uniform(rng, -3.1, 3.1);
    s.body_rates_radps = Vec3{geometry::uniform(rng, -1, 1), geometry::uniform(rng, -1, 1),
                              geometry::uniform(rng, -1, 1)};
    s.airspeed_mps = geometry::uniform(rng, 0, 30);
    const double terrain = geometry::uniform(rng, -10, 15);
    const SensorReadings r = suite.sample(s, terrain);
    ASSERT_EQ(r.time_s, s.time_s);
    if (r.gps.fresh) {
      ASSERT_EQ(r.gps.time_s, s.time_s);
      ASSERT_EQ(r.gps.position_ned_m, s.position_ned_m);
      ASSERT_EQ(r.gps.velocity_ned_mps, s.velocity_ned_mps);
    }
    ASSERT_EQ(r.gyro_radps, s.body_rates_radps);
    ASSERT_EQ(r.roll_rad, s.roll_rad);
    ASSERT_EQ(r.pitch_rad, s.pitch_rad);
    ASSERT_EQ(r.yaw_rad, s.yaw_rad);
    ASSERT_EQ(r.airspeed_mps, s.airspeed_mps);
    ASSERT_EQ(r.baro_altitude_m, s.altitude_m());
    ASSERT_TRUE(r.rangefinder_valid);
    ASSERT_EQ(r.rangefinder_agl_m, s.altitude_m() - terrain);
  }
}

// 5 Hz over 10 s of 100 Hz samples (time accumulated, so not exactly on the fix times): a fix
// at t = 0 and every 0.2 s; fresh exactly at the fix samples, the fix held in between.
TEST(Sensors, GpsFixesArriveAtTheirRate) {
  for (const double dt : {0.01, 0.02, 0.03, 0.007}) {
    SensorSuite suite(SensorParams{}, 9);
    int fixes = 0;
    double t = 0.0, last_fix_t = -1.0;
    GpsFix previous;
    while (t <= 10.0 + 1e-9) {
      const SensorReadings r = suite.sample(level_flight(t), 0.0);
      if (t == 0.0) {
        EXPECT_TRUE(r.gps.fresh);
      }
      if (r.gps.fresh) {
        ++fixes;
        EXPECT_EQ(r.gps.time_s, t);
        if (last_fix_t >= 0.0) {
          EXPECT_GE(t - last_fix_t, 0.2 - dt - 1e-9) << "dt " << dt;
          EXPECT_LE(t - last_fix_t, 0.2 + dt + 1e-9) << "dt " << dt;
        }
        last_fix_t = t;
      } else {
        EXPECT_EQ(r.gps.time_s, previous.time_s);
        EXPECT_EQ(r.gps.position_ned_m, previous.position_ned_m);
        EXPECT_EQ(r.gps.velocity_ned_mps, previous.velocity_ned_mps);
      }
      previous = r.gps;
      t += dt;
    }
    EXPECT_GE(fixes, 50) << "dt " << dt;
    EXPECT_LE(fixes, 51) << "dt " << dt;
  }
  // Exactly on the fix times, 0 to 9.99 s: 50 fixes.
  SensorSuite suite(SensorParams{}, 9);
  int fixes = 0;
  for (int i = 0; i < 1000; ++i) fixes += suite.sample(level_flight(0.01 * i), 0.0).gps.fresh;
  EXPECT_EQ(fixes, 50);
}

// Gauss-Markov position error (Beard eq. 7.17) over many seeds: the first fix's error has
// standard deviation sigma, fix n has sigma^2 sum_{j<=n} phi^{2j}, every innovation
// e[n+1] - phi e[n] has sigma; the velocity noise is white with its sigma.
TEST(Sensors, GpsErrorStatistics) {
  SensorParams p;
  p.gps_time_constant_s = 1.0;  // short, so that the decay shows in 40 fixes
  const double ts = 1.0 / p.gps_rate_hz;
  const double phi = std::exp(-ts / p.gps_time_constant_s);
  const int fixes = 40;
  // The increment per fix: eq. 7.17's sigma is for 1 s fixes, scaled to the fix interval.
  const double phi_1hz = std::exp(-1.0 / p.gps_time_constant_s);
  const double scale = std::sqrt((1.0 - phi * phi) / (1.0 - phi_1hz * phi_1hz));
  const double sigma[3] = {scale * p.gps_sigma_ne_m, scale * p.gps_sigma_ne_m, scale * p.gps_sigma_d_m};
  Moments first[3], last[3], innovation[3], velocity[3];
  for (std::uint64_t seed = 0; seed < 1500; ++seed) {
    SensorSuite suite(p, 10000 + seed);
    Vec3 previous = Vec3::Zero();
    for (int n = 0; n < fixes; ++n) {
      const AircraftState truth = level_flight(n * ts);
      const SensorReadings r = suite.sample(truth, 0.0);
      ASSERT_TRUE(r.gps.fresh);
      const Vec3 e = r.gps.position_ned_m - truth.position_ned_m;
      const Vec3 ev = r.gps.velocity_ned_mps - truth.velocity_ned_mps;
      for (int k = 0; k < 3; ++k) {
        if (n == 0) first[k].add(e[k]);
        if (n == fixes - 1) last[k].add(e[k]);
        innovation[k].add(e[k] - phi * previous[k]);
        velocity[k].add(ev[k]);
      }
      previous = e;
    }
  }
  const double growth = std::sqrt((1.0 - std::pow(phi, 2 * fixes)) / (1.0 - phi * phi));
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(first[k].stddev(), sigma[k], 0.08 * sigma[k]) << "axis " << k;
    EXPECT_NEAR(last[k].stddev(), growth * sigma[k], 0.08 * growth * sigma[k]) << "axis " << k;
    EXPECT_NEAR(innovation[k].stddev(), sigma[k], 0.03 * sigma[k]) << "axis " << k;
    EXPECT_NEAR(innovation[k].mean(), 0.0, 0.03 * sigma[k]) << "axis " << k;
    EXPECT_NEAR(velocity[k].stddev(), p.gps_velocity_sigma_mps, 0.03 * p.gps_velocity_sigma_mps);
    EXPECT_NEAR(velocity[k].mean(), 0.0, 0.03 * p.gps_velocity_sigma_mps);
  }
  EXPECT_GT(growth, 1.6);  // the test does see the accumulation (1 / sqrt(1 - phi^2) = 1.74)
}

TEST(Sensors, PitotIsUnbiasedAndBaroHasItsSigma) {
  const SensorParams p;
  SensorSuite suite(p, 2024);
  Moments airspeed, baro;
  for (int i = 0; i < 20000; ++i) {
    const SensorReadings r = suite.sample(level_flight(0.01 * i), 0.0);
    airspeed.add(r.airspeed_mps);
    baro.add(r.baro_altitude_m);
  }
  // d(Va) = d(dp) / (rho Va).
  const double airspeed_sigma = p.pitot_sigma_pa / (p.air_density_kgm3 * 15.0);
  EXPECT_NEAR(airspeed.mean(), 15.0, 0.005);
  EXPECT_NEAR(airspeed.stddev(), airspeed_sigma, 0.05 * airspeed_sigma);
  const double baro_sigma = p.baro_sigma_pa / (p.air_density_kgm3 * geometry::kGravityMps2);
  EXPECT_NEAR(baro.mean(), 100.0, 0.03);
  EXPECT_NEAR(baro.stddev(), baro_sigma, 0.05 * baro_sigma);
  // At rest the noisy pressure is often negative: clamped, never NaN, never negative.
  SensorSuite rest(p, 1);
  AircraftState still = level_flight(0.0);
  still.airspeed_mps = 0.0;
  int zeros = 0;
  for (int i = 0; i < 1000; ++i) {
    still.time_s = 0.01 * i;
    const double va = rest.sample(still, 0.0).airspeed_mps;
    ASSERT_TRUE(va >= 0.0);
    zeros += va == 0.0;
  }
  EXPECT_GT(zeros, 400);
}

TEST(Sensors, GyroAndAttitudeNoiseAndYawWrap) {
  SensorParams p;
  p.attitude_sigma_rad = 0.3;
  SensorSuite suite(p, 8);
  Moments gyro[3], roll, yaw_error;
  AircraftState s = level_flight(0.0);
  s.yaw_rad = kPi - 0.05;
  s.body_rates_radps = Vec3{0.1, -0.2, 0.3};
  for (int i = 0; i < 20000; ++i) {
    s.time_s = 0.01 * i;
    const SensorReadings r = suite.sample(s, 0.0);
    for (int k = 0; k < 3; ++k) gyro[k].add(r.gyro_radps[k] - s.body_rates_radps[k]);
    roll.add(r.roll_rad);
    ASSERT_GT(r.yaw_rad, -kPi);
    ASSERT_LE(r.yaw_rad, kPi);
    yaw_error.add(geometry::wrap_pi(r.yaw_rad - s.yaw_rad));
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(gyro[k].stddev(), p.gyro_sigma_radps, 0.03 * p.gyro_sigma_radps);
    EXPECT_NEAR(gyro[k].mean(), 0.0, 0.03 * p.gyro_sigma_radps);
  }
  EXPECT_NEAR(roll.stddev(), 0.3, 0.01);
  EXPECT_NEAR(yaw_error.stddev(), 0.3, 0.01);
  EXPECT_NEAR(yaw_error.mean(), 0.0, 0.01);
}

TEST(Sensors, RangefinderValidOnlyWithinItsRange) {
  const SensorParams p;  // max 150 m, sigma 0.1 m
  SensorSuite suite(p, 17);
  AircraftState s = level_flight(0.0);
  int i = 0;
  auto at = [&](double altitude, double terrain) {
    s.time_s = 0.01 * i++;
    s.position_ned_m.z() = -altitude;
    return suite.sample(s, terrain);
  };
  for (int k = 0; k < 200; ++k) {
    const SensorReadings in_range = at(100.0, 20.0);
    ASSERT_TRUE(in_range.rangefinder_valid);
    ASSERT_NEAR(in_range.rangefinder_agl_m, 80.0, 0.6);
    const SensorReadings too_high = at(200.0, 20.0);  // 180 m above the ground
    ASSERT_FALSE(too_high.rangefinder_valid);
    ASSERT_EQ(too_high.rangefinder_agl_m, 0.0);
    ASSERT_FALSE(at(10.0, 20.0).rangefinder_valid);   // below the ground
    ASSERT_TRUE(at(149.0, 0.0).rangefinder_valid);    // 10 sigma inside
    ASSERT_FALSE(at(151.0, 0.0).rangefinder_valid);   // 10 sigma outside
  }
  SensorParams exact = perfect_sensors();
  exact.rangefinder_max_m = 50.0;
  SensorSuite perfect(exact, 1);
  EXPECT_TRUE(perfect.sample(level_flight(0.0), 50.0).rangefinder_valid);    // 50 m: the edge
  EXPECT_FALSE(perfect.sample(level_flight(0.1), 49.0).rangefinder_valid);  // 51 m
  EXPECT_TRUE(perfect.sample(level_flight(0.2), 100.0).rangefinder_valid);  // 0 m
}

TEST(Sensors, DeterministicBySeed) {
  const SensorParams p;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    SensorSuite a(p, seed), b(p, seed), c(p, seed + 1);
    int differing = 0;
    for (int i = 0; i < 100; ++i) {
      const AircraftState s = level_flight(0.01 * i);
      const SensorReadings ra = a.sample(s, 5.0), rb = b.sample(s, 5.0), rc = c.sample(s, 5.0);
      ASSERT_EQ(ra.gps.position_ned_m, rb.gps.position_ned_m);
      ASSERT_EQ(ra.gps.velocity_ned_mps, rb.gps.velocity_ned_mps);
      ASSERT_EQ(ra.gyro_radps, rb.gyro_radps);
      ASSERT_EQ(ra.yaw_rad, rb.yaw_rad);
      ASSERT_EQ(ra.airspeed_mps, rb.airspeed_mps);
      ASSERT_EQ(ra.baro_altitude_m, rb.baro_altitude_m);
      ASSERT_EQ(ra.rangefinder_agl_m, rb.rangefinder_agl_m);
      if (ra.gyro_radps != rc.gyro_radps && ra.airspeed_mps != rc.airspeed_mps &&
          ra.gps.position_ned_m != rc.gps.position_ned_m)
        ++differing;
    }
    EXPECT_EQ(differing, 100) << "seed " << seed;
  }
}

TEST(Sensors, ValidateNamesTheField) {
  EXPECT_EQ(validate(SensorParams{}), "");
  EXPECT_EQ(validate(perfect_sensors()), "");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    double SensorParams::*field;
    double value;
    const char* expected;
  };
  const Case cases[] = {
      {&SensorParams::gps_rate_hz, 0.0, "sensors.gps_rate_hz = 0 is out of range (0, 100]"},
      {&SensorParams::gps_rate_hz, 101.0, "sensors.gps_rate_hz = 101"},
      {&SensorParams::gps_sigma_ne_m, -0.5,
       "sensors.gps_sigma_ne_m = -0.5 is out of range [0, 100]"},
      {&SensorParams::gps_sigma_d_m, 101.0, "sensors.gps_sigma_d_m"},
      {&SensorParams::gps_time_constant_s, 0.0,
       "sensors.gps_time_constant_s = 0 is out of range (0"},
      {&SensorParams::gps_velocity_sigma_mps, 11.0,
       "sensors.gps_velocity_sigma_mps = 11 is out of range [0, 10]"},
      {&SensorParams::gyro_sigma_radps, 1.5,
       "sensors.gyro_sigma_radps = 1.5 is out of range [0, 1]"},
      {&SensorParams::attitude_sigma_rad, nan, "sensors.attitude_sigma_rad"},
      {&SensorParams::pitot_sigma_pa, 1001.0,
       "sensors.pitot_sigma_pa = 1001 is out of range [0, 1000]"},
      {&SensorParams::baro_sigma_pa, -1.0, "sensors.baro_sigma_pa"},
      {&SensorParams::air_density_kgm3, 0.0, "sensors.air_density_kgm3"},
      {&SensorParams::air_density_kgm3, std::numeric_limits<double>::infinity(),
       "sensors.air_density_kgm3"},
      {&SensorParams::rangefinder_sigma_m, -0.1, "sensors.rangefinder_sigma_m"},
      {&SensorParams::rangefinder_max_m, 0.0, "sensors.rangefinder_max_m"},
  };
  for (const Case& c : cases) {
    SensorParams p;
    p.*c.field = c.value;
    const std::string why = validate(p);
    EXPECT_TRUE(contains(why, c.expected)) << "got '" << why << "', wanted '" << c.expected << "'";
    EXPECT_THROW(SensorSuite(p, 1), std::invalid_argument) << c.expected;
  }
}

TEST(Sensors, TimeMustNotGoBackwards) {
  SensorSuite suite(SensorParams{}, 1);
  suite.sample(level_flight(1.0), 0.0);
  EXPECT_NO_THROW(suite.sample(level_flight(1.0), 0.0));  // the same time again is fine
  EXPECT_THROW(suite.sample(level_flight(0.5), 0.0), std::invalid_argument);
  EXPECT_THROW(suite.sample(level_flight(std::numeric_limits<double>::quiet_NaN()), 0.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace mavoid::aircraft
