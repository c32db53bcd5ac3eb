#include "mavoid/reactive/avoidance.hpp"

#include <algorithm>
#include <cmath>

namespace mavoid::reactive {

namespace {

using geometry::cross2;

// Proper or touching intersection of segments p1-p2 and q1-q2 (2-D).
bool segments_meet(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2) {
  const double d1 = cross2(q2 - q1, p1 - q1);
  const double d2 = cross2(q2 - q1, p2 - q1);
  const double d3 = cross2(p2 - p1, q1 - p1);
  const double d4 = cross2(p2 - p1, q2 - p1);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return false;  // touching at ends (shared corners of identical triangles) does not block a side
}

bool inside_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  const double s1 = cross2(b - a, p - a), s2 = cross2(c - b, p - b), s3 = cross2(a - c, p - c);
  return (s1 > 0 && s2 > 0 && s3 > 0) || (s1 < 0 && s2 < 0 && s3 < 0);
}

// A segment is blocked by a triangle when it properly crosses one of its edges or lies inside it.
bool segment_crosses_triangle(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& l, const Vec2& r) {
  return segments_meet(p, q, a, l) || segments_meet(p, q, a, r) || segments_meet(p, q, l, r) ||
         inside_triangle(0.5 * (p + q), a, l, r);
}

}  // namespace

bool AvoidancePlanner::crosses_triangle(const Vec2& p, const Vec2& q, const Vec2& skip_point) const {
  const Vec2 u = geometry::unit_from_heading(psi_d_rad_);
  const Vec2 n = geometry::right_normal(u);
  const double half_width = 0.5 * params_.triangle_width_m;
  for (const Vec2& point : kept_) {
    if ((point - skip_point).squaredNorm() < 1e-12) continue;
    if (segment_crosses_triangle(p, q, point - params_.triangle_length_m * u, point - half_width * n,
                                 point + half_width * n))
      return true;
  }
  return false;
}

Vec2 tracking_point(const Vec2& p, double course, double r_t, const Vec2& a, const Vec2& b, bool* case_one) {
  const Vec2 dir = (b - a).normalized();
  const Vec2 heading = geometry::unit_from_heading(course);
  // Turn toward the waypoint b: paper-notes §2, the sign of heading x (b - p), not u x (w2 - u).
  const double turn = cross2(heading, b - p) >= 0.0 ? 1.0 : -1.0;  // +1 right (clockwise), -1 left
  const Vec2 centre = p + r_t * turn * geometry::right_normal(heading);
  // Case 1: the turn circle meets the line a + s dir; parametric form, both roots (eqs. 11-13
  // corrected: the slope form fails for lines parallel to north).
  const Vec2 f = a - centre;
  const double bq = f.dot(dir);
  const double disc = bq * bq - (f.squaredNorm() - r_t * r_t);
  if (disc >= 0.0) {
    const double root = std::sqrt(disc);
    // The aircraft's angle on the circle, and each root's angle reached going round in the
    // turn's direction; the first reached whose tangent runs along the line is r.
    const double start = std::atan2(p.y() - centre.y(), p.x() - centre.x());
    double best_turn = 1e300;
    Vec2 best{Vec2::Zero()};
    for (const double s : {-bq - root, -bq + root}) {
      const Vec2 x = a + s * dir;
      const double angle = std::atan2(x.y() - centre.y(), x.x() - centre.x());
      const double swept = geometry::wrap_two_pi(turn * (angle - start));
      const Vec2 tangent = turn * Vec2{-std::sin(angle), std::cos(angle)};
      if (tangent.dot(dir) < 0.0) continue;  // crossing the line against it: not tracking it
      if (swept < best_turn) {
        best_turn = swept;
        best = x;
      }
    }
    if (best_turn < 1e300) {
      if (case_one) *case_one = true;
      return best;
    }
  }
  // Case 2: the projection on the line plus the turn's arc (the heading change to fly
  // parallel to the line, on the turn circle) and two turn radii.
  if (case_one) *case_one = false;
  const double s_proj = (p - a).dot(dir);
  const double change = std::abs(geometry::wrap_pi(geometry::heading_of(dir) - course));
  return a + (s_proj + r_t * change + 2.0 * r_t) * dir;
}

AvoidancePlanner::AvoidancePlanner(const AvoidanceParams& params, std::size_t capacity)
    : params_(params), capacity_(capacity) {
  kept_.reserve(capacity);
  kept_index_.reserve(capacity);
  lateral_.reserve(capacity);
  order_.reserve(capacity);
  sides_.reserve(2 * capacity);
}

AvoidanceDecision AvoidancePlanner::plan(const Vec2& p, double course, double psi_d, const Vec2* points,
                                         std::size_t count) {
  AvoidanceDecision decision;
  kept_.clear();
  kept_index_.clear();
  lateral_.clear();
  order_.clear();
  sides_.clear();
  psi_d_rad_ = psi_d;
  const Vec2 u = geometry::unit_from_heading(psi_d);
  const Vec2 n = geometry::right_normal(u);
  const Vec2 ahead = geometry::unit_from_heading(course);
  const double length = params_.triangle_length_m;
  const double half_width = 0.5 * params_.triangle_width_m;

  // Step 2.
  const double reach2 = (1.25 * length) * (1.25 * length);
  for (std::size_t i = 0; i < count && kept_.size() < capacity_; ++i) {
    const Vec2 d = points[i] - p;
    if (d.dot(ahead) < 0.0 || d.squaredNorm() > reach2) continue;
    kept_.push_back(points[i]);
    kept_index_.push_back(static_cast<std::uint32_t>(i));
    lateral_.push_back(points[i].dot(n));
    order_.push_back(static_cast<std::uint32_t>(kept_.size() - 1));
  }
  decision.points_considered = kept_.size();
  if (kept_.empty()) return decision;
  // Sorting a few hundred indices in place allocates nothing (std::sort is in-place).
  std::sort(order_.begin(), order_.end(), [&](std::uint32_t x, std::uint32_t y) { return lateral_[x] < lateral_[y]; });

  // Step 3: triangle k has apex q - L u and base corners q -+ (W/2) n.
  auto apex_of = [&](std::size_t k) { return Vec2(kept_[k] - length * u); };
  auto corner_of = [&](std::size_t k, int side) { return Vec2(kept_[k] + side * half_width * n); };

  // Step 4: a side is removed when it crosses another triangle. Triangles more than one
  // triangle width apart across psi_d cannot meet, so each side is tested only against its
  // neighbours in lateral order, nearest first, stopping at the first crossing.
  for (std::size_t oi = 0; oi < order_.size(); ++oi) {
    const std::size_t i = order_[oi];
    for (const int side : {-1, 1}) {
      AvoidanceSide s;
      s.apex = apex_of(i);
      s.end = corner_of(i, side);
      s.point = kept_index_[i];
      s.side = side;
      const auto crosses = [&](std::size_t j) {
        return segment_crosses_triangle(s.apex, s.end, apex_of(j), corner_of(j, -1), corner_of(j, 1));
      };
      for (std::size_t step = 1; step < order_.size() && !s.crossed; ++step) {
        bool any = false;
        if (oi >= step) {
          const std::size_t j = order_[oi - step];
          if (lateral_[i] - lateral_[j] <= params_.triangle_width_m) {
            any = true;
            s.crossed = crosses(j);
          }
        }
        if (!s.crossed && oi + step < order_.size()) {
          const std::size_t j = order_[oi + step];
          if (lateral_[j] - lateral_[i] <= params_.triangle_width_m) {
            any = true;
            s.crossed = crosses(j);
          }
        }
        if (!any) break;
      }
      sides_.push_back(s);
    }
  }

  // Steps 5 and 6.
  double best = 1e300;
  for (std::size_t k = 0; k < sides_.size(); ++k) {
    AvoidanceSide& s = sides_[k];
    if (s.crossed) continue;
    s.track_point = tracking_point(p, course, params_.turn_radius_m, s.apex, s.end, &s.case_one);
    const Vec2 dir = (s.end - s.apex).normalized();
    s.trackable = (s.track_point - s.apex).dot(dir) <= (s.end - s.apex).norm();
    s.cost_m = (s.track_point - p).norm();
    if (s.trackable && s.cost_m < best) {
      best = s.cost_m;
      decision.chosen = k;
    }
  }
  decision.status = best < 1e300 ? AvoidanceDecision::Status::kAvoid : AvoidanceDecision::Status::kNoTrackableSide;
  return decision;
}

}  // namespace mavoid::reactive
