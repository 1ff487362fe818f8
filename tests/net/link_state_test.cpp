// The link's bookkeeping without sockets: clock offset, stream health, the two ways of
// delivery, the pilot role and the failsafe.
#include <gtest/gtest.h>

#include <thread>

#include "tankside/net/clock_offset.h"
#include "tankside/net/mailbox.h"
#include "tankside/net/stream_health.h"
#include "tankside/net/vehicle_control.h"

namespace tankside::net {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(ClockOffset, SymmetricRoundTripGivesTheOffsetExactly) {
  ClockOffsetEstimator e;
  // Vehicle clock 500 ms ahead; 2 ms each way; the vehicle takes 1 ms to answer.
  const std::int64_t t1 = 1000 * kMs;
  ASSERT_TRUE(e.addSample(t1, t1 + 502 * kMs, t1 + 503 * kMs, t1 + 5 * kMs));
  const auto o = e.estimate();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->offset_ns, 500 * kMs);
  EXPECT_EQ(o->uncertainty_ns, 2 * kMs);
}

TEST(ClockOffset, KeepsTheLeastDelayedSampleAndBoundsAsymmetry) {
  ClockOffsetEstimator e;
  const std::int64_t t1 = 0;
  // Asymmetric: 9 ms out, 1 ms back, true offset -300 ms.
  ASSERT_TRUE(e.addSample(t1, t1 + 9 * kMs - 300 * kMs, t1 + 9 * kMs - 300 * kMs, t1 + 10 * kMs));
  // A queued sample: 40 ms out, 40 ms back.
  ASSERT_TRUE(e.addSample(100 * kMs, 140 * kMs - 300 * kMs, 140 * kMs - 300 * kMs, 180 * kMs));
  const auto o = e.estimate();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->uncertainty_ns, 5 * kMs);
  EXPECT_LE(std::abs(o->offset_ns - (-300 * kMs)), o->uncertainty_ns);
  EXPECT_FALSE(e.addSample(10, 0, 0, 5));  // station clock went backwards
}

TEST(StreamHealth, CountsGapsOutOfOrderRateAndLatency) {
  StreamHealth h("/compass/heading", 1.0);
  std::int64_t t = 10'000 * kMs;
  for (std::uint64_t s : {0u, 1u, 2u, 5u, 6u}) {
    EXPECT_EQ(h.onMessage(s, t, 3 * kMs, 10), StreamHealth::Verdict::kAccepted);
    t += 100 * kMs;
  }
  EXPECT_EQ(h.onMessage(4, t, 3 * kMs, 10), StreamHealth::Verdict::kOutOfOrder);
  const StreamStats s = h.snapshot(t);
  EXPECT_EQ(s.received, 5u);
  EXPECT_EQ(s.gaps, 2u);
  EXPECT_EQ(s.out_of_order, 1u);
  EXPECT_DOUBLE_EQ(s.latency_mean_ms, 3.0);
  EXPECT_NEAR(s.rate_hz, 5.0, 1e-9);  // five arrivals within the last second
  h.restartSequence();
  EXPECT_EQ(h.onMessage(0, t, kMs, 10), StreamHealth::Verdict::kAccepted);
}

TEST(Mailbox, LatestOnlyDropsAndCountsReplacedItems) {
  WakeSignal signal;
  LatestMailbox<int> box(&signal);
  const auto g = signal.generation();
  EXPECT_FALSE(box.put(1));
  EXPECT_TRUE(box.put(2));
  EXPECT_TRUE(box.put(3));
  EXPECT_NE(signal.generation(), g);
  EXPECT_EQ(box.take(), 3);
  EXPECT_FALSE(box.take());
  EXPECT_EQ(box.dropped(), 2u);
}

TEST(Mailbox, BoundedQueueKeepsOrderAndCountsOverflow) {
  BoundedQueue<int> q(3);
  for (int i = 0; i < 5; ++i) q.push(i);
  EXPECT_EQ(q.overflows(), 2u);
  EXPECT_EQ(q.pop(), 0);
  EXPECT_EQ(q.pop(), 1);
  EXPECT_EQ(q.pop(), 2);
  EXPECT_FALSE(q.pop());
}

TEST(Mailbox, WaitWakesOnPut) {
  WakeSignal signal;
  LatestMailbox<int> box(&signal);
  const auto g = signal.generation();
  std::thread t([&] { box.put(5); });
  EXPECT_TRUE(signal.waitChanged(g, std::chrono::seconds(10)));
  t.join();
}

TEST(VehicleControl, OneHolderOthersRefusedWithReason) {
  VehicleControl c(0.5, 3.0);
  EXPECT_EQ(c.output(0).mode, ControlMode::kAutonomous);
  EXPECT_TRUE(c.take("a", 0).accepted);
  const Decision other = c.take("b", 0);
  EXPECT_FALSE(other.accepted);
  EXPECT_NE(other.reason.find("held by 'a'"), std::string::npos) << other.reason;
  const Decision refused = c.setPoint("b", {0.5, 0, 0}, 0);
  EXPECT_FALSE(refused.accepted);
  EXPECT_NE(refused.reason.find("held by 'a'"), std::string::npos);
  EXPECT_TRUE(c.setPoint("a", {0.5, 0, 0}, 10 * kMs).accepted);
  EXPECT_FALSE(c.setPoint("a", {1.5, 0, 0}, 10 * kMs).accepted);
  EXPECT_EQ(c.output(20 * kMs).mode, ControlMode::kPilot);
  EXPECT_DOUBLE_EQ(c.output(20 * kMs).thrust.surge, 0.5);
  EXPECT_TRUE(c.handOver("a", "b", 30 * kMs).accepted);
  EXPECT_EQ(c.holder(), "b");
  EXPECT_DOUBLE_EQ(c.output(40 * kMs).thrust.surge, 0.0);  // the new pilot starts from zero
  EXPECT_FALSE(c.release("a", 50 * kMs).accepted);
  EXPECT_TRUE(c.release("b", 50 * kMs).accepted);
  EXPECT_EQ(c.output(60 * kMs).mode, ControlMode::kAutonomous);
}

TEST(VehicleControl, FailsafeStopsAfterTheTimeoutAndAVanishedHolderKeepsItStopped) {
  VehicleControl c(0.5, 3.0);
  ASSERT_TRUE(c.take("a", 0).accepted);
  ASSERT_TRUE(c.setPoint("a", {0.8, 0.1, -0.2}, 100 * kMs).accepted);
  EXPECT_EQ(c.output(600 * kMs).mode, ControlMode::kPilot);
  const ControlOutput stopped = c.output(601 * kMs);
  EXPECT_EQ(stopped.mode, ControlMode::kFailsafe);
  EXPECT_DOUBLE_EQ(stopped.thrust.surge, 0.0);
  EXPECT_DOUBLE_EQ(stopped.thrust.yaw_rate, 0.0);
  // Silent for longer than the expiry: the role is free, the vehicle stays stopped.
  const ControlOutput expired = c.output(3200 * kMs);
  EXPECT_EQ(expired.mode, ControlMode::kFailsafe);
  EXPECT_TRUE(expired.holder.empty());
  EXPECT_TRUE(c.take("b", 3300 * kMs).accepted);
  EXPECT_TRUE(c.release("b", 3400 * kMs).accepted);
  EXPECT_EQ(c.output(3500 * kMs).mode, ControlMode::kAutonomous);
}

TEST(VehicleControl, RefusesATimeoutThatIsNotPositive) {
  EXPECT_THROW(VehicleControl(0.0, 3.0), std::invalid_argument);
  EXPECT_THROW(VehicleControl(0.5, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::net
