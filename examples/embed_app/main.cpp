// Embedding the engine in an application: build a pipeline from YAML text, push packets
// into a named input, subscribe to an output, and step the simulated clock.
//
//   build/bin/mcdt_embed_example
//
// The demo plugin (plugins/demo/scalar_nodes) provides the `gain` node type; the engine
// finds it in the build tree or through $MCDT_PLUGIN_PATH.

#include <cstdio>

#include <mcdt/engine.hpp>
#include <mcdt/messages/scalar.hpp>

static const char* kPipeline = R"(
pipeline: embedded
mode: deterministic
nodes:
  - name: scale
    plugin: gain
    params: {gain: 10.0, offset: 1.0}
    inputs:
      in: {external: true}
)";

int main() {
  auto engine = mcdt::Engine::from_string(kPipeline);
  if (!engine) {
    std::fprintf(stderr, "cannot build the pipeline:\n%s\n", engine.status().message().c_str());
    return 1;
  }
  mcdt::Engine& e = **engine;

  double sum = 0.0;
  int received = 0;
  auto st = e.subscribe("scale.out", [&](const mcdt::Packet& p) {
    const auto* s = p.get<mcdt::Scalar>();
    std::printf("scale.out  seq=%llu  value=%g\n", static_cast<unsigned long long>(p.stamp().sequence), s->value);
    sum += s->value;
    ++received;
  });
  if (!st.ok() || !(st = e.start()).ok()) {
    std::fprintf(stderr, "%s\n", st.to_string().c_str());
    return 1;
  }

  for (int i = 0; i < 5; ++i) {
    mcdt::Stamp stamp{e.now(), static_cast<std::uint64_t>(i), 0};
    if (auto pst = e.push("scale.in", mcdt::make_packet(mcdt::Scalar{double(i)}, stamp)); !pst.ok()) {
      std::fprintf(stderr, "%s\n", pst.to_string().c_str());
      return 1;
    }
    // Advance the simulated clock by 100 ms; the pushed packet is processed on the way.
    if (auto rst = e.run_until(e.now() + mcdt::from_millis(100)); !rst.ok()) {
      std::fprintf(stderr, "%s\n", rst.to_string().c_str());
      return 1;
    }
  }
  std::printf("received %d values, sum %g (expected 5 values, sum 105)\n", received, sum);
  return (received == 5 && sum == 105.0) ? 0 : 1;
}
