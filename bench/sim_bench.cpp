// Simulation speed (issue: at least 2000 x real time for the 6-DOF model at 100 Hz with the
// autopilot running, on one core): simulated seconds per wall-clock second of the whole loop
// (sensors, autopilot, wind with gusts, model, collision and clearance checks) flying a planned
// path through the paper city, for both models, beside the cost of each part alone.
// docs/benchmarks.md has the table and the command.
#include <benchmark/benchmark.h>

#include "mavoid/planning/rrt.hpp"
#include "mavoid/sim/popup_campaign.hpp"
#include "mavoid/sim/simulation.hpp"
#include "mavoid/aircraft/rigid_body.hpp"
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
void fly(benchmark::State& state, aircraft::ModelKind model, bool small_airframe = false, bool book_loops = false) {
  sim::SimParams p;
  p.model = model;
  if (book_loops) {  // the baseline of the altitude-holding work: the book's PI altitude loop
    p.autopilot.climb_rate_feedback = 0.0;
    p.autopilot.pitch_error_max_rad = geometry::deg_to_rad(10.0);
  }
  if (small_airframe) {  // scenarios/paper-city-small.yaml's aircraft, without its pop-ups
    p.airframe = aircraft::ultrastick25e_airframe();
    p.autopilot.airspeed_mps = 17.0;
  }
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
// The same flight with the laser scanning at 3 Hz and the reactive planner in the loop, two
// pop-up towers on the path (scenarios/paper-city-popups.yaml): the cost of §IV beside fly_6dof.
void fly_popups(benchmark::State& state, const std::vector<double>& fractions, bool replan) {
  sim::SimParams p;
  p.reactive.replan.enabled = replan;
  p.model = aircraft::ModelKind::kSixDof;
  p.wind.steady_ned_mps = {0.0, 0.3 * p.autopilot.airspeed_mps, 0.0};
  p.wind.gusts.enabled = true;
  p.laser_enabled = true;
  const sim::Mission& m = paper_mission();
  // Towers at 8 % and 90 % of the path's length, as the scenario places them.
  std::vector<sim::PopupBox> popups;
  for (const double fraction : fractions) popups.push_back({sim::point_along(m.waypoints, fraction), 20.0, 20.0, 100.0, ""});
  const world::World truth = sim::with_popups(paper_city(), popups);
  double simulated_s = 0.0;
  std::size_t avoidances = 0, replans = 0;
  for (auto _ : state) {
    const sim::FlightResult r = sim::fly(truth, m, p, &paper_city());
    simulated_s += r.summary.flight_time_s;
    avoidances += r.summary.avoidances;
    replans += r.summary.replans + r.summary.replans_failed;
    benchmark::DoNotOptimize(r.summary.min_clearance_m);
  }
  state.counters["realtime_x"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["avoidances_per_run"] = static_cast<double>(avoidances) / static_cast<double>(state.iterations());
  state.counters["replans_run_per_run"] = static_cast<double>(replans) / static_cast<double>(state.iterations());
  state.counters["sim_s_per_run"] = simulated_s / static_cast<double>(state.iterations());
}
void fly_6dof_popups(benchmark::State& s) { fly_popups(s, {0.08, 0.9}, true); }
void fly_6dof_popups_no_replan(benchmark::State& s) { fly_popups(s, {0.08, 0.9}, false); }
// The pop-up campaign's city 0 (seed 1), towers at 0.2, 0.3, 0.5 and 0.6 of its path, in turn:
// the paper's triangles hit a wall beside the street at each, the replanning aircraft flies a
// new mission round each (sim_test checks both). Whole flights, 6-DOF, wind and gusts.
// With towers at 0.4 and 0.8 (20 and 40 m wide) instead, the replanning aircraft finds no
// replan for long and takes the last resort 6-14 times a flight, replanning (and failing) about
// every laser shot meanwhile: the loop's worst case.
void fly_city_towers(benchmark::State& state, sim::PopupCondition condition, bool last_resort = false) {
  static const sim::PopupCampaignParams p = [] {
    sim::PopupCampaignParams q;
    q.judge_collisions = false;  // the flights alone are timed
    return q;
  }();
  static const sim::PopupCityPlan plan = sim::plan_popup_city(p, 0);
  const double fractions[] = {0.2, 0.3, 0.5, 0.6};
  const double hard_fractions[] = {0.4, 0.4, 0.8, 0.8};
  const double hard_widths[] = {20.0, 40.0, 20.0, 40.0};
  double simulated_s = 0.0;
  std::size_t replans = 0, collisions = 0, escapes = 0, k = 0;
  for (auto _ : state) {
    sim::FlightResult r;
    const std::size_t i = k++ % 4;
    const sim::PopupOutcome o = last_resort ? sim::run_popup_case(p, plan, hard_fractions[i], hard_widths[i], condition, &r)
                                            : sim::run_popup_case(p, plan, fractions[i], 20.0, condition, &r);
    simulated_s += o.flight_time_s;
    escapes += o.escapes;
    replans += o.replans + o.replans_failed;
    collisions += o.collided ? 1 : 0;
    benchmark::DoNotOptimize(r.summary.min_clearance_m);
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["realtime_x"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["replans_run_per_run"] = static_cast<double>(replans) / n;
  state.counters["collisions_per_run"] = static_cast<double>(collisions) / n;
  state.counters["escapes_per_run"] = static_cast<double>(escapes) / n;
  state.counters["sim_s_per_run"] = simulated_s / n;
}
void fly_6dof_city_towers_replan(benchmark::State& s) { fly_city_towers(s, sim::PopupCondition::kReplan); }
void fly_6dof_city_towers_paper(benchmark::State& s) { fly_city_towers(s, sim::PopupCondition::kPaper); }
void fly_6dof_city_towers_last_resort(benchmark::State& s) { fly_city_towers(s, sim::PopupCondition::kReplan, true); }
// A tower 5 m above the flight (55 m; flight at 50 m) in the pop-up campaign's seed-3 city 6 at
// 0.6 of its path, 20 and 40 m wide in turn: no replan is found at first sight, the elevation
// probe finds the top within reach and the aircraft climbs over it (docs/reactive.md, "The last
// resort"). The loop with the probe's shots and the climb held.
void fly_6dof_city_tower_climbed_over(benchmark::State& state) {
  static const sim::PopupCampaignParams p = [] {
    sim::PopupCampaignParams q;
    q.judge_collisions = false;
    q.seed = 3;
    q.tower_height_m = 55.0;
    return q;
  }();
  static const sim::PopupCityPlan plan = sim::plan_popup_city(p, 6);
  const double widths[] = {20.0, 40.0};
  double simulated_s = 0.0;
  std::size_t climbs_over = 0, collisions = 0, k = 0;
  for (auto _ : state) {
    sim::FlightResult r;
    const sim::PopupOutcome o = sim::run_popup_case(p, plan, 0.6, widths[k++ % 2], sim::PopupCondition::kReplan, &r);
    simulated_s += o.flight_time_s;
    climbs_over += o.climbs_over;
    collisions += o.collided ? 1 : 0;
    benchmark::DoNotOptimize(r.summary.min_clearance_m);
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["realtime_x"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["climbs_over_per_run"] = static_cast<double>(climbs_over) / n;
  state.counters["collisions_per_run"] = static_cast<double>(collisions) / n;
  state.counters["sim_s_per_run"] = simulated_s / n;
}
BENCHMARK(fly_6dof_popups)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(fly_6dof_popups_no_replan)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(fly_6dof_city_towers_replan)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(8);
BENCHMARK(fly_6dof_city_towers_paper)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(8);
BENCHMARK(fly_6dof_city_towers_last_resort)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(8);
BENCHMARK(fly_6dof_city_tower_climbed_over)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(8);

// One decision of the reactive planner in the loop (flight::ReactiveGuidance::decide) while
// avoiding, with N obstacle points stored on a wall across the path: the resume test, the six
// steps and the check that the side flown is still open, as after every laser return.
void reactive_decide_avoiding(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  flight::ReactiveParams params;
  params.avoidance = {90.0, 35.0, 30.0};
  params.point_capacity = n;
  flight::ReactiveGuidance g(params, 1, nullptr);
  flight::PathManager mission;
  if (!mission.load({Vec3{0, 0, -40}, Vec3{1000, 0, -40}}, 30.0, 1.0).empty()) state.SkipWithError("mission");
  reactive::AircraftPose pose;
  pose.position_ned_m = {420.0, 0.0, -40.0};
  pose.airspeed_mps = pose.groundspeed_mps = 20.0;
  pose.course_rad = 0.0;
  geometry::Rng rng(8);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 target{geometry::uniform(rng, 500.0, 520.0), geometry::uniform(rng, -10.0, 10.0), -40.0};
    vehicle::LaserReturn r;
    r.fresh = true;
    r.hit = true;
    r.fired = geometry::gimbal_angles_to(target, pose.position_ned_m, 0.0, 0.0, 0.0);
    r.range_m = (target - pose.position_ned_m).norm();
    g.record(pose, r, 40.0);
  }
  if (!g.decide(pose, 0.0, 0.0, mission, 40.0, 0.0) || !g.avoiding()) state.SkipWithError("no avoidance");
  for (auto _ : state) benchmark::DoNotOptimize(g.decide(pose, 0.0, 0.0, mission, 40.0, 1.0));
}
BENCHMARK(reactive_decide_avoiding)->Arg(10)->Arg(100)->Arg(1000);

void fly_6dof(benchmark::State& s) { fly(s, aircraft::ModelKind::kSixDof); }
void fly_6dof_book_loops(benchmark::State& s) { fly(s, aircraft::ModelKind::kSixDof, false, true); }
void fly_guidance(benchmark::State& s) { fly(s, aircraft::ModelKind::kGuidance); }
// The Ultra Stick 25e: its propeller's speed is solved at every force evaluation (four per
// RK4 step), and it has the yaw damper.
void fly_6dof_ultrastick(benchmark::State& s) { fly(s, aircraft::ModelKind::kSixDof, true); }
BENCHMARK(fly_6dof)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(fly_6dof_book_loops)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(fly_6dof_ultrastick)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(fly_guidance)->Unit(benchmark::kMillisecond)->UseRealTime();

// Parts alone, per 10 ms step.
void rigid_body_step(benchmark::State& state, const aircraft::Airframe& a, double airspeed_mps) {
  aircraft::RigidBodyModel m(a);
  m.reset({ned_from(0, 0, 100), 0.0, airspeed_mps, 0.0}, Vec3::Zero());
  vehicle::ActuatorCommands c;
  c.surfaces = m.trim_surfaces();
  for (auto _ : state) {
    m.step(c, Vec3::Zero(), 0.01);
    benchmark::DoNotOptimize(m.state());
  }
}
void rigid_body_step_aerosonde(benchmark::State& s) { rigid_body_step(s, aircraft::aerosonde_airframe(), 20.0); }
void rigid_body_step_ultrastick(benchmark::State& s) { rigid_body_step(s, aircraft::ultrastick25e_airframe(), 17.0); }
BENCHMARK(rigid_body_step_aerosonde);
BENCHMARK(rigid_body_step_ultrastick);

void guidance_step(benchmark::State& state) {
  aircraft::GuidanceModel m({});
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
