#include "mavoid/flight/replanner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace mavoid::flight {

std::string validate(const ReplanParams& p) {
  if (p.max_iterations < 1 || p.max_iterations > 1'000'000)
    return fmt::format("reactive.replan_iterations = {} is out of range [1, 1000000]", p.max_iterations);
  if (p.max_iterations_per_plan < 1 || p.max_iterations_per_plan > p.max_iterations)
    return fmt::format("reactive.replan_iterations_per_plan = {} is out of range [1, replan_iterations = {}]",
                       p.max_iterations_per_plan, p.max_iterations);
  // No more than replan_iterations (0 included) leaves no second pass: raising the first pass's
  // budget past the default 40 000 then needs no second key.
  if (p.deep_iterations > 1'000'000)
    return fmt::format("reactive.replan_deep_iterations = {} is out of range [0, 1000000] (at most "
                       "replan_iterations: no second pass)",
                       p.deep_iterations);
  if (p.deep_iterations_per_plan < 1 || p.deep_iterations_per_plan > std::max(p.deep_iterations, p.max_iterations))
    return fmt::format("reactive.replan_deep_iterations_per_plan = {} is out of range [1, replan_deep_iterations = {}]",
                       p.deep_iterations_per_plan, std::max(p.deep_iterations, p.max_iterations));
  if (p.max_rejoins_tried < 1 || p.max_rejoins_tried > 100)
    return fmt::format("reactive.replan_rejoins = {} is out of range [1, 100]", p.max_rejoins_tried);
  if (!std::isfinite(p.obstacle_half_width_m) || p.obstacle_half_width_m > 200.0 || p.obstacle_half_width_m == 0.0)
    return fmt::format("reactive.replan_obstacle_half_width_m = {} is out of range (negative for the triangles', "
                       "or (0, 200])",
                       p.obstacle_half_width_m);
  if (!std::isfinite(p.obstacle_depth_m) || p.obstacle_depth_m > 500.0 || p.obstacle_depth_m == 0.0)
    return fmt::format("reactive.replan_obstacle_depth_m = {} is out of range (negative for the resume margin, "
                       "or (0, 500])",
                       p.obstacle_depth_m);
  if (!std::isfinite(p.retry_interval_s) || p.retry_interval_s < 0.0 || p.retry_interval_s > 60.0)
    return fmt::format("reactive.replan_retry_s = {} is out of range [0, 60]", p.retry_interval_s);
  if (!std::isfinite(p.retry_failed_s) || p.retry_failed_s < 0.0 || p.retry_failed_s > 60.0)
    return fmt::format("reactive.replan_retry_failed_s = {} is out of range [0, 60]", p.retry_failed_s);
  if (!std::isfinite(p.deep_retry_failed_s) || p.deep_retry_failed_s < 0.0 || p.deep_retry_failed_s > 60.0)
    return fmt::format("reactive.replan_deep_retry_failed_s = {} is out of range [0, 60]", p.deep_retry_failed_s);
  if (!std::isfinite(p.step_turn_radii) || p.step_turn_radii < 0.05 || p.step_turn_radii > 10.0)
    return fmt::format("reactive.replan_step_turn_radii = {} is out of range [0.05, 10]", p.step_turn_radii);
  if (!std::isfinite(p.lead_s) || p.lead_s < 0.0 || p.lead_s > 10.0)
    return fmt::format("reactive.replan_lead_s = {} is out of range [0, 10]", p.lead_s);
  if (!std::isfinite(p.roll_rate_radps) || p.roll_rate_radps < 0.1 || p.roll_rate_radps > 20.0)
    return fmt::format("replan roll rate = {} rad/s is out of range [0.1, 20]", p.roll_rate_radps);
  if (!std::isfinite(p.bounds_margin_m) || p.bounds_margin_m < 0.0 || p.bounds_margin_m > 10000.0)
    return fmt::format("reactive.replan_bounds_margin_m = {} is out of range [0, 10000]", p.bounds_margin_m);
  if (p.kept_hits > 10000)
    return fmt::format("reactive.replan_kept_hits = {} is out of range [0, 10000]", p.kept_hits);
  if (!std::isfinite(p.kept_hit_spacing_m) || p.kept_hit_spacing_m <= 0.0 || p.kept_hit_spacing_m > 1000.0)
    return fmt::format("reactive.replan_kept_hit_spacing_m = {} is out of range (0, 1000]", p.kept_hit_spacing_m);
  return {};
}

geometry::Box2 replan_bounds(const ReplanParams& p, const world::World& map) {
  const geometry::Box2& own = map.bounds().horizontal;
  if (p.bounds_margin_m <= 0.0) return own;
  const geometry::Box2 posts = map.terrain().extent();
  geometry::Box2 grown = own.inflated(p.bounds_margin_m);
  grown.min = grown.min.cwiseMax(posts.min);
  grown.max = grown.max.cwiseMin(posts.max);
  grown.extend(own);
  return grown;
}

const char* to_string(ReplanResult::Status status) {
  switch (status) {
    case ReplanResult::Status::kFound: return "found";
    case ReplanResult::Status::kNoPath: return "no-path";
    case ReplanResult::Status::kStartBlocked: return "start-blocked";
    case ReplanResult::Status::kNoRejoin: return "no-rejoin";
  }
  return "?";
}

geometry::Polygon2 obstacle_footprint(const Vec3& hit_ned_m, const Vec3& origin_ned_m, double half_width_m,
                                     double depth_m) {
  const Vec2 q = geometry::horizontal(hit_ned_m);
  Vec2 along = q - geometry::horizontal(origin_ned_m);
  // A beam fired straight down has no horizontal direction: any will do for a square.
  along = along.norm() > 1e-6 ? Vec2(along.normalized()) : Vec2(1.0, 0.0);
  const Vec2 across = geometry::right_normal(along);
  geometry::Polygon2 footprint;
  footprint.vertices = {q - half_width_m * along - half_width_m * across, q + depth_m * along - half_width_m * across,
                        q + depth_m * along + half_width_m * across, q - half_width_m * along + half_width_m * across};
  return footprint;
}

world::Building obstacle_prism(const Vec3& hit_ned_m, const Vec3& origin_ned_m, double half_width_m, double depth_m,
                               const world::World& map) {
  world::Building b;
  b.footprint = obstacle_footprint(hit_ned_m, origin_ned_m, half_width_m, depth_m);
  // Its top is unknown: above the world, so that no altitude mode flies over it.
  b.base_alt_m = std::min(map.bounds().min_alt_m, map.terrain().min_height_in(b.footprint.bounds())) - 1.0;
  b.top_alt_m = map.bounds().max_alt_m + 1.0;
  b.id = "laser hit";
  return b;
}

Replanner::Replanner(const ReplanParams& params, const world::World& map, std::uint64_t seed)
    : p_(params), map_(map), bounds_(replan_bounds(params, map)), rng_(seed) {}

ReplanResult Replanner::replan(const ReplanRequest& rq, const reactive::PointMemory& memory,
                               const reactive::PointMemory* kept) {
  ReplanResult out;
  for (std::size_t i = 0; i < memory.size(); ++i) {
    if (!memory[i].hit) continue;
    out.obstacles.push_back(obstacle_prism(memory[i].position_ned_m, memory[i].origin_ned_m, p_.obstacle_half_width_m,
                                           p_.obstacle_depth_m, map_));
  }
  const double spacing2 = p_.kept_hit_spacing_m * p_.kept_hit_spacing_m;
  for (std::size_t i = 0; kept && i < kept->size(); ++i) {
    const reactive::ScanPoint& k = (*kept)[i];
    if (!k.hit) continue;
    bool remembered = false;
    for (std::size_t j = 0; j < memory.size() && !remembered; ++j)
      remembered = memory[j].hit &&
                   (geometry::horizontal(memory[j].position_ned_m) - geometry::horizontal(k.position_ned_m)).squaredNorm() <
                       spacing2;
    if (!remembered)
      out.obstacles.push_back(
          obstacle_prism(k.position_ned_m, k.origin_ned_m, p_.obstacle_half_width_m, p_.obstacle_depth_m, map_));
  }
  if (!rq.mission || rq.mission->size() < 2 || rq.next_waypoint >= rq.mission->size()) {
    out.status = ReplanResult::Status::kNoRejoin;
    out.message = "no mission waypoint left to rejoin";
    return out;
  }
  const world::World world = map_.with_buildings(out.obstacles, bounds_);
  out.clearance_m = rq.flight.clearance_m;
  out.status = ReplanResult::Status::kNoPath;
  // Along the path followed; where no way out starts there, straight ahead with the budget
  // left (where the aircraft was off the path both start straight ahead, and the second is the
  // same search drawn anew: a restart).
  auto plan_from_both = [&](std::size_t total, std::size_t per_plan) {
    plan_round(world, rq, out, total, per_plan);
    if (out.found() || !rq.followed) return;
    ReplanRequest straight = rq;
    straight.followed = nullptr;
    const std::string along = out.message;
    const ReplanResult::Status along_status = out.status;
    out.status = ReplanResult::Status::kNoPath;
    plan_round(world, straight, out, total, per_plan);
    if (!out.found() && out.message.empty()) {
      out.status = along_status;
      out.message = along;
    }
  };
  auto plan_with_clearances = [&](std::size_t total, std::size_t per_plan) {
    plan_from_both(total, per_plan);
    if (out.status == ReplanResult::Status::kStartBlocked && rq.flight.clearance_m > 1.0) {
      // Already inside the clearance (a gust, a late side): half of it, rather than no way out.
      out.clearance_m = 0.5 * rq.flight.clearance_m;
      out.status = ReplanResult::Status::kNoPath;
      out.message.clear();
      plan_from_both(total, per_plan);
    }
  };
  plan_with_clearances(p_.max_iterations, p_.max_iterations_per_plan);
  // A start within the clearance is not a matter of depth.
  if (!out.found() && out.status != ReplanResult::Status::kStartBlocked &&
      out.status != ReplanResult::Status::kNoRejoin && p_.deep_iterations > p_.max_iterations && rq.deep_allowed) {
    out.clearance_m = rq.flight.clearance_m;
    out.status = ReplanResult::Status::kNoPath;
    out.message.clear();
    out.deep = true;
    plan_with_clearances(p_.deep_iterations, p_.deep_iterations_per_plan);
  }
  if (!out.found() && out.message.empty())
    out.message = fmt::format("no way out: {} iterations spent", out.iterations);
  return out;
}

void Replanner::plan_round(const world::World& world, const ReplanRequest& rq, ReplanResult& out,
                           std::size_t total_iterations, std::size_t per_plan) {
  planning::FlightConstraints flight = rq.flight;
  flight.clearance_m = out.clearance_m;
  flight.start_heading_rad = rq.course_rad;
  planning::FlightConstraints tail_flight = flight;
  tail_flight.start_heading_rad = std::numeric_limits<double>::quiet_NaN();
  const planning::PathRules rules(world, flight);
  const planning::PathRules tail_rules(world, tail_flight);
  const planning::PathRules map_tail_rules(map_, tail_flight);
  const std::vector<Vec3>& mission = *rq.mission;
  const Vec3 here = rules.on_surface(rq.position_ned_m);
  // Where the new mission's planned part begins, lead_m on: on the path followed while the
  // aircraft is on it (within kOnPathM, the chord within kMaxChordTurnRad of its course), else
  // straight ahead. The first leg, from here to there, is flown on the chord's heading.
  constexpr double kOnPathM = 5.0;
  constexpr double kMaxChordTurnRad = 0.5;
  auto start_at = [&](double lead_m, double* heading_rad) {
    const Vec2 position = geometry::horizontal(here);
    Vec2 ahead = position + lead_m * geometry::unit_from_heading(rq.course_rad);
    *heading_rad = rq.course_rad;
    Vec2 on_path;
    if (rq.followed && !rq.followed->finished() && rq.followed->point_ahead(position, lead_m, &on_path)) {
      const Vec2 chord = on_path - position;
      const double chord_heading = geometry::heading_of(chord);
      Vec2 projected;
      const bool on = rq.followed->point_ahead(position, 0.0, &projected) && (projected - position).norm() <= kOnPathM;
      if (on && chord.norm() > 0.5 * lead_m &&
          std::abs(geometry::wrap_pi(chord_heading - rq.course_rad)) <= kMaxChordTurnRad) {
        ahead = on_path;
        *heading_rad = chord_heading;
      }
    }
    Vec3 start = here;
    start.head<2>() = ahead;
    return rules.on_surface(start);
  };

  planning::PlannerParams planner;
  planner.flight = flight;
  planner.max_iterations = per_plan;
  planner.step_m = p_.step_turn_radii * flight.turn_radius_m;
  planner.anytime = false;
  planner.smooth = true;
  std::size_t tried = 0;
  bool any_rejoin = false;
  std::vector<Vec3> tail;
  out.message.clear();
  for (std::size_t k = rq.next_waypoint; k < mission.size() && tried < p_.max_rejoins_tried; ++k) {
    // The mission from the rejoin on must be clear of what the laser found, as planned.
    // (A rule the mission broke in the map already, a hand-given path's, is not the laser's.)
    const Vec3 rejoin = rules.on_surface(mission[k]);
    if (!rules.waypoint_ok(rejoin)) continue;
    tail.assign(mission.begin() + static_cast<std::ptrdiff_t>(k), mission.end());
    if (tail.size() >= 2 && tail_rules.check(tail) && !map_tail_rules.check(tail)) continue;
    any_rejoin = true;
    ++tried;
    // First far enough for the sharpest first corner the rules allow; where the way ahead is
    // shorter than that, from the lead asked, moved on to the first corner's extent.
    const double short_lead_m = std::max(rq.lead_m, 1.0);
    const double full_lead_m = std::max(short_lead_m, rules.extent_m(flight.max_turn_rad) + 1.0);
    double lead_m = full_lead_m;
    for (int attempt = 0; attempt < 4; ++attempt) {
      double start_heading_rad = rq.course_rad;
      const Vec3 start = start_at(lead_m, &start_heading_rad);
      if (lead_m > short_lead_m && attempt == 0 && rules.waypoint_ok(here) && !rules.leg_ok(here, start)) {
        lead_m = short_lead_m;
        continue;
      }
      if (!rules.waypoint_ok(here) || !rules.leg_ok(here, start)) {
        out.status = ReplanResult::Status::kStartBlocked;
        out.message = fmt::format("the aircraft, or its way within {:.0f} m, is within the clearance of the map "
                                  "or of the obstacles found",
                                  lead_m);
        break;
      }
      planner.flight.start_heading_rad = start_heading_rad;
      if (out.iterations >= total_iterations) break;
      planner.max_iterations = std::min(total_iterations - out.iterations, per_plan);
      const planning::PlanResult plan = planning::plan_path(world, start, mission[k], planner, rng_);
      out.iterations += plan.iterations;
      if (plan.status == planning::PlanStatus::kStartInvalid) {
        out.status = ReplanResult::Status::kStartBlocked;
        out.message = plan.message;
        break;
      }
      if (!plan.found()) {
        out.status = ReplanResult::Status::kNoPath;
        out.message = fmt::format("no path to waypoint {} within the {} iterations left", k, planner.max_iterations);
        break;
      }
      const Vec2 first_leg = geometry::horizontal(plan.waypoints[1] - plan.waypoints[0]);
      const double turn = std::abs(geometry::wrap_pi(geometry::heading_of(first_leg) - start_heading_rad));
      const double extent = rules.extent_m(turn);
      if (extent > lead_m) {
        lead_m = extent + 1.0;
        out.status = ReplanResult::Status::kNoPath;
        out.message = fmt::format("the first corner towards waypoint {} needs {:.0f} m of straight flight first", k, extent);
        continue;
      }
      std::vector<Vec3> joined{here};
      joined.insert(joined.end(), plan.waypoints.begin(), plan.waypoints.end());
      // The corner where the new path meets the old mission's next leg (the rest is the tail
      // judged above).
      if (k + 1 < mission.size()) joined.push_back(mission[k + 1]);
      if (const auto broken = rules.check(joined)) {
        out.status = ReplanResult::Status::kNoPath;
        out.message = fmt::format("the path to waypoint {} cannot be joined: {}", k, broken->message);
        break;
      }
      if (k + 1 < mission.size())
        joined.insert(joined.end(), mission.begin() + static_cast<std::ptrdiff_t>(k) + 2, mission.end());
      out.status = ReplanResult::Status::kFound;
      out.waypoints = std::move(joined);
      out.rejoin_waypoint = k;
      out.message.clear();
      return;
    }
  }
  if (!any_rejoin) {
    out.status = ReplanResult::Status::kNoRejoin;
    out.message = "every remaining waypoint is blocked by the obstacles found";
  }
}

}  // namespace mavoid::flight
