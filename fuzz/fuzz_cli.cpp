// libFuzzer target: the whole command line. The input is split at newlines into arguments
// (the first picks nothing: it is the program's name); parsing must end in success or a
// CLI::ParseError, never a crash, another exception, or a numeric option taking a value that
// is not finite. The seed corpus in corpus/cli/ holds the README's and the tests' commands.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "cli.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  std::vector<std::string> args;
  std::string current;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == '\n') {
      args.push_back(current);
      current.clear();
    } else {
      current.push_back(static_cast<char>(data[i]));
    }
  }
  args.push_back(current);
  std::vector<const char*> argv{"mavoid"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  const std::unique_ptr<mavoid::apps::Cli> cli = mavoid::apps::make_cli();
  try {
    cli->app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError&) {
    return 0;
  }
  const mavoid::apps::PlanOptions& p = cli->plan;
  for (const double v : {p.planner.flight.turn_radius_m, p.planner.flight.kappa, p.planner.flight.clearance_m,
                         p.time_limit_s, p.planner.goal_bias, p.world.city.street_width_m, p.world.dem_spacing_m})
    if (!std::isfinite(v)) __builtin_trap();
  return 0;
}
