// mcdt::Engine: the public API over the private Runtime (runtime.hpp), and the small
// value types of engine.hpp.

#include "mcdt/engine.hpp"

#include <cstdio>

#include "engine/runtime.hpp"
#include "mcdt/config.hpp"

namespace mcdt {

std::string NodeError::str() const {
  char t[48];
  std::snprintf(t, sizeof t, "%.3f", seconds(stamp.capture_time));
  std::string s = "node '" + node + "' (" + type + ") at t=" + t + " s seq " + std::to_string(stamp.sequence);
  if (stamp.robot_id != 0) s += " robot " + std::to_string(stamp.robot_id);
  return s + ": " + status.message();
}

const NodeStats* RunSummary::node(const std::string& name) const {
  for (const auto& n : nodes)
    if (n.name == name) return &n;
  return nullptr;
}

struct Engine::Impl {
  std::unique_ptr<engine_detail::Runtime> rt;
};

Engine::Engine(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Engine::~Engine() = default;

namespace {
Status with_diagnostics(const Status& st, const Diagnostics& diags) {
  std::string text = diags.str();
  return Status(st.code(), st.message() + (text.empty() ? "" : "\n" + text));
}
}  // namespace

Result<std::unique_ptr<Engine>> Engine::from_spec(PipelineSpec spec, std::shared_ptr<PluginRegistry> registry,
                                                  EngineOptions options) {
  if (!registry) return InvalidArgument("Engine::from_spec: the plugin registry is null");
  Diagnostics diags;
  auto pipeline = validate_pipeline(std::move(spec), *registry, diags);
  if (!pipeline) return with_diagnostics(pipeline.status(), diags);
  return from_spec(std::move(*pipeline), std::move(registry), std::move(options));
}

Result<std::unique_ptr<Engine>> Engine::from_spec(ValidatedPipeline pipeline, std::shared_ptr<PluginRegistry> registry,
                                                  EngineOptions options) {
  if (!registry) return InvalidArgument("Engine::from_spec: the plugin registry is null");
  if (options.mode) pipeline.set_mode(*options.mode);
  if (options.seed) pipeline.set_seed(*options.seed);
  if (options.duration)
    if (Status st = pipeline.set_duration(*options.duration); !st.ok()) return st.with_context("EngineOptions");
  auto rt = engine_detail::Runtime::build(std::move(pipeline).release(), std::move(registry));
  if (!rt) return rt.status();
  auto impl = std::make_unique<Impl>();
  impl->rt = std::move(*rt);
  return std::unique_ptr<Engine>(new Engine(std::move(impl)));
}

namespace {
Result<std::shared_ptr<PluginRegistry>> make_registry(const EngineOptions& options) {
  auto reg = std::make_shared<PluginRegistry>();
  if (options.load_default_plugins) (void)reg->load_default_paths();  // refusals are listed by the registry
  for (const auto& dir : options.plugin_dirs) {
    Status st = reg->load_directory(dir);
    if (!st.ok()) return st.with_context("plugin_dirs");
  }
  return reg;
}
}  // namespace

Result<std::unique_ptr<Engine>> Engine::from_file(const std::string& path, EngineOptions options) {
  auto reg = make_registry(options);
  if (!reg) return reg.status();
  Diagnostics diags;
  auto spec = load_config_file(path, **reg, diags);
  if (!spec) return with_diagnostics(spec.status(), diags);
  return from_spec(std::move(*spec), *reg, std::move(options));
}

Result<std::unique_ptr<Engine>> Engine::from_string(const std::string& yaml, EngineOptions options) {
  auto reg = make_registry(options);
  if (!reg) return reg.status();
  Diagnostics diags;
  auto spec = load_config_string(yaml, "<string>", **reg, diags);
  if (!spec) return with_diagnostics(spec.status(), diags);
  return from_spec(std::move(*spec), *reg, std::move(options));
}

Status Engine::start() { return impl_->rt->start(); }
Status Engine::push(const std::string& node_port, Packet packet) { return impl_->rt->push(node_port, std::move(packet)); }
Status Engine::subscribe(const std::string& node_port, Subscriber callback) {
  return impl_->rt->subscribe(node_port, std::move(callback));
}
Status Engine::step() { return impl_->rt->step(); }
Status Engine::run_until(TimeNs t) { return impl_->rt->run_until(t); }
RunSummary Engine::run() { return impl_->rt->run(); }
void Engine::stop() { impl_->rt->stop(); }
void Engine::set_progress_callback(std::function<void(const Progress&)> cb, double every_wall_seconds) {
  impl_->rt->set_progress(std::move(cb), every_wall_seconds);
}
TimeNs Engine::now() const { return impl_->rt->now(); }
SchedulerMode Engine::mode() const { return impl_->rt->spec().mode; }
const PipelineSpec& Engine::spec() const { return impl_->rt->spec(); }
RunSummary Engine::summary() const { return impl_->rt->summary(); }

}  // namespace mcdt
