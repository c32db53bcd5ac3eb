#include "campaign_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <iostream>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "parallel_runs.hpp"
#include "mavoid/io/campaign_records.hpp"
#include "mavoid/io/scenario.hpp"
#include "mavoid/report/rate_plot.hpp"
#include "mavoid/sim/city_campaign.hpp"
#include "mavoid/sim/statistics.hpp"
#include "mavoid/sim/theorem_campaign.hpp"

namespace mavoid::apps {

namespace {

using sim::TheoremCondition;
using sim::TheoremOutcome;

std::vector<TheoremCondition> parse_conditions(const std::string& text) {
  std::vector<TheoremCondition> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "exact") out.push_back(TheoremCondition::kExact);
    else if (item == "wind-noise") out.push_back(TheoremCondition::kWindAndNoise);
    else if (item == "exact-paper") out.push_back(TheoremCondition::kExactPaper);
    else if (item == "exact-oracle") out.push_back(TheoremCondition::kExactOracle);
    else throw BadInput{fmt::format("--conditions '{}': '{}' is not one of: exact, wind-noise, exact-paper, exact-oracle", text, item)};
    if (std::count(out.begin(), out.end(), out.back()) > 1)
      throw BadInput{fmt::format("--conditions '{}': '{}' is named twice", text, item)};
  }
  if (out.empty()) throw BadInput{fmt::format("--conditions '{}': name at least one of exact, wind-noise", text)};
  return out;
}

// The options a --case command needs besides the case: those given other than their defaults.
std::string case_options(const CampaignOptions& o) {
  const CampaignOptions d;
  std::string out = fmt::format("--seed {}", o.run.seed);
  if (o.turn_radius_m != d.turn_radius_m) out += fmt::format(" --turn-radius {:g}", o.turn_radius_m);
  if (o.triangle_width_m != d.triangle_width_m) out += fmt::format(" --triangle-width {:g}", o.triangle_width_m);
  if (o.airspeed_mps != d.airspeed_mps) out += fmt::format(" --airspeed {:g}", o.airspeed_mps);
  if (o.wind_fraction != d.wind_fraction) out += fmt::format(" --wind-fraction {:g}", o.wind_fraction);
  if (o.model != d.model) out += " --model " + o.model;
  if (!o.airframe.empty()) out += " --airframe " + o.airframe;
  return out;
}

// Every collision of mavoid's aircraft and of the oracle (the paper's planner's are the
// baseline, hundreds of them), each with the command that flies it again.
std::string collisions_md(const CampaignOptions& o, const std::vector<TheoremOutcome>& outcomes) {
  std::string list;
  for (const TheoremOutcome& f : outcomes) {
    if (!f.collided || f.c.condition == TheoremCondition::kExactPaper) continue;
    list += fmt::format("- {}, L = {:g} r_t, placement {} (approach {:.0f} deg, tower {:.1f} m wide, its near face {:.0f} m along the leg; {}):\n"
                        "  `mavoid campaign {} --case {}:{:g} --conditions {} --out out/campaign-case`\n",
                        sim::to_string(f.c.condition), f.c.ratio, f.c.index, geometry::rad_to_deg(f.c.approach_rad), f.c.width_m,
                        f.c.distance_m,
                        f.first_decision_distance_m < 0.0 ? std::string("no side flown")
                                                           : fmt::format("first side flown {:.0f} m before it", f.first_decision_distance_m),
                        case_options(o), f.c.index, f.c.ratio, sim::to_string(f.c.condition));
  }
  return list.empty() ? std::string("No collision of exact, wind-noise or exact-oracle.\n")
                      : "Collisions of exact, wind-noise and exact-oracle, each with the command that remakes it:\n\n" + list;
}

// --case PLACEMENT:RATIO: one placement flown under each condition asked, every file of a flight.
int run_one_case(const CampaignOptions& o, const sim::TheoremCampaignParams& p, const std::vector<TheoremCondition>& conditions) {
  std::string text = o.one_case;
  std::replace(text.begin(), text.end(), ':', ',');
  const auto parts = parse_numbers(text, 2, 2);
  if (!parts || (*parts)[0] < 0.0 || (*parts)[0] != std::floor((*parts)[0]) || (*parts)[0] > 1e6)
    throw BadInput{fmt::format("--case '{}': give PLACEMENT:RATIO, a placement index in [0, 1000000] and a triangle_length / r_t",
                               o.one_case)};
  const double ratio = (*parts)[1];
  sim::TheoremCampaignParams one = p;
  one.ratios = {ratio};
  if (std::string why = sim::validate(one); !why.empty()) throw BadInput{"--case: " + why};
  const auto placement = static_cast<std::size_t>((*parts)[0]);
  OutputFolder out(o.run.out_dir, {}, o.run.force);
  for (const TheoremCondition condition : conditions) {
    sim::TheoremFlight flight;
    const sim::TheoremOutcome f = sim::run_theorem_case(one, sim::theorem_case(one, placement, ratio, condition), &flight);
    const std::string name = sim::to_string(condition);
    if (!f.planned) {
      if (!o.run.quiet) std::cout << fmt::format("{}: not flown: {}\n", name, f.message);
      continue;
    }
    if (f.status != sim::SimStatus::kOk) throw BadInput{fmt::format("{}: the flight could not start: {}", name, f.message)};
    const sim::FlightResult& r = flight.result;
    report::GroundTrackOptions track;
    track.title = fmt::format("Theorem V.1 campaign, seed {}, placement {}, L = {:g} r_t: {}", p.seed, placement, ratio, name);
    track.flight_altitude_m = p.altitude_m;
    // The oracle's tower is on its map; the others' is the pop-up they did not know.
    if (condition != TheoremCondition::kExactOracle) track.popups = {flight.tower};
    write_case_flight(out, name, r, flight.view, flight.mission.waypoints, track);
    if (!o.run.quiet)
      std::cout << fmt::format("{}: {}{}, {}, {} avoidances, {} replans, least clearance {:.1f} m\n", name,
                               f.completed ? "finished" : "did not finish", f.collided ? ", COLLISION" : "",
                               f.first_decision_distance_m < 0.0
                                   ? std::string("no side flown")
                                   : fmt::format("first side flown {:.1f} m before the tower", f.first_decision_distance_m),
                               f.avoidances, f.replans, f.min_clearance_m);
  }
  out.commit();
  if (!o.run.quiet) std::cout << "wrote " << out.target().string() << "/CONDITION-{events.jsonl,telemetry.csv,summary.json,ground_track.svg}\n";
  return 0;
}

}  // namespace

void add_campaign_options(CLI::App& app, CampaignOptions& o) {
  app.add_option("--ratios", o.ratios, "triangle_length / r_t values to sweep, comma-separated (default 1,1.5,...,4)");
  app.add_option("--placements", o.placements, "random pop-up placements and approach angles per ratio and condition (default 300)");
  app.add_option("--turn-radius", o.turn_radius_m, "r_t, m (default 30, Fig. 10)");
  app.add_option("--triangle-width", o.triangle_width_m, "triangle_width, m (default 35, Fig. 10)");
  app.add_option("--airspeed", o.airspeed_mps, "airspeed, m/s (default 20)");
  app.add_option("--wind-fraction", o.wind_fraction, "the windy condition's steady wind as a fraction of the airspeed (default 0.3, §VII.A)");
  app.add_option("--model", o.model, "aircraft model (default guidance: fast)")->check(CLI::IsMember({"6dof", "guidance"}));
  app.add_option("--airframe", o.airframe, "with --model 6dof: aerosonde (default), zagi, ultrastick25e, or an airframe file");
  app.add_option("--conditions", o.conditions,
                 "exact (no wind, exact laser and sensors: the theorem's assumptions) and/or wind-noise (wind, light "
                 "gusts, laser noise and dropouts, sensor noise); default both");
  app.add_option("--case", o.one_case, "fly one placement, PLACEMENT:RATIO (as in runs.csv), and write each condition's flight files");
  add_campaign_run_options(app, o.run, "placements and every flight's noise");
}

int run_campaign(const CampaignOptions& o) {
  return run_command("campaign", [&]() -> int {
    sim::TheoremCampaignParams p;
    const auto ratios = parse_numbers(o.ratios, 1, 1000);
    if (!ratios) throw BadInput{fmt::format("--ratios '{}': expected comma-separated finite numbers", o.ratios)};
    p.ratios = *ratios;
    p.placements = o.placements;
    p.turn_radius_m = o.turn_radius_m;
    p.triangle_width_m = o.triangle_width_m;
    p.airspeed_mps = o.airspeed_mps;
    p.wind_fraction = o.wind_fraction;
    p.model = o.model == "6dof" ? aircraft::ModelKind::kSixDof : aircraft::ModelKind::kGuidance;
    if (p.model == aircraft::ModelKind::kGuidance && !o.airframe.empty())
      throw BadInput{fmt::format("--airframe {} is flown only by --model 6dof; the guidance model has no airframe",
                                 o.airframe)};
    const std::string airframe = o.airframe.empty() ? "aerosonde" : o.airframe;
    const io::AirframeLoad loaded = io::builtin_or_file_airframe(airframe);
    if (!loaded.ok()) throw BadInput{"--airframe: " + loaded.error};
    p.airframe = *loaded.airframe;
    p.seed = o.run.seed;
    if (std::string why = sim::validate(p); !why.empty()) throw BadInput{"--" + why};
    const std::vector<TheoremCondition> conditions = parse_conditions(o.conditions);
    if (!o.one_case.empty()) return run_one_case(o, p, conditions);
    const unsigned threads = worker_threads(o.run.threads);
    std::vector<std::string> inputs;
    if (!aircraft::builtin_airframe(airframe)) inputs.push_back(airframe);
    OutputFolder out(o.run.out_dir, inputs, o.run.force);  // refused before any flight, not after them

    // Every (condition, ratio, placement) is one task; results land in their own slot, so the
    // files do not depend on the number of threads.
    std::vector<sim::TheoremCase> cases;
    for (const TheoremCondition condition : conditions)
      for (const double ratio : p.ratios)
        for (std::size_t i = 0; i < p.placements; ++i) cases.push_back(sim::theorem_case(p, i, ratio, condition));
    std::vector<TheoremOutcome> outcomes(cases.size());
    const double wall_s = run_on_every_core(
        cases.size(), threads, o.run.progress && !o.run.quiet, [&](std::size_t i) { outcomes[i] = sim::run_theorem_case(p, cases[i]); },
        [&](std::size_t i, const char* what) {
          outcomes[i].c = cases[i];
          outcomes[i].status = sim::SimStatus::kBadInput;
          outcomes[i].message = what;
        });
    for (const TheoremOutcome& flight : outcomes)
      if (flight.status != sim::SimStatus::kOk) throw BadInput{fmt::format("a flight could not start: {}", flight.message)};

    // Rates per condition and ratio: all flights, and those where the avoidance began at least
    // triangle_length from the tower (the theorem's assumption 3).
    const std::vector<sim::TheoremRate> rates = sim::theorem_rates(outcomes, conditions, p.ratios, p.turn_radius_m);
    const auto point = [](double ratio, const sim::RateCount& c) {
      const sim::RateInterval ci = c.interval();
      return report::RatePoint{ratio, c.runs, c.events, c.rate(), ci.low, ci.high};
    };
    std::vector<report::RateSeries> series;
    for (const TheoremCondition condition : conditions) {
      report::RateSeries all{fmt::format("{}: all flights", sim::to_string(condition)), {}};
      report::RateSeries held{fmt::format("{}: begun >= L away", sim::to_string(condition)), {}};
      for (const sim::TheoremRate& r : rates) {
        if (r.condition != condition) continue;
        all.points.push_back(point(r.ratio, r.all));
        if (r.beyond_length.runs > 0) held.points.push_back(point(r.ratio, r.beyond_length));
      }
      series.push_back(std::move(all));
      series.push_back(std::move(held));
    }
    nlohmann::ordered_json doc;
    doc["campaign"] = "Theorem V.1 (Saunders et al. 2005, section V)";
    doc["parameters"] = {{"ratios", p.ratios},
                         {"placements", p.placements},
                         {"turn_radius_m", p.turn_radius_m},
                         {"triangle_width_m", p.triangle_width_m},
                         {"airspeed_mps", p.airspeed_mps},
                         {"altitude_m", p.altitude_m},
                         {"model", o.model},
                         {"airframe", p.model == aircraft::ModelKind::kSixDof ? p.airframe.name : "none (guidance model)"},
                         {"tower_width_m", {p.min_width_m, p.max_width_m}},
                         {"max_extra_distance_m", p.max_extra_distance_m},
                         {"max_approach_deg", geometry::rad_to_deg(p.max_approach_rad)},
                         {"wind_fraction", p.wind_fraction},
                         {"seed", p.seed}};
    doc["flights"] = outcomes.size();
    doc["threads"] = threads;
    doc["wall_time_s"] = wall_s;
    doc["rates"] = io::theorem_rates_json(rates);

    report::RatePlotOptions plot;
    plot.title = "Theorem V.1 by experiment: collision rate against triangle_length / r_t";
    plot.subtitle = fmt::format("L = triangle_length; \"begun >= L away\": the avoidance began at least L from the tower "
                                "(the theorem's assumption 3). {} placements per point, r_t {:.0f} m, triangle_width {:.0f} m, "
                                "{} model at {:.0f} m/s; wind-noise: {:.0f} % wind, light gusts, laser and sensor noise; seed {}",
                                p.placements, p.turn_radius_m, p.triangle_width_m, o.model, p.airspeed_mps,
                                100.0 * p.wind_fraction, p.seed);
    out.write("runs.csv", io::theorem_runs_csv(outcomes, p.turn_radius_m));
    out.write("rates.csv", io::theorem_rates_csv(rates));
    out.write("rates.json", doc.dump(2) + "\n");
    out.write("collision_rate.svg", report::render_rate_plot_svg(series, plot));
    out.write("collisions.md", collisions_md(o, outcomes));
    out.commit();
    if (!o.run.quiet) {
      std::cout << fmt::format("{} flights in {:.1f} s on {} threads\n", outcomes.size(), wall_s, threads);
      for (const report::RateSeries& s : series) {
        std::cout << s.label << ":";
        for (const report::RatePoint& r : s.points)
          std::cout << fmt::format("  {:.1f}: {}/{}", r.x, r.events, r.runs);
        std::cout << "\n";
      }
      std::cout << "wrote " << out.target().string() << "/{runs.csv,rates.csv,rates.json,collision_rate.svg,collisions.md,manifest.json}\n";
    }
    return 0;
  });
}

}  // namespace mavoid::apps

namespace mavoid::apps {

namespace {

std::vector<sim::CityAircraft> parse_aircraft(const std::string& text) {
  std::vector<sim::CityAircraft> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const std::size_t colon = item.rfind(':');
    if (colon == std::string::npos || colon == 0)
      throw BadInput{fmt::format("--aircraft '{}': '{}' is not NAME:AIRSPEED (an airframe name or file, and m/s)", text, item)};
    const std::string name = item.substr(0, colon);
    const auto speed = parse_numbers(item.substr(colon + 1), 1, 1);
    if (!speed) throw BadInput{fmt::format("--aircraft '{}': the airspeed of '{}' is not a finite number", text, item)};
    const io::AirframeLoad loaded = io::builtin_or_file_airframe(name);
    if (!loaded.ok()) throw BadInput{fmt::format("--aircraft '{}': {}", text, loaded.error)};
    sim::CityAircraft a{*loaded.airframe, (*speed)[0]};
    if (!(a.airspeed_mps >= a.airframe.min_airspeed_mps && a.airspeed_mps <= a.airframe.max_airspeed_mps))
      throw BadInput{fmt::format("--aircraft '{}': {} m/s is outside the {} envelope [{}, {}] m/s", text, a.airspeed_mps,
                                 a.airframe.name, a.airframe.min_airspeed_mps, a.airframe.max_airspeed_mps)};
    out.push_back(std::move(a));
  }
  if (out.empty()) throw BadInput{fmt::format("--aircraft '{}': name at least one NAME:AIRSPEED", text)};
  return out;
}

std::vector<sim::CityAutopilot> parse_autopilots(const std::string& text) {
  std::vector<sim::CityAutopilot> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "holding") out.push_back(sim::CityAutopilot::kHolding);
    else if (item == "book") out.push_back(sim::CityAutopilot::kBook);
    else throw BadInput{fmt::format("--autopilots '{}': '{}' is not one of: holding, book", text, item)};
    if (std::count(out.begin(), out.end(), out.back()) > 1)
      throw BadInput{fmt::format("--autopilots '{}': '{}' is named twice", text, item)};
  }
  if (out.empty()) throw BadInput{fmt::format("--autopilots '{}': name at least one of holding, book", text)};
  return out;
}

// The table and summary.json write 0 for a condition with no flight to measure.
double quantile(const std::vector<double>& sorted, double q) {
  return sorted.empty() ? 0.0 : sim::nearest_rank_quantile(sorted, q);
}

}  // namespace

void add_city_campaign_options(CLI::App& app, CityCampaignOptions& o) {
  app.add_option("--cities", o.cities, "random paper cities, each with its own wind direction (default 200)");
  app.add_option("--turn-radius", o.turn_radius_m, "the turn radius asked for, m (default 50, §VII.A)");
  app.add_option("--wind-speed", o.wind_speed_mps, "steady wind, m/s, from a random direction per city (default 6: 30 % of 20 m/s)");
  app.add_option("--gusts", o.gusts, "Dryden gusts: light (default), moderate or off")->check(CLI::IsMember({"light", "moderate", "off"}));
  app.add_option("--aircraft", o.aircraft,
                 "aircraft to fly, NAME|FILE:AIRSPEED comma-separated (default aerosonde:20,ultrastick25e:17)");
  app.add_option("--autopilots", o.autopilots,
                 "holding (today's, planning for the radius the aircraft holds) and/or book (the PI altitude loop, the radius asked); default both");
  add_campaign_run_options(app, o.run, "cities, winds, plans and every flight's noise");
}

int run_city_campaign(const CityCampaignOptions& o) {
  return run_command("city-campaign", [&]() -> int {
    sim::CityCampaignParams p;
    p.cities = o.cities;
    p.turn_radius_m = o.turn_radius_m;
    p.wind_speed_mps = o.wind_speed_mps;
    p.gusts = o.gusts;
    p.seed = o.run.seed;
    if (std::string why = sim::validate(p); !why.empty()) throw BadInput{"--" + why};
    const std::vector<sim::CityAircraft> aircraft = parse_aircraft(o.aircraft);
    const std::vector<sim::CityAutopilot> autopilots = parse_autopilots(o.autopilots);
    const unsigned threads = worker_threads(o.run.threads);
    std::vector<std::string> inputs;
    for (const sim::CityAircraft& a : aircraft)
      if (!aircraft::builtin_airframe(a.airframe.name) && std::filesystem::exists(a.airframe.name)) inputs.push_back(a.airframe.name);
    OutputFolder out(o.run.out_dir, inputs, o.run.force);

    struct Task {
      std::size_t aircraft, autopilot;
      sim::CityCase c;
    };
    std::vector<Task> tasks;
    for (std::size_t a = 0; a < aircraft.size(); ++a)
      for (std::size_t k = 0; k < autopilots.size(); ++k)
        for (std::size_t i = 0; i < p.cities; ++i) tasks.push_back({a, k, sim::city_case(p, i)});
    std::vector<sim::CityOutcome> outcomes(tasks.size());
    const double wall_s = run_on_every_core(
        tasks.size(), threads, o.run.progress && !o.run.quiet,
        [&](std::size_t i) {
          outcomes[i] = sim::run_city_case(p, tasks[i].c, aircraft[tasks[i].aircraft], autopilots[tasks[i].autopilot]);
        },
        [&](std::size_t i, const char* what) {
          outcomes[i].c = tasks[i].c;
          outcomes[i].status = sim::SimStatus::kBadInput;
          outcomes[i].message = what;
        });
    for (const sim::CityOutcome& flight : outcomes)
      if (flight.planned && flight.status != sim::SimStatus::kOk)
        throw BadInput{fmt::format("a flight could not start: {}", flight.message)};


    // Per aircraft and autopilot: the largest error of each flight, summarised over the flights.
    nlohmann::ordered_json groups = nlohmann::ordered_json::array();
    std::string table =
        "| aircraft | autopilot | turn radius, m | clearance, m: median (range) | flights | no plan | collisions | tracking held | "
        "altitude error, m: median / p95 / max | cross-track, m: median / p95 / max |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t a = 0; a < aircraft.size(); ++a) {
      for (std::size_t k = 0; k < autopilots.size(); ++k) {
        std::vector<const sim::CityOutcome*> group;
        for (std::size_t i = 0; i < tasks.size(); ++i)
          if (tasks[i].aircraft == a && tasks[i].autopilot == k) group.push_back(&outcomes[i]);
        const sim::CityFlightsSummary g = sim::summarize_city_flights(group);
        const std::vector<double>&alt = g.max_altitude_error_m, &xt = g.max_cross_track_m, &radius = g.turn_radius_m,
                                   &clearance = g.clearance_m;
        const std::size_t flights = g.flights, unplanned = g.unplanned, collisions = g.collisions, held = g.tracking_held;
        const std::string name = fmt::format("{} at {:.0f} m/s", aircraft[a].airframe.name, aircraft[a].airspeed_mps);
        const std::string radius_text = radius.empty() || radius.front() == radius.back()
                                            ? fmt::format("{:.0f}", radius.empty() ? 0.0 : radius.front())
                                            : fmt::format("{:.0f}-{:.0f}", radius.front(), radius.back());
        const std::string clearance_text =
            fmt::format("{:.1f} ({:.1f}-{:.1f})", quantile(clearance, 0.5), quantile(clearance, 0.0), quantile(clearance, 1.0));
        table += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {:.2f} / {:.2f} / {:.2f} | {:.2f} / {:.2f} / {:.2f} |\n", name,
                             sim::to_string(autopilots[k]), radius_text, clearance_text, flights, unplanned, collisions, held, quantile(alt, 0.5),
                             quantile(alt, 0.95), quantile(alt, 1.0), quantile(xt, 0.5), quantile(xt, 0.95), quantile(xt, 1.0));
        groups.push_back({{"airframe", aircraft[a].airframe.name},
                          {"airspeed_mps", aircraft[a].airspeed_mps},
                          {"autopilot", sim::to_string(autopilots[k])},
                          {"flights", flights},
                          {"no_plan", unplanned},
                          {"collisions", collisions},
                          {"tracking_held", held},
                          {"turn_radius_m", {radius.empty() ? 0.0 : radius.front(), radius.empty() ? 0.0 : radius.back()}},
                          {"clearance_m", {{"median", quantile(clearance, 0.5)}, {"min", quantile(clearance, 0.0)}, {"max", quantile(clearance, 1.0)}}},
                          {"max_altitude_error_m", {{"median", quantile(alt, 0.5)}, {"p95", quantile(alt, 0.95)}, {"max", quantile(alt, 1.0)}}},
                          {"max_cross_track_m", {{"median", quantile(xt, 0.5)}, {"p95", quantile(xt, 0.95)}, {"max", quantile(xt, 1.0)}}}});
      }
    }
    nlohmann::ordered_json doc;
    doc["campaign"] = "flights through random paper cities in wind and gusts (Saunders et al. 2005, sections VI.B and VII.A)";
    doc["parameters"] = {{"cities", p.cities},         {"turn_radius_asked_m", p.turn_radius_m}, {"wind_speed_mps", p.wind_speed_mps},
                         {"gusts", p.gusts},           {"altitude_m", p.altitude_m},             {"clearance_m", p.clearance_m},
                         {"max_iterations", p.max_iterations}, {"seed", p.seed}};
    doc["flights"] = outcomes.size();
    doc["threads"] = threads;
    doc["wall_time_s"] = wall_s;
    doc["groups"] = groups;
    out.write("runs.csv", io::city_runs_csv(outcomes));
    out.write("summary.json", doc.dump(2) + "\n");
    out.write("table.md", table);
    out.commit();
    if (!o.run.quiet) {
      std::cout << fmt::format("{} cases in {:.1f} s on {} threads; per flight, its largest error:\n", outcomes.size(), wall_s, threads)
                << table;
      std::cout << "wrote " << out.target().string() << "/{runs.csv,summary.json,table.md,manifest.json}\n";
    }
    return 0;
  });
}

}  // namespace mavoid::apps
