// check_param and the to_string helpers.
#include <gtest/gtest.h>

#include <cmath>

#include <mcdt/params.hpp>

namespace {

using mcdt::ParamSpec;
using mcdt::ParamType;
using mcdt::ParamValue;

std::string err(const ParamSpec& s, const ParamValue& v) {
  auto r = mcdt::check_param(s, v);
  auto* e = std::get_if<mcdt::ParamError>(&r);
  return e ? e->str() : "<ok>";
}

TEST(CheckParam, DoubleRangeAndWidening) {
  const ParamSpec s = ParamSpec::Double("score").def(0.5).range(0.0, 1.0).doc("threshold");
  EXPECT_EQ(err(s, 3.0), "expected a number in [0, 1], got 3");
  EXPECT_EQ(err(s, std::int64_t{3}), "expected a number in [0, 1], got 3");
  auto ok = mcdt::check_param(s, std::int64_t{1});
  ASSERT_TRUE(std::holds_alternative<ParamValue>(ok));
  EXPECT_EQ(std::get<double>(std::get<ParamValue>(ok)), 1.0);
  EXPECT_EQ(err(s, std::nan("")), "expected a number in [0, 1] (finite), got nan");
  EXPECT_EQ(err(s, HUGE_VAL), "expected a number in [0, 1] (finite), got inf");
  EXPECT_EQ(err(s, std::string("x")), "expected a number in [0, 1], got a string \"x\"");
  EXPECT_EQ(err(s, 0.25), "<ok>");
}

TEST(CheckParam, IntBoolStringLists) {
  const ParamSpec i = ParamSpec::Int("n").def(1).at_least(1.0);
  EXPECT_EQ(err(i, std::int64_t{0}), "expected an integer >= 1, got 0");
  EXPECT_EQ(err(i, 2.5), "expected an integer >= 1, got a number 2.5");
  EXPECT_EQ(err(i, 4.0), "<ok>");
  EXPECT_EQ(std::get<std::int64_t>(std::get<ParamValue>(mcdt::check_param(i, 4.0))), 4);
  const ParamSpec b = ParamSpec::Bool("b").def(false);
  EXPECT_EQ(err(b, std::int64_t{1}), "expected a boolean (true or false), got an integer 1");
  const ParamSpec c = ParamSpec::String("m").def("a").one_of({"a", "b"});
  EXPECT_EQ(err(c, std::string("z")), "expected one of \"a\", \"b\", got \"z\"");
  const ParamSpec l = ParamSpec::DoubleList("w").range(0.0, 1.0).length(2);
  EXPECT_EQ(err(l, std::vector<double>{0.5}), "expected a list of numbers of length 2 in [0, 1], got a list of length 1");
  EXPECT_EQ(err(l, std::vector<double>{0.5, 2}), "expected a list of numbers of length 2 in [0, 1], got 2 at index 1");
  EXPECT_EQ(err(l, std::vector<double>{0.5, 1}), "<ok>");
  const ParamSpec sl = ParamSpec::StringList("t");
  EXPECT_EQ(err(sl, std::vector<std::string>{"x"}), "<ok>");
  EXPECT_EQ(err(sl, std::vector<double>{}), "<ok>");  // an empty list fits any list type
}

TEST(CheckParam, IntList) {
  const ParamSpec ids = ParamSpec::IntList("ids").def({15}).range(-1, 1e6).doc("class ids");
  EXPECT_EQ(err(ids, std::vector<std::int64_t>{0, 15}), "<ok>");
  // YAML reads [0, 15] as numbers: exact integers are taken, others are errors.
  auto ok = mcdt::check_param(ids, std::vector<double>{0, 15});
  ASSERT_TRUE(std::holds_alternative<ParamValue>(ok));
  EXPECT_EQ(std::get<std::vector<std::int64_t>>(std::get<ParamValue>(ok)), (std::vector<std::int64_t>{0, 15}));
  EXPECT_EQ(err(ids, std::vector<double>{1, 2.5}),
            "expected a list of integers in [-1, 1e+06], got a number 2.5 at index 1");
  EXPECT_EQ(err(ids, std::vector<std::int64_t>{-2}), "expected a list of integers in [-1, 1e+06], got -2 at index 0");
  EXPECT_EQ(err(ids, std::vector<std::string>{}), "<ok>");  // []
  EXPECT_EQ(err(ids, std::int64_t{3}), "expected a list of integers in [-1, 1e+06], got an integer 3");
  EXPECT_EQ(mcdt::to_string(ParamValue{std::vector<std::int64_t>{1, 2}}), "[1, 2]");
  EXPECT_STREQ(mcdt::to_string(ParamType::kIntList), "integer list");
}

TEST(ParamSpecFluent, DefaultsAreStoredAsTheDeclaredType) {
  const ParamSpec gain = ParamSpec::Double("gain").def(2).range(-10, 10).doc("multiplier");
  EXPECT_EQ(gain.type, ParamType::kDouble);
  EXPECT_EQ(std::get<double>(*gain.default_value), 2.0);  // an int default of a Double is a double
  EXPECT_EQ(*gain.min, -10.0);
  EXPECT_EQ(*gain.max, 10.0);
  EXPECT_EQ(gain.description, "multiplier");
  const ParamSpec w = ParamSpec::DoubleList("w").def({1, 2, 3}).length(3).at_least(0);
  EXPECT_EQ(std::get<std::vector<double>>(*w.default_value), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(*w.list_size, 3u);
  EXPECT_FALSE(w.max.has_value());
  const ParamSpec m = ParamSpec::DoubleList("m").def({0.5, 1, 2});
  EXPECT_EQ(std::get<std::vector<double>>(*m.default_value), (std::vector<double>{0.5, 1, 2}));
  const ParamSpec mode = ParamSpec::String("mode").def("fast").one_of({"fast", "exact"});
  EXPECT_EQ(std::get<std::string>(*mode.default_value), "fast");
  EXPECT_EQ(mode.choices, (std::vector<std::string>{"fast", "exact"}));
  const ParamSpec tags = ParamSpec::StringList("tags").def({"a", "b"});
  EXPECT_EQ(std::get<std::vector<std::string>>(*tags.default_value), (std::vector<std::string>{"a", "b"}));
  const ParamSpec n = ParamSpec::Int("n").def(3).at_most(5);
  EXPECT_EQ(std::get<std::int64_t>(*n.default_value), 3);
  EXPECT_FALSE(ParamSpec::Double("required").default_value.has_value());
  // Every default a fluent declaration gives passes its own check.
  for (const ParamSpec& p : {gain, w, m, mode, tags, n})
    EXPECT_EQ(err(p, *p.default_value), "<ok>") << p.name;
}

TEST(ParamToString, Values) {
  EXPECT_EQ(mcdt::to_string(ParamValue{true}), "true");
  EXPECT_EQ(mcdt::to_string(ParamValue{std::int64_t{42}}), "42");
  EXPECT_EQ(mcdt::to_string(ParamValue{1.5}), "1.5");
  EXPECT_EQ(mcdt::to_string(ParamValue{0.1}), "0.1");
  EXPECT_EQ(mcdt::to_string(ParamValue{std::string("abc")}), "\"abc\"");
  EXPECT_EQ(mcdt::to_string(ParamValue{std::vector<double>{1, 2}}), "[1, 2]");
  EXPECT_EQ(mcdt::to_string(ParamValue{std::vector<std::string>{"a"}}), "[\"a\"]");
  EXPECT_STREQ(mcdt::to_string(ParamType::kDoubleList), "double list");
}

}  // namespace
