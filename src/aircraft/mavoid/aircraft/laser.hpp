#pragma once
// The virtual laser ranger of paper §II and §IV.A: one beam on a two-axis gimbal (azimuth
// about +-60 deg, an elevation axis with limits), a range limit (400 m on non-reflective
// surfaces, like the hardware), a shot rate (2-3 Hz when scanning, as the paper assumes in
// simulation; the hardware was fixed forward at 10 Hz), range noise and dropouts, all seeded.
// It is a simulated sensor: it knows the world and the true attitude, and returns only a range
// and the gimbal angles it was fired at; turning hits into points is the aircraft's business.
#include <cstdint>
#include <optional>
#include <string>

#include "mavoid/geometry/random.hpp"
#include "mavoid/geometry/gimbal.hpp"
#include "mavoid/aircraft/state.hpp"
#include "mavoid/world/world.hpp"
#include "mavoid/geometry/vec.hpp"

namespace mavoid::aircraft {

struct LaserParams {
  geometry::LaserReach reach;         // range and gimbal stops
  double rate_hz = 3.0;
  bool fixed_forward = false;          // the hardware's mode: one fixed direction in the body
  // Where the fixed beam points, above the body x axis: mounted to look along the flight path,
  // it sits the cruise angle of attack below the nose (the Aerosonde trims at about -10 deg of
  // this at 20 m/s). The paper gives no mounting angle; 0 is along the nose.
  double fixed_elevation_rad = 0.0;
  double range_sigma_m = 0.3;          // white range noise (not stated in the paper: chosen)
  double dropout_probability = 0.02;   // a shot that returns nothing although something is there
};

// Empty, or a message naming "laser.<field>" and its allowed range.
std::string validate(const LaserParams& p);

// Gimbal angles relative to the body axes: azimuth positive to the right of the nose,
// elevation positive up; the aircraft computes them with geometry::gimbal_angles_to (the
// corrected eqs. 8-10).
using GimbalCommand = geometry::GimbalAngles;

struct LaserShot {
  double t_s = 0.0;
  GimbalCommand gimbal;             // as fired, after the gimbal's limits
  bool hit = false;                 // a return within range
  bool dropout = false;             // the beam met a surface but returned nothing
  double range_m = 0.0;             // measured (noisy) range, when hit
  double true_range_m = 0.0;        // for reports and tests: the exact distance, when any
  Vec3 origin_ned_m{Vec3::Zero()};  // where it was fired from (true position)
  Vec3 direction_ned{Vec3::Zero()}; // unit beam direction in NED (true attitude)
};

class LaserRanger {
 public:
  LaserRanger(const LaserParams& params, std::uint64_t seed);
  // True when a shot is due at time t_s (the first at t = 0, then every 1 / rate_hz).
  [[nodiscard]] bool due(double t_s) const { return t_s + 1e-9 >= next_shot_s_; }
  // Fires at the commanded angles (clamped to the gimbal; ignored in fixed-forward mode) from
  // the true state into the world, and schedules the next shot.
  LaserShot fire(const AircraftState& truth, const GimbalCommand& command, const world::World& world);
  [[nodiscard]] const LaserParams& params() const { return params_; }

 private:
  LaserParams params_;
  geometry::Rng rng_;
  double next_shot_s_ = 0.0;
  std::uint64_t shots_ = 0;
};

}  // namespace mavoid::aircraft
