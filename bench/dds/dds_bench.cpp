// The dds transport's costs (docs/distributed.md, "Measured"):
//   - bytes per measurement on the wire (CDR payload, what the paper shares instead of images)
//   - encode and decode time
//   - publish-to-take latency, p50/p99: to a participant in another process (a forked
//     echo process, loopback UDP) and to one in the same process (Cyclone's local delivery)
//   - messages per second with 16 publishing participants
//
//   build/bin/mcdt_dds_bench
//   scripts/make_dds_security.sh /tmp/sec 1 2 &&
//     MCDT_DDS_BENCH_SECURITY=/tmp/sec build/bin/mcdt_dds_bench --benchmark_filter=Latency
//
// Everything runs on loopback (127.0.0.1, no multicast), domain from the pid.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <thread>

#include <benchmark/benchmark.h>
#include <dds/ddsi/ddsi_cdrstream.h>

#include "bridge_stats.hpp"
#include "dds_endpoint.hpp"
#include "wire_clock.hpp"
#include "wire_codec.hpp"

namespace dds = mcdt::transport::dds;

namespace {

int taken(const mcdt::Result<int>& r) { return r.ok() ? *r : 0; }

using Clock = std::chrono::steady_clock;
const std::uint32_t kDomain = 1 + static_cast<std::uint32_t>(getpid() * 7 + 33) % 200;
const std::string kTeam = "bench-" + std::to_string(getpid());

mcdt::WorldMeasurements measurements(int n, bool box) {
  mcdt::WorldMeasurements m;
  m.robot_id = 1;
  m.robot_pose.covariance.setIdentity();
  for (int i = 0; i < n; ++i) {
    mcdt::WorldMeasurement w;
    w.z = {1.0 + i, 2, 0.85};
    w.covariance = Eigen::Matrix3d::Identity() * 0.3;
    if (box) {
      mcdt::geometry::BoxObservation b;
      b.box = {400, 520, 600, 640};
      b.edge_variances = {9, 16, 4, 25};
      b.intrinsics = mcdt::geometry::CameraIntrinsics::reference_simulated();
      b.mount = mcdt::geometry::CameraMount::reference();
      b.pose.pose.position = {1, 2, 8};
      b.linearization_pose = b.pose.pose;
      w.box = b;
    }
    m.measurements.push_back(w);
  }
  return m;
}

std::uint32_t cdr_bytes(const mcdt_wire_WorldMeasurements& s) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, CDR_ENC_VERSION_1);
  dds_stream_write(&os, reinterpret_cast<const char*>(&s), mcdt_wire_WorldMeasurements_desc.m_ops);
  const std::uint32_t n = os.m_index + 4;  // + the encapsulation header
  dds_ostream_fini(&os);
  return n;
}

void BM_EncodeAndWireBytes(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool box = state.range(1) != 0;
  const auto m = measurements(n, box);
  std::uint32_t bytes = 0;
  for (auto _ : state) {
    auto e = dds::encode_measurements(m, mcdt::Stamp{dds::unix_now_ns(), 1, 1}, dds::unix_now_ns(), kTeam);
    bytes = cdr_bytes(e->sample);
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["cdr_bytes"] = bytes;
  state.counters["bytes_per_measurement"] = n ? double(bytes) / n : double(bytes);
}
BENCHMARK(BM_EncodeAndWireBytes)->Args({0, 0})->Args({1, 0})->Args({1, 1})->Args({4, 1});

void BM_Decode(benchmark::State& state) {
  const auto m = measurements(1, state.range(0) != 0);
  auto e = dds::encode_measurements(m, mcdt::Stamp{dds::unix_now_ns(), 1, 1}, dds::unix_now_ns(), kTeam);
  const dds::WireLimits limits{kTeam, 2, {1}, 32};
  for (auto _ : state) benchmark::DoNotOptimize(dds::decode_measurements(e->sample, limits));
}
BENCHMARK(BM_Decode)->Arg(0)->Arg(1);

/// MCDT_DDS_BENCH_SECURITY=DIR (scripts/make_dds_security.sh DIR 1 2) runs the latency
/// benchmarks under DDS Security: this process is robot 1, the echo process robot 2.
std::string security_dir() {
  const char* d = std::getenv("MCDT_DDS_BENCH_SECURITY");
  return d ? d : "";
}

std::unique_ptr<dds::Endpoint> open_endpoint(const std::string& topic, bool reliable = true, int depth = 64,
                                             std::uint32_t robot = 1) {
  dds::EndpointOptions o;
  o.security_dir = security_dir();
  o.security_robot_id = robot;
  o.domain_id = kDomain;
  o.team = kTeam;
  o.topic = topic;
  o.reliable = reliable;
  o.history_depth = depth;
  auto ep = dds::Endpoint::open(&mcdt_wire_WorldMeasurements_desc, o);
  if (!ep) {
    std::fprintf(stderr, "%s\n", ep.status().message().c_str());
    std::exit(1);
  }
  return std::move(*ep);
}

bool wait_matched(dds::Endpoint& ep, int n) {
  const auto end = Clock::now() + std::chrono::seconds(10);
  while (ep.matched_writers() < n && Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return ep.matched_writers() >= n;
}

/// One sample out on `out`, busy-polls `in` until a sample comes back; returns ms.
double one_trip(dds::Endpoint& out, dds::Endpoint& in, const mcdt::WorldMeasurements& m) {
  auto e = dds::encode_measurements(m, mcdt::Stamp{dds::unix_now_ns(), 1, 1}, dds::unix_now_ns(), kTeam);
  const auto t0 = Clock::now();
  (void)out.write(&e->sample);
  int got = 0;
  while (got == 0 && Clock::now() - t0 < std::chrono::seconds(1))
    got = taken(in.take(8, [](const void*) {}));
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void report_latency(benchmark::State& state, std::vector<double>& ms, double divide) {
  for (double& x : ms) x /= divide;
  state.counters["p50_ms"] = dds::quantile(ms, 0.5);
  state.counters["p99_ms"] = dds::quantile(ms, 0.99);
}

/// To the echo process and back, halved: the one-way latency to another process.
void BM_LatencyCrossProcess(benchmark::State& state) {
  auto ping = open_endpoint("mcdt_bench_ping"), pong = open_endpoint("mcdt_bench_pong");
  if (!wait_matched(*pong, 1)) state.SkipWithError("the echo process was not discovered");
  const auto m = measurements(1, true);
  std::vector<double> ms;
  for (auto _ : state) ms.push_back(one_trip(*ping, *pong, m));
  report_latency(state, ms, 2.0);
}
BENCHMARK(BM_LatencyCrossProcess)->Iterations(2000)->UseRealTime();

/// Two participants of this process: Cyclone delivers locally.
void BM_LatencyInProcess(benchmark::State& state) {
  auto a = open_endpoint("mcdt_bench_local"), b = open_endpoint("mcdt_bench_local");
  wait_matched(*b, 1);
  const auto m = measurements(1, true);
  std::vector<double> ms;
  for (auto _ : state) ms.push_back(one_trip(*a, *b, m));
  report_latency(state, ms, 1.0);
}
BENCHMARK(BM_LatencyInProcess)->Iterations(2000)->UseRealTime();

/// 16 participants publish one measurement each per round (best effort); one
/// participant takes everything. Items = samples received.
void BM_Throughput16Publishers(benchmark::State& state) {
  std::vector<std::unique_ptr<dds::Endpoint>> pubs;
  for (int i = 0; i < 16; ++i) pubs.push_back(open_endpoint("mcdt_bench_many", false, 64));
  auto sub = open_endpoint("mcdt_bench_many", false, 64);
  wait_matched(*sub, 16);
  std::vector<std::unique_ptr<dds::EncodedMeasurements>> samples;
  for (std::uint32_t i = 0; i < 16; ++i) samples.push_back(dds::encode_measurements(measurements(1, true), mcdt::Stamp{1, 1, i + 1}, 1, kTeam));
  std::int64_t received = 0, sent = 0;
  for (auto _ : state) {
    for (int i = 0; i < 16; ++i) (void)pubs[i]->write(&samples[i]->sample);
    sent += 16;
    received += taken(sub->take(1024, [](const void*) {}));
  }
  received += taken(sub->take(100000, [](const void*) {}));
  state.SetItemsProcessed(received);
  state.counters["delivered_fraction"] = sent ? double(received) / double(sent) : 0.0;
}
BENCHMARK(BM_Throughput16Publishers)->UseRealTime()->MinTime(2.0);

/// The echo process: republishes every ping as a pong until killed.
[[noreturn]] void echo_forever() {
  auto ping = open_endpoint("mcdt_bench_ping", true, 64, 2), pong = open_endpoint("mcdt_bench_pong", true, 64, 2);
  for (;;) {
    (void)ping->take(64, [&](const void* s) { (void)pong->write(s); });
    std::this_thread::yield();
  }
}

}  // namespace

int main(int argc, char** argv) {
  const pid_t echo = fork();  // before this process creates any DDS entity
  if (echo == 0) echo_forever();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  kill(echo, SIGKILL);
  waitpid(echo, nullptr, 0);
  return 0;
}
