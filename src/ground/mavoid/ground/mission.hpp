#pragma once
// A mission made ready for an aircraft before take-off: where it starts and ends, the
// altitude targets of a path given by hand, the checks a given path must pass, where the plan
// asks more than this aircraft can do, and the pop-up towers a scenario stands on its path.
// Pure: the caller prints the notes and decides what a refusal means.
#include <optional>
#include <string>
#include <vector>

#include "mavoid/io/scenario.hpp"
#include "mavoid/sim/simulation.hpp"
#include "mavoid/sim/tracking_trial.hpp"
#include "mavoid/world/city.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::ground {

// The start and goal a run plans between: the scenario's, else the generated city's corners
// (world::city_default_start/goal). error names what is missing when neither applies.
struct Endpoints {
  geometry::Vec3 start{geometry::Vec3::Zero()};
  geometry::Vec3 goal{geometry::Vec3::Zero()};
  std::string error;
};
Endpoints plan_endpoints(const io::Scenario& scenario, const std::optional<world::CityParams>& generator);

// A path given by hand, flown with these constraints; "0 = the start's" altitude or height is
// the first waypoint's, as the planner takes it from its start (planning::with_start_targets).
sim::Mission given_mission(const std::vector<geometry::Vec3>& waypoints, const planning::FlightConstraints& flight,
                           const world::Terrain& terrain);

// A given path against the planner's rules (planning::PathRules). cannot_fly: a turn, slope or
// leg the aircraft cannot fly, which is bad input. breaks_rules: the first rule it breaks in
// this world (an obstacle in the way, say), only a note: flying into one is how a collision is
// studied. Both empty when the path keeps every rule.
struct GivenPathCheck {
  std::string cannot_fly;
  std::string breaks_rules;
};
GivenPathCheck check_given_path(const world::World& world, const sim::Mission& mission);

// Where the mission asks more of the aircraft than it can do, one sentence each with the
// numbers: a turn radius tighter than it holds downwind, climbs or descents steeper than it
// holds at its airspeed (the path's own and the limits it was planned with), and a clearance
// below what its tracking trial says it needs.
std::vector<std::string> plan_beyond_aircraft(const sim::SimParams& aircraft, const sim::Mission& mission,
                                              const world::World& world, const sim::TrackingTrial& trial);

// The scenario's towers on the path, each centred at its fraction of the path's length.
std::vector<sim::PopupBox> popups_on_path(const std::vector<geometry::Vec3>& waypoints,
                                          const std::vector<io::Scenario::PopupOnPath>& towers);

}  // namespace mavoid::ground
