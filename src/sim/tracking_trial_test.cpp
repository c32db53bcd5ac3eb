// The tracking trial: what the aircraft is measured to stray by, and the clearance that follows.
#include <gtest/gtest.h>

#include <cmath>

#include "mavoid/sim/tracking_trial.hpp"

namespace mavoid::sim {
namespace {

planning::FlightConstraints city_flight(double turn_radius_m) {
  planning::FlightConstraints f;
  f.turn_radius_m = turn_radius_m;
  f.altitude_m = 50.0;
  return f;
}

SimParams windy(std::uint64_t seed) {
  SimParams s;
  s.seed = seed;
  s.wind.steady_ned_mps = {3.0, 5.2, 0.0};
  s.wind.gusts = aircraft::dryden_preset("light", 50.0);
  return s;
}

TEST(TrackingTrial, TheSameSeedMeasuresTheSameAndTheClearanceCoversWhatWasMeasured) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const TrackingTrial a = fly_tracking_trial(windy(seed), city_flight(69.0));
    const TrackingTrial b = fly_tracking_trial(windy(seed), city_flight(69.0));
    ASSERT_EQ(a.status, SimStatus::kOk) << a.message;
    EXPECT_EQ(a.flights, 3u);
    EXPECT_EQ(a.max_cross_track_m, b.max_cross_track_m);
    EXPECT_EQ(a.max_altitude_error_m, b.max_altitude_error_m);
    const double worst = std::max(a.max_cross_track_m, a.max_altitude_error_m);
    EXPECT_GE(a.needed_clearance_m, 1.3 * worst);
    EXPECT_LT(a.needed_clearance_m, 1.3 * worst + 0.5);
    EXPECT_EQ(std::fmod(a.needed_clearance_m, 0.5), 0.0);
    // Wind, gusts and the GPS's drift: a few metres, not none and not tens.
    EXPECT_GT(worst, 1.0) << "seed " << seed;
    EXPECT_LT(worst, 12.0) << "seed " << seed;
  }
}

TEST(TrackingTrial, PerfectSensorsInCalmAirStrayLessThanNoiseWindAndGusts) {
  SimParams calm;
  aircraft::SensorParams& p = calm.sensors;
  p.gps_sigma_ne_m = p.gps_sigma_d_m = p.gps_velocity_sigma_mps = 0.0;
  p.gyro_sigma_radps = p.attitude_sigma_rad = p.pitot_sigma_pa = p.baro_sigma_pa = p.rangefinder_sigma_m = 0.0;
  const TrackingTrial exact = fly_tracking_trial(calm, city_flight(50.0));
  ASSERT_EQ(exact.status, SimStatus::kOk) << exact.message;
  // The autopilot alone on 90 deg kappa-corners: the corner tolerance of docs/flight-simulation.md.
  EXPECT_LT(exact.max_cross_track_m, 2.0);
  EXPECT_LT(exact.max_altitude_error_m, 1.0);
  const TrackingTrial rough = fly_tracking_trial(windy(1), city_flight(69.0));
  EXPECT_GT(std::max(rough.max_cross_track_m, rough.max_altitude_error_m),
            std::max(exact.max_cross_track_m, exact.max_altitude_error_m));
}

TEST(TrackingTrial, ALongerCourseMeetsMoreOfTheGpsDrift) {
  // The drift grows with the time flown (Gauss-Markov, 1100 s): over many seeds a 10 km course
  // strays further than a 1 km one.
  double short_sum = 0.0, long_sum = 0.0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    SimParams s;
    s.seed = seed;
    TrackingTrialParams p;
    p.course_m = 1000.0;
    short_sum += fly_tracking_trial(s, city_flight(50.0), p).max_cross_track_m;
    p.course_m = 10000.0;
    long_sum += fly_tracking_trial(s, city_flight(50.0), p).max_cross_track_m;
  }
  EXPECT_GT(long_sum, 1.5 * short_sum);
}

TEST(TrackingTrial, BadParametersAreRefusedByName) {
  TrackingTrialParams p;
  p.flights = 0;
  EXPECT_NE(validate(p).find("flights = 0"), std::string::npos);
  p = {};
  p.margin = 0.5;
  EXPECT_NE(validate(p).find("margin = 0.5"), std::string::npos);
  p = {};
  p.course_m = -1.0;
  const TrackingTrial t = fly_tracking_trial(SimParams{}, city_flight(50.0), p);
  EXPECT_EQ(t.status, SimStatus::kBadInput);
  EXPECT_NE(t.message.find("course_m = -1"), std::string::npos);
}

}  // namespace
}  // namespace mavoid::sim
