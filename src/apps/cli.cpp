#include "cli.hpp"

#include "cli_support.hpp"

namespace mavoid::apps {

std::unique_ptr<Cli> make_cli() {
  auto cli = std::make_unique<Cli>();
  CLI::App& app = cli->app;
  app.require_subcommand(1);
  cli->plan_cmd = app.add_subcommand("plan", "plan a waypoint path with the a priori RRT planner (paper §III)");
  add_plan_options(*cli->plan_cmd, cli->plan);
  cli->fly_cmd = app.add_subcommand(
      "fly", "fly a path in the simulator: 6-DOF or guidance model, wind, sensors, autopilot (paper §II, §VI.A)");
  add_fly_options(*cli->fly_cmd, cli->fly);
  cli->sim_cmd = app.add_subcommand(
      "sim", "the same flight live: the simulated aircraft as a MAVLink vehicle on UDP, for QGroundControl or mavoid's "
             "cockpit to watch and command (paper §II)");
  add_sim_options(*cli->sim_cmd, cli->sim);
  cli->cockpit_cmd = app.add_subcommand(
      "cockpit", "the Virtual Cockpit: a ground station in the browser on a MAVLink link to mavoid sim or an autopilot "
                 "(paper §II)");
  add_cockpit_options(*cli->cockpit_cmd, cli->cockpit);
  cli->campaign_cmd = app.add_subcommand(
      "campaign", "Theorem V.1 by experiment: collision rate against triangle_length / r_t, on every core (paper §V)");
  add_campaign_options(*cli->campaign_cmd, cli->campaign);
  cli->city_campaign_cmd = app.add_subcommand(
      "city-campaign",
      "flights through random paper cities in wind and gusts, per aircraft and autopilot: collisions and tracking errors (§VII.A)");
  add_city_campaign_options(*cli->city_campaign_cmd, cli->city_campaign);
  cli->popup_campaign_cmd = app.add_subcommand(
      "popup-campaign",
      "pop-up towers on planned paths through random cities: the paper's triangles, the path scan and the replan in flight "
      "beside an oracle that knew the tower");
  add_popup_campaign_options(*cli->popup_campaign_cmd, cli->popup_campaign);
  harden_numeric_options(app);
  return cli;
}

}  // namespace mavoid::apps
