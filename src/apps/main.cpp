// The mavoid command-line program. Each subcommand is a thin edge over the layers below:
// it parses and validates input, runs a pure algorithm, and writes files atomically.
#include <CLI/CLI.hpp>

#include <iostream>

#include "campaign_command.hpp"
#include "cli_support.hpp"
#include "fly_command.hpp"
#include "plan_command.hpp"

int main(int argc, char** argv) {
  // Before any thread starts: an interrupted run removes its half-written output folder.
  mavoid::io::install_interrupt_cleanup();
  mavoid::apps::set_command_line(argc, argv);
  CLI::App app{"mavoid: obstacle avoidance for small fixed-wing aircraft (Saunders et al. 2005)"};
  app.require_subcommand(1);
  mavoid::apps::PlanOptions plan;
  CLI::App* plan_cmd = app.add_subcommand("plan", "plan a waypoint path with the a priori RRT planner (paper §III)");
  mavoid::apps::add_plan_options(*plan_cmd, plan);
  mavoid::apps::FlyOptions fly;
  CLI::App* fly_cmd = app.add_subcommand(
      "fly", "fly a path in the simulator: 6-DOF or guidance model, wind, sensors, autopilot (paper §II, §VI.A)");
  mavoid::apps::add_fly_options(*fly_cmd, fly);
  mavoid::apps::CampaignOptions campaign;
  CLI::App* campaign_cmd = app.add_subcommand(
      "campaign", "Theorem V.1 by experiment: collision rate against triangle_length / r_t, on every core (paper §V)");
  mavoid::apps::add_campaign_options(*campaign_cmd, campaign);
  mavoid::apps::harden_numeric_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (*plan_cmd) return mavoid::apps::run_plan(plan);
  if (*fly_cmd) return mavoid::apps::run_fly(fly, *fly_cmd);
  if (*campaign_cmd) return mavoid::apps::run_campaign(campaign);
  return 2;
}
