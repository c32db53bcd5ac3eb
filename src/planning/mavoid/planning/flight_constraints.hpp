#pragma once
// The constraints a path is planned under and flown with: altitude mode, turn radius and kappa
// of the corners, turn and slope limits, clearance, start heading. The planner checks paths
// against them (constraints.hpp, PathRules); the aircraft's path manager flies its corners with
// them. Knows nothing of the world.
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "mavoid/geometry/vec.hpp"

namespace mavoid::planning {

using geometry::Vec2;
using geometry::Vec3;

enum class AltitudeMode {
  kConstantClimb,     // §III.D standard 3-D mode: straight climbs within the slope limits
  kConstantAltitude,  // every waypoint on the plane altitude_m
  kConstantHeight,    // every waypoint height_agl_m above the terrain; legs follow the terrain
};
const char* to_string(AltitudeMode mode);  // "constant-climb", "constant-altitude", "constant-height"
// Every mode, in the order their names are listed to a user.
inline constexpr std::array<AltitudeMode, 3> kAltitudeModes{AltitudeMode::kConstantClimb, AltitudeMode::kConstantAltitude,
                                                            AltitudeMode::kConstantHeight};
// The mode a file or an option names, as to_string spells it; none for any other text.
std::optional<AltitudeMode> altitude_mode_from_name(std::string_view name);
// "constant-climb, constant-altitude, constant-height", for messages.
std::string altitude_mode_names();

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

// The mission's target with "0 = the start's" resolved from where the mission starts: a
// constant-altitude mission's altitude_m from the start's altitude, a constant-height
// mission's height_agl_m from the start's height above ground. A target given, and the other
// modes, are kept. The one reading of that 0, for the planner and a path given by hand (the
// tracking trial flies every mode level, so it takes both from the start).
inline FlightConstraints with_start_targets(FlightConstraints c, double start_altitude_m, double start_height_agl_m) {
  if (c.mode == AltitudeMode::kConstantAltitude && c.altitude_m == 0.0) c.altitude_m = start_altitude_m;
  if (c.mode == AltitudeMode::kConstantHeight && c.height_agl_m == 0.0) c.height_agl_m = start_height_agl_m;
  return c;
}

// A point on the aircraft's track before a start reached on heading_rad: ten turn radii back,
// a virtual incoming leg longer than any corner needs, so that the start's corner is checked
// (PathRules) and flown (the path manager) like any other.
inline Vec3 point_before_start(const Vec3& start, double heading_rad, double turn_radius_m) {
  const Vec2 back = -10.0 * turn_radius_m * geometry::unit_from_heading(heading_rad);
  return {start.x() + back.x(), start.y() + back.y(), start.z()};
}

}  // namespace mavoid::planning
