#include "core/io/json_util.h"

#include <cstdint>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;

std::string ParseErrorOf(const std::string& text) {
  try {
    ParseJson("rig.json", text);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(JsonUtil, NumberOverflowNamesFileLineAndColumn) {
  // nlohmann reports 1e400 as out_of_range.406 without a place; the reader gives the token's start.
  const std::string text = "{\n  \"cameras\": [\n    {\"fx_px\": 1e400}]}";
  const std::string message = ParseErrorOf(text);
  EXPECT_THAT(message,
              HasSubstr("rig.json:line 3, column 15: invalid JSON: number overflow parsing '1e400'"));
  EXPECT_THAT(message, ::testing::Not(HasSubstr("json.exception")));
}

TEST(JsonUtil, SyntaxErrorNamesFileLineAndColumn) {
  const std::string message = ParseErrorOf("{\"a\": 1,\n \"b\": }");
  EXPECT_THAT(message, HasSubstr("rig.json:line 2, column 7: invalid JSON: syntax error"));
  EXPECT_THAT(ParseErrorOf(""), HasSubstr("rig.json:line 1, column 1: invalid JSON"));
  EXPECT_THAT(ParseErrorOf("{\"a\": \"\xff\"}"), HasSubstr("rig.json:line 1"));
}

TEST(JsonUtil, IntRejectsWhatAnIntDoesNotHoldExactly) {
  const auto int_of = [](const std::string& text) {
    const nlohmann::json j = ParseJson("t.json", "{\"n\": " + text + "}");
    return JsonCursor(j, "t.json")["n"].Int();
  };
  EXPECT_EQ(int_of("-2147483648"), std::numeric_limits<int>::min());
  EXPECT_EQ(int_of("2147483647"), std::numeric_limits<int>::max());
  // 2^64 - 1 is stored unsigned; read as a signed 64-bit value it would wrap to -1.
  for (const char* bad : {"2147483648", "-2147483649", "18446744073709551615", "100000000000000000000", "1.5",
                          "1e2", "\"3\""}) {
    EXPECT_THAT(ErrorOf([&] { int_of(bad); }), HasSubstr("t.json:n: expected an integer")) << bad;
  }
}

TEST(JsonUtil, Uint64TakesTheWholeUnsignedRangeAndNothingElse) {
  const auto uint64_of = [](const std::string& text) {
    const nlohmann::json j = ParseJson("t.json", "{\"seed\": " + text + "}");
    return JsonCursor(j, "t.json")["seed"].Uint64();
  };
  EXPECT_EQ(uint64_of("18446744073709551615"), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(uint64_of("0"), 0u);
  for (const char* bad : {"-1", "18446744073709551616", "1e19"}) {
    EXPECT_THAT(ErrorOf([&] { uint64_of(bad); }), HasSubstr("t.json:seed: expected an integer")) << bad;
  }
}

TEST(JsonUtil, ExactIntegerNeverWraps) {
  EXPECT_EQ(ExactInteger<std::int64_t>(nlohmann::json::parse("9223372036854775807")),
            std::numeric_limits<std::int64_t>::max());
  EXPECT_FALSE(ExactInteger<std::int64_t>(nlohmann::json::parse("9223372036854775808")));
  EXPECT_FALSE(ExactInteger<std::uint64_t>(nlohmann::json::parse("-1")));
  EXPECT_FALSE(ExactInteger<int>(nlohmann::json::parse("3.0")));
  EXPECT_FALSE(ExactInteger<int>(nlohmann::json(nullptr)));
}

TEST(JsonUtil, CursorErrorsNameThePath) {
  const nlohmann::json j = ParseJson("rig.json", R"({"cameras": [{"fx_px": "wide"}]})");
  const JsonCursor root(j, "rig.json");
  EXPECT_EQ(ErrorOf([&] { root["cameras"][0]["fx_px"].Double(); }),
            "rig.json:cameras[0].fx_px: expected a number, found string");
  EXPECT_EQ(ErrorOf([&] { root["cameras"][1]; }), "rig.json:cameras: index 1 out of range");
  EXPECT_EQ(ErrorOf([&] { root["rigs"]; }), "rig.json:(top level): missing member 'rigs'");
}

}  // namespace
}  // namespace mocap
