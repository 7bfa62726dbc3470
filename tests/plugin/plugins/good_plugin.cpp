#include <mcdt/plugin.hpp>

#include "test_nodes.hpp"

MCDT_PLUGIN("test_good", "A well-formed test plugin") {
  plugin.add<mcdt_test::TestSource>();
  plugin.add<mcdt_test::TestThrower>();
  plugin.add<mcdt_test::TestThrowerInt>();
}
