// The pictures of a flight (flight_pictures.hpp): the ground track and the altitude profile,
// drawn from flights made by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mavoid/fixtures/text.hpp"
#include "mavoid/fixtures/hand_made.hpp"
#include "mavoid/report/flight_pictures.hpp"
#include "mavoid/world/city.hpp"

namespace {

using namespace mavoid;
using fixtures::contains;
using fixtures::count_of;
using fixtures::hand_flight;
using fixtures::sample;
using geometry::deg_to_rad;
using geometry::Vec2;
using geometry::Vec3;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The text round the first occurrence of what, for failure messages.
std::string around(const std::string& text, const std::string& what) {
  const std::size_t at = text.find(what);
  if (at == std::string::npos) return {};
  const std::size_t from = at > 200 ? at - 200 : 0;
  return text.substr(from, 400);
}

// ------------------------------------------------------------------------------ pictures

bool looks_like_svg(const std::string& s) {
  return (s.rfind("<svg", 0) == 0 || s.rfind("<?xml", 0) == 0) && contains(s, "</svg>");
}

world::World small_city() {
  world::CityParams p;
  p.blocks_per_side = 5;
  return world::generate_city(p);
}

const std::vector<Vec3> kSquare{geometry::ned_from(0, 0, 50), geometry::ned_from(400, 0, 50), geometry::ned_from(400, 400, 50)};

TEST(Pictures, GroundTrack) {
  const world::World w = small_city();
  report::GroundTrackOptions opt;
  opt.title = "hand flight";
  opt.flight_altitude_m = 50.0;
  opt.clearance_m = 5.0;
  io::FlightInfo info;
  info.model = "6dof";
  info.wind_steady_ned_mps = Vec3(0, 3.9, 0);
  opt.info = info;
  const std::string ok = report::render_ground_track_svg(w, hand_flight(false), kSquare, opt);
  EXPECT_TRUE(looks_like_svg(ok));
  EXPECT_TRUE(contains(ok, "<polyline id=\"track\""));
  EXPECT_TRUE(contains(ok, "id=\"planned-legs\""));
  EXPECT_TRUE(contains(ok, "id=\"planned-trajectory\""));
  EXPECT_TRUE(contains(ok, " A "));  // the corner drawn as an SVG arc
  EXPECT_TRUE(contains(ok, "id=\"min-clearance\""));
  EXPECT_TRUE(contains(ok, "id=\"wind-arrow\""));
  EXPECT_TRUE(contains(ok, "id=\"buildings\""));
  EXPECT_TRUE(contains(ok, "id=\"scale-bar\""));
  EXPECT_TRUE(contains(ok, "id=\"north-arrow\""));
  EXPECT_TRUE(contains(ok, "id=\"legend\""));
  EXPECT_FALSE(contains(ok, "id=\"collision\""));

  const std::string hit = report::render_ground_track_svg(w, hand_flight(true), kSquare, opt);
  EXPECT_TRUE(looks_like_svg(hit));
  EXPECT_TRUE(contains(hit, "id=\"collision\""));
  EXPECT_TRUE(contains(hit, "building 12"));

  // No wind anywhere: no arrow.
  sim::FlightResult calm = hand_flight(false);
  for (sim::TelemetrySample& s : calm.telemetry) s.wind_ned_mps = Vec3::Zero();
  EXPECT_FALSE(contains(report::render_ground_track_svg(w, calm, kSquare, {}), "id=\"wind-arrow\""));
}

TEST(Pictures, TheArcTurnsTheWayTheAircraftTurns) {
  // A right turn (north, then east) is clockwise on a north-up map: SVG sweep-flag 1.
  const world::World w = small_city();
  sim::FlightResult r;
  r.planned_trajectory = planning::flown_path(kSquare, 50.0, 1.0);
  const std::string svg = report::render_ground_track_svg(w, r, kSquare, {});
  const std::size_t at = svg.find(" A ");
  ASSERT_NE(at, std::string::npos);
  std::istringstream in(svg.substr(at + 3));
  double rx = 0, ry = 0, rot = 0;
  int large = -1, sweep = -1;
  in >> rx >> ry >> rot >> large >> sweep;
  EXPECT_EQ(sweep, 1);
  // And a left turn counter-clockwise.
  const std::vector<Vec3> left{geometry::ned_from(0, 400, 50), geometry::ned_from(400, 400, 50), geometry::ned_from(400, 0, 50)};
  r.planned_trajectory = planning::flown_path(left, 50.0, 1.0);
  const std::string svg2 = report::render_ground_track_svg(w, r, left, {});
  std::istringstream in2(svg2.substr(svg2.find(" A ") + 3));
  in2 >> rx >> ry >> rot >> large >> sweep;
  EXPECT_EQ(sweep, 0);
}

TEST(Pictures, AltitudeProfile) {
  const world::World w = small_city();
  report::AltitudeProfileOptions opt;
  opt.title = "hand flight";
  const std::string ok = report::render_altitude_profile_svg(w, hand_flight(false), kSquare, opt);
  EXPECT_TRUE(looks_like_svg(ok));
  EXPECT_TRUE(contains(ok, "<polyline id=\"altitude\""));
  EXPECT_TRUE(contains(ok, "id=\"altitude-cmd\""));
  EXPECT_TRUE(contains(ok, "id=\"terrain\""));
  EXPECT_TRUE(contains(ok, "id=\"axes\""));
  EXPECT_TRUE(contains(ok, "id=\"legend\""));
  EXPECT_TRUE(contains(ok, "id=\"waypoint-switches\""));
  EXPECT_TRUE(contains(ok, "distance along the ground track (m)"));
  EXPECT_FALSE(contains(ok, "id=\"collision\""));
  const std::string hit = report::render_altitude_profile_svg(w, hand_flight(true), kSquare, opt);
  EXPECT_TRUE(contains(hit, "id=\"collision\""));

  // A track straight over a building shows its roof.
  const world::Building& b = w.buildings().front();
  const Vec2 c = b.footprint.centroid();
  sim::FlightResult over;
  for (int i = 0; i <= 100; ++i) over.telemetry.push_back(sample(0.1 * i, c.x() - 50.0 + i, c.y(), b.top_alt_m + 20.0));
  const std::string roofs = report::render_altitude_profile_svg(w, over, {}, opt);
  EXPECT_TRUE(contains(roofs, "id=\"roofs\""));
  EXPECT_TRUE(contains(roofs, b.id));
}

TEST(Pictures, NeverThrowAndWriteNoNonFiniteText) {
  const world::World w = small_city();
  // Empty result, empty world.
  const world::World empty;
  for (const world::World* which : {&w, &empty}) {
    const world::World& ww = *which;
    const std::string a = report::render_ground_track_svg(ww, sim::FlightResult{}, {}, {});
    const std::string b = report::render_altitude_profile_svg(ww, sim::FlightResult{}, {}, {});
    EXPECT_TRUE(looks_like_svg(a));
    EXPECT_TRUE(looks_like_svg(b));
    EXPECT_FALSE(contains(a, "id=\"collision\""));
    EXPECT_FALSE(contains(a, "nan") || contains(a, "inf")) << a;
    EXPECT_FALSE(contains(b, "nan") || contains(b, "inf")) << b;
  }
  // NaN everywhere.
  sim::FlightResult r = hand_flight(true);
  for (std::size_t i = 0; i < r.telemetry.size(); i += 7) {
    r.telemetry[i].position_ned_m.x() = kNaN;
    r.telemetry[i].altitude_cmd_m = kNaN;
    r.telemetry[i].terrain_height_m = std::numeric_limits<double>::infinity();
  }
  r.telemetry[3].position_ned_m.z() = kNaN;
  r.telemetry[4].t_s = kNaN;
  r.summary.min_clearance_m = kNaN;
  r.summary.distance_flown_m = std::numeric_limits<double>::infinity();
  r.summary.collision->t_s = kNaN;
  r.planned_trajectory.front().segment.a.x() = kNaN;
  r.events[1].t_s = kNaN;
  std::vector<Vec3> wp = kSquare;
  wp[1].x() = kNaN;
  report::GroundTrackOptions g;
  g.flight_altitude_m = kNaN;
  g.clearance_m = kNaN;
  io::FlightInfo info;
  info.airspeed_mps = kNaN;
  info.wind_steady_ned_mps = Vec3(kNaN, 1, 0);
  info.dt_s = kNaN;
  g.info = info;
  report::AltitudeProfileOptions p;
  p.info = info;
  p.width_px = kNaN;
  const std::string a = report::render_ground_track_svg(w, r, wp, g);
  const std::string b = report::render_altitude_profile_svg(w, r, wp, p);
  EXPECT_TRUE(looks_like_svg(a));
  EXPECT_TRUE(looks_like_svg(b));
  EXPECT_TRUE(contains(a, "id=\"track\""));
  EXPECT_TRUE(contains(a, "id=\"collision\""));
  EXPECT_FALSE(contains(a, "nan")) << around(a, "nan");
  EXPECT_FALSE(contains(a, "inf")) << around(a, "inf");
  EXPECT_FALSE(contains(b, "nan")) << around(b, "nan");
  EXPECT_FALSE(contains(b, "inf")) << around(b, "inf");
}

TEST(Pictures, LongTracksAreDecimated) {
  const world::World w = small_city();
  sim::FlightResult r;
  for (int i = 0; i < 60000; ++i) r.telemetry.push_back(sample(0.01 * i, 0.013 * i, 100.0 + 50.0 * std::sin(0.001 * i), 50.0));
  const std::string a = report::render_ground_track_svg(w, r, {}, {});
  const std::size_t track = a.find("<polyline id=\"track\"");
  ASSERT_NE(track, std::string::npos);
  const std::size_t start = a.find("points=\"", track) + 8;
  const std::string pts = a.substr(start, a.find('"', start) - start);
  EXPECT_GT(pts.size(), 1000u);
  EXPECT_LE(static_cast<std::size_t>(std::count(pts.begin(), pts.end(), ' ')), 5001u);
  EXPECT_LT(report::render_altitude_profile_svg(w, r, {}, {}).size(), 600000u);
}

// ------------------------------------------------------------------------------ reactive pictures

// The points of the first polyline of this class.
std::size_t polyline_points(const std::string& svg, const std::string& cls) {
  const std::size_t at = svg.find("class=\"" + cls + "\" points=\"");
  if (at == std::string::npos) return 0;
  const std::size_t start = svg.find("points=\"", at) + 8;
  const std::string pts = svg.substr(start, svg.find('"', start) - start);
  return pts.empty() ? 0 : static_cast<std::size_t>(std::count(pts.begin(), pts.end(), ' ')) + 1;
}

// The number written after the first key at or after from (NaN when there is none).
double number_after(const std::string& svg, const std::string& key, std::size_t from = 0) {
  const std::size_t at = svg.find(key, from);
  if (at == std::string::npos) return kNaN;
  return std::stod(svg.substr(at + key.size()));
}

// Where the track starts on the page: the same when the map shows the same part of the world.
std::string map_placement(const std::string& svg) {
  const std::size_t at = svg.find("<circle id=\"track-start\"");
  return at == std::string::npos ? std::string() : svg.substr(at, svg.find(" r=", at) - at);
}

sim::LaserRecord shot(double t, Vec2 from, Vec2 to, bool hit, flight::ReturnKind seen) {
  sim::LaserRecord l;
  l.t_s = t;
  l.origin_ned_m = geometry::ned_from(from.x(), from.y(), 50.0);
  l.end_ned_m = geometry::ned_from(to.x(), to.y(), 45.0);
  l.hit = hit;
  l.seen_as = seen;
  return l;
}

reactive::AvoidanceSide side_of(std::uint32_t point, int side, Vec2 apex, Vec2 end, bool crossed, bool trackable) {
  reactive::AvoidanceSide s;
  s.apex = apex;
  s.end = end;
  s.point = point;
  s.side = side;
  s.crossed = crossed;
  s.trackable = trackable;
  s.track_point = apex + 0.6 * (end - apex);
  s.cost_m = (s.track_point - apex).norm();
  return s;
}

// The hand flight with a pop-up at (200, 0) on the first leg: seen by the laser, avoided to the
// right from t = 6 s (samples 60..100 avoiding), resumed at t = 10 s.
sim::FlightResult reactive_hand_flight() {
  sim::FlightResult r = hand_flight(false);
  for (int i = 60; i <= 100; ++i) {
    sim::TelemetrySample& s = r.telemetry[static_cast<std::size_t>(i)];
    s.position_ned_m.y() += 35.0 * std::sin(geometry::kPi * (i - 60) / 40.0);
    s.avoiding = true;
  }
  using flight::ReturnKind;
  const Vec2 a(120, 0);
  // Three returns from the pop-up's south face, two from mapped buildings, two from below
  // the flight, two misses (one of them a long beam far out of the world) and a dropout.
  r.laser.push_back(shot(5.0, a, Vec2(190, -5), true, ReturnKind::kObstacle));
  r.laser.push_back(shot(5.3, a, Vec2(190, 0), true, ReturnKind::kObstacle));
  r.laser.push_back(shot(5.6, a, Vec2(190, 6), true, ReturnKind::kObstacle));
  r.laser.push_back(shot(5.9, a, Vec2(150, 60), true, ReturnKind::kKnown));
  r.laser.push_back(shot(6.2, a, Vec2(160, -60), true, ReturnKind::kKnown));
  r.laser.push_back(shot(6.5, a, Vec2(170, 20), true, ReturnKind::kBelow));
  r.laser.push_back(shot(6.8, a, Vec2(175, -20), true, ReturnKind::kBelow));
  r.laser.push_back(shot(7.1, a, Vec2(320, 0), false, ReturnKind::kMiss));
  r.laser.push_back(shot(7.4, a, Vec2(3000, 2500), false, ReturnKind::kMiss));
  sim::LaserRecord drop = shot(7.7, a, Vec2(400, 30), false, ReturnKind::kMiss);
  drop.dropout = true;
  r.laser.push_back(drop);

  sim::DecisionRecord avoid;
  avoid.decision.kind = flight::ReactiveDecision::Kind::kAvoid;
  avoid.decision.t_s = 6.0;
  avoid.decision.position_ne_m = Vec2(144, 0);
  avoid.decision.points_considered = 3;
  avoid.points = {Vec2(190, -5), Vec2(190, 0), Vec2(190, 6)};
  const Vec2 apex(100, 0);
  avoid.sides = {side_of(0, -1, apex + Vec2(0, -5), Vec2(190, -32.5), false, true),   // weighed
                 side_of(0, +1, apex + Vec2(0, -5), Vec2(190, 22.5), true, false),    // crossed
                 side_of(1, -1, apex, Vec2(190, -27.5), true, false),                 // crossed
                 side_of(2, -1, apex + Vec2(0, 6), Vec2(190, -21.5), false, false),   // too late
                 side_of(2, +1, apex + Vec2(0, 6), Vec2(190, 33.5), false, true)};    // flown
  avoid.decision.has_side = true;
  avoid.decision.side = avoid.sides.back();
  r.decisions.push_back(avoid);
  sim::DecisionRecord resume;
  resume.decision.kind = flight::ReactiveDecision::Kind::kResume;
  resume.decision.t_s = 10.0;
  resume.decision.position_ne_m = Vec2(240, 0);
  r.decisions.push_back(resume);
  return r;
}

sim::PopupBox popup_at(Vec2 c, double wn, double we, double h) {
  sim::PopupBox p;
  p.center_ne_m = c;
  p.width_n_m = wn;
  p.width_e_m = we;
  p.height_m = h;
  return p;
}

TEST(Pictures, GroundTrackShowsWhyTheAircraftTurned) {
  const world::World w = small_city();
  const sim::FlightResult r = reactive_hand_flight();
  report::GroundTrackOptions opt;
  opt.popups = {popup_at(Vec2(200, 0), 20, 20, 60)};
  const std::string svg = report::render_ground_track_svg(w, r, kSquare, opt);
  ASSERT_TRUE(looks_like_svg(svg));

  // The pop-up, over the map's buildings, named and in the legend.
  EXPECT_EQ(count_of(svg, "class=\"popup\""), 1u);
  EXPECT_GT(svg.find("id=\"popups\""), svg.find("id=\"buildings\""));
  EXPECT_TRUE(contains(svg, "popup 1: pop-up (not on the map), 20.0 x 20.0 m, roof 60.0 m"));
  EXPECT_TRUE(contains(svg, ">pop-up (not on the map)</text>"));

  // Every beam (the dropout dashed), a dot per return by kind, none for misses and the dropout.
  EXPECT_EQ(count_of(svg, "class=\"laser-beam"), 10u);
  EXPECT_EQ(count_of(svg, "class=\"laser-beam dropout\""), 1u);
  EXPECT_EQ(count_of(svg, "class=\"laser-hit obstacle\""), 3u);
  EXPECT_EQ(count_of(svg, "class=\"laser-hit known\""), 2u);
  EXPECT_EQ(count_of(svg, "class=\"laser-hit below\""), 2u);
  EXPECT_EQ(count_of(svg, "class=\"laser-hit "), 7u);
  EXPECT_TRUE(contains(svg, ">return: new obstacle (3)</text>"));
  EXPECT_TRUE(contains(svg, ">return: on the map</text>"));
  EXPECT_TRUE(contains(svg, ">return: below flight</text>"));
  EXPECT_TRUE(contains(svg, ">laser beam</text>"));

  // The sides weighed, each once, the flown one bold with its r, and the two decisions labelled.
  EXPECT_EQ(count_of(svg, "class=\"avoid-side\""), 1u);
  EXPECT_EQ(count_of(svg, "class=\"avoid-side crossed\""), 2u);
  EXPECT_EQ(count_of(svg, "class=\"avoid-side untrackable\""), 1u);
  EXPECT_EQ(count_of(svg, "class=\"avoid-side chosen\""), 1u);
  EXPECT_EQ(count_of(svg, "class=\"avoid-side"), 5u);
  EXPECT_EQ(count_of(svg, "class=\"track-point\""), 1u);
  EXPECT_EQ(count_of(svg, "class=\"decision avoid\""), 1u);
  EXPECT_EQ(count_of(svg, "class=\"decision resume\""), 1u);
  EXPECT_EQ(count_of(svg, "class=\"decision "), 2u);
  EXPECT_TRUE(contains(svg, ">avoid 6.0 s</text>"));
  EXPECT_TRUE(contains(svg, ">resume 10.0 s</text>"));
  // The flown side's r is where the record says, measured from the pop-up's west edge (east -10 m).
  const reactive::AvoidanceSide& flown = r.decisions[0].decision.side;
  const double cx = number_after(svg, "class=\"track-point\" cx=\"");
  const std::size_t rect = svg.find("class=\"popup\" x=\"");
  ASSERT_NE(rect, std::string::npos);
  const double popup_x = number_after(svg, "x=\"", rect);
  const double scale = number_after(svg, "width=\"", rect) / 20.0;  // px per metre
  EXPECT_NEAR(cx - popup_x, (flown.track_point.y() + 10.0) * scale, 0.2);

  // The stretch flown while avoiding, drawn over the track from the sample before it.
  EXPECT_EQ(count_of(svg, "class=\"track-avoiding\""), 1u);
  EXPECT_EQ(polyline_points(svg, "track-avoiding"), 42u);
  EXPECT_GT(svg.find("class=\"track-avoiding\""), svg.find("id=\"track\""));
  EXPECT_TRUE(contains(svg, ">flown while avoiding</text>"));
  EXPECT_FALSE(contains(svg, "nan"));

  // The 3.9 km beam does not widen the map; the pop-up does when it stands outside the world.
  sim::FlightResult no_laser = r;
  no_laser.laser.clear();
  EXPECT_EQ(map_placement(svg), map_placement(report::render_ground_track_svg(w, no_laser, kSquare, opt)));
  const std::string plain = report::render_ground_track_svg(w, hand_flight(false), kSquare, {});
  ASSERT_FALSE(map_placement(plain).empty());
  report::GroundTrackOptions far = opt;
  far.popups.push_back(popup_at(Vec2(1500, 1500), 30, 30, 40));
  const std::string wide = report::render_ground_track_svg(w, r, kSquare, far);
  EXPECT_NE(map_placement(wide), map_placement(plain));
  EXPECT_EQ(count_of(wide, "class=\"popup\""), 2u);
  // Nor when the world has no bounds to clip to: the map is the track's.
  const world::World empty;
  EXPECT_EQ(map_placement(report::render_ground_track_svg(empty, r, kSquare, {})),
            map_placement(report::render_ground_track_svg(empty, no_laser, kSquare, {})));

  // Nothing of it without the record: no pop-ups, shots, sides, decisions or avoiding.
  for (const std::string& none : {plain, report::render_ground_track_svg(empty, sim::FlightResult{}, {}, {})}) {
    for (const char* what : {"class=\"popup\"", "laser-beam", "laser-hit", "avoid-side", "class=\"decision", "track-point",
                             "track-avoiding", "id=\"popups\"", "id=\"decisions\"", "pop-up", "return:", "laser beam",
                             "flown while avoiding"})
      EXPECT_FALSE(contains(none, what)) << what;
  }
}

TEST(Pictures, DecisionLabelsDoNotOverprintEachOther) {
  const world::World w = small_city();
  sim::FlightResult r = hand_flight(false);
  // Three decisions a metre apart and one far away: two labels.
  for (const double north : {100.0, 101.0, 102.0, 300.0}) {
    sim::DecisionRecord d;
    d.decision.kind = flight::ReactiveDecision::Kind::kSwitch;
    d.decision.t_s = north / 10.0;
    d.decision.position_ne_m = Vec2(north, 0);
    r.decisions.push_back(d);
  }
  const std::string svg = report::render_ground_track_svg(w, r, kSquare);
  EXPECT_EQ(count_of(svg, "class=\"decision switch\""), 4u);
  EXPECT_EQ(count_of(svg, "decision-label"), 2u);
  EXPECT_TRUE(contains(svg, ">switch 10.0 s</text>"));
  EXPECT_TRUE(contains(svg, ">switch 30.0 s</text>"));
}

TEST(Pictures, ManyDecisionsAndShotsStayLegible) {
  const world::World w = small_city();
  sim::FlightResult r = hand_flight(false);
  // 25 decisions with three sides each: all 25 flown sides, the others for the first six only.
  for (int k = 0; k < 25; ++k) {
    sim::DecisionRecord d;
    d.decision.kind = k == 0 ? flight::ReactiveDecision::Kind::kAvoid : flight::ReactiveDecision::Kind::kSwitch;
    d.decision.t_s = 1.0 + 0.5 * k;
    d.decision.position_ne_m = Vec2(60.0 * k, 0);  // far enough apart that their labels do not overlap
    const Vec2 apex(60.0 * k, 0);
    d.sides = {side_of(0, -1, apex, apex + Vec2(90, -27.5), true, false), side_of(0, +1, apex, apex + Vec2(90, 27.5), false, false),
               side_of(1, +1, apex, apex + Vec2(90, 30), false, true)};
    d.decision.has_side = true;
    d.decision.side = d.sides.back();
    r.decisions.push_back(d);
  }
  // 1000 shots, every other one an obstacle return, the rest returns from the map.
  for (int i = 0; i < 1000; ++i)
    r.laser.push_back(shot(0.03 * i, Vec2(0.3 * i, 0), Vec2(0.3 * i + 100, 10.0 * std::sin(i)), true,
                           i % 2 == 0 ? flight::ReturnKind::kObstacle : flight::ReturnKind::kKnown));
  report::GroundTrackOptions opt;
  opt.max_laser_beams = 100;
  const std::string svg = report::render_ground_track_svg(w, r, kSquare, opt);
  EXPECT_EQ(count_of(svg, "class=\"avoid-side chosen\""), 25u);
  EXPECT_EQ(count_of(svg, "class=\"avoid-side crossed\""), 6u);
  EXPECT_EQ(count_of(svg, "class=\"avoid-side untrackable\""), 6u);
  EXPECT_EQ(count_of(svg, "class=\"track-point\""), 25u);
  EXPECT_EQ(count_of(svg, "class=\"decision switch\""), 24u);
  EXPECT_EQ(count_of(svg, "decision-label"), 6u);
  EXPECT_TRUE(contains(svg, ">switch 3.5 s</text>"));
  EXPECT_FALSE(contains(svg, ">switch 4.0 s</text>"));
  // Beams every tenth shot; every obstacle return, the map's returns only with their beams.
  EXPECT_EQ(count_of(svg, "class=\"laser-beam\""), 100u);
  EXPECT_EQ(count_of(svg, "class=\"laser-hit obstacle\""), 500u);
  EXPECT_EQ(count_of(svg, "class=\"laser-hit known\""), 0u);  // the tenth shots are all even
  // Non-finite records are left out, and write no "nan".
  r.laser[0].end_ned_m.x() = kNaN;
  r.laser[10].origin_ned_m.y() = std::numeric_limits<double>::infinity();
  r.decisions[0].decision.position_ne_m.x() = kNaN;
  r.decisions[1].decision.side.track_point.y() = kNaN;
  r.decisions[2].sides[0].end.x() = kNaN;
  r.decisions[3].decision.course_rad = kNaN;
  r.decisions[4].decision.t_s = kNaN;
  opt.popups = {popup_at(Vec2(kNaN, 0), 20, 20, 60), popup_at(Vec2(50, 50), -3, 20, 60)};
  const std::string bad = report::render_ground_track_svg(w, r, kSquare, opt);
  EXPECT_TRUE(looks_like_svg(bad));
  EXPECT_FALSE(contains(bad, "nan")) << around(bad, "nan");
  EXPECT_FALSE(contains(bad, "inf")) << around(bad, "inf");
  EXPECT_EQ(count_of(bad, "class=\"popup\""), 0u);
  EXPECT_EQ(count_of(bad, "class=\"laser-beam\""), 98u);
  EXPECT_EQ(count_of(bad, "class=\"laser-hit obstacle\""), 499u);
  EXPECT_EQ(count_of(bad, "class=\"decision "), 24u);
  EXPECT_EQ(count_of(bad, "class=\"track-point\""), 24u);
  EXPECT_EQ(count_of(bad, "class=\"avoid-side crossed\""), 5u);
}

TEST(Pictures, AltitudeProfileShowsPopUpsAndAvoiding) {
  const world::World empty;  // flat ground at 0
  sim::FlightResult r;
  for (int i = 0; i <= 100; ++i) {
    sim::TelemetrySample s = sample(0.1 * i, 2.0 * i, 0.0, 80.0);
    s.avoiding = i >= 30 && i <= 70;
    r.telemetry.push_back(s);
  }
  report::AltitudeProfileOptions opt;
  opt.popups = {popup_at(Vec2(100, 0), 20, 20, 60), popup_at(Vec2(100, 300), 20, 20, 90)};  // one under the track
  const std::string svg = report::render_altitude_profile_svg(empty, r, {}, opt);
  EXPECT_TRUE(looks_like_svg(svg));
  EXPECT_EQ(count_of(svg, "class=\"popup-roof\""), 1u);
  EXPECT_TRUE(contains(svg, "popup 1: pop-up, roof 60.0 m"));
  EXPECT_FALSE(contains(svg, "popup 2"));
  EXPECT_TRUE(contains(svg, ">pop-up under the track</text>"));
  EXPECT_FALSE(contains(svg, ">building under the track</text>"));
  EXPECT_EQ(count_of(svg, "class=\"avoiding\""), 1u);
  EXPECT_TRUE(contains(svg, ">flown while avoiding</text>"));
  // The pop-up's block spans the samples inside it: north 90..110 m, x from 89 to 111 m.
  const std::size_t at = svg.find("class=\"popup-roof\" x=\"");
  ASSERT_NE(at, std::string::npos);
  const double x = number_after(svg, "x=\"", at);
  const double width = number_after(svg, "width=\"", at);
  const std::size_t shade = svg.find("class=\"avoiding\" x=\"");
  ASSERT_NE(shade, std::string::npos);
  const double sx = number_after(svg, "x=\"", shade);
  const double sw = number_after(svg, "width=\"", shade);
  // Both in the plot's pixels, 200 m long: the shade spans 59..141 m, the roof 89..111 m.
  EXPECT_NEAR(width / sw, 22.0 / 82.0, 0.01);
  EXPECT_NEAR((x - sx) / sw, 30.0 / 82.0, 0.01);

  // None of it without pop-ups and avoiding.
  for (sim::TelemetrySample& s : r.telemetry) s.avoiding = false;
  const std::string plain = report::render_altitude_profile_svg(empty, r, {}, {});
  EXPECT_FALSE(contains(plain, "popup-roof"));
  EXPECT_FALSE(contains(plain, "class=\"avoiding\""));
  EXPECT_FALSE(contains(plain, "pop-up"));
  EXPECT_FALSE(contains(plain, "flown while avoiding"));
}

}  // namespace
