// DetectorNode<D>: the SDK adapter that turns detect(input) into a detector node.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <mcdt/detector.hpp>
#include <mcdt/messages/frame.hpp>
#include <mcdt/testing/node_runner.hpp>

namespace mcdt {
namespace {

/// Finds the bounding box of the bright (> 128) pixels of its input: a stand-in detector
/// whose right answer is known, so the crop, resize and map can be checked end to end.
class BrightBlobDetector : public Detector {
 public:
  static constexpr const char* kTypeName = "bright_blob";
  static constexpr const char* kDoc = "test detector";
  static std::vector<ParamSpec> params() {
    return {ParamSpec::Int("input_size").def(100).range(1.0, 1e4).doc("input side, px")};
  }
  Status open(const Params& p, const NodeContext&) override {
    size_ = int(p.get<std::int64_t>("input_size"));
    return OkStatus();
  }
  vision::ResizeSpec input_spec() const override { return {size_, size_, vision::Fit::kStretch}; }
  Result<std::vector<Box>> detect(const cv::Mat& input) override {
    ++calls;
    last_type = input.type();
    last_pixel = input.at<cv::Vec3b>(input.rows / 2, input.cols / 2);
    cv::Mat gray, mask;
    cv::cvtColor(input, gray, cv::COLOR_BGR2GRAY);
    cv::threshold(gray, mask, 128, 255, cv::THRESH_BINARY);
    std::vector<cv::Point> pts;
    cv::findNonZero(mask, pts);
    if (pts.empty()) return std::vector<Box>{};
    cv::Rect r = cv::boundingRect(pts);
    Box b;
    b.left = r.x, b.top = r.y, b.right = r.x + r.width, b.bottom = r.y + r.height, b.score = 0.9f, b.class_id = 15;
    return std::vector<Box>{b};
  }
  int calls = 0;
  int last_type = -1;
  cv::Vec3b last_pixel;

 private:
  int size_ = 100;
};

using BlobNode = DetectorNode<BrightBlobDetector>;

Frame frame_with_blob(int w, int h, cv::Rect blob) {
  Frame f;
  f.image = cv::Mat(h, w, CV_8UC3, cv::Scalar::all(20));
  f.image(blob).setTo(cv::Scalar::all(250));
  return f;
}

TEST(DetectorNode, DescriptorHasPortsAndParams) {
  NodeDescriptor d = BlobNode::describe();
  EXPECT_EQ(d.type_name(), "bright_blob");
  EXPECT_EQ(d.kind(), NodeKind::kDetector);
  ASSERT_NE(d.find_input("image"), nullptr);
  ASSERT_NE(d.find_input("roi"), nullptr);
  EXPECT_TRUE(d.find_input("roi")->optional);
  ASSERT_NE(d.find_input("rois"), nullptr);
  ASSERT_NE(d.find_output("detections"), nullptr);
  EXPECT_NE(d.find_param("interpolation"), nullptr);
  EXPECT_NE(d.find_param("input_size"), nullptr);
}

TEST(DetectorNode, NoRoiMeansTheWholeImage) {
  auto r = testing::NodeRunner::create<BlobNode>();
  ASSERT_TRUE(r.open({{"input_size", std::int64_t{200}}}).ok());
  r.set_input("image", frame_with_blob(800, 400, {400, 100, 40, 200}), Stamp{from_seconds(1), 3, 1});
  ASSERT_TRUE(r.process().ok());
  const Detections* d = r.last<Detections>("detections");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->image_width, 800);
  EXPECT_DOUBLE_EQ(d->roi.width, 800);
  ASSERT_EQ(d->boxes.size(), 1u);
  EXPECT_NEAR(d->boxes[0].left, 400, 4);
  EXPECT_NEAR(d->boxes[0].right, 440, 4);
  EXPECT_NEAR(d->boxes[0].top, 100, 2);
  EXPECT_NEAR(d->boxes[0].bottom, 300, 2);
  EXPECT_EQ(r.outputs("detections").back().stamp().sequence, 3u);
}

TEST(DetectorNode, RoiIsCroppedResizedAndMappedBack) {
  auto r = testing::NodeRunner::create<BlobNode>();
  ASSERT_TRUE(r.open({{"input_size", std::int64_t{100}}}).ok());
  r.set_input("roi", RegionOfInterest{300, 50, 400, 300, RegionOfInterest::Origin::kTrack});
  r.set_input("image", frame_with_blob(1280, 720, {480, 120, 40, 160}));
  ASSERT_TRUE(r.process().ok());
  const Detections* d = r.last<Detections>("detections");
  ASSERT_NE(d, nullptr);
  EXPECT_DOUBLE_EQ(d->roi.x, 300);
  EXPECT_EQ(d->roi.origin, RegionOfInterest::Origin::kTrack);
  ASSERT_EQ(d->boxes.size(), 1u);
  // input px = 4 image px horizontally, 3 vertically: edges within one input pixel.
  EXPECT_NEAR(d->boxes[0].left, 480, 4);
  EXPECT_NEAR(d->boxes[0].right, 520, 4);
  EXPECT_NEAR(d->boxes[0].top, 120, 3);
  EXPECT_NEAR(d->boxes[0].bottom, 280, 3);
  EXPECT_EQ(r.node<BlobNode>().detector_calls(), 1u);
}

TEST(DetectorNode, PersonCutByTheRoiGivesATruncatedBox) {
  auto r = testing::NodeRunner::create<BlobNode>();
  ASSERT_TRUE(r.open().ok());
  r.set_input("roi", RegionOfInterest{0, 0, 200, 200, RegionOfInterest::Origin::kTrack});
  r.set_input("image", frame_with_blob(640, 480, {150, 100, 100, 200}));
  ASSERT_TRUE(r.process().ok());
  const Detections* d = r.last<Detections>("detections");
  ASSERT_EQ(d->boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(d->boxes[0].right, 200);
  EXPECT_DOUBLE_EQ(d->boxes[0].bottom, 200);
}

TEST(DetectorNode, RoiOffTheImageIsDidNotRun) {
  auto r = testing::NodeRunner::create<BlobNode>();
  ASSERT_TRUE(r.open().ok());
  r.set_input("roi", RegionOfInterest{2000, 0, 100, 100, RegionOfInterest::Origin::kTrack});
  r.set_input("image", frame_with_blob(640, 480, {10, 10, 10, 10}));
  ASSERT_TRUE(r.process().ok());
  EXPECT_TRUE(r.last_did_not_run());
  EXPECT_EQ(r.emitted_last_run("detections"), 0u);
}

TEST(DetectorNode, RgbAndMonoFramesReachTheDetectorAsBgr) {
  auto r = testing::NodeRunner::create<BlobNode>();
  ASSERT_TRUE(r.open().ok());
  Frame f;
  f.image = cv::Mat(100, 100, CV_8UC3, cv::Scalar(1, 2, 3));
  f.encoding = "rgb8";
  r.set_input("image", f);
  ASSERT_TRUE(r.process().ok());
  EXPECT_EQ(r.node<BlobNode>().detector().last_pixel, cv::Vec3b(3, 2, 1));
  Frame g;
  g.image = cv::Mat(100, 100, CV_8UC1, cv::Scalar(9));
  g.encoding = "mono8";
  r.set_input("image", g);
  ASSERT_TRUE(r.process().ok());
  EXPECT_EQ(r.node<BlobNode>().detector().last_type, CV_8UC3);
  Frame bad = g;
  bad.encoding = "bgr8";  // says colour, is gray
  r.set_input("image", bad);
  EXPECT_FALSE(r.process().ok());
}

TEST(DetectorNode, RegionSetRunsPerRegionAndMergesByNms) {
  auto r = testing::NodeRunner::create<BlobNode>();
  ASSERT_TRUE(r.open({{"input_size", std::int64_t{300}}}).ok());
  // Two overlapping tiles at native resolution; the blob lies in their overlap.
  RegionsOfInterest set;
  set.regions = {{0, 0, 300, 300, RegionOfInterest::Origin::kFixed}, {240, 0, 300, 300, RegionOfInterest::Origin::kFixed}};
  r.set_input("rois", set);
  r.set_input("roi", RegionOfInterest{0, 0, 10, 10, RegionOfInterest::Origin::kTrack});  // ignored: rois wins
  r.set_input("image", frame_with_blob(540, 300, {250, 100, 30, 80}));
  ASSERT_TRUE(r.process().ok());
  const Detections* d = r.last<Detections>("detections");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(r.node<BlobNode>().detector().calls, 2);
  ASSERT_EQ(d->boxes.size(), 1u);  // found in both tiles, merged
  EXPECT_DOUBLE_EQ(d->boxes[0].left, 250);
  EXPECT_DOUBLE_EQ(d->boxes[0].right, 280);
  EXPECT_DOUBLE_EQ(d->roi.width, 540);  // bounding box of the regions
}

TEST(DetectorNode, RunDetectorWithoutTheEngine) {
  BrightBlobDetector det;
  ASSERT_TRUE(det.open(Params({{"input_size", ParamValue{std::int64_t{64}}}}), {}).ok());
  Frame f = frame_with_blob(640, 480, {100, 100, 64, 128});
  auto res = run_detector(det, f.image, "bgr8", {{64, 64, 192, 192, RegionOfInterest::Origin::kTrack}});
  ASSERT_TRUE(res.ok());
  EXPECT_EQ(res->detector_calls, 1);
  ASSERT_EQ(res->detections.boxes.size(), 1u);
  EXPECT_NEAR(res->detections.boxes[0].left, 100, 3);
}

}  // namespace
}  // namespace mcdt
