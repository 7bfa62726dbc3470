// Engine benchmarks: a source feeding a chain of N pass-through nodes.
//
//   BM_DeterministicChain/N  simulated clock, 1 MHz source: wall ns per hop
//   BM_RealtimeLatency/N     realtime, 10 kHz source stamped with the steady clock; the
//                            last node's subscriber measures source-to-end latency:
//                            median and p99 per hop (ns)
//   BM_RealtimeThroughput/N  realtime, packets pushed into queue(1024, block) as fast as
//                            the chain takes them: packets/s and ns per hop
//
// Every benchmark reports allocs_per_packet: heap allocations (global operator new is
// counted) between the 1000th and the last packet, divided by the packets in between;
// 0 means the steady state does not allocate.
//
//   cmake --build build -j2 --target mcdt_engine_bench
//   build/bin/mcdt_engine_bench --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <new>
#include <vector>

#include <mcdt/engine.hpp>
#include <mcdt/messages/scalar.hpp>
#include <mcdt/plugin.hpp>

// ---- allocation counter ------------------------------------------------------------------
static std::atomic<std::uint64_t> g_allocs{0};
void* operator new(std::size_t n) {
  g_allocs.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_allocs.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n ? n : 1);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace mcdt;

TimeNs steady() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Ticking source: re-emits one preallocated payload with a fresh stamp (no allocation).
class BenchSource : public Node {
 public:
  static NodeDescriptor describe() {
    return NodeDescriptor("bench_source", NodeKind::kSource, "Preallocated packets.")
        .output<Scalar>("out", "value")
        .param(ParamSpec::Int("limit").def(0).at_least(0.0).doc("packets (0: no end)"));
  }
  Status open(const Params& p, const NodeContext&) override {
    limit_ = p.get_or<std::int64_t>("limit", 0);
    pkt_ = make_packet(Scalar{1.0}, Stamp{});
    return OkStatus();
  }
  Status process(ProcessContext& ctx) override {
    ctx.emit_packet("out", pkt_.restamped(Stamp{ctx.now(), ctx.stamp().sequence, 0}));
    if (limit_ > 0 && ++n_ >= limit_) ctx.end_of_stream();
    return OkStatus();
  }

 private:
  Packet pkt_;
  std::int64_t limit_ = 0, n_ = 0;
};

/// Pass-through: forwards its input packet (same payload, same stamp).
class Pass : public Node {
 public:
  static NodeDescriptor describe() {
    return NodeDescriptor("pass", NodeKind::kFilter, "Forwards.").input<Scalar>("in", "v").output<Scalar>("out", "v");
  }
  Status process(ProcessContext& ctx) override {
    ctx.emit_packet("out", ctx.input("in"));
    return OkStatus();
  }
};

std::shared_ptr<PluginRegistry> registry() {
  static auto reg = [] {
    auto r = std::make_shared<PluginRegistry>();
    PluginManifest m{"bench", "engine bench nodes", {}};
    PluginBuilder(m).add<BenchSource>().add<Pass>();
    r->add_static(std::move(m));
    return r;
  }();
  return reg;
}

PipelineSpec chain(int n, SchedulerMode mode, double hz, std::int64_t limit, bool external_queue) {
  PipelineSpec s;
  s.name = "chain";
  s.mode = mode;
  s.executors = {ExecutorSpec{"default", 1, {}}};
  if (!external_queue) {
    NodeSpec src;
    src.name = "src";
    src.type = "bench_source";
    src.tick_hz = hz;
    src.params.set("limit", limit);
    s.nodes.push_back(src);
  }
  for (int i = 0; i < n; ++i) {
    NodeSpec p;
    p.name = "p" + std::to_string(i);
    p.type = "pass";
    InputBinding b;
    b.port = "in";
    if (i == 0 && external_queue) {
      b.external = true;
      b.policy = InputPolicy::kQueue;
      b.queue_size = 1024;
      b.overflow = OverflowAction::kBlock;
    } else {
      b.from_node = i == 0 ? "src" : "p" + std::to_string(i - 1);
      b.from_port = "out";
      b.policy = InputPolicy::kTrigger;
    }
    p.inputs.push_back(b);
    s.nodes.push_back(p);
  }
  return s;
}

/// Records latencies and the allocation counter at the 1000th and the last packet.
struct Probe {
  std::vector<TimeNs> lat;
  std::uint64_t count = 0, allocs_at_1000 = 0, allocs_last = 0, count_last = 0;
  explicit Probe(std::size_t n) { lat.reserve(n + 16); }
  void on(const Packet& p, bool latency) {
    ++count;
    if (latency && lat.size() < lat.capacity()) lat.push_back(steady() - p.stamp().capture_time);
    if (count == 1000) allocs_at_1000 = g_allocs.load(std::memory_order_relaxed);
    if (count > 1000) {
      allocs_last = g_allocs.load(std::memory_order_relaxed);
      count_last = count;
    }
  }
  double allocs_per_packet() const {
    return count_last > 1000 ? double(allocs_last - allocs_at_1000) / double(count_last - 1000) : -1.0;
  }
};

void BM_DeterministicChain(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::int64_t packets = 200'000;
  double allocs = 0;
  std::uint64_t hops = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto e = Engine::from_spec(chain(n, SchedulerMode::kDeterministic, 1e6, packets, false), registry());
    if (!e) {
      state.SkipWithError(e.status().message().c_str());
      return;
    }
    Probe probe(0);
    (void)(*e)->subscribe("p" + std::to_string(n - 1) + ".out", [&](const Packet& p) { probe.on(p, false); });
    (void)(*e)->start();
    state.ResumeTiming();
    RunSummary s = (*e)->run();
    state.PauseTiming();
    if (probe.count != static_cast<std::uint64_t>(packets)) state.SkipWithError("lost packets");
    allocs = probe.allocs_per_packet();
    hops += static_cast<std::uint64_t>(packets) * n;
    e->reset();
    state.ResumeTiming();
  }
  state.counters["ns_per_hop"] = benchmark::Counter(double(hops), benchmark::Counter::kIsRate |
                                                                      benchmark::Counter::kInvert);
  state.counters["hops_per_s"] = benchmark::Counter(double(hops), benchmark::Counter::kIsRate);
  state.counters["allocs_per_packet"] = allocs;
}

void BM_RealtimeLatency(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::int64_t packets = 10'000;  // 1 s at 10 kHz
  double allocs = 0, median = 0, p99 = 0;
  std::uint64_t received = 0;
  for (auto _ : state) {
    auto e = Engine::from_spec(chain(n, SchedulerMode::kRealtime, 10'000, packets, false), registry());
    if (!e) {
      state.SkipWithError(e.status().message().c_str());
      return;
    }
    Probe probe(packets);
    (void)(*e)->subscribe("p" + std::to_string(n - 1) + ".out", [&](const Packet& p) { probe.on(p, true); });
    RunSummary s = (*e)->run();
    received = probe.count;
    allocs = probe.allocs_per_packet();
    std::vector<TimeNs> v = probe.lat;
    if (!v.empty()) {
      std::sort(v.begin(), v.end());
      median = double(v[v.size() / 2]) / n;
      p99 = double(v[v.size() * 99 / 100]) / n;
    }
  }
  state.counters["median_hop_ns"] = median;
  state.counters["p99_hop_ns"] = p99;
  state.counters["delivered"] = double(received);
  state.counters["allocs_per_packet"] = allocs;
}

void BM_RealtimeThroughput(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int packets = 200'000;
  double allocs = 0;
  std::uint64_t total = 0, hops = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto e = Engine::from_spec(chain(n, SchedulerMode::kRealtime, 0, 0, true), registry());
    if (!e) {
      state.SkipWithError(e.status().message().c_str());
      return;
    }
    Probe probe(0);
    (void)(*e)->subscribe("p" + std::to_string(n - 1) + ".out", [&](const Packet& p) { probe.on(p, false); });
    (void)(*e)->start();
    Packet pkt = make_packet(Scalar{1.0}, Stamp{});
    state.ResumeTiming();
    for (int i = 0; i < packets; ++i) (void)(*e)->push("p0.in", pkt);
    RunSummary s = (*e)->run();
    state.PauseTiming();
    total += probe.count;
    hops += probe.count * n;
    allocs = probe.allocs_per_packet();
    e->reset();
    state.ResumeTiming();
  }
  state.counters["packets_per_s"] = benchmark::Counter(double(total), benchmark::Counter::kIsRate);
  state.counters["ns_per_hop"] =
      benchmark::Counter(double(hops), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["allocs_per_packet"] = allocs;
}

}  // namespace

BENCHMARK(BM_DeterministicChain)->Arg(1)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_RealtimeLatency)->Arg(1)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_RealtimeThroughput)->Arg(1)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

BENCHMARK_MAIN();
