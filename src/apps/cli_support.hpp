#pragma once
// Small pieces shared by the mavoid subcommands: number lists from the command line,
// bad-input errors, and the output folder written atomically.
#include <cstddef>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mavoid/geometry/vec.hpp"
#include "mavoid/io/output_folder.hpp"
#include "mavoid/report/flight_pictures.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::apps {

// Bad input from the user: the message names the option or file; the command exits 2.
struct BadInput {
  std::string message;
};

// A command's body, run so that bad input (BadInput), or anything else thrown below, is printed
// as "mavoid NAME: message" with exit code 2 instead of ending the program.
template <class Body>
int run_command(const char* name, Body body) {
  try {
    return body();
  } catch (const BadInput& e) {
    std::cerr << "mavoid " << name << ": " << e.message << "\n";
  } catch (const std::exception& e) {
    std::cerr << "mavoid " << name << ": " << e.what() << "\n";
  }
  return 2;
}

// "a,b,c" as between min_n and max_n finite numbers, or nullopt.
std::optional<std::vector<double>> parse_numbers(const std::string& text, std::size_t min_n, std::size_t max_n);
// "N,E,ALT" in metres as an NED point; throws BadInput naming the option.
geometry::Vec3 parse_point(const std::string& text, const char* option);

// Every numeric option of the app and its subcommands parsed strictly, before the option's own
// range check: no empty value, NaN, infinity or overflow; no minus sign for an unsigned count
// (CLI11 2.1 would wrap "-1" to 2^64 - 1); a whole number given as "1e6" is taken as 1000000.
// Each refusal names the option and the value.
void harden_numeric_options(CLI::App& app);

// The command line as main received it, recorded in each output's manifest.
void set_command_line(int argc, const char* const* argv);
const std::vector<std::string>& command_line();

// io::OutputFolder for a subcommand: opened before any work, so that a folder the run may not
// replace is refused at once; failures become BadInput naming the option.
class OutputFolder {
 public:
  // inputs: every file the run reads (none may lie inside the folder); force: --force.
  OutputFolder(const std::string& target, const std::vector<std::string>& inputs, bool force);
  void write(const std::string& name, const std::string& content);
  // Puts the output in place. A failed run leaves an earlier output as it was: then false.
  bool commit(io::RunOutcome outcome = io::RunOutcome::kSucceeded);
  [[nodiscard]] std::filesystem::path target() const { return folder_->target(); }

 private:
  std::unique_ptr<io::OutputFolder> folder_;
};

// One flight of a campaign's --case, as NAME-{events.jsonl,telemetry.csv,summary.json,
// ground_track.svg}: the track drawn on `drawn` with the waypoints given.
void write_case_flight(OutputFolder& out, const std::string& name, const sim::FlightResult& r, const world::World& drawn,
                       const std::vector<geometry::Vec3>& waypoints, const report::GroundTrackOptions& track);

}  // namespace mavoid::apps
