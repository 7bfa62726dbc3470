// YAML loading: the bad corpus (every error with file:line:col), good files, fleets,
// did-you-mean, validate_pipeline on specs built in code, and
// the Diagnostic record.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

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


// Each bad file and what its diagnostics must contain ("file:line:col: ... message").
// Paths in messages are the ones passed to the loader, so they end with "bad/<file>".
const std::map<std::string, std::vector<std::string>> kBad = {
    {"syntax_error.yaml", {"syntax_error.yaml:6:9: error: YAML syntax error: end of map flow not found"}},
    {"unknown_top_key.yaml",
     {"unknown_top_key.yaml:2:1: error: unknown key 'nodse' in pipeline file; did you mean 'nodes'?",
      "missing `nodes:`"}},
    {"unknown_node_key.yaml",
     {"unknown_node_key.yaml:5:5: error: node 'source' (plugin 'fake_source'): unknown key 'prams' in node "
      "'source'; did you mean 'params'?"}},
    {"unknown_plugin.yaml",
     {"unknown_plugin.yaml:6:13: error: node 'gain' (plugin 'fake_gian'): unknown node type 'fake_gian'; did you "
      "mean 'fake_gain'? Known node types: fake_blob_source, fake_camera,"}},
    {"bad_param_range.yaml",
     {"bad_param_range.yaml:8:13: error: node 'gain' (plugin 'fake_gain'): parameter 'gain': expected a number in "
      "[-10, 10], got 30"}},
    {"bad_param_type.yaml",
     {"bad_param_type.yaml:6:14: error: node 'source' (plugin 'fake_source'): parameter 'count': expected an integer "
      ">= 0, got a number 2.5",
      "bad_param_type.yaml:7:13: error: node 'source' (plugin 'fake_source'): parameter 'rate': expected a number in "
      "[0.1, 1000], got a string \"fast\""}},
    {"bad_param_choice.yaml",
     {"bad_param_choice.yaml:7:20: error: node 'gain' (plugin 'fake_gain'): parameter 'mode': expected one of "
      "\"linear\", \"square\", got \"cubic\""}},
    {"unknown_param.yaml",
     {"unknown_param.yaml:8:7: error: node 'gain' (plugin 'fake_gain'): unknown parameter 'gian'; did you mean "
      "'gain'?"}},
    {"missing_required_param.yaml",
     {"missing_required_param.yaml:5:5: error: node 'thresh' (plugin 'fake_required'): missing required parameter "
      "'threshold' of type double (score threshold)"}},
    {"bad_list_size.yaml",
     {"bad_list_size.yaml:8:16: error: node 'gain' (plugin 'fake_gain'): parameter 'weights': expected a list of "
      "numbers of length 3 >= 0, got a list of length 2"}},
    {"bad_int_list.yaml",
     {"bad_int_list.yaml:8:12: error: node 'gain' (plugin 'fake_gain'): parameter 'ids': expected a list of "
      "integers in [0, 100], got a number 2.5 at index 1"}},
    {"nan_param.yaml",
     {"nan_param.yaml:8:13: error: node 'gain' (plugin 'fake_gain'): parameter 'gain': expected a number in [-10, "
      "10] (finite), got nan"}},
    {"negative_rate.yaml",
     {"negative_rate.yaml:5:14: error: node 'source' (plugin 'fake_source'): tick_hz: expected a number > 0, got "
      "-5"}},
    {"inf_service_time.yaml", {"inf_service_time.yaml:5:22: error: node 'source' (plugin 'fake_source'): "
                               "service_time_ms: expected a finite number >= 0, got .inf"}},
    {"unknown_from_node.yaml",
     {"unknown_from_node.yaml:8:11: error: node 'sink' (plugin 'fake_sink'): input 'in': unknown node 'sorce' in "
      "'sorce.out'; did you mean 'source'?"}},
    {"unknown_from_port.yaml",
     {"unknown_from_port.yaml:8:11: error: node 'sink' (plugin 'fake_sink'): input 'in': node 'source' "
      "(fake_source) has no output 'ot'; did you mean 'out'?"}},
    {"unknown_input_port.yaml",
     {"unknown_input_port.yaml:8:7: error: node 'sink' (plugin 'fake_sink'): unknown input port 'inn'; did you "
      "mean 'in'?",
      "input port 'in' (mcdt.Scalar/1) is not connected"}},
    {"unconnected_input.yaml",
     {"unconnected_input.yaml:5:5: error: node 'sink' (plugin 'fake_sink'): input port 'in' (mcdt.Scalar/1) is "
      "not connected"}},
    {"type_mismatch.yaml",
     {"type_mismatch.yaml:8:11: error: node 'sink' (plugin 'fake_sink'): input 'in' expects mcdt.Scalar/1 but "
      "'blobs.out' produces test.Blob/1"}},
    {"cycle.yaml",
     {"cycle.yaml:5:5: error: node 'fuse' (plugin 'fake_fuse'): cycle not broken by a feedback edge: fuse -> "
      "policy -> fuse"}},
    {"duplicate_node.yaml",
     {"duplicate_node.yaml:5:5: error: node 'source' (plugin 'fake_source'): duplicate node name 'source' (first "
      "defined at "}},
    {"bad_executor.yaml",
     {"bad_executor.yaml:7:15: error: node 'source' (plugin 'fake_source'): unknown executor 'gpus'; did you mean "
      "'gpu'?"}},
    {"bad_threads.yaml", {"bad_threads.yaml:3:26: error: executor 'gpu': threads: expected an integer >= 1, got '0'"}},
    {"bad_node_name.yaml", {"bad_node_name.yaml:3:11: error: node name '1st-source' is not valid"}},
    {"bad_policy.yaml",
     {"bad_policy.yaml:8:38: error: node 'sink' (plugin 'fake_sink'): input 'in': policy: expected one of trigger "
      "| latest | queue | sync, got 'lastest'; did you mean 'latest'?"}},
    {"bad_queue_size.yaml",
     {"bad_queue_size.yaml:8:51: error: node 'sink' (plugin 'fake_sink'): input 'in': size: expected an integer "
      ">= 1, got '0'"}},
    {"bad_mode.yaml",
     {"bad_mode.yaml:2:7: error: mode: expected one of deterministic | realtime, got 'fast'"}},
    {"negative_duration.yaml", {"negative_duration.yaml:2:13: error: duration_s: expected a number > 0, got -1"}},
    {"no_top_key.yaml", {"no_top_key.yaml:1:1: error: expected a top-level `pipeline: <name>`"}},
    {"missing_plugin_key.yaml",
     {"missing_plugin_key.yaml:3:5: error: node 'source': missing `plugin:`: which node type to run. Known node "
      "types: fake_blob_source"}},
    {"wildcard_outside_world.yaml",
     {"wildcard_outside_world.yaml:6:11: error: node 'sink' (plugin 'fake_sink'): '*/det.out': the '*/' wildcard "
      "(fan-in from every robot) is only allowed in the world's nodes"}},
    {"multiple_errors.yaml",
     {"multiple_errors.yaml:5:14: error: node 'source' (plugin 'fake_source'): tick_hz: expected a number > 0, "
      "got 0",
      "multiple_errors.yaml:8:20: error: node 'gain' (plugin 'fake_gain'): parameter 'gain': expected a number in "
      "[-10, 10], got 11",
      "multiple_errors.yaml:8:30: error: node 'gain' (plugin 'fake_gain'): parameter 'mode': expected one of",
      "multiple_errors.yaml:9:18: error: node 'gain' (plugin 'fake_gain'): input 'in': node 'source' "
      "(fake_source) has no output 'outt'; did you mean 'out'?",
      "multiple_errors.yaml:11:13: error: node 'sink' (plugin 'fake_snk'): unknown node type 'fake_snk'; did you "
      "mean 'fake_sink'?"}},
    {"fleet_duplicate_robot.yaml",
     {"fleet_duplicate_robot.yaml:4:12: error: duplicate robot name 'mav1' (first at ",
      "fleet_duplicate_robot.yaml:5:22: error: duplicate robot id 1 (already used by robot 'mav1')"}},
    {"fleet_bad_override.yaml",
     {"fleet_bad_override.yaml:10:7: error: node 'mav1/camera' (plugin 'fake_camera'): override 'camera.fxx' of "
      "robot 'mav1': node 'camera' (fake_camera) has no parameter 'fxx'; did you mean 'fx'?",
      "fleet_bad_override.yaml:11:7: error: override 'cmera.fx' of robot 'mav1': unknown node 'cmera' in ",
      "did you mean 'camera'?",
      "fleet_bad_override.yaml:12:18: error: node 'mav1/camera' (plugin 'fake_camera'): parameter 'fy': expected a "
      "number in [1, 1e+05], got -3"}},
    {"fleet_missing_pipeline.yaml",
     {"fleet_missing_pipeline.yaml:5:15: error: cannot open '", "no_such_robot.yaml': No such file or directory"}},
    {"fleet_bad_robot_id.yaml",
     {"fleet_bad_robot_id.yaml:6:22: error: robot id: expected an integer >= 1, got '0'",
      "fleet_bad_robot_id.yaml:7:22: error: robot id: expected an integer >= 1, got 'two'"}},
};

TEST(ConfigBadCorpus, EveryFileIsListed) {
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(data("bad")))
    if (e.path().extension() == ".yaml") files.insert(e.path().filename().string());
  EXPECT_GE(files.size(), 20u);
  for (const auto& f : files) EXPECT_TRUE(kBad.count(f)) << f << " has no expected messages in kBad";
  for (const auto& [f, _] : kBad) EXPECT_TRUE(files.count(f)) << f << " listed but missing";
}

class BadFile : public ::testing::TestWithParam<std::string> {};

TEST_P(BadFile, ReportsWhereAndWhat) {
  const std::string file = GetParam();
  Loaded l = load(data("bad/" + file));
  ASSERT_FALSE(l.spec.ok()) << file << " loaded but should not";
  EXPECT_TRUE(l.diags.has_errors());
  const std::string all = l.diags.str();
  for (const auto& want : kBad.at(file)) EXPECT_TRUE(contains(all, want)) << "want: " << want << "\ngot:\n" << all;
  // The Status names the file and the error count.
  EXPECT_TRUE(contains(l.spec.status().message(), file)) << l.spec.status().message();
}

std::vector<std::string> bad_files() {
  std::vector<std::string> out;
  for (const auto& [f, _] : kBad) out.push_back(f);
  return out;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadFile, ::testing::ValuesIn(bad_files()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param.substr(0, i.param.find('.'));
                           return n;
                         });

TEST(Config, MultipleErrorsAreAllCollected) {
  Loaded l = load(data("bad/multiple_errors.yaml"));
  std::size_t errors = 0;
  for (const auto& d : l.diags.all()) errors += d.severity == mcdt::Diagnostic::Severity::kError;
  EXPECT_GE(errors, 5u) << l.diags.str();
  EXPECT_TRUE(contains(l.spec.status().message(), "errors (nothing was run)")) << l.spec.status().message();
}

TEST(Config, GoodPipelineLoads) {
  Loaded l = load(data("good/pipeline.yaml"));
  ASSERT_TRUE(l.spec.ok()) << l.diags.str();
  const mcdt::PipelineSpec& s = l.spec->spec();
  EXPECT_EQ(s.name, "good");
  EXPECT_EQ(s.mode, mcdt::SchedulerMode::kDeterministic);
  EXPECT_EQ(s.seed, 42u);
  ASSERT_TRUE(s.duration.has_value());
  EXPECT_EQ(*s.duration, 2'500'000'000);
  EXPECT_EQ(s.on_error, mcdt::ErrorPolicy::kContinue);
  ASSERT_EQ(s.executors.size(), 2u);
  EXPECT_EQ(s.executors[0].name, "default");
  EXPECT_EQ(s.executors[1].name, "gpu");
  EXPECT_EQ(s.executors[1].threads, 2);

  const mcdt::NodeSpec* src = s.find_node("source");
  ASSERT_NE(src, nullptr);
  EXPECT_DOUBLE_EQ(src->tick_hz, 20.0);
  EXPECT_EQ(src->tick_offset, 5'000'000);
  EXPECT_EQ(src->params.get<double>("rate"), 5.0);
  EXPECT_EQ(src->params.get<std::int64_t>("count"), 3);
  EXPECT_EQ(src->mark.line, 9);

  const mcdt::NodeSpec* g = s.find_node("gain");
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->executor, "gpu");
  EXPECT_EQ(g->service_time, 257'000'000);
  EXPECT_EQ(g->on_error, mcdt::ErrorPolicy::kStop);
  EXPECT_EQ(g->params.get<double>("gain"), 2.0);  // int widened
  EXPECT_EQ(g->params.get<std::string>("mode"), "square");
  EXPECT_EQ(g->params.get<std::vector<double>>("weights"), (std::vector<double>{0.5, 1, 2}));
  EXPECT_FALSE(g->params.get<bool>("enabled"));
  EXPECT_EQ(g->params.get<std::vector<std::string>>("tags"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(g->params.get<std::vector<std::int64_t>>("ids"), (std::vector<std::int64_t>{3, 40}));
  ASSERT_EQ(g->inputs.size(), 2u);
  EXPECT_EQ(g->inputs[0].port, "in");
  EXPECT_EQ(g->inputs[0].from_node, "source");
  EXPECT_EQ(g->inputs[0].from_port, "out");
  EXPECT_EQ(g->inputs[0].policy, mcdt::InputPolicy::kTrigger);  // first declared input
  EXPECT_EQ(g->inputs[1].policy, mcdt::InputPolicy::kLatest);

  const mcdt::NodeSpec* q = s.find_node("queued");
  ASSERT_EQ(q->inputs.size(), 1u);
  EXPECT_EQ(q->inputs[0].policy, mcdt::InputPolicy::kQueue);
  EXPECT_EQ(q->inputs[0].queue_size, 4u);
  EXPECT_EQ(q->inputs[0].overflow, mcdt::OverflowAction::kBlock);
  EXPECT_EQ(q->params.values().size(), 0u);

  const mcdt::NodeSpec* f = s.find_node("fanin");
  ASSERT_EQ(f->inputs.size(), 2u);
  EXPECT_EQ(f->inputs[0].from_node, "source");
  EXPECT_EQ(f->inputs[1].from_node, "gain");
  EXPECT_EQ(f->inputs[1].policy, mcdt::InputPolicy::kTrigger);

  const mcdt::NodeSpec* sy = s.find_node("synced");
  EXPECT_EQ(sy->inputs[0].policy, mcdt::InputPolicy::kSync);
  EXPECT_EQ(sy->inputs[0].sync_tolerance, 5'000'000);

  const mcdt::NodeSpec* p = s.find_node("pushed");
  EXPECT_TRUE(p->inputs[0].external);
  EXPECT_TRUE(p->inputs[0].from_node.empty());
}

TEST(Config, DefaultsAreFilledIn) {
  Loaded l = load(data("good/feedback.yaml"));
  ASSERT_TRUE(l.spec.ok()) << l.diags.str();
  const mcdt::NodeSpec* src = (*l.spec)->find_node("source");
  EXPECT_EQ(src->params.get<double>("rate"), 10.0);
  EXPECT_EQ(src->params.get<std::int64_t>("count"), 0);
  const mcdt::NodeSpec* pol = (*l.spec)->find_node("policy");
  EXPECT_EQ(pol->params.get<std::vector<double>>("weights"), (std::vector<double>{1, 1, 1}));
  EXPECT_EQ(pol->params.get<std::string>("mode"), "linear");
  EXPECT_EQ((*l.spec)->seed, 0u);
  EXPECT_FALSE((*l.spec)->duration.has_value());
}

TEST(Config, FeedbackEdgeBreaksTheCycle) {
  Loaded l = load(data("good/feedback.yaml"));
  ASSERT_TRUE(l.spec.ok()) << l.diags.str();
  const mcdt::NodeSpec* fuse = (*l.spec)->find_node("fuse");
  ASSERT_EQ(fuse->inputs.size(), 2u);
  EXPECT_TRUE(fuse->inputs[1].feedback);
  EXPECT_EQ(fuse->inputs[1].policy, mcdt::InputPolicy::kLatest);
  ASSERT_TRUE(fuse->inputs[1].max_staleness.has_value());
  EXPECT_EQ(*fuse->inputs[1].max_staleness, 500'000'000);
}

TEST(Config, FleetExpansion) {
  Loaded l = load(data("good/fleet.yaml"));
  ASSERT_TRUE(l.spec.ok()) << l.diags.str();
  const mcdt::PipelineSpec& s = l.spec->spec();
  EXPECT_EQ(s.name, "two_drones");
  EXPECT_EQ(s.seed, 7u);  // the fleet's, not the robot file's 99
  EXPECT_EQ(s.mode, mcdt::SchedulerMode::kDeterministic);
  EXPECT_EQ(*s.duration, 120 * mcdt::kNsPerSecond);
  std::vector<std::string> names;
  for (const auto& n : s.nodes) names.push_back(n.name);
  EXPECT_EQ(names, (std::vector<std::string>{"world/bus", "world/recorder", "world/transport", "mav1/camera",
                                             "mav1/det", "mav1/fuse", "mav2/camera", "mav2/det", "mav2/fuse"}));
  EXPECT_EQ(s.find_node("world/bus")->robot_id, 0u);
  EXPECT_EQ(s.find_node("mav1/det")->robot_id, 1u);
  EXPECT_EQ(s.find_node("mav2/fuse")->robot_id, 2u);
  // Overrides apply to mav1 only.
  EXPECT_EQ(s.find_node("mav1/camera")->params.get<double>("fx"), 1482.0);
  EXPECT_EQ(s.find_node("mav2/camera")->params.get<double>("fx"), 1000.0);
  EXPECT_EQ(s.find_node("mav1/det")->params.get<double>("gain"), 3.0);
  // Robot-local and world references.
  const mcdt::NodeSpec* det = s.find_node("mav2/det");
  EXPECT_EQ(det->inputs[0].from_node, "mav2/camera");
  const mcdt::NodeSpec* fuse = s.find_node("mav1/fuse");
  EXPECT_EQ(fuse->inputs[0].from_node, "world/bus");
  EXPECT_EQ(fuse->inputs[0].accept, mcdt::RobotFilter::kOthers);
  EXPECT_EQ(fuse->inputs[1].from_node, "mav1/det");
  // Wildcard fan-in from every robot.
  const mcdt::NodeSpec* bus = s.find_node("world/bus");
  ASSERT_EQ(bus->inputs.size(), 2u);
  EXPECT_EQ(bus->inputs[0].from_node, "mav1/det");
  EXPECT_EQ(bus->inputs[1].from_node, "mav2/det");
  EXPECT_EQ(bus->inputs[0].policy, mcdt::InputPolicy::kTrigger);
  EXPECT_EQ(s.find_node("world/recorder")->inputs.size(), 2u);
  EXPECT_EQ(s.find_node("world/transport")->inputs[0].from_node, "world/bus");
  // The robot file's executor is merged in.
  ASSERT_EQ(s.executors.size(), 2u);
  EXPECT_EQ(s.executors[1].name, "gpu");
  // Marks point into the robot file.
  EXPECT_TRUE(contains(s.find_node("mav1/det")->mark.file, "robot.yaml"));
}

TEST(Config, StringInputAndSyntaxErrorMark) {
  mcdt::PluginRegistry reg;
  reg.add_static(config_test::fake_manifest());
  mcdt::Diagnostics d;
  auto ok = mcdt::load_config_string("pipeline: s\nnodes:\n  - {name: a, plugin: fake_source}\n", "<mem>", reg, d);
  ASSERT_TRUE(ok.ok()) << d.str();
  EXPECT_EQ((*ok)->nodes.size(), 1u);
  mcdt::Diagnostics d2;
  auto bad = mcdt::load_config_string("pipeline: s\nnodes: [\n", "<mem>", reg, d2);
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(contains(d2.str(), "<mem>:")) << d2.str();
  EXPECT_TRUE(contains(d2.str(), "YAML syntax error")) << d2.str();
}

TEST(Config, MissingFile) {
  Loaded l = load(data("bad/does_not_exist.yaml"));
  ASSERT_FALSE(l.spec.ok());
  EXPECT_EQ(l.spec.status().code(), mcdt::StatusCode::kNotFound);
  EXPECT_TRUE(contains(l.diags.str(), "does_not_exist.yaml")) << l.diags.str();
}

TEST(Config, UnknownPluginNamesRefusedLibrary) {
  mcdt::PluginRegistry reg;
  reg.add_static(config_test::fake_manifest());
  (void)reg.load_library(std::string(MCDT_TEST_PLUGIN_DIR) + "/mcdt_test_abi999.so");
  mcdt::Diagnostics d;
  auto r = mcdt::load_config_string("pipeline: s\nnodes:\n  - {name: a, plugin: handmade_node}\n", "<mem>", reg, d);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(contains(d.str(), "unknown node type 'handmade_node'")) << d.str();
  EXPECT_TRUE(contains(d.str(), "mcdt_test_abi999.so (mcdt_test_abi999.so: built for plugin ABI 999")) << d.str();
}

TEST(Config, PluginPathsAreRelativeToTheFile) {
  const fs::path dir = fs::temp_directory_path() / ("mcdt_cfg_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string rel = fs::relative(MCDT_TEST_PLUGIN_DIR, dir).string();
  {
    std::ofstream f(dir / "p.yaml");
    f << "pipeline: p\nplugin_paths: [" << rel << ", does/not/exist]\nnodes:\n  - {name: s, plugin: test_source}\n";
  }
  mcdt::PluginRegistry reg;
  mcdt::Diagnostics d;
  auto r = mcdt::load_config_file((dir / "p.yaml").string(), reg, d);
  fs::remove_all(dir);
  ASSERT_FALSE(r.ok());  // the second path does not exist
  EXPECT_NE(reg.find("test_source"), nullptr);
  EXPECT_TRUE(contains(d.str(), "p.yaml:2:")) << d.str();
  EXPECT_TRUE(contains(d.str(), "plugin path 'does/not/exist'")) << d.str();
  EXPECT_FALSE(contains(d.str(), "unknown node type")) << d.str();
}

// --- validate_pipeline on specs built in code ---


mcdt::InputBinding edge(const std::string& port, const std::string& from, const std::string& from_port = "out") {
  mcdt::InputBinding b;
  b.port = port;
  b.from_node = from;
  b.from_port = from_port;
  return b;
}

TEST(ValidateSpec, CodeBuiltSpecGetsDefaultsAndExecutor) {
  mcdt::PluginRegistry reg;
  reg.add_static(config_test::fake_manifest());
  mcdt::PipelineSpec spec;
  spec.nodes.push_back(node("src", "fake_source"));
  auto g = node("g", "fake_gain");
  g.inputs.push_back(edge("in", "src"));
  g.params.set("gain", std::int64_t{2});
  spec.nodes.push_back(g);
  mcdt::Diagnostics d;
  auto v = mcdt::validate_pipeline(spec, reg, d);
  ASSERT_TRUE(v.ok()) << d.str();
  const mcdt::PipelineSpec& checked = v->spec();
  EXPECT_EQ(checked.executors.at(0).name, "default");
  EXPECT_EQ(checked.nodes[1].params.get<double>("gain"), 2.0);
  EXPECT_EQ(checked.nodes[1].params.get<std::string>("mode"), "linear");
  EXPECT_EQ(checked.nodes[0].params.get<double>("rate"), 10.0);
  // Idempotent: a validated spec validates again unchanged.
  mcdt::Diagnostics d2;
  auto again = mcdt::validate_pipeline(checked, reg, d2);
  ASSERT_TRUE(again.ok()) << d2.str();
  EXPECT_EQ(again->spec().executors.size(), 1u);
}

TEST(ValidateSpec, CollectsAllErrors) {
  mcdt::PluginRegistry reg;
  reg.add_static(config_test::fake_manifest());
  mcdt::PipelineSpec spec;
  spec.file = "<code>";
  spec.nodes.push_back(node("src", "fake_source"));
  auto a = node("a", "fake_fuse");
  a.inputs.push_back(edge("meas", "b"));
  a.inputs.push_back(edge("roi", "src"));
  auto b = node("b", "fake_gain");
  b.inputs.push_back(edge("in", "a"));
  b.params.set("gain", 99.0);
  b.executor = "nope";
  auto c = node("c", "fake_sink");
  c.inputs.push_back(edge("in", "ghost"));
  spec.nodes.push_back(a);
  spec.nodes.push_back(b);
  spec.nodes.push_back(c);
  spec.nodes.push_back(node("src", "fake_source"));
  mcdt::Diagnostics d;
  mcdt::Status st = mcdt::validate_pipeline(spec, reg, d).status();
  ASSERT_FALSE(st.ok());
  const std::string all = d.str();
  EXPECT_TRUE(contains(all, "cycle not broken by a feedback edge: a -> b -> a")) << all;
  EXPECT_TRUE(contains(all, "parameter 'gain': expected a number in [-10, 10], got 99")) << all;
  EXPECT_TRUE(contains(all, "unknown executor 'nope'")) << all;
  EXPECT_TRUE(contains(all, "unknown node 'ghost'")) << all;
  EXPECT_TRUE(contains(all, "duplicate node name 'src'")) << all;
  EXPECT_TRUE(contains(st.message(), "5 errors")) << st.message();
}

TEST(ValidateSpec, SelfLoopIsACycle) {
  mcdt::PluginRegistry reg;
  reg.add_static(config_test::fake_manifest());
  mcdt::PipelineSpec spec;
  auto g = node("g", "fake_gain");
  g.inputs.push_back(edge("in", "g"));
  spec.nodes.push_back(g);
  mcdt::Diagnostics d;
  ASSERT_FALSE(mcdt::validate_pipeline(spec, reg, d).ok());
  EXPECT_TRUE(contains(d.str(), "cycle not broken by a feedback edge: g -> g")) << d.str();
  // Marked feedback, the same edge is fine.
  spec.nodes[0].inputs[0].feedback = true;
  mcdt::Diagnostics d2;
  EXPECT_TRUE(mcdt::validate_pipeline(spec, reg, d2).ok()) << d2.str();
}

TEST(DidYouMean, Suggestions) {
  EXPECT_EQ(mcdt::did_you_mean("prams", {"name", "params", "inputs"}), "params");
  EXPECT_EQ(mcdt::did_you_mean("nodse", {"pipeline", "nodes", "mode"}), "nodes");
  EXPECT_EQ(mcdt::did_you_mean("Gain", {"gain", "offset"}), "gain");
  EXPECT_EQ(mcdt::did_you_mean("det", {"detector", "tracker"}), "detector");
  EXPECT_EQ(mcdt::did_you_mean("zzzzzz", {"params", "inputs"}), "");
  EXPECT_EQ(mcdt::did_you_mean("", {"params"}), "");
  EXPECT_EQ(mcdt::did_you_mean("sim_sdd", {"sim_ssd", "sim_world"}), "sim_ssd");
}

TEST(Diagnostics, Format) {
  mcdt::Diagnostics d;
  d.error({"f.yaml", 3, 7}, "parameter 'score': expected a number in [0, 1], got 3", "det", "sim_ssd");
  d.warning({"f.yaml", 0, 0}, "just so");
  d.error({}, "no place");
  EXPECT_EQ(d.all()[0].str(),
            "f.yaml:3:7: error: node 'det' (plugin 'sim_ssd'): parameter 'score': expected a number in [0, 1], got 3");
  EXPECT_EQ(d.all()[1].str(), "f.yaml: warning: just so");
  EXPECT_EQ(d.all()[2].str(), "error: no place");
  EXPECT_TRUE(d.has_errors());
  EXPECT_EQ(d.str(), d.all()[0].str() + "\n" + d.all()[1].str() + "\n" + d.all()[2].str() + "\n");
  mcdt::Diagnostics w;
  w.warning({}, "only a warning");
  EXPECT_FALSE(w.has_errors());
}

}  // namespace
