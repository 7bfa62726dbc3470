#pragma once
// Small helpers shared by the configuration suites.

#include <string>

#include <mcdt/config.hpp>
#include <mcdt/pipeline_spec.hpp>
#include <mcdt/plugin_host.hpp>

#include "fake_nodes.hpp"

namespace config_test {

inline bool contains(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

/// A path under tests/config/.
inline std::string data(const std::string& rel) { return std::string(MCDT_TEST_DATA_DIR) + "/" + rel; }

struct Loaded {
  mcdt::Result<mcdt::ValidatedPipeline> spec = mcdt::Internal("not loaded");
  mcdt::Diagnostics diags;
};

/// Loads a file against the fake node types.
inline Loaded load(const std::string& path) {
  mcdt::PluginRegistry reg;
  reg.add_static(fake_manifest(), "<config_test>");
  Loaded out;
  out.spec = mcdt::load_config_file(path, reg, out.diags);
  return out;
}

/// A node of a spec built in code.
inline mcdt::NodeSpec node(const std::string& name, const std::string& type) {
  mcdt::NodeSpec n;
  n.name = name;
  n.type = type;
  return n;
}

}  // namespace config_test
