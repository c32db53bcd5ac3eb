#include "cli_support.hpp"

#include <unistd.h>

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "mavoid/io/atomic_file.hpp"

namespace mavoid::apps {

namespace fs = std::filesystem;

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

OutputFolder::OutputFolder(const std::string& target) : target_(fs::absolute(target)) {
  staging_ = target_;
  staging_ += fmt::format(".tmp-{}", ::getpid());
  std::error_code ec;
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) throw BadInput{fmt::format("--out {}: cannot create {}: {}", target, staging_.string(), ec.message())};
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
}

void OutputFolder::write(const std::string& name, const std::string& content) {
  std::string error;
  if (!io::write_file_atomically((staging_ / name).string(), content, &error))
    throw BadInput{fmt::format("--out {}: {}", target_.string(), error)};
}

void OutputFolder::commit() {
  std::error_code ec;
  fs::path old = target_;
  old += fmt::format(".old-{}", ::getpid());
  const bool had = fs::exists(target_);
  if (had) fs::rename(target_, old, ec);
  if (ec) throw BadInput{fmt::format("--out {}: cannot replace it: {}", target_.string(), ec.message())};
  fs::rename(staging_, target_, ec);
  if (ec) throw BadInput{fmt::format("--out {}: cannot move the results into place: {}", target_.string(), ec.message())};
  committed_ = true;
  if (had) fs::remove_all(old, ec);
}

}  // namespace mavoid::apps
