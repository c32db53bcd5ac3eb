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

// Altitude along leg (a -> b) at horizontal distance s from a.
double leg_altitude(const Vec3& a, const Vec3& b, double s) {
  const double length = (geometry::horizontal(b) - geometry::horizontal(a)).norm();
  if (length <= 0.0) return geometry::altitude_of(b);
  const double t = std::clamp(s / length, 0.0, 1.0);
  return geometry::altitude_of(a) + t * (geometry::altitude_of(b) - geometry::altitude_of(a));
}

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
  for (std::size_t i = 1; i < w.size(); ++i) {
    if ((geometry::horizontal(w[i]) - geometry::horizontal(w[i - 1])).norm() < 1e-6)
      return fmt::format("waypoints {} and {} are at the same horizontal position", i - 1 - offset, i - offset);
  }

  auto push_line = [&](const Vec2& a, const Vec2& b, double alt_a, double alt_b, const Vec2& dir,
                       std::size_t leg) {
    ManagedPiece piece;
    piece.path.kind = PathKind::kLine;
    piece.path.origin_ne_m = a;
    piece.path.direction_ne = dir;
    piece.segment = {a, b};
    piece.start_ne_m = a;
    piece.end_ne_m = b;
    piece.end_normal = dir;
    piece.start_alt_m = alt_a;
    piece.end_alt_m = alt_b;
    piece.length_m = (b - a).norm();
    piece.leg = leg - offset;
    pieces_.push_back(piece);
  };
  auto push_arc = [&](const Arc2& arc, double alt_a, double alt_b, std::size_t leg, int corner_piece) {
    ManagedPiece piece;
    piece.is_arc = true;
    piece.arc = arc;
    piece.path.kind = PathKind::kOrbit;
    piece.path.center_ne_m = arc.center;
    piece.path.radius_m = arc.radius_m;
    piece.path.orbit_direction = arc.sweep_rad >= 0.0 ? 1 : -1;
    piece.start_ne_m = arc.start();
    piece.end_ne_m = arc.end();
    piece.end_normal = arc_tangent(arc, arc.start_angle_rad + arc.sweep_rad);
    piece.start_alt_m = alt_a;
    piece.end_alt_m = alt_b;
    piece.length_m = arc.length();
    piece.leg = leg - offset;
    piece.corner_piece = corner_piece;
    pieces_.push_back(piece);
  };

  Vec2 cursor = geometry::horizontal(w.front());
  double cursor_alt = geometry::altitude_of(w.front());
  for (std::size_t i = 1; i < w.size(); ++i) {
    const Vec2 prev = geometry::horizontal(w[i - 1]);
    const Vec2 here = geometry::horizontal(w[i]);
    const Vec2 dir_in = (here - prev).normalized();
    const double leg_length = (here - prev).norm();
    if (i + 1 == w.size()) {
      push_line(cursor, here, cursor_alt, geometry::altitude_of(w[i]), dir_in, i);
      break;
    }
    const Vec2 next = geometry::horizontal(w[i + 1]);
    const Vec2 dir_out = (next - here).normalized();
    const planning::Corner corner = planning::kappa_corner(here, dir_in, dir_out, r, kappa);
    const double leg_out = (next - here).norm();
    const double room_in = leg_length - (cursor - prev).norm();  // what the previous corner left
    if (!std::isfinite(corner.extent_m) || corner.extent_m > room_in + 1e-6 || corner.extent_m > leg_out + 1e-6)
      return fmt::format("the corner at waypoint {} ({:.0f} deg turn) needs {:.0f} m of each leg at a {:.0f} m turn radius, "
                         "but its legs leave {:.0f} m and {:.0f} m",
                         i - offset, geometry::rad_to_deg(corner.turn_angle_rad), corner.extent_m, r, room_in, leg_out);
    if (corner.arc_count == 0) {  // straight through
      push_line(cursor, here, cursor_alt, geometry::altitude_of(w[i]), dir_in, i);
      cursor = here;
      cursor_alt = geometry::altitude_of(w[i]);
      continue;
    }
    const double entry_alt = leg_altitude(w[i - 1], w[i], leg_length - corner.extent_m);
    const double exit_alt = leg_altitude(w[i], w[i + 1], corner.extent_m);
    push_line(cursor, corner.entry, cursor_alt, entry_alt, dir_in, i);
    const double corner_length = corner.length_m();
    double done = 0.0;
    for (int k = 0; k < corner.arc_count; ++k) {
      const Arc2& arc = corner.arcs[static_cast<std::size_t>(k)];
      // Split arcs sweeping more than a half turn: a half-plane at the end of such an arc
      // would be crossed already at its start.
      const int parts = std::abs(arc.sweep_rad) > 0.9 * kPi ? 2 : 1;
      for (int part = 0; part < parts; ++part) {
        Arc2 sub = arc;
        sub.sweep_rad = arc.sweep_rad / parts;
        sub.start_angle_rad = arc.start_angle_rad + part * sub.sweep_rad;
        const double a0 = entry_alt + (exit_alt - entry_alt) * (corner_length > 0 ? done / corner_length : 1.0);
        done += sub.length();
        const double a1 = entry_alt + (exit_alt - entry_alt) * (corner_length > 0 ? done / corner_length : 1.0);
        push_arc(sub, a0, a1, i, k);
      }
    }
    cursor = corner.exit;
    cursor_alt = exit_alt;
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

double PathManager::distance_to_trajectory_m(const Vec2& p) const {
  auto distance_to = [&](const ManagedPiece& piece) {
    return piece.is_arc ? geometry::distance(piece.arc, p) : geometry::distance(piece.segment, p);
  };
  // The pieces round the current one: a kappa-corner's pieces can be a few centimetres long,
  // so one step may pass two switch half-planes, and an aircraft inside a turn meets the next
  // piece before its half-plane. Measuring from the current piece alone read 0.4 m as 5.3 m.
  const std::size_t i = std::min(index_, pieces_.size() - 1);
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = i >= 2 ? i - 2 : 0; k <= std::min(i + 1, pieces_.size() - 1); ++k)
    d = std::min(d, distance_to(pieces_[k]));
  return d;
}

}  // namespace mavoid::flight
