#pragma once
// The simulation loop (paper §II and §VI.A): a deterministic fixed-step loop that samples the
// sensors from the true state, runs the autopilot on the readings, steps the wind and the
// aircraft model, and watches for collisions with the world and the clearance to it. No
// clocks, files or threads here: running in real time is the caller's pacing of step().
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mavoid/planning/constraints.hpp"
#include "mavoid/aircraft/airframe.hpp"
#include "mavoid/aircraft/rigid_body.hpp"
#include "mavoid/flight/autopilot.hpp"
#include "mavoid/aircraft/guidance_model.hpp"
#include "mavoid/aircraft/laser.hpp"
#include "mavoid/aircraft/model.hpp"
#include "mavoid/aircraft/sensors.hpp"
#include "mavoid/aircraft/wind.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::sim {

using geometry::Vec2;
using geometry::Vec3;

// What to fly: waypoints (NED) with the constraints they were planned under (turn radius,
// kappa, altitude mode and target). The aircraft starts at the first waypoint heading along
// the first leg unless start_heading_rad in flight is set.
struct Mission {
  std::vector<Vec3> waypoints;
  planning::FlightConstraints flight;
};

// What "the aircraft held the plan" means, for the tracking verdict. The planner kept
// clearance_m round every leg and corner, sideways and vertically, so an error beyond it is where
// the plan's margin no longer covers the flight; unset bounds take that clearance (at least
// kMinTrackingBoundM, so that a zero-clearance plan still has a bound that can be met).
struct TrackingBounds {
  std::optional<double> cross_track_m;   // horizontal, from the kappa-trajectory, outside avoidances
  std::optional<double> altitude_m;      // from the commanded altitude, the whole flight
  double airspeed_fraction = 0.25;       // |airspeed - commanded| at most this fraction of it
};
inline constexpr double kMinTrackingBoundM = 2.0;

struct SimParams {
  double dt_s = 0.01;                 // 100 Hz
  double max_time_s = 0.0;            // 0: three times the path at the slowest groundspeed, plus 60 s
  double telemetry_period_s = 0.1;    // one telemetry row every this many seconds (0: every step)
  double clearance_period_s = 0.1;    // clearance to the world sampled this often
  double clearance_search_m = 100.0;  // clearance beyond this reports this
  bool stop_on_collision = true;
  // true: the flight ends past the mission's last waypoint (`mavoid fly`). false: it runs on
  // live, the aircraft circling after the last waypoint and taking commands between steps,
  // until a collision or max_time_s (0: no end).
  bool end_with_mission = true;
  // false: the flight's telemetry, events, laser shots and decisions go to the observers only
  // (FlightObserver) and FlightResult keeps the summary alone, so that a live run's memory
  // does not grow with its length.
  bool keep_records = true;
  std::uint64_t seed = 1;
  aircraft::ModelKind model = aircraft::ModelKind::kSixDof;
  aircraft::Airframe airframe = aircraft::aerosonde_airframe();  // or builtin_airframe("ultrastick25e"), ...
  aircraft::GuidanceParams guidance;
  aircraft::WindParams wind;
  aircraft::SensorParams sensors;
  flight::AutopilotParams autopilot;
  // The flight computer's loop gains, as a real one takes them: given (designed elsewhere, say
  // for a nominal airframe while another is flown), or, when empty, designed by the ground's
  // tool for the model flown (tuning::design_gains_for, tuning::design_gains).
  std::optional<flight::AutopilotGains> gains;
  // The laser ranger and the aircraft's reactive planner (paper §IV); off unless enabled. The
  // scan's laser range and gimbal limits are the laser's. reactive.avoidance.turn_radius_m of 0
  // takes the mission's turn radius.
  bool laser_enabled = false;
  aircraft::LaserParams laser;
  flight::ReactiveParams reactive;
  TrackingBounds tracking;
};

std::string validate(const SimParams& p);

// The steepest climb and descent the aircraft flown by these parameters holds at this airspeed:
// the 6-DOF airframe's with its pitch within the autopilot's limit (aircraft::climb_envelope),
// the guidance model's from its rate limits. why: set when the airframe cannot fly level there.
aircraft::ClimbEnvelope climb_limits(const SimParams& p, double airspeed_mps);

struct TelemetrySample {
  double t_s = 0.0;
  Vec3 position_ned_m{Vec3::Zero()};
  double airspeed_mps = 0.0, groundspeed_mps = 0.0, course_rad = 0.0, heading_rad = 0.0;
  double roll_rad = 0.0, pitch_rad = 0.0, climb_rate_mps = 0.0, throttle = 0.0;
  double cross_track_m = 0.0;         // true horizontal distance from the piece being flown
  double altitude_cmd_m = 0.0;
  double course_cmd_rad = 0.0, roll_cmd_rad = 0.0;
  std::size_t active_waypoint = 0;
  flight::PathKind path_kind = flight::PathKind::kLine;
  double clearance_m = 0.0;           // last sampled distance to the nearest obstacle
  double terrain_height_m = 0.0;      // ground altitude under the aircraft
  Vec3 wind_ned_mps{Vec3::Zero()};
  bool avoiding = false;              // on the reactive planner's path round a pop-up
  double alpha_rad = 0.0, beta_rad = 0.0;  // angle of attack and sideslip (0 for the guidance model)
  double elevator_rad = 0.0, aileron_rad = 0.0, rudder_rad = 0.0;  // surfaces commanded
};

enum class EventKind {
  kStart, kWaypointSwitch, kPieceSwitch, kCollision, kFinished, kTimeout,
  kLaserShot,   // record: index into FlightResult::laser
  kAvoidance,   // record: index into FlightResult::decisions
  // The flight leaving what was planned (FlightSummary's envelope figures): each is reported
  // twice, once it has lasted long enough to count and when it ends.
  kStall,           // angle of attack beyond the airframe's stall (6-DOF), for 0.2 s or more
  kSaturation,      // a control surface at its limit for 1 s or more (6-DOF)
  kAltitudeError,   // altitude off the command by more than the tracking bound for 1 s or more
};
const char* to_string(EventKind kind);

inline constexpr std::size_t kNoRecord = static_cast<std::size_t>(-1);
// The most steps a flight may ask for (max_time_s / dt_s): about two minutes of 6-DOF stepping
// on one core. A flight that would need more is refused at init, before it runs for hours.
inline constexpr double kMaxFlightSteps = 1e8;

struct Event {
  double t_s = 0.0;
  EventKind kind = EventKind::kStart;
  Vec3 position_ned_m{Vec3::Zero()};
  std::size_t waypoint = 0;   // the waypoint flown towards after the event
  std::string detail;         // human-readable: which piece, which obstacle, ...
  std::size_t record = kNoRecord;
};

// One laser shot: where the beam went (truth) and what the aircraft made of it.
struct LaserRecord {
  double t_s = 0.0;
  Vec3 origin_ned_m{Vec3::Zero()};
  Vec3 end_ned_m{Vec3::Zero()};       // the return, or the beam's end at the range limit
  bool hit = false;
  bool dropout = false;
  bool dimension_scan = false;        // else the trajectory scan aimed it (or the probe)
  bool probe = false;                 // the elevation probe aimed it (ReactiveGuidance)
  flight::ReturnKind seen_as = flight::ReturnKind::kMiss;
};

// A reactive decision that changed the path, with what the planner saw: the obstacle points it
// was given and every triangle side it weighed (AvoidanceSide::point indexes points).
struct DecisionRecord {
  flight::ReactiveDecision decision;
  std::vector<Vec2> points;
  std::vector<reactive::AvoidanceSide> sides;
  // A replan in flight (kReplan, or a decision that tried one): the mission before and after
  // (after is empty when none was found) and the prisms planned round.
  std::vector<Vec3> mission_before, mission_after;
  std::vector<world::Building> replan_obstacles;
};

struct Collision {
  double t_s = 0.0;
  Vec3 position_ned_m{Vec3::Zero()};
  std::string obstacle;  // "building 12" or "terrain"
};

struct FlightSummary {
  bool completed = false;           // flew past the last waypoint
  bool collided = false;
  std::optional<Collision> collision;
  double min_clearance_m = 0.0;     // over the sampled clearances
  double min_clearance_t_s = 0.0;
  Vec3 min_clearance_position_ned_m{Vec3::Zero()};
  double max_cross_track_m = 0.0;   // from the kappa-trajectory pieces, over the whole flight
  double rms_cross_track_m = 0.0;
  double max_navigation_error_m = 0.0;  // horizontal, the autopilot's estimate against the truth
  // The reactive planner (cross-track figures above leave out the time spent avoiding).
  std::size_t avoidances = 0;       // times the aircraft left the mission for a pop-up
  std::size_t resumes = 0;          // and came back to it
  std::size_t untrackable = 0;      // avoidances begun on a side step 5 said cannot be tracked in time
  std::size_t untrackable_switches = 0;  // switches, while avoiding, onto such a side
  std::size_t blocked = 0;          // decisions that found no side to fly
  std::size_t replans = 0;          // new missions planned in flight round the obstacles found
  std::size_t replans_failed = 0;   // replans run that found none
  std::size_t escapes = 0;          // the last resort taken: no side clear of the map, no replan
  std::size_t climbs = 0;           // ... as a climb over the map's buildings onto a side clear of them,
                                    // or over a pop-up on the mission path:
  std::size_t climbs_over_popups = 0;
  std::size_t probe_shots = 0;      // laser shots spent on the elevation probe
  double max_avoidance_offset_m = 0.0;  // farthest from the mission's trajectory while avoiding
  // The map's horizontal bounds are a user's geofence: how far outside them the aircraft flew
  // (0: never), and how far the replans in flight were allowed beyond them (the reactive
  // replan's bounds_margin_m). Beyond the margin it flew where nothing planned it to.
  double max_outside_bounds_m = 0.0;
  double bounds_margin_m = 0.0;
  double time_avoiding_s = 0.0;
  std::size_t laser_shots = 0;
  std::size_t obstacle_returns = 0; // returns the aircraft took for unmapped obstacles
  double flight_time_s = 0.0;
  double distance_flown_m = 0.0;
  std::size_t waypoints_reached = 0;
  std::string end_reason;           // "finished", "collision", "timeout"
  // How well the aircraft held the plan (true state against the autopilot's commands).
  // max_cross_track_m without the rejoins after avoidances: from a resume until the aircraft is
  // first back within the cross-track bound, it is returning to the plan on purpose (for as long
  // as flying ten turn radii takes, at least 20 s; beyond that the error counts again).
  double max_cross_track_tracking_m = 0.0;
  double max_altitude_error_m = 0.0;   // |altitude - commanded altitude|
  double max_airspeed_error_mps = 0.0; // |airspeed - commanded airspeed|
  double min_airspeed_mps = 0.0;
  // The tracking verdict: held when every error above stayed within SimParams::tracking's
  // bounds (and, for the 6-DOF model, the airspeed never fell below the airframe's minimum);
  // otherwise `tracking_exceeded` names each bound broken, with the worst value and when.
  bool tracking_held = true;
  std::vector<std::string> tracking_exceeded;
  // The flight leaving what was planned, episode by episode (see EventKind::kStall ...).
  std::size_t stalls = 0;
  double stall_time_s = 0.0;
  double max_alpha_rad = 0.0;           // largest |angle of attack| (6-DOF; 0 for the guidance model)
  std::size_t saturations = 0;
  double saturation_time_s = 0.0;
  std::size_t altitude_excursions = 0;
  double altitude_excursion_time_s = 0.0;
  double cross_track_bound_m = 0.0, altitude_bound_m = 0.0, airspeed_bound_mps = 0.0;  // the bounds used
};

enum class SimStatus { kOk, kBadInput, kTrimFailed };
const char* to_string(SimStatus status);  // "ok", "bad-input", "trim-failed"

struct FlightResult {
  SimStatus status = SimStatus::kOk;
  std::string message;
  std::vector<TelemetrySample> telemetry;
  std::vector<Event> events;
  FlightSummary summary;
  std::vector<planning::FlownPiece> planned_trajectory;  // the kappa-trajectory of the mission
  std::vector<LaserRecord> laser;
  std::vector<DecisionRecord> decisions;
};

// A pop-up obstacle (paper §IV): a box the simulator knows and the map does not, centred at
// center_ne_m, height_m above the ground at its centre, standing on the lowest ground under it.
struct PopupBox {
  Vec2 center_ne_m{Vec2::Zero()};
  double width_n_m = 20.0, width_e_m = 20.0, height_m = 50.0;
  std::string id;  // "popup 1", "popup 2", ... when empty
};
// What the simulation tells whoever subscribes, as it happens: the telemetry writer, the
// event log, a MAVLink endpoint. Each call is made between two steps, on the thread that steps.
struct StepView {
  const aircraft::AircraftState& truth;        // after the step
  const vehicle::SensorReadings& readings;     // what the flight computer read in the step
  const vehicle::ActuatorCommands& commands;   // what it sent
  const flight::AutopilotStatus& status;       // what it reports
  const flight::NavigationEstimate& estimate;  // what it believes
};
class FlightObserver {
 public:
  virtual ~FlightObserver() = default;
  virtual void on_step(const StepView& /*view*/) {}
  virtual void on_telemetry(const TelemetrySample& /*row*/) {}  // every SimParams::telemetry_period_s
  virtual void on_event(const Event& /*event*/) {}
  virtual void on_laser(const LaserRecord& /*shot*/) {}         // with what the aircraft made of it
  virtual void on_decision(const DecisionRecord& /*decision*/) {}
};

// The records a FlightResult keeps (telemetry, events, laser shots, decisions), kept by an
// observer like any other: the simulation subscribes its own first when SimParams::keep_records.
class FlightRecorder final : public FlightObserver {
 public:
  explicit FlightRecorder(FlightResult& result) : result_(result) {}
  void on_telemetry(const TelemetrySample& row) override { result_.telemetry.push_back(row); }
  void on_event(const Event& event) override { result_.events.push_back(event); }
  void on_laser(const LaserRecord& shot) override { result_.laser.push_back(shot); }
  void on_decision(const DecisionRecord& decision) override { result_.decisions.push_back(decision); }

 private:
  FlightResult& result_;
};

class Simulation {
 public:
  // world is the truth the simulator knows (the aircraft's code never sees it). map is the a
  // priori world the mission was planned in, which the aircraft carries: laser returns from
  // it are known obstacles. Null: the truth is the map (nothing pops up).
  Simulation(const world::World& world, Mission mission, SimParams params, const world::World* map = nullptr);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  // Trims and places the aircraft; empty string or the reason it cannot start.
  std::string init();
  // One fixed step; false once the flight has ended (finished, collision, timeout).
  bool step();
  [[nodiscard]] bool done() const { return done_; }
  // Ends a flight that is still going (a live run stopped by its operator or its wall-clock
  // bound) as a timeout would: the summary is made final, its end_reason is `reason`.
  void stop(const std::string& reason = "stopped");
  [[nodiscard]] double time_s() const;
  // The simulated time the flight may take at most (valid after init).
  [[nodiscard]] double max_time_s() const { return max_time_s_; }
  [[nodiscard]] const aircraft::AircraftState& truth() const;
  [[nodiscard]] const flight::Autopilot& autopilot() const { return *autopilot_; }
  // The flight computer, to command between steps as a ground station does over its link
  // (load_mission, set_mode, pause, ...; valid after init). The simulation follows what it is
  // told: a new mission's pieces, its mode.
  [[nodiscard]] flight::Autopilot& flight_computer() { return *autopilot_; }
  // Puts a pop-up obstacle into the true world between steps (the aircraft's map does not
  // hold it): the laser sees it and the aircraft may hit it from the next step. An empty id
  // becomes "popup N put in flight". Empty, or why the box was refused.
  std::string add_popup(PopupBox box);
  [[nodiscard]] const FlightResult& result() const { return result_; }
  // Moves the result out once done (the summary is final then).
  FlightResult take_result();
  // Observers are told of what happens from then on: subscribed before init, of the start's
  // event and first telemetry row too. Not owned; each must outlive its subscription. Not to
  // be called from within an observer's callback. An event's `record` indexes
  // FlightResult::laser or decisions once the step is over: FlightResult's own recorder is told
  // first, so a decision is kept before its event is told, a laser shot only later in the step.
  void subscribe(FlightObserver* observer);
  void unsubscribe(FlightObserver* observer);

 private:
  void record_telemetry(const aircraft::AircraftState& s);
  void finish(const std::string& reason, EventKind kind);
  void record_reactive(const aircraft::AircraftState& s, LaserRecord* shot);
  void emit(Event event);
  std::vector<FlightObserver*> observers_;
  std::optional<FlightRecorder> recorder_;  // first of observers_ when keep_records
  double last_telemetry_t_s_ = -1.0;
  const world::World* truth_;                       // the caller's world, or the one below
  std::optional<world::World> truth_with_popups_;   // with the pop-ups put in flight
  std::size_t popups_added_ = 0;
  const world::World* map_;
  Mission mission_;
  SimParams params_;
  std::unique_ptr<aircraft::AircraftModel> model_;
  std::unique_ptr<flight::Autopilot> autopilot_;
  std::unique_ptr<aircraft::WindModel> wind_;
  std::unique_ptr<aircraft::SensorSuite> sensors_;
  std::unique_ptr<aircraft::LaserRanger> laser_;
  std::uint32_t laser_shots_ = 0;
  std::uint32_t decisions_seen_ = 0;
  FlightResult result_;
  bool done_ = false;
  std::uint64_t steps_ = 0;
  double max_time_s_ = 0.0;
  double max_altitude_error_t_s_ = 0.0, max_airspeed_error_t_s_ = 0.0, min_airspeed_t_s_ = 0.0;
  // An episode of stall, saturation or altitude error: when it began, how bad it got.
  // Gaps shorter than kEpisodeGapS do not end it (a surface chattering at its limit is one
  // saturation, not many too short to count).
  struct Episode {
    bool on = false;
    bool counted = false;  // lasted long enough, its first event sent
    double start_t_s = 0.0;
    double last_on_t_s = 0.0;
    double worst = 0.0;
    std::string what;
  };
  Episode stall_, saturation_, altitude_excursion_;
  // closing: the flight ends, so an open episode ends now; count_short: and counts however
  // short it was (a collision ended the flight).
  void track_episode(Episode& e, bool now, double value, const std::string& what, EventKind kind, double min_duration_s,
                     const aircraft::AircraftState& s, bool closing = false, bool count_short = false);
  void track_envelope(const aircraft::AircraftState& s, double altitude_error_m);
  bool rejoining_ = false;  // resumed after an avoidance, not yet back within the cross-track bound
  double rejoin_started_t_s_ = 0.0, rejoin_budget_s_ = 20.0, max_cross_track_t_s_ = 0.0;
  void judge_tracking();
  double next_telemetry_s_ = 0.0, next_clearance_s_ = 0.0;
  double last_clearance_m_ = 0.0;
  double cross_track_sq_sum_ = 0.0;
  std::uint64_t cross_track_count_ = 0;
  std::size_t last_piece_ = 0;
  std::uint32_t mission_version_ = 0;
  std::vector<Vec3> flown_waypoints_;  // the mission the autopilot flies now (replans change it)
  Vec3 last_position_{Vec3::Zero()};
  vehicle::ActuatorCommands last_commands_;
};

// Runs a whole flight.
FlightResult fly(const world::World& world, const Mission& mission, const SimParams& params,
                 const world::World* map = nullptr);

// Empty, or what is wrong with popups[index] ("popups[1].width_n_m = -3 is out of range ...").
std::string validate(const std::vector<PopupBox>& popups);

// The horizontal point at this fraction (0..1) of the waypoint path's horizontal length: where
// a pop-up "on the path" stands (popups_on_path).
Vec2 point_along(const std::vector<Vec3>& waypoints, double fraction);

// The truth for a flight with pop-ups: the map's terrain and buildings plus the pop-ups.
world::World with_popups(const world::World& map, const std::vector<PopupBox>& popups);

}  // namespace mavoid::sim
