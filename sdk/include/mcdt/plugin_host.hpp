#pragma once
/// \file
/// PluginRegistry: finds, checks and loads plugin libraries; creates node instances.
///
/// \code
///   mcdt::PluginRegistry reg;
///   reg.load_default_paths();                       // $MCDT_PLUGIN_PATH, then the build/install dir
///   if (auto st = reg.load_library("libfoo.so"); !st.ok()) std::cerr << st.message();
///   auto node = reg.create("gain");                 // keeps its library loaded
/// \endcode
///
/// Rules (see docs/plugin-guide.md, "known misuses"):
///  - the header is checked (magic, ABI version, SDK major equal and minor not newer,
///    toolchain tag) before any C++ object of the plugin is touched; a mismatch is
///    refused with a message naming the file and the reason;
///  - every NodeInstance holds a reference to its library: a library is unloaded only
///    after its last node is destroyed and the registry has been destroyed;
///  - two libraries that define the same node type: the first one wins, the second is
///    reported.

#include <memory>
#include <string>
#include <vector>

#include "mcdt/descriptor.hpp"
#include "mcdt/node.hpp"
#include "mcdt/plugin.hpp"
#include "mcdt/status.hpp"

namespace mcdt {

/// What one loaded (or refused) library is.
struct PluginInfo {
  std::string name;         ///< manifest name, e.g. "demo"
  std::string path;         ///< file it was loaded from, or "<built-in>"
  std::string description;
  std::string sdk_version;  ///< "major.minor" it was built against
  std::string toolchain;
  std::vector<std::string> node_types;
};

/// A library that was found but not loaded, and why.
struct PluginRefusal {
  std::string path;
  Status reason;
};

/// A node object plus the library that holds its code. Member order matters: the node is
/// destroyed before the library reference is released.
class NodeInstance {
 public:
  NodeInstance() = default;
  NodeInstance(std::shared_ptr<void> library, std::unique_ptr<Node> node)
      : library_(std::move(library)), node_(std::move(node)) {}
  NodeInstance(NodeInstance&&) = default;
  NodeInstance& operator=(NodeInstance&& other) noexcept {
    node_.reset();
    library_ = std::move(other.library_);
    node_ = std::move(other.node_);
    return *this;
  }
  ~NodeInstance() { node_.reset(); }

  Node* get() const { return node_.get(); }
  Node* operator->() const { return node_.get(); }
  explicit operator bool() const { return node_ != nullptr; }

 private:
  std::shared_ptr<void> library_;  // declared first: released last
  std::unique_ptr<Node> node_;
};

class PluginRegistry {
 public:
  PluginRegistry();
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  /// Loads one library. Refusals (not a plugin, ABI/SDK/toolchain mismatch, a manifest
  /// that fails) return a Status naming the file and the reason, and are remembered.
  Status load_library(const std::string& path);

  /// Loads every `*.so` in `dir` (not recursive). Returns an error only when the
  /// directory is unreadable; refused files are listed in refusals().
  Status load_directory(const std::string& dir);

  /// Loads the directories in $MCDT_PLUGIN_PATH (':'-separated), then the SDK's own
  /// plugin directory (build tree or install prefix).
  Status load_default_paths();

  /// Registers node types compiled into the host (tests, apps with built-in nodes).
  void add_static(PluginManifest manifest, std::string origin = "<built-in>");

  const NodeDescriptor* find(const std::string& type_name) const;
  std::vector<std::string> node_types() const;  ///< sorted
  const std::vector<PluginInfo>& plugins() const;
  const std::vector<PluginRefusal>& refusals() const;

  /// The library a node type comes from (nullptr if unknown).
  const PluginInfo* plugin_of(const std::string& type_name) const;

  /// Creates a node of a registered type. The instance keeps its library loaded.
  Result<NodeInstance> create(const std::string& type_name) const;

  /// The directory this SDK build installs or builds its plugins into.
  static std::string default_plugin_dir();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mcdt
