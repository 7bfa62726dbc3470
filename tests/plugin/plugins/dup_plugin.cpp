// Defines "test_source" again (a duplicate of mcdt_test_good) plus one type of its own.
#include <mcdt/plugin.hpp>

#include "test_nodes.hpp"

namespace {
class DupOnly : public mcdt_test::TestSource {
 public:
  static mcdt::NodeDescriptor describe() {
    return mcdt::NodeDescriptor("dup_only", mcdt::NodeKind::kSource, "Only in the dup plugin.")
        .output<mcdt::Scalar>("out", "counter");
  }
};
}  // namespace

MCDT_PLUGIN("test_dup", "Duplicates test_source") {
  plugin.add<mcdt_test::TestSource>();
  plugin.add<DupOnly>();
}
