#pragma once
// The ground station's side of the link (§II's Virtual Cockpit, without its page): it hears a
// vehicle, keeps what it last said and how long ago, sends the ground station's HEARTBEAT,
// uploads and downloads missions (mission_protocol.hpp) and sends commands with the
// protocol's retries until each is acknowledged or given up. Standard messages only, with any
// autopilot; mavoid's dialect commands only to a vehicle that announced it (MAVOID_VEHICLE).
// Pure: frames in, frames out, the clock given as now_s; the socket is the caller's.
#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mavoid/link/messages.hpp"
#include "mavoid/link/mission_protocol.hpp"

namespace mavoid::link {

struct GroundLinkParams {
  std::uint8_t system_id = 255;     // a ground station's usual id
  std::uint8_t component_id = 190;  // MAV_COMP_ID_MISSIONPLANNER
  double heartbeat_period_s = 1.0;
  double link_lost_after_s = 3.0;   // no message from the vehicle for this long: the link is lost
  double command_timeout_s = 1.0;   // COMMAND_LONG sent again after this long without its ACK...
  int command_retries = 3;          // ...this many times
  MissionProtocolParams mission;
  std::size_t max_texts = 64;       // STATUSTEXTs kept
  std::size_t max_queued_frames = 1024;
};
std::string validate(const GroundLinkParams& params);

// What the ground knows of the vehicle it talks to: the latest of each message.
struct VehicleView {
  std::optional<Peer> id;                // the first vehicle heard (not a ground station)
  std::optional<double> last_heard_s;
  std::optional<Heartbeat> heartbeat;
  std::optional<MavoidVehicle> mavoid;   // the vehicle speaks mavoid's dialect
  std::optional<GlobalPositionInt> position;
  std::optional<Attitude> attitude;
  std::optional<VfrHud> hud;
  std::optional<GpsRawInt> gps;
  std::optional<SysStatus> status;
  std::optional<MissionCurrent> mission_current;
  std::optional<HomePosition> home;
  std::deque<std::string> texts;          // STATUSTEXTs, chunks joined, the oldest dropped
};

struct CommandOutcome {
  std::uint16_t command = 0;
  std::optional<std::uint8_t> result;  // MAV_RESULT; none: no ACK after the retries
};

class GroundLink {
 public:
  explicit GroundLink(const GroundLinkParams& params = {});

  // A frame from the link: from the vehicle (the first non-ground-station system heard) it is
  // kept and handed to on_message; frames from other systems are counted and dropped.
  void receive(const Frame& frame, double now_s);
  // Heartbeat, command retries, mission timeouts.
  void tick(double now_s);
  [[nodiscard]] std::vector<EncodedFrame>& outgoing() { return out_; }
  // Every message from the vehicle, as heard (the cockpit forwards them to its page).
  std::function<void(const Message&)> on_message;

  // Each returns "" when sent, else why not (nothing sent then).
  std::string send_command(std::uint16_t command, const std::array<float, 7>& params, double now_s);
  std::string set_mode(std::uint32_t custom_mode, double now_s);
  std::string upload_mission(std::vector<MissionItemInt> items, double now_s);
  std::string download_mission(double now_s);

  [[nodiscard]] const VehicleView& vehicle() const { return vehicle_; }
  [[nodiscard]] bool link_lost(double now_s) const;
  // Seconds since the vehicle was last heard; none before it ever was.
  [[nodiscard]] std::optional<double> link_age_s(double now_s) const;
  // Commands answered or given up since the last call.
  std::vector<CommandOutcome> take_command_outcomes();

  enum class Transfer { kIdle, kUploading, kDownloading, kDone, kFailed };
  [[nodiscard]] Transfer transfer() const { return transfer_; }
  [[nodiscard]] const std::string& transfer_failure() const { return transfer_failure_; }
  // The last mission downloaded (kDone after download_mission).
  [[nodiscard]] const std::vector<MissionItemInt>& downloaded() const { return downloaded_; }
  [[nodiscard]] std::uint64_t frames_from_others() const { return frames_from_others_; }

 private:
  struct PendingCommand {
    CommandLong message;
    double sent_s = 0.0;
    int retries_left = 0;
  };
  void send(const Message& message);
  void send_all(std::vector<Message>& messages);
  void update_transfer();
  void request_list(double now_s);
  GroundLinkParams p_;
  std::vector<EncodedFrame> out_;
  std::uint8_t sequence_ = 0;
  double next_heartbeat_s_ = 0.0;
  VehicleView vehicle_;
  std::vector<PendingCommand> pending_;
  std::vector<CommandOutcome> outcomes_;
  MissionSender sender_;
  MissionReceiver receiver_;
  Transfer transfer_ = Transfer::kIdle;
  std::string transfer_failure_;
  std::vector<MissionItemInt> downloaded_;
  double list_sent_s_ = 0.0;       // MISSION_REQUEST_LIST, asked again until a MISSION_COUNT comes
  int list_retries_left_ = 0;
  std::vector<Message> scratch_;
  std::uint16_t text_id_ = 0;  // the chunked STATUSTEXT being joined
  std::uint64_t frames_from_others_ = 0;
};

}  // namespace mavoid::link
