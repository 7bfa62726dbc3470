#pragma once
/// \file
/// Writing a plugin: one shared library, one manifest, any number of node types.
///
/// \code
///   #include <mcdt/plugin.hpp>
///   class Gain : public mcdt::Node { ... static mcdt::NodeDescriptor describe(); ... };
///
///   MCDT_PLUGIN("demo", "Demo nodes for the quick start") {
///     plugin.add<Gain>();
///   }
/// \endcode
///
/// Build it with the CMake helper, which sets hidden visibility and the output folder:
/// \code{.cmake}
///   mcdt_add_plugin(mcdt_demo SOURCES gain.cpp)
/// \endcode
///
/// The library exports two symbols through Boost.DLL aliases:
///  - `mcdt_plugin_header`: plain data (magic, ABI version, SDK version, toolchain tag)
///    that the host reads and checks before touching any C++ type of the plugin;
///  - `mcdt_plugin_manifest`: the node descriptors, read only when the header matched.

#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <boost/dll/alias.hpp>

#include "mcdt/descriptor.hpp"
#include "mcdt/detail/guarded_node.hpp"
#include "mcdt/detail/toolchain.hpp"
#include "mcdt/node.hpp"
#include "mcdt/version.hpp"

namespace mcdt {

inline constexpr std::uint32_t kPluginMagic = 0x4D434454;  // "MCDT"

/// Plain-data header, layout frozen across ABI versions (only appended to).
struct PluginHeader {
  std::uint32_t magic;
  std::uint32_t abi_version;
  std::uint16_t sdk_major;
  std::uint16_t sdk_minor;
  const char* toolchain;    ///< MCDT_TOOLCHAIN_TAG of the plugin's compiler
  const char* plugin_name;
};

/// Everything a plugin library offers.
struct PluginManifest {
  std::string name;
  std::string description;
  std::vector<NodeDescriptor> nodes;
};

/// Handed to the MCDT_PLUGIN body to register node types.
class PluginBuilder {
 public:
  explicit PluginBuilder(PluginManifest& m) : manifest_(m) {}

  /// Registers node type T (needs `static NodeDescriptor T::describe()` and a default
  /// constructor). The node is wrapped so that exceptions stay inside the plugin.
  template <class T>
  PluginBuilder& add() {
    NodeDescriptor d = T::describe();
    d.factory([]() -> std::unique_ptr<Node> { return std::make_unique<detail::GuardedNode<T>>(); });
    manifest_.nodes.push_back(std::move(d));
    return *this;
  }

 private:
  PluginManifest& manifest_;
};

}  // namespace mcdt

/// Defines the plugin's exported header and manifest; the braces that follow are the body
/// of a function receiving `mcdt::PluginBuilder& plugin`.
#define MCDT_PLUGIN(NameString, DescriptionString)                                        \
  static void mcdt_plugin_register_nodes(::mcdt::PluginBuilder& plugin);                 \
  namespace mcdt_plugin_exports {                                                        \
  const ::mcdt::PluginHeader* header() noexcept {                                        \
    static const ::mcdt::PluginHeader h{::mcdt::kPluginMagic, ::mcdt::kPluginAbiVersion, \
                                        ::mcdt::kSdkVersionMajor, ::mcdt::kSdkVersionMinor, \
                                        MCDT_TOOLCHAIN_TAG, NameString};                 \
    return &h;                                                                           \
  }                                                                                      \
  const ::mcdt::PluginManifest* manifest() noexcept {                                    \
    try {                                                                                \
      static const ::mcdt::PluginManifest m = [] {                                       \
        ::mcdt::PluginManifest out{NameString, DescriptionString, {}};                   \
        ::mcdt::PluginBuilder b(out);                                                    \
        mcdt_plugin_register_nodes(b);                                                   \
        return out;                                                                      \
      }();                                                                               \
      return &m;                                                                         \
    } catch (...) {                                                                      \
      return nullptr;                                                                    \
    }                                                                                    \
  }                                                                                      \
  }                                                                                      \
  BOOST_DLL_ALIAS(mcdt_plugin_exports::header, mcdt_plugin_header)                       \
  BOOST_DLL_ALIAS(mcdt_plugin_exports::manifest, mcdt_plugin_manifest)                   \
  static void mcdt_plugin_register_nodes(::mcdt::PluginBuilder& plugin)
