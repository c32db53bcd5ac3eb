#include "mavoid/planning/constraints.hpp"

#include <cmath>

#include <fmt/format.h>

namespace mavoid::planning {

using geometry::altitude_of;
using geometry::horizontal;
using world::AltitudeSpan;

const char* to_string(AltitudeMode mode) {
  switch (mode) {
    case AltitudeMode::kConstantClimb: return "constant-climb";
    case AltitudeMode::kConstantAltitude: return "constant-altitude";
    case AltitudeMode::kConstantHeight: return "constant-height";
  }
  return "?";
}

std::optional<AltitudeMode> altitude_mode_from_name(std::string_view name) {
  for (const AltitudeMode m : kAltitudeModes)
    if (name == to_string(m)) return m;
  return std::nullopt;
}

std::string altitude_mode_names() {
  std::string names;
  for (const AltitudeMode m : kAltitudeModes) names += (names.empty() ? "" : ", ") + std::string(to_string(m));
  return names;
}

std::string validate(const FlightConstraints& c) {
  auto bad = [](const char* field, double v, const char* range) {
    return fmt::format("{} = {} is out of range: {}", field, v, range);
  };
  if (!(c.turn_radius_m > 0.0) || !std::isfinite(c.turn_radius_m)) return bad("turn_radius_m", c.turn_radius_m, "must be > 0");
  if (!(c.kappa >= 0.0 && c.kappa <= 1.0)) return bad("kappa", c.kappa, "0 to 1");
  if (!(c.max_turn_rad > 0.0 && c.max_turn_rad < 0.95 * geometry::kPi))
    return bad("max_turn_rad", c.max_turn_rad, "above 0 and below 0.95 pi (171 deg)");
  if (!(c.max_climb_rad >= 0.0 && c.max_climb_rad < 0.5 * geometry::kPi)) return bad("max_climb_rad", c.max_climb_rad, "0 to pi/2");
  if (!(c.max_descent_rad >= 0.0 && c.max_descent_rad < 0.5 * geometry::kPi)) return bad("max_descent_rad", c.max_descent_rad, "0 to pi/2");
  if (!(c.clearance_m >= 0.0) || !std::isfinite(c.clearance_m)) return bad("clearance_m", c.clearance_m, "must be >= 0");
  if (!std::isfinite(c.altitude_m)) return bad("altitude_m", c.altitude_m, "must be finite");
  if (!(c.height_agl_m >= 0.0) || !std::isfinite(c.height_agl_m)) return bad("height_agl_m", c.height_agl_m, "must be >= 0");
  if (std::isinf(c.start_heading_rad)) return bad("start_heading_rad", c.start_heading_rad, "finite, or NaN for none");
  return {};
}

Vec3 PathRules::on_surface(const Vec3& p) const {
  switch (c_.mode) {
    case AltitudeMode::kConstantAltitude: return {p.x(), p.y(), -c_.altitude_m};
    case AltitudeMode::kConstantHeight:
      return {p.x(), p.y(), -(world_.terrain().height_at(horizontal(p)) + c_.height_agl_m)};
    case AltitudeMode::kConstantClimb: break;
  }
  return p;
}

bool PathRules::waypoint_ok(const Vec3& p) const {
  if (!world_.bounds().contains(p)) return false;
  if (c_.mode == AltitudeMode::kConstantHeight) {
    return !world_.segment_obstruction({horizontal(p), horizontal(p)},
                                       AltitudeSpan::linear_from(altitude_of(p), altitude_of(p)),
                                       c_.clearance_m, false);
  }
  return !world_.point_obstruction(p, c_.clearance_m).has_value();
}

bool PathRules::leg_ok(const Vec3& a, const Vec3& b) const {
  const double len = (horizontal(b) - horizontal(a)).norm();
  if (c_.mode == AltitudeMode::kConstantHeight) {
    // §III.D: the terrain under a height-above-ground leg must not change faster than the
    // aircraft can climb or descend; its grade is checked exactly (see Terrain).
    const double grade = world_.terrain().max_grade_along(horizontal(a), horizontal(b));
    if (grade > std::tan(std::min(c_.max_climb_rad, c_.max_descent_rad))) return false;
    const auto [lo, hi] = world_.terrain().height_range_along(horizontal(a), horizontal(b));
    return !world_.segment_obstruction({horizontal(a), horizontal(b)},
                                       AltitudeSpan::within(lo + c_.height_agl_m, hi + c_.height_agl_m),
                                       c_.clearance_m, false);
  }
  const double climb = altitude_of(b) - altitude_of(a);
  if (climb > len * std::tan(c_.max_climb_rad) + 1e-9) return false;
  if (-climb > len * std::tan(c_.max_descent_rad) + 1e-9) return false;
  return !world_.segment_obstruction(a, b, c_.clearance_m).has_value();
}

bool PathRules::corner_ok(const Vec3& prev, const Vec3& w, const Vec3& next, double* extent) const {
  const Vec2 w2 = horizontal(w);
  const Vec2 in = w2 - horizontal(prev);
  const Vec2 out = horizontal(next) - w2;
  const double len_in = in.norm();
  const double len_out = out.norm();
  if (len_in < 1e-9 || len_out < 1e-9) return false;
  // The turn limit first: it is cheap and rejects most candidates.
  if (in.dot(out) < std::cos(c_.max_turn_rad) * len_in * len_out) return false;
  const Corner corner = kappa_corner(w2, in / len_in, out / len_out, c_.turn_radius_m, c_.kappa);
  if (extent) *extent = corner.extent_m;
  if (corner.turn_angle_rad > c_.max_turn_rad) return false;
  if (corner.arc_count == 0) return true;
  // The map ends at the bounds: what lies beyond is unknown, so the flown corner stays inside.
  const geometry::Box2& area = world_.bounds().horizontal;
  for (int k = 0; k < corner.arc_count; ++k) {
    const geometry::Box2 b = corner.arcs[static_cast<std::size_t>(k)].bounds();
    if (!area.contains(b.min) || !area.contains(b.max)) return false;
  }
  // Altitude over the corner: within the legs' altitudes where the corner meets them.
  AltitudeSpan span;
  bool include_terrain = true;
  if (c_.mode == AltitudeMode::kConstantHeight) {
    geometry::Box2 box;
    for (int k = 0; k < corner.arc_count; ++k) box.extend(corner.arcs[static_cast<std::size_t>(k)].bounds());
    span = AltitudeSpan::within(world_.terrain().min_height_in(box) + c_.height_agl_m,
                                world_.terrain().max_height_in(box) + c_.height_agl_m);
    include_terrain = false;
  } else {
    const double alt_w = altitude_of(w);
    const double f_in = std::min(1.0, corner.extent_m / len_in);
    const double f_out = std::min(1.0, corner.extent_m / len_out);
    const double alt_entry = alt_w + (altitude_of(prev) - alt_w) * f_in;
    const double alt_exit = alt_w + (altitude_of(next) - alt_w) * f_out;
    span = AltitudeSpan::within(std::min({alt_entry, alt_w, alt_exit}), std::max({alt_entry, alt_w, alt_exit}));
  }
  for (int k = 0; k < corner.arc_count; ++k) {
    if (world_.arc_obstruction(corner.arcs[static_cast<std::size_t>(k)], span, c_.clearance_m, include_terrain))
      return false;
  }
  return true;
}

std::optional<Violation> PathRules::check(const std::vector<Vec3>& w) const {
  using K = Violation::Kind;
  auto at = [](const Vec3& p) { return fmt::format("({:.1f}, {:.1f}, {:.1f})", p.x(), p.y(), altitude_of(p)); };
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!world_.bounds().contains(w[i])) return Violation{K::kOutOfBounds, i, fmt::format("waypoint {} {} is out of bounds", i, at(w[i]))};
    if (!waypoint_ok(w[i])) return Violation{K::kWaypointBlocked, i, fmt::format("waypoint {} {} is within the clearance of an obstacle", i, at(w[i]))};
    if (c_.mode != AltitudeMode::kConstantClimb && std::abs(on_surface(w[i]).z() - w[i].z()) > 1e-6)
      return Violation{K::kOffSurface, i, fmt::format("waypoint {} {} is off the {} surface", i, at(w[i]), to_string(c_.mode))};
  }
  std::vector<double> extent(w.size(), 0.0);
  const std::size_t first_corner = c_.has_start_heading() ? 0 : 1;
  for (std::size_t i = first_corner; i + 1 < w.size(); ++i) {
    const Vec3 prev = i == 0 ? before_start(w[0]) : w[i - 1];
    if (!corner_ok(prev, w[i], w[i + 1], &extent[i])) {
      const Vec2 a = horizontal(w[i]) - horizontal(prev);
      const Vec2 b = horizontal(w[i + 1]) - horizontal(w[i]);
      const double phi = (a.norm() > 0 && b.norm() > 0) ? std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) : 0.0;
      if (phi > c_.max_turn_rad) return Violation{K::kTurnTooSharp, i, fmt::format("turn of {:.1f} deg at waypoint {} exceeds the limit", geometry::rad_to_deg(phi), i)};
      return Violation{K::kCornerBlocked, i, fmt::format("the kappa-trajectory round waypoint {} {} meets an obstacle or leaves the bounds", i, at(w[i]))};
    }
  }
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const double len = (horizontal(w[i + 1]) - horizontal(w[i])).norm();
    if (len + 1e-9 < extent[i] + extent[i + 1])
      return Violation{K::kLegTooShort, i, fmt::format("leg {} is {:.1f} m long, shorter than the {:.1f} m its two corners need", i, len, extent[i] + extent[i + 1])};
    if (!leg_ok(w[i], w[i + 1])) {
      const double climb = altitude_of(w[i + 1]) - altitude_of(w[i]);
      if (c_.mode == AltitudeMode::kConstantClimb && (climb > len * std::tan(c_.max_climb_rad) + 1e-9 || -climb > len * std::tan(c_.max_descent_rad) + 1e-9))
        return Violation{K::kSlopeTooSteep, i, fmt::format("leg {} climbs {:.1f} m over {:.1f} m, beyond the slope limits", i, climb, len)};
      return Violation{K::kLegBlocked, i, fmt::format("leg {} from {} to {} meets an obstacle or too steep terrain", i, at(w[i]), at(w[i + 1]))};
    }
  }
  return std::nullopt;
}

}  // namespace mavoid::planning
