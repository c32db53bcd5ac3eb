// The plan's picture (plan_svg.hpp): structure, escaping, the arcs' turning side, terrain, and
// pictures of degenerate inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "mavoid/fixtures/text.hpp"
#include "mavoid/fixtures/hand_made.hpp"
#include "mavoid/report/plan_svg.hpp"
#include "mavoid/world/city.hpp"

namespace {

using namespace mavoid;
using fixtures::count_of;
using fixtures::grid_world;
using fixtures::turning_plan;
using geometry::Vec2;
using geometry::Vec3;

// Centre of an SVG arc from its endpoint form (SVG 1.1 Implementation Notes F.6.5, for
// rx = ry = r and no rotation).
Vec2 svg_arc_centre(const Vec2& p1, const Vec2& p2, double r, bool large_arc, bool sweep) {
  const Vec2 h = 0.5 * (p1 - p2);
  const double num = std::max(0.0, r * r * r * r - r * r * h.y() * h.y() - r * r * h.x() * h.x());
  const double den = r * r * h.y() * h.y() + r * r * h.x() * h.x();
  const double coef = (large_arc != sweep ? 1.0 : -1.0) * std::sqrt(num / den);
  return Vec2(coef * h.y(), -coef * h.x()) + 0.5 * (p1 + p2);
}

TEST(Svg, WellFormedWithArcsAndEscapedIds) {
  world::CityParams p;
  p.blocks_per_side = 4;
  world::World city = world::generate_city(p);
  std::vector<world::Building> buildings = city.buildings();
  buildings[0].id = "Smith & Sons <HQ>";
  for (std::size_t i = 0; i < buildings.size(); ++i) buildings[i].top_alt_m = 100.0 + static_cast<double>(i);
  buildings[1].top_alt_m = 20.0;  // the one below the 80 m flight altitude
  const world::World w(city.bounds(), city.terrain(), buildings);
  const planning::PlanResult r = turning_plan();
  report::SvgOptions o;
  o.title = "City \"A\" & friends";
  const std::string svg = report::render_plan_svg(w, r, r.flight, o);
  ASSERT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_EQ(count_of(svg, "<g"), count_of(svg, "</g>"));
  EXPECT_EQ(count_of(svg, "<svg"), count_of(svg, "</svg>"));
  EXPECT_EQ(count_of(svg, "<polygon"), count_of(svg, "/polygon>") + count_of(svg, "pointer-events=\"none\"/>"));
  EXPECT_NE(svg.find("Smith &amp; Sons &lt;HQ&gt;"), std::string::npos);
  EXPECT_EQ(svg.find("Smith & Sons"), std::string::npos);
  EXPECT_NE(svg.find("City &quot;A&quot; &amp; friends"), std::string::npos);
  EXPECT_NE(svg.find("below flight altitude (1)"), std::string::npos);
  EXPECT_NE(svg.find("id=\"tree\""), std::string::npos);
  EXPECT_NE(svg.find("id=\"raw-path\""), std::string::npos);
  EXPECT_NE(svg.find("scale-bar"), std::string::npos);
  EXPECT_NE(svg.find("north-arrow"), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);

  // The flown path turns right (north, then east): its first arc's centre lies east of the
  // arc's start, i.e. at larger screen x. A wrong sweep flag puts it on the other side.
  const std::size_t d0 = svg.find(" d=\"", svg.find("id=\"flown\""));
  ASSERT_NE(d0, std::string::npos);
  std::istringstream d(svg.substr(d0 + 4, svg.find('"', d0 + 4) - d0 - 4));
  std::string cmd;
  Vec2 pen(0, 0);
  bool found_arc = false;
  while (d >> cmd) {
    if (cmd == "M" || cmd == "L") {
      d >> pen.x() >> pen.y();
    } else if (cmd == "A") {
      double rx = 0, ry = 0, rot = 0;
      int large = 0, sweep = 0;
      Vec2 end;
      d >> rx >> ry >> rot >> large >> sweep >> end.x() >> end.y();
      EXPECT_EQ(rx, ry);
      const Vec2 c = svg_arc_centre(pen, end, rx, large != 0, sweep != 0);
      EXPECT_GT(c.x() - pen.x(), 0.9 * rx) << "arc centre on the wrong side";
      EXPECT_NEAR(c.y(), pen.y(), 0.5);
      found_arc = true;
      break;
    }
  }
  EXPECT_TRUE(found_arc);
}

TEST(Svg, GridTerrainAndDegenerateInputs) {
  const world::World w = grid_world();
  planning::PlanResult r = turning_plan();
  r.flight.mode = planning::AltitudeMode::kConstantClimb;
  const std::string svg = report::render_plan_svg(w, r, r.flight, {});
  EXPECT_EQ(count_of(svg, "<g"), count_of(svg, "</g>"));
  EXPECT_NE(svg.find("id=\"terrain\""), std::string::npos);
  EXPECT_NE(svg.find("terrain height (m)"), std::string::npos);
  EXPECT_EQ(svg.find("below flight altitude"), std::string::npos);

  // An empty world and a failed plan with NaNs still give a picture.
  planning::PlanResult failed;
  failed.start = Vec3(std::nan(""), 0, 0);
  failed.waypoints = {Vec3(std::nan(""), 1, 2), Vec3(3, 4, 5)};
  const std::string empty = report::render_plan_svg(world::World(), failed, planning::FlightConstraints{}, {});
  EXPECT_EQ(empty.rfind("<svg", 0), 0u);
  EXPECT_EQ(count_of(empty, "<g"), count_of(empty, "</g>"));
}
}  // namespace
