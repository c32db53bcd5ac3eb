// Pictures of experiment campaigns: the collision rate against the swept ratio, one line per
// condition, each point with its 95 % Wilson interval (sim::wilson_interval). The look (style
// sheet, colours, legend column) is that of the other pictures, through svg_support.hpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "mavoid/io/path_export.hpp"
#include "mavoid/report/rate_plot.hpp"
#include "mavoid/sim/statistics.hpp"
#include "svg_support.hpp"

namespace mavoid::report {

namespace {

using namespace svg_detail;

// One colour per series: Okabe and Ito's palette without its yellow (too pale on white), which
// stays distinguishable with the common colour-vision deficiencies. Past the last colour the
// colours repeat with dashed lines.
constexpr std::array<Rgb, 7> kSeriesColours{
    {{0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167}, {230, 159, 0}, {86, 180, 233}, {0, 0, 0}}};
constexpr const char* kMarkerColour = "#444444";

// The text cut to about max_px wide, ending in an ellipsis when cut; never inside a code point.
std::string fit_text(const std::string& text, double font_px, double max_px) {
  if (text_width_px(text, font_px) <= max_px) return text;
  const auto keep = static_cast<std::size_t>(std::max(1.0, std::floor(max_px / (0.55 * font_px)) - 1.0));
  std::size_t seen = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80 && seen++ == keep) return text.substr(0, i) + "\u2026";
  }
  return text;
}

// The text in lines of about max_px, broken at spaces; at most max_lines, the last one cut.
std::vector<std::string> wrap_text(const std::string& text, double font_px, double max_px, std::size_t max_lines) {
  std::vector<std::string> lines;
  std::string line;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find(' ', at);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(at, end - at);
    at = end + 1;
    if (word.empty()) continue;
    const std::string joined = line.empty() ? word : line + " " + word;
    if (line.empty() || text_width_px(joined, font_px) <= max_px || lines.size() + 1 == max_lines) {
      line = joined;
    } else {
      lines.push_back(line);
      line = word;
    }
  }
  if (!line.empty()) lines.push_back(line);
  if (!lines.empty()) lines.back() = fit_text(lines.back(), font_px, max_px);
  return lines;
}

// About approx ticks at 1, 2, 5 x 10^k steps over [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, double approx) {
  std::vector<double> ticks;
  const double span = hi - lo;
  if (!(span > 0.0) || !std::isfinite(span)) return ticks;
  double step = nice_at_most(span / approx);
  while (span / step > 2.0 * approx) step *= 2.0;
  const double first = std::ceil(lo / step);
  for (int k = 0; k < 40; ++k) {
    const double v = (first + k) * step;
    if (v > hi + 1e-9 * span) break;
    ticks.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
  }
  return ticks;
}

std::string tick_label(double x) { return fmt::format("{:g}", x); }

// A point that can be drawn: finite x and rate, the rate and its interval within [0, 1].
struct Drawn {
  double x = 0.0;
  double rate = 0.0;        // as given, for the tooltip
  double y = 0.0;           // the rate within [0, 1], to draw
  double lo = 0.0, hi = 0.0;
  bool has_ci = false;
  std::size_t runs = 0, events = 0;
};

std::vector<Drawn> drawable_points(const RateSeries& s) {
  std::vector<Drawn> out;
  for (const RatePoint& p : s.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.rate)) continue;
    Drawn d;
    d.x = p.x;
    d.rate = p.rate;
    d.y = std::clamp(p.rate, 0.0, 1.0);
    d.runs = p.runs;
    d.events = p.events;
    double lo = p.ci_low, hi = p.ci_high;
    if (!(std::isfinite(lo) && std::isfinite(hi)) && p.runs > 0) {
      const sim::RateInterval ci = sim::wilson_interval(p.events, p.runs);
      lo = ci.low;
      hi = ci.high;
    }
    d.has_ci = std::isfinite(lo) && std::isfinite(hi);
    if (d.has_ci) {
      d.lo = std::clamp(std::min(lo, hi), 0.0, 1.0);
      d.hi = std::clamp(std::max(lo, hi), 0.0, 1.0);
    }
    out.push_back(d);
  }
  std::stable_sort(out.begin(), out.end(), [](const Drawn& a, const Drawn& b) { return a.x < b.x; });
  return out;
}

std::string tooltip(const Drawn& d) {
  std::string text = fmt::format("ratio {:g}: {} of {} run{} collided ({:.1f} %", d.x, d.events, d.runs, d.runs == 1 ? "" : "s",
                                 100.0 * d.rate);
  if (d.has_ci) text += fmt::format(", 95 % CI {:.1f}-{:.1f} %", 100.0 * d.lo, 100.0 * d.hi);
  return text + ")";
}

}  // namespace

std::string render_rate_plot_svg(const std::vector<RateSeries>& series, const RatePlotOptions& opt) try {
  const double width = std::isfinite(opt.width_px) ? std::clamp(opt.width_px, 360.0, 10000.0) : 900.0;
  const double height = std::isfinite(opt.height_px) ? std::clamp(opt.height_px, 300.0, 10000.0) : 560.0;
  const double margin = 20.0;

  // What is drawn, and the x range round it.
  std::vector<std::vector<Drawn>> drawn;
  std::vector<double> xs;
  std::size_t point_count = 0;
  for (const RateSeries& s : series) {
    drawn.push_back(drawable_points(s));
    for (const Drawn& d : drawn.back()) xs.push_back(d.x);
    point_count += drawn.back().size();
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end(), [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }),
           xs.end());
  double xlo = 0.0, xhi = 1.0;
  if (!xs.empty()) {
    const double span = xs.back() - xs.front();
    const double pad = span > 0.0 ? 0.06 * span : std::max(0.5, 0.1 * std::abs(xs.front()));
    xlo = xs.front() - pad;
    xhi = xs.back() + pad;
    if (!(xhi > xlo) || !std::isfinite(xhi - xlo)) {
      xlo = 0.0;
      xhi = 1.0;
    }
  }

  // Header: the title, then the subtitle wrapped to the page.
  std::string header;
  double y = margin;
  if (!opt.title.empty()) {
    y += 20.0;
    header += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"title\">{}</text>\n", margin, y,
                          xml_escape(fit_text(opt.title, 21.0, width - 2.0 * margin)));  // bold: wider
  }
  for (const std::string& line : wrap_text(opt.subtitle, 13.0, width - 2.0 * margin, 3)) {
    y += 19.0;
    header += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"summary\">{}</text>\n", margin, y, xml_escape(line));
  }

  // Legend texts, which set the width of the legend column.
  std::vector<std::string> legend_label, legend_runs;
  double legend_need = 0.0;
  for (std::size_t i = 0; i < series.size(); ++i) {
    std::size_t runs = 0;
    for (const Drawn& d : drawn[i]) runs += d.runs;
    legend_label.push_back(series[i].label.empty() ? fmt::format("series {}", i + 1) : series[i].label);
    legend_runs.push_back(fmt::format(" ({} run{})", runs, runs == 1 ? "" : "s"));
    legend_need = std::max(legend_need, text_width_px(legend_label.back() + legend_runs.back(), 12.0));
  }
  const double legend_w = series.empty() ? 0.0 : std::clamp(legend_need + 50.0, 130.0, 0.36 * width);

  // The plot area.
  const double X0 = 84.0;
  const double X1 = width - margin - (series.empty() ? 10.0 : legend_w + 20.0);
  const double Y0 = y + (y > margin ? 28.0 : 16.0);
  const double Y1 = std::max(height - 64.0, Y0 + 60.0);
  auto X = [&](double v) { return px(X0 + (v - xlo) / (xhi - xlo) * (X1 - X0)); };
  auto Y = [&](double r) { return px(Y1 - r * (Y1 - Y0)); };

  std::string out;
  out.reserve(1 << 16);
  open_svg(out, width, std::max(height, Y1 + 64.0));
  out += "<style>.axis{font-size:12px;fill:#222}.axis-label{font-size:13px;fill:#111}"
         ".marker-label{font-size:12px;font-weight:bold;fill:#111;stroke:#fff;stroke-width:3px;paint-order:stroke}"
         ".note{font-size:16px;fill:#777}</style>\n";
  out += fmt::format("<rect x=\"0\" y=\"0\" width=\"{:.0f}\" height=\"{:.0f}\" fill=\"#ffffff\"/>\n", width, std::max(height, Y1 + 64.0));
  out += header;

  // Plot area and grid: the rate every 20 %, x at each swept value when they fit, else at
  // 1, 2, 5 x 10^k steps.
  out += fmt::format("<rect class=\"plot-area\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#f7fafc\"/>\n", X0, Y0,
                     X1 - X0, Y1 - Y0);
  std::vector<double> xticks;
  if (!xs.empty() && xs.size() <= 16) {
    double widest = 0.0, closest = X1 - X0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      widest = std::max(widest, text_width_px(tick_label(xs[i]), 12.0));
      if (i > 0) closest = std::min(closest, X(xs[i]) - X(xs[i - 1]));
    }
    if (closest >= widest + 8.0) xticks = xs;
  }
  if (xticks.empty()) xticks = nice_ticks(xlo, xhi, 6.0);
  std::vector<double> yticks;
  for (int k = 0; k <= 5; ++k) yticks.push_back(0.2 * k);
  out += "<g class=\"grid\" stroke=\"#dde3ea\" stroke-width=\"1\">\n";
  for (double v : xticks) out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\"/>\n", X(v), Y0, Y1);
  for (double r : yticks) out += fmt::format("<line x1=\"{1:.1f}\" y1=\"{0:.1f}\" x2=\"{2:.1f}\" y2=\"{0:.1f}\"/>\n", Y(r), X0, X1);
  out += "</g>\n";
  // The frame under the series too, so that a point at 0 % or 100 % is not crossed by it.
  out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#333\" stroke-width=\"1\"/>\n",
                     X0, Y0, X1 - X0, Y1 - Y0);

  // The marker under the series, so that it never hides a point; its label at the top of the
  // plot, where a sweep past the bound has its lowest rates.
  if (std::isfinite(opt.marker_x) && opt.marker_x >= xlo && opt.marker_x <= xhi) {
    const double mx = X(opt.marker_x);
    // Right of the line, else on the side with more room, cut to fit.
    const double room_right = X1 - mx - 10.0, room_left = mx - X0 - 10.0;
    const bool left = text_width_px(opt.marker_label, 12.0) > room_right && room_left > room_right;
    const std::string label = fit_text(opt.marker_label, 12.0, std::max(left ? room_left : room_right, 40.0));
    out += fmt::format("<g class=\"marker\"><line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"{3}\" "
                       "stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>",
                       mx, Y0, Y1, kMarkerColour);
    if (!label.empty())
      out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"marker-label\"{}>{}</text>", left ? mx - 6.0 : mx + 6.0, Y0 + 16.0,
                         left ? " text-anchor=\"end\"" : "", xml_escape(label));
    out += "</g>\n";
  }

  // The series: error bars, the line, the points on top. Series side by side at the same x are
  // set a few px apart so that their error bars do not hide one another.
  double closest = X1 - X0;
  for (std::size_t i = 1; i < xs.size(); ++i) closest = std::min(closest, X(xs[i]) - X(xs[i - 1]));
  const double n = static_cast<double>(series.size());
  const double dodge = series.size() > 1 ? std::min(6.0, 0.4 * closest / (n - 1.0)) : 0.0;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const std::string colour = hex(kSeriesColours[i % kSeriesColours.size()]);
    const bool dashed = (i / kSeriesColours.size()) % 2 == 1;
    const double dx = dodge * (static_cast<double>(i) - 0.5 * (n - 1.0));
    out += fmt::format("<g class=\"series\" data-label=\"{}\">\n", xml_escape(series[i].label));
    for (const Drawn& d : drawn[i]) {
      if (!d.has_ci) continue;
      const double cx = X(d.x) + dx, ylo = Y(d.lo), yhi = Y(d.hi);
      out += fmt::format("<path class=\"ci\" d=\"M {0:.1f} {1:.1f} L {0:.1f} {2:.1f} M {3:.1f} {1:.1f} L {4:.1f} {1:.1f} M {3:.1f} {2:.1f} "
                         "L {4:.1f} {2:.1f}\" stroke=\"{5}\" stroke-width=\"1.3\" fill=\"none\"/>\n",
                         cx, ylo, yhi, cx - 4.0, cx + 4.0, colour);
    }
    if (drawn[i].size() >= 2) {
      std::string pts;
      for (const Drawn& d : drawn[i]) pts += fmt::format("{}{:.1f},{:.1f}", pts.empty() ? "" : " ", X(d.x) + dx, Y(d.y));
      out += fmt::format("<polyline class=\"series-line\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2.2\" "
                         "stroke-linejoin=\"round\"{}/>\n",
                         pts, colour, dashed ? " stroke-dasharray=\"7 4\"" : "");
    }
    for (const Drawn& d : drawn[i])
      out += fmt::format("<circle class=\"point\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4.5\" fill=\"{}\" stroke=\"#ffffff\" "
                         "stroke-width=\"1.2\"><title>{}</title></circle>\n",
                         X(d.x) + dx, Y(d.y), colour, xml_escape(tooltip(d)));
    out += "</g>\n";
  }
  if (point_count == 0)
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"note\" text-anchor=\"middle\">no runs</text>\n", 0.5 * (X0 + X1),
                       0.5 * (Y0 + Y1));

  // Axes.
  out += "<g class=\"axes\">\n";
  for (double v : xticks)
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#333\"/>"
                       "<text x=\"{0:.1f}\" y=\"{3:.1f}\" class=\"axis\" text-anchor=\"middle\">{4}</text>\n",
                       X(v), Y1, Y1 + 5.0, Y1 + 19.0, tick_label(v));
  for (double r : yticks)
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#333\"/>"
                       "<text x=\"{3:.1f}\" y=\"{4:.1f}\" class=\"axis\" text-anchor=\"end\">{5:.0f} %</text>\n",
                       X0 - 5.0, Y(r), X0, X0 - 8.0, Y(r) + 4.0, 100.0 * r);
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"axis-label\" text-anchor=\"middle\">{}</text>\n", 0.5 * (X0 + X1), Y1 + 44.0,
                     xml_escape(fit_text(opt.x_label, 13.0, X1 - X0)));
  out += fmt::format("<text x=\"{0:.1f}\" y=\"{1:.1f}\" class=\"axis-label\" text-anchor=\"middle\" transform=\"rotate(-90 {0:.1f} {1:.1f})\">"
                     "{2}</text>\n",
                     X0 - 56.0, 0.5 * (Y0 + Y1), xml_escape(fit_text(opt.y_label, 13.0, Y1 - Y0)));
  out += "</g>\n";

  // Legend: each series' colour, label and runs.
  if (!series.empty()) {
    out += "<g class=\"legend\">\n";
    Legend lg{out, X1 + 20.0, X1 + 58.0};
    lg.heading(Y0);
    for (std::size_t i = 0; i < series.size(); ++i) {
      const std::string colour = hex(kSeriesColours[i % kSeriesColours.size()]);
      const bool dashed = (i / kSeriesColours.size()) % 2 == 1;
      const std::string symbol =
          fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"2.2\"{}/>"
                      "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4.5\" fill=\"{}\" stroke=\"#ffffff\" stroke-width=\"1.2\"/>\n",
                      lg.sx, lg.ly, lg.sx + 30.0, lg.ly, colour, dashed ? " stroke-dasharray=\"7 4\"" : "", lg.sx + 15.0, lg.ly, colour);
      // A label too long is cut, its runs kept.
      const double room = legend_w - 40.0 - text_width_px(legend_runs[i], 12.0);
      lg.entry(symbol, fit_text(legend_label[i], 12.0, std::max(room, 30.0)) + legend_runs[i]);
    }
    out += "</g>\n";
  }
  out += "</svg>\n";
  return out;
} catch (...) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"400\" height=\"60\">"
         "<text x=\"10\" y=\"30\">the collision rate could not be drawn</text></svg>\n";
}

}  // namespace mavoid::report
