// The mission protocol's two ends against each other over a lossy, reordering-free channel
// with a fake clock: transfers complete with the items sent whatever is lost (over many seeds),
// or end within the retries' time; a huge count is refused at once, silence ends a transfer,
// and a lost final ACK is sent again.
#include <gtest/gtest.h>

#include <random>

#include "mavoid/link/mav_enums.hpp"
#include "mavoid/link/mission_protocol.hpp"

namespace mavoid::link {
namespace {

constexpr Peer kGround{255, 190};
constexpr Peer kVehicle{1, 1};

std::vector<MissionItemInt> some_items(std::size_t n) {
  std::vector<MissionItemInt> items(n);
  for (std::size_t i = 0; i < n; ++i) {
    items[i].x = 473977418 + static_cast<std::int32_t>(i) * 1000;
    items[i].y = 85455939 - static_cast<std::int32_t>(i) * 700;
    items[i].z = 50.0f + static_cast<float>(i);
    items[i].command = mav::kCmdNavWaypoint;
    items[i].frame = mav::kFrameGlobalRelativeAltInt;
    items[i].autocontinue = 1;
  }
  return items;
}

// Runs an upload from a sender to a receiver; each message is lost with probability `loss`.
struct Transfer {
  MissionSender sender;
  MissionReceiver receiver;
  double now_s = 0.0;
  std::size_t messages = 0;

  void deliver(std::vector<Message>& to_receiver, std::vector<Message>& to_sender, std::mt19937_64& rng, double loss) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Message> replies;
    for (const Message& m : to_receiver) {
      ++messages;
      if (u(rng) < loss) continue;
      if (const auto* c = std::get_if<MissionCount>(&m)) receiver.on_count(*c, kGround, now_s, replies);
      if (const auto* it = std::get_if<MissionItemInt>(&m)) receiver.on_item(*it, kGround, now_s, replies);
    }
    to_receiver.clear();
    for (const Message& m : replies) to_sender.push_back(m);
    replies.clear();
    for (const Message& m : to_sender) {
      ++messages;
      if (u(rng) < loss) continue;
      if (const auto* r = std::get_if<MissionRequestInt>(&m)) sender.on_request(r->seq, r->mission_type, kVehicle, now_s, to_receiver);
      if (const auto* a = std::get_if<MissionAck>(&m)) sender.on_ack(*a, kVehicle);
    }
    to_sender.clear();
  }

  void run(const std::vector<MissionItemInt>& items, std::mt19937_64& rng, double loss) {
    std::vector<Message> to_receiver, to_sender;
    sender.start(items, mav::kMissionTypeMission, kVehicle, now_s, to_receiver);
    for (int step = 0; step < 100000; ++step) {
      deliver(to_receiver, to_sender, rng, loss);
      if (receiver.state() == MissionReceiver::State::kComplete) receiver.finish(mav::kMissionAccepted, to_sender);
      if (sender.state() != MissionSender::State::kSending) return;
      now_s += 0.05;
      sender.tick(now_s, to_receiver);
      receiver.tick(now_s, to_sender);
    }
  }
};

TEST(MissionProtocol, UploadCompletesOverALossyLinkOverManySeeds) {
  int completed = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    std::mt19937_64 rng(seed);
    const auto items = some_items(1 + seed % 30);
    MissionProtocolParams params;
    Transfer t{MissionSender(params), MissionReceiver(params)};
    t.run(items, rng, 0.15);
    // The sender knows the outcome within the retries' time either way...
    ASSERT_NE(t.sender.state(), MissionSender::State::kSending) << "seed " << seed;
    if (t.sender.state() == MissionSender::State::kDone) {
      ++completed;
      // ...and when it says done, the receiver holds exactly the items sent.
      ASSERT_EQ(t.receiver.state(), MissionReceiver::State::kIdle) << "seed " << seed;
      ASSERT_EQ(t.receiver.items().size(), items.size());
      for (std::size_t i = 0; i < items.size(); ++i) {
        EXPECT_EQ(t.receiver.items()[i].x, items[i].x);
        EXPECT_EQ(t.receiver.items()[i].seq, i);
        EXPECT_EQ(t.receiver.items()[i].target_system, kVehicle.system_id);
      }
    }
  }
  // With 15 % of messages lost and five retries, nearly every transfer gets through.
  EXPECT_GE(completed, 195);
}

TEST(MissionProtocol, LosslessUploadTakesOneRoundTripPerItem) {
  std::mt19937_64 rng(1);
  Transfer t;
  t.run(some_items(10), rng, 0.0);
  EXPECT_EQ(t.sender.state(), MissionSender::State::kDone);
  EXPECT_EQ(t.messages, 1u + 10u + 10u + 1u);  // count, 10 requests, 10 items, ack
}

TEST(MissionProtocol, AHugeCountIsRefusedAtOnceAndSilenceEndsATransfer) {
  MissionReceiver receiver;
  std::vector<Message> out;
  MissionCount count;
  count.count = 65535;
  receiver.on_count(count, kGround, 0.0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(std::get<MissionAck>(out[0]).type, mav::kMissionNoSpace);
  EXPECT_EQ(receiver.state(), MissionReceiver::State::kFailed);
  EXPECT_EQ(receiver.items().capacity(), 0u);  // nothing reserved for it

  // A count within room, then nothing: re-requested five times, then given up.
  out.clear();
  count.count = 12;
  receiver.on_count(count, kGround, 0.0, out);
  std::size_t requests = 0;
  for (double t = 0.0; t < 60.0; t += 0.1) {
    receiver.tick(t, out);
  }
  for (const Message& m : out) requests += std::holds_alternative<MissionRequestInt>(m);
  EXPECT_EQ(requests, 1u + 5u);
  EXPECT_EQ(receiver.state(), MissionReceiver::State::kFailed);
  EXPECT_EQ(std::get<MissionAck>(out.back()).type, mav::kMissionOperationCancelled);
  EXPECT_NE(receiver.failure().find("no item 0 of 12"), std::string::npos);
}

TEST(MissionProtocol, ZeroItemsCompleteAtOnceAndOutOfOrderItemsAreAskedAgain) {
  MissionReceiver receiver;
  std::vector<Message> out;
  MissionCount count;
  count.count = 0;
  receiver.on_count(count, kGround, 0.0, out);
  EXPECT_EQ(receiver.state(), MissionReceiver::State::kComplete);
  EXPECT_TRUE(out.empty());

  count.count = 3;
  receiver.on_count(count, kGround, 0.0, out);
  auto items = some_items(3);
  items[1].seq = 1;
  out.clear();
  receiver.on_item(items[1], kGround, 0.1, out);  // item 1 before item 0
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(std::get<MissionRequestInt>(out[0]).seq, 0);
  // Another system's item is not taken.
  out.clear();
  receiver.on_item(items[0], Peer{9, 9}, 0.2, out);
  EXPECT_TRUE(out.empty());
  EXPECT_TRUE(receiver.items().empty());
}

TEST(MissionProtocol, ALostFinalAckIsSentAgain) {
  MissionReceiver receiver;
  std::vector<Message> out;
  MissionCount count;
  count.count = 1;
  receiver.on_count(count, kGround, 0.0, out);
  auto items = some_items(1);
  receiver.on_item(items[0], kGround, 0.1, out);
  ASSERT_EQ(receiver.state(), MissionReceiver::State::kComplete);
  receiver.finish(mav::kMissionAccepted, out);
  out.clear();
  receiver.on_item(items[0], kGround, 2.0, out);  // the sender never heard the ACK
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(std::get<MissionAck>(out[0]).type, mav::kMissionAccepted);
}

TEST(MissionProtocol, SenderGivesUpWhenNobodyAnswersAndRefusesARequestPastTheEnd) {
  MissionSender sender;
  std::vector<Message> out;
  sender.start(some_items(4), mav::kMissionTypeMission, kVehicle, 0.0, out);
  for (double t = 0.0; t < 60.0; t += 0.1) sender.tick(t, out);
  EXPECT_EQ(sender.state(), MissionSender::State::kFailed);
  std::size_t counts = 0;
  for (const Message& m : out) counts += std::holds_alternative<MissionCount>(m);
  EXPECT_EQ(counts, 1u + 5u);

  out.clear();
  sender.start(some_items(4), mav::kMissionTypeMission, kVehicle, 0.0, out);
  sender.on_request(9, mav::kMissionTypeMission, kVehicle, 0.1, out);
  EXPECT_EQ(sender.state(), MissionSender::State::kFailed);
  EXPECT_EQ(std::get<MissionAck>(out.back()).type, mav::kMissionInvalidSequence);
}

}  // namespace
}  // namespace mavoid::link
