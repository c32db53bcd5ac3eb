// The ground station's side against the simulated vehicle, in one process, frames through the
// codec both ways and a channel that can lose them: the vehicle is found and followed, the link
// is seen lost when it goes quiet and back when it speaks; a mission goes up and comes down;
// commands come back with their results, or none after the retries, and a retried command is
// not run twice; the dialect's commands wait for the vehicle to announce it.
#include <gtest/gtest.h>

#include <random>

#include "link_test_support.hpp"
#include "mavoid/fixtures/live_flight.hpp"
#include "mavoid/link/ground_link.hpp"
#include "mavoid/link/mav_enums.hpp"
#include "mavoid/link/vehicle_link.hpp"

namespace mavoid::link {
namespace {

using geometry::ned_from;
using geometry::Vec2;
using geometry::Vec3;

struct Pair {
  world::World field = fixtures::open_field(-800, 2500);
  world::LocalFrame frame{world::GeoOrigin{47.397742, 8.545594, 488.0}};
  sim::Simulation sim{field, fixtures::north_mission(2000), fixtures::live_params(9)};
  std::optional<VehicleLink> vehicle;
  GroundLink ground;
  double now_s = 0.0;
  double loss_to_ground = 0.0, loss_to_vehicle = 0.0;
  bool vehicle_silent = false;
  std::mt19937_64 rng{1};
  std::vector<Message> heard_by_ground;

  Pair() {
    EXPECT_EQ(sim.init(), "");
    vehicle.emplace(sim, frame, VehicleLinkParams{});
    ground.on_message = [this](const Message& m) { heard_by_ground.push_back(m); };
  }
  void carry(std::vector<EncodedFrame>& frames, double loss, const std::function<void(const Frame&)>& to) {
    std::uniform_real_distribution<double> u(0, 1);
    FrameParser parser;
    for (const EncodedFrame& f : frames) {
      if (u(rng) < loss) continue;
      parser.feed_datagram(f.view(), to);
    }
    frames.clear();
  }
  void run(double seconds) {
    const int steps = static_cast<int>(std::lround(seconds / 0.01));
    for (int i = 0; i < steps; ++i) {
      sim.step();
      now_s += 0.01;
      vehicle->tick(now_s);
      ground.tick(now_s);
      if (vehicle_silent) vehicle->outgoing().clear();
      carry(vehicle->outgoing(), loss_to_ground, [&](const Frame& f) { ground.receive(f, now_s); });
      carry(ground.outgoing(), loss_to_vehicle, [&](const Frame& f) { vehicle->receive(f, now_s); });
    }
  }
};

TEST(GroundLink, FindsTheVehicleFollowsItAndSeesTheLinkLostAndBack) {
  Pair p;
  EXPECT_TRUE(p.ground.link_lost(0.0));
  EXPECT_FALSE(p.ground.link_age_s(0.0).has_value());
  p.run(3.0);
  ASSERT_TRUE(p.ground.vehicle().id.has_value());
  EXPECT_EQ(p.ground.vehicle().id->system_id, 1);
  EXPECT_FALSE(p.ground.link_lost(p.now_s));
  EXPECT_LT(*p.ground.link_age_s(p.now_s), 0.2);
  ASSERT_TRUE(p.ground.vehicle().position.has_value());
  ASSERT_TRUE(p.ground.vehicle().mavoid.has_value());
  EXPECT_EQ(p.ground.vehicle().heartbeat->type, mav::kTypeFixedWing);
  // The vehicle heard the ground station's heartbeat.
  ASSERT_TRUE(p.vehicle->ground().has_value());
  EXPECT_EQ(p.vehicle->ground()->system_id, 255);

  p.vehicle_silent = true;
  p.run(4.0);
  EXPECT_TRUE(p.ground.link_lost(p.now_s));
  EXPECT_GT(*p.ground.link_age_s(p.now_s), 3.5);
  p.vehicle_silent = false;
  p.run(1.5);
  EXPECT_FALSE(p.ground.link_lost(p.now_s));
}

TEST(GroundLink, AMissionGoesUpAndComesDownOverALossyLink) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Pair p;
    p.rng.seed(seed);
    p.run(2.0);
    p.loss_to_ground = p.loss_to_vehicle = 0.1;
    const auto items = items_at(p.frame, {ned_from(500, 300, 40), ned_from(900, 600, 45), ned_from(1300, 600, 50)});
    ASSERT_EQ(p.ground.upload_mission(items, p.now_s), "");
    EXPECT_NE(p.ground.upload_mission(items, p.now_s), "") << "one transfer at a time";
    for (int i = 0; i < 300 && p.ground.transfer() == GroundLink::Transfer::kUploading; ++i) p.run(0.1);
    ASSERT_EQ(p.ground.transfer(), GroundLink::Transfer::kDone) << "seed " << seed << ": " << p.ground.transfer_failure();
    EXPECT_EQ(p.sim.autopilot().loaded_mission().size(), items.size() + 1);

    ASSERT_EQ(p.ground.download_mission(p.now_s), "");
    for (int i = 0; i < 300 && p.ground.transfer() == GroundLink::Transfer::kDownloading; ++i) p.run(0.1);
    ASSERT_EQ(p.ground.transfer(), GroundLink::Transfer::kDone) << "seed " << seed << ": " << p.ground.transfer_failure();
    ASSERT_EQ(p.ground.downloaded().size(), items.size());
    for (std::size_t i = 0; i < items.size(); ++i) {
      EXPECT_NEAR(p.ground.downloaded()[i].x, items[i].x, 1);
      EXPECT_NEAR(p.ground.downloaded()[i].y, items[i].y, 1);
    }
  }
}

TEST(GroundLink, CommandsComeBackWithTheirResultsOrNoneAfterTheRetries) {
  Pair p;
  p.run(2.0);
  ASSERT_EQ(p.ground.set_mode(1, p.now_s), "");
  EXPECT_NE(p.ground.set_mode(1, p.now_s), "") << "the same command is still waiting";
  p.run(0.2);
  auto outcomes = p.ground.take_command_outcomes();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_EQ(outcomes[0].command, mav::kCmdDoSetMode);
  EXPECT_EQ(outcomes[0].result, mav::kResultAccepted);
  EXPECT_EQ(p.sim.autopilot().status().mode, flight::FlightMode::kLoiter);

  // Every ACK lost: the command is sent 1 + 3 times, run once, and given up.
  p.run(1.0);
  p.loss_to_ground = 1.0;
  const std::uint64_t before = p.vehicle->counts().commands;
  const double north = p.sim.autopilot().estimate().position_ned_m.x() + 600.0;
  ASSERT_EQ(p.ground.send_command(kMavCmdMavoidAddPopup, {static_cast<float>(north), 0, 20, 20, 60, 0, 0}, p.now_s), "");
  p.run(6.0);
  outcomes = p.ground.take_command_outcomes();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_FALSE(outcomes[0].result.has_value());
  EXPECT_EQ(p.vehicle->counts().commands, before + 1) << "retries answered again, not run again";
  p.loss_to_ground = 0.0;
}

TEST(GroundLink, DialectCommandsWaitForTheVehicleToAnnounceItAndOthersAreIgnored) {
  GroundLink ground;
  EXPECT_NE(ground.send_command(mav::kCmdNavReturnToLaunch, {}, 0.0), "") << "no vehicle yet";
  Heartbeat hb;
  hb.type = mav::kTypeFixedWing;
  Heartbeat other_gcs;
  other_gcs.type = mav::kTypeGcs;
  FrameParser parser;
  auto feed = [&](const Message& m, std::uint8_t sys) {
    parser.feed_datagram(encode_frame(m, FrameHeader{0, sys, 1}).view(), [&](const Frame& f) { ground.receive(f, 1.0); });
  };
  feed(other_gcs, 200);  // another ground station first: not the vehicle
  EXPECT_FALSE(ground.vehicle().id.has_value());
  feed(hb, 7);
  ASSERT_TRUE(ground.vehicle().id.has_value());
  EXPECT_EQ(ground.vehicle().id->system_id, 7);
  feed(hb, 8);  // a second vehicle: not followed
  EXPECT_EQ(ground.frames_from_others(), 2u);
  const std::string refused = ground.send_command(kMavCmdMavoidAddPopup, {100, 0, 20, 20, 50, 0, 0}, 1.0);
  EXPECT_NE(refused.find("dialect"), std::string::npos) << refused;
  EXPECT_EQ(ground.send_command(mav::kCmdNavReturnToLaunch, {}, 1.0), "") << "standard commands go to any autopilot";
  feed(MavoidVehicle{}, 7);
  EXPECT_EQ(ground.send_command(kMavCmdMavoidAddPopup, {100, 0, 20, 20, 50, 0, 0}, 1.0), "");
}

TEST(GroundLink, ADownloadNobodyAnswersEnds) {
  Pair p;
  p.run(2.0);
  p.loss_to_vehicle = 1.0;
  ASSERT_EQ(p.ground.download_mission(p.now_s), "");
  p.run(12.0);
  EXPECT_EQ(p.ground.transfer(), GroundLink::Transfer::kFailed);
  EXPECT_NE(p.ground.transfer_failure().find("MISSION_COUNT"), std::string::npos);
}

}  // namespace
}  // namespace mavoid::link
