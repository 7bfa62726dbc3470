// Typed ports and what the engine does with a node's port misuse and did-not-run
// reasons, under the simulated clock (counts computed by hand from the 10 Hz counter:
// one run per value 0, 1, 2, ...).

#include <gtest/gtest.h>

#include <type_traits>

#include <mcdt/messages/detections.hpp>
#include <mcdt/testing/node_runner.hpp>

#include "test_nodes.hpp"

namespace engine_test {
namespace {

class Ports : public ::testing::Test {
 protected:
  void SetUp() override { Log::get().clear(); }
};

// A port constant fixes the payload type: emitting another type does not compile.
template <class Port, class Value, class = void>
struct CanEmit : std::false_type {};
template <class Port, class Value>
struct CanEmit<Port, Value,
               std::void_t<decltype(std::declval<ProcessContext&>().emit(std::declval<const Port&>(),
                                                                         std::declval<Value>()))>>
    : std::true_type {};
static_assert(CanEmit<Output<Scalar>, Scalar>::value, "a Scalar goes out on an Output<Scalar>");
static_assert(!CanEmit<Output<Scalar>, Detections>::value, "a Detections does not");
static_assert(std::is_same_v<decltype(std::declval<const ProcessContext&>().get(Picky::kIn)), const Scalar*>,
              "get(kIn) is typed by the port");

TEST_F(Ports, TypedPortsDeclareWhatProcessUses) {
  const NodeDescriptor d = Picky::describe();
  ASSERT_EQ(d.inputs().size(), 1u);
  EXPECT_EQ(d.inputs()[0].name, "in");
  EXPECT_EQ(d.inputs()[0].type_id, message_type<Scalar>().id());
  ASSERT_EQ(d.outputs().size(), 1u);
  EXPECT_EQ(d.outputs()[0].name, "out");
}

TEST_F(Ports, ReadingAnUndeclaredPortFailsNamingNodeAndPort) {
  auto e = make_engine(pipeline({source("cam", 10), node("reader", "bad_read", {from("in", "cam.out")})}, from_seconds(1)));
  RunSummary s = e->run();
  ASSERT_FALSE(s.status.ok());
  EXPECT_NE(s.status.message().find("node 'reader' (bad_read)"), std::string::npos) << s.status.message();
  EXPECT_NE(s.status.message().find("undeclared input port 'inn'"), std::string::npos) << s.status.message();
  EXPECT_EQ(s.node("reader")->errors, 1u);  // the default policy stops at the first one
  EXPECT_EQ(s.node("reader")->did_not_run, 0u);
}

TEST_F(Ports, NodeRunnerFailsAnUndeclaredReadLikeTheEngine) {
  auto r = mcdt::testing::NodeRunner::create<BadRead>();
  ASSERT_TRUE(r.open({}, NodeContext{"mav1/reader", "", 1, 0, true}).ok());
  r.set_input("in", Scalar{1});
  const Status st = r.process();
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("node 'mav1/reader' (bad_read)"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("undeclared input port 'inn'"), std::string::npos) << st.message();
}

TEST_F(Ports, NodeRunnerTakesTypedPorts) {
  auto r = mcdt::testing::NodeRunner::create<Picky>();
  ASSERT_TRUE(r.open().ok());
  r.set_input(Picky::kIn, Scalar{6}, Stamp{from_seconds(1), 6, 0});
  ASSERT_TRUE(r.process().ok());
  ASSERT_NE(r.last(Picky::kOut), nullptr);
  EXPECT_EQ(r.last(Picky::kOut)->value, 6.0);
  EXPECT_EQ(r.outputs(Picky::kOut).size(), 1u);
  r.set_input(Picky::kIn, Scalar{3});
  ASSERT_TRUE(r.process().ok());
  EXPECT_TRUE(r.last_did_not_run());
  EXPECT_EQ(r.last_did_not_run_reason(), "odd");
}

// Values 0..9: odd 1 3 5 7 9 (5), multiple of four 0 4 8 (3), kept 2 6 (2).
TEST_F(Ports, DidNotRunReasonsAreCountedAndReported) {
  auto e = make_engine(pipeline({source("cam", 10), node("picky", "picky", {from("in", "cam.out")})}, from_seconds(1)));
  RunSummary s = e->run();
  ASSERT_TRUE(s.status.ok()) << s.status.message();
  const NodeStats& n = *s.node("picky");
  EXPECT_EQ(n.runs, 2u);
  EXPECT_EQ(n.did_not_run, 8u);
  ASSERT_EQ(n.did_not_run_reasons.size(), 2u);
  EXPECT_EQ(n.did_not_run_reasons[0].reason, "odd");
  EXPECT_EQ(n.did_not_run_reasons[0].count, 5u);
  EXPECT_EQ(n.did_not_run_reasons[1].reason, "multiple of four");
  EXPECT_EQ(n.did_not_run_reasons[1].count, 3u);
  EXPECT_TRUE(s.node("cam")->did_not_run_reasons.empty());
}

// 30 values, each its own reason: the first 16 texts are kept (one each), the other 14
// are counted together; the summary shows the top 5.
TEST_F(Ports, DistinctReasonsAreCappedAndTheRestCountedTogether) {
  auto e = make_engine(pipeline({source("cam", 10), node("picky", "picky", {from("in", "cam.out")}, {{"name_value", true}})},
                                from_seconds(3)));
  RunSummary s = e->run();
  ASSERT_TRUE(s.status.ok()) << s.status.message();
  const NodeStats& n = *s.node("picky");
  EXPECT_EQ(n.did_not_run, 30u);
  ASSERT_EQ(n.did_not_run_reasons.size(), NodeStats::kTopReasons);
  EXPECT_EQ(n.did_not_run_reasons[0].reason, "(other reasons)");
  EXPECT_EQ(n.did_not_run_reasons[0].count, 30u - 16u);
  for (std::size_t i = 1; i < NodeStats::kTopReasons; ++i) {
    EXPECT_EQ(n.did_not_run_reasons[i].reason, "value " + std::to_string(i - 1));
    EXPECT_EQ(n.did_not_run_reasons[i].count, 1u);
  }
}

}  // namespace
}  // namespace engine_test
