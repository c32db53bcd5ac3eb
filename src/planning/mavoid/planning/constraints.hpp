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

#include "mavoid/planning/kappa.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::planning {

enum class AltitudeMode {
  kConstantClimb,     // §III.D standard 3-D mode: straight climbs within the slope limits
  kConstantAltitude,  // every waypoint on the plane altitude_m
  kConstantHeight,    // every waypoint height_agl_m above the terrain; legs follow the terrain
};
const char* to_string(AltitudeMode mode);

struct FlightConstraints {
  AltitudeMode mode = AltitudeMode::kConstantAltitude;
  double turn_radius_m = 50.0;   // §VI.B: 50 m in simulation
  double kappa = 1.0;            // §III.C; 1 = fillet, 0 = over the waypoint
  double max_turn_rad = 2.0;     // 2-D turn-angle limit at a waypoint (§III.B step 2), < pi
  double max_climb_rad = 0.26;   // longitudinal slope limits (about 15 deg)
  double max_descent_rad = 0.26;
  double clearance_m = 5.0;      // margin for tracking error round every leg and corner
  double altitude_m = 0.0;       // for kConstantAltitude (0 = the start's altitude)
  double height_agl_m = 0.0;     // for kConstantHeight (0 = the start's height above ground)
  // Heading at the start, from north towards east; NaN leaves the first leg free. With a
  // heading the start is a waypoint reached on that heading: its kappa-corner is checked like
  // any other (the incoming leg is taken as long and clear), so the first leg cannot leave at
  // a turn the aircraft could not fly.
  double start_heading_rad = std::numeric_limits<double>::quiet_NaN();
  [[nodiscard]] bool has_start_heading() const { return !std::isnan(start_heading_rad); }
};

std::string validate(const FlightConstraints& c);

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
    const Vec2 back = -10.0 * c_.turn_radius_m * geometry::unit_from_heading(c_.start_heading_rad);
    return {start.x() + back.x(), start.y() + back.y(), start.z()};
  }

  // The point placed on the mode's surface (altitude plane or height above terrain).
  [[nodiscard]] Vec3 on_surface(const Vec3& p) const;

 private:
  const world::World& world_;
  FlightConstraints c_;
};

}  // namespace mavoid::planning
