#include "cli_support.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>

#include <fmt/format.h>

#include "mavoid/io/flight_records.hpp"
#include "mavoid/io/path_export.hpp"


namespace mavoid::apps {

std::optional<std::vector<double>> parse_numbers(const std::string& text, std::size_t min_n, std::size_t max_n) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(v)) return std::nullopt;
      out.push_back(v);
    } catch (...) {
      return std::nullopt;
    }
  }
  if (out.size() < min_n || out.size() > max_n) return std::nullopt;
  return out;
}

geometry::Vec3 parse_point(const std::string& text, const char* option) {
  const auto v = parse_numbers(text, 3, 3);
  if (!v) throw BadInput{fmt::format("{} '{}': expected N,E,ALT in metres, three finite numbers", option, text)};
  if (std::string why = io::waypoint_out_of_range((*v)[0], (*v)[1], (*v)[2]); !why.empty())
    throw BadInput{fmt::format("{} '{}': {}", option, text, why)};
  return geometry::ned_from((*v)[0], (*v)[1], (*v)[2]);
}

namespace {

// The value as a finite double, or an empty optional: the whole text must be one decimal
// number (from_chars: no hexadecimal, no leading '+' or space; "1e-320" is a number, 1e309 not).
std::optional<double> strict_double(const std::string& text) {
  double v = 0.0;
  const char* first = text.c_str();
  const char* last = first + text.size();
  const auto [end, ec] = std::from_chars(first, last, v, std::chars_format::general);
  if (text.empty() || end != last || ec == std::errc::invalid_argument || !std::isfinite(v)) return std::nullopt;
  // Out of range is overflow (refused) or underflow (a number next to 0, taken); from_chars
  // leaves v untouched in both cases, strtod tells them apart.
  if (ec == std::errc::result_out_of_range) {
    const double near = std::strtod(text.c_str(), nullptr);
    if (!std::isfinite(near) || std::abs(near) > 1.0) return std::nullopt;
    return near;
  }
  return v;
}

// Plain digits (with a '-' where allowed) as the exact 64-bit integer, or an empty optional.
template <class Int>
std::optional<Int> strict_integer(const std::string& text) {
  Int v = 0;
  const char* first = text.c_str();
  const char* last = first + text.size();
  const auto [end, ec] = std::from_chars(first, last, v);
  if (text.empty() || end != last || ec != std::errc()) return std::nullopt;
  return v;
}

CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (!strict_double(text)) return fmt::format("'{}' is not a finite decimal number", text);
        return "";
      },
      "FINITE");
}

// Whole numbers: digits exactly as 64-bit integers; a decimal or exponent form ("1e9") when it
// is a whole number up to 2^53, where doubles are exact.
CLI::Validator whole_number(bool allow_negative) {
  return CLI::Validator(
      [allow_negative](std::string& text) -> std::string {
        const std::string range = allow_negative ? "from -2^63 to 2^63 - 1" : "from 0 to 2^64 - 1";
        if (allow_negative ? strict_integer<std::int64_t>(text).has_value() : strict_integer<std::uint64_t>(text).has_value())
          return "";
        constexpr double kLargestExact = 9007199254740992.0;  // 2^53
        const auto v = strict_double(text);
        if (!v || std::floor(*v) != *v || std::abs(*v) > kLargestExact || (!allow_negative && (*v < 0.0 || text.front() == '-')))
          return fmt::format("'{}' is not a whole number {}", text, range);
        text = fmt::format("{:.0f}", *v);
        return "";
      },
      allow_negative ? "INTEGER" : "COUNT");
}

void harden(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    const std::string type = opt->get_type_name();
    if (type == "FLOAT") opt->transform(finite_number());
    else if (type == "UINT") opt->transform(whole_number(false));
    else if (type == "INT") opt->transform(whole_number(true));
  }
  for (CLI::App* sub : app.get_subcommands({})) harden(*sub);
}

std::vector<std::string>& command_line_store() {
  static std::vector<std::string> args;
  return args;
}
}  // namespace

void harden_numeric_options(CLI::App& app) { harden(app); }

void set_command_line(int argc, const char* const* argv) {
  command_line_store().assign(argv, argv + argc);
}
const std::vector<std::string>& command_line() { return command_line_store(); }

OutputFolder::OutputFolder(const std::string& target, const std::vector<std::string>& inputs, bool force) {
  io::OutputFolderOptions options;
  options.inputs = inputs;
  options.force = force;
  options.command_line = command_line();
  std::string error;
  folder_ = io::OutputFolder::open(target, options, &error);
  if (!folder_) throw BadInput{error};
}

void OutputFolder::write(const std::string& name, const std::string& content) {
  std::string error;
  if (!folder_->write(name, content, &error)) throw BadInput{fmt::format("--out {}: {}", target().string(), error)};
}

bool OutputFolder::commit(io::RunOutcome outcome) {
  std::string error;
  io::CommitOutcome what = io::CommitOutcome::kWritten;
  if (!folder_->commit(outcome, &what, &error)) throw BadInput{error};
  return what == io::CommitOutcome::kWritten;
}

void write_case_flight(OutputFolder& out, const std::string& name, const sim::FlightResult& r, const world::World& drawn,
                       const std::vector<geometry::Vec3>& waypoints, const report::GroundTrackOptions& track) {
  const io::FlightInfo info;
  out.write(name + "-events.jsonl", io::events_jsonl(r));
  out.write(name + "-telemetry.csv", io::telemetry_csv(r));
  out.write(name + "-summary.json", io::summary_json(r, info).dump(2) + "\n");
  out.write(name + "-ground_track.svg", report::render_ground_track_svg(drawn, r, waypoints, track));
}

}  // namespace mavoid::apps
