#include "core/progress.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace mocap {
namespace {

TEST(Progress, DisabledWritesNothing) {
  ::testing::internal::CaptureStderr();
  {
    Progress progress("frames", 10, "frame", /*enabled=*/0);
    for (int i = 0; i < 10; ++i) progress.Add();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(Progress, EnabledDrawsFinalBarWithRate) {
  ::testing::internal::CaptureStderr();
  {
    Progress progress("frames", 4, "frame", /*enabled=*/1);
    progress.Add(4);
  }
  const std::string out = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(out, ::testing::HasSubstr("frames ["));
  EXPECT_THAT(out, ::testing::HasSubstr("100%"));
  EXPECT_THAT(out, ::testing::HasSubstr("frame/s"));
}

}  // namespace
}  // namespace mocap
