// The mavoid command-line program. Each subcommand is a thin edge over the layers below:
// it parses and validates input, runs a pure algorithm, and writes files atomically.
#include "cli.hpp"
#include "cli_support.hpp"
#include "mavoid/io/output_folder.hpp"

int main(int argc, char** argv) {
  // Before any thread starts: an interrupted run removes its half-written output folder.
  mavoid::io::install_interrupt_cleanup();
  mavoid::apps::set_command_line(argc, argv);
  const std::unique_ptr<mavoid::apps::Cli> cli = mavoid::apps::make_cli();
  try {
    cli->app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli->app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (*cli->plan_cmd) return mavoid::apps::run_plan(cli->plan);
  if (*cli->fly_cmd) return mavoid::apps::run_fly(cli->fly, *cli->fly_cmd);
  if (*cli->sim_cmd) return mavoid::apps::run_sim(cli->sim, *cli->sim_cmd);
  if (*cli->cockpit_cmd) return mavoid::apps::run_cockpit(cli->cockpit, *cli->cockpit_cmd);
  if (*cli->campaign_cmd) return mavoid::apps::run_campaign(cli->campaign);
  if (*cli->city_campaign_cmd) return mavoid::apps::run_city_campaign(cli->city_campaign);
  if (*cli->popup_campaign_cmd) return mavoid::apps::run_popup_campaign(cli->popup_campaign);
  return 2;
}
