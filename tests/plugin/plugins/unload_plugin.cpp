// Built with NO_GNU_UNIQUE so dlclose really unloads it. A static object's destructor
// appends "unloaded" to the file named by $MCDT_TEST_UNLOAD_FILE, and every node's
// destructor appends "node destroyed", so the test sees the order of events.
#include <cstdio>
#include <cstdlib>

#include <mcdt/plugin.hpp>

#include "test_nodes.hpp"

namespace {

void append(const char* what) {
  const char* path = std::getenv("MCDT_TEST_UNLOAD_FILE");
  if (!path) return;
  if (FILE* f = std::fopen(path, "a")) {
    std::fprintf(f, "%s\n", what);
    std::fclose(f);
  }
}

struct UnloadMarker {
  ~UnloadMarker() { append("unloaded"); }
} marker;

class UnloadNode : public mcdt::Node {
 public:
  static mcdt::NodeDescriptor describe() {
    return mcdt::NodeDescriptor("unload_node", mcdt::NodeKind::kSource, "Reports its destruction.")
        .output<mcdt::Scalar>("out", "nothing");
  }
  ~UnloadNode() override { append("node destroyed"); }
  mcdt::Status process(mcdt::ProcessContext&) override { return mcdt::OkStatus(); }
};

}  // namespace

MCDT_PLUGIN("test_unload", "Unloads for real") { plugin.add<UnloadNode>(); }
