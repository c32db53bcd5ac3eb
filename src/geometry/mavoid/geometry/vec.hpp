#pragma once
// Basic vector types and angle helpers. Frame convention (docs/architecture.md): local NED,
// x = north, y = east, z = down, metres. 2-D vectors are (north, east).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace mavoid::geometry {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

inline constexpr double kPi = std::numbers::pi;

inline constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
inline constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

// Standard gravity as every model here takes it (Beard and McLain's 9.81 m/s^2): the rigid
// body, the guidance model, the sensors, the autopilot's and the path follower's bank for a
// turn, and eq. 7's predicted turn.
inline constexpr double kGravityMps2 = 9.81;

// Wraps an angle to (-pi, pi].
inline double wrap_pi(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * kPi);
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

// Wraps an angle to [0, 2 pi).
inline double wrap_two_pi(double angle_rad) {
  double a = std::fmod(angle_rad, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a;
}

// z component of the 2-D cross product a x b in (north, east) axes. Positive means b lies
// clockwise from a seen from above (a right turn in NED, since east is 90 deg right of north).
inline double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Heading (course) angle of a 2-D direction, measured from north towards east.
inline double heading_of(const Vec2& v) { return std::atan2(v.y(), v.x()); }
inline Vec2 unit_from_heading(double heading_rad) {
  return {std::cos(heading_rad), std::sin(heading_rad)};
}
// Rotates a (north, east) vector 90 deg to the right (clockwise seen from above).
inline Vec2 right_normal(const Vec2& v) { return {-v.y(), v.x()}; }

inline Vec2 horizontal(const Vec3& p) { return {p.x(), p.y()}; }
inline double altitude_of(const Vec3& ned) { return -ned.z(); }
inline Vec3 ned_from(double north_m, double east_m, double alt_m) { return {north_m, east_m, -alt_m}; }

struct Box2 {
  Vec2 min{Vec2::Constant(std::numeric_limits<double>::infinity())};
  Vec2 max{Vec2::Constant(-std::numeric_limits<double>::infinity())};
  void extend(const Vec2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Box2& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
  [[nodiscard]] Box2 inflated(double margin) const {
    return {min.array() - margin, max.array() + margin};
  }
  [[nodiscard]] bool empty() const { return !(min.x() <= max.x() && min.y() <= max.y()); }
  [[nodiscard]] bool overlaps(const Box2& b) const {
    return min.x() <= b.max.x() && b.min.x() <= max.x() && min.y() <= b.max.y() &&
           b.min.y() <= max.y();
  }
  [[nodiscard]] bool contains(const Vec2& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
};

}  // namespace mavoid::geometry
