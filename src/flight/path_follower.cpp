#include "mavoid/flight/path_follower.hpp"

#include <algorithm>
#include <cmath>

namespace mavoid::flight {

namespace {
}

const char* to_string(PathKind kind) { return kind == PathKind::kLine ? "line" : "orbit"; }

FollowCommand PathFollower::follow(const FollowPath& path, const Vec2& p, double course_rad,
                                   double groundspeed_mps) const {
  using geometry::kPi;
  FollowCommand out;
  if (path.kind == PathKind::kLine) {
    // Beard and McLain eq. 10.8: chi_c = chi_q - chi_inf (2/pi) atan(k e_py), with chi_q taken
    // within pi of the course so the aircraft turns the short way onto the line.
    double chi_q = std::atan2(path.direction_ne.y(), path.direction_ne.x());
    chi_q = course_rad + geometry::wrap_pi(chi_q - course_rad);
    const Vec2 d = p - path.origin_ne_m;
    const double e_py = -std::sin(chi_q) * d.x() + std::cos(chi_q) * d.y();
    out.cross_track_m = e_py;
    out.course_cmd_rad = chi_q - p_.course_inf_rad * (2.0 / kPi) * std::atan(p_.k_line_per_m * e_py);
    return out;
  }
  // Orbit, eq. 10.13: chi_c = varphi + lambda (pi/2 + atan(k_orbit (d - rho) / rho)).
  const Vec2 d = p - path.center_ne_m;
  const double dist = d.norm();
  const double rho = path.radius_m;
  const double lambda = path.orbit_direction >= 0 ? 1.0 : -1.0;
  double varphi = std::atan2(d.y(), d.x());
  varphi = course_rad + geometry::wrap_pi(varphi - course_rad);
  out.cross_track_m = dist - rho;
  out.course_cmd_rad = varphi + lambda * (kPi / 2.0 + std::atan(p_.k_orbit * (dist - rho) / rho));
  // Coordinated-turn bank for the circle at the present groundspeed, faded in near the
  // circle so that it does not fight the field's capture from far away.
  const double nearness = std::clamp(1.0 - std::abs(dist - rho) / (0.5 * rho), 0.0, 1.0);
  out.roll_ff_rad = nearness * lambda * std::atan(groundspeed_mps * groundspeed_mps / (geometry::kGravityMps2 * rho));
  return out;
}

}  // namespace mavoid::flight
