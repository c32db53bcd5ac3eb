#pragma once
// How closely this aircraft holds a plan, measured by flying it: before a mission is planned,
// the aircraft flies a few trial courses with the mission's turn radius, kappa and altitude, in
// the same wind, gusts and sensors, over open flat ground, and the largest cross-track and
// altitude errors they show give the clearance a plan needs (issue: a plan's clearance must
// cover the tracking errors the aircraft is measured to have). The course is a figure of eight
// of 90 deg corners, four right and four left, so each leg meets the wind from another side.
// Pure: deterministic by the flights' seed; no threads, clocks or files.
#include <cstdint>
#include <string>

#include "mavoid/sim/simulation.hpp"

namespace mavoid::sim {

struct TrackingTrialParams {
  std::size_t flights = 3;          // trial courses, each with its own noise and gusts
  // The course's length: the mission's, as the GPS's drift grows with the time flown. Its nine
  // legs are each at least three turn radii, so a corner's arcs fit between them.
  double course_m = 2000.0;
  // The clearance needed is this factor times the largest error seen, rounded up to 0.5 m:
  // a few trials see less than the worst of many missions. Over the windy city campaign (396
  // flights) a flight's largest error was a median 0.64 of its trial's and beyond 1.3 times it
  // in 25 (p95 1.35, worst 2.1); with the asked 5 m as the floor, 7 strayed beyond their
  // clearance.
  double margin = 1.3;
};

std::string validate(const TrackingTrialParams& p);

// Before a plan exists its length is not known: a planned path is about this much longer than
// the straight line from start to goal (over 40 paper cities planned at 69 m: median 1.32,
// 1.07 to 1.82), so a trial's course is this times that line.
inline constexpr double kPathPerStraightLine = 1.3;

struct TrackingTrial {
  SimStatus status = SimStatus::kOk;
  std::string message;
  std::size_t flights = 0;
  double max_cross_track_m = 0.0;    // over every trial, true state against the trajectory
  double max_altitude_error_m = 0.0; // against the commanded altitude
  double needed_clearance_m = 0.0;   // margin x the larger of the two, rounded up to 0.5 m
};

// The trial courses flown with this aircraft (sim: model, airframe, autopilot, wind, gusts,
// sensors; its seed seeds the trials) under these constraints (turn radius, kappa, altitude or
// height above ground). The laser and the reactive planner stay off.
TrackingTrial fly_tracking_trial(const SimParams& sim, const planning::FlightConstraints& flight,
                                 const TrackingTrialParams& p = {});

// The constraints to plan with for the aircraft that flies them, as `mavoid fly` and the city
// campaign plan: at least the turn radius it holds downwind in the steady wind
// (tuning::holdable_turn_radius_m, rounded up to the metre), and at least the clearance its
// tracking trial needs, unless keep_asked. The trial flies the raised radius on a course
// kPathPerStraightLine times straight_line_m long (at least 500 m); an altitude or height
// target of 0 (the start's, to the planner) is flown at start_altitude_m or
// start_height_agl_m. A trial needing more than kLargestTrialClearanceM says the aircraft does
// not hold a plan at all in these conditions (a 30 m/s updraft carries it away): no clearance
// helps, and the asked one is kept.
inline constexpr double kLargestTrialClearanceM = 20.0;

struct AircraftPlanning {
  SimStatus status = SimStatus::kOk;   // kBadInput: the trial could not fly (message says why)
  std::string message;
  planning::FlightConstraints flight;  // to plan with
  bool holds_no_turn = false;          // the holdable radius is infinite (the asked one is kept)
  double holdable_turn_radius_m = 0.0;
  bool radius_raised = false, clearance_raised = false;
  TrackingTrial trial;
};

AircraftPlanning plan_for_aircraft(const SimParams& sim, const planning::FlightConstraints& asked, double straight_line_m,
                                   double start_altitude_m, double start_height_agl_m, bool keep_asked);

}  // namespace mavoid::sim
