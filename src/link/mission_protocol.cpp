#include "mavoid/link/mission_protocol.hpp"

#include <utility>

#include "mavoid/link/mav_enums.hpp"

namespace mavoid::link {

MissionAck mission_ack(Peer to, std::uint8_t result, std::uint8_t mission_type) {
  MissionAck ack;
  ack.target_system = to.system_id;
  ack.target_component = to.component_id;
  ack.type = result;
  ack.mission_type = mission_type;
  return ack;
}

MissionCount mission_count(Peer to, std::size_t count, std::uint8_t mission_type) {
  MissionCount c;
  c.count = static_cast<std::uint16_t>(count);
  c.target_system = to.system_id;
  c.target_component = to.component_id;
  c.mission_type = mission_type;
  return c;
}

void MissionReceiver::request(std::uint16_t seq, double now_s, std::vector<Message>& out) {
  MissionRequestInt r;
  r.seq = seq;
  r.target_system = peer_.system_id;
  r.target_component = peer_.component_id;
  r.mission_type = mission_type_;
  out.emplace_back(r);
  last_sent_s_ = now_s;
}

void MissionReceiver::fail(std::string why, std::uint8_t result, std::vector<Message>& out) {
  out.emplace_back(mission_ack(peer_, result, mission_type_));
  state_ = State::kFailed;
  failure_ = std::move(why);
  items_.clear();
}

void MissionReceiver::on_count(const MissionCount& count, Peer from, double now_s, std::vector<Message>& out) {
  peer_ = from;
  mission_type_ = count.mission_type;
  count_ = count.count;
  answered_.reset();
  items_.clear();
  failure_.clear();
  if (count.count > p_.max_items) {
    fail("MISSION_COUNT " + std::to_string(count.count) + " is more than the " + std::to_string(p_.max_items) +
             " items there is room for",
         mav::kMissionNoSpace, out);
    return;
  }
  items_.reserve(count.count);
  retries_left_ = p_.retries;
  if (count.count == 0) {
    state_ = State::kComplete;
    return;
  }
  state_ = State::kReceiving;
  request(0, now_s, out);
}

void MissionReceiver::on_item(const MissionItemInt& item, Peer from, double now_s, std::vector<Message>& out) {
  if (state_ != State::kReceiving && answered_ && answered_->peer == from && item.seq == answered_->last_seq &&
      item.mission_type == answered_->ack.mission_type) {
    out.emplace_back(answered_->ack);
    return;
  }
  if (state_ != State::kReceiving || !(from == peer_) || item.mission_type != mission_type_) return;
  if (item.seq != items_.size()) {
    // Out of order (a resend crossing a request): ask again for the one wanted.
    request(static_cast<std::uint16_t>(items_.size()), now_s, out);
    return;
  }
  items_.push_back(item);
  retries_left_ = p_.retries;
  if (items_.size() == count_) {
    state_ = State::kComplete;
    return;
  }
  request(static_cast<std::uint16_t>(items_.size()), now_s, out);
}

void MissionReceiver::on_ack(const MissionAck& ack, Peer from) {
  if (state_ != State::kReceiving || !(from == peer_) || ack.mission_type != mission_type_) return;
  state_ = State::kFailed;
  failure_ = "the sender gave up (MISSION_ACK " + std::to_string(ack.type) + ")";
  items_.clear();
}

void MissionReceiver::tick(double now_s, std::vector<Message>& out) {
  if (state_ != State::kReceiving || now_s - last_sent_s_ < p_.timeout_s) return;
  if (retries_left_ <= 0) {
    fail("no item " + std::to_string(items_.size()) + " of " + std::to_string(count_) + " after " +
             std::to_string(p_.retries) + " requests",
         mav::kMissionOperationCancelled, out);
    return;
  }
  --retries_left_;
  request(static_cast<std::uint16_t>(items_.size()), now_s, out);
}

void MissionReceiver::finish(std::uint8_t result, std::vector<Message>& out) {
  if (state_ != State::kComplete) return;
  const MissionAck ack = mission_ack(peer_, result, mission_type_);
  out.emplace_back(ack);
  if (count_ > 0) answered_ = Answered{peer_, static_cast<std::uint16_t>(count_ - 1), ack};
  state_ = State::kIdle;
}

void MissionSender::start(std::vector<MissionItemInt> items, std::uint8_t mission_type, Peer to, double now_s,
                          std::vector<Message>& out) {
  items_ = std::move(items);
  for (std::size_t i = 0; i < items_.size(); ++i) {
    items_[i].seq = static_cast<std::uint16_t>(i);
    items_[i].target_system = to.system_id;
    items_[i].target_component = to.component_id;
    items_[i].mission_type = mission_type;
  }
  peer_ = to;
  mission_type_ = mission_type;
  requested_ = false;
  retries_left_ = p_.retries;
  failure_.clear();
  state_ = State::kSending;
  out.emplace_back(mission_count(to, items_.size(), mission_type));
  last_sent_s_ = now_s;
}

void MissionSender::on_request(std::uint16_t seq, std::uint8_t mission_type, Peer from, double now_s,
                               std::vector<Message>& out) {
  if (state_ != State::kSending || !(from == peer_) || mission_type != mission_type_) return;
  if (seq >= items_.size()) {
    out.emplace_back(mission_ack(peer_, mav::kMissionInvalidSequence, mission_type_));
    state_ = State::kFailed;
    failure_ = "the receiver asked for item " + std::to_string(seq) + " of " + std::to_string(items_.size());
    return;
  }
  requested_ = true;
  last_seq_ = seq;
  retries_left_ = p_.retries;
  out.emplace_back(items_[seq]);
  last_sent_s_ = now_s;
}

void MissionSender::on_ack(const MissionAck& ack, Peer from) {
  if (state_ != State::kSending || !(from == peer_) || ack.mission_type != mission_type_) return;
  result_ = ack.type;
  if (ack.type == mav::kMissionAccepted) {
    state_ = State::kDone;
  } else {
    state_ = State::kFailed;
    failure_ = "the receiver refused the mission (MAV_MISSION_RESULT " + std::to_string(ack.type) + ")";
  }
}

void MissionSender::tick(double now_s, std::vector<Message>& out) {
  if (state_ != State::kSending || now_s - last_sent_s_ < p_.timeout_s) return;
  if (retries_left_ <= 0) {
    state_ = State::kFailed;
    failure_ = requested_ ? "no answer after item " + std::to_string(last_seq_) : "no MISSION_REQUEST_INT after MISSION_COUNT";
    return;
  }
  --retries_left_;
  if (requested_) {
    out.emplace_back(items_[last_seq_]);
  } else {
    out.emplace_back(mission_count(peer_, items_.size(), mission_type_));
  }
  last_sent_s_ = now_s;
}

}  // namespace mavoid::link
