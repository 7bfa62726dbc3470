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
  auto* e = std::get_if<std::string>(&r);
  return e ? *e : "<ok>";
}

TEST(CheckParam, DoubleRangeAndWidening) {
  ParamSpec s{"score", ParamType::kDouble, 0.5, 0.0, 1.0, {}, {}, "threshold"};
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
  ParamSpec i{"n", ParamType::kInt, std::int64_t{1}, 1.0, {}, {}, {}, ""};
  EXPECT_EQ(err(i, std::int64_t{0}), "expected an integer >= 1, got 0");
  EXPECT_EQ(err(i, 2.5), "expected an integer >= 1, got a number 2.5");
  EXPECT_EQ(err(i, 4.0), "<ok>");
  EXPECT_EQ(std::get<std::int64_t>(std::get<ParamValue>(mcdt::check_param(i, 4.0))), 4);
  ParamSpec b{"b", ParamType::kBool, false, {}, {}, {}, {}, ""};
  EXPECT_EQ(err(b, std::int64_t{1}), "expected a boolean (true or false), got an integer 1");
  ParamSpec c{"m", ParamType::kString, std::string("a"), {}, {}, {"a", "b"}, {}, ""};
  EXPECT_EQ(err(c, std::string("z")), "expected one of \"a\", \"b\", got \"z\"");
  ParamSpec l{"w", ParamType::kDoubleList, std::nullopt, 0.0, 1.0, {}, 2, ""};
  EXPECT_EQ(err(l, std::vector<double>{0.5}), "expected a list of numbers of length 2 in [0, 1], got a list of length 1");
  EXPECT_EQ(err(l, std::vector<double>{0.5, 2}), "expected a list of numbers of length 2 in [0, 1], got 2 at index 1");
  EXPECT_EQ(err(l, std::vector<double>{0.5, 1}), "<ok>");
  ParamSpec sl{"t", ParamType::kStringList, std::nullopt, {}, {}, {}, {}, ""};
  EXPECT_EQ(err(sl, std::vector<std::string>{"x"}), "<ok>");
  EXPECT_EQ(err(sl, std::vector<double>{}), "<ok>");  // an empty list fits any list type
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
