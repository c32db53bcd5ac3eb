#pragma once
// summary.json of a flight made ready on the ground and flown: the flight's own summary
// (io::summary_json) and how its mission was made ready for the aircraft: the turn radius and
// clearance planned for against those asked, the tracking trial behind them, where the plan
// asks more than the aircraft can do, and the pop-ups, laser and reactive planner flown with.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mavoid/io/flight_records.hpp"
#include "mavoid/sim/simulation.hpp"
#include "mavoid/sim/tracking_trial.hpp"

namespace mavoid::ground {

struct FlightSetup {
  double wall_time_s = 0.0;                        // the flight's, on the caller's clock
  std::vector<std::string> plan_beyond_aircraft;   // ground::plan_beyond_aircraft
  planning::FlightConstraints flight;              // the mission's, as flown
  std::optional<double> turn_radius_asked_m;       // set when the plan was made for the aircraft
  std::optional<double> clearance_asked_m;
  sim::TrackingTrial trial;
  std::vector<sim::PopupBox> popups;               // in the true world, not on the map
};

// The keys of io::summary_json, then: wall_time_s, plan_beyond_aircraft, turn_radius_m,
// turn_radius_asked_m (null: given), clearance_m, clearance_asked_m, tracking_trial {flights,
// max_cross_track_m, max_altitude_error_m, needed_clearance_m}, max_navigation_error_m,
// airframe, popups [{id, center_ne_m, size_m, height_m}], laser (null without one) and
// reactive (null without a laser). Non-finite numbers are null.
nlohmann::json flight_summary_json(const sim::FlightResult& result, const io::FlightInfo& info, const sim::SimParams& aircraft,
                                   const FlightSetup& setup);

}  // namespace mavoid::ground
