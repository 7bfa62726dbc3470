// Links libmcdt_test_dep.so but has no RPATH to it: dlopen fails with a missing dependency.
#include <mcdt/plugin.hpp>

#include "test_nodes.hpp"

extern "C" int mcdt_test_dep_value();

namespace {
class NeedsDep : public mcdt_test::TestSource {
 public:
  static mcdt::NodeDescriptor describe() {
    return mcdt::NodeDescriptor("needs_dep_node", mcdt::NodeKind::kSource, "Needs libmcdt_test_dep.")
        .output<mcdt::Scalar>("out", "counter")
        .param(mcdt::ParamSpec::Int("v").def(mcdt_test_dep_value()).doc("x"));
  }
};
}  // namespace

MCDT_PLUGIN("test_needs_dep", "Has a missing dependency") { plugin.add<NeedsDep>(); }
