#include "mavoid/sim/popup_campaign.hpp"

#include <cmath>

#include <fmt/format.h>

#include "mavoid/geometry/random.hpp"
#include "mavoid/planning/rrt.hpp"
#include "mavoid/sim/city_campaign.hpp"
#include "mavoid/sim/tracking_trial.hpp"
#include "mavoid/flight/replanner.hpp"

namespace mavoid::sim {

namespace {
// Streams drawn from the campaign seed (geometry::derive_seed): cities and winds, plans, flights.
constexpr std::uint64_t kCityStream = 0x706f707570637031ULL;
constexpr std::uint64_t kPlannerStream = 0x706f707570637032ULL;
constexpr std::uint64_t kFlightStream = 0x706f707570637033ULL;
}  // namespace

std::string validate(const PopupCampaignParams& p) {
  if (p.cities < 1 || p.cities > 100000) return fmt::format("cities = {} is out of range [1, 100000]", p.cities);
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v > lo && v <= hi; };
  if (p.fractions.empty()) return "fractions: give at least one";
  for (const double f : p.fractions)
    if (!(std::isfinite(f) && f > 0.0 && f < 1.0)) return fmt::format("fractions: {} is out of range (0, 1)", f);
  if (p.widths_m.empty()) return "widths: give at least one";
  for (const double w : p.widths_m)
    if (!in(w, 0.0, 500.0)) return fmt::format("widths: {} m is out of range (0, 500]", w);
  if (!in(p.tower_height_m, 0.0, 2000.0)) return fmt::format("tower-height = {} m is out of range (0, 2000]", p.tower_height_m);
  if (!in(p.narrow_street_m, 0.0, p.city.street_width_m))
    return fmt::format("narrow_street_m = {} is out of range (0, {}] (the city's street width)", p.narrow_street_m,
                       p.city.street_width_m);
  if (std::string why = validate_city_flight(p.turn_radius_m, p.wind_speed_mps, p.gusts, p.altitude_m, p.clearance_m,
                                             p.max_iterations);
      !why.empty())
    return why;
  if (!in(p.triangle_length_m, 0.0, 2000.0))
    return fmt::format("triangle_length_m = {} is out of range (0, 2000]", p.triangle_length_m);
  if (!in(p.triangle_width_m, 0.0, 1000.0))
    return fmt::format("triangle_width_m = {} is out of range (0, 1000]", p.triangle_width_m);
  if (!std::isfinite(p.replan_bounds_margin_m) || p.replan_bounds_margin_m < 0.0 || p.replan_bounds_margin_m > 10000.0)
    return fmt::format("replan-margin = {} m is out of range [0, 10000]", p.replan_bounds_margin_m);
  return world::validate(p.city);
}

const char* to_string(PopupCondition c) {
  switch (c) {
    case PopupCondition::kPaper: return "paper";
    case PopupCondition::kScan: return "scan";
    case PopupCondition::kReplan: return "replan";
    case PopupCondition::kOracle: return "oracle";
  }
  return "?";
}

PopupCity popup_city(const PopupCampaignParams& p, std::size_t index) {
  PopupCity c;
  c.index = index;
  geometry::Rng rng(geometry::derive_seed(geometry::derive_seed(p.seed, kCityStream), index));
  c.city_seed = rng();
  const Vec2 w = p.wind_speed_mps * geometry::unit_from_heading(geometry::uniform(rng, -geometry::kPi, geometry::kPi));
  c.wind_ned_mps = {w.x(), w.y(), 0.0};
  const double narrow = geometry::uniform(rng, p.narrow_street_m, p.city.street_width_m);
  c.street_width_m = index % 2 == 0 ? p.city.street_width_m : narrow;
  c.planner_seed = geometry::derive_seed(geometry::derive_seed(p.seed, kPlannerStream), index);
  c.flight_seed = geometry::derive_seed(geometry::derive_seed(p.seed, kFlightStream), index);
  return c;
}

PopupCityPlan plan_popup_city(const PopupCampaignParams& p, std::size_t index) {
  PopupCityPlan out;
  out.city = popup_city(p, index);
  world::CityParams city = p.city;
  city.seed = out.city.city_seed;
  city.street_width_m = out.city.street_width_m;
  out.map = world::generate_city(city);

  SimParams& s = out.sim;
  s.model = aircraft::ModelKind::kSixDof;
  s.seed = out.city.flight_seed;
  s.telemetry_period_s = 1.0;
  s.wind.steady_ned_mps = out.city.wind_ned_mps;
  s.wind.gusts = aircraft::dryden_preset(p.gusts, p.altitude_m);
  s.laser_enabled = true;
  s.reactive.avoidance.triangle_length_m = p.triangle_length_m;
  s.reactive.avoidance.triangle_width_m = p.triangle_width_m;
  s.reactive.replan.bounds_margin_m = p.replan_bounds_margin_m;

  planning::PlannerParams& planner = out.planner;
  planner.flight.altitude_m = p.altitude_m;
  planner.flight.clearance_m = p.clearance_m;
  planner.flight.turn_radius_m = p.turn_radius_m;
  planner.max_iterations = p.max_iterations;
  const double far = static_cast<double>(city.blocks_per_side) * world::city_pitch_m(city);
  // As mavoid fly plans: for the radius the aircraft holds and the clearance its trial needs.
  const AircraftPlanning fit = plan_for_aircraft(s, planner.flight, std::sqrt(2.0) * far, p.altitude_m, p.altitude_m, false);
  if (fit.status != SimStatus::kOk) {
    out.message = fit.message;
    return out;
  }
  planner.flight = fit.flight;
  geometry::Rng rng(out.city.planner_seed);
  const planning::PlanResult plan = planning::plan_path(out.map, geometry::ned_from(0, 0, p.altitude_m),
                                                        geometry::ned_from(far, far, p.altitude_m), planner, rng);
  if (!plan.found()) {
    out.message = plan.message;
    return out;
  }
  out.planned = true;
  out.mission = Mission{plan.waypoints, plan.flight};
  return out;
}

const char* to_string(PopupOutcome::SightWay w) {
  switch (w) {
    case PopupOutcome::SightWay::kNotJudged: return "";
    case PopupOutcome::SightWay::kNeverSeen: return "never-seen";
    case PopupOutcome::SightWay::kExists: return "exists";
    case PopupOutcome::SightWay::kNone: return "none";
  }
  return "?";
}

PopupOutcome::SightWay way_round_from_sight(const PopupCityPlan& plan, const world::World& truth, const PopupBox& tower,
                                            const FlightResult& flight, double* sight_t_s, double* sight_m) {
  // The first return that ended on the tower's walls or roof.
  constexpr double kOnTowerM = 1.0;
  std::size_t shot = flight.laser.size();
  for (std::size_t i = 0; i < flight.laser.size() && shot == flight.laser.size(); ++i) {
    const LaserRecord& l = flight.laser[i];
    if (!l.hit) continue;
    const Vec2 d = (geometry::horizontal(l.end_ned_m) - tower.center_ne_m).cwiseAbs();
    if (d.x() <= 0.5 * tower.width_n_m + kOnTowerM && d.y() <= 0.5 * tower.width_e_m + kOnTowerM) shot = i;
  }
  if (shot == flight.laser.size()) return PopupOutcome::SightWay::kNeverSeen;
  const LaserRecord& seen = flight.laser[shot];
  *sight_t_s = seen.t_s;
  *sight_m = (seen.end_ned_m - seen.origin_ned_m).norm();
  // The aircraft's state then: its place from the shot, its course from the shots either side
  // (a third of a second apart), its roll and speed from the telemetry row nearest.
  const std::size_t before = shot > 0 ? shot - 1 : shot, after = shot + 1 < flight.laser.size() ? shot + 1 : shot;
  const Vec2 moved = geometry::horizontal(flight.laser[after].origin_ned_m - flight.laser[before].origin_ned_m);
  const TelemetrySample* row = nullptr;
  for (const TelemetrySample& t : flight.telemetry)
    if (!row || std::abs(t.t_s - seen.t_s) < std::abs(row->t_s - seen.t_s)) row = &t;
  if (!row) return PopupOutcome::SightWay::kNotJudged;
  const double course_rad = moved.norm() > 1.0 ? geometry::heading_of(moved) : row->course_rad;
  // The mission flown then (replanned before, perhaps: not by the decision this very return
  // made) and the waypoint flown towards, by the autopilot's rule (on a corner's arc, the one
  // after the corner).
  const std::vector<Vec3>* mission = &plan.mission.waypoints;
  for (const DecisionRecord& d : flight.decisions)
    if (d.decision.t_s < seen.t_s && d.decision.kind == flight::ReactiveDecision::Kind::kReplan) mission = &d.mission_after;
  flight::PathManager followed;
  if (!followed.load(*mission, plan.mission.flight.turn_radius_m, plan.mission.flight.kappa).empty())
    return PopupOutcome::SightWay::kNotJudged;
  followed.update(geometry::horizontal(seen.origin_ned_m), 0.0);
  if (followed.finished()) return PopupOutcome::SightWay::kNotJudged;
  const std::size_t next_waypoint = followed.current().leg + (followed.current().corner_piece >= 0 ? 1 : 0);

  flight::ReplanRequest rq;
  rq.position_ned_m = seen.origin_ned_m;
  rq.position_ned_m.z() = -row->altitude_cmd_m;
  rq.course_rad = course_rad;
  const flight::ReplanParams flown_with = plan.sim.reactive.replan;
  rq.lead_m = std::max(row->groundspeed_mps, 1.0) * (flown_with.lead_s + std::abs(row->roll_rad) / flown_with.roll_rate_radps);
  rq.mission = mission;
  rq.next_waypoint = std::clamp<std::size_t>(next_waypoint, 1, mission->size() - 1);
  rq.flight = plan.mission.flight;
  flight::ReplanParams generous = flown_with;
  generous.max_iterations = 40000;
  generous.max_iterations_per_plan = 10000;
  generous.max_rejoins_tried = 10;
  generous.deep_iterations = 0;  // its own deep budget above, in one pass
  const reactive::PointMemory nothing_seen(1);
  const flight::PathManager* const starts[] = {nullptr, &followed};
  for (const flight::PathManager* along : starts) {
    rq.followed = along;
    for (const std::uint64_t seed : {1ULL, 2ULL}) {
      flight::Replanner replanner(generous, truth, seed);
      if (replanner.replan(rq, nothing_seen).found()) return PopupOutcome::SightWay::kExists;
    }
  }
  return PopupOutcome::SightWay::kNone;
}

PopupBox popup_tower(const PopupCityPlan& plan, double fraction, double width_m, double height_m) {
  PopupBox b;
  b.center_ne_m = point_along(plan.mission.waypoints, fraction);
  b.width_n_m = b.width_e_m = width_m;
  b.height_m = height_m;
  b.id = "popup tower";
  return b;
}

PopupOutcome run_popup_case(const PopupCampaignParams& p, const PopupCityPlan& plan, double fraction, double width_m,
                            PopupCondition condition, FlightResult* result) {
  PopupOutcome out;
  out.city = plan.city.index;
  out.street_width_m = plan.city.street_width_m;
  out.fraction = fraction;
  out.width_m = width_m;
  out.condition = condition;
  if (!plan.planned) {
    out.message = plan.message;
    return out;
  }
  const PopupBox tower = popup_tower(plan, fraction, width_m, p.tower_height_m);
  out.tower_ne_m = tower.center_ne_m;
  const world::World truth = with_popups(plan.map, {tower});
  SimParams s = plan.sim;
  Mission mission = plan.mission;
  const world::World* carried = &plan.map;
  switch (condition) {
    case PopupCondition::kPaper:
      s.reactive.replan.enabled = false;
      s.reactive.escape = false;
      s.reactive.scan.follow_path = false;
      break;
    case PopupCondition::kScan:
      s.reactive.replan.enabled = false;
      s.reactive.escape = false;
      break;
    case PopupCondition::kReplan: break;
    case PopupCondition::kOracle: {
      // The tower on the map from the start: planned round a priori, with the same seed.
      geometry::Rng rng(plan.city.planner_seed);
      const world::World within = truth.with_buildings({}, flight::replan_bounds(s.reactive.replan, truth));
      const planning::PlanResult round = planning::plan_path(within, plan.mission.waypoints.front(),
                                                             plan.mission.waypoints.back(), plan.planner, rng);
      if (!round.found()) {
        out.message = "no path round the tower within the planner's budget: " + round.message;
        return out;
      }
      mission = Mission{round.waypoints, round.flight};
      carried = &truth;
      break;
    }
  }
  FlightResult r = fly(truth, mission, s, carried);
  out.flown = r.status == SimStatus::kOk;
  out.message = r.message;
  out.collided = r.summary.collided;
  if (r.summary.collision) {
    out.obstacle = r.summary.collision->obstacle;
    out.hit_tower = out.obstacle.find(tower.id) != std::string::npos;
  }
  out.completed = r.summary.completed;
  for (const LaserRecord& l : r.laser)
    if (l.seen_as == flight::ReturnKind::kObstacle) {
      out.first_detection_m = (l.end_ned_m - l.origin_ned_m).norm();
      break;
    }
  out.min_clearance_m = r.summary.min_clearance_m;
  out.avoidances = r.summary.avoidances;
  out.replans = r.summary.replans;
  out.replans_failed = r.summary.replans_failed;
  out.escapes = r.summary.escapes + r.summary.climbs;  // the last resort, either way
  out.climbs_over = r.summary.climbs_over_popups;
  out.flight_time_s = r.summary.flight_time_s;
  if (p.judge_collisions && out.collided && condition != PopupCondition::kOracle)
    out.way_from_sight = way_round_from_sight(plan, truth, tower, r, &out.first_sight_t_s, &out.first_sight_m);
  if (result) *result = std::move(r);
  return out;
}

std::vector<PopupConditionSummary> summarize_popup_conditions(const std::vector<PopupOutcome>& outcomes,
                                                              const std::vector<PopupCondition>& conditions) {
  std::vector<PopupConditionSummary> out;
  const std::size_t n = conditions.size();
  if (n == 0) return out;
  auto oracle_found = [&](std::size_t i) {
    const std::size_t base = i - i % n;
    for (std::size_t j = 0; j < n; ++j)
      if (conditions[j] == PopupCondition::kOracle && base + j < outcomes.size()) return outcomes[base + j].flown;
    return true;  // no oracle asked: every tower counts
  };
  for (std::size_t c = 0; c < n; ++c) {
    PopupConditionSummary s;
    s.condition = conditions[c];
    for (std::size_t i = c; i < outcomes.size(); i += n) {
      const PopupOutcome& f = outcomes[i];
      if (!f.flown) continue;
      ++s.flown;
      s.collisions += f.collided ? 1 : 0;
      s.collisions_with_tower += f.hit_tower ? 1 : 0;
      s.replans += f.replans;
      s.replans_failed += f.replans_failed;
      s.escapes += f.escapes;
      s.climbs_over += f.climbs_over;
      if (f.first_detection_m >= 0.0) s.first_detection_m.push_back(f.first_detection_m);
      if (!oracle_found(i)) continue;
      ++s.where_a_way_round_exists.runs;
      s.where_a_way_round_exists.events += f.collided ? 1 : 0;
      s.collisions_with_a_way_from_first_sight += f.collided && f.way_from_sight == PopupOutcome::SightWay::kExists ? 1 : 0;
      if (f.collided) s.collided_with_a_way_round.push_back(i);
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace mavoid::sim
