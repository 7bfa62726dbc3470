// Registration throws: the MCDT_PLUGIN macro catches it and the manifest returns null.
#include <stdexcept>

#include <mcdt/plugin.hpp>

MCDT_PLUGIN("test_throwing_manifest", "Registration fails") {
  (void)plugin;
  throw std::runtime_error("registration failed on purpose");
}
