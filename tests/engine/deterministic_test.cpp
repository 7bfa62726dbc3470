// Engine tests under the simulated clock: every number here is computed by hand from the
// policies documented in pipeline_spec.hpp and docs/architecture.md.

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include <mcdt/config.hpp>

#include "test_nodes.hpp"

namespace engine_test {
namespace {

constexpr TimeNs ms(std::int64_t v) { return v * 1'000'000; }

class Det : public ::testing::Test {
 protected:
  void SetUp() override { Log::get().clear(); }
};

struct Collector {
  std::shared_ptr<std::vector<Packet>> v = std::make_shared<std::vector<Packet>>();
  void attach(Engine& e, const std::string& node_port) {
    auto vv = v;
    Status st = e.subscribe(node_port, [vv](const Packet& p) { vv->push_back(p); });
    ASSERT_TRUE(st.ok()) << st.message();
  }
  std::vector<double> values() const {
    std::vector<double> out;
    for (const auto& p : *v) out.push_back(p.get<Scalar>()->value);
    return out;
  }
};

// A 40 Hz camera into a detector that takes 257 ms, over 10 s: the paper's "skip frames
// while the detector is busy". Runs start at 257 ms * j (j = 0..38, 38 * 257 = 9766 ms),
// each takes the newest frame; 400 frames arrive, 39 are consumed, the last one (9975 ms)
// is still waiting at the end, so 400 - 39 - 1 = 360 are dropped. 38 runs complete
// before 10 s.
TEST_F(Det, TriggerNewestWinsDropsFramesWhileBusy) {
  NodeSpec det = node("det", "gain", {from("in", "cam.out")});
  det.service_time = ms(257);
  auto e = make_engine(pipeline({source("cam", 40), det, node("sink", "logger", {from("in", "det.out")})},
                                from_seconds(10)));
  Collector out;
  out.attach(*e, "det.out");
  RunSummary s = e->run();
  ASSERT_TRUE(s.status.ok()) << s.status.message();
  EXPECT_EQ(s.end_time, from_seconds(10));
  EXPECT_EQ(s.node("cam")->runs, 400u);
  EXPECT_EQ(s.node("cam")->emitted, 400u);
  EXPECT_EQ(s.node("det")->runs, 39u);
  EXPECT_EQ(port(s, "det", "in").received, 400u);
  EXPECT_EQ(port(s, "det", "in").dropped, 360u);
  EXPECT_EQ(s.node("det")->emitted, 39u);
  EXPECT_EQ(port(s, "sink", "in").received, 38u);
  ASSERT_EQ(out.v->size(), 38u);
  for (std::uint64_t j = 0; j < 38; ++j) {
    // The newest frame at the start of run j. At 6425 ms (j = 25) a frame and the
    // completion fall on the same instant: the completion was scheduled first, so the
    // run takes the 6400 ms frame and the 6425 ms one waits.
    const std::uint64_t seq = j == 0 ? 0 : (257 * j - 1) / 25;
    EXPECT_EQ((*out.v)[j].stamp().sequence, seq) << "run " << j;
    EXPECT_EQ((*out.v)[j].stamp().capture_time, ms(25) * static_cast<TimeNs>(seq));
  }
  // The sink sees each detection 257 ms after the run started.
  auto seen = Log::get().of("sink");
  ASSERT_EQ(seen.size(), 38u);
  EXPECT_EQ(seen[1].now, ms(514));
}

// latest: a 10 Hz trigger reads a 40 Hz side input. At t = 100 k ms the trigger's tick was
// scheduled before the side source's, so the run sees side packet 4k - 1. 40 side packets
// arrive; 9 are read, the last one is left: 30 were overwritten unread.
TEST_F(Det, LatestReadsNewestAndCountsOverwrittenUnread) {
  auto e = make_engine(pipeline({source("fast", 10), source("side", 40),
                                 node("log", "logger", {from("in", "fast.out"), from("aux", "side.out", InputPolicy::kLatest)})},
                                from_seconds(1)));
  RunSummary s = e->run();
  ASSERT_TRUE(s.status.ok());
  auto seen = Log::get().of("log");
  ASSERT_EQ(seen.size(), 10u);
  EXPECT_FALSE(seen[0].has_aux);
  for (int k = 1; k < 10; ++k) {
    ASSERT_TRUE(seen[k].has_aux);
    EXPECT_EQ(seen[k].aux, 4 * k - 1);
    EXPECT_EQ(seen[k].stamp.sequence, static_cast<std::uint64_t>(k));
  }
  EXPECT_EQ(port(s, "log", "aux").received, 40u);
  EXPECT_EQ(port(s, "log", "aux").dropped, 30u);
  EXPECT_EQ(port(s, "log", "in").dropped, 0u);
}

// A latest packet is not consumed: several runs read the same one.
TEST_F(Det, LatestStaysReadableUntilOverwritten) {
  auto e = make_engine(pipeline({source("fast", 10), source("side", 2),
                                 node("log", "logger", {from("in", "fast.out"), from("aux", "side.out", InputPolicy::kLatest)})},
                                from_seconds(1)));
  RunSummary s = e->run();
  auto seen = Log::get().of("log");
  ASSERT_EQ(seen.size(), 10u);
  EXPECT_FALSE(seen[0].has_aux);  // fast is listed first: its t=0 tick runs first
  for (int k = 1; k <= 4; ++k) EXPECT_EQ(seen[k].aux, 0) << k;
  for (int k = 5; k <= 9; ++k) EXPECT_EQ(seen[k].aux, 1) << k;  // side's 500 ms tick came first
  EXPECT_EQ(port(s, "log", "aux").received, 2u);
  EXPECT_EQ(port(s, "log", "aux").dropped, 0u);
}

// queue(3, drop_oldest) in front of a 100 ms node fed at 40 Hz for 1 s: it processes
// frames 0, 1, 5, 9, ..., 33 (10 runs); 3 wait at the end; 40 - 10 - 3 = 27 dropped.
TEST_F(Det, QueueDropOldest) {
  NodeSpec w = node("w", "gain", {queue("in", "cam.out", 3, OverflowAction::kDropOldest)});
  w.service_time = ms(100);
  auto e = make_engine(pipeline({source("cam", 40), w}, from_seconds(1)));
  Collector out;
  out.attach(*e, "w.out");
  RunSummary s = e->run();
  EXPECT_EQ(s.node("w")->runs, 10u);
  EXPECT_EQ(port(s, "w", "in").received, 40u);
  EXPECT_EQ(port(s, "w", "in").dropped, 27u);
  EXPECT_EQ(out.values(), (std::vector<double>{0, 1, 5, 9, 13, 17, 21, 25, 29}));
}

// queue(3, block): the producer's packets wait, nothing is lost, FIFO order.
TEST_F(Det, QueueBlockLosesNothing) {
  NodeSpec w = node("w", "gain", {queue("in", "cam.out", 3, OverflowAction::kBlock)});
  w.service_time = ms(100);
  auto e = make_engine(pipeline({source("cam", 40), w}, from_seconds(1)));
  Collector out;
  out.attach(*e, "w.out");
  RunSummary s = e->run();
  EXPECT_EQ(s.node("w")->runs, 10u);
  EXPECT_EQ(port(s, "w", "in").received, 40u);
  EXPECT_EQ(port(s, "w", "in").dropped, 0u);
  EXPECT_EQ(out.values(), (std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
}

// Each queued packet gets its own run, in order, when the node is free.
TEST_F(Det, QueueRunsEachPacket) {
  auto e = make_engine(pipeline({node("g", "gain", {[] {
                                    InputBinding b = external("in", InputPolicy::kQueue);
                                    b.queue_size = 8;
                                    return b;
                                  }()})},
                                std::nullopt));
  Collector out;
  out.attach(*e, "g.out");
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(e->push("g.in", make_packet(Scalar{double(i)}, {0, std::uint64_t(i), 0})).ok());
  RunSummary s = e->run();
  EXPECT_EQ(s.node("g")->runs, 5u);
  EXPECT_EQ(out.values(), (std::vector<double>{0, 1, 2, 3, 4}));
}

// sync: a and b at 10 Hz, b 3 ms late, tolerance 5 ms: every pair matches.
TEST_F(Det, SyncWithinTolerance) {
  NodeSpec b = source("b", 10);
  b.tick_offset = ms(3);
  auto e = make_engine(pipeline({source("a", 10), b, node("p", "pair", {sync("a", "a.out", ms(5)), sync("b", "b.out", ms(5))})},
                                from_seconds(1)));
  Collector out;
  out.attach(*e, "p.out");
  RunSummary s = e->run();
  ASSERT_TRUE(s.status.ok()) << s.status.message();
  EXPECT_EQ(s.node("p")->runs, 10u);
  ASSERT_EQ(out.v->size(), 10u);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(out.values()[k], 2.0 * k);
    EXPECT_EQ((*out.v)[k].stamp().capture_time, ms(100) * k);  // stamped like the group's first port
  }
  EXPECT_EQ(port(s, "p", "a").dropped + port(s, "p", "b").dropped, 0u);
}

// sync: b 30 ms late with a 5 ms tolerance: nothing ever matches; each arrival after the
// first evicts the other port's packet (10 of a, 9 of b), b's last one is left.
TEST_F(Det, SyncOutsideToleranceDropsUnmatched) {
  NodeSpec b = source("b", 10);
  b.tick_offset = ms(30);
  auto e = make_engine(pipeline({source("a", 10), b, node("p", "pair", {sync("a", "a.out", ms(5)), sync("b", "b.out", ms(5))})},
                                from_seconds(1)));
  RunSummary s = e->run();
  ASSERT_TRUE(s.status.ok()) << s.status.message();
  EXPECT_EQ(s.node("p")->runs, 0u);
  EXPECT_EQ(port(s, "p", "a").dropped, 10u);
  EXPECT_EQ(port(s, "p", "b").dropped, 9u);
}

PipelineSpec feedback_loop(std::optional<TimeNs> staleness, bool mark_feedback = true) {
  InputBinding fb = feedback("aux", "trk.out", staleness);
  if (!mark_feedback) {
    fb.feedback = false;
    fb.max_staleness.reset();
  }
  return pipeline({source("cam", 10), node("det", "logger", {from("in", "cam.out"), fb}),
                   node("trk", "gain", {from("in", "det.out")})},
                  from_seconds(1));
}

// det -> trk -> det.aux (feedback). Each run reads the track of the previous frame.
TEST_F(Det, FeedbackEdgeClosesCycle) {
  auto e = make_engine(feedback_loop(ms(150)));
  RunSummary s = e->run();
  ASSERT_TRUE(s.status.ok()) << s.status.message();
  auto seen = Log::get().of("det");
  ASSERT_EQ(seen.size(), 10u);
  EXPECT_FALSE(seen[0].has_aux);
  for (int k = 1; k < 10; ++k) {
    ASSERT_TRUE(seen[k].has_aux) << k;
    EXPECT_EQ(seen[k].aux, k - 1);
    EXPECT_EQ(seen[k].aux_stamp.capture_time, ms(100) * (k - 1));
  }
  EXPECT_EQ(s.node("det")->runs, 10u);  // feedback never triggers: one run per frame
  EXPECT_EQ(port(s, "det", "aux").received, 10u);
  EXPECT_EQ(port(s, "det", "aux").stale, 0u);
  EXPECT_EQ(port(s, "det", "aux").dropped, 0u);
}

// Tracks are 100 ms old when read; with max_staleness 50 ms every one is withheld and
// counted stale once (9 reads; the last track is never read).
TEST_F(Det, FeedbackStalenessWithheldAndCounted) {
  auto e = make_engine(feedback_loop(ms(50)));
  RunSummary s = e->run();
  auto seen = Log::get().of("det");
  ASSERT_EQ(seen.size(), 10u);
  for (const auto& x : seen) EXPECT_FALSE(x.has_aux);
  EXPECT_EQ(port(s, "det", "aux").received, 10u);
  EXPECT_EQ(port(s, "det", "aux").stale, 9u);
  EXPECT_EQ(port(s, "det", "aux").dropped, 0u);
}

TEST_F(Det, CycleWithoutFeedbackIsRejected) {
  auto e = Engine::from_spec(feedback_loop(std::nullopt, false), make_registry());
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("cycle"), std::string::npos) << e.status().message();
  EXPECT_NE(e.status().message().find("feedback"), std::string::npos) << e.status().message();
}

TEST_F(Det, InvalidSpecReportsDiagnostics) {
  auto e = Engine::from_spec(pipeline({node("x", "no_such_type")}, std::nullopt), make_registry());
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("no_such_type"), std::string::npos) << e.status().message();
}

std::vector<std::pair<std::uint64_t, Stamp>> noisy_run(std::uint64_t seed) {
  NodeSpec slow = node("slow", "gain", {from("in", "g.out")}, {{"jitter", true}});
  slow.service_time = ms(7);
  PipelineSpec spec = pipeline({source("noise", 100, {}, "noise_source"),
                                node("g", "gain", {from("in", "noise.out")}, {{"jitter", true}}), slow},
                               from_seconds(1));
  spec.seed = seed;
  auto e = make_engine(spec);
  std::vector<std::pair<std::uint64_t, Stamp>> out;
  Status st = e->subscribe("slow.out", [&](const Packet& p) {
    std::uint64_t bits;
    double v = p.get<Scalar>()->value;
    std::memcpy(&bits, &v, sizeof bits);
    out.push_back({bits, p.stamp()});
  });
  EXPECT_TRUE(st.ok());
  (void)e->run();
  return out;
}

TEST_F(Det, SameSeedSameOutputBitForBit) {
  auto a = noisy_run(42);
  auto b = noisy_run(42);
  ASSERT_EQ(a.size(), 100u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].first, b[i].first) << i;
    EXPECT_EQ(a[i].second, b[i].second) << i;
  }
  auto c = noisy_run(43);
  ASSERT_EQ(c.size(), a.size());
  EXPECT_NE(a[0].first, c[0].first);
}

// The per-node seed is FNV-1a 64 over the run seed (8 bytes little-endian) then the node
// name, documented so that other tools can reproduce a node's draws.
TEST_F(Det, NodeSeedIsPortableFnv1a) {
  auto fnv = [](std::uint64_t h, const unsigned char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
  };
  const std::uint64_t seed = 7;
  unsigned char le[8];
  for (int i = 0; i < 8; ++i) le[i] = static_cast<unsigned char>(seed >> (8 * i));
  std::uint64_t h = fnv(14695981039346656037ull, le, 8);
  const std::string name = "noise";
  h = fnv(h, reinterpret_cast<const unsigned char*>(name.data()), name.size());
  std::mt19937_64 rng(h);
  const double expected = static_cast<double>(rng() >> 11);

  PipelineSpec spec = pipeline({source("noise", 10, {}, "noise_source")}, from_millis(50));
  spec.seed = seed;
  auto e = make_engine(spec);
  Collector out;
  out.attach(*e, "noise.out");
  (void)e->run();
  ASSERT_EQ(out.v->size(), 1u);
  EXPECT_EQ(out.values()[0], expected);
}

TEST_F(Det, DidNotRunCountedApartFromRuns) {
  auto e = make_engine(pipeline({source("cam", 10), node("skip", "skipper", {from("in", "cam.out")})}, from_seconds(1)));
  Collector out;
  out.attach(*e, "skip.out");
  RunSummary s = e->run();
  EXPECT_EQ(s.node("skip")->runs, 5u);
  EXPECT_EQ(s.node("skip")->did_not_run, 5u);
  EXPECT_EQ(s.node("skip")->errors, 0u);
  EXPECT_EQ(out.values(), (std::vector<double>{0, 2, 4, 6, 8}));
}

TEST_F(Det, ErrorPolicyStopNamesNodeAndStamp) {
  auto e = make_engine(pipeline({source("cam", 10), node("f", "failer", {from("in", "cam.out")}, {{"fail_at", std::int64_t{3}}}),
                                 node("sink", "logger", {from("in", "f.out")})},
                                from_seconds(1)));
  RunSummary s = e->run();
  ASSERT_FALSE(s.status.ok());
  EXPECT_EQ(s.status.code(), StatusCode::kInternal);
  EXPECT_EQ(s.status.message(), "node 'f' (failer) at t=0.200 s seq 2: boom");
  ASSERT_EQ(s.errors.size(), 1u);
  EXPECT_EQ(s.errors[0].node, "f");
  EXPECT_EQ(s.errors[0].type, "failer");
  EXPECT_EQ(s.errors[0].stamp.sequence, 2u);
  EXPECT_EQ(s.errors[0].str(), s.status.message());
  EXPECT_EQ(s.node("f")->runs, 2u);
  EXPECT_EQ(s.node("f")->errors, 1u);
  EXPECT_EQ(port(s, "sink", "in").received, 2u);
  EXPECT_EQ(s.end_time, ms(200));
}

TEST_F(Det, ErrorPolicyContinueRecordsAndKeepsGoing) {
  NodeSpec f = node("f", "failer", {from("in", "cam.out")}, {{"fail_at", std::int64_t{3}}, {"throw", true}});
  f.on_error = ErrorPolicy::kContinue;  // per-node override of the default kStop
  auto e = make_engine(pipeline({source("cam", 10), f, node("sink", "logger", {from("in", "f.out")})}, from_seconds(1)));
  RunSummary s = e->run();
  ASSERT_TRUE(s.status.ok()) << s.status.message();
  EXPECT_EQ(s.node("f")->runs, 9u);
  EXPECT_EQ(s.node("f")->errors, 1u);
  ASSERT_EQ(s.errors.size(), 1u);
  EXPECT_NE(s.errors[0].str().find("node 'f' (failer) at t=0.200 s seq 2: process() threw kaboom"), std::string::npos)
      << s.errors[0].str();
  EXPECT_EQ(port(s, "sink", "in").received, 9u);
  EXPECT_EQ(s.end_time, from_seconds(1));
}

TEST_F(Det, PipelineLevelContinue) {
  PipelineSpec spec = pipeline({source("cam", 10), node("f", "failer", {from("in", "cam.out")},
                                                           {{"fail_at", std::int64_t{3}}, {"every", true}})},
                               from_seconds(1));
  spec.on_error = ErrorPolicy::kContinue;
  RunSummary s = make_engine(spec)->run();
  ASSERT_TRUE(s.status.ok());
  EXPECT_EQ(s.node("f")->runs, 2u);
  EXPECT_EQ(s.node("f")->errors, 8u);
  EXPECT_EQ(s.errors.size(), 8u);
}

TEST_F(Det, EmitOnUnknownPortIsAnError) {
  auto e = make_engine(pipeline({source("cam", 10), node("b", "bad_emit", {from("in", "cam.out")})}, from_seconds(1)));
  RunSummary s = e->run();
  ASSERT_FALSE(s.status.ok());
  EXPECT_NE(s.status.message().find("unknown output port 'outt'"), std::string::npos) << s.status.message();
  EXPECT_NE(s.status.message().find("node 'b' (bad_emit)"), std::string::npos);
}

TEST_F(Det, OpenFailureFailsStartNamingTheNode) {
  auto e = make_engine(pipeline({node("cam0", "bad_open")}, from_seconds(1)));
  Status st = e->start();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), StatusCode::kUnavailable);
  EXPECT_NE(st.message().find("node 'cam0' (bad_open)"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("/dev/video9"), std::string::npos);
  RunSummary s = e->run();
  EXPECT_FALSE(s.status.ok());
}

TEST_F(Det, PushAndSubscribe) {
  auto e = make_engine(pipeline({node("gain", "gain", {external("in")}, {{"gain", 2.0}}),
                                 node("sink", "logger", {from("in", "gain.out")})},
                                std::nullopt));
  Collector out, delivered;
  out.attach(*e, "gain.out");
  delivered.attach(*e, "sink.in");  // an input port: packets as delivered
  for (int i = 1; i <= 3; ++i)
    ASSERT_TRUE(e->push("gain.in", make_packet(Scalar{double(i)}, {ms(i), std::uint64_t(i), 0})).ok());
  RunSummary s = e->run();
  ASSERT_TRUE(s.status.ok());
  EXPECT_EQ(out.values(), (std::vector<double>{2, 4, 6}));
  EXPECT_EQ(delivered.values(), (std::vector<double>{2, 4, 6}));
  EXPECT_EQ((*out.v)[2].stamp().sequence, 3u);
  EXPECT_EQ(s.node("gain")->runs, 3u);
  EXPECT_EQ(port(s, "sink", "in").received, 3u);
}

TEST_F(Det, PushAndSubscribeErrors) {
  auto e = make_engine(pipeline({node("gain", "gain", {external("in")}), node("sink", "logger", {from("in", "gain.out")})},
                                std::nullopt));
  Status st = e->push("sink.in", make_packet(Scalar{1}, {}));
  EXPECT_EQ(st.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(st.message().find("gain.in"), std::string::npos) << st.message();
  st = e->push("gian.in", make_packet(Scalar{1}, {}));
  EXPECT_EQ(st.code(), StatusCode::kNotFound);
  EXPECT_NE(st.message().find("did you mean 'gain'"), std::string::npos) << st.message();
  st = e->subscribe("gain.ot", [](const Packet&) {});
  EXPECT_EQ(st.code(), StatusCode::kNotFound);
  EXPECT_NE(st.message().find("did you mean 'out'"), std::string::npos) << st.message();
  st = e->subscribe("gain", [](const Packet&) {});
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
}

TEST_F(Det, EmitAfterDelaysDelivery) {
  auto e = make_engine(pipeline({source("cam", 10), node("d", "delayer", {from("in", "cam.out")}, {{"delay_ms", 50.0}}),
                                 node("log", "logger", {from("in", "d.out")})},
                                from_seconds(1)));
  (void)e->run();
  auto seen = Log::get().of("log");
  ASSERT_EQ(seen.size(), 10u);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(seen[k].now, ms(100) * k + ms(50));
    EXPECT_EQ(seen[k].stamp.capture_time, ms(100) * k);  // outputs keep the input's stamp
  }
}

TEST_F(Det, SetServiceTimeOverridesPerRun) {
  auto e = make_engine(pipeline({source("cam", 10), node("g", "gain", {from("in", "cam.out")}, {{"service_ms", 30.0}}),
                                 node("log", "logger", {from("in", "g.out")})},
                                from_seconds(1)));
  (void)e->run();
  auto seen = Log::get().of("log");
  ASSERT_EQ(seen.size(), 10u);
  EXPECT_EQ(seen[3].now, ms(330));
}

TEST_F(Det, RobotFilterAndFanIn) {
  NodeSpec r1 = source("r1", 10), r2 = source("r2", 10);
  r1.robot_id = 1;
  r2.robot_id = 2;
  auto both = [](RobotFilter f) {
    InputBinding a = from("in", "r1.out"), b = from("in", "r2.out");
    a.accept = b.accept = f;
    return std::vector<InputBinding>{a, b};
  };
  NodeSpec own = node("own", "logger", both(RobotFilter::kOwn));
  NodeSpec others = node("others", "logger", both(RobotFilter::kOthers));
  NodeSpec all = node("all", "logger", both(RobotFilter::kAll));
  own.robot_id = others.robot_id = all.robot_id = 1;
  auto e = make_engine(pipeline({r1, r2, own, others, all}, from_seconds(1)));
  RunSummary s = e->run();
  EXPECT_EQ(port(s, "own", "in").received, 10u);
  EXPECT_EQ(port(s, "others", "in").received, 10u);
  EXPECT_EQ(port(s, "all", "in").received, 20u);
  EXPECT_EQ(s.node("all")->runs, 20u);  // zero-time fan-in: each packet its own run, none dropped
  for (const auto& x : Log::get().of("own")) EXPECT_EQ(x.stamp.robot_id, 1u);
  for (const auto& x : Log::get().of("others")) EXPECT_EQ(x.stamp.robot_id, 2u);
}

TEST_F(Det, EndOfStreamEndsTheRun) {
  auto e = make_engine(pipeline({source("cam", 10, {{"limit", std::int64_t{5}}}), node("log", "logger", {from("in", "cam.out")})},
                                std::nullopt));
  RunSummary s = e->run();
  ASSERT_TRUE(s.status.ok());
  EXPECT_EQ(s.node("cam")->runs, 5u);
  EXPECT_EQ(s.end_time, ms(400));
  auto seen = Log::get().of("log");
  ASSERT_EQ(seen.size(), 5u);
  EXPECT_TRUE(seen.front().has_in);
}

TEST_F(Det, TicksHaveFreshStampsWithoutDrift) {
  NodeSpec cam = source("cam", 30);
  cam.tick_offset = ms(5);
  cam.robot_id = 3;
  auto e = make_engine(pipeline({cam}, from_seconds(100)));
  Collector out;
  out.attach(*e, "cam.out");
  (void)e->run();
  ASSERT_EQ(out.v->size(), 3000u);
  const Stamp& last = out.v->back().stamp();
  EXPECT_EQ(last.sequence, 2999u);
  EXPECT_EQ(last.robot_id, 3u);
  EXPECT_EQ(last.capture_time, ms(5) + 99'966'666'667);  // round(2999 / 30 s)
}

TEST_F(Det, StepAndRunUntil) {
  auto e = make_engine(pipeline({source("cam", 10), node("log", "logger", {from("in", "cam.out")})}, from_seconds(1)));
  ASSERT_TRUE(e->run_until(ms(250)).ok());
  EXPECT_EQ(Log::get().of("log").size(), 3u);
  EXPECT_EQ(e->now(), ms(250));
  ASSERT_TRUE(e->step().ok());
  EXPECT_EQ(Log::get().of("log").size(), 4u);
  EXPECT_EQ(e->now(), ms(300));
  RunSummary s = e->run();
  EXPECT_EQ(s.node("log")->runs, 10u);
  EXPECT_EQ(e->step().code(), StatusCode::kFailedPrecondition);
}

TEST_F(Det, StepReportsNothingLeft) {
  auto e = make_engine(pipeline({node("gain", "gain", {external("in")})}, std::nullopt));
  EXPECT_EQ(e->step().code(), StatusCode::kOutOfRange);
}

TEST_F(Det, ProgressCallback) {
  auto e = make_engine(pipeline({source("cam", 1000)}, from_seconds(50)));
  int calls = 0;
  e->set_progress_callback([&](const Progress& p) {
    ++calls;
    EXPECT_EQ(p.duration, from_seconds(50));
  }, 1e-9);
  (void)e->run();
  EXPECT_GT(calls, 0);
}

// The YAML loader and the engine agree on the policies (default trigger on the first input).
TEST_F(Det, FromLoadedYaml) {
  auto reg = make_registry();
  Diagnostics d;
  auto spec = load_config_string(R"(
pipeline: yaml_test
mode: deterministic
duration_s: 10
nodes:
  - name: cam
    plugin: counter
    tick_hz: 40
  - name: det
    plugin: gain
    service_time_ms: 257
    inputs:
      in: cam.out
)",
                                 "<test>", *reg, d);
  ASSERT_TRUE(spec.ok()) << spec.status().message() << "\n" << d.str();
  auto e = Engine::from_spec(std::move(*spec), reg);
  ASSERT_TRUE(e.ok()) << e.status().message();
  RunSummary s = (*e)->run();
  EXPECT_EQ(s.node("det")->runs, 39u);
  EXPECT_EQ(port(s, "det", "in").dropped, 360u);
}

TEST_F(Det, FromStringReportsDiagnostics) {
  EngineOptions o;
  o.load_default_plugins = false;
  auto e = Engine::from_string("pipeline: x\nnodes:\n  - name: a\n    plugin: not_a_plugin\n", o);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("not_a_plugin"), std::string::npos) << e.status().message();
}

}  // namespace
}  // namespace engine_test
