#pragma once
// Replanning in flight (beyond the paper, docs/reactive.md "Replanning in flight"). The paper's
// a priori planner took seconds and its reactive planner is two-dimensional: in a street
// narrower than the avoidance triangles no side is clear of the map. Ours plans the paper's
// city in about a millisecond, so the aircraft runs it again from where it is, on the map plus
// the obstacles its laser has found, to the rest of its mission.
//  - Obstacles: each stored laser hit becomes a conservative prism, a rectangle along the beam
//    from half_width_m in front of the point to depth_m behind it, half_width_m to each side,
//    from below the ground to above the world. With half_width_m + the mission's clearance
//    beyond triangle_width/2, a path planned round it keeps every used point outside the band
//    in which the reactive planner would see it as a threat to the mission again. The hits
//    the memory has forgotten (it drops what lies behind the aircraft) are planned round too,
//    from a bounded store of them (kept_hits): a way back that turns round must not run
//    through a tower already passed.
//  - Rejoin: the first remaining mission waypoint whose own position and every leg and corner
//    after it are clear of those prisms; planned to with the modified RRT from a point ahead
//    of the aircraft (on the path it follows when it is on it, else straight ahead on its
//    course), far enough that the first corner's fillet begins after the aircraft (a fillet
//    that began behind it was flown 20-30 m wide), the joined mission checked by
//    planning::PathRules. Failing that, the next waypoint, up to the goal; and when no start
//    along the path found one, straight ahead with the budget left (in the pop-up campaign,
//    40 cities, seed 1: 97 collisions in 720 flights without, 87 with; seed 2: 84 and 85).
//  - Bounded: at most max_iterations RRT iterations in all, over at most max_rejoins_tried
//    rejoins, and when those find nothing a second pass with deeper trees up to deep_iterations
//    in both, so a replan's time and memory have a ceiling (docs/benchmarks.md). It allocates
//    only while it replans (the world with the prisms, the RRT's tree and the result), never
//    in the steps between, and frees it all before it returns.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mavoid/geometry/random.hpp"
#include "mavoid/planning/rrt.hpp"
#include "mavoid/reactive/point_memory.hpp"
#include "mavoid/flight/path_manager.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::flight {

using geometry::Vec2;
using geometry::Vec3;

struct ReplanParams {
  bool enabled = true;
  std::size_t max_iterations = 12000;  // RRT iterations in all, over every rejoin tried
  // ... and at most this many in one tree: the modified RRT's nearest-node search is linear
  // (its turn and corner limits rule out a k-d tree), so a tree's cost grows with its square.
  std::size_t max_iterations_per_plan = 4000;
  std::size_t max_rejoins_tried = 6;
  // When that finds no way, a second pass with deeper trees, up to this many iterations in all
  // (both passes) and this many in one tree (no more than max_iterations, 0 included: no
  // second pass). Only then: a deep tree's first
  // path wanders, and where the shallow pass finds a way its way is kept (the default job's
  // first-sight replan flew a loop out and back and round the city with deep trees alone,
  // 131 s against 60 s). In the pop-up campaign (40 cities) it took the replanning aircraft's
  // collisions from 102 to 93 (seeds 1-4) and from 222 to 214 (seeds 5-12).
  std::size_t deep_iterations = 40000;
  std::size_t deep_iterations_per_plan = 10000;
  // The RRT's extension step as a multiple of the turn radius: the a priori planner's two radii
  // (planning::step_used_m). Shorter steps found more ways out but worse ones: in the pop-up
  // campaign (20 cities, seed 1) 1 radius gave 49 collisions in 360 flights, half a radius 59,
  // two radii 41.
  double step_turn_radii = 2.0;
  // The prism round each laser hit; negative: from the triangles (see ReactiveGuidance).
  double obstacle_half_width_m = -1.0;
  double obstacle_depth_m = -1.0;
  // After a replan that was found (and flown), the next is tried no sooner than this: one
  // planned with half the clearance may pass the points it was planned round inside the
  // threat band, and must not be replanned at once.
  double retry_interval_s = 1.0;
  // After one that found nothing, no sooner than this: about a laser shot later, when the
  // aircraft has moved on and seen more, and the RRT draws anew. In the pop-up campaign
  // (40 cities, seed 1) waiting 1 s gave 105 collisions in 720 flights, 0.3 s 97; each
  // failed try costs at most deep_iterations (max_iterations with no second pass;
  // docs/benchmarks.md).
  double retry_failed_s = 0.3;
  // After a second pass that found nothing, the next is run no sooner than this (the first
  // pass is still tried at retry_failed_s): a few metres on, with what the laser knew, the
  // deeper trees rarely find what they did not, and each spends up to deep_iterations.
  double deep_retry_failed_s = 1.0;
  // The new mission runs on for at least lead_s + |roll| / roll_rate_radps of flight
  // (ReactiveGuidance): the time to roll out of a turn.
  double lead_s = 1.0;
  double roll_rate_radps = 1.5;
  // How far beyond the map's horizontal bounds a replan may go (0: not at all). The bounds
  // are a user's geofence, so this is opt-in; where it is given the ground beyond is taken as
  // open (as the last resort's free ways already take it), and never beyond the terrain's
  // posts. A city's bounds end at its outer street, so without it no turn back at the edge of
  // the city can be planned (docs/reactive.md, "Beyond the bounds").
  double bounds_margin_m = 0.0;
  // Hits kept for the replan after the reactive memory has forgotten them (ReactiveGuidance):
  // at most this many (0: none), no two within kept_hit_spacing_m. The memory forgets what lies
  // behind the aircraft, as the triangles need; a replanned way that turns back must not be
  // planned through a pop-up the aircraft has already passed.
  std::size_t kept_hits = 128;
  double kept_hit_spacing_m = 5.0;
};

std::string validate(const ReplanParams& p);

// The horizontal bounds a replan samples and checks within: the map's, grown by
// bounds_margin_m, no further than the terrain's extent (and never less than the map's).
geometry::Box2 replan_bounds(const ReplanParams& p, const world::World& map);

struct ReplanRequest {
  Vec3 position_ned_m{Vec3::Zero()};      // the aircraft's estimate, at the commanded altitude
  double course_rad = 0.0;
  // The new mission flies on (along the path followed, or the course) at least this far
  // before its first corner (rolling out of a bank takes time), and as far as that corner's
  // extent needs.
  double lead_m = 20.0;
  const std::vector<Vec3>* mission = nullptr;  // the mission flown now
  // The path the aircraft follows now (may be null). When the aircraft is on it, the new
  // mission begins where that path takes it in lead_m, by the chord to there, rather than
  // straight ahead: in a corner's arc the aircraft goes on turning while the replan is loaded,
  // and straight ahead of it, mid-corner in a street, lies the block on the corner's outside.
  const PathManager* followed = nullptr;
  std::size_t next_waypoint = 1;          // the waypoint flown towards
  planning::FlightConstraints flight;     // the mission's (turn radius, clearance, altitude mode)
  // False while a second pass found nothing a moment ago (ReplanParams::deep_retry_failed_s).
  bool deep_allowed = true;
};

struct ReplanResult {
  enum class Status {
    kFound,
    kNoPath,          // no rejoin could be planned to within the budget
    kStartBlocked,    // the aircraft is within the clearance of the map or the obstacles found
    kNoRejoin,        // every remaining waypoint (the goal too) is blocked by the obstacles found
  } status = Status::kNoPath;
  std::vector<Vec3> waypoints;            // the new mission: from the aircraft to the goal
  std::size_t rejoin_waypoint = 0;        // the old mission's waypoint it rejoins
  std::size_t iterations = 0;             // RRT iterations spent in all
  bool deep = false;                      // the deeper second pass was run
  // The clearance planned with: the mission's, or half of it when the aircraft was already
  // inside the mission's clearance of the map or of the obstacles found.
  double clearance_m = 0.0;
  std::vector<world::Building> obstacles; // the prisms it planned round
  std::string message;
  [[nodiscard]] bool found() const { return status == Status::kFound; }
};
const char* to_string(ReplanResult::Status status);

// The footprint of the prism round one laser hit (see above). origin: where the beam was fired
// from.
geometry::Polygon2 obstacle_footprint(const Vec3& hit_ned_m, const Vec3& origin_ned_m, double half_width_m,
                                     double depth_m);
// The prism round one laser hit: that footprint, from below the ground to above the world.
world::Building obstacle_prism(const Vec3& hit_ned_m, const Vec3& origin_ned_m, double half_width_m, double depth_m,
                               const world::World& map);

class Replanner {
 public:
  // map: the a priori world the mission was planned in; must outlive the replanner.
  Replanner(const ReplanParams& params, const world::World& map, std::uint64_t seed);
  // Plans from the request's state round the memory's hits, and round those kept (may be
  // null) that lie no closer than kept_hit_spacing_m to any of them. Deterministic given the
  // seed and the sequence of calls.
  ReplanResult replan(const ReplanRequest& request, const reactive::PointMemory& memory,
                      const reactive::PointMemory* kept = nullptr);
  [[nodiscard]] const ReplanParams& params() const { return p_; }

 private:
  // One pass over the rejoins, until out.iterations reaches total_iterations, at most
  // per_plan in one tree.
  void plan_round(const world::World& world, const ReplanRequest& request, ReplanResult& out,
                  std::size_t total_iterations, std::size_t per_plan);
  ReplanParams p_;
  const world::World& map_;
  geometry::Box2 bounds_;  // replan_bounds(p_, map_)
  geometry::Rng rng_;
};

}  // namespace mavoid::flight
