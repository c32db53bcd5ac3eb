#pragma once
// mavoid campaign: Theorem V.1 tested by experiment (sim::TheoremCampaignParams), the cases run
// on every core with a progress bar, the results written as files a script can read.
#include <CLI/CLI.hpp>

#include "parallel_runs.hpp"

#include <string>

namespace mavoid::apps {

struct CampaignOptions {
  std::string ratios = "1,1.5,2,2.5,3,3.5,4";   // --ratios: triangle_length / r_t
  std::size_t placements = 300;                  // --placements per ratio and condition
  double turn_radius_m = 30.0;                   // --turn-radius (r_t)
  double triangle_width_m = 35.0;                // --triangle-width
  double airspeed_mps = 20.0;                    // --airspeed
  double wind_fraction = 0.3;                    // --wind-fraction (windy condition)
  std::string model = "guidance";                // --model guidance|6dof
  std::string airframe;                          // --airframe NAME|FILE (6-DOF only); empty: aerosonde
  std::string conditions = "exact,wind-noise";   // --conditions
  std::string one_case;                          // --case PLACEMENT:RATIO
  CampaignRun run{0, 1, "out/campaign", false, true, false};  // --threads --seed --out --force --no-progress --quiet
};

void add_campaign_options(CLI::App& app, CampaignOptions& o);

// mavoid city-campaign: flights through random paper cities in wind and gusts, by each aircraft
// and autopilot asked for (sim::CityCampaignParams): collisions and tracking errors.
struct CityCampaignOptions {
  std::size_t cities = 200;                      // --cities
  double turn_radius_m = 50.0;                   // --turn-radius (asked)
  double wind_speed_mps = 6.0;                   // --wind-speed
  std::string gusts = "light";                   // --gusts
  std::string aircraft = "aerosonde:20,ultrastick25e:17";  // --aircraft NAME|FILE:AIRSPEED,...
  std::string autopilots = "holding,book";       // --autopilots
  CampaignRun run{0, 1, "out/city-campaign", false, true, false};  // --threads --seed --out --force --no-progress --quiet
};

void add_city_campaign_options(CLI::App& app, CityCampaignOptions& o);
int run_city_campaign(const CityCampaignOptions& o);

// Exit codes: 0 the campaign ran (its findings are in the files); 2 bad input.
int run_campaign(const CampaignOptions& o);

}  // namespace mavoid::apps
