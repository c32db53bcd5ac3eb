#pragma once
// mavoid popup-campaign: pop-up towers on planned paths through random cities, flown by the
// paper's reactive planner, with the path scan, with the replan in flight, and by an oracle that
// knew the tower (sim::PopupCampaignParams); --case re-flies one tower with every file.
#include <CLI/CLI.hpp>

#include "parallel_runs.hpp"
#include <cstdint>
#include <string>

namespace mavoid::apps {

struct PopupCampaignOptions {
  std::size_t cities = 20;                             // --cities
  std::string fractions = "0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9";  // --fractions
  std::string widths = "20,40";                        // --widths, m
  std::string conditions = "paper,scan,replan,oracle"; // --conditions
  std::string one_case;                                // --case CITY:FRACTION:WIDTH
  double replan_margin_m = 150.0;                      // --replan-margin, m
  double tower_height_m = 100.0;                       // --tower-height, m
  CampaignRun run{0, 1, "out/popup-campaign", false, true, false};  // --threads --seed --out --force --no-progress --quiet
};
void add_popup_campaign_options(CLI::App& app, PopupCampaignOptions& o);
// Exit codes: 0 the campaign ran (its findings are in the files); 2 bad input.
int run_popup_campaign(const PopupCampaignOptions& o);

}  // namespace mavoid::apps
