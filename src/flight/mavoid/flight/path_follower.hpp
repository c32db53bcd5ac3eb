#pragma once
// Vector-field path following (Nelson, Barber, McLain and Beard, IEEE T-RO 23(3), 2007;
// Beard and McLain, "Small Unmanned Aircraft" ch. 10): a commanded course that turns the
// aircraft onto a straight line or an orbit from any initial error, and the altitude and
// roll feed-forward that go with it.
#include "mavoid/geometry/vec.hpp"

namespace mavoid::flight {

using geometry::Vec2;
using geometry::Vec3;

enum class PathKind { kLine, kOrbit };
const char* to_string(PathKind kind);

// A path to follow, horizontal geometry plus altitude. Lines: through origin_ned_m along the
// unit horizontal direction (north, east). Orbits: centre, radius and direction (+1 clockwise
// seen from above, a right turn; -1 counter-clockwise).
struct FollowPath {
  PathKind kind = PathKind::kLine;
  Vec2 origin_ne_m{Vec2::Zero()};
  Vec2 direction_ne{1.0, 0.0};
  Vec2 center_ne_m{Vec2::Zero()};
  double radius_m = 0.0;
  int orbit_direction = 1;
};

struct PathFollowerParams {
  double course_inf_rad = geometry::deg_to_rad(60.0);  // chi_inf, < pi/2
  double k_line_per_m = 0.025;   // how sharply the line's field turns in (1/m)
  double k_orbit = 2.0;          // the orbit's field gain (dimensionless)
};

struct FollowCommand {
  double course_cmd_rad = 0.0;
  double cross_track_m = 0.0;  // line: signed, positive right of the direction; orbit: d - radius
  double roll_ff_rad = 0.0;    // orbit feed-forward, 0 on lines
};

class PathFollower {
 public:
  explicit PathFollower(const PathFollowerParams& p) : p_(p) {}
  // position_ne_m and the course of the ground velocity; groundspeed for the orbit's bank.
  [[nodiscard]] FollowCommand follow(const FollowPath& path, const Vec2& position_ne_m,
                                     double course_rad, double groundspeed_mps) const;
  [[nodiscard]] const PathFollowerParams& params() const { return p_; }

 private:
  PathFollowerParams p_;
};

}  // namespace mavoid::flight
