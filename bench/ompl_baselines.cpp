#include "ompl_baselines.hpp"

#include <chrono>
#include <cmath>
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

void quiet_ompl() { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); }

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

// OMPL 1.5.2's Dubins word solver (src/ompl/base/spaces/src/DubinsStateSpace.cpp, BSD licence,
// Mark Moll), ported with its self-check assertions left out. Those assertions test absolute
// residuals after mod2pi() has snapped an angle within 1e-7 of zero to zero, so a long
// straight piece (p of a few turn radii or more) fails them and Debian's build, which keeps
// assert(), aborts the process. Same formulas and same choice, hence the same paths.
namespace dubins_port {
constexpr double kTwoPi = 2.0 * geometry::kPi;
constexpr double kEps = 1e-6;
constexpr double kZero = -1e-7;
using Path = ob::DubinsStateSpace::DubinsPath;
const auto& kType = ob::DubinsStateSpace::dubinsPathType;

double mod2pi(double x) {
  if (x < 0 && x > kZero) return 0;
  double xm = x - kTwoPi * std::floor(x / kTwoPi);
  if (kTwoPi - xm < .5 * kEps) xm = 0.;
  return xm;
}
Path lsl(double d, double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double tmp = 2. + d * d - 2. * (ca * cb + sa * sb - d * (sa - sb));
  if (tmp < kZero) return {};
  const double theta = std::atan2(cb - ca, d + sa - sb);
  return {kType[0], mod2pi(-alpha + theta), std::sqrt(std::max(tmp, 0.)), mod2pi(beta - theta)};
}
Path rsr(double d, double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double tmp = 2. + d * d - 2. * (ca * cb + sa * sb - d * (sb - sa));
  if (tmp < kZero) return {};
  const double theta = std::atan2(ca - cb, d - sa + sb);
  return {kType[1], mod2pi(alpha - theta), std::sqrt(std::max(tmp, 0.)), mod2pi(-beta + theta)};
}
Path rsl(double d, double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double tmp = d * d - 2. + 2. * (ca * cb + sa * sb - d * (sa + sb));
  if (tmp < kZero) return {};
  const double p = std::sqrt(std::max(tmp, 0.));
  const double theta = std::atan2(ca + cb, d - sa - sb) - std::atan2(2., p);
  return {kType[2], mod2pi(alpha - theta), p, mod2pi(beta - theta)};
}
Path lsr(double d, double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double tmp = -2. + d * d + 2. * (ca * cb + sa * sb + d * (sa + sb));
  if (tmp < kZero) return {};
  const double p = std::sqrt(std::max(tmp, 0.));
  const double theta = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2., p);
  return {kType[3], mod2pi(-alpha + theta), p, mod2pi(-beta + theta)};
}
Path rlr(double d, double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double tmp = .125 * (6. - d * d + 2. * (ca * cb + sa * sb + d * (sa - sb)));
  if (!(std::abs(tmp) < 1.)) return {};
  const double p = kTwoPi - std::acos(tmp);
  const double theta = std::atan2(ca - cb, d - sa + sb);
  const double t = mod2pi(alpha - theta + .5 * p);
  return {kType[4], t, p, mod2pi(alpha - beta - t + p)};
}
Path lrl(double d, double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double tmp = .125 * (6. - d * d + 2. * (ca * cb + sa * sb - d * (sa - sb)));
  if (!(std::abs(tmp) < 1.)) return {};
  const double p = kTwoPi - std::acos(tmp);
  const double theta = std::atan2(-ca + cb, d + sa - sb);
  const double t = mod2pi(-alpha + theta + .5 * p);
  return {kType[5], t, p, mod2pi(beta - alpha - t + p)};
}
Path solve(double d, double alpha, double beta) {
  if (d < kEps && std::abs(alpha - beta) < kEps) return {kType[0], 0, d, 0};
  Path best = lsl(d, alpha, beta);
  for (Path (*word)(double, double, double) : {rsr, rsl, lsr, rlr, lrl}) {
    const Path candidate = word(d, alpha, beta);
    if (candidate.length() < best.length()) best = candidate;
  }
  return best;
}
// The shortest path from s1 to s2 in units of rho, as DubinsStateSpace::dubins() gives it.
Path between(const ob::State* state1, const ob::State* state2, double rho) {
  const auto* s1 = state1->as<ob::SE2StateSpace::StateType>();
  const auto* s2 = state2->as<ob::SE2StateSpace::StateType>();
  const double dx = s2->getX() - s1->getX(), dy = s2->getY() - s1->getY();
  const double th = std::atan2(dy, dx);
  return solve(std::sqrt(dx * dx + dy * dy) / rho, mod2pi(s1->getYaw() - th), mod2pi(s2->getYaw() - th));
}
}  // namespace dubins_port

// DubinsStateSpace with distance and interpolation through the ported solver; everything
// else (sampling bounds, SO(2) wrapping, the interpolation along a path) is OMPL's own.
class GuardedDubinsSpace final : public ob::DubinsStateSpace {
 public:
  explicit GuardedDubinsSpace(double rho) : ob::DubinsStateSpace(rho) {}
  double distance(const ob::State* a, const ob::State* b) const override {
    return rho_ * dubins_port::between(a, b, rho_).length();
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
    ob::DubinsStateSpace::interpolate(from, dubins_port::between(from, to, rho_), t, state);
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
    const ob::DubinsStateSpace::DubinsPath path = dubins_port::between(s1, s2, rho);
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
