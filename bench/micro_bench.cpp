// Micro-benchmarks of the exact tests the planner spends its time in, on the paper city
// (§VI.B: 30 m streets, 10 x 10 blocks), for profiling.
#include <benchmark/benchmark.h>

#include "mavoid/geometry/random.hpp"
#include "mavoid/planning/constraints.hpp"
#include "mavoid/planning/rrt.hpp"
#include "mavoid/world/city.hpp"

namespace {

using namespace mavoid;
using geometry::Vec3;

const world::World& paper_city() {
  static const world::World w = world::generate_city(world::CityParams{});
  return w;
}

// Segments at 50 m altitude with random ends; length fixed, direction random.
std::vector<std::pair<Vec3, Vec3>> segments(double length_m) {
  geometry::Rng rng(7);
  std::vector<std::pair<Vec3, Vec3>> out;
  const geometry::Box2 box = paper_city().bounds().horizontal;
  while (out.size() < 1024) {
    const geometry::Vec2 a(geometry::uniform(rng, box.min.x(), box.max.x()), geometry::uniform(rng, box.min.y(), box.max.y()));
    const geometry::Vec2 b = a + length_m * geometry::unit_from_heading(geometry::uniform(rng, -geometry::kPi, geometry::kPi));
    out.emplace_back(geometry::ned_from(a.x(), a.y(), 50.0), geometry::ned_from(b.x(), b.y(), 50.0));
  }
  return out;
}

void segment_obstruction(benchmark::State& state) {
  const world::World& w = paper_city();
  const auto segs = segments(static_cast<double>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = segs[i++ & 1023u];
    benchmark::DoNotOptimize(w.segment_obstruction(a, b, 5.0));
  }
}
BENCHMARK(segment_obstruction)->Arg(50)->Arg(1000);

void kappa_corner(benchmark::State& state) {
  geometry::Rng rng(3);
  std::vector<geometry::Vec2> dirs;
  for (int k = 0; k < 1024; ++k) dirs.push_back(geometry::unit_from_heading(geometry::uniform(rng, -1.9, 1.9)));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(planning::kappa_corner({400.0, 400.0}, {1.0, 0.0}, dirs[i++ & 1023u], 50.0, 1.0));
  }
}
BENCHMARK(kappa_corner);

void corner_ok(benchmark::State& state) {
  const world::World& w = paper_city();
  const planning::PathRules rules(w, planning::FlightConstraints{.altitude_m = 50.0});
  const auto segs = segments(50.0);
  geometry::Rng rng(5);
  std::vector<Vec3> next;
  for (const auto& [a, b] : segs) {
    const geometry::Vec2 d = (geometry::horizontal(b) - geometry::horizontal(a)).normalized();
    const double h = geometry::heading_of(d) + geometry::uniform(rng, -1.9, 1.9);
    const geometry::Vec2 n = geometry::horizontal(b) + 50.0 * geometry::unit_from_heading(h);
    next.push_back(geometry::ned_from(n.x(), n.y(), 50.0));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023u;
    benchmark::DoNotOptimize(rules.corner_ok(segs[k].first, segs[k].second, next[k]));
  }
}
BENCHMARK(corner_ok);

// One first-path plan corner to corner through the paper city, a new planner seed each time:
// the unit the profile in docs/benchmarks.md is taken over.
void plan_paper_city(benchmark::State& state) {
  const world::World& w = paper_city();
  std::uint64_t seed = 1;
  for (auto _ : state) {
    geometry::Rng rng(seed++);
    benchmark::DoNotOptimize(planning::plan_path(w, geometry::ned_from(0, 0, 50), geometry::ned_from(800, 800, 50),
                                                 planning::PlannerParams{}, rng));
  }
}
BENCHMARK(plan_paper_city)->Iterations(20);

}  // namespace

BENCHMARK_MAIN();
