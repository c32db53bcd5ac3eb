#pragma once
// report.html: the page a browser opens beside a flight's or a campaign's files.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mavoid::report {

// One page that a browser opens, with the flight's summary as a table and the
// pictures written beside it (file names relative to the page; empty names are left out).
struct ReportPage {
  std::string title;
  std::vector<std::string> pictures;   // e.g. ground_track.svg, altitude_profile.svg, plan.svg
  std::vector<std::string> data_files; // e.g. telemetry.csv, events.jsonl, summary.json
};
std::string report_html(const nlohmann::json& summary, const ReportPage& page);

}  // namespace mavoid::report
