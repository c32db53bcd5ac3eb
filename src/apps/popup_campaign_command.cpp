#include "popup_campaign_command.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "mavoid/io/campaign_records.hpp"
#include "mavoid/io/flight_records.hpp"
#include "mavoid/report/flight_pictures.hpp"
#include "mavoid/report/rate_plot.hpp"
#include "mavoid/report/report_page.hpp"
#include "mavoid/sim/popup_campaign.hpp"
#include "mavoid/sim/statistics.hpp"
#include "parallel_runs.hpp"

namespace mavoid::apps {

namespace {

using sim::PopupCondition;

std::vector<double> parse_numbers(const std::string& option, const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v))
      throw BadInput{fmt::format("{} '{}': '{}' is not a number", option, text, item)};
    out.push_back(v);
  }
  if (out.empty()) throw BadInput{fmt::format("{} '{}': give at least one number", option, text)};
  return out;
}

std::vector<PopupCondition> parse_popup_conditions(const std::string& text) {
  std::vector<PopupCondition> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    bool found = false;
    for (const PopupCondition c : {PopupCondition::kPaper, PopupCondition::kScan, PopupCondition::kReplan, PopupCondition::kOracle})
      if (item == sim::to_string(c)) {
        out.push_back(c);
        found = true;
      }
    if (!found) throw BadInput{fmt::format("--conditions '{}': '{}' is not one of: paper, scan, replan, oracle", text, item)};
    if (std::count(out.begin(), out.end(), out.back()) > 1)
      throw BadInput{fmt::format("--conditions '{}': '{}' is named twice", text, item)};
  }
  if (out.empty()) throw BadInput{fmt::format("--conditions '{}': name at least one of paper, scan, replan, oracle", text)};
  return out;
}

std::string remake_command(const PopupCampaignOptions& o, const sim::PopupOutcome& f) {
  // The options that change the flight, where they are not the defaults.
  const PopupCampaignOptions defaults;
  std::string extra;
  if (o.replan_margin_m != defaults.replan_margin_m) extra += fmt::format(" --replan-margin {:g}", o.replan_margin_m);
  if (o.tower_height_m != defaults.tower_height_m) extra += fmt::format(" --tower-height {:g}", o.tower_height_m);
  return fmt::format("mavoid popup-campaign --seed {} --case {}:{:g}:{:g}{} --conditions {} --out out/popup-case", o.run.seed,
                     f.city, f.fraction, f.width_m, extra, sim::to_string(f.condition));
}

// --case CITY:FRACTION:WIDTH: one tower flown under each condition asked, every file of a flight.
int run_one_case(const PopupCampaignOptions& o, const sim::PopupCampaignParams& p, const std::vector<PopupCondition>& conditions) {
  const std::vector<double> parts = [&] {
    std::string text = o.one_case;
    std::replace(text.begin(), text.end(), ':', ',');
    return parse_numbers("--case", text);
  }();
  if (parts.size() != 3 || parts[0] < 0.0 || parts[0] != std::floor(parts[0]) || parts[0] > 1e6)
    throw BadInput{fmt::format("--case '{}': give CITY:FRACTION:WIDTH, a city index from 0 and the tower's fraction and width", o.one_case)};
  sim::PopupCampaignParams one = p;
  one.fractions = {parts[1]};
  one.widths_m = {parts[2]};
  if (std::string why = sim::validate(one); !why.empty()) throw BadInput{"--case: " + why};
  const sim::PopupCityPlan plan = sim::plan_popup_city(one, static_cast<std::size_t>(parts[0]));
  if (!plan.planned) throw BadInput{fmt::format("--case '{}': city {} has no mission: {}", o.one_case, plan.city.index, plan.message)};
  OutputFolder out(o.run.out_dir, {}, o.run.force);
  const sim::PopupBox tower = sim::popup_tower(plan, parts[1], parts[2], p.tower_height_m);
  for (const PopupCondition c : conditions) {
    sim::FlightResult r;
    const sim::PopupOutcome f = sim::run_popup_case(one, plan, parts[1], parts[2], c, &r);
    const std::string name = sim::to_string(c);
    if (!f.flown) {
      if (!o.run.quiet) std::cout << fmt::format("{}: not flown: {}\n", name, f.message);
      continue;
    }
    report::GroundTrackOptions track;
    track.title = fmt::format("pop-up campaign, seed {}, city {}, tower {:g} m at {:g} of the path: {}", o.run.seed, f.city, f.width_m,
                              f.fraction, name);
    track.flight_altitude_m = p.altitude_m;
    track.clearance_m = plan.mission.flight.clearance_m;
    // The oracle's tower is on its map; the others' is the pop-up they did not know.
    if (c != PopupCondition::kOracle) track.popups = {tower};
    const world::World drawn = c == PopupCondition::kOracle ? sim::with_popups(plan.map, {tower}) : plan.map;
    write_case_flight(out, name, r, drawn,
                      r.decisions.empty() || c == PopupCondition::kOracle ? std::vector<geometry::Vec3>{} : plan.mission.waypoints,
                      track);
    if (!o.run.quiet)
      std::cout << fmt::format("{}: {}{}, first detection {:.0f} m, {} avoidances, {} replans ({} found none), least clearance {:.1f} m\n",
                               name, f.completed ? "finished" : "did not finish",
                               f.collided ? fmt::format(", COLLISION with {}", f.obstacle) : std::string(), f.first_detection_m,
                               f.avoidances, f.replans, f.replans_failed, f.min_clearance_m);
  }
  out.commit();
  if (!o.run.quiet) std::cout << "wrote " << out.target().string() << "/CONDITION-{events.jsonl,telemetry.csv,summary.json,ground_track.svg}\n";
  return 0;
}

}  // namespace

void add_popup_campaign_options(CLI::App& app, PopupCampaignOptions& o) {
  app.add_option("--cities", o.cities, "random cities, the paper's streets in even ones, narrower in odd ones (default 20)");
  app.add_option("--fractions", o.fractions, "where the tower stands, as fractions of the planned path (default 0.1,...,0.9)");
  app.add_option("--widths", o.widths, "the square towers' widths, m (default 20,40)");
  app.add_option("--conditions", o.conditions, "paper, scan, replan and/or oracle (default all four)");
  app.add_option("--case", o.one_case, "fly one tower, CITY:FRACTION:WIDTH, and write each condition's flight files");
  app.add_option("--replan-margin", o.replan_margin_m,
                 "how far beyond the city's bounds (the middle of its outer street) the aircraft's replans, the oracle and "
                 "the judge may plan, m (default 150; 0: fenced at the bounds)");
  app.add_option("--tower-height", o.tower_height_m,
                 "the towers' height above the ground, m (default 100; the aircraft flies at 50 m, so a lower tower can be "
                 "climbed over)");
  add_campaign_run_options(app, o.run, "cities, winds, plans and every flight's noise");
}

int run_popup_campaign(const PopupCampaignOptions& o) {
  return run_command("popup-campaign", [&]() -> int {
    sim::PopupCampaignParams p;
    p.cities = o.cities;
    p.fractions = parse_numbers("--fractions", o.fractions);
    p.widths_m = parse_numbers("--widths", o.widths);
    p.seed = o.run.seed;
    p.replan_bounds_margin_m = o.replan_margin_m;
    p.tower_height_m = o.tower_height_m;
    if (std::string why = sim::validate(p); !why.empty()) throw BadInput{"--" + why};
    const std::vector<PopupCondition> conditions = parse_popup_conditions(o.conditions);
    if (!o.one_case.empty()) return run_one_case(o, p, conditions);
    const unsigned threads = worker_threads(o.run.threads);
    OutputFolder out(o.run.out_dir, {}, o.run.force);

    // One task per city: its plan and tracking trial are shared by all its towers.
    const std::size_t per_city = p.fractions.size() * p.widths_m.size() * conditions.size();
    std::vector<sim::PopupOutcome> outcomes(p.cities * per_city);
    std::vector<std::string> unplanned(p.cities);
    const double wall_s = run_on_every_core(
        p.cities, threads, o.run.progress && !o.run.quiet,
        [&](std::size_t city) {
          const sim::PopupCityPlan plan = sim::plan_popup_city(p, city);
          if (!plan.planned) unplanned[city] = plan.message;
          std::size_t k = city * per_city;
          for (const double fraction : p.fractions)
            for (const double width : p.widths_m)
              for (const PopupCondition c : conditions) outcomes[k++] = sim::run_popup_case(p, plan, fraction, width, c);
        },
        [&](std::size_t city, const char* what) { unplanned[city] = what; });


    // Per condition: collisions over all towers flown, and over those with a way round.
    nlohmann::ordered_json groups = nlohmann::ordered_json::array();
    std::string table =
        "| condition | towers flown | collisions | with the tower | with a building | collisions where a way round exists "
        "(95 % Wilson) | ... and from where the tower was first seen | first detection, m: median | replans: found / none "
        "| last resort taken (climbs over the tower) |\n|---|---|---|---|---|---|---|---|---|---|\n";
    std::string remakes;
    for (const sim::PopupConditionSummary& g : sim::summarize_popup_conditions(outcomes, conditions)) {
      if (g.condition != PopupCondition::kPaper && g.condition != PopupCondition::kScan)
        for (const std::size_t i : g.collided_with_a_way_round) {
          const sim::PopupOutcome& f = outcomes[i];
          const bool from_sight = f.way_from_sight == sim::PopupOutcome::SightWay::kExists;
          remakes += fmt::format("- {} (city {}, street {:.0f} m, tower {:g} m at {:g}, first seen {}): hit {}; a way round "
                                 "from there: {}\n  `{}`\n",
                                 sim::to_string(f.condition), f.city, f.street_width_m, f.width_m, f.fraction,
                                 f.first_sight_m >= 0.0 ? fmt::format("{:.0f} m off", f.first_sight_m) : std::string("never"),
                                 f.obstacle,
                                 from_sight ? "exists"
                                 : f.way_from_sight == sim::PopupOutcome::SightWay::kNone ? "none found"
                                 : f.way_from_sight == sim::PopupOutcome::SightWay::kNeverSeen ? "never seen"
                                                                                               : "not judged",
                                 remake_command(o, f));
        }
      const sim::RateCount& round = g.where_a_way_round_exists;
      const sim::RateInterval ci = round.interval();
      const double low = ci.low, high = ci.high;
      const double rate =
          round.runs > 0 ? 100.0 * static_cast<double>(round.events) / static_cast<double>(round.runs) : 0.0;  // percent
      const double detection_median_m = sim::median(g.first_detection_m);
      // No flight of the condition took a return for a new obstacle: no median to give.
      const std::string detection =
          std::isfinite(detection_median_m) ? fmt::format("{:.0f}", detection_median_m) : std::string("—");
      table += fmt::format("| {} | {} | {} | {} | {} | {}/{} = {:.1f} % ({:.1f}-{:.1f} %) | {} | {} | {} / {} | {} ({}) |\n",
                           sim::to_string(g.condition), g.flown, g.collisions, g.collisions_with_tower,
                           g.collisions - g.collisions_with_tower, round.events, round.runs, rate, 100.0 * low, 100.0 * high,
                           g.collisions_with_a_way_from_first_sight, detection, g.replans, g.replans_failed, g.escapes,
                           g.climbs_over);
      groups.push_back({{"condition", sim::to_string(g.condition)},
                        {"flown", g.flown},
                        {"collisions", g.collisions},
                        {"collisions_with_tower", g.collisions_with_tower},
                        {"towers_with_a_way_round", round.runs},
                        {"collisions_where_a_way_round_exists", round.events},
                        {"rate_where_a_way_round_exists", {{"value", round.runs > 0 ? rate / 100.0 : 0.0}, {"wilson95", {low, high}}}},
                        {"collisions_with_a_way_round_from_first_sight", g.collisions_with_a_way_from_first_sight},
                        {"first_detection_median_m", std::isfinite(detection_median_m) ? detection_median_m : -1.0},
                        {"replans", g.replans},
                        {"replans_failed", g.replans_failed},
                        {"escapes", g.escapes},
                        {"climbs_over_the_tower", g.climbs_over}});
    }
    std::size_t no_city = 0;
    for (const std::string& m : unplanned) no_city += m.empty() ? 0 : 1;
    nlohmann::ordered_json doc;
    doc["campaign"] = "pop-up towers on planned paths through random cities, 6-DOF Aerosonde in wind (issue: avoiding in city streets)";
    doc["parameters"] = {{"cities", p.cities},
                         {"fractions", p.fractions},
                         {"widths_m", p.widths_m},
                         {"tower_height_m", p.tower_height_m},
                         {"narrow_street_m", p.narrow_street_m},
                         {"turn_radius_asked_m", p.turn_radius_m},
                         {"wind_speed_mps", p.wind_speed_mps},
                         {"gusts", p.gusts},
                         {"altitude_m", p.altitude_m},
                         {"clearance_asked_m", p.clearance_m},
                         {"triangle_length_m", p.triangle_length_m},
                         {"triangle_width_m", p.triangle_width_m},
                         {"replan_bounds_margin_m", p.replan_bounds_margin_m},
                         {"seed", p.seed}};
    doc["cities_without_a_mission"] = no_city;
    doc["flights"] = outcomes.size();
    doc["threads"] = threads;
    doc["wall_time_s"] = wall_s;
    doc["groups"] = groups;
    out.write("runs.csv", io::popup_runs_csv(outcomes));
    out.write("summary.json", doc.dump(2) + "\n");
    out.write("table.md", table);
    out.write("collisions.md", remakes.empty() ? std::string("No collision of replan or oracle where a way round exists.\n")
                                               : "Collisions where a way round exists, each with the command that remakes it:\n\n" + remakes);
    out.commit();
    if (!o.run.quiet) {
      std::cout << fmt::format("{} flights in {:.1f} s on {} threads ({} of {} cities without a mission):\n", outcomes.size(), wall_s,
                               threads, no_city, p.cities)
                << table;
      std::cout << "wrote " << out.target().string() << "/{runs.csv,summary.json,table.md,collisions.md,manifest.json}\n";
    }
    return 0;
  });
}

}  // namespace mavoid::apps
