#include "mavoid/aircraft/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace mavoid::aircraft {

namespace {

using geometry::standard_normal;

constexpr double kFixTimeTolerance_s = 1e-6;

Vec3 normal3(geometry::Rng& rng) {
  const double x = standard_normal(rng);
  const double y = standard_normal(rng);
  const double z = standard_normal(rng);
  return {x, y, z};
}

}  // namespace

std::string validate(const SensorParams& p) {
  struct Field {
    const char* name;
    double value;
    double hi;            // upper bound, inclusive; infinity for none
    bool lower_open;      // (0, hi] rather than [0, hi]
  };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Field fields[] = {
      {"sensors.gps_rate_hz", p.gps_rate_hz, 100.0, true},
      {"sensors.gps_sigma_ne_m", p.gps_sigma_ne_m, 100.0, false},
      {"sensors.gps_sigma_d_m", p.gps_sigma_d_m, 100.0, false},
      {"sensors.gps_time_constant_s", p.gps_time_constant_s, kInf, true},
      {"sensors.gps_velocity_sigma_mps", p.gps_velocity_sigma_mps, 10.0, false},
      {"sensors.gyro_sigma_radps", p.gyro_sigma_radps, 1.0, false},
      {"sensors.attitude_sigma_rad", p.attitude_sigma_rad, 1.0, false},
      {"sensors.pitot_sigma_pa", p.pitot_sigma_pa, 1000.0, false},
      {"sensors.baro_sigma_pa", p.baro_sigma_pa, 1000.0, false},
      {"sensors.air_density_kgm3", p.air_density_kgm3, kInf, true},
      {"sensors.rangefinder_sigma_m", p.rangefinder_sigma_m, 100.0, false},
      {"sensors.rangefinder_max_m", p.rangefinder_max_m, kInf, true},
  };
  for (const Field& f : fields) {
    const bool lower_ok = f.lower_open ? f.value > 0.0 : f.value >= 0.0;
    if (!std::isfinite(f.value) || !lower_ok || !(f.value <= f.hi)) {
      const std::string range =
          std::isinf(f.hi) ? fmt::format("{}0, inf)", f.lower_open ? "(" : "[")
                           : fmt::format("{}0, {}]", f.lower_open ? "(" : "[", f.hi);
      return fmt::format("{} = {} is out of range {}", f.name, f.value, range);
    }
  }
  return {};
}

SensorSuite::SensorSuite(const SensorParams& params, std::uint64_t seed)
    : params_(params), rng_(seed) {
  if (std::string why = validate(params_); !why.empty()) throw std::invalid_argument(why);
}

SensorReadings SensorSuite::sample(const AircraftState& truth, double terrain_height_m) {
  const double t = truth.time_s;
  if (!std::isfinite(t)) throw std::invalid_argument("SensorSuite::sample: time is not finite");
  if (sampled_ && t < last_sample_s_) {
    throw std::invalid_argument(fmt::format(
        "SensorSuite::sample: time went backwards from {} s to {} s", last_sample_s_, t));
  }
  const SensorParams& p = params_;
  const double fix_interval_s = 1.0 / p.gps_rate_hz;

  // GPS (Beard and McLain §7.5): Gauss-Markov position error, white velocity noise.
  fix_.fresh = false;
  if (!sampled_ || t >= next_fix_s_ - kFixTimeTolerance_s) {
    // Beard and McLain eq. 7.17 gives the increment sigma for a 1 Hz receiver; at another
    // rate the increment is scaled so that the process, and so the drift over a flight, is the
    // same continuous Gauss-Markov process whatever the fix rate.
    const double decay = std::exp(-fix_interval_s / p.gps_time_constant_s);
    const double decay_1hz = std::exp(-1.0 / p.gps_time_constant_s);
    const double rate_scale = std::sqrt((1.0 - decay * decay) / (1.0 - decay_1hz * decay_1hz));
    const Vec3 sigma = rate_scale * Vec3{p.gps_sigma_ne_m, p.gps_sigma_ne_m, p.gps_sigma_d_m};
    gps_error_m_ = decay * gps_error_m_ + sigma.cwiseProduct(normal3(rng_));
    const Vec3 velocity_noise = p.gps_velocity_sigma_mps * normal3(rng_);
    fix_.fresh = true;
    fix_.time_s = t;
    fix_.position_ned_m = truth.position_ned_m + gps_error_m_;
    fix_.velocity_ned_mps = truth.velocity_ned_mps + velocity_noise;
    fix_slot_ =
        static_cast<std::int64_t>(std::floor((t + kFixTimeTolerance_s) / fix_interval_s)) + 1;
    next_fix_s_ = static_cast<double>(fix_slot_) * fix_interval_s;
  }
  sampled_ = true;
  last_sample_s_ = t;

  SensorReadings r;
  r.time_s = t;
  r.gps = fix_;
  r.gyro_radps = truth.body_rates_radps + p.gyro_sigma_radps * normal3(rng_);

  const Vec3 attitude_noise = p.attitude_sigma_rad * normal3(rng_);
  r.roll_rad = truth.roll_rad + attitude_noise.x();
  r.pitch_rad = truth.pitch_rad + attitude_noise.y();
  r.yaw_rad = geometry::wrap_pi(truth.yaw_rad + attitude_noise.z());

  // Pitot: differential pressure, then back to airspeed. With no noise the truth is passed
  // through, so that perfect sensors are exact (the round trip through the pressure rounds).
  const double pitot_noise_pa = p.pitot_sigma_pa * standard_normal(rng_);
  if (p.pitot_sigma_pa == 0.0) {
    r.airspeed_mps = truth.airspeed_mps;
  } else {
    const double rho = p.air_density_kgm3;
    const double dp = 0.5 * rho * truth.airspeed_mps * truth.airspeed_mps + pitot_noise_pa;
    r.airspeed_mps = std::sqrt(2.0 * std::max(dp, 0.0) / rho);
  }

  // Barometer: a static-pressure error dp reads as an altitude error dp / (rho g).
  const double baro_noise_pa = p.baro_sigma_pa * standard_normal(rng_);
  r.baro_altitude_m = truth.altitude_m() + baro_noise_pa / (p.air_density_kgm3 * geometry::kGravityMps2);

  const double agl =
      truth.altitude_m() - terrain_height_m + p.rangefinder_sigma_m * standard_normal(rng_);
  r.rangefinder_valid = agl >= 0.0 && agl <= p.rangefinder_max_m;
  r.rangefinder_agl_m = r.rangefinder_valid ? agl : 0.0;
  return r;
}

}  // namespace mavoid::aircraft
