// An ordinary shared library: no mcdt_plugin_header.
extern "C" __attribute__((visibility("default"))) int not_a_plugin_answer() { return 42; }
