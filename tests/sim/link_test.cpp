// Links: delays with jitter, loss at the configured rate, fault injection.

#include <cmath>

#include <gtest/gtest.h>

#include <mcdt/messages/world_measurement.hpp>
#include <mcdt/testing/node_runner.hpp>

#include "link_node.hpp"

namespace {

using mcdt::testing::NodeRunner;

TEST(MeasurementLink, DelaysByLatencyPlusHalfNormalJitter) {
  auto r = NodeRunner::create<mcdt::transport::MeasurementLink>();
  mcdt::NodeContext ctx;
  ctx.seed = 5;
  ASSERT_TRUE(r.open({{"latency_ms", 20.0}, {"jitter_ms", 10.0}}, ctx).ok());
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    r.set_input("in", mcdt::WorldMeasurements{}, mcdt::Stamp{i, std::uint64_t(i), 2});
    ASSERT_TRUE(r.process().ok());
  }
  const auto& delays = r.emit_delays("out");
  ASSERT_EQ(delays.size(), std::size_t(n));
  double sum = 0;
  for (auto d : delays) {
    EXPECT_GE(d, mcdt::from_millis(20));
    sum += mcdt::seconds(d) * 1e3;
  }
  // E[20 + 10 |N(0,1)|] = 20 + 10 sqrt(2/pi) ms; the std of the mean is 6 ms / sqrt(n).
  EXPECT_NEAR(sum / n, 20 + 10 * std::sqrt(2 / M_PI), 0.2);
  EXPECT_EQ(r.outputs("out")[17].stamp().sequence, 17u);  // stamps travel unchanged
}

TEST(MeasurementLink, LosesPacketsAtTheConfiguredRate) {
  auto r = NodeRunner::create<mcdt::transport::MeasurementLink>();
  ASSERT_TRUE(r.open({{"loss", 0.25}}).ok());
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    r.set_input("in", mcdt::WorldMeasurements{}, mcdt::Stamp{i, std::uint64_t(i), 2});
    ASSERT_TRUE(r.process().ok());
  }
  const double lost = double(r.did_not_run_count()) / n;
  EXPECT_NEAR(lost, 0.25, 4 * std::sqrt(0.25 * 0.75 / n));
  EXPECT_EQ(r.outputs("out").size() + r.did_not_run_count(), std::size_t(n));
}

TEST(MeasurementLink, FaultInjectionSilencesOneRobotFromAGivenTime) {
  auto r = NodeRunner::create<mcdt::transport::MeasurementLink>();
  ASSERT_TRUE(r.open({{"drop_from_robot", std::int64_t{2}}, {"drop_after_s", 1.0}}).ok());
  int forwarded_2 = 0, forwarded_1 = 0;
  for (int i = 0; i < 40; ++i) {
    const std::uint32_t robot = 1 + i % 2;
    r.clear_outputs();
    r.set_input("in", mcdt::WorldMeasurements{}, mcdt::Stamp{mcdt::from_seconds(0.05 * i), std::uint64_t(i), robot});
    ASSERT_TRUE(r.process().ok());
    if (!r.outputs("out").empty()) (robot == 2 ? forwarded_2 : forwarded_1)++;
  }
  EXPECT_EQ(forwarded_1, 20);
  EXPECT_EQ(forwarded_2, 10);  // robot 2's packets before t = 1 s only
}

}  // namespace
