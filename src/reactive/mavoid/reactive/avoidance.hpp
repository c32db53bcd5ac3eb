#pragma once
// The reactive planner of paper §IV.B, its six steps, with the triangles read as paper-notes §4
// does and the tracking-point estimate of eqs. 11-13 corrected (paper-notes §2):
//  1. psi_d, the course the path follower commands toward the current waypoint path (given);
//  2. points behind the aircraft or farther than 1.25 triangle_length are left out;
//  3. round each point an isosceles triangle, its odd angle's bisector along psi_d: the apex
//     triangle_length before the point, the base through the point perpendicular to psi_d and
//     triangle_width wide in all (each side ends triangle_width/2 beside the point: our reading
//     of the unstated width, docs/reactive.md);
//  4. sides that cross another triangle are removed (all left sides are parallel, all right
//     sides too, so the outermost of each survive);
//  5. for each remaining side the point r where the aircraft can begin to track it: where its
//     turn circle meets the side (case 1), else its position projected on the side plus the
//     turn's arc and two turn radii (case 2); sides whose r lies beyond their end (beside the
//     obstacle) cannot be tracked in time and are dropped;
//  6. the side with the nearest r is chosen.
// Aircraft code: fixed capacity given at construction, no allocation and no exceptions in plan().
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mavoid/geometry/vec.hpp"

namespace mavoid::reactive {

using geometry::Vec2;

struct AvoidanceParams {
  double triangle_length_m = 90.0;  // Fig. 10: 90 m
  double triangle_width_m = 35.0;   // Fig. 10: 35 m (Fig. 12 flight: 55 m)
  double turn_radius_m = 30.0;      // r_t
};

struct AvoidanceSide {
  Vec2 apex{Vec2::Zero()};       // the side runs from the apex...
  Vec2 end{Vec2::Zero()};        // ...to the base corner beside the point
  std::uint32_t point = 0;       // index into the points given to plan()
  int side = 0;                  // -1 left of psi_d, +1 right
  bool crossed = false;          // removed in step 4
  bool trackable = false;        // survived step 5
  bool case_one = false;         // r from the turn circle (case 1) or the projection (case 2)
  Vec2 track_point{Vec2::Zero()};  // r
  double cost_m = 0.0;           // distance from the aircraft to r
};

struct AvoidanceDecision {
  enum class Status { kClear, kAvoid, kNoTrackableSide } status = Status::kClear;
  std::size_t points_considered = 0;   // after step 2
  std::size_t chosen = 0;              // index into sides(), when kAvoid
};

class AvoidancePlanner {
 public:
  // capacity: the most points one decision considers (the point memory's capacity).
  AvoidancePlanner(const AvoidanceParams& params, std::size_t capacity);
  // One decision. position and course_rad: the aircraft's; psi_d_rad: step 1's course.
  // points: horizontal obstacle points (hits), at most capacity of them are used.
  AvoidanceDecision plan(const Vec2& position, double course_rad, double psi_d_rad, const Vec2* points,
                         std::size_t count);
  // The sides considered by the last decision (two per point kept), for reports and pictures.
  [[nodiscard]] const std::vector<AvoidanceSide>& sides() const { return sides_; }
  [[nodiscard]] const AvoidanceParams& params() const { return params_; }
  // Whether the segment p-q crosses (step 4's test) a triangle of the last decision's kept
  // points, other than the one round skip_point: is a side flown earlier still open?
  [[nodiscard]] bool crosses_triangle(const Vec2& p, const Vec2& q, const Vec2& skip_point) const;

 private:
  AvoidanceParams params_;
  std::size_t capacity_;
  double psi_d_rad_ = 0.0;               // the last decision's
  std::vector<Vec2> kept_;               // step 2's points
  std::vector<std::uint32_t> kept_index_;
  std::vector<double> lateral_;          // their offset across psi_d, for the neighbour walk
  std::vector<std::uint32_t> order_;     // kept points sorted by lateral offset
  std::vector<AvoidanceSide> sides_;
};

// Step 5 alone: where an aircraft at position on course_rad with turn radius r_t begins to
// track the line through a toward b (flown from a to b). case_one tells which estimate it was.
Vec2 tracking_point(const Vec2& position, double course_rad, double turn_radius_m, const Vec2& a, const Vec2& b,
                    bool* case_one = nullptr);

}  // namespace mavoid::reactive
