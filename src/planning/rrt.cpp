#include "mavoid/planning/rrt.hpp"

#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

namespace mavoid::planning {

using geometry::altitude_of;
using geometry::horizontal;
using geometry::uniform;
using geometry::uniform01;

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kFound: return "found";
    case PlanStatus::kNoPathWithinBudget: return "no-path-within-budget";
    case PlanStatus::kStartInvalid: return "start-invalid";
    case PlanStatus::kGoalInvalid: return "goal-invalid";
    case PlanStatus::kInvalidParameters: return "invalid-parameters";
  }
  return "?";
}

std::string validate(const PlannerParams& p) {
  if (std::string why = validate(p.flight); !why.empty()) return why;
  if (!(p.step_m >= 0.0) || !std::isfinite(p.step_m)) return fmt::format("step_m = {} is out of range: must be >= 0", p.step_m);
  if (!(p.goal_bias >= 0.0 && p.goal_bias <= 1.0)) return fmt::format("goal_bias = {} is out of range: 0 to 1", p.goal_bias);
  if (p.max_iterations == 0 || p.max_iterations > kMaxIterations)
    return fmt::format("max_iterations = {} is out of range [1, {:.0e}] (the tree grows by up to one node an "
                       "iteration)",
                       p.max_iterations, static_cast<double>(kMaxIterations));
  return {};
}

double path_length_m(const std::vector<Vec3>& w) {
  double len = 0.0;
  for (std::size_t i = 1; i < w.size(); ++i) len += (w[i] - w[i - 1]).norm();
  return len;
}

namespace {

std::string where(const Vec3& p) {
  return fmt::format("(north {:.1f} m, east {:.1f} m, alt {:.1f} m)", p.x(), p.y(), altitude_of(p));
}

// Why an endpoint cannot be planned from or to, or empty.
std::string endpoint_problem(const world::World& world, const PathRules& rules, const Vec3& raw,
                             const Vec3& placed, const char* which) {
  const double clearance = rules.constraints().clearance_m;
  if (!world.bounds().horizontal.contains(horizontal(raw)))
    return fmt::format("{} {} is outside the world bounds (north {:.1f}..{:.1f} m, east {:.1f}..{:.1f} m)", which,
                       where(raw), world.bounds().horizontal.min.x(), world.bounds().horizontal.max.x(),
                       world.bounds().horizontal.min.y(), world.bounds().horizontal.max.y());
  const double ground = world.terrain().height_at(horizontal(placed));
  if (altitude_of(placed) < ground)
    return fmt::format("{} {} is below the terrain ({:.1f} m there)", which, where(placed), ground);
  if (altitude_of(placed) < world.bounds().min_alt_m || altitude_of(placed) > world.bounds().max_alt_m)
    return fmt::format("{} {} is outside the altitude bounds {:.1f}..{:.1f} m", which, where(placed),
                       world.bounds().min_alt_m, world.bounds().max_alt_m);
  if (!rules.waypoint_ok(placed)) {
    const auto ob = world.point_obstruction(placed, clearance);
    if (ob && ob->kind == world::Obstruction::Kind::kBuilding) {
      const world::Building& b = world.buildings()[ob->building_index];
      const bool inside = world.point_obstruction(placed, 0.0).has_value();
      return fmt::format("{} {} is {} building '{}' (top {:.1f} m){}", which, where(placed),
                         inside ? "inside" : "within the clearance of", b.id, b.top_alt_m,
                         inside ? "" : fmt::format(" (clearance {} m)", clearance));
    }
    return fmt::format("{} {} is within {} m of the terrain", which, where(placed), clearance);
  }
  return {};
}

class Tree {
 public:
  struct Node {
    Vec3 p;
    std::int32_t parent;
    Vec2 heading;      // unit horizontal direction of the incoming leg; zero at a free root
    bool cornered;     // has an incoming direction, so legs from here make a corner
    double budget_m;   // length of the incoming leg left for the corner at this node
    double cost_m;     // path length from the root
  };
  std::vector<Node> nodes;
  Vec3 before_root = Vec3::Zero();  // the virtual point before a root with a start heading

  // §III.B step 2: nearest node in Cartesian distance among those from which a leg towards
  // `target` respects the turn-angle limit and leaves room for the kappa-corner.
  [[nodiscard]] std::int32_t nearest(const Vec3& target, const PathRules& rules, double step_m) const {
    const double cos_limit = std::cos(rules.constraints().max_turn_rad);
    double best = std::numeric_limits<double>::infinity();
    std::int32_t best_i = -1;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const Node& n = nodes[i];
      const double d2 = (target - n.p).squaredNorm();
      if (d2 >= best) continue;
      const Vec2 dir = horizontal(target) - horizontal(n.p);
      const double len = dir.norm();
      if (len < 1e-6) continue;
      if (n.cornered) {
        const double c = n.heading.dot(dir) / len;
        if (c < cos_limit) continue;
        const double s = rules.extent_from_cos_m(c);
        if (s > n.budget_m || s > std::min(step_m, len)) continue;
      }
      best = d2;
      best_i = static_cast<std::int32_t>(i);
    }
    return best_i;
  }

  // The corner at node i for a leg towards `to` is allowed, with its extent.
  [[nodiscard]] bool corner_fits(std::int32_t i, const Vec3& to, const PathRules& rules, double* extent) const {
    const Node& n = nodes[static_cast<std::size_t>(i)];
    *extent = 0.0;
    if (!n.cornered) return true;
    const double len = (horizontal(to) - horizontal(n.p)).norm();
    double s = 0.0;
    const Vec3& prev = n.parent >= 0 ? nodes[static_cast<std::size_t>(n.parent)].p : before_root;
    if (!rules.corner_ok(prev, n.p, to, &s)) return false;
    if (s > n.budget_m || s > len) return false;
    *extent = s;
    return true;
  }

  [[nodiscard]] std::vector<Vec3> path_to(std::int32_t i) const {
    std::vector<Vec3> out;
    for (; i >= 0; i = nodes[static_cast<std::size_t>(i)].parent) out.push_back(nodes[static_cast<std::size_t>(i)].p);
    return {out.rbegin(), out.rend()};
  }
};

// Uniform sample in the prolate spheroid (2-D ellipse when planar) of points whose summed
// distance to start and goal is below c_best: the informed subset of Gammell, Srinivasa and
// Barfoot, "Informed RRT*", IROS 2014. Only samples there can shorten the best path.
Vec3 informed_sample(const Vec3& start, const Vec3& goal, double c_best, bool planar, geometry::Rng& rng) {
  const Vec3 centre = 0.5 * (start + goal);
  Vec3 axis = goal - start;
  if (planar) axis.z() = 0.0;
  const double c_min = axis.norm();
  const double a = 0.5 * c_best;
  const double b = 0.5 * std::sqrt(std::max(0.0, c_best * c_best - c_min * c_min));
  Vec3 u;
  do {
    u = Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), planar ? 0.0 : uniform(rng, -1, 1));
  } while (u.squaredNorm() > 1.0);
  const Vec3 e1 = c_min > 1e-9 ? Vec3(axis / c_min) : Vec3(1, 0, 0);
  Vec3 e2 = Vec3(-e1.y(), e1.x(), 0.0);
  if (e2.norm() < 1e-9) e2 = Vec3(0, 1, 0);
  e2.normalize();
  const Vec3 e3 = e1.cross(e2);
  return centre + a * u.x() * e1 + b * u.y() * e2 + b * u.z() * e3;
}

}  // namespace

PlanResult plan_path(const world::World& world, const Vec3& start_in, const Vec3& goal_in,
                     const PlannerParams& params_in, geometry::Rng& rng, const PlanBudget& budget) {
  PlanResult result;
  PlannerParams params = params_in;
  if (std::string why = validate(params); !why.empty()) {
    result.status = PlanStatus::kInvalidParameters;
    result.message = why;
    return result;
  }
  FlightConstraints& fc = params.flight;
  fc = with_start_targets(fc, altitude_of(start_in), altitude_of(start_in) - world.terrain().height_at(horizontal(start_in)));
  result.flight = fc;
  const PathRules rules(world, fc);
  const Vec3 start = rules.on_surface(start_in);
  const Vec3 goal = rules.on_surface(goal_in);
  result.start = start;
  result.goal = goal;
  if (fc.mode == AltitudeMode::kConstantHeight && !(fc.height_agl_m > 0.0)) {
    result.status = PlanStatus::kStartInvalid;
    result.message = fmt::format("start {} is not above the terrain ({:.1f} m there), so no height above ground follows from it",
                                 where(start_in), world.terrain().height_at(horizontal(start_in)));
    return result;
  }
  if (std::string why = endpoint_problem(world, rules, start_in, start, "start"); !why.empty()) {
    result.status = PlanStatus::kStartInvalid;
    result.message = why;
    return result;
  }
  if (std::string why = endpoint_problem(world, rules, goal_in, goal, "goal"); !why.empty()) {
    result.status = PlanStatus::kGoalInvalid;
    result.message = why;
    return result;
  }
  // A fixed-wing aircraft cannot fly a path with no horizontal leg (nor hover a climb).
  if (const double apart_m = (horizontal(goal) - horizontal(start)).norm(); apart_m < kMinStartGoalDistanceM) {
    result.status = PlanStatus::kGoalInvalid;
    result.message = fmt::format("goal {} is {:.3g} m from the start horizontally; a path needs at least {:g} m",
                                 where(goal_in), apart_m, kMinStartGoalDistanceM);
    return result;
  }

  const double step = step_used_m(params);
  const bool planar = fc.mode != AltitudeMode::kConstantClimb;
  const world::WorldBounds& wb = world.bounds();
  Tree tree;
  tree.nodes.reserve(1024);
  if (fc.has_start_heading()) {
    tree.nodes.push_back({start, -1, geometry::unit_from_heading(fc.start_heading_rad), true,
                          std::numeric_limits<double>::infinity(), 0.0});
    tree.before_root = rules.before_start(start);
  } else {
    tree.nodes.push_back({start, -1, Vec2::Zero(), false, std::numeric_limits<double>::infinity(), 0.0});
  }

  double best_length = std::numeric_limits<double>::infinity();
  bool improved = false;
  const double cos_turn_limit = std::cos(fc.max_turn_rad);
  auto try_goal = [&](std::int32_t i) {
    const Tree::Node& n = tree.nodes[static_cast<std::size_t>(i)];
    if (n.cost_m + (goal - n.p).norm() >= best_length) return;
    const Vec2 to_goal = horizontal(goal) - horizontal(n.p);
    if (to_goal.norm() < 1e-6) return;
    if (n.cornered && n.heading.dot(to_goal) < cos_turn_limit * to_goal.norm()) return;
    double s = 0.0;
    if (!tree.corner_fits(i, goal, rules, &s)) return;
    if (!rules.leg_ok(n.p, goal)) return;
    // §III.B step 6: a path from start to goal.
    std::vector<Vec3> raw = tree.path_to(i);
    raw.push_back(goal);
    ++result.paths_found;
    std::vector<Vec3> flown = params.smooth ? smooth_path(world, raw, fc) : raw;
    if (params.anytime && params.smooth) flown = tighten_path(world, flown, fc);
    const double len = path_length_m(flown);
    if (len < best_length) {
      if (result.waypoints.empty()) {
        result.first_path_iteration = result.iterations;
        if (budget.on_first_path) budget.on_first_path();
      }
      best_length = len;
      improved = true;
      result.raw_waypoints = std::move(raw);
      result.waypoints = std::move(flown);
    }
  };

  try_goal(0);
  for (result.iterations = 1; result.waypoints.empty() || params.anytime; ++result.iterations) {
    if (result.iterations > params.max_iterations) break;
    if ((result.iterations & 15u) == 0 && budget.should_stop && budget.should_stop()) break;
    // §III.B step 1: sample R^3 (mapped to the mode's surface), with a goal bias; once a path
    // is known, only where a shorter one could pass.
    Vec3 target;
    if (uniform01(rng) < params.goal_bias) {
      target = goal;
    } else if (std::isfinite(best_length)) {
      target = informed_sample(start, goal, best_length, planar, rng);
      if (!wb.horizontal.contains(horizontal(target))) continue;
      if (!planar) target.z() = std::clamp(target.z(), -wb.max_alt_m, -wb.min_alt_m);
    } else {
      target = Vec3(uniform(rng, wb.horizontal.min.x(), wb.horizontal.max.x()),
                    uniform(rng, wb.horizontal.min.y(), wb.horizontal.max.y()),
                    -uniform(rng, wb.min_alt_m, wb.max_alt_m));
    }
    target = rules.on_surface(target);
    // Step 2.
    const std::int32_t near_i = tree.nearest(target, rules, step);
    if (near_i < 0) continue;
    const Tree::Node near = tree.nodes[static_cast<std::size_t>(near_i)];
    // Step 3: a fixed step towards the sample; climbs are held within the slope limits.
    const Vec2 dir = horizontal(target) - horizontal(near.p);
    const double dist = dir.norm();
    const double len = std::min(step, dist);
    Vec2 ne = horizontal(near.p) + dir * (len / dist);
    double alt = altitude_of(near.p);
    if (fc.mode == AltitudeMode::kConstantClimb) {
      const double want = (altitude_of(target) - altitude_of(near.p)) * (len / dist);
      alt += std::clamp(want, -len * std::tan(fc.max_descent_rad), len * std::tan(fc.max_climb_rad));
    }
    const Vec3 extend = rules.on_surface(Vec3(ne.x(), ne.y(), -alt));
    const double cost = near.cost_m + (extend - near.p).norm();
    if (cost + (goal - extend).norm() >= best_length) continue;  // cannot lead to a shorter path
    // Steps 4-5: the new edge, and the kappa-corner it makes at x_near, must be clear.
    if (!rules.waypoint_ok(extend)) continue;
    if (!rules.leg_ok(near.p, extend)) continue;
    double s_near = 0.0;
    if (!tree.corner_fits(near_i, extend, rules, &s_near)) continue;
    tree.nodes.push_back({extend, near_i, dir / dist, true, len - s_near, cost});
    // Step 6.
    try_goal(static_cast<std::int32_t>(tree.nodes.size() - 1));
    if (improved && params.anytime) {
      // Anytime RRT (Ferguson and Stentz, IROS 2006): after each better path, grow a new tree
      // restricted to nodes that could still beat it, since the old tree's branches cannot be
      // rewired. The picture shows the last tree.
      tree.nodes.resize(1);
      improved = false;
    }
  }
  if (result.iterations > 0) --result.iterations;

  result.tree.reserve(tree.nodes.size());
  for (const Tree::Node& n : tree.nodes) result.tree.push_back({n.p, n.parent});
  if (result.waypoints.empty()) {
    result.status = PlanStatus::kNoPathWithinBudget;
    result.message = fmt::format("no path from {} to {} within {} iterations ({} tree nodes)", where(start),
                                 where(goal), result.iterations, tree.nodes.size());
    return result;
  }
  result.status = PlanStatus::kFound;
  result.length_m = path_length_m(result.waypoints);
  return result;
}

std::vector<Vec3> tighten_path(const world::World& world, const std::vector<Vec3>& path,
                               const FlightConstraints& flight) {
  const PathRules rules(world, flight);
  std::vector<Vec3> w = path;
  if (w.size() < 3 || rules.check(w)) return w;
  // Pull: move each interior waypoint part of the way towards the midpoint of its neighbours.
  auto pull = [&] {
    for (int pass = 0; pass < 8; ++pass) {
      bool moved = false;
      for (std::size_t i = 1; i + 1 < w.size(); ++i) {
        const Vec3 mid = rules.on_surface(0.5 * (w[i - 1] + w[i + 1]));
        for (double alpha : {0.5, 0.25, 0.1}) {
          const Vec3 old = w[i];
          w[i] = rules.on_surface(old + alpha * (mid - old));
          if ((w[i] - old).norm() > 0.05 && !rules.check(w)) {
            moved = true;
            break;
          }
          w[i] = old;
        }
      }
      if (!moved) break;
    }
  };
  // Chamfer: replace a waypoint by two points on its legs (one step of Chaikin's corner
  // cutting), so that one sharp corner becomes two gentler ones that can pass closer to an
  // obstacle; then pull again.
  auto chamfer = [&] {
    bool cut = false;
    for (std::size_t i = 1; i + 1 < w.size() && w.size() < 64; ++i) {
      for (double t : {0.3, 0.15}) {
        std::vector<Vec3> trial(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(i));
        trial.push_back(rules.on_surface(w[i] + t * (w[i - 1] - w[i])));
        trial.push_back(rules.on_surface(w[i] + t * (w[i + 1] - w[i])));
        trial.insert(trial.end(), w.begin() + static_cast<std::ptrdiff_t>(i + 1), w.end());
        if (!rules.check(trial)) {
          w = std::move(trial);
          ++i;
          cut = true;
          break;
        }
      }
    }
    return cut;
  };
  pull();
  for (int round = 0; round < 3 && chamfer(); ++round) pull();
  return smooth_path(world, w, flight);
}

std::vector<Vec3> smooth_path(const world::World& world, const std::vector<Vec3>& w,
                              const FlightConstraints& flight) {
  const std::size_t n = w.size();
  if (n < 3) return w;
  const PathRules rules(world, flight);
  auto extent_at = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec2 in = horizontal(b) - horizontal(a);
    const Vec2 out = horizontal(c) - horizontal(b);
    if (in.norm() < 1e-9 || out.norm() < 1e-9) return 0.0;
    return rules.extent_m(std::acos(std::clamp(in.normalized().dot(out.normalized()), -1.0, 1.0)));
  };
  auto hlen = [](const Vec3& a, const Vec3& b) { return (horizontal(b) - horizontal(a)).norm(); };
  std::vector<double> orig_s(n, 0.0);
  for (std::size_t k = 1; k + 1 < n; ++k) orig_s[k] = extent_at(w[k - 1], w[k], w[k + 1]);
  if (flight.has_start_heading()) orig_s[0] = extent_at(rules.before_start(w[0]), w[0], w[1]);

  // Greedy shortcutting: from each kept waypoint, jump to the farthest later waypoint whose
  // direct leg keeps every rule, with the corners at both ends re-checked for their new
  // neighbours and the leg lengths re-checked for the corners' new extents.
  std::vector<Vec3> out{w[0]};
  double s_prev = 0.0;  // extent of the corner at out[out.size() - 2]
  // The waypoint before out.back() on the flown track: the virtual one before a start with a
  // heading (on an incoming leg long enough for any corner), else none at the start.
  const std::optional<Vec3> before_start =
      flight.has_start_heading() ? std::optional<Vec3>(rules.before_start(w[0])) : std::nullopt;
  auto predecessor = [&]() -> std::optional<Vec3> {
    if (out.size() >= 2) return out[out.size() - 2];
    return before_start;
  };
  std::size_t i = 0;
  while (i + 1 < n) {
    std::size_t chosen = i + 1;
    for (std::size_t j = n - 1; j > i + 1; --j) {
      double s_i = 0.0;
      if (const std::optional<Vec3> p = predecessor()) {
        if (!rules.corner_ok(*p, w[i], w[j], &s_i)) continue;
        if (hlen(*p, w[i]) + 1e-9 < s_prev + s_i) continue;
      }
      double s_j = 0.0;
      if (j + 1 < n) {
        if (!rules.corner_ok(w[i], w[j], w[j + 1], &s_j)) continue;
        if (hlen(w[j], w[j + 1]) + 1e-9 < s_j + orig_s[j + 1]) continue;
      }
      if (hlen(w[i], w[j]) + 1e-9 < s_i + s_j) continue;
      if (!rules.leg_ok(w[i], w[j])) continue;
      chosen = j;
      break;
    }
    const std::optional<Vec3> p = predecessor();
    s_prev = p ? extent_at(*p, w[i], w[chosen]) : 0.0;
    out.push_back(w[chosen]);
    i = chosen;
  }
  return out;
}

}  // namespace mavoid::planning
