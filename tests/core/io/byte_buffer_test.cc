// Fixed-size fields in a byte string: a round trip, and every short read named by its byte.
#include "core/io/byte_buffer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;

TEST(ByteBuffer, FieldsAndStringsRoundTrip) {
  std::string bytes;
  AppendField<std::int32_t>(bytes, -7);
  AppendField<double>(bytes, 0.25);
  AppendString(bytes, "walk.amc");
  AppendField<std::uint64_t>(bytes, 1ull << 40);
  ASSERT_EQ(bytes.size(), 4u + 8 + 4 + 8 + 8);
  std::size_t offset = 0;
  ByteReader r(bytes, offset, "index.bin");
  EXPECT_EQ(r.Take<std::int32_t>(), -7);
  EXPECT_EQ(r.Take<double>(), 0.25);
  EXPECT_EQ(r.TakeString(), "walk.amc");
  EXPECT_EQ(r.Take<std::uint64_t>(), 1ull << 40);
  EXPECT_EQ(offset, bytes.size());
  EXPECT_EQ(r.left(), 0u);
}

TEST(ByteBuffer, ShortReadsNameTheByte) {
  std::string bytes;
  AppendField<std::int32_t>(bytes, 3);
  AppendField<std::int16_t>(bytes, 1);
  std::size_t offset = 4;
  ByteReader r(bytes, offset, "index.bin");
  EXPECT_THAT(
      [&] { r.Take<std::int32_t>(); },
      ::testing::ThrowsMessage<Error>(HasSubstr("index.bin: byte 4: truncated: needs 4 bytes, 2 left")));
  offset = 0;
  // A count of 3 items of 4 bytes in the 2 bytes after it.
  EXPECT_THAT(
      [&] { r.TakeCount(4, "list"); },
      ::testing::ThrowsMessage<Error>(HasSubstr("byte 0: list count 3 does not fit the 2 bytes left")));
  std::string negative;
  AppendField<std::int32_t>(negative, -1);
  std::size_t at = 0;
  ByteReader n(negative, at, "index.bin");
  EXPECT_THAT([&] { n.TakeCount(1, "segment"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("segment count -1")));
  std::string long_string;
  AppendField<std::uint32_t>(long_string, 100);
  at = 0;
  ByteReader s(long_string, at, "index.bin");
  EXPECT_THAT([&] { s.TakeString(); },
              ::testing::ThrowsMessage<Error>(HasSubstr("byte 4: truncated: needs 100")));
}

}  // namespace
}  // namespace mocap
