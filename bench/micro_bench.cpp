// Micro-benchmarks of the exact tests the planner spends its time in, on the paper city
// (§VI.B: 30 m streets, 10 x 10 blocks), for profiling.
#include <benchmark/benchmark.h>

#include <cmath>
#include <optional>

#include "mavoid/geometry/random.hpp"
#include "mavoid/planning/constraints.hpp"
#include "mavoid/planning/rrt.hpp"
#include "mavoid/reactive/avoidance.hpp"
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

// Laser-ranger ray casts (400 m beam): the analytic World::raycast against the method it
// replaced, bisection on the exact segment test (copied here as the baseline), on the same
// rays.
std::optional<double> bisection_raycast(const world::World& w, const Vec3& origin, const Vec3& direction,
                                        double max_range_m) {
  const Vec3 end = origin + direction * (max_range_m / direction.norm());
  if (w.segment_free(origin, end, 0.0)) return std::nullopt;
  if (!w.segment_free(origin, origin, 0.0)) return 0.0;
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (w.segment_free(origin, origin + (end - origin) * mid, 0.0)) lo = mid; else hi = mid;
  }
  return hi * max_range_m;
}

struct Ray {
  Vec3 origin;
  Vec3 direction;
};

// From 50 m altitude anywhere in the paper city outside the buildings, any heading, within
// 0.3 rad of level.
const std::vector<Ray>& city_rays() {
  static const std::vector<Ray> rays = [] {
    geometry::Rng rng(11);
    std::vector<Ray> out;
    const world::World& w = paper_city();
    const geometry::Box2 box = w.bounds().horizontal;
    while (out.size() < 1024) {
      const Vec3 o = geometry::ned_from(geometry::uniform(rng, box.min.x(), box.max.x()),
                                        geometry::uniform(rng, box.min.y(), box.max.y()), 50.0);
      if (w.point_obstruction(o, 0.0)) continue;
      const geometry::Vec2 h = geometry::unit_from_heading(geometry::uniform(rng, -geometry::kPi, geometry::kPi));
      const double pitch = geometry::uniform(rng, -0.3, 0.3);
      out.push_back({o, Vec3(h.x() * std::cos(pitch), h.y() * std::cos(pitch), -std::sin(pitch))});
    }
    return out;
  }();
  return rays;
}

// 200 x 200 posts 5 m apart (1 km square) of rolling hills with small roughness, no buildings.
const world::World& hills() {
  static const world::World w = [] {
    geometry::Rng rng(5);
    world::HeightGrid g;
    g.north_of_row0_m = 995.0;
    g.east_of_col0_m = 0.0;
    g.spacing_north_m = 5.0;
    g.spacing_east_m = 5.0;
    g.rows = 200;
    g.cols = 200;
    for (std::size_t r = 0; r < g.rows; ++r) {
      for (std::size_t c = 0; c < g.cols; ++c) {
        const double n = 995.0 - 5.0 * static_cast<double>(r);
        const double e = 5.0 * static_cast<double>(c);
        g.heights_m.push_back(40.0 + 25.0 * std::sin(n / 130.0) * std::cos(e / 170.0) + geometry::uniform(rng, -1.0, 1.0));
      }
    }
    world::Terrain t = world::Terrain::from_grid(std::move(g));
    const world::WorldBounds bounds{t.extent(), -100.0, 500.0};
    return world::World(bounds, std::move(t), {});
  }();
  return w;
}

// The same hills kept in a raster's own grid, turned 2 deg from north and slightly bent (as a
// UTM raster's grid is in the local frame), placed by a 125 m lattice: what a DEM with a CRS costs.
const world::World& hills_placed() {
  static const world::World w = [] {
    const world::Terrain& axis = hills().terrain();
    world::HeightGrid g = axis.grid();
    const double turn = 2.0 * geometry::kPi / 180.0;
    world::GridPlacement p;
    p.south_m = -250.0;
    p.west_m = -250.0;
    p.step_m = 125.0;
    p.rows = p.cols = 13;
    for (std::size_t r = 0; r < p.rows; ++r) {
      for (std::size_t c = 0; c < p.cols; ++c) {
        const double n = p.south_m + 125.0 * static_cast<double>(r), e = p.west_m + 125.0 * static_cast<double>(c);
        const double x = e * std::cos(turn) + n * std::sin(turn) + 1e-6 * e * n;
        const double y = n * std::cos(turn) - e * std::sin(turn);
        p.nodes.push_back({x / 5.0, (995.0 - y) / 5.0});
      }
    }
    p.extent = geometry::Box2{{40.0, 40.0}, {955.0, 955.0}};
    world::Terrain t = world::Terrain::from_raster(std::move(g), std::move(p));
    const world::WorldBounds bounds{t.extent(), -100.0, 500.0};
    return world::World(bounds, std::move(t), {});
  }();
  return w;
}

// 20..80 m above the ground, looking 0.1..0.6 rad down, any heading: most meet the ground.
const std::vector<Ray>& terrain_rays() {
  static const std::vector<Ray> rays = [] {
    geometry::Rng rng(13);
    std::vector<Ray> out;
    const world::World& w = hills();
    const geometry::Box2 box = w.bounds().horizontal;
    while (out.size() < 1024) {
      const geometry::Vec2 p(geometry::uniform(rng, box.min.x(), box.max.x()), geometry::uniform(rng, box.min.y(), box.max.y()));
      const Vec3 o = geometry::ned_from(p.x(), p.y(), w.terrain().height_at(p) + geometry::uniform(rng, 20.0, 80.0));
      const geometry::Vec2 h = geometry::unit_from_heading(geometry::uniform(rng, -geometry::kPi, geometry::kPi));
      const double pitch = geometry::uniform(rng, 0.1, 0.6);
      out.push_back({o, Vec3(h.x() * std::cos(pitch), h.y() * std::cos(pitch), std::sin(pitch))});
    }
    return out;
  }();
  return rays;
}

template <class Cast>
void run_rays(benchmark::State& state, const world::World& w, const std::vector<Ray>& rays, Cast cast) {
  std::size_t i = 0;
  for (auto _ : state) {
    const Ray& r = rays[i++ & 1023u];
    benchmark::DoNotOptimize(cast(w, r.origin, r.direction, 400.0));
  }
}
const auto analytic = [](const world::World& w, const Vec3& o, const Vec3& d, double range) {
  return w.raycast(o, d, range);
};

void raycast_city(benchmark::State& state) { run_rays(state, paper_city(), city_rays(), analytic); }
BENCHMARK(raycast_city);
void raycast_city_bisection(benchmark::State& state) { run_rays(state, paper_city(), city_rays(), bisection_raycast); }
BENCHMARK(raycast_city_bisection);
void raycast_terrain(benchmark::State& state) { run_rays(state, hills(), terrain_rays(), analytic); }
BENCHMARK(raycast_terrain);
void raycast_terrain_bisection(benchmark::State& state) { run_rays(state, hills(), terrain_rays(), bisection_raycast); }
BENCHMARK(raycast_terrain_bisection);
void raycast_terrain_placed(benchmark::State& state) { run_rays(state, hills_placed(), terrain_rays(), analytic); }
BENCHMARK(raycast_terrain_placed);
void raycast_terrain_placed_bisection(benchmark::State& state) {
  run_rays(state, hills_placed(), terrain_rays(), bisection_raycast);
}
BENCHMARK(raycast_terrain_placed_bisection);

}  // namespace


// The reactive planner's decision (§IV.B, issue target: under 20 us at 100 stored points):
// points scattered over a 40 m block 60-100 m ahead, a fresh random set per batch.
void avoidance_decision(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  geometry::Rng rng(21);
  std::vector<std::vector<geometry::Vec2>> sets(64);
  for (auto& set : sets)
    for (std::size_t k = 0; k < n; ++k)
      set.push_back({geometry::uniform(rng, 60, 100), geometry::uniform(rng, -20, 20)});
  reactive::AvoidancePlanner planner({90.0, 35.0, 30.0}, n);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& set = sets[i++ & 63u];
    benchmark::DoNotOptimize(planner.plan({0.0, 0.0}, 0.1, 0.0, set.data(), set.size()));
  }
}
BENCHMARK(avoidance_decision)->Arg(10)->Arg(100)->Arg(1000);

BENCHMARK_MAIN();
