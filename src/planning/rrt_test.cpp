#include <gtest/gtest.h>

#include "mavoid/planning/rrt.hpp"
#include "mavoid/planning/visibility.hpp"
#include "mavoid/world/city.hpp"

using namespace mavoid;
using namespace mavoid::planning;
using geometry::ned_from;

namespace {
world::CityParams paper_city(std::uint64_t seed) {
  world::CityParams p;  // §VI.B: 30 m streets, 50 m buildings, 10 x 10, mean 60, sd 35
  p.seed = seed;
  return p;
}
PlannerParams paper_params() {
  PlannerParams p;
  p.flight.turn_radius_m = 50.0;
  p.flight.mode = AltitudeMode::kConstantAltitude;
  p.max_iterations = 20000;
  return p;
}
// The flown trajectory, not only the waypoints, keeps the clearance: sample it densely and
// measure clearance with the independent point query (a check that does not share the
// segment and arc code paths it verifies).
double min_flown_clearance(const world::World& w, const PlanResult& r, const FlightConstraints& fc) {
  double best = 1e9;
  for (const FlownPiece& piece : flown_path(r.waypoints, fc.turn_radius_m, fc.kappa)) {
    for (int i = 0; i <= 200; ++i) {
      const double s = i / 200.0;
      const Vec2 p = piece.is_arc ? piece.arc.at(s) : piece.segment.at(s);
      best = std::min(best, w.clearance_m(Vec3(p.x(), p.y(), -fc.altitude_m), 1000.0));
    }
  }
  return best;
}
}  // namespace

// Property over many seeds: every path found obeys every rule, including its kappa-arcs, and
// smoothing never breaks one and never lengthens the path.
TEST(Rrt, PathsInRandomCitiesObeyEveryRuleOverManySeeds) {
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const world::World w = world::generate_city(paper_city(seed));
    PlannerParams p = paper_params();
    p.flight.kappa = static_cast<double>(seed % 3) * 0.5;  // 0, 0.5, 1
    geometry::Rng rng(seed);
    const PlanResult r = plan_path(w, ned_from(0, 0, 50), ned_from(800, 800, 50), p, rng);
    if (!r.found()) continue;
    ++found;
    const PathRules rules(w, r.flight);
    const auto raw_violation = rules.check(r.raw_waypoints);
    EXPECT_FALSE(raw_violation) << "seed " << seed << ": " << raw_violation->message;
    const auto violation = rules.check(r.waypoints);
    EXPECT_FALSE(violation) << "seed " << seed << ": " << violation->message;
    EXPECT_LE(r.waypoints.size(), r.raw_waypoints.size());
    EXPECT_LE(path_length_m(r.waypoints), path_length_m(r.raw_waypoints) + 1e-9);
    EXPECT_GE(min_flown_clearance(w, r, r.flight), r.flight.clearance_m - 1e-6) << "seed " << seed;
    EXPECT_EQ(r.waypoints.front(), ned_from(0, 0, 50));
    EXPECT_EQ(r.waypoints.back(), ned_from(800, 800, 50));
  }
  EXPECT_GE(found, 57);  // the paper's city is solved nearly always within the budget
}

TEST(Rrt, ClimbModeRespectsSlopeLimits) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const world::World w = world::generate_city(paper_city(seed));
    PlannerParams p = paper_params();
    p.flight.mode = AltitudeMode::kConstantClimb;
    geometry::Rng rng(seed);
    const PlanResult r = plan_path(w, ned_from(0, 0, 30), ned_from(800, 800, 90), p, rng);
    ASSERT_TRUE(r.found()) << r.message;
    const auto v = PathRules(w, r.flight).check(r.waypoints);
    EXPECT_FALSE(v) << v->message;
    for (std::size_t i = 1; i < r.waypoints.size(); ++i) {
      const Vec3 d = r.waypoints[i] - r.waypoints[i - 1];
      EXPECT_LE(std::abs(d.z()), std::hypot(d.x(), d.y()) * std::tan(p.flight.max_climb_rad) + 1e-6);
    }
  }
}

TEST(Rrt, SameSeedSamePath) {
  const world::World w = world::generate_city(paper_city(3));
  geometry::Rng a(99), b(99);
  const PlanResult ra = plan_path(w, ned_from(0, 0, 50), ned_from(800, 800, 50), paper_params(), a);
  const PlanResult rb = plan_path(w, ned_from(0, 0, 50), ned_from(800, 800, 50), paper_params(), b);
  ASSERT_TRUE(ra.found());
  EXPECT_EQ(ra.waypoints, rb.waypoints);
  EXPECT_EQ(ra.tree.size(), rb.tree.size());
}

TEST(Rrt, InvalidEndpointsSayWhatAndWhere) {
  const world::World w = world::generate_city(paper_city(1));
  geometry::Rng rng(1);
  // Block (0, 0) spans north/east 15..65 m.
  PlanResult r = plan_path(w, ned_from(40, 40, 10), ned_from(800, 800, 10), paper_params(), rng);
  EXPECT_EQ(r.status, PlanStatus::kStartInvalid);
  EXPECT_NE(r.message.find("inside building 'block 0,0'"), std::string::npos) << r.message;
  r = plan_path(w, ned_from(0, 0, 50), ned_from(5000, 0, 50), paper_params(), rng);
  EXPECT_EQ(r.status, PlanStatus::kGoalInvalid);
  EXPECT_NE(r.message.find("outside the world bounds"), std::string::npos) << r.message;
  PlannerParams bad = paper_params();
  bad.flight.kappa = 2.0;
  r = plan_path(w, ned_from(0, 0, 50), ned_from(800, 800, 50), bad, rng);
  EXPECT_EQ(r.status, PlanStatus::kInvalidParameters);
  EXPECT_NE(r.message.find("kappa"), std::string::npos);
  bad = paper_params();
  for (const std::size_t n : {std::size_t{0}, kMaxIterations + 1, std::size_t{18446744073709551615ULL}}) {
    bad.max_iterations = n;
    r = plan_path(w, ned_from(0, 0, 50), ned_from(800, 800, 50), bad, rng);
    EXPECT_EQ(r.status, PlanStatus::kInvalidParameters) << n;
    EXPECT_NE(r.message.find("max_iterations"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("out of range [1, 1e+07]"), std::string::npos) << r.message;
  }
}

TEST(Rrt, AGoalOnTheStartOrStraightAboveItIsRefused) {
  const world::World w = world::generate_city(paper_city(1));
  PlannerParams climb = paper_params();
  climb.flight.mode = AltitudeMode::kConstantClimb;
  for (const PlannerParams& p : {paper_params(), climb}) {
    for (const Vec3& goal : {ned_from(0, 0, 50), ned_from(0.5, 0.3, 50), ned_from(0, 0, 90)}) {
      geometry::Rng rng(1);
      const PlanResult r = plan_path(w, ned_from(0, 0, 50), goal, p, rng);
      EXPECT_EQ(r.status, PlanStatus::kGoalInvalid) << r.message;
      EXPECT_NE(r.message.find("from the start horizontally"), std::string::npos) << r.message;
    }
  }
  geometry::Rng rng(1);
  EXPECT_TRUE(plan_path(w, ned_from(0, 0, 50), ned_from(0, 5, 50), paper_params(), rng).found());
}

// Streets of 10 m with every block above the flight altitude: no 50 m-radius turn fits.
world::World impossible_city() {
  world::CityParams c = paper_city(1);
  c.street_width_m = 10.0;
  c.mean_height_m = 500.0;
  c.height_sd_m = 0.0;
  return world::generate_city(c);
}

TEST(Rrt, ImpossibleCityReportsNoPathWithinBudget) {
  const world::World w = impossible_city();
  PlannerParams p = paper_params();
  p.max_iterations = 3000;
  geometry::Rng rng(1);
  const PlanResult r = plan_path(w, ned_from(0, 0, 50), ned_from(600, 600, 50), p, rng);
  EXPECT_EQ(r.status, PlanStatus::kNoPathWithinBudget);
  EXPECT_GT(r.tree.size(), 1u);
}

TEST(Rrt, BudgetCallbackStopsThePlanner) {
  const world::World w = impossible_city();
  PlannerParams p = paper_params();
  int calls = 0;
  PlanBudget budget{[&] { return ++calls >= 10; }, nullptr};
  geometry::Rng rng(1);
  const PlanResult r = plan_path(w, ned_from(0, 0, 50), ned_from(600, 600, 50), p, rng, budget);
  EXPECT_EQ(r.status, PlanStatus::kNoPathWithinBudget);
  EXPECT_LE(r.iterations, 10u * 16u);
}

TEST(Rrt, AnytimeModeApproachesTheShortestPath) {
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const world::World w = world::generate_city(paper_city(seed));
    PlannerParams p = paper_params();
    p.anytime = true;
    p.max_iterations = 20000;
    geometry::Rng rng(seed);
    const PlanResult r = plan_path(w, ned_from(0, 0, 50), ned_from(800, 800, 50), p, rng);
    ASSERT_TRUE(r.found());
    const VisibilityResult best = shortest_path_at_altitude(w, {0, 0}, {800, 800}, 50.0, p.flight.clearance_m);
    ASSERT_TRUE(best.found);
    EXPECT_GE(r.length_m, best.length_m - 1e-6);  // no path beats the visibility graph
    EXPECT_LE(r.length_m, 1.15 * best.length_m) << "seed " << seed;
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

TEST(Rrt, ConstantHeightFollowsTerrainOverAHill) {
  // A smooth hill, 60 m high, in the middle of a 1 km square.
  world::HeightGrid g;
  g.north_of_row0_m = 1000.0;
  g.east_of_col0_m = 0.0;
  g.spacing_north_m = g.spacing_east_m = 20.0;
  g.rows = g.cols = 51;
  for (std::size_t r = 0; r < g.rows; ++r)
    for (std::size_t c = 0; c < g.cols; ++c) {
      const double n = 1000.0 - 20.0 * static_cast<double>(r), e = 20.0 * static_cast<double>(c);
      g.heights_m.push_back(60.0 * std::exp(-((n - 500) * (n - 500) + (e - 500) * (e - 500)) / (2 * 150.0 * 150.0)));
    }
  world::WorldBounds b{{{0, 0}, {1000, 1000}}, 0.0, 400.0};
  const world::World w(b, world::Terrain::from_grid(g), {});
  PlannerParams p = paper_params();
  p.flight.mode = AltitudeMode::kConstantHeight;
  p.flight.height_agl_m = 40.0;
  geometry::Rng rng(5);
  const PlanResult r = plan_path(w, ned_from(100, 100, 0), ned_from(900, 900, 0), p, rng);
  ASSERT_TRUE(r.found()) << r.message;
  for (const Vec3& q : r.waypoints)
    EXPECT_NEAR(-q.z(), w.terrain().height_at(geometry::horizontal(q)) + 40.0, 1e-9);
  const auto v = PathRules(w, r.flight).check(r.waypoints);
  EXPECT_FALSE(v) << v->message;
}

// Property: with a start heading, the start's corner obeys the same rules as every other,
// so the first leg leaves within the turn the aircraft can fly from that heading.
TEST(Rrt, StartHeadingShapesTheFirstLegOverManySeeds) {
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const world::World w = world::generate_city(paper_city(seed));
    PlannerParams p = paper_params();
    p.flight.start_heading_rad = 0.0;  // north, up the street leaving the corner
    geometry::Rng rng(seed);
    const PlanResult r = plan_path(w, ned_from(0, 0, 50), ned_from(800, 800, 50), p, rng);
    if (!r.found()) continue;
    ++found;
    const PathRules rules(w, r.flight);
    const auto v = rules.check(r.waypoints);
    EXPECT_FALSE(v) << "seed " << seed << ": " << v->message;
    // The first corner's fillet starts R tan(phi / 2) south of (0, 0) on the virtual
    // approach, and the map ends 15 m south: so phi <= 2 atan(15 / 50), 33.4 deg.
    const Vec3 d = r.waypoints[1] - r.waypoints[0];
    EXPECT_LE(std::abs(std::atan2(d.y(), d.x())), 2.0 * std::atan(15.0 / 50.0) + 1e-9) << "seed " << seed;
  }
  EXPECT_GE(found, 28);
  // The same path without the heading breaks the rule when a heading is imposed afterwards,
  // for some seed: the check does see the start corner.
  bool some_violation = false;
  for (std::uint64_t seed = 1; seed <= 30 && !some_violation; ++seed) {
    const world::World w = world::generate_city(paper_city(seed));
    geometry::Rng rng(seed);
    const PlanResult r = plan_path(w, ned_from(0, 0, 50), ned_from(800, 800, 50), paper_params(), rng);
    if (!r.found()) continue;
    FlightConstraints with_heading = r.flight;
    with_heading.start_heading_rad = geometry::deg_to_rad(-90.0);  // west, out of the map
    some_violation = PathRules(w, with_heading).check(r.waypoints).has_value();
  }
  EXPECT_TRUE(some_violation);
}
