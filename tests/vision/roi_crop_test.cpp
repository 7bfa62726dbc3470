// ROI crop/resize and the map back to full-image pixels; IoU and NMS.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <mcdt/vision/boxes.hpp>
#include <mcdt/vision/roi_crop.hpp>

namespace mcdt::vision {
namespace {

Box box(double l, double t, double r, double b, float s = 1.f, int c = 15) {
  Box x;
  x.left = l, x.top = t, x.right = r, x.bottom = b, x.score = s, x.class_id = c;
  return x;
}

// An image whose pixel (x, y) stores x in channel 0 and y in channel 1 (mod 256 is not
// needed for the sizes used), so the crop's content tells where it came from.
cv::Mat coordinate_image(int w, int h) {
  cv::Mat m(h, w, CV_16UC2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<cv::Vec2w>(y, x) = cv::Vec2w(ushort(x), ushort(y));
  return m;
}

TEST(RoiCrop, PixelRectFloorsCeilsAndClips) {
  EXPECT_EQ(pixel_rect({10.4, 20.6, 30.2, 40.1}, {640, 480}), cv::Rect(10, 20, 31, 41));
  EXPECT_EQ(pixel_rect({-50, -10, 100, 100}, {640, 480}), cv::Rect(0, 0, 50, 90));
  EXPECT_EQ(pixel_rect({600, 400, 100, 100}, {640, 480}), cv::Rect(600, 400, 40, 80));
  EXPECT_EQ(pixel_rect({700, 0, 10, 10}, {640, 480}).area(), 0);
  EXPECT_EQ(pixel_rect({0, 0, 0, 10}, {640, 480}).area(), 0);
  EXPECT_EQ(pixel_rect({NAN, 0, 10, 10}, {640, 480}).area(), 0);
}

TEST(RoiCrop, SquareRoiStretchMapsBack) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(1, 2, 3));
  auto c = crop_and_resize(img, {100, 50, 150, 150}, {300, 300, Fit::kStretch});
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  EXPECT_EQ(c->input.size(), cv::Size(300, 300));
  EXPECT_DOUBLE_EQ(c->scale_x, 2.0);
  EXPECT_DOUBLE_EQ(c->scale_y, 2.0);
  Box m = c->to_image(box(30, 60, 90, 240));
  EXPECT_DOUBLE_EQ(m.left, 115);
  EXPECT_DOUBLE_EQ(m.top, 80);
  EXPECT_DOUBLE_EQ(m.right, 145);
  EXPECT_DOUBLE_EQ(m.bottom, 170);
  // The whole input maps to the whole ROI.
  Box all = c->to_image(box(0, 0, 300, 300));
  EXPECT_DOUBLE_EQ(all.left, 100);
  EXPECT_DOUBLE_EQ(all.right, 250);
  EXPECT_DOUBLE_EQ(all.top, 50);
  EXPECT_DOUBLE_EQ(all.bottom, 200);
}

TEST(RoiCrop, NonSquareRoiStretchHasTwoScales) {
  cv::Mat img(1086, 2040, CV_8UC3, cv::Scalar::all(0));
  auto c = crop_and_resize(img, {1000, 300, 400, 300}, {300, 300, Fit::kStretch});  // 4:3 ROI
  ASSERT_TRUE(c.ok());
  EXPECT_DOUBLE_EQ(c->scale_x, 0.75);
  EXPECT_DOUBLE_EQ(c->scale_y, 1.0);
  Box m = c->to_image(box(150, 30, 225, 270));
  EXPECT_DOUBLE_EQ(m.left, 1200);
  EXPECT_DOUBLE_EQ(m.right, 1300);
  EXPECT_DOUBLE_EQ(m.top, 330);
  EXPECT_DOUBLE_EQ(m.bottom, 570);
}

TEST(RoiCrop, RoiClippedByTheBorderUsesOnlyTheVisiblePart) {
  cv::Mat img = coordinate_image(640, 480);
  // Half of this ROI lies left of the image and below it.
  auto c = crop_and_resize(img, {-100, 380, 200, 200}, {100, 100, Fit::kStretch, Interpolation::kNearest});
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->source, cv::Rect(0, 380, 100, 100));
  EXPECT_DOUBLE_EQ(c->scale_x, 1.0);
  // Input pixel (0,0) is image pixel (0,380): the clipped crop is not shifted.
  EXPECT_EQ(c->input.at<cv::Vec2w>(0, 0), cv::Vec2w(0, 380));
  EXPECT_EQ(c->input.at<cv::Vec2w>(99, 99), cv::Vec2w(99, 479));
  Box m = c->to_image(box(10, 20, 60, 100));
  EXPECT_DOUBLE_EQ(m.left, 10);
  EXPECT_DOUBLE_EQ(m.top, 400);
  EXPECT_DOUBLE_EQ(m.bottom, 480);
}

TEST(RoiCrop, NoResizeIsAViewIntoTheImage) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar::all(7));
  auto c = crop_and_resize(img, {200, 100, 300, 300}, {300, 300, Fit::kStretch});
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->input.data, img.ptr(100, 200));  // no copy, no pixel outside the ROI read
}

TEST(RoiCrop, LetterboxKeepsAspectAndPads) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(10, 20, 30));
  auto c = crop_and_resize(img, {0, 80, 640, 320}, {320, 320, Fit::kLetterbox});
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->input.size(), cv::Size(320, 320));
  EXPECT_DOUBLE_EQ(c->scale_x, 0.5);
  EXPECT_DOUBLE_EQ(c->scale_y, 0.5);
  EXPECT_EQ(c->content, cv::Rect(0, 80, 320, 160));
  EXPECT_EQ(c->input.at<cv::Vec3b>(10, 10), cv::Vec3b(114, 114, 114));    // padding
  EXPECT_EQ(c->input.at<cv::Vec3b>(160, 160), cv::Vec3b(10, 20, 30));     // content
  Box m = c->to_image(box(100, 40, 200, 200));  // top on the padding: cut to the ROI
  EXPECT_DOUBLE_EQ(m.left, 200);
  EXPECT_DOUBLE_EQ(m.right, 400);
  EXPECT_DOUBLE_EQ(m.top, 80);
  EXPECT_DOUBLE_EQ(m.bottom, 80 + (200 - 80) * 2.0);
}

TEST(RoiCrop, HeightFitKeepsAspect) {
  cv::Mat img(2160, 3840, CV_8UC3, cv::Scalar::all(0));
  ResizeSpec s;
  s.fit = Fit::kHeight;
  s.height = 256;
  auto c = crop_and_resize(img, {1000, 1000, 1024, 768}, s);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->input.size(), cv::Size(341, 256));
  EXPECT_NEAR(c->scale_x, c->scale_y, 1e-3);
  s.max_width = 200;
  auto d = crop_and_resize(img, {0, 0, 3840, 768}, s);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->input.cols, 200);
}

TEST(RoiCrop, AllInterpolationsGiveTheSameSizeAndMap) {
  cv::Mat img(2160, 3840, CV_8UC3);
  cv::randu(img, 0, 255);
  for (auto i : {Interpolation::kLinear, Interpolation::kArea, Interpolation::kPyrLinear, Interpolation::kNearest}) {
    auto c = crop_and_resize(img, {500, 300, 1600, 1200}, {300, 300, Fit::kStretch, i});
    ASSERT_TRUE(c.ok()) << to_string(i);
    EXPECT_EQ(c->input.size(), cv::Size(300, 300)) << to_string(i);
    EXPECT_DOUBLE_EQ(c->to_image_x(300), 2100) << to_string(i);
  }
  EXPECT_EQ(*parse_interpolation("pyr_linear"), Interpolation::kPyrLinear);
  EXPECT_FALSE(parse_interpolation("cubic").ok());
}

TEST(RoiCrop, ErrorsSayWhy) {
  cv::Mat img(480, 640, CV_8UC3);
  auto off = crop_and_resize(img, {700, 10, 10, 10}, {});
  ASSERT_FALSE(off.ok());
  EXPECT_NE(off.status().message().find("does not overlap"), std::string::npos);
  EXPECT_FALSE(crop_and_resize(cv::Mat(), {0, 0, 10, 10}, {}).ok());
  EXPECT_FALSE(crop_and_resize(img, {0, 0, 10, 10}, {0, 300}).ok());
}

TEST(Boxes, IouAndNms) {
  EXPECT_DOUBLE_EQ(iou(box(0, 0, 10, 10), box(0, 0, 10, 10)), 1.0);
  EXPECT_DOUBLE_EQ(iou(box(0, 0, 10, 10), box(5, 0, 15, 10)), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(iou(box(0, 0, 10, 10), box(20, 20, 30, 30)), 0.0);
  std::vector<Box> in{box(0, 0, 10, 10, 0.5f), box(1, 0, 11, 10, 0.9f), box(50, 50, 60, 60, 0.3f),
                      box(1, 1, 10, 10, 0.8f, 7), box(5, 5, 5, 9, 0.99f)};
  auto out = nms(in, 0.5, true);
  ASSERT_EQ(out.size(), 3u);  // the 0.5 duplicate and the empty box go, class 7 stays
  EXPECT_FLOAT_EQ(out[0].score, 0.9f);
  EXPECT_FLOAT_EQ(out[1].score, 0.8f);
  EXPECT_EQ(out[1].class_id, 7);
  EXPECT_FLOAT_EQ(out[2].score, 0.3f);
  EXPECT_EQ(nms(in, 0.5, false).size(), 2u);  // class-agnostic: class 7 suppressed too
}

}  // namespace
}  // namespace mcdt::vision
