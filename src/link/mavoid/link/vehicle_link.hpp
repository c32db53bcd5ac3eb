#pragma once
// The simulated aircraft as a MAVLink vehicle (§II: the Virtual Cockpit talks to the simulator
// and to the autopilot through one identical interface). A FlightObserver of the Simulation:
// it streams what the flight computer reports (its estimate, not the truth), each laser shot,
// each reactive decision and the events, and it turns what a ground station sends (missions,
// commands, modes, a pop-up for the simulated world) into the flight computer's commands.
// Pure: frames in, frames out, the wall clock given as now_s; the sockets are the caller's.
//
// Missions as MAVLink sees them: the items are the loaded mission's waypoints after its first,
// which is the start (home before flight, where the aircraft was when a mission was taken up
// in flight); item k is waypoint k + 1. An uploaded mission is flown from where the aircraft
// is, towards item 0, with the constraints (turn radius, altitude mode) of the mission loaded.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mavoid/link/messages.hpp"
#include "mavoid/link/mission_protocol.hpp"
#include "mavoid/sim/simulation.hpp"
#include "mavoid/world/geodetic.hpp"

namespace mavoid::link {

struct VehicleLinkParams {
  std::uint8_t system_id = 1;
  std::uint8_t component_id = 1;  // MAV_COMP_ID_AUTOPILOT1
  // Stream periods in wall-clock seconds, as a radio's bandwidth is, whatever the simulation's
  // speed. SET_MESSAGE_INTERVAL changes them in flight.
  double heartbeat_period_s = 1.0;   // HEARTBEAT and MAVOID_VEHICLE
  double position_period_s = 0.1;    // GLOBAL_POSITION_INT and ATTITUDE, 10 Hz
  double hud_period_s = 0.25;        // VFR_HUD
  double gps_period_s = 0.5;         // GPS_RAW_INT
  double status_period_s = 1.0;      // SYS_STATUS and MISSION_CURRENT
  double home_period_s = 5.0;        // HOME_POSITION
  double laser_range_m = 200.0;      // DISTANCE_SENSOR's max_distance
  // The ground's height under home above the local origin: HOME_POSITION stands on it, and
  // relative altitudes (GLOBAL_POSITION_INT's, mission items' in GLOBAL_RELATIVE_ALT frames)
  // count from it, as an autopilot's count from where it was switched on. The flight
  // computer's own home (where kReturn goes) is in the air above it.
  double home_ground_m = 0.0;
  bool simulated = true;             // MAVOID_VEHICLE says so; MAV_CMD_MAVOID_ADD_POPUP works
  MissionProtocolParams mission;
  // Frames waiting for the caller: beyond this the newest are dropped and counted, so a
  // caller that stops sending does not grow memory without bound.
  std::size_t max_queued_frames = 4096;
};
// Empty, or which field is out of its range.
std::string validate(const VehicleLinkParams& params);

// The flight computer's parameters as the parameter protocol names them (16 characters at
// most): the loop gains and the commanded airspeed can be set in flight; the rest are read only.
struct ParamInfo {
  const char* name;
  bool settable;
  const char* what;
};
const std::vector<ParamInfo>& vehicle_params();

struct VehicleLinkCounts {
  std::uint64_t frames_in = 0;
  std::uint64_t frames_for_others = 0;  // addressed to another system: ignored
  std::uint64_t commands = 0;
  std::uint64_t commands_refused = 0;   // answered other than MAV_RESULT_ACCEPTED
  std::uint64_t missions_loaded = 0;
  std::uint64_t missions_refused = 0;
  std::uint64_t frames_out = 0;
  std::uint64_t frames_dropped = 0;     // the queue was full
};

class VehicleLink final : public sim::FlightObserver {
 public:
  // sim: initialised, outliving the link, which subscribes to it (and unsubscribes when
  // destroyed). frame: the world's local frame, for positions as latitude and longitude.
  VehicleLink(sim::Simulation& sim, const world::LocalFrame& frame, const VehicleLinkParams& params);
  ~VehicleLink() override;
  VehicleLink(const VehicleLink&) = delete;
  VehicleLink& operator=(const VehicleLink&) = delete;

  // A frame from the ground: acted on, the answers queued. Not to be called inside a step.
  void receive(const Frame& frame, double now_s);
  // The streams due by now_s and the mission protocol's timeouts; call between steps.
  void tick(double now_s);
  // Frames to send, oldest first: the caller sends them and clears the vector.
  [[nodiscard]] std::vector<EncodedFrame>& outgoing() { return out_; }
  // The ground station heard last (the mission protocol's peer), and when.
  [[nodiscard]] const std::optional<Peer>& ground() const { return ground_; }
  [[nodiscard]] std::optional<double> last_heard_s() const { return last_heard_s_; }
  [[nodiscard]] const VehicleLinkCounts& counts() const { return counts_; }

  void on_step(const sim::StepView& view) override;
  void on_event(const sim::Event& event) override;
  void on_laser(const sim::LaserRecord& shot) override;
  void on_decision(const sim::DecisionRecord& decision) override;

 private:
  // One telemetry stream: its message, its period (0: off) and when it is due.
  struct Stream {
    std::uint32_t message_id = 0;
    double default_period_s = 1.0;
    double period_s = 1.0;
    double next_s = 0.0;
  };
  void send(const Message& message);
  void send_all(std::vector<Message>& messages);
  void send_text(std::uint8_t severity, const std::string& text);
  void send_heartbeat();
  void send_autopilot_version();
  void send_global_position();
  void send_attitude();
  void send_hud();
  void send_gps();
  void send_status();
  void send_home();
  void send_mission_current();
  // Sends the message of a stream (or REQUEST_MESSAGE's) now; false for one it does not send.
  bool send_message(std::uint32_t message_id);
  void handle(const Message& message, Peer from, double now_s);
  void handle_command(std::uint16_t command, const std::array<float, 7>& param, Peer from, bool is_int,
                      std::int32_t x, std::int32_t y, std::uint8_t frame, std::uint8_t confirmation, double now_s);
  void load_uploaded(double now_s);
  // The parameter protocol: the flight computer's parameters by name, index and value.
  void send_param(std::size_t index);
  void handle_param_set(const ParamSet& set);
  [[nodiscard]] std::optional<std::size_t> param_index(const std::array<char, 16>& id) const;
  std::uint8_t command_result(const std::string& refusal, const std::string& what);
  [[nodiscard]] std::vector<MissionItemInt> mission_items() const;
  [[nodiscard]] double home_altitude_amsl_m() const;
  [[nodiscard]] std::uint32_t time_boot_ms() const;
  Stream* stream_for(std::uint32_t message_id);

  sim::Simulation& sim_;
  const world::LocalFrame& frame_;
  VehicleLinkParams p_;
  std::vector<EncodedFrame> out_;
  std::uint8_t sequence_ = 0;
  std::uint16_t text_id_ = 0;
  std::uint32_t decisions_ = 0;
  std::optional<Peer> ground_;
  std::optional<double> last_heard_s_;
  VehicleLinkCounts counts_;
  MissionReceiver receiver_;
  MissionSender sender_;
  std::vector<Message> scratch_;
  std::vector<Stream> streams_;
  // The latest step as the flight computer saw it.
  flight::NavigationEstimate estimate_;
  flight::AutopilotStatus status_;
  vehicle::GpsFix gps_fix_;
  double throttle_ = 0.0;
  bool stepped_ = false;
  bool finished_reported_ = false;  // the last item's MISSION_ITEM_REACHED sent
  std::size_t reported_item_ = 0;   // status_.mission_item last told (MISSION_CURRENT)
  std::uint32_t reported_version_ = 0;
  bool collided_ = false;
  // The last command taken: a ground station's retry of it (confirmation > 0, same command and
  // parameters, from the same system) is answered again, not run again (two pop-ups, say).
  struct LastCommand {
    Peer from;
    std::uint16_t command = 0;
    std::array<float, 7> param{};
    std::uint8_t result = 0;
    double taken_s = 0.0;  // a retry comes within a few seconds; later, the same command is run again
  };
  std::optional<LastCommand> last_command_;
};

}  // namespace mavoid::link
