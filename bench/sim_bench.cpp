// Simulation speed (issue: at least 2000 x real time for the 6-DOF model at 100 Hz with the
// autopilot running, on one core): simulated seconds per wall-clock second of the whole loop
// (sensors, autopilot, wind with gusts, model, collision and clearance checks) flying a planned
// path through the paper city, for both models, beside the cost of each part alone.
// docs/benchmarks.md has the table and the command.
#include <benchmark/benchmark.h>

#include "mavoid/planning/rrt.hpp"
#include "mavoid/sim/simulation.hpp"
#include "mavoid/vehicle/rigid_body.hpp"
#include "mavoid/world/city.hpp"

namespace {

using namespace mavoid;
using geometry::ned_from;
using geometry::Vec3;

const world::World& paper_city() {
  static const world::World w = world::generate_city(world::CityParams{});
  return w;
}

const sim::Mission& paper_mission() {
  static const sim::Mission m = [] {
    planning::PlannerParams p;
    p.flight.altitude_m = 50.0;
    p.max_iterations = 20000;
    geometry::Rng rng(1);
    const auto r = planning::plan_path(paper_city(), ned_from(0, 0, 50), ned_from(800, 800, 50), p, rng);
    return sim::Mission{r.waypoints, p.flight};
  }();
  return m;
}

// The whole loop. Counter realtime_x: simulated seconds per wall second (median over reps).
void fly(benchmark::State& state, vehicle::ModelKind model) {
  sim::SimParams p;
  p.model = model;
  p.wind.steady_ned_mps = {0.0, 0.3 * p.autopilot.airspeed_mps, 0.0};  // §VII.A: 30 % of airspeed
  p.wind.gusts.enabled = true;
  double simulated_s = 0.0;
  for (auto _ : state) {
    const sim::FlightResult r = sim::fly(paper_city(), paper_mission(), p);
    if (!r.summary.completed || r.summary.collided) state.SkipWithError("the flight did not complete cleanly");
    simulated_s += r.summary.flight_time_s;
    benchmark::DoNotOptimize(r.summary.min_clearance_m);
  }
  state.counters["realtime_x"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_run"] = simulated_s / static_cast<double>(state.iterations());
}
void fly_6dof(benchmark::State& s) { fly(s, vehicle::ModelKind::kSixDof); }
void fly_guidance(benchmark::State& s) { fly(s, vehicle::ModelKind::kGuidance); }
BENCHMARK(fly_6dof)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(fly_guidance)->Unit(benchmark::kMillisecond)->UseRealTime();

// Parts alone, per 10 ms step.
void rigid_body_step(benchmark::State& state) {
  const vehicle::Airframe a = vehicle::aerosonde_airframe();
  vehicle::RigidBodyModel m(a);
  m.reset({ned_from(0, 0, 100), 0.0, 20.0, 0.0}, Vec3::Zero());
  vehicle::ActuatorCommands c;
  c.surfaces = m.trim_surfaces();
  for (auto _ : state) {
    m.step(c, Vec3::Zero(), 0.01);
    benchmark::DoNotOptimize(m.state());
  }
}
BENCHMARK(rigid_body_step);

void guidance_step(benchmark::State& state) {
  vehicle::GuidanceModel m({});
  m.reset({ned_from(0, 0, 100), 0.0, 13.0, 0.0}, Vec3::Zero());
  vehicle::ActuatorCommands c;
  c.airspeed_cmd_mps = 13.0;
  c.altitude_cmd_m = 100.0;
  c.roll_cmd_rad = 0.3;
  for (auto _ : state) {
    m.step(c, Vec3::Zero(), 0.01);
    benchmark::DoNotOptimize(m.state());
  }
}
BENCHMARK(guidance_step);

void collision_check_per_step(benchmark::State& state) {
  // The straight piece flown in one step (0.13 m) against the city, as the loop does.
  const world::World& w = paper_city();
  geometry::Rng rng(5);
  std::vector<Vec3> points;
  for (int i = 0; i < 1024; ++i) points.push_back(ned_from(geometry::uniform(rng, 0, 800), geometry::uniform(rng, 0, 800), 50));
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec3& a = points[i++ & 1023u];
    benchmark::DoNotOptimize(w.segment_obstruction(a, a + Vec3{0.13, 0.0, 0.0}, 0.0));
  }
}
BENCHMARK(collision_check_per_step);

void clearance_query(benchmark::State& state) {
  const world::World& w = paper_city();
  geometry::Rng rng(6);
  std::vector<Vec3> points;
  for (int i = 0; i < 1024; ++i) points.push_back(ned_from(geometry::uniform(rng, 0, 800), geometry::uniform(rng, 0, 800), 50));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(w.clearance_m(points[i++ & 1023u], 100.0));
}
BENCHMARK(clearance_query);

}  // namespace

BENCHMARK_MAIN();
