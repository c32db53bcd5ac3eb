#pragma once
// MAVLink's mission protocol (MAVLink docs, "Mission Protocol"), both ends of a transfer as
// pure state machines: the clock comes in as now_s, the messages to send go out in `out`.
// MissionReceiver takes a list (the vehicle in an upload, the ground station in a download);
// MissionSender gives one (the ground station in an upload, the vehicle in a download). Each
// times out and retries as the protocol asks, gives up after `retries`, and refuses a count
// beyond `max_items` at once, so that a MISSION_COUNT of 65 535 followed by silence costs
// nothing and ends.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mavoid/link/messages.hpp"

namespace mavoid::link {

struct MissionProtocolParams {
  double timeout_s = 1.5;         // the protocol's default wait for the next message
  int retries = 5;                // resends before giving up
  std::uint16_t max_items = 1000;  // what the receiver has room for
};

// Who the other end is (the target of what is sent to it).
struct Peer {
  std::uint8_t system_id = 0;
  std::uint8_t component_id = 0;
  bool operator==(const Peer&) const = default;
};

// The protocol's two small messages, addressed to `to`.
MissionAck mission_ack(Peer to, std::uint8_t result, std::uint8_t mission_type);
MissionCount mission_count(Peer to, std::size_t count, std::uint8_t mission_type);

class MissionReceiver {
 public:
  enum class State { kIdle, kReceiving, kComplete, kFailed };
  explicit MissionReceiver(const MissionProtocolParams& params = {}) : p_(params) {}

  // A MISSION_COUNT begins a transfer (a new one replaces any under way). A count of zero is
  // complete at once; more than max_items is refused with MAV_MISSION_NO_SPACE.
  void on_count(const MissionCount& count, Peer from, double now_s, std::vector<Message>& out);
  // MISSION_ITEM_INT: the item asked for is kept and the next asked; another is asked again.
  void on_item(const MissionItemInt& item, Peer from, double now_s, std::vector<Message>& out);
  // A MISSION_ACK from the sender during a transfer: it gave up.
  void on_ack(const MissionAck& ack, Peer from);
  void tick(double now_s, std::vector<Message>& out);
  // Once kComplete: answers the sender with `result` (MAV_MISSION_RESULT) and goes idle.
  void finish(std::uint8_t result, std::vector<Message>& out);

  [[nodiscard]] State state() const { return state_; }
  [[nodiscard]] const std::vector<MissionItemInt>& items() const { return items_; }
  [[nodiscard]] std::uint8_t mission_type() const { return mission_type_; }
  [[nodiscard]] Peer peer() const { return peer_; }
  [[nodiscard]] const std::string& failure() const { return failure_; }

 private:
  void request(std::uint16_t seq, double now_s, std::vector<Message>& out);
  void fail(std::string why, std::uint8_t result, std::vector<Message>& out);
  MissionProtocolParams p_;
  State state_ = State::kIdle;
  Peer peer_;
  std::uint8_t mission_type_ = 0;
  std::uint16_t count_ = 0;
  std::vector<MissionItemInt> items_;
  double last_sent_s_ = 0.0;
  int retries_left_ = 0;
  std::string failure_;
  // The last transfer answered: its ACK is sent again if the sender, not having heard it,
  // sends the last item again.
  struct Answered {
    Peer peer;
    std::uint16_t last_seq = 0;
    MissionAck ack;
  };
  std::optional<Answered> answered_;
};

class MissionSender {
 public:
  enum class State { kIdle, kSending, kDone, kFailed };
  explicit MissionSender(const MissionProtocolParams& params = {}) : p_(params) {}

  // Sends MISSION_COUNT; items are renumbered 0.. and addressed to `to`.
  void start(std::vector<MissionItemInt> items, std::uint8_t mission_type, Peer to, double now_s,
             std::vector<Message>& out);
  // MISSION_REQUEST_INT (or the older MISSION_REQUEST) for item seq.
  void on_request(std::uint16_t seq, std::uint8_t mission_type, Peer from, double now_s, std::vector<Message>& out);
  // The receiver's MISSION_ACK ends the transfer: kDone when accepted, else kFailed.
  void on_ack(const MissionAck& ack, Peer from);
  void tick(double now_s, std::vector<Message>& out);

  [[nodiscard]] State state() const { return state_; }
  [[nodiscard]] std::uint8_t result() const { return result_; }  // the receiver's MAV_MISSION_RESULT
  [[nodiscard]] const std::string& failure() const { return failure_; }
  [[nodiscard]] Peer peer() const { return peer_; }

 private:
  MissionProtocolParams p_;
  State state_ = State::kIdle;
  Peer peer_;
  std::uint8_t mission_type_ = 0;
  std::vector<MissionItemInt> items_;
  bool requested_ = false;   // the receiver has asked for an item since MISSION_COUNT
  std::uint16_t last_seq_ = 0;
  double last_sent_s_ = 0.0;
  int retries_left_ = 0;
  std::uint8_t result_ = 0;
  std::string failure_;
};

}  // namespace mavoid::link
