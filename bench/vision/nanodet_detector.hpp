#pragma once
// NanoDet (opencv_dnn with the converted model of scripts/fetch_nanodet.sh) as a
// vision::Detector for the bench programs; ok() is false, with the reason in why(), when
// the model is absent or does not open.
#include <string>

#include <mcdt/params.hpp>

#include "nanodet_model.hpp"
#include "opencv_dnn.hpp"

namespace mcdt::benchvision {

class NanoDet : public vision::OpenCvDnn {
 public:
  explicit NanoDet(double score_threshold = 0.3) {
    Params p;
    for (const ParamSpec& s : vision::OpenCvDnn::params())
      if (s.default_value) p.set(s.name, *s.default_value);
    for (const auto& [k, v] : vision::nanodet_params(vision::nanodet_onnx_path())) p.set(k, v);
    p.set("score_threshold", score_threshold);
    const Status st = open(p, {});
    ok_ = st.ok();
    why_ = st.ok() ? "" : st.to_string() + " (run scripts/fetch_nanodet.sh)";
  }
  bool ok() const { return ok_; }
  const std::string& why() const { return why_; }

 private:
  bool ok_ = false;
  std::string why_;
};

}  // namespace mcdt::benchvision
