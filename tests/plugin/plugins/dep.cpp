// A dependency of mcdt_test_needs_dep, deliberately not on its RPATH.
extern "C" __attribute__((visibility("default"))) int mcdt_test_dep_value() { return 7; }
