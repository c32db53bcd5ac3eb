#pragma once
// The path manager: turns a waypoint mission into the pieces the follower flies, the straight
// legs shortened by each corner's extent and the kappa-trajectory arcs of paper §III.C at every
// corner (the geometry the planner checked, planning::kappa_corner), and switches from one
// piece to the next when the aircraft crosses the half-plane at the piece's end (Beard and
// McLain, "Small Unmanned Aircraft" §11.2). Allocates only in load().
#include <limits>
#include <string>
#include <vector>

#include "mavoid/flight/path_follower.hpp"
#include "mavoid/geometry/arc.hpp"
#include "mavoid/geometry/segment.hpp"
#include "mavoid/planning/kappa.hpp"

namespace mavoid::flight {

struct ManagedPiece {
  FollowPath path;
  bool is_arc = false;
  geometry::Segment2 segment;    // the line piece's extent
  geometry::Arc2 arc;            // the arc piece
  Vec2 end_ne_m{Vec2::Zero()};   // the half-plane through this point...
  Vec2 end_normal{Vec2::Zero()}; // ...with this normal ends the piece
  Vec2 start_ne_m{Vec2::Zero()};
  double start_alt_m = 0.0, end_alt_m = 0.0;  // altitude commanded at both ends
  double length_m = 0.0;
  std::size_t leg = 0;           // waypoint index flown towards (1 = first leg's end)
  int corner_piece = -1;         // -1 on a leg; else which arc of the corner at waypoint `leg`
};

// The horizontal distance from p to a kappa-trajectory flown at piece `index`: the least over
// the pieces round it (a corner's pieces can be a few centimetres long, so one step may pass two
// switch half-planes, and an aircraft inside a turn meets the next piece before its half-plane;
// measuring from the current piece alone read 0.4 m as 5.3 m). Infinity without pieces.
double distance_to_trajectory_m(const std::vector<ManagedPiece>& pieces, std::size_t index, const Vec2& p);

class PathManager {
 public:
  // Builds the pieces. Empty string or the reason (fewer than two waypoints, a zero-length leg,
  // a turn the corner geometry cannot hold).
  // With arrival_heading_rad finite, the aircraft arrives at the first waypoint on that
  // heading: the corner there is flown too (planning::point_before_start), and the first
  // piece is its first arc.
  std::string load(const std::vector<Vec3>& waypoints_ned, double turn_radius_m, double kappa,
                   double arrival_heading_rad = std::numeric_limits<double>::quiet_NaN());
  // Advances past every piece whose end half-plane the position has crossed, or comes within
  // lead_m of (turn anticipation: the bank needed on the next piece takes time to build);
  // returns how many switches happened (0 usually).
  int update(const Vec2& position_ne_m, double lead_m = 0.0);
  [[nodiscard]] bool finished() const { return index_ >= pieces_.size(); }
  [[nodiscard]] const ManagedPiece& current() const;
  [[nodiscard]] std::size_t index() const { return index_; }
  [[nodiscard]] const std::vector<ManagedPiece>& pieces() const { return pieces_; }
  // Commanded altitude at a horizontal position on the current piece (interpolated between the
  // piece's end altitudes by progress along it), and the climb gradient there (dh/ds).
  [[nodiscard]] double altitude_cmd_m(const Vec2& position_ne_m, double* gradient = nullptr) const;
  // Horizontal distance from the position to the current piece's geometry (line or arc).
  [[nodiscard]] double distance_to_current_m(const Vec2& position_ne_m) const;
  // Distance to the trajectory round the current piece: the nearer of the current and the
  // previous piece, since with turn anticipation the aircraft starts a piece just before it.
  [[nodiscard]] double distance_to_trajectory_m(const Vec2& position_ne_m) const;
  // Horizontal distance from a point to the pieces still to fly, from the current one on until
  // horizon_m of their length beyond the aircraft's position is covered (infinity when
  // finished): is an obstacle on the path ahead?
  [[nodiscard]] double distance_ahead_m(const Vec2& point_ne_m, const Vec2& position_ne_m, double horizon_m) const;
  // The point distance_m further along the pieces than the position's place on the current
  // piece (what the trajectory scan looks at); false past the last piece.
  bool point_ahead(const Vec2& position_ne_m, double distance_m, Vec2* out) const;
  // How far along the current piece the position is (projected, within the piece), metres.
  [[nodiscard]] double progress_m(const Vec2& position_ne_m) const;
  // The current piece's direction of travel at the position (unit; the arc's tangent there).
  [[nodiscard]] Vec2 tangent_at(const Vec2& position_ne_m) const;
  // Storage for missions of up to this many waypoints, so that later loads allocate nothing
  // (the reactive planner's avoidance paths are loaded in flight).
  void reserve(std::size_t waypoints);

 private:
  std::vector<ManagedPiece> pieces_;
  std::vector<Vec3> scratch_;
  std::vector<planning::FlownPiece> trajectory_;  // kappa_trajectory's, reused
  std::size_t index_ = 0;
};

}  // namespace mavoid::flight
