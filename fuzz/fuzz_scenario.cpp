// libFuzzer target: the scenario and airframe parsers must reject any input with a message,
// never crash or throw. The first byte picks the parser (odd: parse_scenario, even:
// parse_airframe) and the rest is the file's text; the seed corpus in corpus/scenario/ holds
// scenarios/*.yaml behind an 's' and airframes/*.yaml behind an 'f'.
#include <cstdint>
#include <string>

#include "mavoid/io/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool scenario = (data[0] & 1U) != 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  if (scenario) {
    const mavoid::io::ScenarioLoad r = mavoid::io::parse_scenario(text, "fuzz.yaml", "");
    if (r.ok() != r.error.empty()) __builtin_trap();  // a failure must say why, a success nothing
  } else {
    const mavoid::io::AirframeLoad r = mavoid::io::parse_airframe(text, "fuzz.yaml");
    if (r.ok() != r.error.empty()) __builtin_trap();
  }
  return 0;
}
