#pragma once
// The laser scan scheduler of paper §IV.A, read as paper-notes §5 does. Two algorithms take
// turns, one per shot:
//  1. trajectory scan: aim at where the aircraft will be sigma seconds ahead (eq. 7, corrected),
//     sigma stepping through look-ahead distances from look_ahead_min_m to the laser's range,
//     skipping points a stored miss already showed free;
//  2. dimension scan: drop stored points behind the aircraft; leave out points with two hit
//     neighbours within triangle_width/2 (seen on both sides); take the nearest remaining hit;
//     if it has one neighbour within triangle_width/2 aim triangle_width/2 beyond it on the other
//     side, else on a side drawn at random, biased toward the planned path.
// The gimbal command comes from eqs. 8-10 (corrected), within the gimbal's limits. Aircraft
// code: it uses the memory it is given and allocates nothing.
#include <cstdint>
#include <limits>

#include "mavoid/geometry/random.hpp"
#include "mavoid/reactive/point_memory.hpp"
#include "mavoid/reactive/scan_geometry.hpp"
#include "mavoid/geometry/gimbal.hpp"
#include "mavoid/geometry/vec.hpp"

namespace mavoid::reactive {

struct ScanParams {
  double triangle_width_m = 35.0;       // §IV.B's triangle_width (Fig. 10: 35 m)
  double look_ahead_min_m = 60.0;       // nearest trajectory-scan point
  geometry::LaserReach laser;           // its range is the farthest scan point; aimed within its stops
  int look_ahead_steps = 6;             // points per sweep along the predicted trajectory
  double behind_margin_m = 10.0;        // points this far behind the aircraft are forgotten
  // A point this close to a missed beam counts as scanned. At 5 m, beams fired along a leg
  // from a few metres off it (after the corner onto it) passed beside a tower's edge and counted
  // the leg inside it as free: Theorem V.1's exact campaign at 3 r_t went from 10 collisions in
  // 1 000 to 0 at 2 m (docs/reactive.md).
  double revisit_radius_m = 2.0;
  double path_side_bias = 0.75;         // chance of the planned path's side when no neighbour decides
  // Beyond the paper: where the caller gives the path it follows, the trajectory scan looks at
  // the points on it at the look-ahead distances, so that before a corner it looks along the
  // next leg, where the aircraft will fly, not along eq. 7's continuation of the current turn
  // (or straight on into the building at the street's end). false: eq. 7 only, as printed.
  bool follow_path = true;
};

// The aircraft as its own navigation estimates it.
struct AircraftPose {
  Vec3 position_ned_m{Vec3::Zero()};
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  double airspeed_mps = 0.0;
  // Over the ground (GPS): in wind the aircraft's track is its course, not its heading, so the
  // trajectory scan predicts eq. 7 along the course at the groundspeed (eq. 7 as printed
  // assumes no wind). NaN: heading and airspeed are used.
  double course_rad = std::numeric_limits<double>::quiet_NaN();
  double groundspeed_mps = std::numeric_limits<double>::quiet_NaN();
};

struct ScanAim {
  // kProbe (beyond the paper): aimed above an obstacle point by the caller, to learn whether the
  // obstacle's top is below a climb's altitude (flight::ReactiveGuidance, "the elevation probe").
  enum class Purpose { kTrajectory, kDimension, kProbe } purpose = Purpose::kTrajectory;
  GimbalAngles gimbal;
  Vec3 target_ned_m{Vec3::Zero()};
  int side = 0;           // dimension scan: +1 right of the line of sight, -1 left
  bool clamped = false;   // the target lay outside the gimbal's reach
};

class ScanScheduler {
 public:
  ScanScheduler(const ScanParams& params, std::uint64_t seed);
  // The next shot. Forgets points behind the aircraft (the only change it makes to memory).
  // preferred_side: the planned path's side of the nearest obstacle point's line of sight
  // (+1 right, -1 left, 0 unknown).
  // path_ahead: when given, look_ahead_steps points on the path followed, at look_ahead_m(k)
  // beyond the aircraft's place on it (non-finite where the path has ended).
  ScanAim next(const AircraftPose& pose, PointMemory& memory, int preferred_side, const Vec2* path_ahead = nullptr);
  // A shot the caller aims itself (ScanAim::Purpose::kProbe), within the gimbal's limits; the
  // two scans' turns are not advanced. Forgets points behind the aircraft, as next() does.
  ScanAim aim_probe(const Vec3& target, const AircraftPose& pose, PointMemory& memory) const;
  // The trajectory scan's k-th look-ahead distance (k in [0, look_ahead_steps)).
  [[nodiscard]] double look_ahead_m(int k) const;
  // Stores what a shot found: the point hit, or the end of the beam that returned nothing.
  static void record(const AircraftPose& pose, const GimbalAngles& fired, bool hit, double range_m, double t_s,
                     std::uint32_t shot, double laser_range_m, PointMemory& memory);
  [[nodiscard]] const ScanParams& params() const { return params_; }

 private:
  bool scanned(const Vec3& target, const PointMemory& memory) const;
  void forget_behind(const AircraftPose& pose, PointMemory& memory) const;
  ScanAim aim_at(const Vec3& target, const AircraftPose& pose, ScanAim::Purpose purpose, int side) const;
  ScanParams params_;
  geometry::Rng rng_;
  bool dimension_turn_ = false;
  int trajectory_step_ = 0;
};

}  // namespace mavoid::reactive
