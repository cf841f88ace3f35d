#include "core/error.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace mocap {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

template <typename F>
std::string MessageOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no exception";
}

TEST(Error, NamesFileAndPlace) {
  EXPECT_STREQ(Error("rig.json", "cameras[1].fx_px", "expected a number").what(),
               "rig.json:cameras[1].fx_px: expected a number");
  EXPECT_STREQ(Error("rig.json", "", "cannot open for reading").what(), "rig.json: cannot open for reading");
}

TEST(Error, CheckThrowsInvalidArgumentWithTheMessageOnly) {
  const int n = -3;
  EXPECT_THROW(MOCAP_CHECK(n > 0, "n must be positive, got " << n), std::invalid_argument);
  const std::string message = MessageOf([&] { MOCAP_CHECK(n > 0, "n must be positive, got " << n); });
  EXPECT_EQ(message, "n must be positive, got -3");
  EXPECT_NO_THROW(MOCAP_CHECK(n < 0, "unreachable"));
}

TEST(Error, InternalCheckNamesTheExpressionAndTheSourceLine) {
  const int size = 2;
  EXPECT_THROW(MOCAP_INTERNAL_CHECK(size == 3, "buffer size"), InternalError);
  const int line = __LINE__ + 1;
  const std::string message = MessageOf([&] { MOCAP_INTERNAL_CHECK(size == 3, "buffer of " << size); });
  EXPECT_EQ(message, "buffer of 2 (check 'size == 3' failed at " + std::string(__FILE__) + ":" +
                         std::to_string(line) + ")");
  EXPECT_NO_THROW(MOCAP_INTERNAL_CHECK(size == 2, "unreachable"));
}

TEST(Error, InternalErrorIsNotAnInvalidArgument) {
  // main() maps std::invalid_argument to a usage error: an internal error must not be caught as one.
  bool caught_as_invalid_argument = false;
  try {
    MOCAP_INTERNAL_CHECK(false, "broken");
  } catch (const std::invalid_argument&) {
    caught_as_invalid_argument = true;
  } catch (const InternalError&) {
  }
  EXPECT_FALSE(caught_as_invalid_argument);
}

TEST(Error, WithInputContextWrapsValidationOnce) {
  EXPECT_EQ(WithInputContext("model.json", "joints", [] { return 7; }), 7);
  try {
    WithInputContext("model.json", "joints", [] { MOCAP_CHECK(false, "joint 'knee' needs 1 axes, has 2"); });
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "model.json:joints: joint 'knee' needs 1 axes, has 2");
  }
  // An Error from inside passes unchanged (no second file name), and so does an internal error.
  const std::string inner = MessageOf(
      [] { WithInputContext("outer.json", "takes[0]", [] { throw Error("inner.json", "line 3", "bad"); }); });
  EXPECT_EQ(inner, "inner.json:line 3: bad");
  EXPECT_THROW(WithInputContext("a.json", "", [] { MOCAP_INTERNAL_CHECK(false, "bug"); }), InternalError);
}

TEST(Error, WithInputContextReadsThePlaceWhenItCatches) {
  std::string place = "rig";
  const std::string message = MessageOf([&] {
    WithInputContext("scenario.json", place, [&] {
      place = "takes[2]";
      MOCAP_CHECK(false, "unknown joint 'elbo'");
    });
  });
  EXPECT_EQ(message, "scenario.json:takes[2]: unknown joint 'elbo'");
  EXPECT_THAT(message, Not(HasSubstr("check '")));
}

}  // namespace
}  // namespace mocap
