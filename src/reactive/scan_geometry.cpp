#include "mavoid/reactive/scan_geometry.hpp"

#include <cmath>

namespace mavoid::reactive {

namespace {
}

Vec2 predict_position(const Vec2& p, double psi, double v, double phi, double sigma) {
  const double w = geometry::kGravityMps2 * std::tan(phi) / v;  // eq. 4
  const double turned = w * sigma;
  if (std::abs(turned) < 1e-6) {
    // Second-order series of eq. 7 in w s: the straight line bent by the small turn.
    const double half = 0.5 * turned;
    return p + v * sigma * Vec2{std::cos(psi + half), std::sin(psi + half)};
  }
  const double r = v / w;
  return p + r * Vec2{std::sin(psi + turned) - std::sin(psi), std::cos(psi) - std::cos(psi + turned)};
}

Vec3 ned_to_body(const Vec3& point, const Vec3& position, double roll, double pitch, double yaw) {
  const Eigen::Matrix3d r_body_from_ned =
      (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
       Eigen::AngleAxisd(roll, Vec3::UnitX()))
          .toRotationMatrix()
          .transpose();
  return r_body_from_ned * (point - position);
}

GimbalAngles gimbal_angles_to(const Vec3& target, const Vec3& position, double roll, double pitch, double yaw) {
  const Vec3 b = ned_to_body(target, position, roll, pitch, yaw);
  return {std::atan2(b.y(), b.x()), std::atan2(-b.z(), std::hypot(b.x(), b.y()))};
}

Vec3 beam_direction_ned(const GimbalAngles& g, double roll, double pitch, double yaw) {
  // Body axes: x forward, y right, z down; elevation up is -z.
  const double ce = std::cos(g.elevation_rad);
  const Vec3 body{ce * std::cos(g.azimuth_rad), ce * std::sin(g.azimuth_rad), -std::sin(g.elevation_rad)};
  const Eigen::Matrix3d r_ned_from_body =
      (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
       Eigen::AngleAxisd(roll, Vec3::UnitX()))
          .toRotationMatrix();
  return (r_ned_from_body * body).normalized();
}

Vec3 beam_point_ned(const Vec3& position, const GimbalAngles& g, double roll, double pitch, double yaw, double range_m) {
  return position + range_m * beam_direction_ned(g, roll, pitch, yaw);
}

}  // namespace mavoid::reactive
