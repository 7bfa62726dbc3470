#include "nanodet_model.hpp"

#include <cstdlib>
#include <vector>

namespace mcdt::vision {

namespace {
std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : std::string();
}

}  // namespace

std::string model_cache_dir() {
  if (auto c = env("MCDT_MODEL_CACHE"); !c.empty()) return c;
  if (auto x = env("XDG_CACHE_HOME"); !x.empty()) return x + "/mcdt/models";
  return env("HOME") + "/.cache/mcdt/models";
}

std::string resolve_model_path(const std::string& path) {
  static const std::string prefix = "cache:";
  return path.rfind(prefix, 0) == 0 ? model_cache_dir() + "/" + path.substr(prefix.size()) : path;
}

std::string nanodet_onnx_path() {
  if (auto p = env("MCDT_NANODET_ONNX"); !p.empty()) return p;
  return model_cache_dir() + "/nanodet_416.onnx";
}

std::string nanodet_tfjs_path() { return model_cache_dir() + "/nanodet-3.0.4/nanodet.json"; }

std::map<std::string, ParamValue> nanodet_params(const std::string& onnx_path) {
  return {
      {"model", onnx_path},
      {"decoder", std::string("nanodet")},
      {"input_width", std::int64_t{416}},
      {"input_height", std::int64_t{416}},
      {"mean", std::vector<double>{103.53, 116.28, 123.675}},
      {"std", std::vector<double>{57.375, 57.12, 58.395}},
      {"person_class_ids", std::vector<std::int64_t>{0}},
      {"nanodet_reg_max", std::int64_t{10}},
      {"nanodet_center_offset", 0.5},
  };
}

}  // namespace mcdt::vision
