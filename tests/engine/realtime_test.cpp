// Realtime smoke tests: a chain runs, counts are consistent, stop works. They assert no
// timing: only what must hold whatever the machine's speed.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>

#include "test_nodes.hpp"

namespace engine_test {
namespace {

constexpr TimeNs ms(std::int64_t v) { return v * 1'000'000; }

class Rt : public ::testing::Test {
 protected:
  void SetUp() override { Log::get().clear(); }
};

PipelineSpec rt(std::vector<NodeSpec> nodes, std::optional<TimeNs> duration = std::nullopt) {
  return pipeline(std::move(nodes), duration, SchedulerMode::kRealtime);
}

InputBinding block(const std::string& port, const std::string& src, std::size_t n = 1000) {
  return queue(port, src, n, OverflowAction::kBlock);
}

// Packets that reached a trigger port: consumed by a run, dropped, or (at most one) left.
void expect_consistent(const RunSummary& s, const std::string& node) {
  const NodeStats* n = s.node(node);
  ASSERT_NE(n, nullptr);
  const PortStats& p = port(s, node, "in");
  const std::uint64_t consumed = n->runs + n->did_not_run + n->errors;
  EXPECT_LE(consumed + p.dropped, p.received) << node;
  EXPECT_GE(consumed + p.dropped + 1, p.received) << node;
}

TEST_F(Rt, BlockingChainDeliversEverythingInOrder) {
  auto e = make_engine(rt({source("cam", 2000, {{"limit", std::int64_t{200}}}), node("g1", "gain", {block("in", "cam.out")}),
                           node("g2", "gain", {block("in", "g1.out")}, {{"gain", 3.0}}),
                           node("sink", "logger", {block("in", "g2.out")})}));
  EXPECT_EQ(e->mode(), SchedulerMode::kRealtime);
  // Realtime ticks that fall due while the source is still busy coalesce (newest wins),
  // so the tick indices need not be consecutive: compare with what the source emitted.
  std::vector<double> emitted;
  ASSERT_TRUE(e->subscribe("cam.out", [&](const Packet& p) { emitted.push_back(p.get<Scalar>()->value); }).ok());
  RunSummary s = e->run();
  ASSERT_TRUE(s.status.ok()) << s.status.message();
  EXPECT_EQ(s.node("cam")->runs, 200u);
  EXPECT_EQ(s.node("g1")->runs, 200u);
  EXPECT_EQ(s.node("g2")->runs, 200u);
  auto seen = Log::get().of("sink");
  ASSERT_EQ(seen.size(), 200u);
  ASSERT_EQ(emitted.size(), 200u);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(seen[i].in, 3.0 * emitted[i]);
  EXPECT_TRUE(std::is_sorted(emitted.begin(), emitted.end()));
  EXPECT_EQ(port(s, "sink", "in").dropped, 0u);
}

TEST_F(Rt, TriggerChainCountsAreConsistent) {
  NodeSpec cam = source("cam", 5000, {{"limit", std::int64_t{300}}});
  auto e = make_engine(rt({cam, node("g1", "gain", {from("in", "cam.out")}), node("g2", "gain", {from("in", "g1.out")}),
                           node("sink", "logger", {from("in", "g2.out")})}));
  RunSummary s = e->run();
  ASSERT_TRUE(s.status.ok()) << s.status.message();
  EXPECT_EQ(s.node("cam")->runs, 300u);
  EXPECT_EQ(port(s, "g1", "in").received, 300u);
  expect_consistent(s, "g1");
  expect_consistent(s, "g2");
  expect_consistent(s, "sink");
  EXPECT_GE(s.node("sink")->runs, 1u);
}

TEST_F(Rt, StopFromASubscriber) {
  auto e = make_engine(rt({source("cam", 2000), node("g", "gain", {from("in", "cam.out")})}));
  Engine* eng = e.get();
  std::atomic<int> n{0};
  ASSERT_TRUE(e->subscribe("g.out", [&](const Packet&) {
                 if (++n == 20) eng->stop();
               }).ok());
  RunSummary s = e->run();
  EXPECT_TRUE(s.status.ok()) << s.status.message();
  EXPECT_GE(n.load(), 20);
  EXPECT_GE(s.node("cam")->runs, 20u);
}

TEST_F(Rt, DurationEndsRun) {
  auto e = make_engine(rt({source("cam", 200), node("g", "gain", {from("in", "cam.out")})}, ms(50)));
  RunSummary s = e->run();
  EXPECT_TRUE(s.status.ok()) << s.status.message();
  EXPECT_GE(s.node("cam")->runs, 1u);
  expect_consistent(s, "g");
}

TEST_F(Rt, NamedExecutorsAndSingleThreadDefault) {
  PipelineSpec spec = rt({source("cam", 2000, {{"limit", std::int64_t{150}}}), node("a", "gain", {block("in", "cam.out", 1)}),
                          node("gpu_node", "gain", {block("in", "a.out", 1)}),
                          node("sink", "logger", {block("in", "gpu_node.out", 1)})});
  spec.nodes[2].executor = "gpu";
  spec.executors = {ExecutorSpec{"default", 1, {}}, ExecutorSpec{"gpu", 1, {}}};
  auto e = make_engine(spec);
  RunSummary s = e->run();
  ASSERT_TRUE(s.status.ok()) << s.status.message();
  auto seen = Log::get().of("sink");
  ASSERT_EQ(seen.size(), 150u);
  for (int i = 1; i < 150; ++i) EXPECT_LT(seen[i - 1].in, seen[i].in);  // in order, none lost
}

TEST_F(Rt, ErrorStopCarriesNodeError) {
  auto e = make_engine(rt({source("cam", 1000), node("f", "failer", {block("in", "cam.out")}, {{"fail_at", std::int64_t{3}}})}));
  RunSummary s = e->run();
  ASSERT_FALSE(s.status.ok());
  EXPECT_EQ(s.status.message().rfind("node 'f' (failer) at t=", 0), 0u) << s.status.message();
  // The third packet fails; its sequence is the source's tick index (ticks may coalesce).
  EXPECT_NE(s.status.message().find(": boom"), std::string::npos) << s.status.message();
  ASSERT_EQ(s.errors.size(), 1u);
  EXPECT_GE(s.errors[0].stamp.sequence, 2u);
  EXPECT_EQ(s.node("f")->runs, 2u);
  EXPECT_EQ(s.node("f")->errors, 1u);
}

TEST_F(Rt, PushAndSubscribe) {
  auto e = make_engine(rt({node("g", "gain", {[] {
                             InputBinding b = external("in", InputPolicy::kQueue);
                             b.queue_size = 4;
                             b.overflow = OverflowAction::kBlock;
                             return b;
                           }()},
                           {{"gain", 2.0}})}));
  std::mutex m;
  std::vector<double> got;
  ASSERT_TRUE(e->subscribe("g.out", [&](const Packet& p) {
                 std::lock_guard<std::mutex> lk(m);
                 got.push_back(p.get<Scalar>()->value);
               }).ok());
  ASSERT_TRUE(e->push("g.in", make_packet(Scalar{-1}, {})).ok());  // before start: held until start
  ASSERT_TRUE(e->start().ok());
  EXPECT_EQ(e->subscribe("g.out", [](const Packet&) {}).code(), StatusCode::kFailedPrecondition);
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(e->push("g.in", make_packet(Scalar{double(i)}, {})).ok());
  RunSummary s = e->run();  // no source: ends when the pushed work drained
  ASSERT_TRUE(s.status.ok());
  std::lock_guard<std::mutex> lk(m);
  ASSERT_EQ(got.size(), 101u);
  EXPECT_EQ(got[0], -2);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(got[i + 1], 2.0 * i);
}

TEST_F(Rt, FeedbackLoopRuns) {
  auto e = make_engine(rt({source("cam", 1000, {{"limit", std::int64_t{50}}}),
                           node("det", "logger", {block("in", "cam.out"), feedback("aux", "trk.out", ms(1000))}),
                           node("trk", "gain", {block("in", "det.out")})}));
  RunSummary s = e->run();
  ASSERT_TRUE(s.status.ok()) << s.status.message();
  EXPECT_EQ(s.node("det")->runs, 50u);
  EXPECT_EQ(s.node("trk")->runs, 50u);
  EXPECT_EQ(port(s, "det", "aux").received, 50u);
}

TEST_F(Rt, DelayedEmitsAreDelivered) {
  auto e = make_engine(rt({source("cam", 1000, {{"limit", std::int64_t{50}}}),
                           node("d", "delayer", {block("in", "cam.out")}, {{"delay_ms", 2.0}}),
                           node("sink", "logger", {block("in", "d.out")})}));
  RunSummary s = e->run();  // ends only after the last delayed packet arrived
  ASSERT_TRUE(s.status.ok()) << s.status.message();
  auto seen = Log::get().of("sink");
  ASSERT_EQ(seen.size(), 50u);
  for (const auto& x : seen) EXPECT_GE(x.now - x.stamp.capture_time, ms(2));  // never early
}

TEST_F(Rt, StopWithDelayedEmitsInFlight) {
  auto e = make_engine(rt({source("cam", 2000), node("d", "delayer", {from("in", "cam.out")}, {{"delay_ms", 500.0}}),
                           node("sink", "logger", {from("in", "d.out")})}));
  Engine* eng = e.get();
  std::atomic<int> n{0};
  ASSERT_TRUE(e->subscribe("cam.out", [&](const Packet&) {
                 if (++n == 10) eng->stop();
               }).ok());
  RunSummary s = e->run();  // pending delayed emits are dropped at shutdown, run() returns
  EXPECT_TRUE(s.status.ok());
}

TEST_F(Rt, DestroyWithoutRunAndAfterStart) {
  { auto e = make_engine(rt({source("cam", 1000), node("g", "gain", {from("in", "cam.out")})})); }
  {
    auto e = make_engine(rt({source("cam", 1000), node("g", "gain", {from("in", "cam.out")})}));
    ASSERT_TRUE(e->start().ok());
  }  // ~Engine stops the sources, drains, joins, closes
  SUCCEED();
}

}  // namespace
}  // namespace engine_test
