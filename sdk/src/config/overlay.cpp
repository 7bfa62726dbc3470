// Overlays: a small YAML that changes a few node types or parameters of a loaded pipeline
// or fleet (the paper's ablations), applied with apply_overrides and validated again.
#include <filesystem>

#include "config/overrides.hpp"
#include "mcdt/config.hpp"

namespace fs = std::filesystem;

namespace mcdt {
namespace {

using config_detail::ReadContext;

/// Applies the overlay's `overrides:` to `spec`; errors go to the context.
void read_overlay(const ReadContext& c, const YAML::Node& root, const PluginRegistry& registry, PipelineSpec& spec) {
  if (!root.IsMap() || !root["overlay"]) {
    c.report(Diagnostic::error(SourceMark{c.file, 1, 1}).expecting("a top-level `overlay: <name>` key"));
    return;
  }
  config_detail::check_keys(c, root, {"overlay", "description", "overrides"}, "overlay file");
  const YAML::Node ov = root["overrides"];
  if (!ov) return;
  if (!ov.IsMap()) {
    c.report(c.error_at(ov).about("overrides").expecting(
        "a map {\"<node>.<param>\": value, \"<node>.plugin\": type}").but_got(config_detail::kind_of(ov)));
    return;
  }
  config_detail::OverrideTarget target{&spec.nodes, "", "", spec.file, true};
  config_detail::apply_overrides(c, ov, registry, target);
}

}  // namespace

Status apply_overlay_file(ValidatedPipeline& pipeline, const std::string& overlay_path,
                          const PluginRegistry& registry, Diagnostics& diags) {
  Diagnostics mine;
  PipelineSpec spec = pipeline.spec();
  if (auto text = config_detail::read_text_file(overlay_path, mine, SourceMark{overlay_path, 0, 0})) {
    if (auto root = config_detail::parse_yaml(*text, overlay_path, mine)) {
      // The registry is only read: an overlay has no plugin_paths.
      const ReadContext c{overlay_path, fs::path(overlay_path).parent_path().string(), &mine,
                          const_cast<PluginRegistry*>(&registry)};
      read_overlay(c, *root, registry, spec);
    }
  }
  if (!mine.has_errors()) {
    auto validated = validate_pipeline(std::move(spec), registry, mine);
    if (validated) pipeline = std::move(*validated);
  }
  diags.append(mine);
  const std::size_t errors = mine.error_count();
  if (!errors) return OkStatus();
  return InvalidArgument(overlay_path + ": " + std::to_string(errors) + (errors == 1 ? " error" : " errors") +
                         " in the overlay; first: " + mine.first_error());
}

}  // namespace mcdt
