// Replanning in flight (flight::Replanner; docs/benchmarks.md, "Replanning in flight"): the
// time of one replan at the paper city, as the aircraft would run it between two laser shots,
// with its median, p99 and worst over many towers, and the heap it takes while it runs (its
// own binary: a global operator new that tracks the live bytes). A 3 Hz scan leaves 333 ms
// between shots, the fixed laser's 10 Hz 100 ms.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <new>
#include <vector>

#include "mavoid/planning/rrt.hpp"
#include "mavoid/sim/simulation.hpp"
#include "mavoid/flight/replanner.hpp"
#include "mavoid/world/city.hpp"

namespace {
std::atomic<long long> g_live{0}, g_peak{0};
}  // namespace

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

// Each block carries its size in front, so that delete can take it off the live count.
void* operator new(std::size_t n) {
  auto* p = static_cast<std::size_t*>(std::malloc(n + sizeof(std::max_align_t)));
  if (!p) throw std::bad_alloc();
  *p = n;
  const long long live = g_live += static_cast<long long>(n);
  long long peak = g_peak.load();
  while (live > peak && !g_peak.compare_exchange_weak(peak, live)) {
  }
  return reinterpret_cast<char*>(p) + sizeof(std::max_align_t);
}
void operator delete(void* q) noexcept {
  if (!q) return;
  auto* p = reinterpret_cast<std::size_t*>(static_cast<char*>(q) - sizeof(std::max_align_t));
  g_live -= static_cast<long long>(*p);
  std::free(p);
}
void operator delete(void* q, std::size_t) noexcept { operator delete(q); }

namespace {

using namespace mavoid;
using geometry::Vec3;

const world::World& paper_city() {
  static const world::World w = world::generate_city(world::CityParams{});
  return w;
}

// The default job's mission: the paper city planned for the Aerosonde in 6 m/s (69 m, 7 m).
const sim::Mission& paper_mission() {
  static const sim::Mission m = [] {
    planning::PlannerParams p;
    p.flight.altitude_m = 50.0;
    p.flight.turn_radius_m = 69.0;
    p.flight.clearance_m = 7.0;
    p.max_iterations = 20000;
    geometry::Rng rng(1);
    const auto r = planning::plan_path(paper_city(), geometry::ned_from(0, 0, 50), geometry::ned_from(800, 800, 50), p, rng);
    return sim::Mission{r.waypoints, r.flight};
  }();
  return m;
}

// Towers on the path at 30 fractions of its length; for each, the aircraft 300 m back along the
// path and five hits on the tower's face (what the laser has when a street replan runs).
struct Case {
  flight::ReplanRequest request;
  reactive::PointMemory hits{8};
  // A full store of kept hits (ReplanParams::kept_hits, 128): pop-ups passed earlier, 25 m
  // beside the path flown, on alternate sides.
  reactive::PointMemory kept{128};
  std::vector<Vec3> mission;
};
std::vector<Case>& cases() {
  static std::vector<Case> out = [] {
    std::vector<Case> v;
    const sim::Mission& m = paper_mission();
    double length = 0.0;
    for (std::size_t i = 1; i < m.waypoints.size(); ++i) length += geometry::horizontal(m.waypoints[i] - m.waypoints[i - 1]).norm();
    for (int k = 0; k < 30; ++k) {
      const double f = 0.3 + 0.6 * k / 29.0;
      const geometry::Vec2 tower = sim::point_along(m.waypoints, f);
      const geometry::Vec2 from = sim::point_along(m.waypoints, f - 300.0 / length);
      const geometry::Vec2 u = (tower - from).normalized();
      const geometry::Vec2 n = geometry::right_normal(u);
      Case c;
      c.mission = m.waypoints;
      // The waypoint flown towards: the first one beyond the aircraft's place.
      std::size_t next = 1;
      for (double along = 0.0; next < m.waypoints.size(); ++next) {
        along += geometry::horizontal(m.waypoints[next] - m.waypoints[next - 1]).norm();
        if (along > (f * length - 300.0)) break;
      }
      c.request.position_ned_m = {from.x(), from.y(), -50.0};
      c.request.course_rad = geometry::heading_of(u);
      c.request.lead_m = 20.0;
      c.request.next_waypoint = std::min(next, m.waypoints.size() - 1);
      c.request.flight = m.flight;
      for (const double across : {-8.0, -4.0, 0.0, 4.0, 8.0}) {
        reactive::ScanPoint p;
        p.origin_ned_m = c.request.position_ned_m;
        const geometry::Vec2 q = tower - 10.0 * u + across * n;
        p.position_ned_m = {q.x(), q.y(), -50.0};
        p.hit = true;
        c.hits.add(p);
      }
      const double flown = f - 300.0 / length;
      for (std::size_t j = 0; j < c.kept.capacity(); ++j) {
        const double g = flown * (static_cast<double>(j) + 0.5) / static_cast<double>(c.kept.capacity());
        const geometry::Vec2 on = sim::point_along(m.waypoints, g);
        const geometry::Vec2 ahead = sim::point_along(m.waypoints, g + 1.0 / length) - on;
        const geometry::Vec2 side = geometry::right_normal(ahead.normalized()) * (j % 2 == 0 ? 25.0 : -25.0);
        reactive::ScanPoint p;
        p.origin_ned_m = {on.x(), on.y(), -50.0};
        p.position_ned_m = {on.x() + side.x(), on.y() + side.y(), -50.0};
        p.hit = true;
        c.kept.add(p);
      }
      v.push_back(std::move(c));
    }
    for (Case& c : v) c.request.mission = &c.mission;
    return v;
  }();
  return out;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

// One replan per iteration, round the 30 towers in turn (and, with_kept, round a full store of
// kept hits too). Counters: the per-call median, p99 and worst wall time (ms), the share found,
// and the heap it held at its peak (MB).
void replan_round(benchmark::State& state, bool with_kept) {
  flight::ReplanParams params;
  params.obstacle_half_width_m = 0.5 * 35.0 + 1.0 - 7.0;
  params.obstacle_depth_m = 17.5;
  flight::Replanner replanner(params, paper_city(), 1);
  std::vector<Case>& all = cases();
  std::vector<double> ms;
  std::size_t found = 0, k = 0;
  long long peak_bytes = 0;
  for (auto _ : state) {
    Case& c = all[k++ % all.size()];
    const long long before = g_live.load();
    g_peak = before;
    const auto t0 = std::chrono::steady_clock::now();
    const flight::ReplanResult r = replanner.replan(c.request, c.hits, with_kept ? &c.kept : nullptr);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    peak_bytes = std::max(peak_bytes, g_peak.load() - before);
    found += r.found() ? 1 : 0;
    benchmark::DoNotOptimize(r.waypoints.data());
  }
  state.counters["median_ms"] = quantile(ms, 0.5);
  state.counters["p99_ms"] = quantile(ms, 0.99);
  state.counters["max_ms"] = quantile(ms, 1.0);
  state.counters["found"] = static_cast<double>(found) / static_cast<double>(ms.size());
  state.counters["peak_heap_MB"] = static_cast<double>(peak_bytes) / 1e6;
}
void replan_paper_city(benchmark::State& state) { replan_round(state, false); }
void replan_paper_city_kept_hits(benchmark::State& state) { replan_round(state, true); }
BENCHMARK(replan_paper_city)->Iterations(300)->Unit(benchmark::kMillisecond);
BENCHMARK(replan_paper_city_kept_hits)->Iterations(300)->Unit(benchmark::kMillisecond);

// The a priori plan of the same city beside it: what the replan reuses.
void plan_paper_city_as_the_job(benchmark::State& state) {
  planning::PlannerParams p;
  p.flight = paper_mission().flight;
  p.max_iterations = 20000;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    geometry::Rng rng(seed++);
    const auto r = planning::plan_path(paper_city(), geometry::ned_from(0, 0, 50), geometry::ned_from(800, 800, 50), p, rng);
    benchmark::DoNotOptimize(r.waypoints.data());
  }
}
BENCHMARK(plan_paper_city_as_the_job)->Iterations(30)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
