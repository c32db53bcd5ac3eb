// Benchmark of the a priori planner against paper §VI.B and OMPL baselines, in one run
// (issue "A priori planner"; how to run and read it: docs/benchmarks.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mavoid/planning/rrt.hpp"
#include "mavoid/planning/visibility.hpp"
#include "mavoid/world/city.hpp"
#include "ompl_baselines.hpp"

namespace {

using namespace mavoid;
using geometry::Vec2;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kAltitudeM = 50.0;     // §VI.B: constant-altitude paths
constexpr double kTimeLimitS = 1.0;     // the "within 1 s"
constexpr double kAnytimeBudgetS = 0.25;

struct Options {
  int cities = 100;  // the 100 cities x 10 seeds; the full run takes under 5 minutes
  int seeds = 10;
  // The rows beyond the paper city, and the anytime runs, use fewer cities and seeds by
  // default so that the whole run stays near 25 minutes on two cores (docs/benchmarks.md).
  int extra_cities = 10;
  int extra_seeds = 5;
  int anytime_seeds = 5;
  bool quick = false;
  bool run_ours = true;
  bool run_ompl = true;
  std::string json_path;
  std::string command;
};

struct Config {
  std::string name;
  world::CityParams city;
  planning::AltitudeMode mode = planning::AltitudeMode::kConstantAltitude;
  bool ompl = true;     // OMPL baselines plan at constant altitude only
  bool anytime = false;
  bool headline = false;
  bool start_heading_north = false;  // ours with the Dubins baseline's start heading
  int cities = 0;
  int seeds = 0;
};

struct Run {
  std::uint64_t city_seed = 0;
  std::uint32_t seed = 0;
  bool found = false;        // a path, within the time limit
  bool verified = true;      // the path passed the independent re-check
  double time_s = kInf;      // to the first path; inf when none
  double total_s = 0.0;      // whole call
  double waypoints_raw = 0;  // before smoothing (OMPL: states)
  double waypoints = 0;      // after smoothing
  double length_ratio = kInf;  // path length / straight-line distance
  double vis_ratio = kInf;     // anytime: path length / visibility-graph shortest
  std::string note;
  [[nodiscard]] bool success() const { return found && verified; }
};

struct Series {
  std::string planner;
  bool anytime = false;
  bool ompl = false;
  std::vector<Run> runs;
  std::uint64_t motions_too_long = 0;
  bench::OmplPlanner which = bench::OmplPlanner::kDubinsRrt;  // when ompl
};

// Nearest-rank quantile; inf entries (failures) sort last.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

template <class F>
std::vector<double> collect(const Series& s, F f, bool successes_only) {
  std::vector<double> out;
  for (const Run& r : s.runs)
    if (!successes_only || r.success()) out.push_back(f(r));
  return out;
}

double success_rate(const Series& s) {
  if (s.runs.empty()) return std::nan("");
  const auto n = std::count_if(s.runs.begin(), s.runs.end(), [](const Run& r) { return r.success(); });
  return static_cast<double>(n) / static_cast<double>(s.runs.size());
}
// Time to first path over all runs, failures counted as never (inf).
double time_quantile(const Series& s, double q) {
  return quantile(collect(s, [](const Run& r) { return r.success() ? r.time_s : kInf; }, false), q);
}
std::size_t verify_failures(const Series& s) {
  return static_cast<std::size_t>(std::count_if(s.runs.begin(), s.runs.end(), [](const Run& r) { return r.found && !r.verified; }));
}

std::string ms(double seconds) {
  if (std::isnan(seconds)) return "—";
  if (!std::isfinite(seconds)) return fmt::format("> {:.0f}", kTimeLimitS * 1000.0);
  return seconds < 0.01 ? fmt::format("{:.3f}", seconds * 1000.0) : fmt::format("{:.1f}", seconds * 1000.0);
}
std::string num(double v, int digits) {
  if (std::isnan(v)) return "—";
  if (!std::isfinite(v)) return "∞";
  return fmt::format("{:.{}f}", v, digits);
}

Run run_ours(const world::World& w, const Vec2& goal, planning::AltitudeMode mode, bool anytime,
             std::uint64_t city_seed, std::uint32_t seed, double vis_length, bool start_heading_north = false) {
  planning::PlannerParams pp;
  pp.flight.mode = mode;
  if (start_heading_north) pp.flight.start_heading_rad = 0.0;
  pp.flight.altitude_m = kAltitudeM;
  pp.anytime = anytime;
  geometry::Rng rng(seed);
  const double budget_s = anytime ? kAnytimeBudgetS : kTimeLimitS;
  Run run;
  run.city_seed = city_seed;
  run.seed = seed;
  const auto t0 = Clock::now();
  auto since = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  planning::PlanBudget budget;
  budget.should_stop = [&] { return since() >= budget_s; };
  budget.on_first_path = [&] { run.time_s = since(); };
  const planning::PlanResult r = planning::plan_path(w, geometry::ned_from(0.0, 0.0, kAltitudeM),
                                                     geometry::ned_from(goal.x(), goal.y(), kAltitudeM), pp, rng, budget);
  run.total_s = since();
  run.found = r.found() && run.time_s <= kTimeLimitS;
  if (!r.found()) {
    run.time_s = kInf;
    run.note = r.message;
    return run;
  }
  const planning::PathRules rules(w, r.flight);
  if (auto v = rules.check(r.waypoints)) {
    run.verified = false;
    run.note = v->message;
  }
  run.waypoints_raw = static_cast<double>(r.raw_waypoints.size());
  run.waypoints = static_cast<double>(r.waypoints.size());
  run.length_ratio = r.length_m / goal.norm();
  if (vis_length > 0.0) run.vis_ratio = r.length_m / vis_length;
  return run;
}

Run run_baseline(const world::World& w, const Vec2& goal, bench::OmplPlanner which, std::uint64_t city_seed,
                 std::uint32_t seed, std::uint64_t& too_long) {
  bench::OmplParams op;
  op.altitude_m = kAltitudeM;
  op.time_limit_s = kTimeLimitS;
  // North, along the street that leaves the start intersection. Facing the goal (45 deg) at
  // the city's corner leaves no room to turn onto a street with a 50 m radius and 5 m
  // clearance: the baseline then fails two runs in three for want of a first motion.
  op.start_heading_rad = 0.0;
  const bench::OmplResult r = bench::run_ompl(w, Vec2::Zero(), goal, which, op, seed);
  too_long += r.motions_too_long;
  Run run;
  run.city_seed = city_seed;
  run.seed = seed;
  run.total_s = r.time_s;
  run.found = r.solved;
  run.verified = !r.solved || r.verified;
  run.note = r.verify_message;
  if (!r.solved) return run;
  run.time_s = r.time_s;
  run.waypoints_raw = static_cast<double>(r.states);
  run.waypoints = std::nan("");
  run.length_ratio = r.length_m / goal.norm();
  return run;
}

json run_json(const Run& r) {
  auto f = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json j = {{"city_seed", r.city_seed}, {"seed", r.seed}, {"found", r.found}, {"verified", r.verified},
            {"time_to_first_path_s", f(r.time_s)}, {"total_s", r.total_s}, {"waypoints_raw", f(r.waypoints_raw)},
            {"waypoints", f(r.waypoints)}, {"length_over_straight", f(r.length_ratio)},
            {"length_over_visibility", f(r.vis_ratio)}};
  if (!r.note.empty()) j["note"] = r.note;
  return j;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

void usage() {
  std::cerr << "usage: mavoid_bench_planner [--cities N] [--seeds N] [--extra-cities N] [--extra-seeds N]\n"
               "                            [--anytime-seeds N (0 = none)] [--quick] [--json PATH] [--only ours|ompl]\n";
}

std::optional<Options> parse(int argc, char** argv) {
  Options o;
  o.command = "mavoid_bench_planner";
  for (int i = 1; i < argc; ++i) o.command += std::string(" ") + argv[i];
  auto need_int = [&](int& i, int& out, int min = 1) {
    if (i + 1 >= argc) return false;
    try {
      out = std::stoi(argv[++i]);
    } catch (const std::exception&) {
      return false;
    }
    return out >= min;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    bool ok = true;
    if (a == "--cities") ok = need_int(i, o.cities);
    else if (a == "--seeds") ok = need_int(i, o.seeds);
    else if (a == "--extra-cities") ok = need_int(i, o.extra_cities);
    else if (a == "--extra-seeds") ok = need_int(i, o.extra_seeds);
    else if (a == "--anytime-seeds") ok = need_int(i, o.anytime_seeds, 0);
    else if (a == "--quick") o.quick = true;
    else if (a == "--json" && i + 1 < argc) o.json_path = argv[++i];
    else if (a == "--only" && i + 1 < argc) {
      const std::string w = argv[++i];
      if (w == "ours") o.run_ompl = false;
      else if (w == "ompl") o.run_ours = false;
      else ok = false;
    } else if (a == "--help" || a == "-h") {
      usage();
      std::exit(0);
    } else ok = false;
    if (!ok) {
      std::cerr << "mavoid_bench_planner: bad or incomplete argument '" << a << "'\n";
      usage();
      return std::nullopt;
    }
  }
  if (o.quick) {
    o.cities = std::min(o.cities, 10);
    o.seeds = std::min(o.seeds, 2);
    o.extra_cities = 5;
    o.extra_seeds = 1;
  }
  o.extra_cities = std::min(o.extra_cities, o.cities);
  o.extra_seeds = std::min(o.extra_seeds, o.seeds);
  o.anytime_seeds = std::min(o.anytime_seeds, o.seeds);
  return o;
}

std::vector<Config> make_configs(const Options& o) {
  std::vector<Config> out;
  auto add = [&](std::string name, double street, double built, bool headline) {
    Config c;
    c.name = std::move(name);
    c.city.street_width_m = street;
    c.city.built_fraction = built;
    c.headline = headline;
    c.anytime = headline;
    c.cities = headline ? o.cities : o.extra_cities;
    c.seeds = headline ? o.seeds : o.extra_seeds;
    out.push_back(c);
    return &out.back();
  };
  add("paper city: 30 m streets, every block built", 30.0, 1.0, true);
  add("20 m streets, every block built", 20.0, 1.0, false);
  add("15 m streets, every block built", 15.0, 1.0, false);
  add("30 m streets, 70 % of blocks built", 30.0, 0.7, false);
  add("20 m streets, 70 % of blocks built", 20.0, 0.7, false);
  add("15 m streets, 70 % of blocks built", 15.0, 0.7, false);
  Config* hard = add("hard: 30 m streets, every building 200 m", 30.0, 1.0, false);
  hard->city.mean_height_m = 200.0;
  hard->city.height_sd_m = 0.0;
  Config* climb = add("paper city, constant-climb mode", 30.0, 1.0, false);
  climb->mode = planning::AltitudeMode::kConstantClimb;
  climb->ompl = false;
  Config* north = add("paper city, ours starting heading north like the Dubins baseline", 30.0, 1.0, false);
  north->start_heading_north = true;
  north->ompl = false;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::optional<Options> opt = parse(argc, argv);
  if (!opt) return 2;
  const Options& o = *opt;
  bench::quiet_ompl();
  const std::vector<Config> configs = make_configs(o);
  const std::vector<bench::OmplPlanner> baselines = {bench::OmplPlanner::kDubinsRrt, bench::OmplPlanner::kPlaneRrt,
                                                     bench::OmplPlanner::kPlaneRrtConnect};
  const auto wall0 = Clock::now();

  std::vector<std::vector<Series>> results;
  for (const Config& c : configs) {
    std::vector<Series> series;
    if (o.run_ours) series.push_back({"ours (modified RRT)", false, false, {}, 0, {}});
    if (o.run_ompl && c.ompl)
      for (bench::OmplPlanner b : baselines) series.push_back({bench::to_string(b), false, true, {}, 0, b});
    if (o.run_ours && c.anytime && o.anytime_seeds > 0) series.push_back({fmt::format("ours, anytime {:.2f} s", kAnytimeBudgetS), true, false, {}, 0, {}});
    const auto t0 = Clock::now();
    for (int ci = 1; ci <= c.cities; ++ci) {
      world::CityParams cp = c.city;
      cp.seed = static_cast<std::uint64_t>(ci);  // seed scheme: docs/benchmarks.md
      const world::World w = world::generate_city(cp);
      const double corner = cp.blocks_per_side * world::city_pitch_m(cp);
      const Vec2 goal(corner, corner);
      double vis_length = 0.0;
      if (c.anytime && o.run_ours) {
        const planning::VisibilityResult vis = planning::shortest_path_at_altitude(
            w, Vec2::Zero(), goal, kAltitudeM, planning::FlightConstraints{}.clearance_m);
        if (vis.found) vis_length = vis.length_m;
      }
      for (int si = 1; si <= c.seeds; ++si) {
        const auto seed = static_cast<std::uint32_t>(1000 * ci + si);
        // Planners interleave per (city, seed) so that background load falls on all alike.
        for (Series& s : series) {
          if (s.ompl) {
            s.runs.push_back(run_baseline(w, goal, s.which, cp.seed, seed, s.motions_too_long));
          } else if (!s.anytime) {
            s.runs.push_back(run_ours(w, goal, c.mode, false, cp.seed, seed, 0.0, c.start_heading_north));
          } else if (si <= o.anytime_seeds) {
            s.runs.push_back(run_ours(w, goal, c.mode, true, cp.seed, seed, vis_length));
          }
        }
      }
    }
    std::cerr << fmt::format("{}: {} cities x {} seeds in {:.1f} s\n", c.name, c.cities, c.seeds,
                             std::chrono::duration<double>(Clock::now() - t0).count());
    results.push_back(std::move(series));
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();

  // Markdown.
  std::string md;
  md += fmt::format("Machine: {} logical CPUs, {}. Run: `{}` ({:.0f} s).\n\n", std::thread::hardware_concurrency(),
                    cpu_model(), o.command, wall_s);
  md += "| configuration | planner | runs | success ≤ 1 s | median t₁ (ms) | p95 t₁ (ms) | waypoints raw | waypoints smoothed | length / straight | verify failures |\n";
  md += "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t k = 0; k < configs.size(); ++k) {
    for (const Series& s : results[k]) {
      if (s.anytime) continue;
      auto med = [&](auto f) { return quantile(collect(s, f, true), 0.5); };
      md += fmt::format("| {} | {} | {} | {:.1f} % | {} | {} | {} | {} | {} | {} |\n", configs[k].name, s.planner,
                        s.runs.size(), 100.0 * success_rate(s), ms(time_quantile(s, 0.5)), ms(time_quantile(s, 0.95)),
                        num(med([](const Run& r) { return r.waypoints_raw; }), 0),
                        num(med([](const Run& r) { return r.waypoints; }), 0),
                        num(med([](const Run& r) { return r.length_ratio; }), 3), verify_failures(s));
    }
  }
  md += "\nAnytime mode (budget " + fmt::format("{:.2f}", kAnytimeBudgetS) +
        " s; length of the best path's waypoints over the visibility-graph shortest path at 50 m):\n\n";
  md += "| configuration | runs | found | median length / shortest | p95 length / shortest |\n|---|---:|---:|---:|---:|\n";
  const Series* anytime = nullptr;
  const Series* ours = nullptr;
  const Series* dubins = nullptr;
  for (std::size_t k = 0; k < configs.size(); ++k) {
    for (const Series& s : results[k]) {
      if (configs[k].headline && !s.ompl && !s.anytime) ours = &s;
      if (configs[k].headline && s.planner == bench::to_string(bench::OmplPlanner::kDubinsRrt)) dubins = &s;
      if (!s.anytime) continue;
      if (configs[k].headline) anytime = &s;
      const auto ratios = collect(s, [](const Run& r) { return r.vis_ratio; }, true);
      md += fmt::format("| {} | {} | {:.1f} % | {} | {} |\n", configs[k].name, s.runs.size(), 100.0 * success_rate(s),
                        num(quantile(ratios, 0.5), 3), num(quantile(ratios, 0.95), 3));
    }
  }

  // Targets of the issue, judged from this run's data.
  json targets = json::array();
  md += "\n| target | measured | verdict |\n|---|---|---|\n";
  auto target = [&](const std::string& what, std::optional<bool> pass, const std::string& measured) {
    const char* verdict = !pass ? "NOT RUN" : *pass ? "PASS" : "MISS";
    md += fmt::format("| {} | {} | {} |\n", what, measured, verdict);
    targets.push_back({{"target", what}, {"measured", measured}, {"verdict", verdict}});
  };
  if (ours) {
    const double rate = success_rate(*ours);
    target("ours: 100 % success within 1 s, 30 m streets", rate == 1.0, fmt::format("{:.1f} %", 100.0 * rate));
    const double med = time_quantile(*ours, 0.5);
    target("ours: median time to first path < 1 ms", med < 1e-3, ms(med) + " ms");
  } else {
    target("ours: 100 % success within 1 s, 30 m streets", std::nullopt, "—");
    target("ours: median time to first path < 1 ms", std::nullopt, "—");
  }
  if (ours && dubins) {
    const double ratio = time_quantile(*dubins, 0.5) / time_quantile(*ours, 0.5);
    target("ours ≥ 5× faster than OMPL Dubins RRT (ratio of median t₁)", ratio >= 5.0,
           std::isfinite(ratio) ? fmt::format("{:.1f}×", ratio)
                                : fmt::format("> {:.0f}× (OMPL median beyond 1 s)", kTimeLimitS / time_quantile(*ours, 0.5)));
  } else {
    target("ours ≥ 5× faster than OMPL Dubins RRT (ratio of median t₁)", std::nullopt, "—");
  }
  if (anytime) {
    const double med = quantile(collect(*anytime, [](const Run& r) { return r.vis_ratio; }, true), 0.5);
    target("anytime: median length ≤ 1.15× visibility shortest", med <= 1.15, num(med, 3) + "×");
  } else {
    target("anytime: median length ≤ 1.15× visibility shortest", std::nullopt, "—");
  }
  std::cout << md;

  if (!o.json_path.empty()) {
    json j;
    j["machine"] = {{"logical_cpus", std::thread::hardware_concurrency()}, {"cpu", cpu_model()}};
    j["command"] = o.command;
    j["wall_s"] = wall_s;
    j["time_limit_s"] = kTimeLimitS;
    j["anytime_budget_s"] = kAnytimeBudgetS;
    j["altitude_m"] = kAltitudeM;
    j["targets"] = targets;
    j["configurations"] = json::array();
    for (std::size_t k = 0; k < configs.size(); ++k) {
      const Config& c = configs[k];
      json jc = {{"name", c.name}, {"street_width_m", c.city.street_width_m},
                 {"building_width_m", c.city.building_width_m}, {"mean_height_m", c.city.mean_height_m},
                 {"height_sd_m", c.city.height_sd_m}, {"built_fraction", c.city.built_fraction},
                 {"blocks_per_side", c.city.blocks_per_side}, {"mode", planning::to_string(c.mode)},
                 {"cities", c.cities}, {"seeds", c.seeds}, {"anytime_seeds", c.anytime ? o.anytime_seeds : 0},
                 {"series", json::array()}};
      for (const Series& s : results[k]) {
        json js = {{"planner", s.planner}, {"anytime", s.anytime}, {"success_rate", success_rate(s)},
                   {"verify_failures", verify_failures(s)}, {"motions_rejected_as_too_long", s.motions_too_long},
                   {"runs", json::array()}};
        auto put = [&](const char* key, double v) { js[key] = std::isfinite(v) ? json(v) : json(nullptr); };
        put("median_time_to_first_path_s", time_quantile(s, 0.5));
        put("p95_time_to_first_path_s", time_quantile(s, 0.95));
        for (const Run& r : s.runs) js["runs"].push_back(run_json(r));
        jc["series"].push_back(std::move(js));
      }
      j["configurations"].push_back(std::move(jc));
    }
    std::ofstream out(o.json_path);
    out << j.dump(1) << '\n';
    if (!out) {
      std::cerr << "mavoid_bench_planner: cannot write " << o.json_path << '\n';
      return 1;
    }
  }
  return 0;
}
