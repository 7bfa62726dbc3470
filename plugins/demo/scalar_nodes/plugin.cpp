#include <mcdt/plugin.hpp>

#include "scalar_nodes.hpp"

MCDT_PLUGIN("demo", "Demo nodes on scalars: a counter source, a gain and a printer") {
  plugin.add<mcdt::demo::CounterSource>();
  plugin.add<mcdt::demo::Gain>();
  plugin.add<mcdt::demo::ScalarPrinter>();
}
