// hog_people finds the pedestrians of OpenCV's sample video vtest.avi, on the whole
// frame and on a ROI around one of them.
#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/videoio.hpp>

#include <mcdt/messages/frame.hpp>
#include <mcdt/testing/node_runner.hpp>
#include <mcdt/vision/boxes.hpp>

#include "hog_people.hpp"

namespace mcdt::vision {
namespace {

using HogNode = DetectorNode<HogPeople>;

cv::Mat vtest_frame(int index) {
  const std::string path = MCDT_VTEST_AVI;
  if (path.empty() || !std::filesystem::exists(path)) return {};
  cv::VideoCapture cap(path);
  cv::Mat img;
  for (int i = 0; i <= index; ++i) cap.read(img);
  return img;
}

#define REQUIRE_VTEST(img)                                                                           \
  if ((img).empty())                                                                                 \
  GTEST_SKIP() << "vtest.avi not found under /usr/share/doc/opencv-doc/examples/data (apt install "  \
                  "opencv-doc, then re-run cmake)"

std::vector<Box> detect(const cv::Mat& img, std::map<std::string, ParamValue> params,
                        const RegionOfInterest* roi = nullptr) {
  auto r = testing::NodeRunner::create<HogNode>();
  Status st = r.open(params);
  EXPECT_TRUE(st.ok()) << st.to_string();
  if (roi) r.set_input("roi", *roi);
  r.set_input("image", Frame{img, "bgr8", "vtest"});
  st = r.process();
  EXPECT_TRUE(st.ok()) << st.to_string();
  const Detections* d = r.last<Detections>("detections");
  return d ? d->boxes : std::vector<Box>{};
}

TEST(HogPeople, FindsThePedestriansOfAVtestFrame) {
  cv::Mat img = vtest_frame(10);
  REQUIRE_VTEST(img);
  // Native resolution (input height = image height): vtest's walkers are ~100-170 px tall.
  auto boxes = detect(img, {{"input_height", std::int64_t{img.rows}}});
  ASSERT_GE(boxes.size(), 3u) << "HOG found " << boxes.size() << " persons";
  for (const Box& b : boxes) {
    EXPECT_GE(b.left, 0);
    EXPECT_LE(b.right, img.cols);
    EXPECT_GE(b.top, 0);
    EXPECT_LE(b.bottom, img.rows);
    EXPECT_GT(b.height(), 1.5 * b.width()) << "a standing person is tall and thin";
    EXPECT_GT(b.height(), 50);
    EXPECT_EQ(b.class_id, 15);
  }
}

TEST(HogPeople, FindsTheSamePersonOnItsRoi) {
  cv::Mat img = vtest_frame(10);
  REQUIRE_VTEST(img);
  auto full = detect(img, {{"input_height", std::int64_t{img.rows}}});
  ASSERT_FALSE(full.empty());
  int matched = 0;
  for (const Box& p : full) {
    // An active-ROI-like region: the person plus margins, 4:3, about 1.6 x its height.
    const double h = 1.6 * p.height(), w = h * 4.0 / 3.0;
    RegionOfInterest roi{0.5 * (p.left + p.right) - w / 2, 0.5 * (p.top + p.bottom) - h / 2, w, h,
                         RegionOfInterest::Origin::kTrack};
    auto boxes = detect(img, {}, &roi);  // default input_height 256: the person is ~160 px
    double best = 0;
    for (const Box& b : boxes) best = std::max(best, iou(b, p));
    if (best > 0.5) ++matched;
  }
  EXPECT_GE(matched, int(full.size() + 1) / 2) << matched << " of " << full.size() << " persons re-found on their ROI";
}

TEST(HogPeople, ShrinkingTheWholeFrameLosesPersons) {
  cv::Mat img = vtest_frame(10);
  REQUIRE_VTEST(img);
  auto native = detect(img, {{"input_height", std::int64_t{img.rows}}});
  auto shrunk = detect(img, {{"input_height", std::int64_t{192}}});  // 1/3: persons ~40-60 px
  EXPECT_LT(shrunk.size(), native.size());
}

}  // namespace
}  // namespace mcdt::vision
