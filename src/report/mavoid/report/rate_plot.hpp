#pragma once
// Pictures of experiment campaigns (the Theorem V.1 sweep of mavoid campaign): a rate with its
// confidence interval against a swept parameter, one line per condition.
#include <cstddef>
#include <string>
#include <vector>

namespace mavoid::report {

struct RatePoint {
  double x = 0.0;             // the swept parameter (triangle_length / r_t)
  std::size_t runs = 0;
  std::size_t events = 0;     // collisions
  double rate = 0.0;          // events / runs
  double ci_low = 0.0;        // 95 % Wilson score interval of the rate (sim::wilson_interval)
  double ci_high = 0.0;
};

struct RateSeries {
  std::string label;          // "no wind, exact laser"
  std::vector<RatePoint> points;
};

struct RatePlotOptions {
  double width_px = 900.0;
  double height_px = 560.0;
  std::string title;          // first line
  std::string subtitle;       // second line: the setup in words
  std::string x_label = "triangle_length / r_t";
  std::string y_label = "collision rate";
  // A vertical marker at this x, labelled (Theorem V.1's bound, 3); NaN: none.
  double marker_x = 3.0;
  std::string marker_label = "Theorem V.1: triangle_length >= 3 r_t";
};

// Line plot, one polyline and marker set per series, each point with its interval as an error
// bar, axes from 0 to 1 (rate, in percent) and over the x range of the points, padded, with
// ticks at each swept value when they fit; legend (label and total runs drawn), title,
// subtitle (wrapped), and the dashed marker when marker_x is finite and inside the x range.
// Each point's numbers are its <title> tooltip. Rates and intervals are drawn as given,
// clamped to [0, 1]; a non-finite interval is taken from events and runs. Points with a
// non-finite x or rate are left out. Elements carry classes: series (with data-label), point,
// ci, marker, legend, plot-area. Never throws; with nothing to draw, an empty chart with its
// axes and the note "no runs".
std::string render_rate_plot_svg(const std::vector<RateSeries>& series, const RatePlotOptions& options = {});

}  // namespace mavoid::report
