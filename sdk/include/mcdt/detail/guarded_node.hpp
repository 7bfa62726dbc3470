#pragma once
// GuardedNode<T>: wraps a plugin's node so no exception leaves the plugin. It is a
// template instantiated inside the plugin's own translation unit, so the try/catch code
// lives in the plugin library.

#include <exception>
#include <string>

#include "mcdt/node.hpp"

namespace mcdt::detail {

template <class T>
class GuardedNode final : public Node {
 public:
  Status open(const Params& params, const NodeContext& context) noexcept override {
    return guard("open", [&] { return impl_.open(params, context); });
  }
  Status process(ProcessContext& ctx) noexcept override {
    return guard("process", [&] { return impl_.process(ctx); });
  }
  void close() noexcept override {
    (void)guard("close", [&] {
      impl_.close();
      return OkStatus();
    });
  }

 private:
  template <class F>
  static Status guard(const char* what, F&& f) noexcept {
    try {
      return f();
    } catch (const std::exception& e) {
      return Internal(std::string(what) + "() threw " + e.what());
    } catch (...) {
      return Internal(std::string(what) + "() threw a non-standard exception");
    }
  }
  T impl_;
};

}  // namespace mcdt::detail
