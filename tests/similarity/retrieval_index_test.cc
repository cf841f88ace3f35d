// The relational-feature index on HDM05 (../shared/data/motion/hdm05-cut-11: 188 clips, 11 classes, three
// actors): every clip finds itself in every group, exact and masked (fuzzy) queries from real excerpts equal
// the linear scan, and the index file reads back and rejects damage.
#include "similarity/retrieval_index.h"

#include <filesystem>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/io/motion_database.h"
#include "core/io/motion_file.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

struct Hdm05 {
  std::vector<IndexedClip> clips;
  std::vector<RelationalFeatures> features;
};

const Hdm05& LoadHdm05(const std::string& folder) {
  static const Hdm05 db = [&] {
    Hdm05 d;
    for (const MotionDatabaseEntry& e : ListMotionDatabase(folder)) {
      const MotionFile m = ReadMotionFile(e.path.string(), e.skeleton.string());
      d.features.push_back(ComputeRelationalFeatures(ComputePoseFeatures(m.model, m.motion)));
      const RelationalFeatures& f = d.features.back();
      d.clips.push_back(
          {e.relative, e.skeleton.string(), f.source_frames, f.source_frame_rate_hz, f.NumFrames()});
    }
    return d;
  }();
  return db;
}

std::vector<std::vector<std::uint64_t>> GroupVectors(const Hdm05& db, IndexGroup g) {
  std::vector<std::vector<std::uint64_t>> out;
  for (const RelationalFeatures& f : db.features) {
    out.emplace_back();
    for (std::uint64_t bits : f.bits) out.back().push_back(IndexGroupBits(bits, g));
  }
  return out;
}

TEST(RetrievalIndex, EveryHdm05ClipFindsItselfInEveryGroup) {
  MOCAP_TEST_DATA_PATH(folder, "motion/hdm05-cut-11");
  const Hdm05& db = LoadHdm05(folder);
  ASSERT_EQ(db.clips.size(), 188u);  // SOURCE.txt's count.
  const RetrievalIndex index = BuildRetrievalIndex(db.clips, db.features);
  for (int g = 0; g < kNumIndexGroups; ++g) {
    const auto vectors = GroupVectors(db, static_cast<IndexGroup>(g));
    int found = 0, hits = 0;
    for (int c = 0; c < 188; ++c) {
      bool self = false;
      for (const IndexHit& h : index.groups[g].Query(QueryFromFrames(vectors[c]))) {
        self = self || (h.clip == c && h.first_frame == 0 && h.last_frame == db.clips[c].feature_frames - 1);
        ++hits;
      }
      found += self;
    }
    std::cout << IndexGroupName(static_cast<IndexGroup>(g)) << ": " << index.groups[g].NumSegments()
              << " segments, " << index.groups[g].NumDistinctVectors()
              << " distinct vectors; whole-clip queries: " << found << "/188 find themselves, " << hits
              << " hits\n";
    EXPECT_EQ(found, 188) << IndexGroupName(static_cast<IndexGroup>(g));
  }
}

TEST(RetrievalIndex, Hdm05ExcerptAndMaskedQueriesEqualTheLinearScan) {
  MOCAP_TEST_DATA_PATH(folder, "motion/hdm05-cut-11");
  const Hdm05& db = LoadHdm05(folder);
  const RetrievalIndex index = BuildRetrievalIndex(db.clips, db.features);
  std::mt19937 rng(39);
  long long total_hits = 0;
  for (int g = 0; g < kNumIndexGroups; ++g) {
    const auto vectors = GroupVectors(db, static_cast<IndexGroup>(g));
    const int bits = static_cast<int>(IndexGroupMembers(static_cast<IndexGroup>(g)).size());
    std::uniform_int_distribution<int> clip_of(0, 187), length(5, 60), bit(0, bits - 1);
    for (int q = 0; q < 60; ++q) {
      const auto& clip = vectors[clip_of(rng)];
      std::uniform_int_distribution<int> start(0, static_cast<int>(clip.size()) - 1);
      const int a = start(rng), b = std::min<int>(static_cast<int>(clip.size()), a + length(rng));
      const std::vector<std::uint64_t> excerpt(clip.begin() + a, clip.begin() + b);
      std::uint64_t keep = (bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1);
      if (q % 2) keep &= ~((std::uint64_t{1} << bit(rng)) | (std::uint64_t{1} << bit(rng)));  // Two free.
      const auto sets = q % 2 ? MaskedQuery(excerpt, keep, index.groups[g]) : QueryFromFrames(excerpt);
      const std::vector<IndexHit> got = index.groups[g].Query(sets), expected = LinearScan(vectors, sets);
      ASSERT_EQ(got, expected) << IndexGroupName(static_cast<IndexGroup>(g)) << " query " << q;
      ASSERT_FALSE(got.empty()) << "an excerpt finds at least its own clip";
      total_hits += static_cast<long long>(got.size());
    }
  }
  std::cout << "240 random excerpt queries (half masked): " << total_hits
            << " hits, equal to the linear scan\n";
}

TEST(RetrievalIndex, TheFileReadsBackAndRejectsDamage) {
  MOCAP_TEST_DATA_PATH(folder, "motion/hdm05-cut-11");
  const Hdm05& db = LoadHdm05(folder);
  const RetrievalIndex index = BuildRetrievalIndex(db.clips, db.features);
  const std::string bytes = EncodeRetrievalIndex(index);
  const RetrievalIndex back = DecodeRetrievalIndex(bytes, "index.bin");
  ASSERT_EQ(back.clips.size(), index.clips.size());
  EXPECT_EQ(back.clips[17].file, index.clips[17].file);
  for (int g = 0; g < kNumIndexGroups; ++g)
    EXPECT_EQ(back.groups[g].NumSegments(), index.groups[g].NumSegments());
  EXPECT_EQ(EncodeRetrievalIndex(back), bytes);
  for (std::size_t cut : {std::size_t{3}, std::size_t{20}, bytes.size() / 3, bytes.size() - 5}) {
    try {
      DecodeRetrievalIndex(bytes.substr(0, cut), "index.bin");
      ADD_FAILURE() << "cut at " << cut << ": no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("index.bin: byte "), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(DecodeRetrievalIndex(bytes + "x", "index.bin"), Error);
  EXPECT_THROW(DecodeRetrievalIndex("MOCAPMAT" + bytes.substr(8), "index.bin"), Error);
}

}  // namespace
}  // namespace mocap
