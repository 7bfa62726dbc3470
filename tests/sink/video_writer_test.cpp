// video_writer: parameters, read-back of the written video and PNGs, frame/detection
// matching and the projected track.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/testing/node_runner.hpp>

#include "video_writer_node.hpp"

namespace fs = std::filesystem;
using mcdt::Stamp;
using mcdt::from_millis;
using mcdt::nodes::TrackState;
using mcdt::nodes::VideoWriterNode;
using mcdt::testing::NodeRunner;

namespace {

constexpr int kW = 320, kH = 240;

std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mcdt_video_writer_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d.string();
}

mcdt::Frame grey_frame() { return mcdt::Frame{cv::Mat(kH, kW, CV_8UC3, cv::Scalar(90, 90, 90)), "bgr8", "cam"}; }

Stamp at_ms(double ms, std::uint64_t seq, std::uint32_t robot = 1) { return Stamp{from_millis(ms), seq, robot}; }

// 300 px focal length, looking east from the origin (camera along the body's +x).
mcdt::CameraInfo camera() {
  mcdt::CameraInfo c;
  c.camera_id = "cam";
  c.intrinsics.fx = c.intrinsics.fy = 300;
  c.intrinsics.cx = kW / 2.0, c.intrinsics.cy = kH / 2.0;
  c.intrinsics.width = kW, c.intrinsics.height = kH;
  c.mount = mcdt::geometry::CameraMount::pitched_down(0.0, {0, 0, 0});
  return c;
}

mcdt::Detections detections_with_box() {
  mcdt::Detections d;
  d.roi = {40, 20, 200, 150, mcdt::RegionOfInterest::Origin::kTrack};
  d.boxes.push_back({100, 60, 140, 150, 0.87f, 0});
  d.image_width = kW, d.image_height = kH;
  return d;
}

}  // namespace

TEST(VideoWriter, RejectsBadParameters) {
  auto r = NodeRunner::create<VideoWriterNode>();
  EXPECT_FALSE(r.open({{"path", std::string("")}}).ok());
  EXPECT_FALSE(r.open({{"format", std::string("mp4")}}).ok());
  EXPECT_FALSE(r.open({{"fps", 0.0}}).ok());
  EXPECT_FALSE(r.open({{"scale", 0.0}}).ok());
  const std::string file = fresh_dir("file");
  { std::ofstream(file) << "x"; }
  auto st = r.open({{"path", file}});
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("'path'"), std::string::npos) << st.message();
  fs::remove(file);
}

TEST(VideoWriter, AviReadsBackWithEveryFrameAtTheScaledSize) {
  const std::string dir = fresh_dir("avi");
  auto r = NodeRunner::create<VideoWriterNode>();
  ASSERT_TRUE(r.open({{"path", dir}, {"scale", 0.5}, {"fps", 10.0}}).ok());
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    r.set_now(from_millis(100.0 * i));
    r.set_input("image", grey_frame(), at_ms(100.0 * i, i + 1));
    ASSERT_TRUE(r.process().ok());
  }
  r.close();
  EXPECT_EQ(r.node<VideoWriterNode>().frames_written().at(1), std::uint64_t(n));
  cv::VideoCapture cap(dir + "/robot1.avi");
  ASSERT_TRUE(cap.isOpened()) << "OpenCV cannot read back " << dir << "/robot1.avi";
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_COUNT), n);
  int read = 0;
  for (cv::Mat f; cap.read(f); ++read) {
    EXPECT_EQ(f.cols, kW / 2);
    EXPECT_EQ(f.rows, kH / 2);
  }
  EXPECT_EQ(read, n);
  fs::remove_all(dir);
}

TEST(VideoWriter, MatchesDetectionsToFramesAndMarksSkippedOnes) {
  const std::string dir = fresh_dir("match");
  auto r = NodeRunner::create<VideoWriterNode>();
  ASSERT_TRUE(r.open({{"path", dir}, {"format", std::string("png")}}).ok());
  // Frames at 0, 100, 200 ms; the detector ran on 0 and 200 (its result comes 250 ms later).
  r.set_input("image", grey_frame(), at_ms(0, 1));
  ASSERT_TRUE(r.process().ok());
  r.set_input("image", grey_frame(), at_ms(100, 2));
  ASSERT_TRUE(r.process().ok());
  EXPECT_FALSE(r.node<VideoWriterNode>().last_annotation()) << "frames wait for their detections";
  r.set_input("image", grey_frame(), at_ms(200, 3));
  r.set_input("detections", detections_with_box(), at_ms(0, 1));
  ASSERT_TRUE(r.process().ok());
  const auto& first = r.node<VideoWriterNode>().last_annotation();
  ASSERT_TRUE(first);
  ASSERT_TRUE(first->detections) << "frame 0 was written with its detections";
  EXPECT_EQ(first->detections->boxes.size(), 1u);
  // The detections of frame 200 show that frame 100 was skipped.
  r.set_input("image", grey_frame(), at_ms(300, 4));
  r.set_input("detections", mcdt::Detections{}, at_ms(200, 3));
  ASSERT_TRUE(r.process().ok());
  const auto& third = r.node<VideoWriterNode>().last_annotation();
  ASSERT_TRUE(third && third->detections);
  EXPECT_NEAR(third->time_s, 0.2, 1e-9);
  EXPECT_TRUE(third->detections->boxes.empty());
  r.close();  // frame 300 is flushed as skipped
  EXPECT_FALSE(r.node<VideoWriterNode>().last_annotation()->detections);
  EXPECT_NE(mcdt::nodes::status_line(*r.node<VideoWriterNode>().last_annotation()).find("detector skipped"),
            std::string::npos);
  EXPECT_EQ(r.node<VideoWriterNode>().frames_written().at(1), 4u);

  // PNGs are lossless: the ROI (green, from the track) and the box (red) are where the
  // detections say, the untouched grey elsewhere.
  cv::Mat png = cv::imread(dir + "/robot1/frame_000001.png");
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.size(), cv::Size(kW, kH));
  const cv::Vec3b roi_edge = png.at<cv::Vec3b>(120, 40), box_edge = png.at<cv::Vec3b>(120, 139),
                  inside = png.at<cv::Vec3b>(200, 60);
  EXPECT_GT(roi_edge[1], 150) << "green ROI border at x = 40";
  EXPECT_LT(roi_edge[2], 120);
  EXPECT_GT(box_edge[2], 150) << "red box border on its last column (right = 140 is exclusive)";
  EXPECT_LT(box_edge[1], 120);
  EXPECT_EQ(inside, cv::Vec3b(90, 90, 90));
  fs::remove_all(dir);
}

TEST(VideoWriter, ProjectsTheTrackWithItsKSigmaEllipse) {
  const std::string dir = fresh_dir("track");
  auto r = NodeRunner::create<VideoWriterNode>();
  ASSERT_TRUE(r.open({{"path", dir}, {"format", std::string("png")}, {"k_sigma", 3.0}}).ok());
  r.set_input("camera", camera(), at_ms(0, 1));
  mcdt::PoseWithCovariance pose;  // at the origin, facing east, exactly known
  r.set_input("pose", pose, at_ms(0, 1));
  mcdt::Track t;
  t.initialized = true;
  t.time = 0;
  t.last_update = 1;
  t.state.head<3>() << 10, 0, 0;  // 10 m straight ahead: the image centre
  t.covariance.topLeftCorner<3, 3>() = 0.25 * Eigen::Matrix3d::Identity();
  r.set_input("track", t, at_ms(0, 1));
  r.set_input("image", grey_frame(), at_ms(0, 1));
  ASSERT_TRUE(r.process().ok());
  r.close();
  const auto& a = r.node<VideoWriterNode>().last_annotation();
  ASSERT_TRUE(a);
  EXPECT_EQ(a->track_state, TrackState::kConfirmed);
  ASSERT_TRUE(a->track_ellipse) << a->track_note;
  EXPECT_NEAR(a->track_ellipse->center.x(), kW / 2.0, 1e-9);
  EXPECT_NEAR(a->track_ellipse->center.y(), kH / 2.0, 1e-9);
  // sd 0.5 m at 10 m depth with f = 300 px: 15 px on both image axes, 3 sigma = 45 px.
  EXPECT_NEAR(a->track_ellipse->semi_major, 45.0, 1e-6);
  EXPECT_NEAR(a->track_ellipse->semi_minor, 45.0, 1e-6);
  cv::Mat png = cv::imread(dir + "/robot1/frame_000001.png");
  ASSERT_FALSE(png.empty());
  const cv::Vec3b on_ellipse = png.at<cv::Vec3b>(kH / 2, kW / 2 + 45);
  EXPECT_GT(on_ellipse[0], 150) << "cyan ellipse 45 px right of the centre";
  EXPECT_GT(on_ellipse[1], 150);
  fs::remove_all(dir);
}

TEST(VideoWriter, TrackStatesFollowTheTrackMessage) {
  const std::string dir = fresh_dir("states");
  auto r = NodeRunner::create<VideoWriterNode>();
  ASSERT_TRUE(r.open({{"path", dir}, {"format", std::string("png")}}).ok());
  auto state_for = [&](bool initialized, mcdt::TimeNs last_update, std::uint64_t seq) {
    mcdt::Track t;
    t.initialized = initialized;
    t.last_update = last_update;
    t.time = from_millis(100.0 * seq);
    r.set_input("track", t, at_ms(100.0 * seq, seq));
    r.set_input("image", grey_frame(), at_ms(100.0 * seq, seq));
    r.set_now(from_millis(100.0 * seq + 5000));  // past max_delay_ms: written at once
    EXPECT_TRUE(r.process().ok());
    return r.node<VideoWriterNode>().last_annotation()->track_state;
  };
  EXPECT_EQ(state_for(false, 0, 1), TrackState::kSearch);
  EXPECT_EQ(state_for(false, 42, 2), TrackState::kTentative);
  EXPECT_EQ(state_for(true, 42, 3), TrackState::kConfirmed);
  // Without camera info the track cannot be projected, and the status line says why.
  EXPECT_NE(r.node<VideoWriterNode>().last_annotation()->track_note.find("no camera info"), std::string::npos);
  fs::remove_all(dir);
}
