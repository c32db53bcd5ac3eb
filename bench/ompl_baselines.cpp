#include "ompl_baselines.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>

#include <fmt/format.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "mavoid/geometry/random.hpp"
#include "mavoid/planning/kappa.hpp"

namespace mavoid::bench {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using geometry::Vec2;
using world::AltitudeSpan;

const char* to_string(OmplPlanner p) {
  switch (p) {
    case OmplPlanner::kDubinsRrt: return "OMPL RRT, Dubins";
    case OmplPlanner::kPlaneRrt: return "OMPL RRT, plane";
    case OmplPlanner::kPlaneRrtConnect: return "OMPL RRTConnect, plane";
  }
  return "?";
}

namespace {

// Frame: OMPL's x is north, y is east, and SE2 yaw (from x towards y) is the heading. A
// Dubins LEFT turn raises the yaw, which in these axes is a clockwise (right) turn seen from
// above, i.e. an Arc2 with positive sweep whose centre lies on geometry::right_normal.
Vec2 xy_of(const ob::State* s, bool se2) {
  if (se2) {
    const auto* q = s->as<ob::SE2StateSpace::StateType>();
    return {q->getX(), q->getY()};
  }
  const auto* q = s->as<ob::RealVectorStateSpace::StateType>();
  return {q->values[0], q->values[1]};
}

// Shortest Dubins path between two SE(2) states: our own implementation, written from the
// geometry of Dubins (1957), "On curves of minimal length with a constraint on average
// curvature...", Amer. J. Math. 79, and Shkel and Lumelsky (2001), "Classification of the
// Dubins set", Robotics and Autonomous Systems 34: the shortest path is one of the six words
// LSL, RSR, RSL, LSR, RLR, LRL. Each end has a left and a right turning circle of radius rho;
// a CSC word runs along the outer (same turn direction) or inner (opposite directions, centre
// distance >= 2 rho) tangent between a start circle and a goal circle, and a CCC word along a
// third circle tangent to both (centre distance <= 4 rho). We do not call OMPL's
// DubinsStateSpace::dubins() because Debian's libompl 1.5.2 is built with assert() enabled
// and one of its internal self-check assertions fires on long straight pieces, aborting the
// process. dubins_self_check() below compares this solver with OMPL's on short motions.
// Units: everything inside is in units of rho; LEFT is counter-clockwise in the x-y plane
// (yaw, measured from +x towards +y, increases), as in OMPL's DubinsStateSpace.
namespace dubins {
constexpr double kTwoPi = 2.0 * geometry::kPi;
using Path = ob::DubinsStateSpace::DubinsPath;
const auto& kType = ob::DubinsStateSpace::dubinsPathType;  // 0 LSL, 1 RSR, 2 RSL, 3 LSR, 4 RLR, 5 LRL

struct P2 {
  double x = 0, y = 0;
};
P2 operator+(P2 a, P2 b) { return {a.x + b.x, a.y + b.y}; }
P2 operator-(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }
P2 operator*(double s, P2 a) { return {s * a.x, s * a.y}; }
double norm(P2 a) { return std::hypot(a.x, a.y); }
P2 dir(double yaw) { return {std::cos(yaw), std::sin(yaw)}; }
// Unit right normal of the direction at yaw: the direction turned clockwise by 90 degrees.
P2 right_of(double yaw) { return {std::sin(yaw), -std::cos(yaw)}; }
// The yaw whose right normal is the unit vector r.
double yaw_with_right(P2 r) { return std::atan2(r.x, -r.y); }

// An angle in [0, 2 pi); a turn within 1e-9 rad of a full circle is taken as none, so that
// rounding does not turn a zero-length arc into a full loop.
double turn(double a) {
  double m = std::fmod(a, kTwoPi);
  if (m < 0) m += kTwoPi;
  if (m >= kTwoPi - 1e-9) m = 0;
  return m;
}

struct Pose {
  P2 p;
  double yaw = 0;
};
// Centre of the turning circle on side s (+1 left, -1 right) of a pose, radius 1.
P2 centre(const Pose& q, double s) { return q.p - s * right_of(q.yaw); }

constexpr double kNone = std::numeric_limits<double>::infinity();

// CSC with first turn a and last turn b (+1 left, -1 right). The straight piece has yaw phi
// and joins the tangent points c1 + a r(phi) and c2 + b r(phi), with r the right normal, so
// c2 - c1 = L dir(phi) + (a - b) r(phi).
Path csc(const Pose& s1, const Pose& s2, double a, double b, int type) {
  const P2 c1 = centre(s1, a), c2 = centre(s2, b);
  const P2 d = c2 - c1;
  const double dist = norm(d);
  double len = 0, phi = 0;
  if (a == b) {  // outer tangent: parallel to the centre line
    len = dist;
    phi = dist > 1e-12 ? std::atan2(d.y, d.x) : s1.yaw;
  } else {  // inner tangent: crosses the centre line, needs dist >= 2
    if (dist < 2.0) return {kType[type], 0, kNone, 0};
    len = std::sqrt(std::max(dist * dist - 4.0, 0.0));
    // d = L dir(phi) + 2a r(phi), and r(phi) lies 90 degrees clockwise of dir(phi).
    phi = std::atan2(d.y, d.x) + std::atan2(2.0 * a, len);
  }
  return {kType[type], turn(a * (phi - s1.yaw)), len, turn(b * (s2.yaw - phi))};
}

// CCC with outer turns a and middle turn -a: the middle circle's centre c3 lies 2 from both
// c1 and c2 (so dist <= 4), on either side of the centre line; the shorter is returned.
Path ccc(const Pose& s1, const Pose& s2, double a, int type) {
  const P2 c1 = centre(s1, a), c2 = centre(s2, a);
  const P2 d = c2 - c1;
  const double dist = norm(d);
  Path best{kType[type], 0, kNone, 0};
  if (dist > 4.0) return best;
  const P2 u = dist > 1e-12 ? (1.0 / dist) * d : P2{1, 0};
  const P2 perp{-u.y, u.x};
  const double h = std::sqrt(std::max(4.0 - 0.25 * dist * dist, 0.0));
  for (double side : {1.0, -1.0}) {
    const P2 c3 = c1 + 0.5 * d + (side * h) * perp;
    // Tangent points are midpoints of the centre pairs; on a circle with turn a, the point
    // c + a r(yaw) has heading yaw.
    const double phi1 = yaw_with_right(0.5 * a * (c3 - c1));
    const double phi2 = yaw_with_right(0.5 * a * (c3 - c2));
    const Path cand{kType[type], turn(a * (phi1 - s1.yaw)), turn(a * (phi1 - phi2)), turn(a * (s2.yaw - phi2))};
    if (cand.length() < best.length()) best = cand;
  }
  return best;
}

// The shortest path from state1 to state2 (SE(2) states), piece lengths in units of rho.
Path between(const ob::State* state1, const ob::State* state2, double rho) {
  const auto* q1 = state1->as<ob::SE2StateSpace::StateType>();
  const auto* q2 = state2->as<ob::SE2StateSpace::StateType>();
  const Pose s1{{q1->getX() / rho, q1->getY() / rho}, q1->getYaw()};
  const Pose s2{{q2->getX() / rho, q2->getY() / rho}, q2->getYaw()};
  const Path words[6] = {csc(s1, s2, 1, 1, 0),  csc(s1, s2, -1, -1, 1), csc(s1, s2, -1, 1, 2),
                         csc(s1, s2, 1, -1, 3), ccc(s1, s2, -1, 4),     ccc(s1, s2, 1, 5)};
  Path best = words[0];
  for (const Path& w : words)
    if (w.length() < best.length()) best = w;
  return best;
}

// The pose reached by flying path from (x, y, yaw), in metres.
Pose fly(Pose q, const Path& path, double rho) {
  q.p = (1.0 / rho) * q.p;
  for (int k = 0; k < 3; ++k) {
    const double t = path.length_[k];
    if (path.type_[k] == ob::DubinsStateSpace::DUBINS_STRAIGHT) {
      q.p = q.p + t * dir(q.yaw);
    } else {
      const double s = path.type_[k] == ob::DubinsStateSpace::DUBINS_LEFT ? 1.0 : -1.0;
      const P2 c = centre(q, s);
      q.yaw += s * t;
      q.p = c + s * right_of(q.yaw);
    }
  }
  q.p = rho * q.p;
  return q;
}
}  // namespace dubins

// Compares dubins::between with OMPL's DubinsStateSpace::distance on 2000 random state pairs
// less than 3 rho apart (short enough that OMPL's assertions hold), and checks that flying
// each of our paths from the first state ends at the second. Prints the first failure.
bool dubins_self_check() {
  constexpr double kRho = 50.0;
  constexpr int kPairs = 2000;
  const auto space = std::make_shared<ob::DubinsStateSpace>(kRho);
  ob::ScopedState<ob::SE2StateSpace> a(space), b(space);
  geometry::Rng rng(20010101);
  double worst_len = 0, worst_end = 0;
  for (int i = 0; i < kPairs; ++i) {
    const double x = geometry::uniform(rng, -200, 200), y = geometry::uniform(rng, -200, 200);
    const double r = geometry::uniform(rng, 0, 3.0 * kRho), bearing = geometry::uniform(rng, -geometry::kPi, geometry::kPi);
    a->setXY(x, y);
    a->setYaw(geometry::uniform(rng, -geometry::kPi, geometry::kPi));
    b->setXY(x + r * std::cos(bearing), y + r * std::sin(bearing));
    b->setYaw(geometry::uniform(rng, -geometry::kPi, geometry::kPi));
    const dubins::Path ours = dubins::between(a.get(), b.get(), kRho);
    const double len_err = std::abs(ours.length() - space->distance(a.get(), b.get()) / kRho);
    const dubins::Pose end = dubins::fly({{a->getX(), a->getY()}, a->getYaw()}, ours, kRho);
    const double pos_err = std::hypot(end.p.x - b->getX(), end.p.y - b->getY()) / kRho;
    const double yaw_err = std::abs(std::remainder(end.yaw - b->getYaw(), 2.0 * geometry::kPi));
    worst_len = std::max(worst_len, len_err);
    worst_end = std::max({worst_end, pos_err, yaw_err});
    if (!(len_err <= 1e-6) || !(pos_err <= 1e-6) || !(yaw_err <= 1e-6)) {
      std::fprintf(stderr,
                   "Dubins self-check failed on pair %d: (%.9g, %.9g, %.9g) -> (%.9g, %.9g, %.9g), word %d%d%d, "
                   "ours %.12g rho, OMPL %.12g rho, end off by %.3g rho / %.3g rad\n",
                   i, a->getX(), a->getY(), a->getYaw(), b->getX(), b->getY(), b->getYaw(),
                   static_cast<int>(ours.type_[0]), static_cast<int>(ours.type_[1]), static_cast<int>(ours.type_[2]),
                   ours.length(), space->distance(a.get(), b.get()) / kRho, pos_err, yaw_err);
      return false;
    }
  }
  std::fprintf(stderr, "Dubins self-check passed: %d pairs, length within %.2g rho of OMPL, ends within %.2g\n", kPairs,
               worst_len, worst_end);
  return true;
}

// DubinsStateSpace with distance and interpolation through our solver above; everything
// else (sampling bounds, SO(2) wrapping, the interpolation along a path) is OMPL's own.
class GuardedDubinsSpace final : public ob::DubinsStateSpace {
 public:
  explicit GuardedDubinsSpace(double rho) : ob::DubinsStateSpace(rho) {}
  double distance(const ob::State* a, const ob::State* b) const override {
    return rho_ * dubins::between(a, b, rho_).length();
  }
  void interpolate(const ob::State* from, const ob::State* to, double t, ob::State* state) const override {
    if (t >= 1.) {
      if (to != state) copyState(state, to);
      return;
    }
    if (t <= 0.) {
      if (from != state) copyState(state, from);
      return;
    }
    ob::DubinsStateSpace::interpolate(from, dubins::between(from, to, rho_), t, state);
  }
};

struct Counters {
  std::uint64_t checked = 0;
  std::uint64_t too_long = 0;
};

class ValidityChecker final : public ob::StateValidityChecker {
 public:
  ValidityChecker(const ob::SpaceInformationPtr& si, const world::World& w, const OmplParams& p, bool se2)
      : ob::StateValidityChecker(si), world_(w), p_(p), se2_(se2) {}
  bool isValid(const ob::State* s) const override {
    const Vec2 ne = xy_of(s, se2_);
    return !world_.point_obstruction(geometry::ned_from(ne.x(), ne.y(), p_.altitude_m), p_.clearance_m).has_value();
  }

 private:
  const world::World& world_;
  const OmplParams& p_;
  bool se2_;
};

// Checks a motion exactly: the straight segment on the plane, or each segment and arc of the
// Dubins path OMPL flies between the two states, with World's exact tests at the clearance.
class ExactMotionValidator final : public ob::MotionValidator {
 public:
  ExactMotionValidator(const ob::SpaceInformationPtr& si, const world::World& w, const OmplParams& p, bool se2,
                       Counters& counters)
      : ob::MotionValidator(si), world_(w), p_(p), se2_(se2), counters_(counters) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    ++counters_.checked;
    if (!si_->isValid(s2)) return false;
    const Vec2 a = xy_of(s1, se2_);
    const Vec2 b = xy_of(s2, se2_);
    if ((b - a).norm() > p_.max_motion_m) {
      ++counters_.too_long;
      return false;
    }
    const AltitudeSpan alt = AltitudeSpan::linear_from(p_.altitude_m, p_.altitude_m);
    if (!se2_) return !world_.segment_obstruction(geometry::Segment2{a, b}, alt, p_.clearance_m).has_value();
    for (const planning::FlownPiece& piece : dubins_pieces(s1, s2)) {
      const bool hit = piece.is_arc ? world_.arc_obstruction(piece.arc, alt, p_.clearance_m).has_value()
                                    : world_.segment_obstruction(piece.segment, alt, p_.clearance_m).has_value();
      if (hit) return false;
    }
    return true;
  }

  // Not used by RRT or RRTConnect; answers conservatively (no valid part beyond s1).
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    if (last_valid.first) si_->copyState(last_valid.first, s1);
    last_valid.second = 0.0;
    return false;
  }

  // The Dubins path from s1 to s2 as flown pieces; throws if the pieces do not end at s2
  // (a frame or turn-direction mistake here would silently check the wrong curve).
  [[nodiscard]] std::vector<planning::FlownPiece> dubins_pieces(const ob::State* s1, const ob::State* s2) const {
    const double rho = p_.turn_radius_m;
    const ob::DubinsStateSpace::DubinsPath path = dubins::between(s1, s2, rho);
    const auto* q1 = s1->as<ob::SE2StateSpace::StateType>();
    Vec2 p(q1->getX(), q1->getY());
    double heading = q1->getYaw();
    std::vector<planning::FlownPiece> out;
    for (int k = 0; k < 3; ++k) {
      const double t = path.length_[k];  // in units of rho; for arcs, the turn angle
      if (t <= 0.0) continue;
      planning::FlownPiece piece;
      switch (path.type_[k]) {
        case ob::DubinsStateSpace::DUBINS_STRAIGHT: {
          const Vec2 end = p + rho * t * geometry::unit_from_heading(heading);
          piece.segment = {p, end};
          p = end;
          break;
        }
        case ob::DubinsStateSpace::DUBINS_LEFT:
        case ob::DubinsStateSpace::DUBINS_RIGHT: {
          const double sign = path.type_[k] == ob::DubinsStateSpace::DUBINS_LEFT ? 1.0 : -1.0;
          piece.is_arc = true;
          piece.arc.radius_m = rho;
          piece.arc.center = p + sign * rho * geometry::right_normal(geometry::unit_from_heading(heading));
          piece.arc.start_angle_rad = geometry::heading_of(p - piece.arc.center);
          piece.arc.sweep_rad = sign * t;
          p = piece.arc.end();
          heading += sign * t;
          break;
        }
      }
      out.push_back(piece);
    }
    const auto* q2 = s2->as<ob::SE2StateSpace::StateType>();
    const double pos_err = (p - Vec2(q2->getX(), q2->getY())).norm();
    const double yaw_err = std::abs(geometry::wrap_pi(heading - q2->getYaw()));
    if (path.reverse_ || pos_err > 1e-6 * (1.0 + rho * path.length()) || yaw_err > 1e-5)
      throw std::logic_error(fmt::format("Dubins pieces end {:.3g} m / {:.3g} rad from the motion's end", pos_err, yaw_err));
    return out;
  }

 private:
  const world::World& world_;
  const OmplParams& p_;
  bool se2_;
  Counters& counters_;
};

// Uniform sampling over the world's horizontal bounds (and any heading) from a seeded
// generator, so that each run is reproducible from its seed rather than from OMPL's global one.
class SeededSampler final : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, const geometry::Box2& box, bool se2, std::uint64_t seed)
      : ob::StateSampler(space), box_(box), se2_(se2), rng_(seed) {}
  void sampleUniform(ob::State* s) override {
    set(s, {geometry::uniform(rng_, box_.min.x(), box_.max.x()), geometry::uniform(rng_, box_.min.y(), box_.max.y())},
        geometry::uniform(rng_, -geometry::kPi, geometry::kPi));
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double d) override {
    const Vec2 c = xy_of(near, se2_);
    const Vec2 lo = (c.array() - d).cwiseMax(box_.min.array());
    const Vec2 hi = (c.array() + d).cwiseMin(box_.max.array());
    set(s, {geometry::uniform(rng_, lo.x(), hi.x()), geometry::uniform(rng_, lo.y(), hi.y())},
        geometry::uniform(rng_, -geometry::kPi, geometry::kPi));
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double sd) override { sampleUniformNear(s, mean, 2.0 * sd); }

 private:
  void set(ob::State* s, const Vec2& ne, double yaw) const {
    if (se2_) {
      auto* q = s->as<ob::SE2StateSpace::StateType>();
      q->setXY(ne.x(), ne.y());
      q->setYaw(yaw);
    } else {
      auto* q = s->as<ob::RealVectorStateSpace::StateType>();
      q->values[0] = ne.x();
      q->values[1] = ne.y();
    }
  }
  geometry::Box2 box_;
  bool se2_;
  geometry::Rng rng_;
};

// The goal point with any heading: distance ignores yaw; goal samples draw a random heading
// on SE2 (the goal bias of RRT samples here).
class PointGoal final : public ob::GoalSampleableRegion {
 public:
  PointGoal(const ob::SpaceInformationPtr& si, const Vec2& goal, bool se2, std::uint64_t seed)
      : ob::GoalSampleableRegion(si), goal_(goal), se2_(se2), rng_(seed) {}
  double distanceGoal(const ob::State* s) const override { return (xy_of(s, se2_) - goal_).norm(); }
  void sampleGoal(ob::State* s) const override {
    if (se2_) {
      auto* q = s->as<ob::SE2StateSpace::StateType>();
      q->setXY(goal_.x(), goal_.y());
      q->setYaw(geometry::uniform(rng_, -geometry::kPi, geometry::kPi));
    } else {
      auto* q = s->as<ob::RealVectorStateSpace::StateType>();
      q->values[0] = goal_.x();
      q->values[1] = goal_.y();
    }
  }
  unsigned int maxSampleCount() const override { return se2_ ? 1000000u : 1u; }

 private:
  Vec2 goal_;
  bool se2_;
  mutable geometry::Rng rng_;
};

// RRT whose goal-bias coin comes from a given seed.
class SeededRrt final : public og::RRT {
 public:
  explicit SeededRrt(const ob::SpaceInformationPtr& si) : og::RRT(si) {}
  void seed(std::uint32_t s) { rng_.setLocalSeed(s); }
};

}  // namespace

// Called first by mavoid_bench_planner's main(), so it doubles as the start-up check of the
// Dubins solver that the Dubins baseline flies: a wrong solver aborts the whole benchmark.
void quiet_ompl() {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  static const bool dubins_ok = dubins_self_check();
  if (!dubins_ok) {
    std::fputs("mavoid_bench_planner: aborting, our Dubins solver disagrees with OMPL's (see above)\n", stderr);
    std::exit(3);
  }
}

OmplResult run_ompl(const world::World& world, const Vec2& start, const Vec2& goal, OmplPlanner which,
                    const OmplParams& params, std::uint32_t seed) {
  OmplResult result;
  const bool se2 = which == OmplPlanner::kDubinsRrt;
  const geometry::Box2 box = world.bounds().horizontal;
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, box.min.x());
  bounds.setHigh(0, box.max.x());
  bounds.setLow(1, box.min.y());
  bounds.setHigh(1, box.max.y());
  ob::StateSpacePtr space;
  if (se2) {
    auto dubins = std::make_shared<GuardedDubinsSpace>(params.turn_radius_m);
    dubins->setBounds(bounds);
    space = dubins;
  } else {
    auto plane = std::make_shared<ob::RealVectorStateSpace>(2);
    plane->setBounds(bounds);
    space = plane;
  }
  const std::uint64_t base = static_cast<std::uint64_t>(seed) * 3u;
  space->setStateSamplerAllocator(
      [box, se2, base](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, box, se2, base); });

  auto si = std::make_shared<ob::SpaceInformation>(space);
  Counters counters;
  si->setStateValidityChecker(std::make_shared<ValidityChecker>(si, world, params, se2));
  auto validator = std::make_shared<ExactMotionValidator>(si, world, params, se2, counters);
  si->setMotionValidator(validator);
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(space);
  if (se2) {
    auto* q = s->as<ob::SE2StateSpace::StateType>();
    q->setXY(start.x(), start.y());
    q->setYaw(params.start_heading_rad);
  } else {
    s[0] = start.x();
    s[1] = start.y();
  }
  pdef->addStartState(s);
  auto goal_region = std::make_shared<PointGoal>(si, goal, se2, base + 1);
  goal_region->setThreshold(params.goal_threshold_m);
  pdef->setGoal(goal_region);

  ob::PlannerPtr planner;
  if (which == OmplPlanner::kPlaneRrtConnect) {
    auto p = std::make_shared<og::RRTConnect>(si);
    p->setRange(params.range_m);
    planner = p;
  } else {
    auto p = std::make_shared<SeededRrt>(si);
    p->setRange(params.range_m);
    p->setGoalBias(params.goal_bias);
    p->seed(static_cast<std::uint32_t>(base + 2));
    planner = p;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();

  // solve(double) would start a timer thread costing up to 1 ms (docs/architecture.md).
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = planner->solve(ob::timedPlannerTerminationCondition(params.time_limit_s));
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.solved = status == ob::PlannerStatus::EXACT_SOLUTION && result.time_s <= params.time_limit_s;
  result.motions_checked = counters.checked;
  result.motions_too_long = counters.too_long;
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return result;

  const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  result.states = path->getStateCount();
  result.length_m = path->length();
  for (unsigned int i = 0; i < path->getStateCount(); ++i) result.path.push_back(xy_of(path->getState(i), se2));

  // Independent re-check of what OMPL returned, with a fresh validator: every state, every
  // motion between consecutive states, and both ends.
  Counters verify_counters;
  const ExactMotionValidator verifier(si, world, params, se2, verify_counters);
  const ValidityChecker checker(si, world, params, se2);
  auto fail = [&](std::string why) {
    result.verified = false;
    result.verify_message = std::move(why);
    return result;
  };
  if (result.states < 2) return fail("fewer than two states");
  if ((result.path.front() - start).norm() > 1e-6) return fail("path does not begin at the start");
  if ((result.path.back() - goal).norm() > params.goal_threshold_m) return fail("path does not end at the goal");
  for (unsigned int i = 0; i < path->getStateCount(); ++i) {
    if (!checker.isValid(path->getState(i))) return fail(fmt::format("state {} is invalid", i));
    if (i > 0 && !verifier.checkMotion(path->getState(i - 1), path->getState(i)))
      return fail(fmt::format("motion {} -> {} is blocked", i - 1, i));
  }
  result.verified = true;
  return result;
}

}  // namespace mavoid::bench
