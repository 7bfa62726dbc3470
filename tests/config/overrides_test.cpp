// Overrides (one implementation for fleet `overrides:` and overlays) and the
// ValidatedPipeline / Diagnostic record contracts.

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <mcdt/config.hpp>

#include "config_support.hpp"
#include "fake_nodes.hpp"

namespace fs = std::filesystem;

namespace {

using config_test::contains;
using config_test::data;
using config_test::load;
using config_test::Loaded;
using config_test::node;

// --- overrides: one implementation for fleets and overlays ---

mcdt::Result<mcdt::ValidatedPipeline> load_good_fleet(mcdt::PluginRegistry& reg) {
  reg.add_static(config_test::fake_manifest(), "<config_test>");
  mcdt::Diagnostics d;
  auto fleet = mcdt::load_config_file(data("good/fleet.yaml"), reg, d);
  EXPECT_TRUE(fleet.ok()) << d.str();
  return fleet;
}

/// A one-node spec built in code, validated.
mcdt::Result<mcdt::ValidatedPipeline> validated_source(mcdt::PluginRegistry& reg) {
  reg.add_static(config_test::fake_manifest());
  mcdt::PipelineSpec spec;
  spec.nodes.push_back(node("src", "fake_source"));
  mcdt::Diagnostics d;
  auto v = mcdt::validate_pipeline(spec, reg, d);
  EXPECT_TRUE(v.ok()) << d.str();
  return v;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("mcdt_cfg_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

std::size_t count(const std::string& s, const std::string& sub) {
  std::size_t n = 0;
  for (auto pos = s.find(sub); pos != std::string::npos; pos = s.find(sub, pos + 1)) ++n;
  return n;
}

// A fleet override's value is checked where it is written (the fleet file), once, and is
// not applied: the robot keeps its pipeline's value.
TEST(Overrides, FleetValueIsCheckedWhereWritten) {
  Loaded l = load(data("bad/fleet_bad_override.yaml"));
  ASSERT_FALSE(l.spec.ok());
  const std::string all = l.diags.str();
  EXPECT_EQ(count(all, "parameter 'fy'"), 1u) << all;
  EXPECT_TRUE(contains(all, "fleet_bad_override.yaml:12:18: error: node 'mav1/camera' (plugin 'fake_camera'): "
                            "parameter 'fy': expected a number in [1, 1e+05], got -3"))
      << all;
}

// The same value in an overlay gets the same check and the same message; a failed
// overlay leaves the pipeline as it was.
TEST(Overrides, OverlayValueIsCheckedLikeAFleetOverride) {
  mcdt::PluginRegistry reg;
  auto fleet = load_good_fleet(reg);
  ASSERT_TRUE(fleet.ok());
  const std::string overlay = write_temp("bad_overlay.yaml",
                                         "overlay: bad\noverrides:\n  \"*/camera.fy\": -3\n  \"mav1/det.gain\": 2\n");
  mcdt::Diagnostics od;
  mcdt::Status st = mcdt::apply_overlay_file(*fleet, overlay, reg, od);
  ASSERT_FALSE(st.ok());
  const std::string all = od.str();
  EXPECT_TRUE(contains(all, "bad_overlay.yaml:3:18: error: node 'mav1/camera' (plugin 'fake_camera'): "
                            "parameter 'fy': expected a number in [1, 1e+05], got -3"))
      << all;
  EXPECT_EQ(count(all, "parameter 'fy'"), 1u) << all;  // once, not once per robot
  EXPECT_EQ((*fleet)->find_node("mav1/det")->params.get<double>("gain"), 3.0);  // unchanged
}

TEST(Overrides, OverlayChangesTypeAndParametersInAnyOrder) {
  mcdt::PluginRegistry reg;
  auto fleet = load_good_fleet(reg);
  ASSERT_TRUE(fleet.ok());
  const std::string overlay = write_temp(
      "swap.yaml", "overlay: swap\noverrides:\n  \"*/det.mode\": square\n  \"*/det.plugin\": fake_gain\n"
                   "  \"mav2/camera.fx\": 900\n");
  mcdt::Diagnostics od;
  ASSERT_TRUE(mcdt::apply_overlay_file(*fleet, overlay, reg, od).ok()) << od.str();
  EXPECT_EQ((*fleet)->find_node("mav1/det")->params.get<std::string>("mode"), "square");
  EXPECT_EQ((*fleet)->find_node("mav1/det")->params.get<double>("gain"), 1.0);  // reset by the type change
  EXPECT_EQ((*fleet)->find_node("mav2/camera")->params.get<double>("fx"), 900.0);
  EXPECT_EQ((*fleet)->find_node("mav1/camera")->params.get<double>("fx"), 1482.0);
}

TEST(Overrides, UnknownNodeListsTheNodes) {
  mcdt::PluginRegistry reg;
  auto fleet = load_good_fleet(reg);
  ASSERT_TRUE(fleet.ok());
  const std::string overlay = write_temp("typo.yaml", "overlay: t\noverrides:\n  \"mav1/cmera.fx\": 1\n");
  mcdt::Diagnostics od;
  ASSERT_FALSE(mcdt::apply_overlay_file(*fleet, overlay, reg, od).ok());
  EXPECT_TRUE(contains(od.str(), "typo.yaml:3:3: error: override 'mav1/cmera.fx': unknown node 'mav1/cmera' in "))
      << od.str();
  EXPECT_TRUE(contains(od.str(), "did you mean 'mav1/camera'? Its nodes: world/bus,")) << od.str();
}

// --- ValidatedPipeline ---

TEST(ValidatedPipeline, GivesTheSpecBackToChangeAndValidateAgain) {
  mcdt::PluginRegistry reg;
  auto v = validated_source(reg);
  ASSERT_TRUE(v.ok());
  EXPECT_FALSE(v->declares_default_executor());
  mcdt::PipelineSpec changed = std::move(*v).release();
  changed.nodes[0].params.set("rate", 5000.0);
  mcdt::Diagnostics d2;
  auto again = mcdt::validate_pipeline(std::move(changed), reg, d2);
  ASSERT_FALSE(again.ok());
  EXPECT_TRUE(contains(d2.str(), "parameter 'rate': expected a number in [0.1, 1000], got 5000")) << d2.str();
}

TEST(ValidatedPipeline, DurationMustStayPositive) {
  mcdt::PluginRegistry reg;
  auto v = validated_source(reg);
  ASSERT_TRUE(v.ok());
  EXPECT_FALSE(v->set_duration(0).ok());
  EXPECT_FALSE((*v)->duration.has_value());
  EXPECT_TRUE(v->set_duration(mcdt::from_seconds(2.0)).ok());
  EXPECT_EQ(*(*v)->duration, 2 * mcdt::kNsPerSecond);
}

// --- Diagnostic records ---

TEST(DiagnosticRecord, FormattedOnceInAFixedOrder) {
  auto d = mcdt::Diagnostic::error(mcdt::SourceMark{"f.yaml", 3, 7})
               .for_node("det", "sim_ssd")
               .about("input 'roi'")
               .saying("unknown node 'rio'")
               .suggest("rio", {"roi", "camera"})
               .listing("Its nodes", {"roi", "camera"})
               .with_note("One more sentence")
               .with_fix("fix it");
  EXPECT_EQ(d.str(),
            "f.yaml:3:7: error: node 'det' (plugin 'sim_ssd'): input 'roi': unknown node 'rio'; did you mean "
            "'roi'? Its nodes: roi, camera. One more sentence; fix it");
  auto e = mcdt::Diagnostic::warning({}).about("tick_hz").expecting("a number > 0").but_got("-5");
  EXPECT_EQ(e.str(), "warning: tick_hz: expected a number > 0, got -5");
  auto f = mcdt::Diagnostic::error({}).saying("no types").listing("Known node types", {});
  EXPECT_EQ(f.message(), "no types. Known node types: none");
}

}  // namespace
