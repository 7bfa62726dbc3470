// validate_pipeline: the one check of a graph against the plugins' descriptors, for specs
// from YAML and specs built in code. The rule groups live in rules_*.cpp; every problem
// is reported, nothing stops at the first error.
#include <set>

#include "config/validate_rules.hpp"

namespace mcdt {
namespace {

/// Copies `found` into `diags`, once per place and message: robots built from one
/// pipeline file repeat the same error at the same place.
void report_once(const Diagnostics& found, Diagnostics& diags) {
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& d : found.all()) {
    if (!seen.insert({d.mark.str(), d.message()}).second && d.mark.line > 0) continue;
    diags.add(d);
  }
}

}  // namespace

Result<ValidatedPipeline> validate_pipeline(PipelineSpec spec, const PluginRegistry& registry, Diagnostics& diags) {
  // A "default" entry without a source mark in a spec from a file is one an earlier
  // validation added (the validated spec of a file given back and changed).
  bool declares_default = false;
  for (const auto& e : spec.executors)
    if (e.name == "default" && (e.mark.line > 0 || spec.file.empty())) declares_default = true;
  config_detail::Validation v{spec, registry, {}, {}, {}, {}, {}, {}};
  config_detail::check_run_settings(v);
  config_detail::check_nodes(v);
  config_detail::check_params(v);
  config_detail::check_inputs(v);
  config_detail::check_cycles(v);
  Diagnostics reported;
  report_once(v.found, reported);
  diags.append(reported);
  const std::size_t errors = reported.error_count();
  if (errors == 0) return ValidatedPipeline(std::move(spec), declares_default);
  return InvalidArgument((spec.file.empty() ? std::string("pipeline") : spec.file) + ": " + std::to_string(errors) +
                         (errors == 1 ? " error" : " errors") + "; first: " + reported.first_error());
}

Status ValidatedPipeline::set_duration(TimeNs duration) {
  const std::string problem = config_detail::duration_problem(duration);
  if (!problem.empty()) return InvalidArgument(problem);
  spec_.duration = duration;
  return OkStatus();
}

}  // namespace mcdt
