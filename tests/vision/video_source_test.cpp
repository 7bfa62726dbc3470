// video: frames from vtest.avi, stamped by their time, with camera info and a pose log.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <mcdt/messages/frame.hpp>
#include <mcdt/testing/node_runner.hpp>

#include "video_source.hpp"

namespace mcdt::vision {
namespace {

std::string vtest() {
  const std::string p = MCDT_VTEST_AVI;
  return (!p.empty() && std::filesystem::exists(p)) ? p : "";
}

#define REQUIRE_VTEST()                                                                              \
  if (vtest().empty())                                                                               \
  GTEST_SKIP() << "vtest.avi not found under /usr/share/doc/opencv-doc/examples/data (apt install "  \
                  "opencv-doc, then re-run cmake)"

std::string temp(const char* name) { return (std::filesystem::temp_directory_path() / name).string(); }

Status tick(testing::NodeRunner& r, double t) {
  r.set_now(from_seconds(t));
  return r.process(/*tick=*/true);
}

TEST(VideoSource, ReadsFramesAndStampsThemByTheirTime) {
  REQUIRE_VTEST();
  auto r = testing::NodeRunner::create<VideoSource>();
  NodeContext ctx;
  ctx.node_name = "mav1/camera";
  ASSERT_TRUE(r.open({{"path", vtest()}, {"max_frames", std::int64_t{3}}}, ctx).ok());
  const double fps = r.node<VideoSource>().fps();
  ASSERT_GT(fps, 0);
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(tick(r, 10.0 + k / fps).ok());
  const auto& frames = r.outputs("image");
  ASSERT_EQ(frames.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const Frame* f = frames[k].get<Frame>();
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(f->image.size(), cv::Size(768, 576));
    EXPECT_EQ(f->image.type(), CV_8UC3);
    EXPECT_EQ(f->encoding, "bgr8");
    EXPECT_EQ(f->camera_id, "mav1/camera");
    EXPECT_EQ(frames[k].stamp().sequence, std::uint64_t(k));
    EXPECT_NEAR(seconds(frames[k].stamp().capture_time), 10.0 + k / fps, 1e-6);
  }
  // Consecutive frames differ (people walk).
  EXPECT_GT(cv::norm(frames[0].get<Frame>()->image, frames[2].get<Frame>()->image, cv::NORM_L1), 0);
  // Camera info with every frame: the hfov fallback, sized like the frame.
  ASSERT_EQ(r.outputs("camera").size(), 3u);
  const CameraInfo* cam = r.outputs("camera")[0].get<CameraInfo>();
  EXPECT_EQ(cam->intrinsics.width, 768);
  EXPECT_NEAR(cam->intrinsics.fx, 384 / std::tan(M_PI / 6), 1e-6);
  EXPECT_TRUE(r.outputs("pose").empty());
  EXPECT_TRUE(r.ended());  // max_frames
}

TEST(VideoSource, FileTimePacingSkipsAndWaits) {
  REQUIRE_VTEST();
  auto r = testing::NodeRunner::create<VideoSource>();
  ASSERT_TRUE(r.open({{"path", vtest()}, {"fps", 10.0}}).ok());
  ASSERT_TRUE(tick(r, 0.0).ok());    // frame 0
  ASSERT_TRUE(tick(r, 0.05).ok());   // nothing due
  EXPECT_TRUE(r.last_did_not_run());
  ASSERT_TRUE(tick(r, 0.31).ok());   // frame 3: 1 and 2 skipped
  const auto& f = r.outputs("image");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[1].stamp().sequence, 3u);
  EXPECT_NEAR(seconds(f[1].stamp().capture_time), 0.3, 1e-9);
  EXPECT_EQ(r.node<VideoSource>().frames_skipped(), 2u);
}

TEST(VideoSource, CameraInfoYamlAndPoseLog) {
  REQUIRE_VTEST();
  const std::string yaml = temp("mcdt_vision_cam.yaml"), csv = temp("mcdt_vision_poses.csv");
  {
    std::ofstream y(yaml);
    y << "camera_name: vtest_cam\nimage_width: 768\nimage_height: 576\n"
         "camera_matrix: {rows: 3, cols: 3, data: [700, 0, 383.5, 0, 700, 287.5, 0, 0, 1]}\n"
         "distortion_coefficients: {rows: 1, cols: 5, data: [-0.1, 0.05, 0, 0, 0]}\n"
         "mount: {pitch_down_deg: 30, offset: [0.1, 0, 0]}\n";
    std::ofstream c(csv);
    c << "t,x,y,z,roll,pitch,yaw,var_x,var_y,var_z,var_roll,var_pitch,var_yaw\n"
         "0,0,0,8,0,0,3.0,0.06,0.06,0.01,0,0,0\n"
         "1,10,0,8,0,0,-3.0,0.06,0.06,0.01,0,0,0\n";
  }
  auto r = testing::NodeRunner::create<VideoSource>();
  Status st = r.open({{"path", vtest()}, {"pace", std::string("tick")}, {"fps", 10.0}, {"camera_info", yaml},
                      {"pose_log", csv}});
  ASSERT_TRUE(st.ok()) << st.to_string();
  for (int k = 0; k < 6; ++k) ASSERT_TRUE(tick(r, 100 + k).ok());
  ASSERT_EQ(r.outputs("image").size(), 6u);
  EXPECT_EQ(r.outputs("image")[5].stamp().sequence, 5u);
  EXPECT_EQ(r.outputs("image")[0].get<Frame>()->camera_id, "vtest_cam");
  const CameraInfo* cam = r.outputs("camera")[0].get<CameraInfo>();
  EXPECT_DOUBLE_EQ(cam->intrinsics.fx, 700);
  EXPECT_DOUBLE_EQ(cam->intrinsics.k1, -0.1);
  EXPECT_NEAR(cam->mount.t_BC.x(), 0.1, 1e-12);
  // Frame 5 at 10 fps is video time 0.5 s: half-way along the log; yaw the short way.
  const PoseWithCovariance* p = r.outputs("pose")[5].get<PoseWithCovariance>();
  ASSERT_NE(p, nullptr);
  EXPECT_NEAR(p->pose.position.x(), 5.0, 1e-9);
  EXPECT_NEAR(std::abs(p->pose.rpy.z()), M_PI, 1e-9);
  EXPECT_NEAR(p->covariance(0, 0), 0.06, 1e-12);
  std::remove(yaml.c_str());
  std::remove(csv.c_str());
}

TEST(VideoSource, ErrorsNameTheFile) {
  auto r = testing::NodeRunner::create<VideoSource>();
  Status st = r.open({{"path", std::string("/nonexistent/flight.mp4")}});
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("/nonexistent/flight.mp4"), std::string::npos) << st.message();
  const std::string bad = temp("mcdt_vision_bad.csv");
  { std::ofstream(bad) << "0,1,2\n"; }
  auto log = read_pose_log(bad);
  ASSERT_FALSE(log.ok());
  EXPECT_NE(log.status().message().find("expected 7"), std::string::npos);
  std::remove(bad.c_str());
  EXPECT_FALSE(read_camera_info("/nonexistent/cam.yaml").ok());
}

}  // namespace
}  // namespace mcdt::vision
