#include "mavoid/geometry/gimbal.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace mavoid::geometry {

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

}  // namespace mavoid::geometry
