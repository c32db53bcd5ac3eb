// The simulated aircraft behind VehicleLink, driven by a ground station made of the link's own
// protocol ends, through frames only: telemetry streams at their rates with positions in
// WGS-84 that match the flight computer's estimate; a mission uploaded and downloaded again;
// commands taken and refused with the right results; a pop-up put in by command is seen by the
// laser and avoided, with the decisions and the sides weighed on the link; and what a ground
// station must not be able to do (a huge MISSION_COUNT, frames for another system, a queue
// nobody reads) costs nothing lasting.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>

#include <Eigen/Geometry>

#include "link_test_support.hpp"
#include "mavoid/fixtures/live_flight.hpp"
#include "mavoid/link/mav_enums.hpp"
#include "mavoid/link/vehicle_link.hpp"

namespace mavoid::link {
namespace {

using geometry::ned_from;
using geometry::Vec2;
using geometry::Vec3;

constexpr Peer kGround{255, 190};

// A ground station's view of the link: frames both ways through the codec, a wall clock.
struct Bench {
  world::World field = fixtures::open_field(-800, 2500);
  world::LocalFrame frame{world::GeoOrigin{47.397742, 8.545594, 488.0}};
  sim::Simulation sim{field, fixtures::north_mission(2000), fixtures::live_params(5)};
  std::optional<VehicleLink> link;
  double now_s = 0.0;
  std::uint8_t sequence = 0;
  std::vector<Message> heard;        // everything the vehicle sent, decoded
  std::vector<FrameHeader> headers;
  std::vector<std::string> texts;   // every STATUSTEXT, kept when heard is cleared

  explicit Bench(VehicleLinkParams params = {}) {
    EXPECT_EQ(sim.init(), "");
    link.emplace(sim, frame, params);
  }
  void drain() {
    FrameParser parser;
    for (const EncodedFrame& f : link->outgoing()) {
      parser.feed_datagram(f.view(), [&](const Frame& fr) {
        headers.push_back(fr.header);
        heard.push_back(*decode(fr));
        if (const auto* t = std::get_if<Statustext>(&heard.back())) {
          // A long text comes in chunks of one id: joined again here.
          const std::string text(t->text.data(), t->text.size());
          const std::string piece = text.substr(0, text.find('\0'));
          if (t->id != 0 && t->chunk_seq > 0 && !texts.empty()) texts.back() += piece;
          else texts.push_back(piece);
        }
      });
    }
    EXPECT_EQ(parser.counts().bad_checksum, 0u);
    link->outgoing().clear();
  }
  void send(const Message& m) {
    const EncodedFrame f = encode_frame(m, FrameHeader{sequence++, kGround.system_id, kGround.component_id});
    FrameParser parser;
    parser.feed_datagram(f.view(), [&](const Frame& fr) { link->receive(fr, now_s); });
    drain();
  }
  // Steps the simulation for seconds of simulated time, ticking the link each step with the
  // wall clock running at real time.
  void fly(double seconds) {
    const int steps = static_cast<int>(std::lround(seconds / 0.01));
    for (int i = 0; i < steps && sim.step(); ++i) {
      now_s += 0.01;
      link->tick(now_s);
      drain();
    }
  }
  template <class M>
  std::vector<M> all() const {
    std::vector<M> out;
    for (const Message& m : heard)
      if (const auto* x = std::get_if<M>(&m)) out.push_back(*x);
    return out;
  }
  template <class M>
  std::optional<M> last() const {
    const auto v = all<M>();
    if (v.empty()) return std::nullopt;
    return v.back();
  }
  std::uint8_t command(std::uint16_t cmd, std::array<float, 7> p = {}) {
    CommandLong c;
    c.command = cmd;
    c.target_system = 1;
    c.target_component = 1;
    c.param1 = p[0], c.param2 = p[1], c.param3 = p[2], c.param4 = p[3], c.param5 = p[4], c.param6 = p[5], c.param7 = p[6];
    heard.clear();
    send(c);
    const auto ack = last<CommandAck>();
    if (!ack) {
      ADD_FAILURE() << "no COMMAND_ACK for command " << cmd;
      return 255;
    }
    EXPECT_EQ(ack->command, cmd);
    EXPECT_EQ(ack->target_system, kGround.system_id);
    return ack->result;
  }
};

TEST(VehicleLink, StreamsTelemetryAtItsRatesWithTheEstimateInWgs84) {
  Bench b;
  b.fly(10.0);
  std::map<std::uint32_t, int> count;
  for (const Message& m : b.heard) ++count[message_id(m)];
  // 10 s of wall clock: 1 Hz heartbeat and status, 10 Hz position and attitude, 4 Hz HUD, 2 Hz GPS.
  EXPECT_NEAR(count[Heartbeat::kId], 10, 1);
  EXPECT_NEAR(count[MavoidVehicle::kId], 10, 1);
  EXPECT_NEAR(count[SysStatus::kId], 10, 1);
  EXPECT_NEAR(count[GlobalPositionInt::kId], 100, 2);
  EXPECT_NEAR(count[Attitude::kId], 100, 2);
  EXPECT_NEAR(count[VfrHud::kId], 40, 2);
  EXPECT_NEAR(count[GpsRawInt::kId], 20, 2);
  EXPECT_GT(count[DistanceSensor::kId], 10);  // one per laser shot
  const Heartbeat hb = *b.last<Heartbeat>();
  EXPECT_EQ(hb.type, mav::kTypeFixedWing);
  EXPECT_EQ(hb.mavlink_version, 3);
  for (const FrameHeader& h : b.headers) EXPECT_EQ(h.system_id, 1);

  // The position is what the flight computer believes, in WGS-84, and 40 m above home.
  b.link->tick(b.now_s + 1.0);
  b.heard.clear();
  b.drain();
  const auto pos = b.last<GlobalPositionInt>();
  ASSERT_TRUE(pos.has_value());
  const flight::NavigationEstimate& e = b.sim.autopilot().estimate();
  const world::Geodetic g = b.frame.to_geodetic(e.position_ned_m);
  EXPECT_NEAR(pos->lat * 1e-7, g.lat_deg, 2e-7);
  EXPECT_NEAR(pos->lon * 1e-7, g.lon_deg, 2e-7);
  EXPECT_NEAR(pos->relative_alt * 1e-3, e.altitude_m(), 0.01);
  EXPECT_NEAR(pos->alt * 1e-3, 488.0 + e.altitude_m(), 0.01);
  EXPECT_NEAR(pos->vx * 0.01, e.velocity_ned_mps.x(), 0.01);
  EXPECT_GT(e.position_ned_m.x(), 100.0);  // it flew north
}

// Runs one of the link's protocol ends as the ground station until it is done.
template <class End, class Step>
void converse(Bench& b, End& end, Step on_message) {
  for (int i = 0; i < 500; ++i) {
    std::vector<Message> replies;
    for (const Message& m : b.heard) on_message(m, replies);
    b.heard.clear();
    for (const Message& m : replies) b.send(m);
    end.tick(b.now_s, replies);
    if (replies.empty() && b.heard.empty()) {
      b.now_s += 0.1;
      b.link->tick(b.now_s);
      b.drain();
    }
    if constexpr (std::is_same_v<End, MissionSender>) {
      if (end.state() != MissionSender::State::kSending) return;
    } else {
      if (end.state() != MissionReceiver::State::kReceiving) return;
    }
  }
}

TEST(VehicleLink, AMissionUploadedIsFlownAndDownloadsAsSent) {
  Bench b;
  b.fly(5.0);
  const std::vector<Vec3> wanted{ned_from(400, 600, 40), ned_from(900, 1200, 55), ned_from(1500, 1300, 60)};
  MissionSender upload;
  std::vector<Message> first;
  b.heard.clear();
  upload.start(items_at(b.frame, wanted), mav::kMissionTypeMission, Peer{1, 1}, b.now_s, first);
  for (const Message& m : first) b.send(m);
  converse(b, upload, [&](const Message& m, std::vector<Message>& out) {
    if (const auto* r = std::get_if<MissionRequestInt>(&m)) upload.on_request(r->seq, r->mission_type, Peer{1, 1}, b.now_s, out);
    if (const auto* a = std::get_if<MissionAck>(&m)) upload.on_ack(*a, Peer{1, 1});
  });
  ASSERT_EQ(upload.state(), MissionSender::State::kDone) << upload.failure();
  EXPECT_EQ(b.link->counts().missions_loaded, 1u);
  // The flight computer flies it from where the aircraft is: waypoint 0 is the aircraft, then the items.
  const auto& loaded = b.sim.autopilot().loaded_mission();
  ASSERT_EQ(loaded.size(), wanted.size() + 1);
  for (std::size_t i = 0; i < wanted.size(); ++i) EXPECT_LT((loaded[i + 1] - wanted[i]).norm(), 0.02) << i;
  EXPECT_LT((loaded[0] - b.sim.autopilot().estimate().position_ned_m).norm(), 1.0);

  // Downloaded again, the items are those sent.
  MissionReceiver download;
  MissionRequestList list;
  list.target_system = 1;
  b.heard.clear();
  b.send(list);
  converse(b, download, [&](const Message& m, std::vector<Message>& out) {
    if (const auto* c = std::get_if<MissionCount>(&m)) download.on_count(*c, Peer{1, 1}, b.now_s, out);
    if (const auto* it = std::get_if<MissionItemInt>(&m)) download.on_item(*it, Peer{1, 1}, b.now_s, out);
  });
  ASSERT_EQ(download.state(), MissionReceiver::State::kComplete) << download.failure();
  const auto sent = items_at(b.frame, wanted);
  ASSERT_EQ(download.items().size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_NEAR(download.items()[i].x, sent[i].x, 1) << i;
    EXPECT_NEAR(download.items()[i].y, sent[i].y, 1) << i;
    EXPECT_NEAR(download.items()[i].z, sent[i].z, 0.01) << i;
  }

  // Flown: MISSION_ITEM_REACHED for item 0, then MISSION_CURRENT 1.
  b.heard.clear();
  b.fly(60.0);
  const auto reached = b.all<MissionItemReached>();
  ASSERT_FALSE(reached.empty());
  EXPECT_EQ(reached.front().seq, 0);
  EXPECT_GE(b.last<MissionCurrent>()->seq, 1);
}

TEST(VehicleLink, UnsupportedItemsAndFramesAreRefusedAndTheMissionKept) {
  Bench b;
  b.fly(2.0);
  const auto before = b.sim.autopilot().loaded_mission();
  auto items = items_at(b.frame, {ned_from(300, 300, 40), ned_from(600, 300, 40)});
  items[1].frame = 1;  // MAV_FRAME_LOCAL_NED
  MissionSender upload;
  std::vector<Message> first;
  upload.start(items, mav::kMissionTypeMission, Peer{1, 1}, b.now_s, first);
  b.heard.clear();
  for (const Message& m : first) b.send(m);
  converse(b, upload, [&](const Message& m, std::vector<Message>& out) {
    if (const auto* r = std::get_if<MissionRequestInt>(&m)) upload.on_request(r->seq, r->mission_type, Peer{1, 1}, b.now_s, out);
    if (const auto* a = std::get_if<MissionAck>(&m)) upload.on_ack(*a, Peer{1, 1});
  });
  EXPECT_EQ(upload.state(), MissionSender::State::kFailed);
  EXPECT_EQ(upload.result(), mav::kMissionUnsupportedFrame);
  EXPECT_EQ(b.sim.autopilot().loaded_mission(), before);
  ASSERT_FALSE(b.texts.empty());
  EXPECT_NE(b.texts.back().find("mission refused: item 1: frame 1"), std::string::npos) << b.texts.back();
}

TEST(VehicleLink, CommandsAreTakenOrRefusedWithTheirResults) {
  Bench b;
  b.fly(20.0);
  EXPECT_EQ(b.command(mav::kCmdDoSetMode, {0, 1}), mav::kResultAccepted);
  EXPECT_EQ(b.sim.autopilot().status().mode, flight::FlightMode::kLoiter);
  b.fly(2.0);
  EXPECT_EQ(b.last<Heartbeat>()->custom_mode, 1u);
  EXPECT_EQ(b.command(mav::kCmdMissionStart), mav::kResultAccepted);
  EXPECT_EQ(b.sim.autopilot().status().mode, flight::FlightMode::kAuto);
  EXPECT_EQ(b.command(mav::kCmdDoPauseContinue, {0}), mav::kResultAccepted);
  EXPECT_TRUE(b.sim.autopilot().status().paused);
  EXPECT_EQ(b.command(mav::kCmdDoPauseContinue, {1}), mav::kResultAccepted);
  EXPECT_FALSE(b.sim.autopilot().status().paused);
  EXPECT_EQ(b.command(mav::kCmdNavReturnToLaunch), mav::kResultAccepted) << (b.texts.empty() ? "" : b.texts.back());
  EXPECT_EQ(b.sim.autopilot().status().mode, flight::FlightMode::kReturn);
  // Refused: a mode that does not exist (with the reason as text), disarming in the air, an
  // unknown command.
  EXPECT_EQ(b.command(mav::kCmdDoSetMode, {0, 7}), mav::kResultDenied);
  ASSERT_TRUE(b.last<Statustext>().has_value());
  EXPECT_EQ(b.command(mav::kCmdComponentArmDisarm, {0}), mav::kResultDenied);
  EXPECT_TRUE(b.sim.autopilot().status().armed);
  EXPECT_EQ(b.command(12345), mav::kResultUnsupported);
  EXPECT_EQ(b.command(mav::kCmdRequestMessage, {static_cast<float>(HomePosition::kId)}), mav::kResultAccepted);
  EXPECT_TRUE(b.last<HomePosition>().has_value());
  // AUTOPILOT_VERSION, asked either way (QGroundControl asks it first): MAVLink 2, missions as
  // MISSION_ITEM_INT, a release version, a uid that carries the system id.
  for (const auto& [cmd, param] : {std::pair{mav::kCmdRequestAutopilotCapabilities, 1.0f},
                                   std::pair{mav::kCmdRequestMessage, static_cast<float>(AutopilotVersion::kId)}}) {
    b.heard.clear();
    EXPECT_EQ(b.command(cmd, {param}), mav::kResultAccepted);
    const auto v = b.last<AutopilotVersion>();
    ASSERT_TRUE(v.has_value()) << cmd;
    EXPECT_NE(v->capabilities & 8192u, 0u);
    EXPECT_NE(v->capabilities & 4u, 0u);
    EXPECT_EQ(v->flight_sw_version & 0xffu, 255u);
    EXPECT_EQ(v->uid & 0xffu, 1u);
  }
  EXPECT_EQ(b.link->counts().commands_refused, 3u);
}

TEST(VehicleLink, APopUpPutInByCommandIsSeenAndAvoidedOnTheLink) {
  Bench b;
  b.fly(5.0);
  // A tower 250 m ahead on the path north.
  const double north = b.sim.autopilot().estimate().position_ned_m.x() + 250.0;
  EXPECT_EQ(b.command(kMavCmdMavoidAddPopup, {static_cast<float>(north), 0, 20, 20, 90}), mav::kResultAccepted);
  EXPECT_EQ(b.command(kMavCmdMavoidAddPopup, {static_cast<float>(north), 0, -3, 20, 90}), mav::kResultDenied);
  b.heard.clear();
  b.fly(40.0);
  EXPECT_FALSE(b.sim.result().summary.collided);
  const auto decisions = b.all<MavoidDecision>();
  ASSERT_FALSE(decisions.empty());
  EXPECT_EQ(decisions.front().kind, static_cast<std::uint8_t>(MavoidDecisionKind::kAvoid));
  const auto sides = b.all<MavoidSide>();
  std::size_t of_first = 0, chosen = 0;
  for (const MavoidSide& s : sides) {
    if (s.decision != decisions.front().decision) continue;
    ++of_first;
    chosen += (s.flags & kSideChosen) != 0;
  }
  EXPECT_EQ(of_first, decisions.front().sides);
  EXPECT_EQ(chosen, 1u);
  EXPECT_NE(decisions.front().chosen, kNoSideChosen);
  // The points the laser stored, near the tower.
  const auto points = b.all<MavoidLaserPoint>();
  ASSERT_FALSE(points.empty());
  EXPECT_NEAR(points.front().x, north, 20.0);
}

TEST(VehicleLink, AbuseCostsNothingLasting) {
  VehicleLinkParams params;
  params.max_queued_frames = 64;
  Bench b(params);
  b.fly(1.0);
  MissionCount huge;
  huge.count = 65535;
  huge.target_system = 1;
  b.heard.clear();
  b.send(huge);
  ASSERT_TRUE(b.last<MissionAck>().has_value());
  EXPECT_EQ(b.last<MissionAck>()->type, mav::kMissionNoSpace);
  // A count in range, then silence: the link gives up on its own.
  MissionCount some;
  some.count = 20;
  some.target_system = 1;
  b.send(some);
  b.fly(20.0);
  EXPECT_EQ(b.last<MissionAck>()->type, mav::kMissionOperationCancelled);
  // Frames for another system are not acted on.
  CommandLong rtl;
  rtl.command = mav::kCmdNavReturnToLaunch;
  rtl.target_system = 9;
  b.heard.clear();
  b.send(rtl);
  EXPECT_FALSE(b.last<CommandAck>().has_value());
  EXPECT_EQ(b.sim.autopilot().status().mode, flight::FlightMode::kAuto);
  EXPECT_EQ(b.link->counts().frames_for_others, 1u);
  // Nobody reads the queue: it stops at its bound and counts what it dropped.
  for (int i = 0; i < 3000 && b.sim.step(); ++i) {
    b.now_s += 0.01;
    b.link->tick(b.now_s);
  }
  EXPECT_LE(b.link->outgoing().size(), 64u);
  EXPECT_GT(b.link->counts().frames_dropped, 0u);
}

std::array<char, 16> param_id(const std::string& name) {
  std::array<char, 16> id{};
  std::copy(name.begin(), name.end(), id.begin());
  return id;
}

std::string name_of(const ParamValue& v) { return std::string(v.param_id.data(), std::find(v.param_id.begin(), v.param_id.end(), '\0')); }

TEST(VehicleLink, ParametersAreListedReadAndSetOrRefused) {
  Bench b;
  b.fly(1.0);
  b.heard.clear();
  ParamRequestList list;
  list.target_system = 1;
  b.send(list);
  const auto values = b.all<ParamValue>();
  ASSERT_EQ(values.size(), vehicle_params().size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(values[i].param_index, i);
    EXPECT_EQ(values[i].param_count, values.size());
    EXPECT_EQ(name_of(values[i]), vehicle_params()[i].name);
    EXPECT_LE(name_of(values[i]).size(), 16u);
  }
  // Read by name and by index.
  ParamRequestRead read;
  read.target_system = 1;
  read.param_index = -1;
  read.param_id = param_id("KP_ROLL");
  b.heard.clear();
  b.send(read);
  ASSERT_TRUE(b.last<ParamValue>().has_value());
  EXPECT_FLOAT_EQ(b.last<ParamValue>()->param_value, static_cast<float>(b.sim.autopilot().gains().kp_roll));
  read.param_index = 0;
  b.heard.clear();
  b.send(read);
  EXPECT_EQ(name_of(*b.last<ParamValue>()), "AIRSPEED_MPS");

  auto set = [&](const std::string& name, float value) -> std::optional<ParamValue> {
    ParamSet s;
    s.target_system = 1;
    s.param_id = param_id(name);
    s.param_value = value;
    s.param_type = 9;
    b.heard.clear();
    b.send(s);
    return b.last<ParamValue>();
  };
  // A gain and the airspeed set in flight, echoed with the new value.
  auto v = set("KP_ROLL", 0.75f);
  ASSERT_TRUE(v.has_value());
  EXPECT_FLOAT_EQ(v->param_value, 0.75f);
  EXPECT_DOUBLE_EQ(b.sim.autopilot().gains().kp_roll, 0.75);
  v = set("AIRSPEED_MPS", 22.0f);
  EXPECT_FLOAT_EQ(v->param_value, 22.0f);
  EXPECT_DOUBLE_EQ(b.sim.autopilot().params().airspeed_mps, 22.0);
  // Refused: out of range, not a number, read only; each echoed unchanged, with the reason.
  v = set("AIRSPEED_MPS", 200.0f);
  EXPECT_FLOAT_EQ(v->param_value, 22.0f);
  EXPECT_NE(b.texts.back().find("AIRSPEED_MPS not set"), std::string::npos) << b.texts.back();
  v = set("KP_ROLL", std::numeric_limits<float>::quiet_NaN());
  EXPECT_FLOAT_EQ(v->param_value, 0.75f);
  v = set("TURN_RADIUS_M", 10.0f);
  EXPECT_FLOAT_EQ(v->param_value, 40.0f);
  EXPECT_NE(b.texts.back().find("read only"), std::string::npos);
  // An unknown name: no answer.
  EXPECT_FALSE(set("NO_SUCH_PARAM", 1.0f).has_value());
  b.fly(5.0);
  EXPECT_NEAR(b.sim.autopilot().estimate().airspeed_mps, 22.0, 1.0) << "flies the new airspeed";
}

TEST(VehicleLink, HostileCommandParametersAreAnsweredNeverRun) {
  // Every command the vehicle knows, with NaN, infinities, negatives, fractions and huge
  // values in every parameter (the sanitizer build catches an undefined conversion): each gets
  // exactly one COMMAND_ACK and the flight goes on.
  Bench b;
  b.fly(2.0);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<float> bad{nan, inf, -inf, -5.0f, 0.5f, 1e30f, -1e30f, 4294967296.0f};
  std::mt19937_64 rng(3);
  const std::vector<std::uint16_t> commands{mav::kCmdComponentArmDisarm, mav::kCmdMissionStart, mav::kCmdDoSetMode,
                                            mav::kCmdNavReturnToLaunch, mav::kCmdNavLoiterUnlim, mav::kCmdDoPauseContinue,
                                            mav::kCmdDoSetHome, mav::kCmdRequestMessage, mav::kCmdSetMessageInterval,
                                            kMavCmdMavoidAddPopup};
  for (int round = 0; round < 200; ++round) {
    const std::uint16_t cmd = commands[rng() % commands.size()];
    std::array<float, 7> p{};
    for (float& v : p) v = bad[rng() % bad.size()];
    if (cmd == mav::kCmdComponentArmDisarm) p[0] = 1.0f;  // disarming in the air is its own test
    b.command(cmd, p);
    EXPECT_EQ(b.all<CommandAck>().size(), 1u) << "command " << cmd;
  }
  b.fly(2.0);
  EXPECT_FALSE(b.sim.done());
  EXPECT_TRUE(std::isfinite(b.sim.autopilot().estimate().position_ned_m.norm()));
}

TEST(VehicleLink, MessageIntervalsSetDefaultAndOff) {
  Bench b;
  b.fly(1.0);
  auto count_in = [&](double seconds) {
    b.heard.clear();
    b.fly(seconds);
    return b.all<Attitude>().size();
  };
  EXPECT_EQ(b.command(mav::kCmdSetMessageInterval, {static_cast<float>(Attitude::kId), 500000}), mav::kResultAccepted);
  EXPECT_NEAR(static_cast<double>(count_in(4.0)), 8.0, 1.0);  // 2 Hz
  EXPECT_GE(b.all<GlobalPositionInt>().size(), 38u) << "the position keeps its own 10 Hz";
  EXPECT_EQ(b.command(mav::kCmdSetMessageInterval, {static_cast<float>(Attitude::kId), -1}), mav::kResultAccepted);
  EXPECT_EQ(count_in(2.0), 0u);
  EXPECT_EQ(b.command(mav::kCmdSetMessageInterval, {static_cast<float>(Attitude::kId), 0}), mav::kResultAccepted);
  EXPECT_NEAR(static_cast<double>(count_in(2.0)), 20.0, 2.0);
  EXPECT_EQ(b.command(mav::kCmdSetMessageInterval, {77777, 100000}), mav::kResultUnsupported);
}

TEST(VehicleLink, DistanceSensorQuaternionPointsAlongTheBeamInTheBodyFrame) {
  Bench b;
  b.fly(6.0);
  // The last shot as the simulator recorded it, and as the link sent it.
  const sim::LaserRecord& shot = b.sim.result().laser.back();
  const auto d = b.last<DistanceSensor>();
  ASSERT_TRUE(d.has_value());
  ASSERT_EQ(d->time_boot_ms, static_cast<std::uint32_t>(shot.t_s * 1000.0));
  const Eigen::Quaterniond q(d->quaternion[0], d->quaternion[1], d->quaternion[2], d->quaternion[3]);
  EXPECT_NEAR(q.norm(), 1.0, 1e-5);
  const flight::NavigationEstimate& e = b.sim.autopilot().estimate();
  const Eigen::Matrix3d body_to_ned = (Eigen::AngleAxisd(e.yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(e.pitch_rad, Vec3::UnitY()) *
                                       Eigen::AngleAxisd(e.roll_rad, Vec3::UnitX()))
                                          .toRotationMatrix();
  const Vec3 beam_ned = body_to_ned * (q.toRotationMatrix() * Vec3::UnitX());
  const Vec3 truth = (shot.end_ned_m - shot.origin_ned_m).normalized();
  // The attitude estimate is the flight computer's, a step after the shot: within a few degrees.
  EXPECT_GT(beam_ned.dot(truth), std::cos(geometry::deg_to_rad(3.0))) << beam_ned.transpose() << " vs " << truth.transpose();
}

TEST(VehicleLink, TheLastItemIsReportedReachedAndFloatItemsAreTaken) {
  Bench b;
  b.fly(2.0);
  // Uploaded in the older float form: one item 300 m ahead.
  const Vec3 ahead = b.sim.autopilot().estimate().position_ned_m + Vec3(300, 0, 0);
  const world::Geodetic g = b.frame.to_geodetic(Vec3(ahead.x(), ahead.y(), -40));
  MissionCount count;
  count.count = 1;
  count.target_system = 1;
  b.heard.clear();
  b.send(count);
  ASSERT_TRUE(b.last<MissionRequestInt>().has_value());
  MissionItem item;
  item.x = static_cast<float>(g.lat_deg);
  item.y = static_cast<float>(g.lon_deg);
  item.z = 40.0f;
  item.command = mav::kCmdNavWaypoint;
  item.frame = mav::kFrameGlobalRelativeAlt;
  item.target_system = 1;
  item.autocontinue = 1;
  b.send(item);
  ASSERT_TRUE(b.last<MissionAck>().has_value());
  EXPECT_EQ(b.last<MissionAck>()->type, mav::kMissionAccepted);
  // float latitude is good to about a metre here
  EXPECT_LT((b.sim.autopilot().loaded_mission().back() - Vec3(ahead.x(), ahead.y(), -40)).head<2>().norm(), 3.0);
  b.heard.clear();
  b.fly(30.0);
  const auto reached = b.all<MissionItemReached>();
  ASSERT_FALSE(reached.empty());
  EXPECT_EQ(reached.back().seq, 0) << "the last (only) item, at the mission's end";
}

TEST(VehicleLink, MessagesForAnotherComponentAreNotActedOn) {
  Bench b;
  b.fly(1.0);
  CommandLong rtl;
  rtl.command = mav::kCmdNavReturnToLaunch;
  rtl.target_system = 1;
  rtl.target_component = 100;  // a camera of system 1
  b.heard.clear();
  b.send(rtl);
  EXPECT_FALSE(b.last<CommandAck>().has_value());
  EXPECT_EQ(b.sim.autopilot().status().mode, flight::FlightMode::kAuto);
}

TEST(VehicleLink, ValidateNamesTheField) {
  VehicleLinkParams p;
  EXPECT_EQ(validate(p), "");
  p.position_period_s = 0.0;
  EXPECT_NE(validate(p).find("position_period_s"), std::string::npos);
  p = {};
  p.system_id = 0;
  EXPECT_NE(validate(p).find("system_id"), std::string::npos);
}

}  // namespace
}  // namespace mavoid::link
