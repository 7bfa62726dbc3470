// PluginRegistry: finds, checks and loads plugin libraries with Boost.DLL.
//
// Order of checks for one file (nothing of the plugin's C++ is touched before 4):
//   1. dlopen (our own probe, so dlerror()'s text reaches the message)
//   2. the `mcdt_plugin_header` alias exists           -> else "not an MCDT plugin"
//   3. header: magic, ABI, SDK major/minor, toolchain   -> else "built for ..."
//   4. `mcdt_plugin_manifest` returns non-null           -> else "manifest failed"
//   5. node types: first library wins, duplicates are reported
//
// Lifetimes: each library is held by a shared_ptr<boost::dll::shared_library>. The
// registry holds one reference per library, every NodeInstance another; the library is
// unloaded when the last one goes. Descriptors point into the plugin's own static
// manifest, so they are dropped (registry destructor) before the handles.

#define BOOST_DLL_USE_STD_FS 1
#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <map>
#include <set>
#include <system_error>

#include <boost/dll/shared_library.hpp>
#include <spdlog/spdlog.h>

#include "mcdt/diagnostics.hpp"
#include "mcdt/plugin_host.hpp"
#include "mcdt/version.hpp"

namespace fs = std::filesystem;

namespace mcdt {

namespace {

std::string base_name(const std::string& path) { return fs::path(path).filename().string(); }

std::string canonical_or_same(const std::string& path) {
  std::error_code ec;
  auto c = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return ec ? path : c.string();
}

bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::string(v) != "0" && std::string(v) != "false";
}

// The directory holding libmcdt.so (this code), found through dladdr.
std::string sdk_library_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&sdk_library_dir), &info) && info.dli_fname)
    return fs::path(canonical_or_same(info.dli_fname)).parent_path().string();
  return {};
}

std::string executable_dir() {
  std::error_code ec;
  auto p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return p.parent_path().string();
}

bool is_dir(const std::string& p) {
  std::error_code ec;
  return !p.empty() && fs::is_directory(p, ec);
}

}  // namespace

struct PluginRegistry::Impl {
  struct TypeEntry {
    const NodeDescriptor* desc = nullptr;
    std::size_t plugin = 0;           // index into plugins
    std::shared_ptr<void> library;    // null for built-in nodes
  };
  // Order matters for destruction: types (pointing into manifests) go first, then the
  // static manifests, then the library handles.
  std::vector<std::shared_ptr<boost::dll::shared_library>> libraries;
  std::deque<PluginManifest> static_manifests;
  std::vector<PluginInfo> plugins;
  std::vector<PluginRefusal> refusals;
  std::set<std::string> seen_paths;  // canonical paths already tried
  std::map<std::string, TypeEntry> types;

  ~Impl() {
    types.clear();
    static_manifests.clear();
    libraries.clear();
  }

  Status refuse(const std::string& path, Status st) {
    refusals.push_back({path, st});
    spdlog::debug("plugin refused: {}", st.message());
    return st;
  }

  /// Registers the manifest's node types; returns the duplicates' message ("" if none).
  std::string add_types(const PluginManifest& m, std::size_t plugin_index, const std::shared_ptr<void>& lib) {
    std::vector<std::string> dups;
    for (const auto& d : m.nodes) {
      auto it = types.find(d.type_name());
      if (it != types.end()) {
        const auto& first = plugins[it->second.plugin];
        dups.push_back("node type '" + d.type_name() + "' is already provided by " + first.path +
                       " (plugin '" + first.name + "'); the first one wins, this one is ignored");
        continue;
      }
      types[d.type_name()] = TypeEntry{&d, plugin_index, lib};
      plugins[plugin_index].node_types.push_back(d.type_name());
    }
    std::string msg;
    for (const auto& s : dups) msg += (msg.empty() ? "" : "; ") + s;
    return msg;
  }
};

PluginRegistry::PluginRegistry() : impl_(std::make_unique<Impl>()) {}
PluginRegistry::~PluginRegistry() = default;

Status PluginRegistry::load_library(const std::string& path_in) {
  const std::string path = canonical_or_same(path_in);
  const std::string file = base_name(path);
  if (!impl_->seen_paths.insert(path).second) {
    // Already loaded (or already refused): not an error to ask twice.
    for (const auto& r : impl_->refusals)
      if (r.path == path) return r.reason;
    return OkStatus();
  }

  std::error_code ec;
  if (!fs::exists(path, ec))
    return impl_->refuse(path, NotFound(file + ": no such file (" + path + "); check the plugin path"));

  // 1. dlopen. Boost.DLL drops dlerror()'s text, so probe with dlopen first; the probe
  // handle is closed once Boost holds its own reference.
  dlerror();
  void* probe = dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL);
  if (!probe) {
    const char* err = dlerror();
    return impl_->refuse(
        path, Unavailable(file + ": cannot be loaded: " + std::string(err ? err : "unknown dlopen error") +
                          ". If a dependency is missing, install it or add its directory to "
                          "LD_LIBRARY_PATH; if the file is not a shared library, remove it from the plugin "
                          "directory"));
  }
  auto lib = std::make_shared<boost::dll::shared_library>();
  boost::dll::fs::error_code bec;
  lib->load(path, boost::dll::load_mode::rtld_lazy | boost::dll::load_mode::rtld_local, bec);
  dlclose(probe);
  if (bec || !lib->is_loaded())
    return impl_->refuse(path, Unavailable(file + ": cannot be loaded: " + bec.message()));

  // 2. header symbol
  if (!lib->has("mcdt_plugin_header"))
    return impl_->refuse(path, InvalidArgument(file + ": not an MCDT plugin (no 'mcdt_plugin_header' "
                                                      "symbol): build it with MCDT_PLUGIN(...) and "
                                                      "mcdt_add_plugin(), or move it out of the plugin "
                                                      "directory"));
  using HeaderFn = const PluginHeader*() noexcept;
  using ManifestFn = const PluginManifest*() noexcept;
  const PluginHeader* h = nullptr;
  try {
    HeaderFn* fn = lib->get_alias<HeaderFn>("mcdt_plugin_header");
    h = fn ? fn() : nullptr;
  } catch (const std::exception& e) {
    return impl_->refuse(path, InvalidArgument(file + ": cannot read 'mcdt_plugin_header': " + e.what()));
  }
  if (!h)
    return impl_->refuse(path, InvalidArgument(file + ": 'mcdt_plugin_header' returned null: the plugin is "
                                                      "broken; rebuild it with MCDT_PLUGIN(...)"));

  // 3. header checks
  if (h->magic != kPluginMagic)
    return impl_->refuse(path, Incompatible(file + ": not an MCDT plugin (bad header magic): rebuild it "
                                                   "with MCDT_PLUGIN(...) against this SDK"));
  if (h->abi_version != kPluginAbiVersion)
    return impl_->refuse(
        path, Incompatible(file + ": built for plugin ABI " + std::to_string(h->abi_version) +
                           ", this SDK speaks ABI " + std::to_string(kPluginAbiVersion) +
                           ": rebuild the plugin against this SDK"));
  const std::string plugin_sdk = std::to_string(h->sdk_major) + "." + std::to_string(h->sdk_minor);
  const std::string host_sdk = std::to_string(kSdkVersionMajor) + "." + std::to_string(kSdkVersionMinor);
  if (h->sdk_major != kSdkVersionMajor)
    return impl_->refuse(path, Incompatible(file + ": built against SDK " + plugin_sdk + ", this host is SDK " +
                                            host_sdk + " (major versions differ): rebuild the plugin "
                                                       "against this SDK"));
  if (h->sdk_minor > kSdkVersionMinor)
    return impl_->refuse(path, Incompatible(file + ": built against SDK " + plugin_sdk +
                                            ", newer than this host's SDK " + host_sdk +
                                            ": upgrade the host or rebuild the plugin against SDK " + host_sdk));
  const std::string tag = h->toolchain ? h->toolchain : "";
  if (tag != MCDT_TOOLCHAIN_TAG) {
    if (!env_flag("MCDT_ALLOW_TOOLCHAIN_MISMATCH"))
      return impl_->refuse(path, Incompatible(file + ": built with toolchain '" + tag + "', this host uses '" +
                                              MCDT_TOOLCHAIN_TAG +
                                              "': rebuild the plugin with the host's compiler, or set "
                                              "MCDT_ALLOW_TOOLCHAIN_MISMATCH=1 if you know they are "
                                              "ABI-compatible"));
    spdlog::warn("{}: toolchain '{}' differs from the host's '{}' (allowed by MCDT_ALLOW_TOOLCHAIN_MISMATCH)",
                 file, tag, MCDT_TOOLCHAIN_TAG);
  }

  // 4. manifest
  if (!lib->has("mcdt_plugin_manifest"))
    return impl_->refuse(path, InvalidArgument(file + ": has a header but no 'mcdt_plugin_manifest' symbol: "
                                                      "rebuild it with MCDT_PLUGIN(...)"));
  const PluginManifest* m = nullptr;
  try {
    ManifestFn* fn = lib->get_alias<ManifestFn>("mcdt_plugin_manifest");
    m = fn ? fn() : nullptr;
  } catch (const std::exception& e) {
    return impl_->refuse(path, InvalidArgument(file + ": cannot read 'mcdt_plugin_manifest': " + e.what()));
  }
  if (!m)
    return impl_->refuse(path, Internal(file + ": the plugin's manifest returned null (its registration code "
                                               "threw an exception): run its tests; check describe() of "
                                               "each node type"));

  // 5. register
  PluginInfo info;
  info.name = m->name.empty() ? (h->plugin_name ? h->plugin_name : file) : m->name;
  info.path = path;
  info.description = m->description;
  info.sdk_version = plugin_sdk;
  info.toolchain = tag;
  impl_->plugins.push_back(info);
  const std::size_t index = impl_->plugins.size() - 1;
  std::shared_ptr<void> handle = lib;
  std::string dups = impl_->add_types(*m, index, handle);
  if (impl_->plugins[index].node_types.empty() && !m->nodes.empty()) {
    // Everything it offers is already provided: do not keep it loaded.
    impl_->plugins.pop_back();
    return impl_->refuse(path, InvalidArgument(file + ": " + dups));
  }
  impl_->libraries.push_back(lib);
  spdlog::debug("plugin loaded: {} ({}), {} node types", info.name, path, impl_->plugins[index].node_types.size());
  if (!dups.empty()) return impl_->refuse(path, InvalidArgument(file + ": " + dups));
  return OkStatus();
}

Status PluginRegistry::load_directory(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return NotFound("plugin directory '" + dir + "' does not exist or is not a directory");
  std::vector<std::string> files;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code fec;
    if (!it->is_regular_file(fec) && !it->is_symlink(fec)) continue;
    const std::string name = it->path().filename().string();
    if (it->path().extension() == ".so" && name[0] != '.') files.push_back(it->path().string());
  }
  if (ec) return Unavailable("plugin directory '" + dir + "' cannot be read: " + ec.message());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) (void)load_library(f);
  return OkStatus();
}

Status PluginRegistry::load_default_paths() {
  if (const char* env = std::getenv("MCDT_PLUGIN_PATH")) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      auto colon = s.find(':', start);
      std::string dir = s.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
      if (!dir.empty()) {
        Status st = load_directory(dir);
        if (!st.ok()) spdlog::warn("$MCDT_PLUGIN_PATH: {}", st.message());
      }
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
  const std::string def = default_plugin_dir();
  if (is_dir(def)) return load_directory(def);
  spdlog::debug("default plugin directory '{}' does not exist", def);
  return OkStatus();
}

void PluginRegistry::add_static(PluginManifest manifest, std::string origin) {
  impl_->static_manifests.push_back(std::move(manifest));
  const PluginManifest& m = impl_->static_manifests.back();
  PluginInfo info;
  info.name = m.name;
  info.path = std::move(origin);
  info.description = m.description;
  info.sdk_version = std::to_string(kSdkVersionMajor) + "." + std::to_string(kSdkVersionMinor);
  info.toolchain = MCDT_TOOLCHAIN_TAG;
  impl_->plugins.push_back(info);
  std::string dups = impl_->add_types(m, impl_->plugins.size() - 1, nullptr);
  if (!dups.empty()) impl_->refusals.push_back({impl_->plugins.back().path, InvalidArgument(m.name + ": " + dups)});
}

const NodeDescriptor* PluginRegistry::find(const std::string& type_name) const {
  auto it = impl_->types.find(type_name);
  return it == impl_->types.end() ? nullptr : it->second.desc;
}

std::vector<std::string> PluginRegistry::node_types() const {
  std::vector<std::string> out;
  for (const auto& [name, e] : impl_->types) out.push_back(name);
  return out;  // std::map: already sorted
}

const std::vector<PluginInfo>& PluginRegistry::plugins() const { return impl_->plugins; }
const std::vector<PluginRefusal>& PluginRegistry::refusals() const { return impl_->refusals; }

const PluginInfo* PluginRegistry::plugin_of(const std::string& type_name) const {
  auto it = impl_->types.find(type_name);
  return it == impl_->types.end() ? nullptr : &impl_->plugins[it->second.plugin];
}

Result<NodeInstance> PluginRegistry::create(const std::string& type_name) const {
  auto it = impl_->types.find(type_name);
  if (it == impl_->types.end()) {
    const std::vector<std::string> types = node_types();
    const std::string known = join_list(types);
    return NotFound("unknown node type '" + type_name + "'" + did_you_mean_hint(type_name, types) +
                    ". Known node types: " + (known.empty() ? "none (no plugin loaded)" : known));
  }
  const auto& f = it->second.desc->factory();
  if (!f) return FailedPrecondition("node type '" + type_name + "' has no factory: register it with "
                                    "PluginBuilder::add<T>()");
  std::unique_ptr<Node> node;
  try {
    node = f();
  } catch (const std::exception& e) {
    return Internal("creating node type '" + type_name + "' threw " + e.what());
  } catch (...) {
    return Internal("creating node type '" + type_name + "' threw a non-standard exception");
  }
  if (!node) return Internal("the factory of node type '" + type_name + "' returned null");
  return NodeInstance(it->second.library, std::move(node));
}

std::string PluginRegistry::default_plugin_dir() {
#ifdef MCDT_DEFAULT_PLUGIN_DIR
  const std::string built = MCDT_DEFAULT_PLUGIN_DIR;
#else
  const std::string built;
#endif
  if (is_dir(built)) return built;
  // A moved or installed tree: <libdir>/mcdt/plugins next to libmcdt.so, or
  // <prefix>/lib/mcdt/plugins next to the running executable's bin/.
  std::vector<std::string> candidates;
  const std::string libdir = sdk_library_dir();
  if (!libdir.empty()) candidates.push_back((fs::path(libdir) / "mcdt" / "plugins").string());
  const std::string exedir = executable_dir();
  if (!exedir.empty()) candidates.push_back((fs::path(exedir) / ".." / "lib" / "mcdt" / "plugins").lexically_normal().string());
  for (const auto& c : candidates)
    if (is_dir(c)) return c;
  return built.empty() && !candidates.empty() ? candidates.front() : built;
}

}  // namespace mcdt
