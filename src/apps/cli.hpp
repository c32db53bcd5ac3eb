#pragma once
// The whole `mavoid` command line: its subcommands, their options, and the strict numeric
// parsing over all of them. main() parses with it and runs the chosen command; the option
// parser's fuzz target parses with it alone.
#include <memory>

#include <CLI/CLI.hpp>

#include "campaign_command.hpp"
#include "cockpit_command.hpp"
#include "popup_campaign_command.hpp"
#include "fly_command.hpp"
#include "plan_command.hpp"

namespace mavoid::apps {

struct Cli {
  CLI::App app{"mavoid: obstacle avoidance for small fixed-wing aircraft (Saunders et al. 2005)"};
  PlanOptions plan;
  FlyOptions fly;
  SimOptions sim;
  CockpitOptions cockpit;
  CampaignOptions campaign;
  CityCampaignOptions city_campaign;
  PopupCampaignOptions popup_campaign;
  CLI::App* plan_cmd = nullptr;
  CLI::App* fly_cmd = nullptr;
  CLI::App* sim_cmd = nullptr;
  CLI::App* cockpit_cmd = nullptr;
  CLI::App* campaign_cmd = nullptr;
  CLI::App* city_campaign_cmd = nullptr;
  CLI::App* popup_campaign_cmd = nullptr;
};

// Built on the heap: the options' storage must not move once CLI11 holds pointers to it.
std::unique_ptr<Cli> make_cli();

}  // namespace mavoid::apps
