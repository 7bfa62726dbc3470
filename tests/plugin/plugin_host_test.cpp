// PluginRegistry: loading, refusing, creating nodes, and library lifetimes.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <mcdt/messages/scalar.hpp>
#include <mcdt/plugin_host.hpp>

namespace fs = std::filesystem;

namespace {

std::string plugin_file(const std::string& name) {
  return fs::canonical(fs::path(MCDT_TEST_PLUGIN_DIR) / (name + ".so")).string();
}

bool contains(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

/// True while `path` is mapped into this process (RTLD_NOLOAD does not load it).
bool is_loaded(const std::string& path) {
  void* h = dlopen(path.c_str(), RTLD_LAZY | RTLD_NOLOAD);
  if (!h) return false;
  dlclose(h);  // RTLD_NOLOAD took a reference
  return true;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The least a node needs to run process() outside the engine.
class FakeContext : public mcdt::ProcessContext {
 public:
  mcdt::TimeNs now() const override { return 0; }
  const mcdt::Stamp& stamp() const override { return stamp_; }
  bool is_tick() const override { return true; }
  mcdt::Packet input(std::string_view) const override { return input_; }
  void emit_packet(std::string_view port, mcdt::Packet) override { emitted.emplace_back(port); }
  void emit_packet_after(std::string_view port, mcdt::Packet, mcdt::TimeNs) override { emitted.emplace_back(port); }
  mcdt::Status did_not_run(const std::string&) override { return mcdt::OkStatus(); }
  void set_service_time(mcdt::TimeNs) override {}
  void end_of_stream() override {}
  std::mt19937_64& rng() override { return rng_; }
  std::vector<std::string> emitted;

 protected:
  const mcdt::Packet& input_ref(std::string_view) const override { return input_; }

 private:
  mcdt::Stamp stamp_{};
  mcdt::Packet input_ = mcdt::make_packet(mcdt::Scalar{1.0}, {});
  std::mt19937_64 rng_{1};
};

TEST(PluginHost, GoodPluginLoadsAndCreatesNodes) {
  mcdt::PluginRegistry reg;
  const std::string path = plugin_file("mcdt_test_good");
  mcdt::Status st = reg.load_library(path);
  ASSERT_TRUE(st.ok()) << st.to_string();
  ASSERT_NE(reg.find("test_source"), nullptr);
  EXPECT_EQ(reg.find("test_source")->outputs().at(0).type_id, "mcdt.Scalar/1");
  const mcdt::PluginInfo* info = reg.plugin_of("test_source");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->name, "test_good");
  EXPECT_EQ(info->path, path);
  EXPECT_EQ(info->toolchain, MCDT_TOOLCHAIN_TAG);
  EXPECT_EQ(reg.plugins().size(), 1u);
  EXPECT_TRUE(reg.refusals().empty());
  auto types = reg.node_types();
  EXPECT_EQ(types, (std::vector<std::string>{"test_source", "test_thrower", "test_thrower_int"}));

  auto node = reg.create("test_source");
  ASSERT_TRUE(node.ok()) << node.status().to_string();
  FakeContext ctx;
  mcdt::Params params({{"start", 0.0}});
  ASSERT_TRUE((*node)->open(params, {}).ok());
  EXPECT_TRUE((*node)->process(ctx).ok());
  EXPECT_EQ(ctx.emitted, std::vector<std::string>{"out"});
  (*node)->close();

  // Loading the same file twice is harmless.
  EXPECT_TRUE(reg.load_library(path).ok());
  EXPECT_EQ(reg.plugins().size(), 1u);
}

TEST(PluginHost, UnknownTypeSuggests) {
  mcdt::PluginRegistry reg;
  ASSERT_TRUE(reg.load_library(plugin_file("mcdt_test_good")).ok());
  auto node = reg.create("test_sorce");
  ASSERT_FALSE(node.ok());
  EXPECT_EQ(node.status().code(), mcdt::StatusCode::kNotFound);
  EXPECT_TRUE(contains(node.status().message(), "did you mean 'test_source'?")) << node.status().message();
}

TEST(PluginHost, AbiMismatchIsRefusedNamingTheFile) {
  mcdt::PluginRegistry reg;
  mcdt::Status st = reg.load_library(plugin_file("mcdt_test_abi999"));
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), mcdt::StatusCode::kIncompatible);
  EXPECT_EQ(st.message(), "mcdt_test_abi999.so: built for plugin ABI 999, this SDK speaks ABI " +
                              std::to_string(mcdt::kPluginAbiVersion) + ": rebuild the plugin against this SDK");
  EXPECT_EQ(reg.find("handmade_node"), nullptr);  // the manifest was never read
  ASSERT_EQ(reg.refusals().size(), 1u);
  EXPECT_EQ(reg.refusals()[0].path, plugin_file("mcdt_test_abi999"));
  EXPECT_TRUE(reg.plugins().empty());
}

TEST(PluginHost, SdkMajorMismatchIsRefused) {
  mcdt::PluginRegistry reg;
  mcdt::Status st = reg.load_library(plugin_file("mcdt_test_sdk_major"));
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), mcdt::StatusCode::kIncompatible);
  EXPECT_TRUE(contains(st.message(), "mcdt_test_sdk_major.so: built against SDK " +
                                         std::to_string(mcdt::kSdkVersionMajor + 1)))
      << st.message();
  EXPECT_TRUE(contains(st.message(), "major versions differ")) << st.message();
  EXPECT_EQ(reg.find("handmade_node"), nullptr);
}

TEST(PluginHost, NewerSdkMinorIsRefused) {
  mcdt::PluginRegistry reg;
  mcdt::Status st = reg.load_library(plugin_file("mcdt_test_sdk_minor"));
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(contains(st.message(), "mcdt_test_sdk_minor.so")) << st.message();
  EXPECT_TRUE(contains(st.message(), "newer than this host's SDK")) << st.message();
}

TEST(PluginHost, ToolchainMismatchIsRefusedUnlessAllowed) {
  {
    unsetenv("MCDT_ALLOW_TOOLCHAIN_MISMATCH");
    mcdt::PluginRegistry reg;
    mcdt::Status st = reg.load_library(plugin_file("mcdt_test_toolchain"));
    ASSERT_FALSE(st.ok());
    EXPECT_TRUE(contains(st.message(), "mcdt_test_toolchain.so: built with toolchain 'alien-cc-99;libfoo'"))
        << st.message();
    EXPECT_TRUE(contains(st.message(), "MCDT_ALLOW_TOOLCHAIN_MISMATCH=1")) << st.message();
  }
  {
    setenv("MCDT_ALLOW_TOOLCHAIN_MISMATCH", "1", 1);
    mcdt::PluginRegistry reg;
    mcdt::Status st = reg.load_library(plugin_file("mcdt_test_toolchain"));
    unsetenv("MCDT_ALLOW_TOOLCHAIN_MISMATCH");
    ASSERT_TRUE(st.ok()) << st.to_string();
    EXPECT_NE(reg.find("handmade_node"), nullptr);
  }
}

TEST(PluginHost, NonPluginLibraryIsRefused) {
  mcdt::PluginRegistry reg;
  mcdt::Status st = reg.load_library(plugin_file("mcdt_test_not_a_plugin"));
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(contains(st.message(), "mcdt_test_not_a_plugin.so: not an MCDT plugin")) << st.message();
  EXPECT_TRUE(contains(st.message(), "mcdt_plugin_header")) << st.message();
}

TEST(PluginHost, GarbageFileReportsDlerror) {
  const fs::path dir = fs::temp_directory_path() / ("mcdt_garbage_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "libgarbage.so").string();
  std::ofstream(path) << "this is not an ELF file\n";
  mcdt::PluginRegistry reg;
  mcdt::Status st = reg.load_library(path);
  fs::remove_all(dir);
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(contains(st.message(), "libgarbage.so: cannot be loaded: ")) << st.message();
  // dlerror()'s own text is part of the message.
  EXPECT_TRUE(contains(st.message(), "libgarbage.so: invalid ELF header") ||
              contains(st.message(), "file too short"))
      << st.message();
}

TEST(PluginHost, MissingDependencyNamesIt) {
  mcdt::PluginRegistry reg;
  mcdt::Status st = reg.load_library(plugin_file("mcdt_test_needs_dep"));
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(contains(st.message(), "mcdt_test_needs_dep.so: cannot be loaded")) << st.message();
  EXPECT_TRUE(contains(st.message(), "libmcdt_test_dep.so")) << st.message();
  EXPECT_TRUE(contains(st.message(), "LD_LIBRARY_PATH")) << st.message();
}

TEST(PluginHost, MissingFileIsNotFound) {
  mcdt::PluginRegistry reg;
  mcdt::Status st = reg.load_library("/nonexistent/libnothing.so");
  EXPECT_EQ(st.code(), mcdt::StatusCode::kNotFound);
  EXPECT_TRUE(contains(st.message(), "libnothing.so")) << st.message();
}

TEST(PluginHost, ThrowingManifestIsRefused) {
  mcdt::PluginRegistry reg;
  mcdt::Status st = reg.load_library(plugin_file("mcdt_test_throwing_manifest"));
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(contains(st.message(), "mcdt_test_throwing_manifest.so: the plugin's manifest returned null"))
      << st.message();
}

TEST(PluginHost, DuplicateNodeTypeFirstWins) {
  mcdt::PluginRegistry reg;
  ASSERT_TRUE(reg.load_library(plugin_file("mcdt_test_good")).ok());
  mcdt::Status st = reg.load_library(plugin_file("mcdt_test_dup"));
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(contains(st.message(), "mcdt_test_dup.so: node type 'test_source' is already provided by " +
                                         plugin_file("mcdt_test_good")))
      << st.message();
  EXPECT_EQ(reg.plugin_of("test_source")->name, "test_good");
  ASSERT_NE(reg.find("dup_only"), nullptr);  // its other types still register
  EXPECT_EQ(reg.plugin_of("dup_only")->name, "test_dup");
  ASSERT_EQ(reg.refusals().size(), 1u);
}

TEST(PluginHost, ProcessThatThrowsBecomesStatus) {
  mcdt::PluginRegistry reg;
  ASSERT_TRUE(reg.load_library(plugin_file("mcdt_test_good")).ok());
  FakeContext ctx;
  {
    auto node = reg.create("test_thrower");
    ASSERT_TRUE(node.ok());
    ASSERT_TRUE((*node)->open({}, {}).ok());
    mcdt::Status st = (*node)->process(ctx);
    EXPECT_EQ(st.code(), mcdt::StatusCode::kInternal);
    EXPECT_EQ(st.message(), "process() threw boom from test_thrower");
  }
  {
    auto node = reg.create("test_thrower_int");
    ASSERT_TRUE(node.ok());
    mcdt::Status st = (*node)->process(ctx);
    EXPECT_EQ(st.code(), mcdt::StatusCode::kInternal);
    EXPECT_TRUE(contains(st.message(), "process() threw a non-standard exception")) << st.message();
  }
}

TEST(PluginHost, LoadDirectoryLoadsGoodAndListsRefused) {
  mcdt::PluginRegistry reg;
  ASSERT_TRUE(reg.load_directory(MCDT_TEST_PLUGIN_DIR).ok());
  EXPECT_NE(reg.find("test_source"), nullptr);
  EXPECT_NE(reg.find("unload_node"), nullptr);
  EXPECT_NE(reg.find("test_thrower"), nullptr);  // the good library's other types
  std::vector<std::string> refused;
  for (const auto& r : reg.refusals()) refused.push_back(fs::path(r.path).filename().string());
  for (const char* f : {"mcdt_test_abi999.so", "mcdt_test_sdk_major.so", "mcdt_test_not_a_plugin.so",
                        "mcdt_test_throwing_manifest.so", "mcdt_test_needs_dep.so",
                        // files load in name order: mcdt_test_dup.so defines test_source first
                        "mcdt_test_good.so"})
    EXPECT_NE(std::find(refused.begin(), refused.end(), f), refused.end()) << f;
  EXPECT_FALSE(reg.load_directory("/nonexistent/dir").ok());
}

TEST(PluginHost, DefaultPathsHonourEnvironment) {
  EXPECT_FALSE(mcdt::PluginRegistry::default_plugin_dir().empty());
  setenv("MCDT_PLUGIN_PATH", (std::string("/nonexistent:") + MCDT_TEST_PLUGIN_DIR).c_str(), 1);
  mcdt::PluginRegistry reg;
  EXPECT_TRUE(reg.load_default_paths().ok());
  unsetenv("MCDT_PLUGIN_PATH");
  EXPECT_NE(reg.find("test_source"), nullptr);
}

TEST(PluginHost, StaticManifest) {
  mcdt::PluginRegistry reg;
  mcdt::PluginManifest m{"builtin", "nodes in the host", {}};
  struct Local : mcdt::Node {
    static mcdt::NodeDescriptor describe() {
      return mcdt::NodeDescriptor("local_node", mcdt::NodeKind::kSink, "in the host")
          .input<mcdt::Scalar>("in", "x");
    }
    mcdt::Status process(mcdt::ProcessContext&) override { return mcdt::OkStatus(); }
  };
  mcdt::PluginBuilder(m).add<Local>();
  reg.add_static(std::move(m));
  EXPECT_EQ(reg.plugin_of("local_node")->path, "<built-in>");
  auto node = reg.create("local_node");
  ASSERT_TRUE(node.ok());
  EXPECT_TRUE(static_cast<bool>(*node));
}

TEST(PluginHost, InstancesKeepTheLibraryLoadedAndItReallyUnloads) {
  const std::string path = plugin_file("mcdt_test_unload");
  const std::string log = (fs::temp_directory_path() / ("mcdt_unload_" + std::to_string(getpid()) + ".log")).string();
  fs::remove(log);
  setenv("MCDT_TEST_UNLOAD_FILE", log.c_str(), 1);
  ASSERT_FALSE(is_loaded(path));

  auto reg = std::make_unique<mcdt::PluginRegistry>();
  ASSERT_TRUE(reg->load_library(path).ok());
  EXPECT_TRUE(is_loaded(path));
  auto created = reg->create("unload_node");
  ASSERT_TRUE(created.ok());
  mcdt::NodeInstance node = std::move(*created);

  reg.reset();  // the registry is gone; the node still holds its library
  EXPECT_TRUE(is_loaded(path));
  FakeContext ctx;
  EXPECT_TRUE(node->process(ctx).ok());  // its code is still there
  EXPECT_EQ(read_all(log), "");

  node = mcdt::NodeInstance();  // last reference: node destroyed, then the library unloads
  EXPECT_FALSE(is_loaded(path)) << "built with NO_GNU_UNIQUE, the library should be unloaded";
  EXPECT_EQ(read_all(log), "node destroyed\nunloaded\n");

  // And it loads again afresh.
  mcdt::PluginRegistry again;
  EXPECT_TRUE(again.load_library(path).ok());
  EXPECT_TRUE(is_loaded(path));
  unsetenv("MCDT_TEST_UNLOAD_FILE");
  fs::remove(log);
}

}  // namespace
