#include "mavoid/planning/kappa.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace mavoid::planning {

using geometry::cross2;
using geometry::heading_of;
using geometry::kPi;
using geometry::right_normal;
using geometry::wrap_two_pi;

namespace {
constexpr double kStraightRad = 1e-9;

struct CornerFrame {
  double phi = 0.0;    // turn angle
  double turn = 1.0;   // +1 right (clockwise seen from above), -1 left
  Vec2 bisector;       // unit, into the turn
  Vec2 n_in;           // unit normals of the legs, into the turn
  Vec2 n_out;
};

CornerFrame frame_of(const Vec2& q_in, const Vec2& q_out) {
  CornerFrame f;
  f.phi = std::acos(std::clamp(q_in.dot(q_out), -1.0, 1.0));
  f.turn = cross2(q_in, q_out) >= 0.0 ? 1.0 : -1.0;
  f.n_in = f.turn * right_normal(q_in);
  f.n_out = f.turn * right_normal(q_out);
  const Vec2 b = q_out - q_in;
  f.bisector = b.norm() > 1e-12 ? Vec2(b.normalized()) : f.n_in;
  return f;
}

// Geometry of the three circles; `extent` is s, `centre_p` C_p, the others C_i and C_{i+1}.
struct Circles {
  double extent = 0.0;
  Vec2 c_prev, c_p, c_next;
};

Circles circles_of(const Vec2& w, const Vec2& q_in, const Vec2& q_out, const CornerFrame& f,
                   double r, double kappa) {
  Circles c;
  const Vec2 p = w + f.bisector * kappa_point_offset_m(f.phi, r, kappa);
  c.c_p = p + f.bisector * r;
  // C_{i+1}: radius r, centre r outside the outgoing leg, externally tangent to C_p; it meets
  // the leg kappa_extent_m from w (the closed form, so that both agree to the last bit).
  c.extent = kappa_extent_m(f.phi, r, kappa);
  c.c_next = w + c.extent * q_out - r * f.n_out;
  c.c_prev = w - c.extent * q_in - r * f.n_in;  // mirror image across the bisector
  return c;
}

Arc2 arc_between(const Vec2& centre, double r, const Vec2& from, const Vec2& to, double turn) {
  const double a0 = heading_of(from - centre);
  const double a1 = heading_of(to - centre);
  const double sweep = turn > 0.0 ? wrap_two_pi(a1 - a0) : -wrap_two_pi(a0 - a1);
  // A sweep within rounding of a full circle is an empty arc.
  const double clean = std::abs(std::abs(sweep) - 2.0 * kPi) < 1e-9 ? 0.0 : sweep;
  return Arc2{centre, r, a0, clean};
}
}  // namespace

double kappa_point_offset_m(double phi, double r, double kappa) {
  // Eq. 1: |w_i p| = kappa R (1 / cos(phi / 2) - 1).
  return kappa * r * (1.0 / std::cos(0.5 * phi) - 1.0);
}

double kappa_extent_m(double phi, double r, double kappa) {
  if (phi < kStraightRad) return 0.0;
  return kappa_extent_from_cos_m(std::cos(phi), r, kappa);
}

double kappa_extent_from_cos_m(double cos_phi, double r, double kappa) {
  // Half-angle identities avoid acos in the planner's inner loop.
  const double c = std::clamp(cos_phi, -1.0, 1.0);
  const double cos_half = std::sqrt(0.5 * (1.0 + c));
  const double sin_half = std::sqrt(0.5 * (1.0 - c));
  if (sin_half < 0.5 * kStraightRad) return 0.0;
  // In the frame of the outgoing leg, C_p's centre lies d_par along it and d_perp inside.
  const double dist_c = kappa * r * (1.0 / cos_half - 1.0) + r;  // |w - c_p|, eq. 1 plus R
  const double d_par = dist_c * sin_half;
  const double d_perp = dist_c * cos_half;
  return d_par + std::sqrt(std::max(0.0, 4.0 * r * r - (r + d_perp) * (r + d_perp)));
}

double Corner::length_m() const {
  double len = 0.0;
  for (int i = 0; i < arc_count; ++i) len += arcs[static_cast<std::size_t>(i)].length();
  return len;
}

Corner kappa_corner(const Vec2& w, const Vec2& q_in, const Vec2& q_out, double r, double kappa) {
  Corner corner;
  const CornerFrame f = frame_of(q_in, q_out);
  corner.turn_angle_rad = f.phi;
  if (f.phi < kStraightRad) {
    corner.entry = corner.exit = w;
    return corner;
  }
  const Circles c = circles_of(w, q_in, q_out, f, r, kappa);
  corner.extent_m = c.extent;
  corner.entry = w - c.extent * q_in;
  corner.exit = w + c.extent * q_out;
  const Vec2 m1 = 0.5 * (c.c_prev + c.c_p);
  const Vec2 m2 = 0.5 * (c.c_p + c.c_next);
  const Arc2 first = arc_between(c.c_prev, r, corner.entry, m1, -f.turn);
  const Arc2 middle = arc_between(c.c_p, r, m1, m2, f.turn);
  const Arc2 last = arc_between(c.c_next, r, m2, corner.exit, -f.turn);
  // At kappa = 1 the outer circles touch the legs where C_p does: their arcs are empty.
  if (std::abs(first.sweep_rad) * r < 1e-9 && std::abs(last.sweep_rad) * r < 1e-9) {
    corner.arc_count = 1;
    corner.arcs[0] = arc_between(c.c_p, r, corner.entry, corner.exit, f.turn);
  } else {
    corner.arc_count = 3;
    corner.arcs = {first, middle, last};
  }
  return corner;
}

namespace {
// Altitude along leg (a -> b) at horizontal distance s from a.
double leg_altitude(const Vec3& a, const Vec3& b, double s) {
  const double length = (geometry::horizontal(b) - geometry::horizontal(a)).norm();
  if (length <= 0.0) return geometry::altitude_of(b);
  const double t = std::clamp(s / length, 0.0, 1.0);
  return geometry::altitude_of(a) + t * (geometry::altitude_of(b) - geometry::altitude_of(a));
}
}  // namespace

std::string kappa_trajectory(const std::vector<Vec3>& w, double r, double kappa, std::vector<FlownPiece>& out,
                             const TrajectoryOptions& options) {
  out.clear();
  const std::size_t offset = options.index_offset;
  if (w.size() < 2) return "a mission needs at least two waypoints";
  if (!(r > 0.0) || !std::isfinite(r)) return fmt::format("turn radius {} m must be positive", r);
  for (std::size_t i = 1; i < w.size(); ++i) {
    if ((geometry::horizontal(w[i]) - geometry::horizontal(w[i - 1])).norm() < 1e-6)
      return fmt::format("waypoints {} and {} are at the same horizontal position", i - 1 - offset, i - offset);
  }
  const auto push_line = [&](const Vec2& a, const Vec2& b, double alt_a, double alt_b, const Vec2& dir, std::size_t leg) {
    FlownPiece piece;
    piece.segment = {a, b};
    piece.direction_ne = dir;
    piece.leg = leg - offset;
    piece.start_alt_m = alt_a;
    piece.end_alt_m = alt_b;
    out.push_back(piece);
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
    const Corner corner = kappa_corner(here, dir_in, dir_out, r, kappa);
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
      const int parts = options.split_long_arcs && std::abs(arc.sweep_rad) > 0.9 * geometry::kPi ? 2 : 1;
      for (int part = 0; part < parts; ++part) {
        FlownPiece piece;
        piece.is_arc = true;
        piece.arc = arc;
        piece.arc.sweep_rad = arc.sweep_rad / parts;
        piece.arc.start_angle_rad = arc.start_angle_rad + part * piece.arc.sweep_rad;
        piece.start_alt_m = entry_alt + (exit_alt - entry_alt) * (corner_length > 0 ? done / corner_length : 1.0);
        done += piece.arc.length();
        piece.end_alt_m = entry_alt + (exit_alt - entry_alt) * (corner_length > 0 ? done / corner_length : 1.0);
        piece.leg = i - offset;
        piece.corner_piece = k;
        out.push_back(piece);
      }
    }
    cursor = corner.exit;
    cursor_alt = exit_alt;
  }
  return {};
}

std::vector<FlownPiece> flown_path(const std::vector<Vec3>& waypoints, double r, double kappa) {
  std::vector<FlownPiece> pieces;
  if (kappa_trajectory(waypoints, r, kappa, pieces).empty() || waypoints.size() < 2) return pieces;
  // Not flyable at this radius: from the end of what is, straight through the rest.
  Vec2 cursor = geometry::horizontal(waypoints.front());
  std::size_t next = 1;
  if (!pieces.empty()) {
    cursor = pieces.back().is_arc ? pieces.back().arc.end() : pieces.back().segment.b;
    next = pieces.back().leg + (pieces.back().is_arc ? 1 : 0);
  }
  for (std::size_t i = std::max<std::size_t>(next, 1); i < waypoints.size(); ++i) {
    const Vec2 w = geometry::horizontal(waypoints[i]);
    if ((w - cursor).norm() < 1e-9) continue;
    FlownPiece piece;
    piece.segment = {cursor, w};
    piece.direction_ne = (w - cursor).normalized();
    piece.leg = i;
    piece.start_alt_m = geometry::altitude_of(waypoints[i - 1]);
    piece.end_alt_m = geometry::altitude_of(waypoints[i]);
    pieces.push_back(piece);
    cursor = w;
  }
  return pieces;
}

}  // namespace mavoid::planning
