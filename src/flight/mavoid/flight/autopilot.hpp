#pragma once
// The autopilot: successive loop closure after Beard and McLain, "Small Unmanned Aircraft"
// ch. 6 (roll, course, pitch, altitude and airspeed loops with saturation limits), the
// vector-field path follower of ch. 10 (Nelson, Barber, McLain and Beard, "Vector field path
// following for miniature air vehicles", IEEE T-RO 23(3), 2007), and the path manager that flies
// the kappa-trajectory corners of paper §III.C with half-plane switching. It reads only
// SensorReadings through its navigation filter: it does not know whether it flies in simulation.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mavoid/planning/flight_constraints.hpp"
#include "mavoid/reactive/point_memory.hpp"
#include "mavoid/reactive/scan_scheduler.hpp"
#include "mavoid/flight/navigation.hpp"
#include "mavoid/flight/path_follower.hpp"
#include "mavoid/flight/path_manager.hpp"
#include "mavoid/flight/reactive_guidance.hpp"
#include "mavoid/vehicle/commands.hpp"
#include "mavoid/geometry/vec.hpp"

namespace mavoid::flight {

using vehicle::ActuatorCommands;
using vehicle::ControlSurfaces;

// What a user tunes. Loop gains are designed from these and the airframe by a tool on the ground
// (tuning::design_gains); the flight software takes the gains as parameters.
struct AutopilotParams {
  double airspeed_mps = 20.0;
  double roll_limit_rad = geometry::deg_to_rad(55.0);
  double pitch_limit_rad = geometry::deg_to_rad(20.0);
  double roll_error_max_rad = geometry::deg_to_rad(30.0);   // e_phi^max (§6.3.1)
  double roll_damping = 0.9;                                           // zeta_phi
  double course_bandwidth_separation = 8.0;                            // W_chi (§6.3.2)
  double course_damping = 1.0;
  // e_theta^max (§6.4.1). The book's example takes 10 deg; 8 (a stiffer pitch loop) kept the
  // Aerosonde's altitude in the windy city campaign (p95 of the largest error per flight 3.2 m
  // to 2.4 m over 200 cities); with 5 or 6 one flight in 200 fell 25-32 m and hit a building.
  double pitch_error_max_rad = geometry::deg_to_rad(8.0);
  double pitch_damping = 0.7;
  double altitude_bandwidth_separation = 10.0;                         // W_h (§6.4.2)
  double altitude_damping = 1.0;
  // Climb-rate feedback in the altitude loop: pitch command per radian of flight-path error,
  // (commanded - estimated climb rate) / airspeed, the rate estimated from the GPS velocity.
  // A vertical gust w changes the angle of attack by w / V_a at once and the aircraft rises or
  // sinks with the air; the book's PI loop on the altitude error answers only once the error has
  // built up. The flight-path error is TECS's inner signal (Lambregts 1983). 0 is the book's loop.
  // Measured over 40 windy, gusty paper cities on the Aerosonde: 2 halved the median of the
  // largest altitude error per flight (docs/flight-simulation.md, "Holding the altitude").
  double climb_rate_feedback = 2.0;
  // Ceilings on the outer loops' natural frequencies, whatever W gives. Successive loop
  // closure puts each outer loop W below the loop inside it; on a small, light airframe the
  // inner loops are fast (the Ultra Stick 25e's pitch loop closes at 28 rad/s, the Aerosonde's
  // at 6.6), and W = 10 would put its altitude loop at 2.8 rad/s, where the barometer's
  // filtered noise (0.2 m) is 6 deg of pitch command: on a straight line its altitude then
  // wanders 2 m with 20 deg pitch swings and the roll reaches its limit; a course loop at
  // 2.1 rad/s overdrives the roll (docs/flight-simulation.md).
  double course_max_natural_freq_radps = 1.0;
  double altitude_max_natural_freq_radps = 1.0;
  double airspeed_natural_freq_radps = 1.0;                            // throttle loop (§6.4.4)
  // Yaw damper (airframes with a rudder): rudder from the washed-out yaw rate, with the gain
  // that raises the Dutch roll's damping ratio to this, when the airframe's own is below it
  // (Nelson's two-degree-of-freedom Dutch-roll approximation; MIL-F-8785C asks at least 0.19
  // of a small aircraft in precise manoeuvres). The Ultra Stick 25e's own is 0.14 and its
  // hard rolls built 20 deg of sideslip and spun it in; the Aerosonde's, 0.41, is left alone.
  double dutch_roll_damping_min = 0.4;
  // Stall protection: the nose-up elevator is limited to what trims the airframe at its stall
  // blending point alpha0 less this margin (the pitch-moment balance C_m0 + C_m_alpha alpha
  // + C_m_delta_e delta_e = 0). Without it the Ultra Stick 25e, whose full up-elevator trims at
  // 19 deg, past its 17 deg, was held stalled by the pitch loop in a steep turn's pull-out.
  double stall_margin_rad = geometry::deg_to_rad(3.0);
  double yaw_damper_washout_s = 1.0;
  double airspeed_damping = 1.0;
  // Pieces switch this many seconds of groundspeed before their end half-plane, so the bank
  // for the next piece is building as it begins (turn anticipation).
  double switch_lead_s = 0.3;
  // The bank a plan leaves unused at the downwind groundspeed (holdable_turn_radius_m): the
  // course loop overshoots the arc's bank by about this on entering a corner, and gusts need
  // some. Measured over 40 windy, gusty paper cities on the Aerosonde: plans for 5 deg below the
  // limit (58 m) saturated the roll in downwind turns and lost up to 5.5 m of altitude; for
  // 10 deg (69 m), 3.1 m (docs/flight-simulation.md, "Wind and the turn radius").
  double turn_bank_reserve_rad = geometry::deg_to_rad(10.0);
  PathFollowerParams follower;
};

std::string validate(const AutopilotParams& p);

// The tightest circle an aircraft at this airspeed can hold over the ground in a steady wind
// of this speed at this bank: downwind its groundspeed is airspeed + wind, and a coordinated
// turn's radius is groundspeed^2 / (g tan bank). Plans through a city must use a turn radius
// at least this (docs/flight-simulation.md, "Wind and the turn radius").
double turn_radius_needed_m(double airspeed_mps, double wind_speed_mps, double bank_rad);

// The gains of every loop: parameters of the flight software, designed before flight by
// tuning::design_gains from the airframe's transfer functions (6-DOF) or the guidance model's
// time constants.
struct AutopilotGains {
  double kp_roll = 0, kd_roll = 0, ki_roll = 0;
  double kp_course = 0, ki_course = 0;
  double kp_pitch = 0, kd_pitch = 0, pitch_dc_gain = 1;
  double kp_altitude = 0, ki_altitude = 0;
  double kd_altitude = 0;              // pitch per rad of flight-path error (AutopilotParams::climb_rate_feedback)
  double kp_throttle = 0, ki_throttle = 0;
  double k_yaw_damper = 0;             // rudder per rad/s of washed-out yaw rate (0: none)
  double rudder_limit_rad = 0;
  ControlSurfaces trim;                // feed-forward surfaces
  double trim_pitch_rad = 0.0;         // pitch of trimmed level flight (feed-forward)
  // Angle of attack per unit load factor at trim (C_L,trim / C_L,alpha): a bank of phi needs
  // (1/cos phi - 1) times this much more pitch to hold altitude (feed-forward).
  double alpha_per_load_rad = 0.0;
  double elevator_limit_rad = 0, aileron_limit_rad = 0;
  // The elevator range the pitch loop commands within: the airframe's limits, with the
  // nose-up side cut to the stall protection's (AutopilotParams::stall_margin_rad).
  double elevator_min_rad = 0, elevator_max_rad = 0;
};

// Empty, or the first gain that is not a finite number ("gains.<field> = value ..."); the
// limits must also be non-negative.
std::string validate(const AutopilotGains& gains);

// The flight computer's modes, as a ground station commands them (MAVLink's AUTO, LOITER and
// RTL; ArduPlane and PX4 fly the same three this way).
//  - kAuto: the mission, from the item flown towards. Paused (pause()), it circles where it was
//    paused until resume(), and the mission goes on from the same item.
//  - kLoiter: a circle at the mission's turn radius through where the mode was entered, at the
//    altitude commanded then, turning to the side whose circle is clear of the map.
//  - kReturn: home (set_home, or the first waypoint of the first mission loaded), straight when
//    that line is clear of the map, else planned round the map and the laser's points with the
//    in-flight replanner; then it circles over home.
// After a mission's last waypoint the aircraft circles round it, whatever the mode.
enum class FlightMode { kAuto, kLoiter, kReturn };
const char* to_string(FlightMode mode);

// What the autopilot reports each step, for telemetry and events.
struct AutopilotStatus {
  std::size_t leg = 0;             // index of the waypoint the aircraft flies towards
  PathKind path_kind = PathKind::kLine;
  int corner_piece = -1;           // -1 on a leg, else 0..2 within a corner's arcs
  bool finished = false;           // past the last waypoint
  double cross_track_m = 0.0;      // signed horizontal distance from the followed path
  double altitude_error_m = 0.0;   // commanded minus estimated altitude
  double course_cmd_rad = 0.0;
  double roll_cmd_rad = 0.0;
  double pitch_cmd_rad = 0.0;
  double altitude_cmd_m = 0.0;
  std::uint32_t switches = 0;      // count of path-manager transitions so far
  bool avoiding = false;           // flying round a pop-up obstacle (the reactive planner's path)
  // Counts the missions loaded: load_mission's and those the aircraft replanned in flight
  // (ReactiveGuidance, kReplan), whose waypoints mission_waypoints() then holds.
  std::uint32_t mission_version = 0;
  FlightMode mode = FlightMode::kAuto;
  bool paused = false;             // in kAuto, circling until resume()
  bool armed = false;              // the motor may run (disarmed: throttle 0)
  // The item of the mission as loaded that the aircraft flies towards (MAVLink's
  // MISSION_CURRENT): `leg` counts in the waypoints flown now, which begin where the aircraft
  // took up the mission (set_current_item, a mission loaded in flight).
  std::size_t mission_item = 0;
  std::size_t mission_items = 0;   // the mission as loaded, its waypoints
  bool circling = false;           // on a circle: loiter, pause, over home or past the last waypoint
  // The circle flown keeps the mission's clearance of the map and half the triangles' width of
  // the laser's stored hits.
  bool circle_clear = true;
  ReturnKind last_return = ReturnKind::kMiss;  // what the last fresh laser return was, to the aircraft
};

// The reactive planner's latest decision and what it was made from, as the flight computer
// reports it: the decision, the stored points it considered, the triangle sides weighed (an
// earlier decision's when this one ran no six steps), the last replan (the prisms it planned
// round, its waypoints and rejoin), and the counts so far. Valid until the next update() or
// enable_reactive().
struct DecisionReport {
  std::uint32_t decisions = 0;    // decisions made so far; the latest is `decision`
  std::uint32_t replans_run = 0;  // replans tried so far, found or not
  const ReactiveDecision& decision;
  const std::vector<Vec2>& points;
  const std::vector<reactive::AvoidanceSide>& sides;
  const ReplanResult& last_replan;
};

// The flight computer: the navigation filter, the loops, the path manager and follower and the
// reactive planner, behind one interface that a simulator, a MAVLink link and a test drive the
// same way: sensor readings in and actuator commands and the laser's aim out each step, and
// between steps typed commands (each returns an empty string when taken, else why it was
// refused, and changes nothing then) and a status.
class Autopilot {
 public:
  Autopilot(const AutopilotParams& params, const AutopilotGains& gains);
  // A waypoint mission (NED) flown with the planner's constraints: turn radius and kappa of
  // the corners, altitude mode and its target. Before flight the first waypoint is where the
  // aircraft starts, and legs run between consecutive waypoints. In flight (a mission already
  // loaded and the aircraft's position known) it replaces the mission: the first waypoint is
  // taken as the mission's start (as MAVLink's item 0, home) and the aircraft flies from where
  // it is, on its course, towards the second; the loops keep their states. Either way the mode
  // becomes kAuto, not paused.
  std::string load_mission(const std::vector<Vec3>& waypoints,
                           const planning::FlightConstraints& flight);
  // Flies from where the aircraft is towards item `item` (1 .. items - 1) of the mission as
  // loaded (MAVLink's MISSION_SET_CURRENT), in kAuto.
  std::string set_current_item(std::size_t item);
  std::string set_mode(FlightMode mode);
  std::string pause();   // kAuto only
  std::string resume();  // a paused kAuto
  std::string set_home(const Vec3& home_ned_m);
  // Arming is always taken; disarming only before the position is known (on the ground): a
  // flight computer does not stop the motor in the air.
  std::string arm(bool armed);
  // The a priori map the mission was planned in (may be null; must outlive the autopilot):
  // the circles of loiter and pause and the way home are checked against it.
  // enable_reactive sets it too.
  void set_map(const world::World* map) { map_ = map; }
  // What a ground station changes in flight through MAVLink's parameter protocol: the loop
  // gains and the commanded airspeed, each validated as at start; a refusal changes nothing.
  std::string set_gains(const AutopilotGains& gains);
  std::string set_airspeed(double airspeed_mps);
  [[nodiscard]] const AutopilotGains& gains() const { return g_; }
  [[nodiscard]] const AutopilotParams& params() const { return p_; }
  ActuatorCommands update(const SensorReadings& sensors, double dt_s);
  [[nodiscard]] const AutopilotStatus& status() const { return status_; }
  [[nodiscard]] const NavigationEstimate& estimate() const { return nav_.estimate(); }
  // The mission flown now: as loaded, or as replanned in flight; its kappa-trajectory, and the
  // piece of it flown (trajectory().size() once past the last waypoint).
  [[nodiscard]] const std::vector<Vec3>& mission_waypoints() const { return mission_waypoints_; }
  // The mission as loaded (its first waypoint the start, as MAVLink's home item), the
  // constraints it is flown with, and where kReturn goes (unset before a mission or set_home).
  [[nodiscard]] const std::vector<Vec3>& loaded_mission() const { return loaded_mission_; }
  [[nodiscard]] const planning::FlightConstraints& flight_constraints() const { return flight_; }
  [[nodiscard]] const std::optional<Vec3>& home() const { return home_ned_m_; }
  [[nodiscard]] const std::vector<ManagedPiece>& trajectory() const { return manager_.pieces(); }
  [[nodiscard]] std::size_t trajectory_piece() const { return manager_.index(); }

  // The reactive planner of paper §IV in the loop (ReactiveGuidance): after enable_reactive,
  // laser_aim() says where to point the beam for the next shot, update() stores each fresh
  // return and runs the avoidance decision, and an obstacle on the mission path is flown round
  // on the chosen triangle side before the mission resumes. map: the a priori world the mission
  // was planned in, whose obstacles are known (may be null). A triangle turn radius of 0 and a
  // negative map clearance in params are the mission's loaded now (load_mission first).
  void enable_reactive(const ReactiveParams& params, std::uint64_t seed, const world::World* map);
  [[nodiscard]] bool scanning() const { return reactive_.has_value(); }
  reactive::ScanAim laser_aim();
  [[nodiscard]] const reactive::PointMemory* points() const { return reactive_ ? &reactive_->memory() : nullptr; }
  // Empty without the reactive planner.
  [[nodiscard]] std::optional<DecisionReport> decision_report() const;

 private:
  AutopilotParams p_;
  AutopilotGains g_;
  Navigator nav_;
  PathManager manager_;
  PathFollower follower_;
  planning::FlightConstraints flight_;
  std::vector<Vec3> mission_waypoints_;
  AutopilotStatus status_;
  // The mission as loaded (status_.mission_item counts in it), and for each waypoint flown now
  // the loaded mission's item it is or leads to (mission_waypoints_ begins where the aircraft
  // took the mission up, and a replan adds waypoints of its own).
  std::vector<Vec3> loaded_mission_;
  std::vector<std::size_t> item_of_flown_;
  std::optional<Vec3> home_ned_m_;
  FollowPath circle_;                // while loitering or paused
  double circle_altitude_m_ = 0.0;
  const world::World* map_ = nullptr;
  [[nodiscard]] bool on_commanded_circle() const {
    return status_.mode == FlightMode::kLoiter || (status_.mode == FlightMode::kAuto && status_.paused);
  }
  // The circle at the turn radius through the aircraft's position, on its course, turning to
  // the side clear of the map and of the laser's stored hits (right when both are); clear false
  // when neither is: loiter and pause are refused then, rather than flown into a wall.
  struct CircleChoice {
    FollowPath circle;
    bool clear = false;
    double altitude_m = 0.0;
  };
  [[nodiscard]] CircleChoice choose_circle() const;
  void start_circle(const CircleChoice& choice);
  [[nodiscard]] std::string no_clear_circle() const;
  // Flies waypoints[first_item..] of the loaded mission from where the aircraft is.
  std::string fly_mission_from(std::size_t first_item);
  // Flies waypoints (whose first is replaced by the aircraft's position) from here on its
  // course: straight onto the second when the path manager can and the map allows, else
  // planned round the map (Replanner; over open ground without a map). items: the loaded
  // mission's item of each waypoint. In `mode`, not paused; nothing changes when it fails.
  std::string take_up(std::vector<Vec3> waypoints, std::vector<std::size_t> items,
                      const planning::FlightConstraints& flight, FlightMode mode);
  // integrator states
  double course_integral_ = 0, altitude_integral_ = 0, throttle_integral_ = 0;
  // The reactive planner's climb over the map's buildings, as a ramp the altitude hold can
  // follow: its command now (NaN: none), up to the climb and back down to the mission's.
  double climb_ramp_m_ = std::numeric_limits<double>::quiet_NaN();
  double yaw_rate_lowpass_ = 0;  // the yaw damper's washout state
  std::optional<ReactiveGuidance> reactive_;
  [[nodiscard]] reactive::AircraftPose pose() const;
  // Flies a mission replanned in flight from where the aircraft is, on its course; the loops'
  // states are kept. False (and the mission unchanged) when it cannot be loaded.
  bool replace_mission(const std::vector<Vec3>& waypoints, std::size_t rejoin_waypoint, double course_rad);
  [[nodiscard]] bool in_flight() const { return nav_.estimate().initialised && !manager_.pieces().empty(); }
  [[nodiscard]] double desired_course_for_avoidance(const FollowCommand& fc, const Vec2& position_ne_m,
                                                    const NavigationEstimate& e) const;
};

}  // namespace mavoid::flight
