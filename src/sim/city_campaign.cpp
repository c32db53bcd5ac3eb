#include "mavoid/sim/city_campaign.hpp"

#include <algorithm>

#include <cmath>

#include <fmt/format.h>

#include "mavoid/geometry/random.hpp"
#include "mavoid/planning/rrt.hpp"
#include "mavoid/sim/tracking_trial.hpp"

namespace mavoid::sim {

namespace {
// Streams drawn from the campaign seed (geometry::derive_seed): cities and winds, plans, flights.
constexpr std::uint64_t kCaseStream = 0x63697479636d7031ULL;
constexpr std::uint64_t kPlannerStream = 0x63697479636d7032ULL;
constexpr std::uint64_t kFlightStream = 0x63697479636d7033ULL;
}  // namespace

std::string validate_city_flight(double turn_radius_m, double wind_speed_mps, const std::string& gusts, double altitude_m,
                                 double clearance_m, std::size_t max_iterations) {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v > lo && v <= hi; };
  if (!in(turn_radius_m, 0.0, 1000.0)) return fmt::format("turn_radius_m = {} is out of range (0, 1000]", turn_radius_m);
  if (!(std::isfinite(wind_speed_mps) && wind_speed_mps >= 0.0 && wind_speed_mps <= 30.0))
    return fmt::format("wind_speed_mps = {} is out of range [0, 30]", wind_speed_mps);
  bool ok = false;
  (void)aircraft::dryden_preset(gusts, altitude_m, &ok);
  if (!ok) return fmt::format("gusts = '{}' is not one of: light, moderate, off", gusts);
  if (!in(altitude_m, 0.0, 5000.0)) return fmt::format("altitude_m = {} is out of range (0, 5000]", altitude_m);
  if (!(std::isfinite(clearance_m) && clearance_m >= 0.0 && clearance_m <= 100.0))
    return fmt::format("clearance_m = {} is out of range [0, 100]", clearance_m);
  if (max_iterations < 1 || max_iterations > 100000000)
    return fmt::format("max_iterations = {} is out of range [1, 1e8]", max_iterations);
  return {};
}

std::string validate(const CityCampaignParams& p) {
  if (p.cities < 1 || p.cities > 1000000) return fmt::format("cities = {} is out of range [1, 1000000]", p.cities);
  if (std::string why = validate_city_flight(p.turn_radius_m, p.wind_speed_mps, p.gusts, p.altitude_m, p.clearance_m,
                                             p.max_iterations);
      !why.empty())
    return why;
  return world::validate(p.city);
}

const char* to_string(CityAutopilot a) {
  switch (a) {
    case CityAutopilot::kHolding: return "holding";
    case CityAutopilot::kBook: return "book";
  }
  return "?";
}

CityCase city_case(const CityCampaignParams& p, std::size_t index) {
  CityCase c;
  c.index = index;
  geometry::Rng rng(geometry::derive_seed(geometry::derive_seed(p.seed, kCaseStream), index));
  c.city_seed = rng();
  const Vec2 w = p.wind_speed_mps * geometry::unit_from_heading(geometry::uniform(rng, -geometry::kPi, geometry::kPi));
  c.wind_ned_mps = {w.x(), w.y(), 0.0};
  c.planner_seed = geometry::derive_seed(geometry::derive_seed(p.seed, kPlannerStream), index);
  c.flight_seed = geometry::derive_seed(geometry::derive_seed(p.seed, kFlightStream), index);
  return c;
}

CityOutcome run_city_case(const CityCampaignParams& p, const CityCase& c, const CityAircraft& aircraft,
                          CityAutopilot autopilot) {
  CityOutcome out;
  out.c = c;
  out.airframe = aircraft.airframe.name;
  out.airspeed_mps = aircraft.airspeed_mps;
  out.autopilot = autopilot;

  SimParams s;
  s.model = aircraft::ModelKind::kSixDof;
  s.airframe = aircraft.airframe;
  s.seed = c.flight_seed;
  s.telemetry_period_s = 1.0;
  s.autopilot.airspeed_mps = aircraft.airspeed_mps;
  s.wind.steady_ned_mps = c.wind_ned_mps;
  s.wind.gusts = aircraft::dryden_preset(p.gusts, p.altitude_m);
  if (autopilot == CityAutopilot::kBook) {
    s.autopilot.climb_rate_feedback = 0.0;
    s.autopilot.pitch_error_max_rad = geometry::deg_to_rad(10.0);  // the book's example, and mavoid's before
  }

  world::CityParams city = p.city;
  city.seed = c.city_seed;
  const world::World w = world::generate_city(city);
  planning::PlannerParams planner;
  planner.flight.altitude_m = p.altitude_m;
  planner.flight.clearance_m = p.clearance_m;
  planner.flight.turn_radius_m = p.turn_radius_m;
  planner.max_iterations = p.max_iterations;
  const double far = static_cast<double>(city.blocks_per_side) * world::city_pitch_m(city);
  if (autopilot == CityAutopilot::kHolding) {
    // As mavoid fly plans: for the radius the aircraft holds and the clearance its trial needs.
    const AircraftPlanning fit = plan_for_aircraft(s, planner.flight, std::sqrt(2.0) * far, p.altitude_m, p.altitude_m, false);
    if (fit.status != SimStatus::kOk) {
      out.status = fit.status;
      out.message = fit.message;
      out.planned = true;  // reported as a flight that could not start
      return out;
    }
    planner.flight = fit.flight;
    out.trial_max_cross_track_m = fit.trial.max_cross_track_m;
    out.trial_max_altitude_error_m = fit.trial.max_altitude_error_m;
  }
  out.turn_radius_m = planner.flight.turn_radius_m;
  out.clearance_m = planner.flight.clearance_m;
  geometry::Rng rng(c.planner_seed);
  const planning::PlanResult plan = planning::plan_path(w, geometry::ned_from(0, 0, p.altitude_m),
                                                        geometry::ned_from(far, far, p.altitude_m), planner, rng);
  if (!plan.found()) {
    out.message = plan.message;
    return out;
  }
  out.planned = true;
  const FlightResult r = fly(w, Mission{plan.waypoints, plan.flight}, s);
  out.status = r.status;
  out.message = r.message;
  out.collided = r.summary.collided;
  if (r.summary.collision) out.obstacle = r.summary.collision->obstacle;
  out.completed = r.summary.completed;
  out.tracking_held = r.summary.tracking_held;
  out.max_altitude_error_m = r.summary.max_altitude_error_m;
  out.max_cross_track_m = r.summary.max_cross_track_tracking_m;
  out.max_navigation_error_m = r.summary.max_navigation_error_m;
  out.min_clearance_m = r.summary.min_clearance_m;
  out.flight_time_s = r.summary.flight_time_s;
  return out;
}

CityFlightsSummary summarize_city_flights(const std::vector<const CityOutcome*>& flights) {
  CityFlightsSummary out;
  for (const CityOutcome* f : flights) {
    if (!f->planned) {
      ++out.unplanned;
      continue;
    }
    ++out.flights;
    out.collisions += f->collided ? 1 : 0;
    out.tracking_held += f->tracking_held ? 1 : 0;
    out.max_altitude_error_m.push_back(f->max_altitude_error_m);
    out.max_cross_track_m.push_back(f->max_cross_track_m);
    out.turn_radius_m.push_back(f->turn_radius_m);
    out.clearance_m.push_back(f->clearance_m);
  }
  for (std::vector<double>* v : {&out.max_altitude_error_m, &out.max_cross_track_m, &out.turn_radius_m, &out.clearance_m})
    std::sort(v->begin(), v->end());
  return out;
}

}  // namespace mavoid::sim
