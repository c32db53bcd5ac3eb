#include "mavoid/sim/tracking_trial.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "mavoid/geometry/random.hpp"
#include "mavoid/flight/autopilot.hpp"
#include "mavoid/tuning/gains.hpp"

namespace mavoid::sim {

namespace {
constexpr std::uint64_t kTrialStream = 0x747269616c736565ULL;
}  // namespace

std::string validate(const TrackingTrialParams& p) {
  if (p.flights < 1 || p.flights > 100) return fmt::format("tracking trial: flights = {} is out of range [1, 100]", p.flights);
  if (!(std::isfinite(p.course_m) && p.course_m > 0.0 && p.course_m <= 1.0e6))
    return fmt::format("tracking trial: course_m = {} is out of range (0, 1e6]", p.course_m);
  if (!(std::isfinite(p.margin) && p.margin >= 1.0 && p.margin <= 10.0))
    return fmt::format("tracking trial: margin = {} is out of range [1, 10]", p.margin);
  return {};
}

TrackingTrial fly_tracking_trial(const SimParams& sim, const planning::FlightConstraints& flight,
                                 const TrackingTrialParams& p) {
  TrackingTrial out;
  if (std::string why = validate(p); !why.empty()) {
    out.status = SimStatus::kBadInput;
    out.message = why;
    return out;
  }
  const double leg = std::max(p.course_m / 9.0, 3.0 * flight.turn_radius_m);
  const double altitude = flight.mode == planning::AltitudeMode::kConstantHeight ? flight.height_agl_m : flight.altitude_m;
  // North, east, south, west, north (right turns), then west, south, east, north (left turns).
  const int headings_deg[] = {0, 90, 180, 270, 0, 270, 180, 90, 0};
  Mission m;
  m.flight = flight;
  m.flight.start_heading_rad = std::numeric_limits<double>::quiet_NaN();
  Vec2 at = Vec2::Zero();
  m.waypoints.push_back({at.x(), at.y(), -altitude});
  world::WorldBounds bounds;
  bounds.horizontal.extend(at);
  for (const int h : headings_deg) {
    at += leg * geometry::unit_from_heading(geometry::deg_to_rad(h));
    m.waypoints.push_back({at.x(), at.y(), -altitude});
    bounds.horizontal.extend(at);
  }
  const double margin_m = 10.0 * flight.turn_radius_m + 500.0;
  bounds.horizontal = bounds.horizontal.inflated(margin_m);
  bounds.max_alt_m = altitude + 1000.0;
  const world::World open(bounds, world::Terrain::flat(), {});

  SimParams s = sim;
  s.laser_enabled = false;
  s.telemetry_period_s = 1.0;
  s.stop_on_collision = false;
  s.max_time_s = 0.0;  // the whole course, whatever the mission's budget
  for (std::size_t k = 0; k < p.flights; ++k) {
    s.seed = geometry::derive_seed(geometry::derive_seed(sim.seed, kTrialStream), k);
    const FlightResult r = fly(open, m, s);
    if (r.status != SimStatus::kOk) {
      out.status = r.status;
      out.message = r.message;
      return out;
    }
    ++out.flights;
    out.max_cross_track_m = std::max(out.max_cross_track_m, r.summary.max_cross_track_tracking_m);
    out.max_altitude_error_m = std::max(out.max_altitude_error_m, r.summary.max_altitude_error_m);
  }
  const double worst = p.margin * std::max(out.max_cross_track_m, out.max_altitude_error_m);
  out.needed_clearance_m = 0.5 * std::ceil(2.0 * worst);
  return out;
}

AircraftPlanning plan_for_aircraft(const SimParams& sim, const planning::FlightConstraints& asked, double straight_line_m,
                                   double start_altitude_m, double start_height_agl_m, bool keep_asked) {
  AircraftPlanning out;
  out.flight = asked;
  out.holdable_turn_radius_m = std::ceil(tuning::holdable_turn_radius_m(
      sim.autopilot, sim.wind.steady_ned_mps.head<2>().norm(),
      sim.model == aircraft::ModelKind::kSixDof ? &sim.airframe : nullptr));
  out.holds_no_turn = !std::isfinite(out.holdable_turn_radius_m);
  if (asked.turn_radius_m < out.holdable_turn_radius_m && !keep_asked) {
    out.flight.turn_radius_m = out.holdable_turn_radius_m;
    out.radius_raised = true;
  }
  // The trial flies level courses at the start's altitude, or its height above ground, in any
  // mode (a climbing mission's too), so both are taken from the start, not only the mode's.
  planning::FlightConstraints trial_flight = out.flight;
  if (trial_flight.altitude_m == 0.0) trial_flight.altitude_m = start_altitude_m;
  if (trial_flight.height_agl_m == 0.0) trial_flight.height_agl_m = start_height_agl_m;
  TrackingTrialParams p;
  p.course_m = std::clamp(kPathPerStraightLine * straight_line_m, 500.0, 1.0e6);
  out.trial = fly_tracking_trial(sim, trial_flight, p);
  if (out.trial.status != SimStatus::kOk) {
    out.status = out.trial.status;
    out.message = out.trial.message;
    return out;
  }
  if (out.trial.needed_clearance_m > asked.clearance_m && out.trial.needed_clearance_m <= kLargestTrialClearanceM &&
      !keep_asked) {
    out.flight.clearance_m = out.trial.needed_clearance_m;
    out.clearance_raised = true;
  }
  return out;
}

}  // namespace mavoid::sim
