#pragma once
// mavoid campaign: Theorem V.1 tested by experiment (sim::TheoremCampaignParams), the cases run
// on every core with a progress bar, the results written as files a script can read.
#include <CLI/CLI.hpp>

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
  unsigned threads = 0;                          // --threads (0: every core)
  std::uint64_t seed = 1;                        // --seed
  std::string out_dir = "out/campaign";          // --out
  bool force = false;                            // --force
  bool progress = true;                          // --no-progress turns the bar off
  bool quiet = false;
};

void add_campaign_options(CLI::App& app, CampaignOptions& o);

// Exit codes: 0 the campaign ran (its findings are in the files); 2 bad input.
int run_campaign(const CampaignOptions& o);

}  // namespace mavoid::apps
