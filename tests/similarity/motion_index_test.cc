// The inverted index: segmentation, exact and fuzzy hits equal to a linear scan over frames on random clips and
// queries, every clip and every excerpt finding itself, and the stored form read back or rejected.
#include "similarity/motion_index.h"

#include <random>

#include <gtest/gtest.h>

#include "core/error.h"

namespace mocap {
namespace {

// Clips of runs of random vectors over `bits` bits; run lengths 1-6 frames (a run may repeat the vector before
// it, which merges into one segment).
std::vector<std::vector<std::uint64_t>> RandomClips(std::mt19937& rng, int clips, int bits) {
  std::uniform_int_distribution<int> frames(0, 80), run(1, 6);
  std::uniform_int_distribution<std::uint64_t> vector(0, (std::uint64_t{1} << bits) - 1);
  std::vector<std::vector<std::uint64_t>> out(clips);
  for (auto& clip : out) {
    const int n = frames(rng);
    while (static_cast<int>(clip.size()) < n) clip.insert(clip.end(), run(rng), vector(rng));
    clip.resize(n);
  }
  return out;
}

TEST(MotionIndex, SegmentsAreRunsOfEqualVectors) {
  const std::vector<FeatureSegment> s = SegmentFeatureVectors(3, {5, 5, 2, 2, 2, 5, 7});
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].first_frame, 0);
  EXPECT_EQ(s[0].last_frame, 1);
  EXPECT_EQ(s[0].vector, 5u);
  EXPECT_EQ(s[1].first_frame, 2);
  EXPECT_EQ(s[1].last_frame, 4);
  EXPECT_EQ(s[1].vector, 2u);
  EXPECT_EQ(s[3].first_frame, 6);
  EXPECT_EQ(s[3].vector, 7u);
  EXPECT_EQ(s[3].clip, 3);
  const MotionIndex index({{5, 5, 2, 2, 2, 5, 7}, {}, {2, 7}});
  EXPECT_EQ(index.NumSegments(), 6);
  EXPECT_EQ(index.NumDistinctVectors(), 3);
  // Positions: clip 0 at 0-3, a gap at 4, clip 2 at 5-6 (the empty clip has none).
  EXPECT_EQ(index.List(2), (std::vector<int>{1, 5}));
  EXPECT_EQ(index.List(5), (std::vector<int>{0, 2}));
  EXPECT_EQ(index.SegmentAt(4), -1);
  EXPECT_TRUE(index.List(9).empty());
}

TEST(MotionIndex, ExactAndFuzzyHitsEqualALinearScan) {
  std::mt19937 rng(2005);
  int queries = 0, hits = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int bits = 2 + trial % 3;
    const auto clips = RandomClips(rng, 30, bits);
    const MotionIndex index(clips);
    std::uniform_int_distribution<int> clip_of(0, 29), length(1, 5), set_size(1, 3);
    std::uniform_int_distribution<std::uint64_t> vector(0, (std::uint64_t{1} << bits) - 1);
    for (int q = 0; q < 25; ++q, ++queries) {
      std::vector<std::vector<std::uint64_t>> sets;
      if (q % 2 == 0) {  // Exact: an excerpt of a clip.
        const auto& clip = clips[clip_of(rng)];
        if (clip.empty()) continue;
        std::uniform_int_distribution<int> start(0, static_cast<int>(clip.size()) - 1);
        const int a = start(rng), b = std::min<int>(static_cast<int>(clip.size()), a + 1 + length(rng) * 3);
        sets = QueryFromFrames({clip.begin() + a, clip.begin() + b});
      } else {  // Fuzzy: random sets, which may overlap.
        for (int k = length(rng); k > 0; --k) {
          std::vector<std::uint64_t> set;
          for (int m = set_size(rng); m > 0; --m) set.push_back(vector(rng));
          sets.push_back(set);
        }
      }
      const std::vector<IndexHit> expected = LinearScan(clips, sets), got = index.Query(sets);
      ASSERT_EQ(got, expected) << "trial " << trial << " query " << q;
      hits += static_cast<int>(got.size());
    }
  }
  EXPECT_GT(hits, queries);  // The queries are not vacuous: most have hits.
}

TEST(MotionIndex, EveryClipAndExcerptFindsItself) {
  std::mt19937 rng(11);
  const auto clips = RandomClips(rng, 50, 6);
  const MotionIndex index(clips);
  for (int c = 0; c < 50; ++c) {
    if (clips[c].empty()) continue;
    const int n = static_cast<int>(clips[c].size());
    const std::vector<IndexHit> hits = index.Query(QueryFromFrames(clips[c]));
    bool self = false;
    for (const IndexHit& h : hits)
      self = self || (h.clip == c && h.first_frame == 0 && h.last_frame == n - 1);
    EXPECT_TRUE(self) << "clip " << c;
    // An excerpt from the middle: the hit covers the whole segments that hold it.
    const int a = n / 3, b = std::max(a + 1, 2 * n / 3);
    bool excerpt = false;
    for (const IndexHit& h : index.Query(QueryFromFrames({clips[c].begin() + a, clips[c].begin() + b})))
      excerpt = excerpt || (h.clip == c && h.first_frame <= a && h.last_frame >= b - 1);
    EXPECT_TRUE(excerpt) << "clip " << c << " frames " << a << "-" << b - 1;
  }
}

TEST(MotionIndex, KeyframeHitsEqualAnExhaustiveSearchOfChains) {
  std::mt19937 rng(2006);
  int hits = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int bits = 2 + trial % 3;
    const auto clips = RandomClips(rng, 25, bits);
    const MotionIndex index(clips);
    std::uniform_int_distribution<int> count(1, 4), set_size(1, 2), gap(0, 12);
    std::uniform_int_distribution<std::uint64_t> vector(0, (std::uint64_t{1} << bits) - 1);
    for (int q = 0; q < 20; ++q) {
      std::vector<std::vector<std::uint64_t>> keyframes;
      for (int k = count(rng); k > 0; --k) {
        std::vector<std::uint64_t> set;
        for (int m = set_size(rng); m > 0; --m) set.push_back(vector(rng));
        keyframes.push_back(set);
      }
      const int max_gap = gap(rng);
      const std::vector<IndexHit> got = index.QueryKeyframes(keyframes, max_gap);
      ASSERT_EQ(got, KeyframeScan(clips, keyframes, max_gap)) << "trial " << trial << " query " << q;
      hits += static_cast<int>(got.size());
    }
  }
  EXPECT_GT(hits, 100);
  // A chain needs its keyframes in order, within the gap: 1 ... 3 with 2 frames between them.
  const MotionIndex index({{1, 0, 0, 3, 2}, {3, 1}});
  EXPECT_EQ(index.QueryKeyframes({{1}, {3}}, 2), (std::vector<IndexHit>{{0, 0, 3, 3}}));
  EXPECT_TRUE(index.QueryKeyframes({{1}, {3}}, 1).empty());
  EXPECT_TRUE(index.QueryKeyframes({{3}, {2}, {1}}, 9).empty());
}

TEST(MotionIndex, MaskedQueriesLeaveTheOtherFeaturesFree) {
  // Bit 0 matters, bit 1 is free: 1 then 0 on bit 0, whatever bit 1 does.
  const std::vector<std::vector<std::uint64_t>> clips = {{1, 3, 1, 0, 2, 0}, {3, 2}, {0, 1}};
  const MotionIndex index(clips);
  const auto sets = MaskedQuery({1, 0}, 1, index);
  ASSERT_EQ(sets.size(), 2u);
  const std::vector<IndexHit> hits = index.Query(sets);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_EQ(hits[0], (IndexHit{0, 0, 5, 6}));
  EXPECT_EQ(hits[1], (IndexHit{1, 0, 1, 2}));
  EXPECT_EQ(hits, LinearScan(clips, sets));
}

TEST(MotionIndex, StoredFormReadsBackAndRejectsDamage) {
  std::mt19937 rng(3);
  const MotionIndex index(RandomClips(rng, 20, 5));
  std::string bytes;
  index.Write(bytes);
  EXPECT_EQ(bytes.size(), index.StoredBytes());
  std::size_t offset = 0;
  const MotionIndex back = MotionIndex::Read(bytes, offset, "t.idx");
  EXPECT_EQ(offset, bytes.size());
  EXPECT_EQ(back.NumSegments(), index.NumSegments());
  for (std::uint64_t v : index.distinct_vectors()) EXPECT_EQ(back.List(v), index.List(v));
  for (std::size_t cut : {std::size_t{0}, std::size_t{7}, bytes.size() / 2, bytes.size() - 1}) {
    std::size_t at = 0;
    EXPECT_THROW(MotionIndex::Read(bytes.substr(0, cut), at, "t.idx"), Error) << "cut at " << cut;
  }
  std::string damaged = bytes;
  damaged[bytes.size() - 2] ^= 0x5a;  // Inside the last position of the inverted file.
  std::size_t at = 0;
  try {
    MotionIndex::Read(damaged, at, "t.idx");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("t.idx: byte "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mocap
