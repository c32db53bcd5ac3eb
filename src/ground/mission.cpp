#include "mavoid/ground/mission.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "mavoid/aircraft/rigid_body.hpp"
#include "mavoid/planning/constraints.hpp"
#include "mavoid/tuning/gains.hpp"

namespace mavoid::ground {

using geometry::deg_to_rad;
using geometry::Vec2;
using geometry::Vec3;

Endpoints plan_endpoints(const io::Scenario& sc, const std::optional<world::CityParams>& generator) {
  Endpoints out;
  if (sc.start) out.start = *sc.start;
  else if (generator) out.start = world::city_default_start(*generator);
  else out.error = "--start is required unless the world is a generated city";
  if (!out.error.empty()) return out;
  if (sc.goal) out.goal = *sc.goal;
  else if (generator) out.goal = world::city_default_goal(*generator);
  else out.error = "--goal is required unless the world is a generated city";
  return out;
}

sim::Mission given_mission(const std::vector<Vec3>& waypoints, const planning::FlightConstraints& flight,
                           const world::Terrain& terrain) {
  sim::Mission m;
  m.waypoints = waypoints;
  m.flight = flight;
  if (!waypoints.empty()) {
    const Vec3& first = waypoints.front();
    m.flight = planning::with_start_targets(flight, geometry::altitude_of(first),
                                            geometry::altitude_of(first) - terrain.height_at(geometry::horizontal(first)));
  }
  return m;
}

GivenPathCheck check_given_path(const world::World& w, const sim::Mission& m) {
  GivenPathCheck out;
  // The path's own geometry first, in a world with nothing in it: what no world makes flyable.
  world::WorldBounds everywhere;
  everywhere.horizontal.extend(Vec2{-1e7, -1e7});
  everywhere.horizontal.extend(Vec2{1e7, 1e7});
  everywhere.min_alt_m = -1e5;
  everywhere.max_alt_m = 1e5;
  const world::World empty(everywhere, world::Terrain::flat(-1e5), {});
  if (m.flight.mode != planning::AltitudeMode::kConstantHeight) {
    const planning::PathRules geometric(empty, m.flight);
    if (const auto v = geometric.check(m.waypoints)) {
      using Kind = planning::Violation::Kind;
      if (v->kind == Kind::kTurnTooSharp || v->kind == Kind::kSlopeTooSteep || v->kind == Kind::kLegTooShort) {
        out.cannot_fly = v->message;
        return out;
      }
    }
  }
  const planning::PathRules rules(w, m.flight);
  if (const auto v = rules.check(m.waypoints)) out.breaks_rules = v->message;
  return out;
}

namespace {

std::vector<std::string> beyond_flight_limits(const sim::SimParams& aircraft_params, const sim::Mission& m, const world::World& w) {
  std::vector<std::string> out;
  const double airspeed = aircraft_params.autopilot.airspeed_mps;
  const double wind = aircraft_params.wind.steady_ned_mps.head<2>().norm();
  // Downwind, with the autopilot's bank reserve unused (for the entry's overshoot and gusts).
  const aircraft::Airframe* airframe = aircraft_params.model == aircraft::ModelKind::kSixDof ? &aircraft_params.airframe : nullptr;
  const double needed = tuning::holdable_turn_radius_m(aircraft_params.autopilot, wind, airframe);
  const double bank_deg =
      geometry::rad_to_deg(tuning::holdable_bank_rad(aircraft_params.autopilot, airframe) - aircraft_params.autopilot.turn_bank_reserve_rad);
  if (!std::isfinite(needed))
    out.push_back(fmt::format("the aircraft holds no banked turn at {:.0f} m/s: {:.1f} deg of bank, less its {:.0f} deg "
                              "reserve, short of its stall stop", airspeed, bank_deg + geometry::rad_to_deg(aircraft_params.autopilot.turn_bank_reserve_rad),
                              geometry::rad_to_deg(aircraft_params.autopilot.turn_bank_reserve_rad)));
  else if (m.flight.turn_radius_m < needed)
    out.push_back(fmt::format("turn radius {:.0f} m is tighter than the {:.0f} m the aircraft can hold at {:.0f} m/s in "
                              "{:.1f} m/s of wind with {:.0f} deg of bank; --turn-radius {:.0f} plans for it",
                              m.flight.turn_radius_m, needed, airspeed, wind, bank_deg, std::ceil(needed)));
  std::string aircraft;
  const aircraft::ClimbEnvelope e = sim::climb_limits(aircraft_params, airspeed);
  if (!e.why.empty()) {
    out.push_back(fmt::format("the {} cannot fly level at {:.0f} m/s: {}", aircraft_params.airframe.name, airspeed, e.why));
    return out;
  }
  const double climb_rad = e.max_climb_rad, descent_rad = e.max_descent_rad;
  if (aircraft_params.model == aircraft::ModelKind::kSixDof) {
    aircraft = fmt::format("the {} holds at {:.0f} m/s with its pitch within {:.0f} deg", aircraft_params.airframe.name, airspeed,
                           geometry::rad_to_deg(aircraft_params.autopilot.pitch_limit_rad));
  } else {
    aircraft = fmt::format("the guidance model holds at {:.0f} m/s ({:.1f} and {:.1f} m/s)", airspeed,
                           aircraft_params.guidance.max_climb_rate_mps, aircraft_params.guidance.max_descent_rate_mps);
  }
  const double slack = deg_to_rad(0.5);
  const auto deg = [](double rad) { return geometry::rad_to_deg(rad); };
  // The limits matter only where the altitude changes (a constant-altitude mission ignores them).
  const bool slopes = m.flight.mode != planning::AltitudeMode::kConstantAltitude;
  if (slopes && (m.flight.max_climb_rad > climb_rad + slack || m.flight.max_descent_rad > descent_rad + slack))
    out.push_back(fmt::format("planned with climbs up to {:.1f} deg and descents up to {:.1f} deg, beyond the {:.1f} and "
                              "{:.1f} deg {}",
                              deg(m.flight.max_climb_rad), deg(m.flight.max_descent_rad), deg(climb_rad), deg(descent_rad),
                              aircraft));
  // The path's own steepest legs: over the terrain's grade for a height-above-ground mission.
  double path_climb = 0.0, path_descent = 0.0;
  std::size_t climb_leg = 0, descent_leg = 0;
  for (std::size_t i = 0; i + 1 < m.waypoints.size(); ++i) {
    const Vec3 &a = m.waypoints[i], &b = m.waypoints[i + 1];
    const double run = (geometry::horizontal(b) - geometry::horizontal(a)).norm();
    if (!(run > 0.0)) continue;
    double up = 0.0, down = 0.0;
    if (m.flight.mode == planning::AltitudeMode::kConstantHeight) {
      up = down = std::atan(w.terrain().max_grade_along(geometry::horizontal(a), geometry::horizontal(b)));
    } else {
      const double g = std::atan((geometry::altitude_of(b) - geometry::altitude_of(a)) / run);
      up = std::max(g, 0.0);
      down = std::max(-g, 0.0);
    }
    if (up > path_climb) path_climb = up, climb_leg = i + 1;
    if (down > path_descent) path_descent = down, descent_leg = i + 1;
  }
  if (path_climb > climb_rad + slack)
    out.push_back(fmt::format("leg {} climbs at {:.1f} deg{}, steeper than the {:.1f} deg {}", climb_leg, deg(path_climb),
                              m.flight.mode == planning::AltitudeMode::kConstantHeight ? " (the ground's grade under it)" : "",
                              deg(climb_rad), aircraft));
  if (path_descent > descent_rad + slack)
    out.push_back(fmt::format("leg {} descends at {:.1f} deg{}, steeper than the {:.1f} deg {}", descent_leg,
                              deg(path_descent),
                              m.flight.mode == planning::AltitudeMode::kConstantHeight ? " (the ground's grade under it)" : "",
                              deg(descent_rad), aircraft));
  return out;
}

}  // namespace

std::vector<std::string> plan_beyond_aircraft(const sim::SimParams& aircraft_params, const sim::Mission& m, const world::World& w,
                                              const sim::TrackingTrial& trial) {
  std::vector<std::string> out = beyond_flight_limits(aircraft_params, m, w);
  if (m.flight.clearance_m < trial.needed_clearance_m)
    out.push_back(fmt::format("clearance {:.1f} m is less than the {:.1f} m the aircraft needs: in its tracking trial "
                              "({} flights) it strayed up to {:.1f} m from the path and {:.1f} m from the altitude; "
                              "--clearance {:.1f} plans for it",
                              m.flight.clearance_m, trial.needed_clearance_m, trial.flights, trial.max_cross_track_m,
                              trial.max_altitude_error_m, trial.needed_clearance_m));
  return out;
}

std::vector<sim::PopupBox> popups_on_path(const std::vector<Vec3>& waypoints, const std::vector<io::Scenario::PopupOnPath>& towers) {
  std::vector<sim::PopupBox> out;
  for (const io::Scenario::PopupOnPath& p : towers) {
    sim::PopupBox b;
    b.center_ne_m = sim::point_along(waypoints, p.fraction);
    b.width_n_m = p.width_n_m;
    b.width_e_m = p.width_e_m;
    b.height_m = p.height_m;
    out.push_back(b);
  }
  return out;
}

}  // namespace mavoid::ground
