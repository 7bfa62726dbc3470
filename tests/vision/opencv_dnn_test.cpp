// opencv_dnn: the SSD and YOLO decoders on tiny generated ONNX models, box mapping
// through the node, and the errors for missing / garbage / wrong-shape models.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <mcdt/messages/frame.hpp>
#include <mcdt/testing/node_runner.hpp>

#include "nanodet_model.hpp"
#include "opencv_dnn.hpp"

namespace mcdt::vision {
namespace {

using DnnNode = DetectorNode<OpenCvDnn>;

std::string model(const char* name) { return std::string(MCDT_VISION_MODELS_DIR) + "/" + name; }

#define REQUIRE_MODELS()                                                                            \
  if (!MCDT_VISION_HAVE_MODELS)                                                                     \
  GTEST_SKIP() << "test models not generated: install python3-onnx python3-numpy and re-run cmake"

Frame gray_frame(int w, int h) {
  Frame f;
  f.image = cv::Mat(h, w, CV_8UC3, cv::Scalar::all(90));
  return f;
}

const Detections* run(testing::NodeRunner& r, int w, int h, const RegionOfInterest* roi = nullptr) {
  if (roi) r.set_input("roi", *roi);
  r.set_input("image", gray_frame(w, h));
  Status st = r.process();
  EXPECT_TRUE(st.ok()) << st.to_string();
  return r.last<Detections>("detections");
}

TEST(OpenCvDnn, SsdDecoderClassScoreAndNms) {
  REQUIRE_MODELS();
  auto r = testing::NodeRunner::create<DnnNode>();
  ASSERT_TRUE(r.open({{"model", model("ssd_test.onnx")}}).ok());
  EXPECT_EQ(r.node<DnnNode>().detector().decoder(), DnnDecoder::kSsd);
  const Detections* d = run(r, 300, 300);
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(d->boxes.size(), 1u);  // car filtered, weak person dropped, duplicate NMS'ed
  EXPECT_NEAR(d->boxes[0].left, 75, 1e-3);
  EXPECT_NEAR(d->boxes[0].top, 30, 1e-3);
  EXPECT_NEAR(d->boxes[0].right, 150, 1e-3);
  EXPECT_NEAR(d->boxes[0].bottom, 270, 1e-3);
  EXPECT_NEAR(d->boxes[0].score, 0.9, 1e-5);
  EXPECT_EQ(d->boxes[0].class_id, 15);
}

TEST(OpenCvDnn, SsdBoxesMapBackThroughANonSquareRoi) {
  REQUIRE_MODELS();
  auto r = testing::NodeRunner::create<DnnNode>();
  ASSERT_TRUE(r.open({{"model", model("ssd_test.onnx")}, {"person_class_ids", std::vector<double>{}}}).ok());
  RegionOfInterest roi{100, 50, 200, 100, RegionOfInterest::Origin::kTrack};
  const Detections* d = run(r, 640, 480, &roi);
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(d->boxes.size(), 2u);  // all classes: the car too
  const Box& p = d->boxes[1].class_id == 15 ? d->boxes[1] : d->boxes[0];
  EXPECT_NEAR(p.left, 150, 1e-3);   // 100 + 75 / 1.5
  EXPECT_NEAR(p.right, 200, 1e-3);  // 100 + 150 / 1.5
  EXPECT_NEAR(p.top, 60, 1e-3);     // 50 + 30 / 3
  EXPECT_NEAR(p.bottom, 140, 1e-3); // 50 + 270 / 3
}

TEST(OpenCvDnn, YoloV5Decoder) {
  REQUIRE_MODELS();
  auto r = testing::NodeRunner::create<DnnNode>();
  Status st = r.open({{"model", model("yolov5_test.onnx")},
                      {"input_width", std::int64_t{320}},
                      {"input_height", std::int64_t{320}},
                      {"person_class_ids", std::vector<double>{0}},
                      {"mean", std::vector<double>{0, 0, 0}},
                      {"scale", 1.0 / 255},
                      {"swap_rb", true}});
  ASSERT_TRUE(st.ok()) << st.to_string();
  EXPECT_EQ(r.node<DnnNode>().detector().decoder(), DnnDecoder::kYoloV5);
  const Detections* d = run(r, 320, 320);
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(d->boxes.size(), 1u);
  EXPECT_NEAR(d->boxes[0].left, 128, 1e-3);
  EXPECT_NEAR(d->boxes[0].right, 192, 1e-3);
  EXPECT_NEAR(d->boxes[0].top, 40, 1e-3);
  EXPECT_NEAR(d->boxes[0].bottom, 200, 1e-3);
  EXPECT_NEAR(d->boxes[0].score, 0.72, 1e-5);
  EXPECT_EQ(d->boxes[0].class_id, 0);
}

TEST(OpenCvDnn, YoloV5LetterboxMapsBackToTheRoi) {
  REQUIRE_MODELS();
  auto r = testing::NodeRunner::create<DnnNode>();
  ASSERT_TRUE(r.open({{"model", model("yolov5_test.onnx")},
                      {"decoder", std::string("yolov5")},
                      {"input_width", std::int64_t{320}},
                      {"input_height", std::int64_t{320}},
                      {"fit", std::string("letterbox")},
                      {"person_class_ids", std::vector<double>{0}},
                      {"output_class_id", std::int64_t{15}}})
                  .ok());
  RegionOfInterest roi{0, 80, 640, 320, RegionOfInterest::Origin::kTrack};  // 2:1 -> scale 0.5, pad 80
  const Detections* d = run(r, 640, 480, &roi);
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(d->boxes.size(), 1u);
  EXPECT_NEAR(d->boxes[0].left, 256, 1e-3);
  EXPECT_NEAR(d->boxes[0].right, 384, 1e-3);
  EXPECT_NEAR(d->boxes[0].top, 80, 1e-3);  // above the content: cut to the ROI
  EXPECT_NEAR(d->boxes[0].bottom, 80 + 240, 1e-3);
  EXPECT_EQ(d->boxes[0].class_id, 15);
}

TEST(OpenCvDnn, YoloV8Decoder) {
  REQUIRE_MODELS();
  for (const char* dec : {"auto", "yolov8"}) {
    auto r = testing::NodeRunner::create<DnnNode>();
    ASSERT_TRUE(r.open({{"model", model("yolov8_test.onnx")},
                        {"decoder", std::string(dec)},
                        {"input_width", std::int64_t{320}},
                        {"input_height", std::int64_t{320}},
                        {"person_class_ids", std::vector<double>{}}})
                    .ok());
    EXPECT_EQ(r.node<DnnNode>().detector().decoder(), DnnDecoder::kYoloV8);
    const Detections* d = run(r, 320, 320);
    ASSERT_NE(d, nullptr);
    ASSERT_EQ(d->boxes.size(), 2u) << dec;
    EXPECT_EQ(d->boxes[0].class_id, 0);
    EXPECT_NEAR(d->boxes[0].score, 0.85, 1e-5);
    EXPECT_NEAR(d->boxes[0].left, 120, 1e-3);
    EXPECT_NEAR(d->boxes[0].right, 200, 1e-3);
    EXPECT_NEAR(d->boxes[0].top, 60, 1e-3);
    EXPECT_NEAR(d->boxes[0].bottom, 260, 1e-3);
    EXPECT_EQ(d->boxes[1].class_id, 1);
  }
}

TEST(OpenCvDnn, MissingModelNamesTheFile) {
  auto r = testing::NodeRunner::create<DnnNode>();
  Status st = r.open({{"model", std::string("/nonexistent/ssd300.caffemodel")},
                      {"config", std::string("/nonexistent/deploy.prototxt")}});
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), StatusCode::kNotFound);
  EXPECT_NE(st.message().find("/nonexistent/ssd300.caffemodel"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("does not exist"), std::string::npos);
  // The model parameter is required.
  auto q = testing::NodeRunner::create<DnnNode>();
  EXPECT_FALSE(q.open().ok());
  // A caffemodel without its prototxt.
  auto c = testing::NodeRunner::create<DnnNode>();
  const std::string tmp = (std::filesystem::temp_directory_path() / "mcdt_vision_x.caffemodel").string();
  { std::ofstream(tmp) << "x"; }
  st = c.open({{"model", tmp}});
  EXPECT_NE(st.message().find("prototxt"), std::string::npos) << st.message();
  std::remove(tmp.c_str());
}

TEST(OpenCvDnn, GarbageModelNamesTheFileAndTheFormats) {
  const std::string tmp = (std::filesystem::temp_directory_path() / "mcdt_vision_garbage.onnx").string();
  {
    std::ofstream f(tmp, std::ios::binary);
    for (int i = 0; i < 1000; ++i) f.put(char((i * 7919) & 0xff));
  }
  auto r = testing::NodeRunner::create<DnnNode>();
  Status st = r.open({{"model", tmp}});
  std::remove(tmp.c_str());
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find(tmp), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("ONNX"), std::string::npos) << st.message();
}

TEST(OpenCvDnn, WrongOutputShapeSaysWhatWasExpected) {
  REQUIRE_MODELS();
  auto r = testing::NodeRunner::create<DnnNode>();
  Status st = r.open({{"model", model("wrong_shape.onnx")}});
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("wrong_shape.onnx"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("[1, 2, 3, 4]"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("[1, 1, N, 7]"), std::string::npos) << st.message();
  // A decoder forced onto a model of another layout.
  auto q = testing::NodeRunner::create<DnnNode>();
  st = q.open({{"model", model("ssd_test.onnx")}, {"decoder", std::string("yolov8")}});
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("yolov8"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("[1, 4 + C, N]"), std::string::npos) << st.message();
}

TEST(OpenCvDnn, UnavailableBackendOrTargetIsRefusedAtOpen) {
  REQUIRE_MODELS();
  const std::string available = available_dnn_devices();
  for (const auto& [backend, target] : std::vector<std::pair<std::string, std::string>>{
           {"cuda", "cuda"}, {"cuda", "cuda_fp16"}, {"opencv", "opencl"}, {"opencv", "cuda"}}) {
    if (available.find(backend + "/" + target) != std::string::npos) continue;  // a CUDA / OpenCL build
    auto r = testing::NodeRunner::create<DnnNode>();
    Status st = r.open({{"model", model("ssd_test.onnx")}, {"backend", backend}, {"target", target}});
    ASSERT_FALSE(st.ok()) << backend << "/" << target;
    EXPECT_NE(st.message().find("backend '" + backend + "' / target '" + target + "' is not available"),
              std::string::npos) << st.message();
    EXPECT_NE(st.message().find("available: " + available), std::string::npos) << st.message();
  }
  // What this build has runs, and says what it runs on.
  auto r = testing::NodeRunner::create<DnnNode>();
  ASSERT_TRUE(r.open({{"model", model("ssd_test.onnx")}, {"backend", std::string("opencv")},
                      {"target", std::string("cpu")}})
                  .ok());
  EXPECT_EQ(r.node<DnnNode>().detector().backend_used(), "opencv/cpu");
  ASSERT_NE(run(r, 300, 300), nullptr);
}

TEST(OpenCvDnn, NanoDetHeadIsFoundByShapeAndDecoded) {
  REQUIRE_MODELS();
  auto r = testing::NodeRunner::create<DnnNode>();
  Status st = r.open({{"model", model("nanodet_test.onnx")},
                      {"input_width", std::int64_t{64}},
                      {"input_height", std::int64_t{64}},
                      {"person_class_ids", std::vector<double>{0}}});
  ASSERT_TRUE(st.ok()) << st.to_string();
  EXPECT_EQ(r.node<DnnNode>().detector().decoder(), DnnDecoder::kNanoDet);
  const Detections* d = run(r, 128, 128);  // the 64x64 input is the frame at half size
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(d->boxes.size(), 1u);  // class 1 filtered, the weaker overlapping person NMS'ed
  EXPECT_NEAR(d->boxes[0].left, 48, 1e-3);
  EXPECT_NEAR(d->boxes[0].top, 16, 1e-3);
  EXPECT_NEAR(d->boxes[0].right, 112, 1e-3);
  EXPECT_NEAR(d->boxes[0].bottom, 80, 1e-3);
  EXPECT_NEAR(d->boxes[0].score, 0.8, 1e-5);
}

TEST(OpenCvDnn, NanoDetDecoderOnASingleOutputModelIsRefused) {
  REQUIRE_MODELS();
  auto r = testing::NodeRunner::create<DnnNode>();
  Status st = r.open({{"model", model("ssd_test.onnx")}, {"decoder", std::string("nanodet")}});
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("do not fit decoder 'nanodet'"), std::string::npos) << st.message();
  // A NanoDet head read with the wrong reg_max: its distributions look like scores.
  auto q = testing::NodeRunner::create<DnnNode>();
  st = q.open({{"model", model("nanodet_test.onnx")}, {"input_width", std::int64_t{64}},
               {"input_height", std::int64_t{64}}, {"nanodet_reg_max", std::int64_t{7}}});
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("[1, N, 32]"), std::string::npos) << st.message();
}

TEST(OpenCvDnn, CachePrefixNamesAFileInTheModelCache) {
  const char* old = std::getenv("MCDT_MODEL_CACHE");
  const std::string saved = old ? old : "";
  ::setenv("MCDT_MODEL_CACHE", "/nonexistent/models", 1);
  EXPECT_EQ(resolve_model_path("cache:nanodet_416.onnx"), "/nonexistent/models/nanodet_416.onnx");
  EXPECT_EQ(resolve_model_path("models/cache:x.onnx"), "models/cache:x.onnx");  // only as a prefix
  auto r = testing::NodeRunner::create<DnnNode>();
  Status st = r.open({{"model", std::string("cache:absent.onnx")}});
  EXPECT_EQ(st.code(), StatusCode::kNotFound);
  EXPECT_NE(st.message().find("/nonexistent/models/absent.onnx"), std::string::npos) << st.message();
  if (old) ::setenv("MCDT_MODEL_CACHE", saved.c_str(), 1);
  else ::unsetenv("MCDT_MODEL_CACHE");
}

TEST(DnnDecoders, ShapesAndAuto) {
  int ssd[] = {1, 1, 5, 7};
  EXPECT_EQ(*resolve_decoder(DnnDecoder::kAuto, cv::Mat(4, ssd, CV_32F, cv::Scalar(0))), DnnDecoder::kSsd);
  int v5[] = {1, 25200, 85};
  EXPECT_EQ(*resolve_decoder(DnnDecoder::kAuto, cv::Mat(3, v5, CV_32F, cv::Scalar(0))), DnnDecoder::kYoloV5);
  int v8[] = {1, 84, 8400};
  EXPECT_EQ(*resolve_decoder(DnnDecoder::kAuto, cv::Mat(3, v8, CV_32F, cv::Scalar(0))), DnnDecoder::kYoloV8);
  int bad[] = {1, 10};
  EXPECT_FALSE(resolve_decoder(DnnDecoder::kAuto, cv::Mat(2, bad, CV_32F, cv::Scalar(0))).ok());
}

}  // namespace
}  // namespace mcdt::vision
