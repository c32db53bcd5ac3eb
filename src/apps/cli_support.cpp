#include "cli_support.hpp"

#include <cmath>
#include <sstream>

#include <fmt/format.h>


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
  if (std::abs((*v)[0]) > 1e6 || std::abs((*v)[1]) > 1e6 || (*v)[2] < -1000.0 || (*v)[2] > 20000.0)
    throw BadInput{fmt::format("{} '{}': out of range: |N| and |E| at most 1e6 m, ALT in [-1000, 20000] m", option, text)};
  return geometry::ned_from((*v)[0], (*v)[1], (*v)[2]);
}

namespace {
std::vector<std::string>& command_line_store() {
  static std::vector<std::string> args;
  return args;
}
}  // namespace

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
