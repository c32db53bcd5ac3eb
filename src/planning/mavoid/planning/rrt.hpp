#pragma once
// The modified RRT of paper §III.B with the kappa-trajectory corner test of §III.C, path
// smoothing and the three altitude modes of §III.D.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mavoid/geometry/random.hpp"
#include "mavoid/planning/constraints.hpp"

namespace mavoid::planning {

struct PlannerParams {
  FlightConstraints flight;       // turn radius, kappa, slope limits, clearance, altitude mode
  double step_m = 0.0;            // fixed extension step (§III.B step 3); 0 = 2 x turn_radius_m
  double goal_bias = 0.05;        // probability of sampling the goal (§III.B step 1)
  std::size_t max_iterations = 200000;
  bool anytime = false;           // keep improving until the budget ends; return the shortest
  bool smooth = true;             // §III.D path smoothing
};

// The step used: step_m, or two turn radii when step_m is 0. A leg of two turn radii holds a
// 90 deg fillet at each end (extent R tan 45 deg = R); in the paper's city it also halves the
// iterations of a one-radius step (docs/paper-readings.md).
inline double step_used_m(const PlannerParams& p) {
  return p.step_m > 0.0 ? p.step_m : 2.0 * p.flight.turn_radius_m;
}

// Why a parameters struct cannot be used (field and allowed range), or empty.
std::string validate(const PlannerParams& params);

enum class PlanStatus {
  kFound,
  kNoPathWithinBudget,
  kStartInvalid,
  kGoalInvalid,
  kInvalidParameters,
};
const char* to_string(PlanStatus status);

struct TreeNode {
  Vec3 position;              // NED
  std::int32_t parent = -1;   // index into the tree, -1 for the root
};

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPathWithinBudget;
  std::string message;                // what went wrong, and where
  std::vector<Vec3> waypoints;        // the path flown: smoothed when params.smooth
  std::vector<Vec3> raw_waypoints;    // the tree's path before smoothing
  std::vector<TreeNode> tree;         // every node added, for pictures and statistics
  std::size_t iterations = 0;         // RRT iterations run in all
  std::size_t first_path_iteration = 0;
  std::size_t paths_found = 0;        // goal connections made (more than one in anytime mode)
  double length_m = 0.0;              // 3-D length of waypoints
  Vec3 start;                         // start and goal as planned (placed on the mode's surface)
  Vec3 goal;
  FlightConstraints flight;           // the constraints used, with altitude_m or height_agl_m resolved
  [[nodiscard]] bool found() const { return status == PlanStatus::kFound; }
};

// The caller's budget: the planner asks should_stop() every few iterations; it is how a
// wall-clock limit reaches the planner without the planner knowing any clock. The first
// path found is reported through on_first_path (for timing) when set.
struct PlanBudget {
  std::function<bool()> should_stop;
  std::function<void()> on_first_path;
};

// The largest iteration budget: a tree of up to 1e7 nodes, about 1 GB with its index.
inline constexpr std::size_t kMaxIterations = 10'000'000;

// A goal closer to the start than this horizontally is refused (kGoalInvalid): no leg to fly.
inline constexpr double kMinStartGoalDistanceM = 1.0;

PlanResult plan_path(const world::World& world, const Vec3& start_ned, const Vec3& goal_ned,
                     const PlannerParams& params, geometry::Rng& rng, const PlanBudget& budget = {});

// §III.D: drop waypoints that a direct edge can skip while every constraint still holds.
std::vector<Vec3> smooth_path(const world::World& world, const std::vector<Vec3>& waypoints,
                              const FlightConstraints& flight);

// Anytime mode's extra smoothing: moves interior waypoints towards their neighbours' midpoint
// while every rule still holds, then smooths again. Never lengthens the path.
std::vector<Vec3> tighten_path(const world::World& world, const std::vector<Vec3>& waypoints,
                               const FlightConstraints& flight);

double path_length_m(const std::vector<Vec3>& waypoints);

}  // namespace mavoid::planning
