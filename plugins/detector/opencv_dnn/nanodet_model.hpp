#pragma once
/// \file
/// Where scripts/fetch_nanodet.sh leaves the converted NanoDet model, and the opencv_dnn
/// parameters that run it (the tests, benchmarks and evaluations use these; a pipeline
/// YAML writes the same values, see README.md).

#include <map>
#include <string>

#include <mcdt/params.hpp>

namespace mcdt::vision {

/// The model cache: $MCDT_MODEL_CACHE, else ${XDG_CACHE_HOME:-$HOME/.cache}/mcdt/models
/// (the same rule as scripts/fetch_nanodet.sh).
std::string model_cache_dir();

/// "cache:<file>" -> <model cache>/<file> (so a pipeline YAML can name a fetched model on
/// any machine); any other path unchanged.
std::string resolve_model_path(const std::string& path);

/// $MCDT_NANODET_ONNX, else <model cache>/nanodet_416.onnx.
std::string nanodet_onnx_path();
/// The TF.js original next to it: <cache>/nanodet-3.0.4/nanodet.json.
std::string nanodet_tfjs_path();

/// NanoDet-m 416 as trained (RangiLyu/nanodet configs): BGR, mean [103.53, 116.28,
/// 123.675], std [57.375, 57.12, 58.395], stretched to 416 x 416, COCO person = class 0,
/// reg_max 10, legacy cell centres (+0.5); score 0.3 and NMS 0.45 as the SSD's.
std::map<std::string, ParamValue> nanodet_params(const std::string& onnx_path);

}  // namespace mcdt::vision
