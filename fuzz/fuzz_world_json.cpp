// libFuzzer target: the world-file parser must reject any input with a message, never crash.
#include <cstdint>
#include <string>

#include "mavoid/io/world_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const mavoid::io::WorldReadResult r = mavoid::io::read_world_json(text, "fuzz.json");
  if (!r.world && r.error.empty()) __builtin_trap();  // a failure must say why
  return 0;
}
