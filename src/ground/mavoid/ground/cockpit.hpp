#pragma once
// The Virtual Cockpit's logic (§II), without its server and page: the ground station's link
// to the vehicle (link::GroundLink), the world map, the a priori planner run for the page, and
// what the page is told. Pure and single-threaded: frames and the page's requests in; frames,
// the page's events and the state out; the clock given as now_s. The cockpit server
// (src/apps) adds the socket, the HTTP side and the threads, and serialises calls.
//
// Positions for the page are in the world's local frame (north, east, altitude up, metres),
// converted from the vehicle's WGS-84 through the world's origin.
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mavoid/link/ground_link.hpp"
#include "mavoid/planning/rrt.hpp"
#include "mavoid/world/geodetic.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::ground {

struct CockpitParams {
  link::GroundLinkParams link;
  planning::PlannerParams planner;     // for the plans made from the page
  std::uint64_t planner_seed = 1;
  std::size_t max_track_points = 6000;  // the flown track kept for a page that opens late
  std::size_t max_laser_points = 2000;
  std::size_t max_sides = 255;          // per decision
};
std::string validate(const CockpitParams& params);

// The most waypoints a page may ask a plan through before its goal.
inline constexpr std::size_t kMaxVia = 50;

// The terrain as the page draws it: heights sampled at most max_posts_per_side posts along the
// longer side of the world's bounds (never closer than the raster's own post spacing), exact on
// the bilinear surface at each post, with the surface's least and greatest height over the
// bounds for the colour scale. {"type": "none", "height_m"} over flat ground. The raster itself (up to
// millions of posts) stays on the server: the page needs a picture, not the planner's surface.
// {"north_min_m", "east_min_m", "step_m", "rows", "cols", "heights_m" (row-major, north from
// north_min_m, east from east_min_m), "min_m", "max_m"}.
nlohmann::json terrain_view(const world::World& map, std::size_t max_posts_per_side = 257);

class Cockpit {
 public:
  // map: the a priori world (outlives the cockpit); frame: its local frame.
  Cockpit(const world::World& map, const world::LocalFrame& frame, const CockpitParams& params);

  void receive(const link::Frame& frame, double now_s);
  void tick(double now_s);
  [[nodiscard]] std::vector<link::EncodedFrame>& outgoing() { return link_.outgoing(); }

  // Events for the page as they happen, each {"type": ..., ...}: "point" (a laser point stored),
  // "beam" (a laser shot), "decision" (with its sides), "text", "command" (an outcome),
  // "mission" (a transfer's end), "plan" (a plan made).
  std::function<void(const nlohmann::json&)> on_event;

  // The page's request, checked field by field: {"op": "plan" (goal, optional start, via
  // waypoints and altitude_m) | "upload" | "download" |
  // "start" | "pause" | "resume" | "loiter" | "auto" | "home" | "popup", ...}. The answer is
  // {"ok": true, ...} or {"ok": false, "error": "which field, what is allowed"}. "plan" runs the
  // planner (bounded by the planner's own budget), here, on the caller's thread.
  nlohmann::json request(const nlohmann::json& body, double now_s);

  // What the page shows now: the link and its age, the vehicle's mode, position, attitude,
  // speeds, mission item, home; small enough to send at 10 Hz.
  [[nodiscard]] nlohmann::json state(double now_s) const;
  // Everything a page that opens now needs once: the track flown, the points stored, the last
  // decision, the plan and the mission downloaded.
  [[nodiscard]] nlohmann::json history() const;

  [[nodiscard]] const link::GroundLink& link() const { return link_; }
  // GLOBAL_POSITION_INTs heard so far: a new one is what the page's state waits for.
  [[nodiscard]] std::uint64_t positions_heard() const { return positions_heard_; }
  [[nodiscard]] const std::vector<geometry::Vec3>& planned_path() const { return plan_; }

 private:
  void emit(nlohmann::json event);
  void on_message(const link::Message& message);
  [[nodiscard]] std::optional<geometry::Vec3> vehicle_ned() const;
  [[nodiscard]] double home_alt_amsl_m() const;
  nlohmann::json make_plan(const nlohmann::json& body);
  nlohmann::json command(std::uint16_t cmd, const std::array<float, 7>& params, double now_s, const char* what);

  const world::World& map_;
  const world::LocalFrame& frame_;
  CockpitParams p_;
  link::GroundLink link_;
  std::deque<geometry::Vec3> track_;
  std::deque<geometry::Vec3> points_;
  std::vector<geometry::Vec3> plan_;           // waypoints of the last plan made, start first
  std::vector<geometry::Vec3> uploaded_plan_;  // ... and of the last one sent to the vehicle
  std::vector<geometry::Vec2> plan_trajectory_;
  nlohmann::json decision_;                   // the decision being gathered (its sides come after)
  nlohmann::json last_decision_;
  link::GroundLink::Transfer last_transfer_ = link::GroundLink::Transfer::kIdle;
  double now_s_ = 0.0;
  std::uint64_t positions_heard_ = 0;
};

}  // namespace mavoid::ground
