#include "mavoid/link/messages.hpp"

#include <algorithm>
#include <array>
#include <utility>

namespace mavoid::link {
namespace {

using Decoder = Message (*)(const Frame&);

struct Entry {
  MessageInfo info;
  Decoder decode;
};

template <class M>
Entry entry_of() {
  const MessageLayout& layout = layout_of<M>();
  return {{M::kId, M::kName, layout.crc_extra, static_cast<std::uint8_t>(layout.base_bytes),
           static_cast<std::uint8_t>(layout.total_bytes)},
          [](const Frame& frame) -> Message { return read_payload<M>(frame.payload.data(), frame.payload_bytes); }};
}

template <std::size_t... I>
auto make_entries(std::index_sequence<I...>) {
  std::array<Entry, sizeof...(I)> entries{entry_of<std::variant_alternative_t<I, Message>>()...};
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.info.id < b.info.id; });
  return entries;
}

const auto& entries() {
  static const auto table = make_entries(std::make_index_sequence<std::variant_size_v<Message>>{});
  return table;
}

const auto& infos() {
  static const auto table = [] {
    std::array<MessageInfo, std::variant_size_v<Message>> out{};
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = entries()[i].info;
    return out;
  }();
  return table;
}

const Entry* find_entry(std::uint32_t id) {
  const auto& table = entries();
  const auto it = std::lower_bound(table.begin(), table.end(), id,
                                   [](const Entry& e, std::uint32_t wanted) { return e.info.id < wanted; });
  return it != table.end() && it->info.id == id ? &*it : nullptr;
}

}  // namespace

std::span<const MessageInfo> known_messages() { return infos(); }

const MessageInfo* find_message(std::uint32_t id) {
  const Entry* e = find_entry(id);
  return e ? &e->info : nullptr;
}

const MessageInfo* find_message(std::string_view name) {
  for (const MessageInfo& info : infos())
    if (info.name == name) return &info;
  return nullptr;
}

std::optional<Message> decode(const Frame& frame) {
  const Entry* e = find_entry(frame.message_id);
  if (e == nullptr) return std::nullopt;
  return e->decode(frame);
}

EncodedFrame encode_frame(const Message& message, const FrameHeader& header) {
  return std::visit([&](const auto& m) { return encode_frame(m, header); }, message);
}

std::uint32_t message_id(const Message& message) {
  return std::visit([](const auto& m) { return std::decay_t<decltype(m)>::kId; }, message);
}

std::string_view message_name(const Message& message) {
  return std::visit([](const auto& m) { return std::decay_t<decltype(m)>::kName; }, message);
}

}  // namespace mavoid::link
