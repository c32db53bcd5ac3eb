// A test tool: mavoid's MAVLink codec driven from JSON lines, so that an independent
// implementation (node/crosscheck.mjs, with node-mavlink) can check it byte for byte.
//   mavlink_vectors layout   every known message: id, name, lengths, CRC_EXTRA, fields in wire order
//   mavlink_vectors encode   {"name", "header": {"sequence", "system_id", "component_id"}, "fields"} -> {"hex"}
//   mavlink_vectors decode   {"hex"} (one or more frames) -> one {"name", "header", "fields"} per frame,
//                            then {"counts"} of the parser
// 64-bit integers travel as decimal strings (JSON numbers lose them past 2^53), text as strings.
#include <nlohmann/json.hpp>

#include <iostream>
#include <string>

#include "mavoid/link/messages.hpp"

namespace mavoid::link {
namespace {

using nlohmann::json;

template <class T>
json value_to_json(const T& value) {
  if constexpr (std::is_same_v<T, std::uint64_t> || std::is_same_v<T, std::int64_t>) return std::to_string(value);
  else if constexpr (std::is_same_v<T, std::uint8_t> || std::is_same_v<T, std::int8_t>) return static_cast<int>(value);
  else return value;
}

template <class T>
T value_from_json(const json& j) {
  if constexpr (std::is_same_v<T, std::uint64_t>) return std::stoull(j.get<std::string>());
  else if constexpr (std::is_same_v<T, std::int64_t>) return std::stoll(j.get<std::string>());
  else if constexpr (std::is_floating_point_v<T>) return static_cast<T>(j.get<double>());
  else return static_cast<T>(j.get<long long>());
}

struct ToJson {
  json out = json::object();
  template <class T>
  void operator()(std::string_view name, const T& value) {
    using Shape = FieldShape<T>;
    if constexpr (Shape::count == 0) {
      out[std::string(name)] = value_to_json(value);
    } else if constexpr (std::is_same_v<typename Shape::Element, char>) {
      std::string text(value.data(), value.size());
      out[std::string(name)] = text.substr(0, text.find('\0'));
    } else {
      json a = json::array();
      for (const auto& e : value) a.push_back(value_to_json(e));
      out[std::string(name)] = a;
    }
  }
  void extensions() {}
};

struct FromJson {
  const json& in;
  template <class T>
  void operator()(std::string_view name, T& value) {
    const json& j = in.at(std::string(name));
    using Shape = FieldShape<T>;
    if constexpr (Shape::count == 0) {
      value = value_from_json<T>(j);
    } else if constexpr (std::is_same_v<typename Shape::Element, char>) {
      const std::string text = j.get<std::string>();
      value.fill(0);
      for (std::size_t i = 0; i < text.size() && i < value.size(); ++i) value[i] = text[i];
    } else {
      for (std::size_t i = 0; i < value.size(); ++i) value[i] = value_from_json<typename Shape::Element>(j.at(i));
    }
  }
  void extensions() {}
};

struct FieldsJson {  // the layout of one message's fields
  json out = json::array();
  std::size_t offset = 0;
  bool extension = false;
  template <class T>
  void operator()(std::string_view name, const T&) {
    using Shape = FieldShape<T>;
    const std::size_t element = sizeof(typename Shape::Element);
    out.push_back({{"name", name}, {"type", FieldType<typename Shape::Element>::name}, {"array_length", Shape::count},
                   {"offset", offset}, {"extension", extension}});
    offset += element * (Shape::count == 0 ? 1 : Shape::count);
  }
  void extensions() { extension = true; }
};

template <class M>
json message_to_json(const M& m) {
  ToJson v;
  M::fields(m, v);
  return v.out;
}

std::string hex_of(std::span<const std::uint8_t> bytes) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::uint8_t b : bytes) {
    s += digits[b >> 4];
    s += digits[b & 15];
  }
  return s;
}

std::vector<std::uint8_t> bytes_of_hex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) out.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return out;
}

template <std::size_t... I>
json layout_all(std::index_sequence<I...>) {
  json all = json::array();
  auto one = [&](auto tag) {
    using M = typename decltype(tag)::type;
    FieldsJson fields;
    const M blank{};
    M::fields(blank, fields);
    const MessageLayout& layout = layout_of<M>();
    all.push_back({{"id", M::kId}, {"name", M::kName}, {"crc_extra", layout.crc_extra}, {"base_bytes", layout.base_bytes},
                   {"total_bytes", layout.total_bytes}, {"fields", fields.out}});
  };
  (one(std::type_identity<std::variant_alternative_t<I, Message>>{}), ...);
  return all;
}

template <std::size_t I = 0>
bool encode_named(const std::string& name, const json& fields, const FrameHeader& header, EncodedFrame& out) {
  if constexpr (I == std::variant_size_v<Message>) {
    return false;
  } else {
    using M = std::variant_alternative_t<I, Message>;
    if (M::kName != name) return encode_named<I + 1>(name, fields, header, out);
    M m{};
    FromJson v{fields};
    M::fields(m, v);
    out = encode_frame(m, header);
    return true;
  }
}

json header_json(const FrameHeader& h) {
  return {{"sequence", h.sequence}, {"system_id", h.system_id}, {"component_id", h.component_id}};
}

int run(const std::string& mode) {
  if (mode == "layout") {
    std::cout << layout_all(std::make_index_sequence<std::variant_size_v<Message>>{}).dump() << "\n";
    return 0;
  }
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.empty()) continue;
    const json in = json::parse(line);
    if (mode == "encode") {
      const json& h = in.at("header");
      const FrameHeader header{h.at("sequence").get<std::uint8_t>(), h.at("system_id").get<std::uint8_t>(),
                               h.at("component_id").get<std::uint8_t>()};
      EncodedFrame frame;
      if (!encode_named(in.at("name").get<std::string>(), in.at("fields"), header, frame)) {
        std::cout << json{{"error", "unknown message " + in.at("name").get<std::string>()}}.dump() << "\n";
        continue;
      }
      std::cout << json{{"hex", hex_of(frame.view())}}.dump() << "\n";
    } else if (mode == "decode") {
      FrameParser parser;
      const auto bytes = bytes_of_hex(in.at("hex").get<std::string>());
      parser.feed_datagram(bytes, [&](const Frame& frame) {
        const auto message = decode(frame);
        json out{{"header", header_json(frame.header)}, {"version", frame.version}, {"payload_bytes", frame.payload_bytes}};
        std::visit([&](const auto& m) {
          out["name"] = std::decay_t<decltype(m)>::kName;
          out["fields"] = message_to_json(m);
        }, *message);
        std::cout << out.dump() << "\n";
      });
      const ParserCounts& c = parser.counts();
      std::cout << json{{"counts", {{"frames", c.frames}, {"bad_checksum", c.bad_checksum},
                                    {"unknown_message", c.unknown_message}, {"bytes_skipped", c.bytes_skipped}}}}.dump()
                << "\n";
    } else {
      std::cerr << "mavlink_vectors: unknown mode " << mode << " (layout, encode, decode)\n";
      return 2;
    }
    std::cout.flush();
  }
  return 0;
}

}  // namespace
}  // namespace mavoid::link

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: mavlink_vectors layout|encode|decode\n";
    return 2;
  }
  return mavoid::link::run(argv[1]);
}
