#include "mavoid/report/report_page.hpp"

#include <cstddef>
#include <string>

#include <fmt/format.h>

namespace mavoid::report {

namespace {
std::string html_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string html_value(const nlohmann::json& v) {
  if (v.is_number_float()) return fmt::format("{:.3f}", v.get<double>());
  if (v.is_string()) return html_escape(v.get<std::string>());
  return html_escape(v.dump());
}
}  // namespace

std::string report_html(const nlohmann::json& summary, const ReportPage& page) {
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" +
                    html_escape(page.title) + "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:1300px}"
                    "table{border-collapse:collapse}td{padding:2px 12px;border-bottom:1px solid #ddd}"
                    "td:first-child{color:#555}.bad{color:#b00020;font-weight:bold}img{max-width:100%;"
                    "border:1px solid #ccc;margin:1em 0}</style></head><body>\n<h1>" + html_escape(page.title) + "</h1>\n";
  const bool collided = summary.contains("collided") && summary["collided"].is_boolean() && summary["collided"].get<bool>();
  out += collided ? "<p class=\"bad\">The aircraft collided (see the collision row and the red cross).</p>\n"
                  : "<p>No collision.</p>\n";
  if (summary.contains("tracking") && summary["tracking"].is_object()) {
    const nlohmann::json& t = summary["tracking"];
    if (t.value("held", true)) {
      out += "<p>The aircraft held the plan within its bounds (tracking row).</p>\n";
    } else {
      std::string what;
      if (t.contains("exceeded") && t["exceeded"].is_array())
        for (const auto& e : t["exceeded"]) what += (what.empty() ? "" : "; ") + (e.is_string() ? e.get<std::string>() : e.dump());
      out += "<p class=\"bad\">The aircraft did not hold the plan: " + html_escape(what) + ".</p>\n";
    }
  }
  if (summary.contains("envelope") && summary["envelope"].is_object()) {
    const nlohmann::json& e = summary["envelope"];
    std::string what;
    const auto count = [&](const char* key, const char* time_key, const char* name) {
      const std::size_t n = e.value(key, std::size_t{0});
      if (n > 0) what += fmt::format("{}{} {} ({:.1f} s)", what.empty() ? "" : "; ", n, name, e.value(time_key, 0.0));
    };
    count("stalls", "stall_time_s", "stall(s)");
    count("saturations", "saturation_time_s", "surface saturation(s) of 1 s or more");
    count("altitude_excursions", "altitude_excursion_time_s", "altitude excursion(s) beyond the bound");
    if (!what.empty()) out += "<p class=\"bad\">The flight left its envelope: " + html_escape(what) + " (events.jsonl has each).</p>\n";
  }
  if (summary.contains("plan_beyond_aircraft") && summary["plan_beyond_aircraft"].is_array() && !summary["plan_beyond_aircraft"].empty()) {
    std::string what;
    for (const auto& e : summary["plan_beyond_aircraft"]) what += (what.empty() ? "" : "; ") + (e.is_string() ? e.get<std::string>() : e.dump());
    out += "<p class=\"bad\">The plan asks more than this aircraft can do: " + html_escape(what) + ".</p>\n";
  }
  // What mavoid fly changed to plan for this aircraft (docs/flight-simulation.md).
  const auto raised = [&](const char* key, const char* asked_key) {
    return summary.contains(key) && summary[key].is_number() && summary.contains(asked_key) && summary[asked_key].is_number() &&
           summary[key].get<double>() > summary[asked_key].get<double>();
  };
  std::string planned_for;
  if (raised("turn_radius_m", "turn_radius_asked_m"))
    planned_for += fmt::format("a {:.0f} m turn radius (asked {:.0f} m), the tightest it holds downwind",
                               summary["turn_radius_m"].get<double>(), summary["turn_radius_asked_m"].get<double>());
  if (raised("clearance_m", "clearance_asked_m") && summary.contains("tracking_trial") && summary["tracking_trial"].is_object()) {
    const nlohmann::json& t = summary["tracking_trial"];
    planned_for += fmt::format("{}a {:.1f} m clearance (asked {:.1f} m): in its tracking trial it strayed up to {:.1f} m "
                               "from the path and {:.1f} m from the altitude",
                               planned_for.empty() ? "" : "; ", summary["clearance_m"].get<double>(),
                               summary["clearance_asked_m"].get<double>(), t.value("max_cross_track_m", 0.0),
                               t.value("max_altitude_error_m", 0.0));
  }
  if (!planned_for.empty()) out += "<p>Planned for this aircraft in this wind: " + html_escape(planned_for) + ".</p>\n";
  out += "<table>\n";
  if (summary.is_object()) {
    for (const auto& [key, value] : summary.items()) {
      const bool highlight = key == "collided" && collided;
      out += fmt::format("<tr><td>{}</td><td{}>{}</td></tr>\n", html_escape(key), highlight ? " class=\"bad\"" : "",
                         html_value(value));
    }
  }
  out += "</table>\n";
  for (const std::string& picture : page.pictures) {
    if (picture.empty()) continue;
    out += fmt::format("<h2>{0}</h2>\n<a href=\"{0}\"><img src=\"{0}\" alt=\"{0}\"></a>\n", html_escape(picture));
  }
  if (!page.data_files.empty()) {
    out += "<h2>Data</h2>\n<ul>\n";
    for (const std::string& f : page.data_files) out += fmt::format("<li><a href=\"{0}\">{0}</a></li>\n", html_escape(f));
    out += "</ul>\n";
  }
  out += "</body></html>\n";
  return out;
}

}  // namespace mavoid::report
