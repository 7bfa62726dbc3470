#pragma once
/// \file
/// Configuration: YAML pipeline files (one robot's graph), fleet files (several robots
/// plus the world and the transport) and overlays, read into a PipelineSpec and
/// validated into the ValidatedPipeline that the engine runs. See docs/yaml-format.md.
///
/// Everything is checked before anything runs: unknown keys (with did-you-mean), types
/// and ranges of parameters against the plugins' descriptors, unknown plugins (listing
/// the known ones), unconnected required ports, port type mismatches, and cycles that
/// are not marked feedback. All errors are collected, each with file:line:col, the node
/// and the plugin.
///
/// \code
///   mcdt::PluginRegistry reg;
///   reg.load_default_paths();
///   mcdt::Diagnostics diags;
///   auto pipeline = mcdt::load_config_file("pipelines/demo.yaml", reg, diags);
///   if (!pipeline) { std::cerr << diags.str(); return 1; }
///   std::cout << (*pipeline)->nodes.size() << " nodes\n";
/// \endcode

#include <string>

#include "mcdt/diagnostics.hpp"
#include "mcdt/pipeline_spec.hpp"
#include "mcdt/plugin_host.hpp"
#include "mcdt/status.hpp"

namespace mcdt {

class ValidatedPipeline;

/// Checks a spec (executors, node names and types, parameters, ports and their types,
/// input policies, feedback, cycles) against the plugins in `registry`, collecting every
/// error in `diags`; on success the parameters are normalised with defaults filled in and
/// the "default" executor exists. The only way to make a ValidatedPipeline.
Result<ValidatedPipeline> validate_pipeline(PipelineSpec spec, const PluginRegistry& registry, Diagnostics& diags);

/// A PipelineSpec that passed validate_pipeline() against a registry: what the engine
/// runs. It guarantees: node names are unique, valid and qualified; every node's type
/// is registered and its parameters are exactly the declared ones, checked and
/// normalised (an int given for a double is a double); every executor a node names is
/// declared and "default" exists; every input port is declared by the node's type, every
/// producer node and output port exists with the same message type, every required
/// input is connected; policies and their numbers are consistent; every cycle passes a
/// feedback edge. The graph can only be read; run settings (mode, seed, duration) may
/// still change, and so much is checked again.
class ValidatedPipeline {
 public:
  const PipelineSpec& spec() const { return spec_; }
  const PipelineSpec& operator*() const { return spec_; }
  const PipelineSpec* operator->() const { return &spec_; }

  void set_mode(SchedulerMode mode) { spec_.mode = mode; }
  void set_seed(std::uint64_t seed) { spec_.seed = seed; }
  /// Fails (and keeps the old one) unless `duration` > 0.
  Status set_duration(TimeNs duration);

  /// Whether the spec declared the "default" executor itself (in YAML, or in code) rather
  /// than validation adding it: the engine then keeps its thread count.
  bool declares_default_executor() const { return declares_default_executor_; }

  /// Gives the spec back, to change and validate again.
  PipelineSpec release() && { return std::move(spec_); }

 private:
  ValidatedPipeline(PipelineSpec spec, bool declares_default)
      : spec_(std::move(spec)), declares_default_executor_(declares_default) {}
  friend Result<ValidatedPipeline> validate_pipeline(PipelineSpec, const PluginRegistry&, Diagnostics&);
  PipelineSpec spec_;
  bool declares_default_executor_ = false;
};

/// Reads and validates a pipeline or fleet file (told apart by its top-level `pipeline:`
/// or `fleet:` key). `plugin_paths:` in the file are loaded into `registry` first. On
/// failure the Status summarises and `diags` holds every error.
Result<ValidatedPipeline> load_config_file(const std::string& path, PluginRegistry& registry, Diagnostics& diags);

/// Same, from YAML text; `name` stands for the file name in messages.
Result<ValidatedPipeline> load_config_string(const std::string& yaml, const std::string& name,
                                             PluginRegistry& registry, Diagnostics& diags);

/// Applies an overlay file to a loaded pipeline: a small YAML that changes a few things
/// of a pipeline or fleet without copying it (the paper's ablations are overlays):
///
///     overlay: no_spbc
///     overrides:
///       "*/bias.plugin": no_bias      # replace a node's type (its params reset to defaults)
///       "mav1/rx.loss": 1.0           # set a parameter
///
/// Keys are "<node>.<param>" or "<node>.plugin"; the node may be qualified
/// ("mav1/rx") and the robot part may be "*" (every robot that has that node). The
/// changed spec is validated again; on any error `pipeline` is left as it was. Errors
/// name the overlay's file:line:col.
Status apply_overlay_file(ValidatedPipeline& pipeline, const std::string& overlay_path,
                          const PluginRegistry& registry, Diagnostics& diags);

}  // namespace mcdt
