#pragma once
// Every message mavoid's link knows, standard and its own dialect: the registry the parser
// checks frames with, and decoding of a frame into a typed message.
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <variant>

#include "mavoid/link/common_messages.hpp"
#include "mavoid/link/frame.hpp"
#include "mavoid/link/mavoid_messages.hpp"

namespace mavoid::link {

using Message =
    std::variant<Heartbeat, SysStatus, SystemTime, SetMode, ParamRequestRead, ParamRequestList, ParamValue, ParamSet,
                 GpsRawInt, Attitude, GlobalPositionInt, MissionItem, MissionRequest, MissionSetCurrent,
                 MissionCurrent, MissionRequestList, MissionCount, MissionClearAll, MissionItemReached, MissionAck,
                 MissionRequestInt, MissionItemInt, VfrHud, CommandInt, CommandLong, CommandAck, Timesync,
                 DistanceSensor, AutopilotVersion, HomePosition, Statustext, MavoidVehicle, MavoidLaserPoint, MavoidDecision,
                 MavoidSide>;

struct MessageInfo {
  std::uint32_t id = 0;
  std::string_view name;
  std::uint8_t crc_extra = 0;
  std::uint8_t base_bytes = 0;   // MAVLink 1 payload length
  std::uint8_t total_bytes = 0;  // with the MAVLink 2 extensions
};

// The known messages, sorted by id.
std::span<const MessageInfo> known_messages();
// Null for an id this side does not know.
const MessageInfo* find_message(std::uint32_t id);
const MessageInfo* find_message(std::string_view name);

// The frame's message, or nothing when its id is unknown.
std::optional<Message> decode(const Frame& frame);

template <class M>
std::optional<M> decode_as(const Frame& frame) {
  if (frame.message_id != M::kId) return std::nullopt;
  return read_payload<M>(frame.payload.data(), frame.payload_bytes);
}

EncodedFrame encode_frame(const Message& message, const FrameHeader& header);

std::uint32_t message_id(const Message& message);
std::string_view message_name(const Message& message);

}  // namespace mavoid::link
