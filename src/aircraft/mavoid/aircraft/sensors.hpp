#pragma once
// The sensors the autopilot reads (vehicle::SensorReadings, the contract), as a simulator
// produces them from the true state (Beard and McLain, "Small Unmanned Aircraft" ch. 7): GPS with Gauss-Markov position error and white
// velocity noise at its own rate, rate gyros, an attitude solution (AHRS), pitot airspeed,
// barometric altitude and a downward rangefinder for height above ground. The autopilot sees
// only SensorReadings, never an AircraftState, so its code is the same in flight.
// The GPS error starts at zero: the map is taken as registered to the GPS at launch, so what
// the aircraft meets is the drift over the flight (about 2 m in 100 s), not the receiver's
// absolute error (about 5 m standing), which a survey at launch removes.
#include <cstdint>
#include <string>

#include "mavoid/geometry/random.hpp"
#include "mavoid/aircraft/state.hpp"
#include "mavoid/vehicle/readings.hpp"
#include "mavoid/geometry/vec.hpp"

namespace mavoid::aircraft {

using vehicle::GpsFix;
using vehicle::LaserReturn;
using vehicle::SensorReadings;

// Noise levels. Defaults: Beard and McLain Table 7.1 and §7.5 (GPS sigma 0.21 m north and east,
// 0.40 m down per 1 s step of the Gauss-Markov error, time constant 1100 s, velocity sigma
// 0.05 m/s), gyro sigma
// 0.13 deg/s, pitot 2 Pa, baro 10 Pa. Zero sigmas give perfect sensors.
struct SensorParams {
  double gps_rate_hz = 5.0;
  double gps_sigma_ne_m = 0.21;
  double gps_sigma_d_m = 0.40;
  double gps_time_constant_s = 1100.0;
  double gps_velocity_sigma_mps = 0.05;
  double gyro_sigma_radps = geometry::deg_to_rad(0.13);
  double attitude_sigma_rad = geometry::deg_to_rad(0.2);
  double pitot_sigma_pa = 2.0;
  double baro_sigma_pa = 10.0;
  double air_density_kgm3 = 1.2682;
  double rangefinder_sigma_m = 0.1;
  double rangefinder_max_m = 150.0;
};

// Empty, or a message naming the bad field and its allowed range, e.g.
// "sensors.gps_rate_hz = 0 is out of range (0, 100]". All fields finite; gps_rate_hz (0, 100];
// sigmas >= 0 and at most 100 m (GPS position, rangefinder), 10 m/s (GPS velocity), 1 rad/s
// (gyro), 1 rad (attitude), 1000 Pa (pitot, baro); time constant, air density and
// rangefinder range > 0.
std::string validate(const SensorParams& p);

// Standard gravity used to turn a barometric pressure error into an altitude error.

// The models, all noises independent and Gaussian:
//  - GPS: a fix at t = 0, Ts, 2 Ts, ... (Ts = 1 / gps_rate_hz; the first sample at or after each
//    of these times, within 1 us, takes it; the very first sample always takes one). Position =
//    truth + nu, with per axis nu <- exp(-Ts / gps_time_constant_s) nu + N(0, sigma) at every
//    fix including the first, from nu = 0 (Beard and McLain eq. 7.17; sigma_ne for N and E,
//    sigma_d for D), so fix n (from 0) has error variance sigma^2 sum_{j=0..n} exp(-2 j Ts / k).
//    Velocity = truth ground velocity + N(0, gps_velocity_sigma_mps) per axis. Between fixes
//    the last fix is repeated with fresh = false.
//  - gyro: body rates + white noise; AHRS: roll, pitch, yaw + white noise, yaw wrapped to
//    (-pi, pi].
//  - pitot: differential pressure rho Va^2 / 2 + N(0, pitot_sigma_pa), negative clamped to 0,
//    converted back to airspeed. baro: altitude + N(0, baro_sigma_pa) / (rho g).
//  - rangefinder: altitude - terrain_height_m + N(0, rangefinder_sigma_m); valid when the
//    noisy value is in [0, rangefinder_max_m], otherwise rangefinder_agl_m is 0.
// With every sigma 0 the readings equal the truth exactly. Each sample draws nine standard
// normals, and a fix six more (before the others), whatever the sigmas.
class SensorSuite {
 public:
  // Throws std::invalid_argument when validate(params) is not empty.
  SensorSuite(const SensorParams& params, std::uint64_t seed);
  // Readings at truth.time_s. terrain_height_m is the ground's altitude under the aircraft
  // (for the rangefinder); the caller, which knows the world, supplies it. truth.time_s must
  // be finite and not decrease from one call to the next (std::invalid_argument otherwise).
  SensorReadings sample(const AircraftState& truth, double terrain_height_m);
  [[nodiscard]] const SensorParams& params() const { return params_; }

 private:
  SensorParams params_;
  geometry::Rng rng_;
  Vec3 gps_error_m_{Vec3::Zero()};  // Gauss-Markov state
  double next_fix_s_ = 0.0;
  double last_sample_s_ = -1.0;
  bool sampled_ = false;            // sample() has been called
  std::int64_t fix_slot_ = 0;       // index k of the next fix time k Ts
  GpsFix fix_;
};

}  // namespace mavoid::aircraft
