#include "mavoid/reactive/scan_scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mavoid/geometry/segment.hpp"

namespace mavoid::reactive {

namespace {
// Distance from p to the segment a-b in 3-D.
double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}
}  // namespace

ScanScheduler::ScanScheduler(const ScanParams& params, std::uint64_t seed) : params_(params), rng_(seed) {}

bool ScanScheduler::scanned(const Vec3& target, const PointMemory& memory) const {
  for (std::size_t i = 0; i < memory.size(); ++i) {
    const ScanPoint& p = memory[i];
    if (!p.hit && distance_to_segment(target, p.origin_ned_m, p.position_ned_m) <= params_.revisit_radius_m) return true;
  }
  return false;
}

ScanAim ScanScheduler::aim_at(const Vec3& target, const AircraftPose& pose, ScanAim::Purpose purpose, int side) const {
  ScanAim aim;
  aim.purpose = purpose;
  aim.target_ned_m = target;
  aim.side = side;
  const GimbalAngles g = geometry::gimbal_angles_to(target, pose.position_ned_m, pose.roll_rad, pose.pitch_rad, pose.yaw_rad);
  aim.gimbal.azimuth_rad = std::clamp(g.azimuth_rad, -params_.laser.azimuth_limit_rad, params_.laser.azimuth_limit_rad);
  aim.gimbal.elevation_rad = std::clamp(g.elevation_rad, params_.laser.elevation_min_rad, params_.laser.elevation_max_rad);
  aim.clamped = aim.gimbal.azimuth_rad != g.azimuth_rad || aim.gimbal.elevation_rad != g.elevation_rad;
  return aim;
}

double ScanScheduler::look_ahead_m(int k) const {
  const int steps = std::max(params_.look_ahead_steps, 1);
  const double frac = steps > 1 ? static_cast<double>(k) / (steps - 1) : 0.0;
  return params_.look_ahead_min_m + frac * (params_.laser.range_m - params_.look_ahead_min_m);
}

void ScanScheduler::forget_behind(const AircraftPose& pose, PointMemory& memory) const {
  const Vec2 here = geometry::horizontal(pose.position_ned_m);
  // Behind the track, not the nose: a crabbing or side-slipping aircraft still flies along its course.
  const bool has_course = std::isfinite(pose.course_rad) && std::isfinite(pose.groundspeed_mps) && pose.groundspeed_mps > 1.0;
  const Vec2 ahead = geometry::unit_from_heading(has_course ? pose.course_rad : pose.yaw_rad);
  memory.remove_if([&](const ScanPoint& p) {
    return (geometry::horizontal(p.position_ned_m) - here).dot(ahead) < -params_.behind_margin_m;
  });
}

ScanAim ScanScheduler::aim_probe(const Vec3& target, const AircraftPose& pose, PointMemory& memory) const {
  forget_behind(pose, memory);
  return aim_at(target, pose, ScanAim::Purpose::kProbe, 0);
}

ScanAim ScanScheduler::next(const AircraftPose& pose, PointMemory& memory, int preferred_side, const Vec2* path_ahead) {
  const Vec2 here = geometry::horizontal(pose.position_ned_m);
  const bool has_course = std::isfinite(pose.course_rad) && std::isfinite(pose.groundspeed_mps) && pose.groundspeed_mps > 1.0;
  const Vec2 ahead = geometry::unit_from_heading(has_course ? pose.course_rad : pose.yaw_rad);
  forget_behind(pose, memory);
  const bool dimension = dimension_turn_;
  dimension_turn_ = !dimension_turn_;
  const double half_width = 0.5 * params_.triangle_width_m;

  if (dimension) {
    // The nearest hit not yet seen on both sides.
    std::size_t best = memory.size();
    double best_d2 = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < memory.size(); ++i) {
      if (!memory[i].hit) continue;
      const double d2 = (geometry::horizontal(memory[i].position_ned_m) - here).squaredNorm();
      if (d2 >= best_d2 || memory.hit_neighbours(i, half_width, 2) >= 2) continue;
      best = i;
      best_d2 = d2;
    }
    if (best < memory.size()) {
      const ScanPoint& c = memory[best];
      const Vec2 point = geometry::horizontal(c.position_ned_m);
      const Vec2 sight = (point - here).norm() > 1e-9 ? Vec2((point - here).normalized()) : ahead;
      const Vec2 right = geometry::right_normal(sight);
      int side = 0;
      // One neighbour: scan the other side.
      for (std::size_t j = 0; j < memory.size(); ++j) {
        if (j == best || !memory[j].hit) continue;
        const Vec2 q = geometry::horizontal(memory[j].position_ned_m);
        if ((q - point).norm() <= half_width) {
          side = (q - point).dot(right) > 0.0 ? -1 : 1;
          break;
        }
      }
      if (side == 0) {
        const bool toward_path = geometry::uniform01(rng_) < params_.path_side_bias;
        const int path_side = preferred_side >= 0 ? 1 : -1;
        side = preferred_side == 0 ? (geometry::uniform01(rng_) < 0.5 ? 1 : -1) : (toward_path ? path_side : -path_side);
      }
      const Vec2 t = point + side * half_width * right;
      return aim_at(Vec3{t.x(), t.y(), c.position_ned_m.z()}, pose, ScanAim::Purpose::kDimension, side);
    }
  }

  // Trajectory scan: eq. 7 at the next look-ahead distance not already shown free.
  const bool over_ground = std::isfinite(pose.course_rad) && std::isfinite(pose.groundspeed_mps) && pose.groundspeed_mps > 1.0;
  const double v = over_ground ? pose.groundspeed_mps : std::max(pose.airspeed_mps, 1.0);
  const double track_rad = over_ground ? pose.course_rad : pose.yaw_rad;
  const int steps = std::max(params_.look_ahead_steps, 1);
  auto predicted = [&](int step) {
    const Vec2 p = predict_position(here, track_rad, v, pose.roll_rad, look_ahead_m(step) / v);
    return Vec3{p.x(), p.y(), pose.position_ned_m.z()};
  };
  const int first_step = trajectory_step_;
  Vec3 target = predicted(first_step);
  bool aimed = false;
  for (int k = 0; k < steps; ++k) {
    const int step = trajectory_step_;
    trajectory_step_ = (trajectory_step_ + 1) % steps;
    if (params_.follow_path && path_ahead != nullptr && path_ahead[step].allFinite()) {
      // A point of the path beyond the gimbal's reach (past a sharp corner, an S-bend) would
      // be shot at the azimuth stop, beside the path, sweep after sweep (a tower straight
      // ahead was never seen): skipped, the points within reach are looked at instead.
      const Vec3 on{path_ahead[step].x(), path_ahead[step].y(), pose.position_ned_m.z()};
      const GimbalAngles g = geometry::gimbal_angles_to(on, pose.position_ned_m, pose.roll_rad, pose.pitch_rad, pose.yaw_rad);
      if (std::abs(g.azimuth_rad) > params_.laser.azimuth_limit_rad) continue;
      target = on;
    } else {
      target = predicted(step);
    }
    aimed = true;
    if (!scanned(target, memory)) break;
  }
  // Every point of the path beyond reach: eq. 7's sweep, one distance after another.
  if (!aimed) trajectory_step_ = (first_step + 1) % steps;
  return aim_at(target, pose, ScanAim::Purpose::kTrajectory, 0);
}

void ScanScheduler::record(const AircraftPose& pose, const GimbalAngles& fired, bool hit, double range_m, double t_s,
                           std::uint32_t shot, double laser_range_m, PointMemory& memory) {
  ScanPoint p;
  p.origin_ned_m = pose.position_ned_m;
  p.position_ned_m = beam_point_ned(pose.position_ned_m, fired, pose.roll_rad, pose.pitch_rad, pose.yaw_rad,
                                    hit ? range_m : laser_range_m);
  p.hit = hit;
  p.t_s = t_s;
  p.shot = shot;
  memory.add(p);
}

}  // namespace mavoid::reactive
