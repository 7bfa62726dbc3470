// Loading a pipeline or fleet file: read (pipeline_reader, fleet_reader), then validate
// once; every error of both is returned together. See docs/yaml-format.md.
#include <filesystem>

#include "config/pipeline_reader.hpp"
#include "mcdt/config.hpp"

namespace fs = std::filesystem;

namespace mcdt {
namespace {

using config_detail::ReadContext;

Status load_failure(const std::string& file, const Diagnostics& mine) {
  const std::size_t errors = mine.error_count();
  return InvalidArgument(file + ": " + std::to_string(errors) + (errors == 1 ? " error" : " errors") +
                         " (nothing was run); first: " + mine.first_error());
}

/// Reads the file's top level into `spec`; false when it is neither pipeline nor fleet.
bool read_top(const ReadContext& c, const YAML::Node& root, PipelineSpec& spec) {
  if (!root.IsMap()) {
    c.report(Diagnostic::error(SourceMark{c.file, 1, 1})
                 .expecting("a map with a top-level `pipeline:` or `fleet:` key")
                 .but_got(config_detail::kind_of(root)));
    return false;
  }
  if (root["fleet"]) {
    config_detail::read_fleet_file(c, root, spec);
  } else if (root["pipeline"]) {
    config_detail::read_pipeline_file(c, root, spec);
  } else {
    c.report(Diagnostic::error(SourceMark{c.file, 1, 1})
                 .expecting("a top-level `pipeline: <name>` (one pipeline) or `fleet: <name>` (robots + world) key"));
    return false;
  }
  return true;
}

Result<ValidatedPipeline> load_text(const std::string& text, const std::string& file, const std::string& dir,
                                    PluginRegistry& registry, Diagnostics& diags) {
  Diagnostics mine;
  PipelineSpec spec;
  spec.file = file;
  std::optional<Result<ValidatedPipeline>> validated;
  if (auto root = config_detail::parse_yaml(text, file, mine)) {
    const ReadContext c{file, dir, &mine, &registry};
    if (read_top(c, *root, spec)) validated = validate_pipeline(std::move(spec), registry, mine);
  }
  diags.append(mine);
  if (mine.has_errors()) return load_failure(file, mine);
  return std::move(*validated);
}

}  // namespace

Result<ValidatedPipeline> load_config_file(const std::string& path, PluginRegistry& registry, Diagnostics& diags) {
  auto text = config_detail::read_text_file(path, diags, SourceMark{path, 0, 0});
  if (!text) return NotFound("cannot open config file '" + path + "'");
  return load_text(*text, path, fs::path(path).parent_path().string(), registry, diags);
}

Result<ValidatedPipeline> load_config_string(const std::string& yaml, const std::string& name,
                                             PluginRegistry& registry, Diagnostics& diags) {
  return load_text(yaml, name, std::string(), registry, diags);
}

}  // namespace mcdt
