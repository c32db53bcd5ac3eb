// The cockpit's logic against the simulated vehicle in one process, frames through the codec
// both ways: the page's state follows the vehicle; a plan made for the page is uploaded and
// flown; the page's commands reach the vehicle; a pop-up dropped ahead of the aircraft is seen
// (points, beams and a decision with its sides come to the page); bad requests are refused
// naming the field.
#include <gtest/gtest.h>

#include <cmath>

#include "mavoid/fixtures/hand_made.hpp"
#include "mavoid/fixtures/live_flight.hpp"
#include "mavoid/ground/cockpit.hpp"
#include "mavoid/link/vehicle_link.hpp"
#include "mavoid/planning/constraints.hpp"
#include "mavoid/world/city.hpp"

namespace mavoid::ground {
namespace {

using geometry::ned_from;
using geometry::Vec2;
using geometry::Vec3;
using nlohmann::json;

struct Station {
  world::World field = fixtures::open_field(-1000, 3000);
  world::LocalFrame frame{world::GeoOrigin{47.397742, 8.545594, 488.0}};
  sim::Simulation sim{field, fixtures::north_mission(2500), fixtures::live_params(4), &field};
  std::optional<link::VehicleLink> vehicle;
  std::optional<Cockpit> cockpit;
  std::vector<json> events;
  double now_s = 0.0;

  Station() {
    EXPECT_EQ(sim.init(), "");
    vehicle.emplace(sim, frame, link::VehicleLinkParams{});
    CockpitParams params;
    params.planner.flight.turn_radius_m = 40.0;
    params.planner.flight.altitude_m = 40.0;
    params.planner.max_iterations = 20000;
    cockpit.emplace(field, frame, params);
    cockpit->on_event = [this](const json& e) { events.push_back(e); };
  }
  void run(double seconds) {
    const int steps = static_cast<int>(std::lround(seconds / 0.01));
    for (int i = 0; i < steps && sim.step(); ++i) {
      now_s += 0.01;
      vehicle->tick(now_s);
      cockpit->tick(now_s);
      link::FrameParser a, b;
      for (const auto& f : vehicle->outgoing()) a.feed_datagram(f.view(), [&](const link::Frame& fr) { cockpit->receive(fr, now_s); });
      vehicle->outgoing().clear();
      for (const auto& f : cockpit->outgoing()) b.feed_datagram(f.view(), [&](const link::Frame& fr) { vehicle->receive(fr, now_s); });
      cockpit->outgoing().clear();
    }
  }
  json ask(const json& body) { return cockpit->request(body, now_s); }
  std::vector<json> of(const std::string& type) const {
    std::vector<json> out;
    for (const json& e : events)
      if (e["type"] == type) out.push_back(e);
    return out;
  }
};

TEST(Cockpit, TheStateFollowsTheVehicleInTheLocalFrame) {
  Station s;
  json st = s.cockpit->state(0.0);
  EXPECT_TRUE(st["vehicle"].is_null());
  EXPECT_TRUE(st["link"]["lost"]);
  s.run(5.0);
  st = s.cockpit->state(s.now_s);
  EXPECT_FALSE(st["link"]["lost"]);
  ASSERT_FALSE(st["vehicle"].is_null());
  EXPECT_EQ(st["vehicle"]["mode"], "auto");
  EXPECT_TRUE(st["vehicle"]["mavoid"]);
  const Vec3 truth = s.sim.autopilot().estimate().position_ned_m;
  EXPECT_NEAR(st["vehicle"]["position"][0].get<double>(), truth.x(), 3.0);  // 10 Hz: a step or so behind
  EXPECT_NEAR(st["vehicle"]["position"][2].get<double>(), -truth.z(), 0.5);
  EXPECT_GE(s.cockpit->history()["track"].size(), 45u);
  // The link seen lost when nothing comes.
  EXPECT_TRUE(s.cockpit->state(s.now_s + 10.0)["link"]["lost"]);
}

TEST(Cockpit, APlanMadeForThePageIsUploadedAndFlown) {
  Station s;
  s.run(3.0);
  const json plan = s.ask({{"op", "plan"}, {"goal", {1800, 1500}}});
  ASSERT_TRUE(plan["ok"]) << plan.dump();
  ASSERT_GE(plan["waypoints"].size(), 2u);
  EXPECT_GE(plan["trajectory"].size(), plan["waypoints"].size());
  EXPECT_EQ(s.of("plan").size(), 1u);
  ASSERT_TRUE(s.ask({{"op", "upload"}})["ok"]);
  s.run(3.0);
  const auto missions = s.of("mission");
  ASSERT_EQ(missions.size(), 1u);
  EXPECT_TRUE(missions[0]["ok"]) << missions[0].dump();
  EXPECT_EQ(s.sim.autopilot().loaded_mission().size(), plan["waypoints"].size());
  s.run(150.0);
  const Vec3 at = s.sim.autopilot().estimate().position_ned_m;
  EXPECT_LT((at.head<2>() - Vec2(1800, 1500)).norm(), 200.0) << "it flew the plan to its goal and circles there";
  // Downloaded, the mission is the plan's waypoints after the start.
  ASSERT_TRUE(s.ask({{"op", "download"}})["ok"]);
  s.run(3.0);
  const json down = s.of("mission").back();
  ASSERT_TRUE(down.contains("downloaded"));
  EXPECT_EQ(down["downloaded"].size(), plan["waypoints"].size() - 1);
  EXPECT_NEAR(down["downloaded"].back()[0].get<double>(), plan["waypoints"].back()[0].get<double>(), 0.5);
}

TEST(Cockpit, ThePagesCommandsReachTheVehicle) {
  Station s;
  s.run(20.0);
  ASSERT_TRUE(s.ask({{"op", "loiter"}})["ok"]);
  s.run(1.5);
  EXPECT_EQ(s.sim.autopilot().status().mode, flight::FlightMode::kLoiter);
  EXPECT_EQ(s.cockpit->state(s.now_s)["vehicle"]["mode"], "loiter");
  ASSERT_TRUE(s.ask({{"op", "start"}})["ok"]);
  s.run(1.0);
  EXPECT_EQ(s.sim.autopilot().status().mode, flight::FlightMode::kAuto);
  ASSERT_TRUE(s.ask({{"op", "pause"}})["ok"]);
  s.run(1.0);
  EXPECT_TRUE(s.sim.autopilot().status().paused);
  ASSERT_TRUE(s.ask({{"op", "resume"}})["ok"]);
  s.run(1.0);
  ASSERT_TRUE(s.ask({{"op", "home"}})["ok"]);
  s.run(1.0);
  EXPECT_EQ(s.sim.autopilot().status().mode, flight::FlightMode::kReturn);
  const auto outcomes = s.of("command");
  ASSERT_EQ(outcomes.size(), 5u);
  for (const json& o : outcomes) EXPECT_TRUE(o["accepted"]) << o.dump();
}

TEST(Cockpit, APopUpDroppedAheadIsSeenAndAvoidedOnThePage) {
  Station s;
  s.run(5.0);
  const json r = s.ask({{"op", "popup"}, {"ahead_m", 250}, {"size_m", 20}, {"height_m", 90}});
  ASSERT_TRUE(r["ok"]) << r.dump();
  s.run(40.0);
  EXPECT_FALSE(s.sim.result().summary.collided);
  EXPECT_EQ(s.sim.result().summary.avoidances >= 1, true);
  const auto decisions = s.of("decision");
  ASSERT_FALSE(decisions.empty());
  EXPECT_EQ(decisions.front()["kind"], "avoid");
  EXPECT_EQ(decisions.front()["sides"].size(), decisions.front()["sides_weighed"].get<std::size_t>());
  EXPECT_FALSE(s.of("point").empty());
  EXPECT_FALSE(s.of("beam").empty());
  // A beam that hit ends near the tower.
  bool near_tower = false;
  for (const json& b : s.of("beam"))
    if (b["hit"] && (Vec2(b["to"][0], b["to"][1]) - Vec2(r["at"][0], r["at"][1])).norm() < 25.0) near_tower = true;
  EXPECT_TRUE(near_tower);
}

// On an uploaded plan, "ahead" is along the plan the vehicle flies, not along its course: in a
// turn the course points off the path (the pop-up then stood where the path turned onto it
// late, and under load the page's test once flew into it unseen).
TEST(Cockpit, APopUpDroppedAheadOnAnUploadedPlanStandsOnThePlan) {
  Station s;
  s.run(3.0);
  const json plan = s.ask({{"op", "plan"}, {"goal", {1800, 1500}}, {"via", {{900, 0}}}});
  ASSERT_TRUE(plan["ok"]) << plan.dump();
  ASSERT_TRUE(s.ask({{"op", "upload"}})["ok"]);
  std::vector<Vec2> legs;
  for (const json& w : plan["waypoints"]) legs.emplace_back(w[0].get<double>(), w[1].get<double>());
  // Mid-way along the first leg: 250 m on along it.
  s.run(17.0);
  const json mid = s.ask({{"op", "popup"}, {"ahead_m", 250}, {"size_m", 20}, {"height_m", 90}});
  ASSERT_TRUE(mid["ok"]) << mid.dump();
  const Vec2 mid_at(mid["at"][0].get<double>(), mid["at"][1].get<double>());
  const Vec2 mid_here = s.sim.autopilot().estimate().position_ned_m.head<2>();
  const geometry::Segment2 first{legs[0], legs[1]};
  const double along_here = geometry::closest_parameter(first, mid_here) * first.length();
  EXPECT_LT(geometry::distance(first, mid_at), 1e-6);
  EXPECT_NEAR(geometry::closest_parameter(first, mid_at) * first.length() - along_here, 250.0, 5.0);
  // Into the plan's second leg, or its turn onto it.
  s.run(23.0);
  const json r = s.ask({{"op", "popup"}, {"ahead_m", 250}, {"size_m", 20}, {"height_m", 90}});
  ASSERT_TRUE(r["ok"]) << r.dump();
  const Vec2 at(r["at"][0].get<double>(), r["at"][1].get<double>());
  double off_plan = 1e9;
  for (std::size_t i = 0; i + 1 < legs.size(); ++i)
    off_plan = std::min(off_plan, geometry::distance(geometry::Segment2{legs[i], legs[i + 1]}, at));
  EXPECT_LT(off_plan, 1e-6) << at.transpose();
  const Vec2 here = s.sim.autopilot().estimate().position_ned_m.head<2>();
  EXPECT_LE((at - here).norm(), 250.0 + 5.0);
  EXPECT_GE((at - here).norm(), 150.0);
  s.run(40.0);
  EXPECT_FALSE(s.sim.result().summary.collided);
}

TEST(TerrainView, PostsLieOnTheSurfaceAndStayWithinTheBudget) {
  const world::World w = fixtures::grid_world();
  for (const std::size_t budget : {2u, 7u, 33u, 257u}) {
    const json v = terrain_view(w, budget);
    ASSERT_EQ(v["type"], "grid");
    const std::size_t rows = v["rows"], cols = v["cols"];
    const double step = v["step_m"];
    EXPECT_LE(std::max(rows, cols), budget);
    EXPECT_GE(step, 50.0) << "never finer than the raster's 50 m posts";
    ASSERT_EQ(v["heights_m"].size(), rows * cols);
    // The posts reach the bounds' far sides to within one step.
    const geometry::Box2& area = w.bounds().horizontal;
    EXPECT_GT(v["north_min_m"].get<double>() + static_cast<double>(rows - 1) * step, area.max.x() - step - 1e-9);
    EXPECT_GT(v["east_min_m"].get<double>() + static_cast<double>(cols - 1) * step, area.max.y() - step - 1e-9);
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < cols; ++c) {
        const Vec2 at{v["north_min_m"].get<double>() + static_cast<double>(r) * step,
                      v["east_min_m"].get<double>() + static_cast<double>(c) * step};
        const double h = v["heights_m"][r * cols + c];
        EXPECT_NEAR(h, w.terrain().height_at(at), 0.006);
        EXPECT_GE(h, v["min_m"].get<double>() - 0.006);
        EXPECT_LE(h, v["max_m"].get<double>() + 0.006);
      }
  }
  EXPECT_EQ(terrain_view(fixtures::open_field(-100, 100))["type"], "none");
}

// A plan through waypoints clicked on the page: each one is on the path, in order, the path
// keeps the planner's rules through the joins, and it goes round the blocks between them.
TEST(Cockpit, APlanGoesThroughThePagesWaypointsInOrder) {
  world::CityParams cp;
  cp.blocks_per_side = 5;
  const world::World city = world::generate_city(cp);
  const world::LocalFrame frame{world::GeoOrigin{47.397742, 8.545594, 488.0}};
  CockpitParams params;
  params.planner.flight.turn_radius_m = 30.0;
  params.planner.flight.altitude_m = 30.0;
  params.planner.max_iterations = 20000;
  const double pitch = world::city_pitch_m(cp);
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    params.planner_seed = seed;
    Cockpit cockpit(city, frame, params);
    const std::vector<Vec2> via{{5 * pitch, 0}, {5 * pitch, 5 * pitch}, {0, 5 * pitch}};
    json ask{{"op", "plan"}, {"start", {0, 0}}, {"goal", {2.5 * pitch, 2.5 * pitch}}, {"altitude_m", 30}, {"via", json::array()}};
    for (const Vec2& p : via) ask["via"].push_back({p.x(), p.y()});
    // The goal is a street crossing in the middle: (2.5 pitch) is a block centre, so move it.
    ask["goal"] = {2 * pitch, 3 * pitch};
    const json r = cockpit.request(ask, 0.0);
    ASSERT_TRUE(r["ok"]) << "seed " << seed << ": " << r.dump();
    std::vector<Vec3> path;
    for (const json& p : r["waypoints"]) path.push_back(geometry::ned_from(p[0], p[1], p[2]));
    std::size_t next = 0;
    for (const Vec3& p : path)
      if (next < via.size() && (p.head<2>() - via[next]).norm() < 1e-6) ++next;
    EXPECT_EQ(next, via.size()) << "seed " << seed << ": every waypoint, in order";
    EXPECT_NEAR(path.back().x(), 2 * pitch, 1e-6);
    planning::FlightConstraints flight = params.planner.flight;
    flight.altitude_m = 30.0;
    EXPECT_FALSE(planning::PathRules(city, flight).check(path).has_value()) << "seed " << seed;
    EXPECT_EQ(cockpit.planned_path().size(), path.size());
    // One budget for all the legs: the link waits while the planner runs.
    EXPECT_LE(r["iterations"].get<std::size_t>(), params.planner.max_iterations) << "seed " << seed;
  }
  // A budget too small for the legs: refused naming the leg it ran out on, nothing planned.
  params.planner.max_iterations = 40;
  Cockpit poor(city, frame, params);
  const json r = poor.request({{"op", "plan"}, {"start", {0, 0}}, {"goal", {5 * pitch, 5 * pitch}}, {"altitude_m", 30},
                               {"via", {{5 * pitch, 0}, {0, 5 * pitch}}}},
                              0.0);
  EXPECT_FALSE(r["ok"]) << r.dump();
  EXPECT_NE(r["error"].get<std::string>().find("leg "), std::string::npos) << r.dump();
  EXPECT_TRUE(poor.planned_path().empty());
}

TEST(Cockpit, BadRequestsAreRefusedNamingTheField) {
  Station s;
  s.run(2.0);
  for (const auto& [body, expect] : std::vector<std::pair<json, std::string>>{
           {json::array({1, 2}), "'op'"},
           {{{"op", "fly"}}, "'op' fly"},
           {{{"op", "plan"}}, "'goal' is missing"},
           {{{"op", "plan"}, {"goal", {1e9, 0}}}, "outside the map"},
           {{{"op", "plan"}, {"goal", "north"}}, "'goal' must be"},
           {{{"op", "plan"}, {"goal", {100, 100}}, {"speed", 3}}, "'speed' is not a field"},
           {{{"op", "plan"}, {"goal", {100, 100}}, {"via", 3}}, "'via' must be a list of at most 50"},
           {{{"op", "plan"}, {"goal", {100, 100}}, {"via", {{10, 10}, {1e9, 0}}}}, "'via[1]' [1000000000, 0] is outside the map"},
           {{{"op", "plan"}, {"goal", {100, 100}}, {"via", {{10, 10}, "x"}}}, "'via[1]' must be [north, east]"},
           {{{"op", "plan"}, {"goal", {100, 100}}, {"via", json(std::vector<std::vector<int>>(51, {10, 10}))}}, "at most 50"},
           {{{"op", "popup"}, {"ahead_m", -5}}, "'ahead_m' must be a number in [20, 2000]"},
           {{{"op", "popup"}, {"ahead_m", 100}, {"at", {10, 10}}}, "one of 'at'"},
           {{{"op", "popup"}, {"ahead_m", 100}, {"height_m", std::nan("")}}, "'height_m'"},
           {{{"op", "upload"}}, "no plan"},
           {{{"op", "start"}, {"now", true}}, "'now' is not a field"}}) {
    const json r = s.ask(body);
    EXPECT_FALSE(r["ok"]) << body.dump();
    EXPECT_NE(r["error"].get<std::string>().find(expect), std::string::npos) << body.dump() << " -> " << r.dump();
  }
}

}  // namespace
}  // namespace mavoid::ground
