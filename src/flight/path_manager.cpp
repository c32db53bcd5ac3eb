#include "mavoid/flight/path_manager.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "mavoid/planning/flight_constraints.hpp"
#include "mavoid/planning/kappa.hpp"

namespace mavoid::flight {

namespace {

using geometry::Arc2;
using geometry::kPi;

Vec2 arc_tangent(const Arc2& arc, double angle_rad) {
  const double sign = arc.sweep_rad >= 0.0 ? 1.0 : -1.0;
  return sign * Vec2{-std::sin(angle_rad), std::cos(angle_rad)};
}

}  // namespace

std::string PathManager::load(const std::vector<Vec3>& waypoints_in, double r, double kappa,
                              double arrival_heading_rad) {
  pieces_.clear();
  index_ = 0;
  if (waypoints_in.size() < 2) return "a mission needs at least two waypoints";
  if (!(r > 0.0) || !std::isfinite(r)) return fmt::format("turn radius {} m must be positive", r);
  // The working copy reuses its storage: reserve() once and later loads allocate nothing.
  std::vector<Vec3>& w = scratch_;
  const bool arrival = std::isfinite(arrival_heading_rad);
  w.clear();
  if (arrival) {
    w.push_back(planning::point_before_start(waypoints_in[0], arrival_heading_rad, r));
  }
  w.insert(w.end(), waypoints_in.begin(), waypoints_in.end());
  const std::size_t offset = arrival ? 1 : 0;  // built index - offset = mission index

  if (std::string m = planning::kappa_trajectory(w, r, kappa, trajectory_, {true, offset}); !m.empty()) {
    pieces_.clear();
    return m;
  }
  for (const planning::FlownPiece& f : trajectory_) {
    ManagedPiece piece;
    piece.is_arc = f.is_arc;
    piece.leg = f.leg;
    piece.corner_piece = f.corner_piece;
    piece.start_alt_m = f.start_alt_m;
    piece.end_alt_m = f.end_alt_m;
    piece.length_m = f.length_m();
    if (f.is_arc) {
      piece.arc = f.arc;
      piece.path.kind = PathKind::kOrbit;
      piece.path.center_ne_m = f.arc.center;
      piece.path.radius_m = f.arc.radius_m;
      piece.path.orbit_direction = f.arc.sweep_rad >= 0.0 ? 1 : -1;
      piece.start_ne_m = f.arc.start();
      piece.end_ne_m = f.arc.end();
      piece.end_normal = arc_tangent(f.arc, f.arc.start_angle_rad + f.arc.sweep_rad);
    } else {
      piece.path.kind = PathKind::kLine;
      piece.path.origin_ne_m = f.segment.a;
      piece.path.direction_ne = f.direction_ne;
      piece.segment = f.segment;
      piece.start_ne_m = f.segment.a;
      piece.end_ne_m = f.segment.b;
      piece.end_normal = f.direction_ne;
    }
    pieces_.push_back(piece);
  }
  if (arrival) {
    // The aircraft starts at the first arc of the corner at the mission's first waypoint,
    // the point the planner checked from.
    if (!pieces_.empty() && !pieces_.front().is_arc) pieces_.erase(pieces_.begin());
  }
  return {};
}

void PathManager::reserve(std::size_t waypoints) {
  scratch_.reserve(waypoints + 1);
  // Per corner: the leg before it and at most three arcs, each split in two.
  pieces_.reserve(7 * (waypoints + 1));
  trajectory_.reserve(7 * (waypoints + 1));
}

double PathManager::progress_m(const Vec2& p) const {
  const ManagedPiece& piece = current();
  double along = 0.0;
  if (piece.is_arc) {
    const double angle = std::atan2(p.y() - piece.arc.center.y(), p.x() - piece.arc.center.x());
    along = geometry::wrap_pi(angle - piece.arc.start_angle_rad) * (piece.arc.sweep_rad >= 0 ? 1.0 : -1.0) * piece.arc.radius_m;
  } else {
    along = (p - piece.start_ne_m).dot(piece.path.direction_ne);
  }
  return std::clamp(along, 0.0, piece.length_m);
}

Vec2 PathManager::tangent_at(const Vec2& p) const {
  const ManagedPiece& piece = current();
  if (!piece.is_arc) return piece.path.direction_ne;
  const double angle = std::atan2(p.y() - piece.arc.center.y(), p.x() - piece.arc.center.x());
  return arc_tangent(piece.arc, angle);
}

double PathManager::distance_ahead_m(const Vec2& point, const Vec2& position, double horizon_m) const {
  double nearest = std::numeric_limits<double>::infinity();
  if (finished()) return nearest;
  // The horizon runs from the aircraft's place on the current piece, not from the piece's start.
  double covered = -progress_m(position);
  for (std::size_t i = index_; i < pieces_.size() && covered <= horizon_m; ++i) {
    const ManagedPiece& piece = pieces_[i];
    nearest = std::min(nearest, piece.is_arc ? geometry::distance(piece.arc, point) : geometry::distance(piece.segment, point));
    covered += piece.length_m;
  }
  return nearest;
}

bool PathManager::point_ahead(const Vec2& position, double distance_m, Vec2* out) const {
  if (finished()) return false;
  double remaining = distance_m + progress_m(position);
  for (std::size_t i = index_; i < pieces_.size(); ++i) {
    const ManagedPiece& piece = pieces_[i];
    if (remaining <= piece.length_m) {
      const double f = piece.length_m > 1e-9 ? remaining / piece.length_m : 1.0;
      *out = piece.is_arc ? piece.arc.at(f) : Vec2(piece.segment.a + f * (piece.segment.b - piece.segment.a));
      return true;
    }
    remaining -= piece.length_m;
  }
  return false;
}

int PathManager::update(const Vec2& p, double lead_m) {
  int switches = 0;
  while (index_ < pieces_.size()) {
    const ManagedPiece& piece = pieces_[index_];
    // No anticipation at the last waypoint: the flight ends there, not before it.
    const double lead = index_ + 1 < pieces_.size() ? lead_m : 0.0;
    if ((p - piece.end_ne_m).dot(piece.end_normal) < -lead) break;
    ++index_;
    ++switches;
  }
  return switches;
}

const ManagedPiece& PathManager::current() const {
  return pieces_[std::min(index_, pieces_.size() - 1)];
}

double PathManager::altitude_cmd_m(const Vec2& p, double* gradient) const {
  const ManagedPiece& piece = current();
  if (finished()) {
    if (gradient) *gradient = 0.0;
    return piece.end_alt_m;
  }
  double fraction = 1.0;
  if (piece.length_m > 1e-9) {
    if (piece.is_arc) {
      const double angle = std::atan2(p.y() - piece.arc.center.y(), p.x() - piece.arc.center.x());
      const double travelled = geometry::wrap_pi(angle - piece.arc.start_angle_rad) *
                               (piece.arc.sweep_rad >= 0 ? 1.0 : -1.0);
      fraction = travelled / std::abs(piece.arc.sweep_rad);
    } else {
      fraction = (p - piece.start_ne_m).dot(piece.path.direction_ne) / piece.length_m;
    }
  }
  fraction = std::clamp(fraction, 0.0, 1.0);
  if (gradient) *gradient = piece.length_m > 1e-9 ? (piece.end_alt_m - piece.start_alt_m) / piece.length_m : 0.0;
  return piece.start_alt_m + fraction * (piece.end_alt_m - piece.start_alt_m);
}

double PathManager::distance_to_current_m(const Vec2& p) const {
  const ManagedPiece& piece = current();
  return piece.is_arc ? geometry::distance(piece.arc, p) : geometry::distance(piece.segment, p);
}

double distance_to_trajectory_m(const std::vector<ManagedPiece>& pieces, std::size_t index, const Vec2& p) {
  auto distance_to = [&](const ManagedPiece& piece) {
    return piece.is_arc ? geometry::distance(piece.arc, p) : geometry::distance(piece.segment, p);
  };
  double d = std::numeric_limits<double>::infinity();
  if (pieces.empty()) return d;
  const std::size_t i = std::min(index, pieces.size() - 1);
  for (std::size_t k = i >= 2 ? i - 2 : 0; k <= std::min(i + 1, pieces.size() - 1); ++k) d = std::min(d, distance_to(pieces[k]));
  return d;
}

double PathManager::distance_to_trajectory_m(const Vec2& p) const { return flight::distance_to_trajectory_m(pieces_, index_, p); }

}  // namespace mavoid::flight
