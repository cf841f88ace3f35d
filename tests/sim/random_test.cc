#include "sim/random.h"

#include <gtest/gtest.h>

namespace mocap::sim {
namespace {

TEST(Random, StreamSeedsFollowTheDocumentedFormula) {
  // FNV-1a of "" is the offset basis; SplitMix64 is the reference finaliser (first output for state 0).
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(SplitMix64(0), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(StreamSeed(5, "rig"), SplitMix64(5 ^ Fnv1a64("rig")));
}

TEST(Random, StreamsAreReproducibleAndIndependent) {
  auto a = StreamRng(1, "take/walk/noise"), b = StreamRng(1, "take/walk/noise"),
       c = StreamRng(1, "take/walk/ghosts");
  const auto x = a();
  EXPECT_EQ(x, b());
  EXPECT_NE(x, c());
  EXPECT_NE(StreamSeed(1, "rig"), StreamSeed(2, "rig"));
}

TEST(Random, ZeroSigmaDrawsNothing) {
  auto a = StreamRng(1, "s"), b = StreamRng(1, "s");
  EXPECT_EQ(Gaussian(a, 0), 0.0);
  EXPECT_EQ(a(), b());
}

}  // namespace
}  // namespace mocap::sim
