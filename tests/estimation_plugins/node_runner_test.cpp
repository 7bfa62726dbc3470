// NodeRunner itself: parameters, inputs, outputs, did-not-run bookkeeping.
#include <gtest/gtest.h>

#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/roi.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/testing/node_runner.hpp>

#include "fixed_crop_node.hpp"
#include "full_frame_node.hpp"

namespace mcdt::testing {
namespace {

TEST(NodeRunner, FillsDefaultsAndChecksParameters) {
  auto r = NodeRunner::create<nodes::FixedCropNode>();
  EXPECT_FALSE(r.open({{"centre_u", 0.5}}).ok());  // undeclared
  auto r2 = NodeRunner::create<nodes::FixedCropNode>();
  Status st = r2.open({{"center_u", 3.0}});
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("center_u"), std::string::npos) << st.message();
  auto r3 = NodeRunner::create<nodes::FixedCropNode>();
  ASSERT_TRUE(r3.open({{"height_fraction", std::int64_t{1}}}).ok());  // int widened to double
  EXPECT_EQ(r3.params().get<double>("center_v"), 0.5);
  EXPECT_EQ(r3.params().get<double>("height_fraction"), 1.0);
}

TEST(NodeRunner, TriggerIsConsumedLatestIsKeptStampsPropagate) {
  auto r = NodeRunner::create<nodes::FullFrameNode>();
  ASSERT_TRUE(r.open().ok());
  EXPECT_THROW(r.set_input("nope", Track{}), std::invalid_argument);
  EXPECT_THROW(r.set_input("track", CameraInfo{}), std::invalid_argument);
  CameraInfo cam;
  cam.intrinsics = geometry::CameraIntrinsics::reference_simulated();
  r.set_input("camera", cam);
  r.set_input("track", Track{}, Stamp{42, 7, 3});
  ASSERT_TRUE(r.process().ok());
  ASSERT_EQ(r.emitted_last_run("roi"), 1u);
  EXPECT_EQ(r.outputs("roi").back().stamp(), (Stamp{42, 7, 3}));
  // The trigger was consumed; the camera is still there.
  ASSERT_TRUE(r.process().ok());
  EXPECT_EQ(r.emitted_last_run("roi"), 1u);  // full_frame runs without a track content
  r.clear_input("camera");
  ASSERT_TRUE(r.process().ok());
  EXPECT_TRUE(r.last_did_not_run());
  EXPECT_EQ(r.did_not_run_count(), 1u);
  EXPECT_EQ(r.outputs("roi").size(), 2u);
  EXPECT_EQ(r.take_outputs("roi").size(), 2u);
  EXPECT_TRUE(r.outputs("roi").empty());
  EXPECT_EQ(r.runs(), 3u);
}

}  // namespace
}  // namespace mcdt::testing
