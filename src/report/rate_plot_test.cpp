// The collision-rate picture of a campaign (rate_plot.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "mavoid/fixtures/text.hpp"
#include "mavoid/report/rate_plot.hpp"
#include "mavoid/sim/statistics.hpp"

namespace {

using namespace mavoid;
using fixtures::contains;
using fixtures::count_of;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();


// A point of events out of runs, with its Wilson interval.
report::RatePoint point(double x, std::size_t events, std::size_t runs) {
  report::RatePoint p;
  p.x = x;
  p.runs = runs;
  p.events = events;
  p.rate = runs > 0 ? static_cast<double>(events) / static_cast<double>(runs) : kNaN;
  const sim::RateInterval ci = sim::wilson_interval(events, runs);
  p.ci_low = ci.low;
  p.ci_high = ci.high;
  return p;
}

// A small check of XML structure: every tag closed in order, one root <svg>, quotes paired in
// every tag, and every & the start of an entity. Returns what is wrong, empty when nothing.
std::string xml_problem(const std::string& s) {
  std::vector<std::string> open;
  std::size_t roots = 0;
  std::size_t at = 0;
  while ((at = s.find('<', at)) != std::string::npos) {
    const std::size_t end = s.find('>', at);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(at);
    const std::string tag = s.substr(at + 1, end - at - 1);
    at = end + 1;
    if (tag.empty()) return "empty tag";
    if (tag[0] == '?' || tag[0] == '!') continue;
    if (std::count(tag.begin(), tag.end(), '"') % 2 != 0) return "unpaired quote in <" + tag + ">";
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (open.empty() || open.back() != name) return "</" + name + "> closes " + (open.empty() ? "nothing" : "<" + open.back() + ">");
      open.pop_back();
      continue;
    }
    const std::string name = tag.substr(0, tag.find_first_of(" \n/"));
    if (open.empty() && roots++ > 0) return "second root <" + name + ">";
    if (open.empty() && name != "svg") return "root is <" + name + ">";
    if (tag.back() != '/') open.push_back(name);
  }
  if (!open.empty()) return "<" + open.back() + "> left open";
  if (roots != 1) return "no root";
  for (std::size_t amp = s.find('&'); amp != std::string::npos; amp = s.find('&', amp + 1)) {
    const std::string rest = s.substr(amp, 6);
    if (rest.rfind("&amp;", 0) != 0 && rest.rfind("&lt;", 0) != 0 && rest.rfind("&gt;", 0) != 0 && rest.rfind("&quot;", 0) != 0 &&
        rest.rfind("&apos;", 0) != 0 && rest.rfind("&#", 0) != 0)
      return "bare & at " + std::to_string(amp);
  }
  return "";
}

// The number in attribute key="..." of each element that has class="cls", in order.
std::vector<double> attribute_of(const std::string& svg, const std::string& cls, const std::string& key) {
  std::vector<double> out;
  const std::string mark = "class=\"" + cls + "\"";
  for (std::size_t at = svg.find(mark); at != std::string::npos; at = svg.find(mark, at + mark.size())) {
    const std::size_t tag_end = svg.find('>', at);
    const std::size_t k = svg.find(" " + key + "=\"", at);
    if (k == std::string::npos || k > tag_end) continue;
    out.push_back(std::stod(svg.substr(k + key.size() + 3)));
  }
  return out;
}

std::vector<report::RateSeries> two_series() {
  report::RateSeries a{"no wind, exact laser", {}};
  report::RateSeries b{"wind 5 m/s, noisy laser", {}};
  const std::vector<double> xs{1.0, 1.5, 2.0, 2.5, 3.0, 4.0};
  const std::vector<std::size_t> ea{90, 40, 15, 4, 0, 0}, eb{130, 80, 40, 12, 3, 1};
  for (std::size_t i = 0; i < xs.size(); ++i) {
    a.points.push_back(point(xs[i], ea[i], 200));
    b.points.push_back(point(xs[i], eb[i], 200));
  }
  return {a, b};
}

TEST(RatePlotSvg, TheStructureCheckCatchesBadXml) {
  EXPECT_EQ(xml_problem("<svg a=\"1\"><g><line/></g><text>a &amp; b</text></svg>"), "");
  EXPECT_NE(xml_problem("<svg><g></svg>"), "");
  EXPECT_NE(xml_problem("<svg><text>a & b</text></svg>"), "");
  EXPECT_NE(xml_problem("<svg a=\"1><g/></svg>"), "");
  EXPECT_NE(xml_problem("<svg/><svg/>"), "");
}

TEST(RatePlotSvg, StructureAndCounts) {
  std::vector<report::RateSeries> s = two_series();
  // Points that cannot be drawn are left out.
  s[1].points.push_back(point(kNaN, 1, 10));
  s[1].points.push_back(point(kInf, 1, 10));
  s[1].points.push_back(point(5.0, 0, 0));  // no runs: no rate
  report::RatePlotOptions opt;
  opt.title = "Theorem V.1 sweep";
  opt.subtitle = "straight-line legs, pop-up across the leg, 200 runs per ratio";
  const std::string svg = report::render_rate_plot_svg(s, opt);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_EQ(count_of(svg, "class=\"point\""), 12u);
  EXPECT_EQ(count_of(svg, "class=\"ci\""), 12u);
  EXPECT_EQ(count_of(svg, "class=\"series\""), 2u);
  EXPECT_EQ(count_of(svg, "<title>"), 12u);
  EXPECT_TRUE(contains(svg, "data-label=\"no wind, exact laser\""));
  EXPECT_TRUE(contains(svg, "data-label=\"wind 5 m/s, noisy laser\""));
  EXPECT_TRUE(contains(svg, ">Theorem V.1 sweep</text>"));
  EXPECT_TRUE(contains(svg, "200 runs per ratio"));
  EXPECT_TRUE(contains(svg, "triangle_length / r_t"));
  EXPECT_TRUE(contains(svg, "collision rate"));
  EXPECT_TRUE(contains(svg, "class=\"legend\""));
  EXPECT_TRUE(contains(svg, "no wind, exact laser (1200 runs)"));
  EXPECT_TRUE(contains(svg, "wind 5 m/s, noisy laser (1200 runs)"));
  EXPECT_TRUE(contains(svg, ">100 %</text>"));
  EXPECT_TRUE(contains(svg, ">2.5</text>"));  // a tick at each swept value
  EXPECT_FALSE(contains(svg, "no runs"));
  EXPECT_FALSE(contains(svg, "nan"));
  EXPECT_FALSE(contains(svg, "inf"));
  // One colour per series.
  const std::size_t a = svg.find("class=\"series\""), b = svg.find("class=\"series\"", a + 1);
  const std::string fa = svg.substr(svg.find("fill=\"#", svg.find("class=\"point\"", a)), 14);
  const std::string fb = svg.substr(svg.find("fill=\"#", svg.find("class=\"point\"", b)), 14);
  EXPECT_NE(fa, fb);
}

TEST(RatePlotSvg, Tooltip) {
  const std::string svg = report::render_rate_plot_svg({{"one", {point(2.5, 12, 200)}}});
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_TRUE(contains(svg, "<title>ratio 2.5: 12 of 200 runs collided (6.0 %, 95 % CI 3.5-10.2 %)</title>")) << svg;
}

TEST(RatePlotSvg, MarkerOnlyInsideTheRange) {
  const std::vector<report::RateSeries> s = two_series();  // x from 1 to 4
  report::RatePlotOptions opt;
  const std::string at3 = report::render_rate_plot_svg(s, opt);
  EXPECT_EQ(count_of(at3, "class=\"marker\""), 1u);
  EXPECT_TRUE(contains(at3, "Theorem V.1: triangle_length &gt;= 3 r_t"));
  // The marker's line sits at x = 3, midway between the two series' points there (set 3 px
  // either side so that their error bars do not overlap).
  const std::size_t line = at3.find(" x1=\"", at3.find("class=\"marker\""));
  ASSERT_NE(line, std::string::npos);
  const std::vector<double> cx = attribute_of(at3, "point", "cx");
  ASSERT_EQ(cx.size(), 12u);
  EXPECT_NEAR(std::stod(at3.substr(line + 5)), 0.5 * (cx[4] + cx[10]), 0.11);
  opt.marker_x = kNaN;
  const std::string none = report::render_rate_plot_svg(s, opt);
  EXPECT_EQ(count_of(none, "class=\"marker\""), 0u);
  EXPECT_FALSE(contains(none, "Theorem V.1:"));
  opt.marker_x = 12.0;
  EXPECT_EQ(count_of(report::render_rate_plot_svg(s, opt), "class=\"marker\""), 0u);
  opt.marker_x = -kInf;
  EXPECT_EQ(count_of(report::render_rate_plot_svg(s, opt), "class=\"marker\""), 0u);
  opt.marker_x = 1.0;  // at the edge of the points, inside the padded range
  EXPECT_EQ(count_of(report::render_rate_plot_svg(s, opt), "class=\"marker\""), 1u);
}

TEST(RatePlotSvg, RatesMapToThePlotArea) {
  report::RateSeries s{"ends", {point(1.0, 0, 20), point(2.0, 10, 20), point(3.0, 20, 20)}};
  const std::string svg = report::render_rate_plot_svg({s});
  EXPECT_EQ(xml_problem(svg), "");
  const std::vector<double> top = attribute_of(svg, "plot-area", "y"), h = attribute_of(svg, "plot-area", "height");
  ASSERT_EQ(top.size(), 1u);
  ASSERT_EQ(h.size(), 1u);
  ASSERT_GT(h[0], 100.0);
  const std::vector<double> cy = attribute_of(svg, "point", "cy"), cx = attribute_of(svg, "point", "cx");
  ASSERT_EQ(cy.size(), 3u);
  EXPECT_NEAR(cy[0], top[0] + h[0], 0.11);  // rate 0 at the bottom
  EXPECT_NEAR(cy[1], top[0] + 0.5 * h[0], 0.11);
  EXPECT_NEAR(cy[2], top[0], 0.11);  // rate 1 at the top
  // x grows to the right, evenly, inside the plot.
  const double left = attribute_of(svg, "plot-area", "x")[0], width = attribute_of(svg, "plot-area", "width")[0];
  ASSERT_EQ(cx.size(), 3u);
  EXPECT_GT(cx[0], left);
  EXPECT_NEAR(cx[1] - cx[0], cx[2] - cx[1], 0.11);
  EXPECT_GT(cx[1], cx[0]);
  EXPECT_LT(cx[2], left + width);
}

TEST(RatePlotSvg, EscapesText) {
  report::RatePlotOptions opt;
  opt.title = "wind & <gusts>";
  opt.subtitle = "r_t < 3 \"quoted\"";
  opt.x_label = "a & b";
  opt.marker_label = "bound <3>";
  opt.marker_x = 2.0;
  const std::string svg = report::render_rate_plot_svg({{"laser & <noise>", {point(1.0, 1, 10), point(3.0, 0, 10)}}}, opt);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_TRUE(contains(svg, "wind &amp; &lt;gusts&gt;"));
  EXPECT_TRUE(contains(svg, "r_t &lt; 3 &quot;quoted&quot;"));
  EXPECT_TRUE(contains(svg, "a &amp; b"));
  EXPECT_TRUE(contains(svg, "bound &lt;3&gt;"));
  EXPECT_TRUE(contains(svg, "data-label=\"laser &amp; &lt;noise&gt;\""));
  EXPECT_TRUE(contains(svg, "laser &amp; &lt;noise&gt; (20 runs)"));
  EXPECT_FALSE(contains(svg, "<noise>"));
  EXPECT_FALSE(contains(svg, "<gusts>"));
}

TEST(RatePlotSvg, EmptyInputSaysNoRuns) {
  const std::string none = report::render_rate_plot_svg({});
  EXPECT_EQ(xml_problem(none), "");
  EXPECT_TRUE(contains(none, ">no runs</text>"));
  EXPECT_EQ(count_of(none, "class=\"point\""), 0u);
  EXPECT_EQ(count_of(none, "class=\"series\""), 0u);
  EXPECT_TRUE(contains(none, "triangle_length / r_t"));  // the axes are there
  EXPECT_TRUE(contains(none, ">0 %</text>"));
  // A series whose points cannot be drawn: listed, with no points.
  const std::string nan_only = report::render_rate_plot_svg({{"broken", {point(kNaN, 1, 2), point(1.0, 0, 0)}}});
  EXPECT_EQ(xml_problem(nan_only), "");
  EXPECT_TRUE(contains(nan_only, ">no runs</text>"));
  EXPECT_EQ(count_of(nan_only, "class=\"point\""), 0u);
  EXPECT_EQ(count_of(nan_only, "class=\"ci\""), 0u);
  EXPECT_EQ(count_of(nan_only, "class=\"series\""), 1u);
  EXPECT_TRUE(contains(nan_only, "broken (0 runs)"));
}

TEST(RatePlotSvg, OddInputsDrawSomething) {
  report::RatePlotOptions opt;
  opt.width_px = kNaN;
  opt.height_px = -5.0;
  opt.title = std::string(500, 'T');
  opt.subtitle = std::string(3000, 's') + " and more words to wrap over several lines of the page";
  report::RatePoint wild = point(2.0, 5, 10);
  wild.rate = 7.0;  // beyond 1, drawn at the top
  wild.ci_low = kNaN;  // interval missing: taken from the events and runs
  report::RatePoint single = point(1e12, 1, 3);
  std::vector<report::RateSeries> many;
  for (int i = 0; i < 10; ++i) many.push_back({"series " + std::to_string(i), {point(2.0, 1, 4), point(2.0, 2, 4)}});
  many.push_back({"", {wild}});
  for (const std::vector<report::RateSeries>& s :
       {many, std::vector<report::RateSeries>{{"one point", {single}}}, std::vector<report::RateSeries>{{"same x", {wild, wild}}}}) {
    const std::string svg = report::render_rate_plot_svg(s, opt);
    EXPECT_EQ(xml_problem(svg), "");
    EXPECT_FALSE(contains(svg, "nan"));
    std::size_t points = 0;
    for (const report::RateSeries& one : s) points += one.points.size();
    EXPECT_EQ(count_of(svg, "class=\"point\""), points);
    EXPECT_EQ(count_of(svg, "class=\"ci\""), points);
    for (double cy : attribute_of(svg, "point", "cy")) EXPECT_GE(cy, attribute_of(svg, "plot-area", "y")[0] - 0.11);
  }
}

}  // namespace
