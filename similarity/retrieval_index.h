// similarity/retrieval_index.h — a motion database's relational-feature index as one file: the clips it was
// built from and a MotionIndex (similarity/motion_index.h) per feature group (upper, lower, mix) and one over
// all 39 features. What `mocap index build` writes and `mocap index query` reads.
//
// File format (little-endian): the magic "MOCAPIDX", uint32 version (1), float64 feature rate (Hz); uint32
// number of clips, then per clip: the relative file name and the skeleton's path (each uint32 length + bytes,
// UTF-8), int32 source frames, float64 source rate (Hz), int32 feature frames; then the four indexes in the
// order upper, lower, mix, all (MotionIndex::Write). Reading checks every count against the bytes left and
// every index against its clips.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "similarity/motion_index.h"
#include "similarity/relational_features.h"

namespace mocap {

// The groups an index holds: the three of the feature table and all 39 features together.
enum class IndexGroup { kUpper, kLower, kMix, kAll };
inline constexpr int kNumIndexGroups = 4;
const char* IndexGroupName(IndexGroup group);  // "upper", "lower", "mix", "all".
// Throws std::invalid_argument for another name.
IndexGroup ParseIndexGroup(const std::string& name);
// The group's bits of a frame's 39 feature bits, packed (all: the 39 bits as they are).
std::uint64_t IndexGroupBits(std::uint64_t all_bits, IndexGroup group);
// The table indices (0-based) of the group's features, in id order.
std::vector<int> IndexGroupMembers(IndexGroup group);

struct IndexedClip {
  std::string file;      // Relative to the database folder.
  std::string skeleton;  // The ASF an AMC was read with (relative to the database folder when inside it).
  int source_frames = 0;
  double source_rate_hz = 0;
  int feature_frames = 0;
  // The source frame of a feature frame (FeatureToSourceFrame, similarity/relational_features.h).
  int SourceFrame(int feature_frame, double feature_rate_hz) const;
};

struct RetrievalIndex {
  double feature_rate_hz = 30;
  std::vector<IndexedClip> clips;
  std::array<MotionIndex, kNumIndexGroups> groups;
  const MotionIndex& group(IndexGroup g) const { return groups[static_cast<int>(g)]; }
};

// Builds the index from the clips' features (one RelationalFeatures per clip, in the order of `clips`).
RetrievalIndex BuildRetrievalIndex(std::vector<IndexedClip> clips,
                                   const std::vector<RelationalFeatures>& features);

std::string EncodeRetrievalIndex(const RetrievalIndex& index);
// Throws mocap::Error naming `name` and the byte offset for a file that is not an index or is damaged.
RetrievalIndex DecodeRetrievalIndex(const std::string& bytes, const std::string& name);

}  // namespace mocap
