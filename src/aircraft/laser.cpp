#include "mavoid/aircraft/laser.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>


namespace mavoid::aircraft {

std::string validate(const LaserParams& p) {
  auto bad = [](const char* field, double v, const char* range) {
    return fmt::format("laser.{} = {} is out of range {}", field, v, range);
  };
  const double half_pi = geometry::kPi / 2.0;
  if (!(std::isfinite(p.reach.range_m) && p.reach.range_m > 0.0 && p.reach.range_m <= 10000.0))
    return bad("range_m", p.reach.range_m, "(0, 10000]");
  if (!(std::isfinite(p.rate_hz) && p.rate_hz > 0.0 && p.rate_hz <= 1000.0)) return bad("rate_hz", p.rate_hz, "(0, 1000]");
  if (!(std::isfinite(p.reach.azimuth_limit_rad) && p.reach.azimuth_limit_rad >= 0.0 && p.reach.azimuth_limit_rad <= geometry::kPi))
    return bad("azimuth_limit_rad", p.reach.azimuth_limit_rad, "[0, pi]");
  if (!(std::isfinite(p.reach.elevation_min_rad) && p.reach.elevation_min_rad >= -half_pi && p.reach.elevation_min_rad <= 0.0))
    return bad("elevation_min_rad", p.reach.elevation_min_rad, "[-pi/2, 0]");
  if (!(std::isfinite(p.reach.elevation_max_rad) && p.reach.elevation_max_rad >= 0.0 && p.reach.elevation_max_rad <= half_pi))
    return bad("elevation_max_rad", p.reach.elevation_max_rad, "[0, pi/2]");
  if (!(std::isfinite(p.fixed_elevation_rad) && std::abs(p.fixed_elevation_rad) <= half_pi))
    return bad("fixed_elevation_rad", p.fixed_elevation_rad, "[-pi/2, pi/2]");
  if (!(std::isfinite(p.range_sigma_m) && p.range_sigma_m >= 0.0 && p.range_sigma_m <= 100.0))
    return bad("range_sigma_m", p.range_sigma_m, "[0, 100]");
  if (!(std::isfinite(p.dropout_probability) && p.dropout_probability >= 0.0 && p.dropout_probability < 1.0))
    return bad("dropout_probability", p.dropout_probability, "[0, 1)");
  return {};
}

LaserRanger::LaserRanger(const LaserParams& params, std::uint64_t seed) : params_(params), rng_(seed) {}

LaserShot LaserRanger::fire(const AircraftState& truth, const GimbalCommand& command, const world::World& world) {
  LaserShot shot;
  shot.t_s = truth.time_s;
  if (params_.fixed_forward) {
    shot.gimbal.elevation_rad = params_.fixed_elevation_rad;
  } else {
    shot.gimbal.azimuth_rad = std::clamp(command.azimuth_rad, -params_.reach.azimuth_limit_rad, params_.reach.azimuth_limit_rad);
    shot.gimbal.elevation_rad = std::clamp(command.elevation_rad, params_.reach.elevation_min_rad, params_.reach.elevation_max_rad);
  }
  shot.origin_ned_m = truth.position_ned_m;
  shot.direction_ned = geometry::beam_direction_ned(shot.gimbal, truth.roll_rad, truth.pitch_rad, truth.yaw_rad);
  // The same two draws every shot, hit or not, so that one shot's outcome does not shift the
  // random numbers of the next.
  const double noise = params_.range_sigma_m * geometry::standard_normal(rng_);
  const bool drop = geometry::uniform01(rng_) < params_.dropout_probability;
  const std::optional<double> range = world.raycast(shot.origin_ned_m, shot.direction_ned, params_.reach.range_m);
  if (range) {
    shot.true_range_m = *range;
    if (drop) {
      shot.dropout = true;
    } else {
      const double measured = std::max(*range + noise, 0.0);
      if (measured <= params_.reach.range_m) {
        shot.hit = true;
        shot.range_m = measured;
      }
    }
  }
  ++shots_;
  next_shot_s_ = static_cast<double>(shots_) / params_.rate_hz;
  return shot;
}

}  // namespace mavoid::aircraft
