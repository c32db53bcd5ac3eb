#include "mavoid/link/ground_link.hpp"

#include <algorithm>
#include <cmath>

#include "mavoid/link/mav_enums.hpp"

namespace mavoid::link {

std::string validate(const GroundLinkParams& p) {
  if (p.system_id == 0) return "ground link: system_id must be in [1, 255]";
  if (!(p.heartbeat_period_s > 0.0 && p.heartbeat_period_s <= 60.0)) return "ground link: heartbeat_period_s must be in (0, 60] s";
  if (!(p.link_lost_after_s > 0.0 && p.link_lost_after_s <= 600.0)) return "ground link: link_lost_after_s must be in (0, 600] s";
  if (!(p.command_timeout_s > 0.0 && p.command_timeout_s <= 60.0)) return "ground link: command_timeout_s must be in (0, 60] s";
  if (p.command_retries < 0 || p.command_retries > 20) return "ground link: command_retries must be in [0, 20]";
  if (p.max_texts < 1 || p.max_texts > 100000) return "ground link: max_texts must be in [1, 100000]";
  if (p.max_queued_frames < 16) return "ground link: max_queued_frames must be at least 16";
  return {};
}

GroundLink::GroundLink(const GroundLinkParams& params) : p_(params), sender_(params.mission), receiver_(params.mission) {
  out_.reserve(64);
}

void GroundLink::send(const Message& message) {
  if (out_.size() >= p_.max_queued_frames) return;
  out_.push_back(encode_frame(message, FrameHeader{sequence_++, p_.system_id, p_.component_id}));
}

void GroundLink::send_all(std::vector<Message>& messages) {
  for (const Message& m : messages) send(m);
  messages.clear();
}

bool GroundLink::link_lost(double now_s) const {
  const auto age = link_age_s(now_s);
  return !age || *age > p_.link_lost_after_s;
}

std::optional<double> GroundLink::link_age_s(double now_s) const {
  if (!vehicle_.last_heard_s) return std::nullopt;
  return std::max(0.0, now_s - *vehicle_.last_heard_s);
}

std::vector<CommandOutcome> GroundLink::take_command_outcomes() {
  std::vector<CommandOutcome> out;
  out.swap(outcomes_);
  return out;
}

void GroundLink::receive(const Frame& frame, double now_s) {
  const auto message = decode(frame);
  if (!message) return;
  const Peer from{frame.header.system_id, frame.header.component_id};
  if (from.system_id == p_.system_id) return;  // our own, or another ground station with our id
  if (!vehicle_.id) {
    // The first system that is not a ground station, by its heartbeat.
    const auto* hb = std::get_if<Heartbeat>(&*message);
    if (hb == nullptr || hb->type == mav::kTypeGcs) {
      ++frames_from_others_;
      return;
    }
    vehicle_.id = from;
  }
  if (from.system_id != vehicle_.id->system_id) {
    ++frames_from_others_;
    return;
  }
  vehicle_.last_heard_s = now_s;
  std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, Heartbeat>) {
          if (from.component_id == vehicle_.id->component_id) vehicle_.heartbeat = m;
        } else if constexpr (std::is_same_v<M, MavoidVehicle>) {
          vehicle_.mavoid = m;
        } else if constexpr (std::is_same_v<M, GlobalPositionInt>) {
          vehicle_.position = m;
        } else if constexpr (std::is_same_v<M, Attitude>) {
          vehicle_.attitude = m;
        } else if constexpr (std::is_same_v<M, VfrHud>) {
          vehicle_.hud = m;
        } else if constexpr (std::is_same_v<M, GpsRawInt>) {
          vehicle_.gps = m;
        } else if constexpr (std::is_same_v<M, SysStatus>) {
          vehicle_.status = m;
        } else if constexpr (std::is_same_v<M, MissionCurrent>) {
          vehicle_.mission_current = m;
        } else if constexpr (std::is_same_v<M, HomePosition>) {
          vehicle_.home = m;
        } else if constexpr (std::is_same_v<M, Statustext>) {
          const std::string text(m.text.data(), std::find(m.text.begin(), m.text.end(), '\0'));
          if (m.id != 0 && m.chunk_seq > 0 && m.id == text_id_ && !vehicle_.texts.empty()) {
            vehicle_.texts.back() += text;
          } else {
            vehicle_.texts.push_back(text);
            if (vehicle_.texts.size() > p_.max_texts) vehicle_.texts.pop_front();
          }
          text_id_ = m.id;
        } else if constexpr (std::is_same_v<M, CommandAck>) {
          if (m.target_system != 0 && m.target_system != p_.system_id) return;
          const auto it = std::find_if(pending_.begin(), pending_.end(),
                                       [&](const PendingCommand& c) { return c.message.command == m.command; });
          // In progress (MAV_RESULT_IN_PROGRESS, 5) is not an answer yet.
          if (it != pending_.end() && m.result != 5) {
            outcomes_.push_back({m.command, m.result});
            pending_.erase(it);
          }
        } else if constexpr (std::is_same_v<M, MissionRequestInt> || std::is_same_v<M, MissionRequest>) {
          if (m.target_system == p_.system_id) sender_.on_request(m.seq, m.mission_type, from, now_s, scratch_);
        } else if constexpr (std::is_same_v<M, MissionAck>) {
          if (m.target_system == p_.system_id) {
            sender_.on_ack(m, from);
            receiver_.on_ack(m, from);
          }
        } else if constexpr (std::is_same_v<M, MissionCount>) {
          if (m.target_system == p_.system_id && transfer_ == Transfer::kDownloading) receiver_.on_count(m, from, now_s, scratch_);
        } else if constexpr (std::is_same_v<M, MissionItemInt>) {
          if (m.target_system == p_.system_id) receiver_.on_item(m, from, now_s, scratch_);
        }
      },
      *message);
  send_all(scratch_);
  update_transfer();
  if (on_message) on_message(*message);
}

void GroundLink::update_transfer() {
  if (transfer_ == Transfer::kUploading) {
    if (sender_.state() == MissionSender::State::kDone) transfer_ = Transfer::kDone;
    if (sender_.state() == MissionSender::State::kFailed) {
      transfer_ = Transfer::kFailed;
      transfer_failure_ = sender_.failure();
    }
  } else if (transfer_ == Transfer::kDownloading) {
    if (receiver_.state() == MissionReceiver::State::kComplete) {
      downloaded_ = receiver_.items();
      receiver_.finish(mav::kMissionAccepted, scratch_);
      send_all(scratch_);
      transfer_ = Transfer::kDone;
    } else if (receiver_.state() == MissionReceiver::State::kFailed) {
      transfer_ = Transfer::kFailed;
      transfer_failure_ = receiver_.failure();
    }
  }
}

void GroundLink::tick(double now_s) {
  if (now_s >= next_heartbeat_s_) {
    next_heartbeat_s_ = std::max(next_heartbeat_s_ + p_.heartbeat_period_s, now_s);
    Heartbeat hb;
    hb.type = mav::kTypeGcs;
    hb.autopilot = mav::kAutopilotInvalid;
    hb.system_status = mav::kStateActive;
    hb.mavlink_version = 3;
    send(hb);
  }
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (now_s - it->sent_s < p_.command_timeout_s) {
      ++it;
      continue;
    }
    if (it->retries_left <= 0) {
      outcomes_.push_back({it->message.command, std::nullopt});
      it = pending_.erase(it);
      continue;
    }
    --it->retries_left;
    it->message.confirmation = static_cast<std::uint8_t>(std::min(255, it->message.confirmation + 1));
    it->sent_s = now_s;
    send(it->message);
    ++it;
  }
  // Until the vehicle's MISSION_COUNT starts the receiver, the list request is what is retried.
  if (transfer_ == Transfer::kDownloading && receiver_.state() != MissionReceiver::State::kReceiving &&
      now_s - list_sent_s_ >= p_.mission.timeout_s) {
    if (list_retries_left_-- > 0) {
      request_list(now_s);
    } else {
      transfer_ = Transfer::kFailed;
      transfer_failure_ = "no MISSION_COUNT after MISSION_REQUEST_LIST";
    }
  }
  sender_.tick(now_s, scratch_);
  receiver_.tick(now_s, scratch_);
  send_all(scratch_);
  update_transfer();
}

std::string GroundLink::send_command(std::uint16_t command, const std::array<float, 7>& params, double now_s) {
  if (!vehicle_.id) return "no vehicle heard yet";
  if (!std::all_of(params.begin(), params.end(), [](float v) { return !std::isinf(v); }))
    return "a parameter is infinite";
  if (command >= 52500 && command < 52600 && !vehicle_.mavoid)
    return "the vehicle does not speak mavoid's dialect (no MAVOID_VEHICLE heard)";
  if (std::any_of(pending_.begin(), pending_.end(), [&](const PendingCommand& c) { return c.message.command == command; }))
    return "command " + std::to_string(command) + " is still waiting for its answer";
  CommandLong c;
  c.command = command;
  c.target_system = vehicle_.id->system_id;
  c.target_component = vehicle_.id->component_id;
  c.param1 = params[0], c.param2 = params[1], c.param3 = params[2], c.param4 = params[3];
  c.param5 = params[4], c.param6 = params[5], c.param7 = params[6];
  pending_.push_back({c, now_s, p_.command_retries});
  send(c);
  return {};
}

std::string GroundLink::set_mode(std::uint32_t custom_mode, double now_s) {
  return send_command(mav::kCmdDoSetMode,
                      {static_cast<float>(mav::kModeFlagCustomModeEnabled), static_cast<float>(custom_mode), 0, 0, 0, 0, 0},
                      now_s);
}

std::string GroundLink::upload_mission(std::vector<MissionItemInt> items, double now_s) {
  if (!vehicle_.id) return "no vehicle heard yet";
  if (transfer_ == Transfer::kUploading || transfer_ == Transfer::kDownloading) return "a mission transfer is under way";
  if (items.empty()) return "an empty mission";
  if (items.size() > 65535) return "more than 65 535 items";
  transfer_ = Transfer::kUploading;
  transfer_failure_.clear();
  sender_.start(std::move(items), mav::kMissionTypeMission, *vehicle_.id, now_s, scratch_);
  send_all(scratch_);
  return {};
}

void GroundLink::request_list(double now_s) {
  MissionRequestList list;
  list.target_system = vehicle_.id->system_id;
  list.target_component = vehicle_.id->component_id;
  list.mission_type = mav::kMissionTypeMission;
  send(list);
  list_sent_s_ = now_s;
}

std::string GroundLink::download_mission(double now_s) {
  if (!vehicle_.id) return "no vehicle heard yet";
  if (transfer_ == Transfer::kUploading || transfer_ == Transfer::kDownloading) return "a mission transfer is under way";
  transfer_ = Transfer::kDownloading;
  transfer_failure_.clear();
  downloaded_.clear();
  request_list(now_s);
  list_retries_left_ = p_.mission.retries;
  return {};
}

}  // namespace mavoid::link
