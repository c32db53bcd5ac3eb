#pragma once
// OMPL 1.5.2 baselines for the a priori planner benchmark (issue "A priori planner", paper
// §VI.B): RRT on a Dubins space and RRT / RRTConnect on the plane, all judged by World's exact
// obstruction tests at constant altitude. The header keeps OMPL out of the benchmark driver.
#include <cstdint>
#include <string>
#include <vector>

#include "mavoid/world/world.hpp"

namespace mavoid::bench {

enum class OmplPlanner {
  kDubinsRrt,       // ompl::geometric::RRT on ompl::base::DubinsStateSpace(turn radius)
  kPlaneRrt,        // RRT on RealVectorStateSpace(2): no turn limit
  kPlaneRrtConnect  // RRTConnect on RealVectorStateSpace(2)
};
const char* to_string(OmplPlanner planner);

struct OmplParams {
  double turn_radius_m = 50.0;   // paper §VI.B
  double altitude_m = 50.0;
  double clearance_m = 5.0;      // = planning::FlightConstraints::clearance_m
  double range_m = 100.0;        // = our step_m default (two turn radii)
  double goal_bias = 0.05;       // = our PlannerParams::goal_bias
  double time_limit_s = 1.0;
  double goal_threshold_m = 1.0; // horizontal distance to the goal point; heading is free
  double start_heading_rad = 0.0;  // Dubins only: heading at the start, from north to east
  // The validator rejects unchecked a motion whose end points lie further apart than this: a
  // backstop only, since the planners' range keeps motions to range_m. (Debian's 1.5.2
  // dubins() aborts on long straight pieces, so distances and motions use our own Dubins
  // solver, checked against OMPL's at start-up; see ompl_baselines.cpp.)
  double max_motion_m = 1000.0;
};

struct OmplResult {
  bool solved = false;        // exact solution within the time limit
  bool verified = false;      // the returned path passed the independent re-check
  double time_s = 0.0;        // wall clock around solve()
  std::size_t states = 0;     // states in the returned path
  double length_m = 0.0;      // path length in the space's metric (Dubins length on SE2)
  std::string verify_message; // why verification failed
  // Validator statistics over this run.
  std::uint64_t motions_checked = 0;
  std::uint64_t motions_too_long = 0;
  std::vector<geometry::Vec2> path;  // (north, east) of the returned states
};

// Plans from start to goal (north, east) in world at params.altitude_m. seed fixes the
// planner's, the sampler's and the goal sampler's random streams.
OmplResult run_ompl(const world::World& world, const geometry::Vec2& start, const geometry::Vec2& goal,
                    OmplPlanner planner, const OmplParams& params, std::uint32_t seed);

// Silences OMPL's console output (its "Created N states" lines would swamp the progress).
void quiet_ompl();

}  // namespace mavoid::bench
