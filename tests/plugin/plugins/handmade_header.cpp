// A plugin whose header is written by hand (not by MCDT_PLUGIN) so it can lie about its
// ABI, SDK version or toolchain. The host must refuse it before calling the manifest.
#include <mcdt/plugin.hpp>

#include "test_nodes.hpp"

#ifndef TEST_ABI
#define TEST_ABI ::mcdt::kPluginAbiVersion
#endif
#ifndef TEST_SDK_MAJOR_DELTA
#define TEST_SDK_MAJOR_DELTA 0
#endif
#ifndef TEST_SDK_MINOR_DELTA
#define TEST_SDK_MINOR_DELTA 0
#endif
#if defined(TEST_ALIEN_TOOLCHAIN)
#define TEST_TOOLCHAIN "alien-cc-99;libfoo"
#else
#define TEST_TOOLCHAIN MCDT_TOOLCHAIN_TAG
#endif

namespace {
class HandmadeNode : public mcdt_test::TestSource {
 public:
  static mcdt::NodeDescriptor describe() {
    return mcdt::NodeDescriptor("handmade_node", mcdt::NodeKind::kSource, "From a hand-made header.")
        .output<mcdt::Scalar>("out", "counter");
  }
};
}  // namespace

namespace handmade {
const ::mcdt::PluginHeader* header() noexcept {
  static const ::mcdt::PluginHeader h{::mcdt::kPluginMagic,
                                      static_cast<std::uint32_t>(TEST_ABI),
                                      static_cast<std::uint16_t>(::mcdt::kSdkVersionMajor + TEST_SDK_MAJOR_DELTA),
                                      static_cast<std::uint16_t>(::mcdt::kSdkVersionMinor + TEST_SDK_MINOR_DELTA),
                                      TEST_TOOLCHAIN,
                                      "handmade"};
  return &h;
}
const ::mcdt::PluginManifest* manifest() noexcept {
  static const ::mcdt::PluginManifest m = [] {
    ::mcdt::PluginManifest out{"handmade", "hand-made header", {}};
    ::mcdt::PluginBuilder(out).add<HandmadeNode>();
    return out;
  }();
  return &m;
}
}  // namespace handmade

BOOST_DLL_ALIAS(handmade::header, mcdt_plugin_header)
BOOST_DLL_ALIAS(handmade::manifest, mcdt_plugin_manifest)
