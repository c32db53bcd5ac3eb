#include "cli_support.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <fmt/format.h>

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

// The value as a finite double, or an empty optional: the whole text must be the number.
std::optional<double> strict_double(const std::string& text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front())) != 0) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (!strict_double(text)) return fmt::format("'{}' is not a finite number", text);
        return "";
      },
      "FINITE");
}

// Whole numbers up to 2^53 (exactly representable, so "1e9" means 1000000000 exactly).
CLI::Validator whole_number(bool allow_negative) {
  return CLI::Validator(
      [allow_negative](std::string& text) -> std::string {
        constexpr double kLargest = 9007199254740992.0;  // 2^53
        const std::string range = allow_negative ? "from -2^53 to 2^53" : "from 0 to 2^53";
        const auto v = strict_double(text);
        if (!v || std::floor(*v) != *v || std::abs(*v) > kLargest || (!allow_negative && (*v < 0.0 || text.front() == '-')))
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

}  // namespace mavoid::apps
