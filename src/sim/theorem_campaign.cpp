#include "mavoid/sim/theorem_campaign.hpp"

#include <cmath>

#include <fmt/format.h>

#include "mavoid/geometry/random.hpp"
#include "mavoid/planning/rrt.hpp"

namespace mavoid::sim {

namespace {
// Streams drawn from the campaign seed (geometry::derive_seed): placements, then flights.
constexpr std::uint64_t kPlacementStream = 0x7468656f72656d31ULL;
constexpr std::uint64_t kFlightStream = 0x7468656f72656d32ULL;
}  // namespace

std::string validate(const TheoremCampaignParams& p) {
  if (p.ratios.empty()) return "ratios: at least one triangle_length / r_t is needed";
  for (std::size_t i = 0; i < p.ratios.size(); ++i) {
    const double r = p.ratios[i];
    if (!(std::isfinite(r) && r > 0.0 && r <= 20.0)) return fmt::format("ratios: {} is out of range (0, 20]", r);
    for (std::size_t j = 0; j < i; ++j)
      if (p.ratios[j] == r) return fmt::format("ratios: {} is given twice", r);
  }
  if (p.placements < 1 || p.placements > 1000000)
    return fmt::format("placements = {} is out of range [1, 1000000]", p.placements);
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v > lo && v <= hi; };
  if (!in(p.turn_radius_m, 0.0, 1000.0)) return fmt::format("turn_radius_m = {} is out of range (0, 1000]", p.turn_radius_m);
  if (!in(p.triangle_width_m, 0.0, 1000.0))
    return fmt::format("triangle_width_m = {} is out of range (0, 1000]", p.triangle_width_m);
  if (!in(p.airspeed_mps, 0.0, 60.0)) return fmt::format("airspeed_mps = {} is out of range (0, 60]", p.airspeed_mps);
  if (p.model == aircraft::ModelKind::kSixDof) {
    if (std::string why = validate(p.airframe); !why.empty()) return "airframe: " + why;
    if (!(p.airspeed_mps >= p.airframe.min_airspeed_mps && p.airspeed_mps <= p.airframe.max_airspeed_mps))
      return fmt::format("airspeed_mps = {} is outside the envelope [{}, {}] of airframe '{}'", p.airspeed_mps,
                         p.airframe.min_airspeed_mps, p.airframe.max_airspeed_mps, p.airframe.name);
  }
  if (!in(p.altitude_m, 0.0, 5000.0)) return fmt::format("altitude_m = {} is out of range (0, 5000]", p.altitude_m);
  if (!(in(p.min_width_m, 0.0, 1000.0) && in(p.max_width_m, 0.0, 1000.0) && p.min_width_m <= p.max_width_m))
    return fmt::format("tower widths [{}, {}] m must satisfy 0 < min <= max <= 1000", p.min_width_m, p.max_width_m);
  if (!(std::isfinite(p.max_extra_distance_m) && p.max_extra_distance_m >= 0.0 && p.max_extra_distance_m <= 5000.0))
    return fmt::format("max_extra_distance_m = {} is out of range [0, 5000]", p.max_extra_distance_m);
  if (!(std::isfinite(p.max_approach_rad) && p.max_approach_rad >= 0.0 && p.max_approach_rad <= geometry::kPi / 2.0))
    return fmt::format("max_approach = {} deg is out of range [0, 90]", geometry::rad_to_deg(p.max_approach_rad));
  if (!(std::isfinite(p.wind_fraction) && p.wind_fraction >= 0.0 && p.wind_fraction <= 0.5))
    return fmt::format("wind_fraction = {} is out of range [0, 0.5]", p.wind_fraction);
  return {};
}

const char* to_string(TheoremCondition c) {
  switch (c) {
    case TheoremCondition::kExact: return "exact";
    case TheoremCondition::kWindAndNoise: return "wind-noise";
    case TheoremCondition::kExactPaper: return "exact-paper";
    case TheoremCondition::kExactOracle: return "exact-oracle";
  }
  return "?";
}

TheoremCase theorem_case(const TheoremCampaignParams& p, std::size_t index, double ratio, TheoremCondition condition) {
  TheoremCase c;
  c.index = index;
  c.ratio = ratio;
  c.condition = condition;
  // The placement depends on the index only: the same for every ratio and condition.
  geometry::Rng rng(geometry::derive_seed(geometry::derive_seed(p.seed, kPlacementStream), index));
  c.leg_heading_rad = geometry::uniform(rng, -geometry::kPi, geometry::kPi);
  c.approach_rad = geometry::uniform(rng, -p.max_approach_rad, p.max_approach_rad);
  const double extra = geometry::uniform(rng, 0.0, p.max_extra_distance_m);
  c.width_m = geometry::uniform(rng, p.min_width_m, p.max_width_m);
  c.lateral_m = geometry::uniform(rng, -0.5, 0.5) * c.width_m;
  const double wind_heading = geometry::uniform(rng, -geometry::kPi, geometry::kPi);
  c.distance_m = ratio * p.turn_radius_m + extra;
  if (condition == TheoremCondition::kWindAndNoise) {
    const Vec2 w = p.wind_fraction * p.airspeed_mps * geometry::unit_from_heading(wind_heading);
    c.wind_ned_mps = {w.x(), w.y(), 0.0};
  }
  c.flight_seed = geometry::derive_seed(geometry::derive_seed(p.seed, kFlightStream), index);
  return c;
}

TheoremOutcome run_theorem_case(const TheoremCampaignParams& p, const TheoremCase& c, TheoremFlight* flight) {
  TheoremOutcome out;
  out.c = c;
  const Vec2 u = geometry::unit_from_heading(c.leg_heading_rad);
  const Vec2 n = geometry::right_normal(u);
  const Vec2 centre = (c.distance_m + 0.5 * c.width_m) * u + c.lateral_m * n;
  const Vec2 goal = (c.distance_m + c.width_m + 6.0 * p.turn_radius_m + 200.0) * u;
  world::WorldBounds bounds;
  const double margin = 20.0 * p.turn_radius_m + 500.0;
  bounds.horizontal.extend(Vec2{-margin, -margin});
  bounds.horizontal.extend(goal + Vec2{margin, margin});
  bounds.horizontal.extend(goal - Vec2{margin, margin});
  bounds.max_alt_m = p.altitude_m + 500.0;
  const world::World map(bounds, world::Terrain::flat(), {});
  const PopupBox tower{centre, c.width_m, c.width_m, 2.0 * p.altitude_m, "tower"};
  const world::World truth = with_popups(map, {tower});

  Mission m;
  m.waypoints = {Vec3{0.0, 0.0, -p.altitude_m}, Vec3{goal.x(), goal.y(), -p.altitude_m}};
  m.flight.turn_radius_m = p.turn_radius_m;
  m.flight.altitude_m = p.altitude_m;
  m.flight.kappa = 1.0;
  if (std::abs(c.approach_rad) > 1e-9) m.flight.start_heading_rad = c.leg_heading_rad + c.approach_rad;

  SimParams s;
  s.model = p.model;
  s.airframe = p.airframe;
  s.seed = c.flight_seed;
  s.autopilot.airspeed_mps = p.airspeed_mps;
  s.telemetry_period_s = 1.0;
  s.laser_enabled = true;
  s.reactive.avoidance = {c.ratio * p.turn_radius_m, p.triangle_width_m, p.turn_radius_m};
  if (c.condition != TheoremCondition::kWindAndNoise) {
    s.laser.range_sigma_m = 0.0;
    s.laser.dropout_probability = 0.0;
    aircraft::SensorParams& sp = s.sensors;
    sp.gps_sigma_ne_m = sp.gps_sigma_d_m = sp.gps_velocity_sigma_mps = 0.0;
    sp.gyro_sigma_radps = sp.attitude_sigma_rad = sp.pitot_sigma_pa = sp.baro_sigma_pa = sp.rangefinder_sigma_m = 0.0;
  } else {
    s.wind.steady_ned_mps = c.wind_ned_mps;
    s.wind.gusts = aircraft::dryden_preset("light", p.altitude_m);
  }
  const world::World* carried = &map;
  if (c.condition == TheoremCondition::kExactPaper) {
    s.reactive.replan.enabled = false;
    s.reactive.escape = false;
    s.reactive.scan.follow_path = false;
  } else if (c.condition == TheoremCondition::kExactOracle) {
    // The tower on the map from the start: the mission planned round it (the modified RRT,
    // seeded from the flight's seed), and nothing for the laser to find.
    planning::PlannerParams planner;
    planner.flight = m.flight;
    planner.max_iterations = 20000;
    geometry::Rng rng(geometry::derive_seed(c.flight_seed, 1));
    const planning::PlanResult round = planning::plan_path(truth, m.waypoints.front(), m.waypoints.back(), planner, rng);
    if (!round.found()) {
      out.planned = false;
      out.message = "no path round the tower: " + round.message;
      return out;
    }
    m = Mission{round.waypoints, round.flight};
    carried = &truth;
  }
  FlightResult r = fly(truth, m, s, carried);
  out.status = r.status;
  out.message = r.message;
  out.collided = r.summary.collided;
  out.completed = r.summary.completed;
  out.avoidances = r.summary.avoidances;
  out.untrackable = r.summary.untrackable;
  out.replans = r.summary.replans;
  out.min_clearance_m = r.summary.min_clearance_m;
  out.flight_time_s = r.summary.flight_time_s;
  for (const DecisionRecord& d : r.decisions) {
    if (!d.decision.has_side) continue;  // a blocked decision began no avoidance
    out.first_decision_distance_m = c.distance_m - d.decision.position_ne_m.dot(u);
    break;
  }
  if (flight != nullptr) {
    world::WorldBounds view = bounds;
    view.horizontal = geometry::Box2{};
    view.horizontal.extend(Vec2{0.0, 0.0});
    view.horizontal.extend(goal);
    view.horizontal.extend(centre);
    view.horizontal = view.horizontal.inflated(4.0 * p.turn_radius_m + c.width_m);
    const world::World open(view, world::Terrain::flat(), {});
    *flight = TheoremFlight{std::move(r), carried == &truth ? with_popups(open, {tower}) : open, tower, m};
  }
  return out;
}

std::vector<TheoremRate> theorem_rates(const std::vector<TheoremOutcome>& outcomes, const std::vector<TheoremCondition>& conditions,
                                       const std::vector<double>& ratios, double turn_radius_m) {
  std::vector<TheoremRate> out;
  for (const TheoremCondition condition : conditions)
    for (const double ratio : ratios) {
      TheoremRate r;
      r.condition = condition;
      r.ratio = ratio;
      for (const TheoremOutcome& flight : outcomes) {
        if (flight.c.condition != condition || flight.c.ratio != ratio || !flight.planned) continue;
        ++r.all.runs;
        r.all.events += flight.collided ? 1 : 0;
        if (flight.first_decision_distance_m >= ratio * turn_radius_m) {
          ++r.beyond_length.runs;
          r.beyond_length.events += flight.collided ? 1 : 0;
        }
      }
      out.push_back(r);
    }
  return out;
}

}  // namespace mavoid::sim
