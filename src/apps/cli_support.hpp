#pragma once
// Small pieces shared by the mavoid subcommands: number lists from the command line, the
// default geodetic origin, bad-input errors, and the output folder written atomically.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mavoid/geometry/vec.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::apps {

// BYU campus, Provo, Utah, where the paper flew (§VII): the origin of generated cities, so that
// their waypoints can be written as GPS coordinates.
inline constexpr world::GeoOrigin kDefaultOrigin{40.2466, -111.6493, 1400.0};

// Bad input from the user: the message names the option or file; the command exits 2.
struct BadInput {
  std::string message;
};

// "a,b,c" as between min_n and max_n finite numbers, or nullopt.
std::optional<std::vector<double>> parse_numbers(const std::string& text, std::size_t min_n, std::size_t max_n);
// "N,E,ALT" in metres as an NED point; throws BadInput naming the option.
geometry::Vec3 parse_point(const std::string& text, const char* option);

// Writes every file into a fresh folder beside the target, then swaps it into place, so that
// an interrupted run never leaves a folder that looks complete.
class OutputFolder {
 public:
  explicit OutputFolder(const std::string& target);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  void write(const std::string& name, const std::string& content);
  void commit();
  [[nodiscard]] std::filesystem::path target() const { return target_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace mavoid::apps
