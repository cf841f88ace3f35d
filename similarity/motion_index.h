// similarity/motion_index.h — the inverted index of Müller, Röder and Clausen (SIGGRAPH 2005) over boolean
// feature vectors (similarity/relational_features.h): clips segmented into runs of equal vectors, one list of
// segment positions per vector, and queries answered by intersecting shifted lists instead of DTW over frames.
//
// Segments and positions. A clip's frames with equal consecutive vectors form a segment; the database's
// segments are numbered in clip order, with one unused position between clips, so that no query crosses from
// one clip into the next. The inverted file maps each distinct vector to the sorted positions of its
// segments.
//
// Queries. A fuzzy query is a sequence of sets of allowed vectors V_0 .. V_{k-1}; an exact query is the special
// case V_i = {v_i}, with v_i the query clip's segments (QueryFromFrames). A hit is a run of consecutive segments
// of one clip, split into k consecutive parts, where part i is the longest run of segments with vectors in V_i
// that starts where part i-1 ended, and part 0 starts at the beginning of a run of V_0 segments. The index finds
// hits from the lists alone: the union of the lists of V_i, cut into runs of consecutive positions; each run of
// V_0 is followed through the run of V_1 that holds its next position, and so on (binary search per step, so a
// query costs O(sum of list lengths + k * |runs of V_0| * log)). LinearScan answers the same question frame by
// frame, with no index: the reference the index is tested against.
//
// Masked queries: features a query leaves free ("don't care") make each V_i the set of the index's vectors that
// agree with the query on the other features (MaskedQuery).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace mocap {

struct FeatureSegment {
  int clip = 0;
  int first_frame = 0, last_frame = 0;  // Inclusive, at the features' rate.
  std::uint64_t vector = 0;
};

struct IndexHit {
  int clip = 0;
  int first_frame = 0, last_frame = 0;  // Inclusive, at the features' rate.
  int num_segments = 0;
  bool operator==(const IndexHit&) const = default;
};

// The runs of equal vectors of one clip's frames, in order.
std::vector<FeatureSegment> SegmentFeatureVectors(int clip, const std::vector<std::uint64_t>& frame_vectors);

// An exact query from frames: one set per segment of the frames, holding its vector.
std::vector<std::vector<std::uint64_t>> QueryFromFrames(const std::vector<std::uint64_t>& frame_vectors);

class MotionIndex {
 public:
  MotionIndex() = default;
  // One entry per clip: its frames' vectors. A clip may be empty (no segments).
  explicit MotionIndex(const std::vector<std::vector<std::uint64_t>>& clip_frame_vectors);

  int NumClips() const { return num_clips_; }
  int NumSegments() const { return static_cast<int>(segments_.size()); }
  int NumDistinctVectors() const { return static_cast<int>(keys_.size()); }
  // Bytes of the segment table and the inverted file as stored (Write).
  std::size_t StoredBytes() const;
  const std::vector<FeatureSegment>& segments() const { return segments_; }
  const std::vector<std::uint64_t>& distinct_vectors() const { return keys_; }
  // The sorted positions of the segments with this vector (empty when none); position -> segment: SegmentAt.
  std::vector<int> List(std::uint64_t vector) const;
  int SegmentAt(int position) const { return segment_of_position_[position]; }

  // Hits of a fuzzy (or exact) query, in database order. An empty query, or an empty set, has no hits.
  std::vector<IndexHit> Query(const std::vector<std::vector<std::uint64_t>>& sets) const;
  // Hits of a keyframe query: segments p_0 < p_1 < ... of one clip with vector(p_i) in keyframes[i] and at
  // most max_gap_frames between consecutive ones (first frame of p_{i+1} - last frame of p_i - 1). One hit per
  // p_0 that starts such a chain, from p_0's first frame to the last frame of the earliest chain's last
  // segment; num_segments counts the segments it spans. The lists are walked backwards: a position is kept
  // when the earliest kept position of the next keyframe after it is close enough.
  std::vector<IndexHit> QueryKeyframes(const std::vector<std::vector<std::uint64_t>>& keyframes,
                                       int max_gap_frames) const;

  // A binary form (little-endian, counts checked on reading). Read throws mocap::Error naming `name` and the
  // byte offset when the bytes are truncated or inconsistent.
  void Write(std::string& out) const;
  static MotionIndex Read(const std::string& bytes, std::size_t& offset, const std::string& name);

 private:
  int num_clips_ = 0;
  std::vector<FeatureSegment> segments_;
  std::vector<int> segment_of_position_;  // -1 at the gaps between clips.
  std::vector<int> position_of_segment_;
  std::vector<std::uint64_t> keys_;  // Sorted distinct vectors.
  std::vector<int> list_begin_;      // keys_.size() + 1 offsets into positions_.
  std::vector<int> positions_;
  void BuildLists();
};

// Sets of allowed vectors for a query that only looks at the features in `mask` (bits of the vectors): the
// frames are segmented by their masked vectors, and each set holds the index's vectors that agree with the
// segment on the mask.
std::vector<std::vector<std::uint64_t>> MaskedQuery(const std::vector<std::uint64_t>& frame_vectors,
                                                    std::uint64_t mask, const MotionIndex& index);

// The same hits as MotionIndex::Query, found by scanning every frame of every clip (the reference).
std::vector<IndexHit> LinearScan(const std::vector<std::vector<std::uint64_t>>& clip_frame_vectors,
                                 const std::vector<std::vector<std::uint64_t>>& sets);
// The same hits as MotionIndex::QueryKeyframes, by trying every chain of segments of every clip (the
// reference; exponential in the number of keyframes, for tests).
std::vector<IndexHit> KeyframeScan(const std::vector<std::vector<std::uint64_t>>& clip_frame_vectors,
                                   const std::vector<std::vector<std::uint64_t>>& keyframes,
                                   int max_gap_frames);

}  // namespace mocap
