#pragma once
// What makes a waypoint path flyable in a world: every leg and every kappa-corner clear of
// obstacles by the margin, turn and slope limits, and legs long enough to hold the corners at
// both of their ends. One implementation serves the planner, the smoother, the tests and the
// baseline planners of the benchmark, so that all are judged by the same exact test.
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mavoid/planning/flight_constraints.hpp"
#include "mavoid/planning/kappa.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::planning {

// A broken rule, with the waypoint or leg index where it broke.
struct Violation {
  enum class Kind {
    kWaypointBlocked, kOutOfBounds, kLegBlocked, kCornerBlocked, kTurnTooSharp,
    kSlopeTooSteep, kLegTooShort, kOffSurface
  } kind;
  std::size_t index = 0;
  std::string message;
};

class PathRules {
 public:
  PathRules(const world::World& world, const FlightConstraints& c) : world_(world), c_(c) {}

  [[nodiscard]] const FlightConstraints& constraints() const { return c_; }
  [[nodiscard]] const world::World& world() const { return world_; }

  // Corner extent along each leg for a turn angle (0 when straight).
  [[nodiscard]] double extent_m(double turn_angle_rad) const {
    return kappa_extent_m(turn_angle_rad, c_.turn_radius_m, c_.kappa);
  }
  [[nodiscard]] double extent_from_cos_m(double cos_turn_angle) const {
    return kappa_extent_from_cos_m(cos_turn_angle, c_.turn_radius_m, c_.kappa);
  }
  [[nodiscard]] bool waypoint_ok(const Vec3& p) const;
  // The straight leg a->b: obstacles, slope (or terrain grade in height mode).
  [[nodiscard]] bool leg_ok(const Vec3& a, const Vec3& b) const;
  // The kappa-corner at w between prev and next: turn limit and arcs clear. Does not check leg
  // lengths (see extent_m). Sets *extent to the corner's extent when given.
  [[nodiscard]] bool corner_ok(const Vec3& prev, const Vec3& w, const Vec3& next,
                               double* extent = nullptr) const;
  // Every rule over a whole path; the first violation found, if any.
  [[nodiscard]] std::optional<Violation> check(const std::vector<Vec3>& waypoints) const;

  // A point on the aircraft's track before a start with a heading (a virtual incoming leg
  // longer than any corner needs), for the start's corner.
  [[nodiscard]] Vec3 before_start(const Vec3& start) const {
    return point_before_start(start, c_.start_heading_rad, c_.turn_radius_m);
  }

  // The point placed on the mode's surface (altitude plane or height above terrain).
  [[nodiscard]] Vec3 on_surface(const Vec3& p) const;

 private:
  const world::World& world_;
  FlightConstraints c_;
};

}  // namespace mavoid::planning
