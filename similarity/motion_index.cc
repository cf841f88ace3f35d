#include "similarity/motion_index.h"

#include <algorithm>
#include <sstream>

#include "core/error.h"
#include "core/io/byte_buffer.h"

namespace mocap {
namespace {

using PositionRun = std::pair<int, int>;  // First and last position, inclusive.

// Sorted, deduplicated copy of a set.
std::vector<std::uint64_t> Sorted(std::vector<std::uint64_t> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

bool Contains(const std::vector<std::uint64_t>& sorted, std::uint64_t v) {
  return std::binary_search(sorted.begin(), sorted.end(), v);
}

}  // namespace

std::vector<FeatureSegment> SegmentFeatureVectors(int clip, const std::vector<std::uint64_t>& frame_vectors) {
  std::vector<FeatureSegment> segments;
  for (int f = 0; f < static_cast<int>(frame_vectors.size()); ++f) {
    if (segments.empty() || segments.back().vector != frame_vectors[f])
      segments.push_back({clip, f, f, frame_vectors[f]});
    else
      segments.back().last_frame = f;
  }
  return segments;
}

std::vector<std::vector<std::uint64_t>> QueryFromFrames(const std::vector<std::uint64_t>& frame_vectors) {
  std::vector<std::vector<std::uint64_t>> sets;
  for (const FeatureSegment& s : SegmentFeatureVectors(0, frame_vectors)) sets.push_back({s.vector});
  return sets;
}

MotionIndex::MotionIndex(const std::vector<std::vector<std::uint64_t>>& clip_frame_vectors)
    : num_clips_(static_cast<int>(clip_frame_vectors.size())) {
  for (int c = 0; c < num_clips_; ++c) {
    for (const FeatureSegment& s : SegmentFeatureVectors(c, clip_frame_vectors[c])) segments_.push_back(s);
  }
  BuildLists();
}

void MotionIndex::BuildLists() {
  segment_of_position_.clear();
  position_of_segment_.clear();
  for (int s = 0; s < NumSegments(); ++s) {
    if (s > 0 && segments_[s].clip != segments_[s - 1].clip) segment_of_position_.push_back(-1);
    position_of_segment_.push_back(static_cast<int>(segment_of_position_.size()));
    segment_of_position_.push_back(s);
  }
  keys_.clear();
  for (const FeatureSegment& s : segments_) keys_.push_back(s.vector);
  keys_ = Sorted(std::move(keys_));
  list_begin_.assign(keys_.size() + 1, 0);
  std::vector<int> key_of_segment(segments_.size());
  for (int s = 0; s < NumSegments(); ++s) {
    key_of_segment[s] =
        static_cast<int>(std::lower_bound(keys_.begin(), keys_.end(), segments_[s].vector) - keys_.begin());
    ++list_begin_[key_of_segment[s] + 1];
  }
  for (std::size_t k = 0; k < keys_.size(); ++k) list_begin_[k + 1] += list_begin_[k];
  positions_.assign(segments_.size(), 0);
  std::vector<int> fill(list_begin_.begin(), list_begin_.end() - 1);
  for (int s = 0; s < NumSegments(); ++s) positions_[fill[key_of_segment[s]]++] = position_of_segment_[s];
}

std::size_t MotionIndex::StoredBytes() const {
  std::string bytes;
  Write(bytes);
  return bytes.size();
}

std::vector<int> MotionIndex::List(std::uint64_t vector) const {
  const auto it = std::lower_bound(keys_.begin(), keys_.end(), vector);
  if (it == keys_.end() || *it != vector) return {};
  const std::size_t k = it - keys_.begin();
  return {positions_.begin() + list_begin_[k], positions_.begin() + list_begin_[k + 1]};
}

std::vector<IndexHit> MotionIndex::Query(const std::vector<std::vector<std::uint64_t>>& sets) const {
  if (sets.empty()) return {};
  // Per set: the union of its vectors' lists, cut into runs of consecutive positions.
  std::vector<std::vector<PositionRun>> runs(sets.size());
  for (std::size_t i = 0; i < sets.size(); ++i) {
    std::vector<int> positions;
    for (std::uint64_t v : Sorted(sets[i])) {
      const std::vector<int> list = List(v);
      positions.insert(positions.end(), list.begin(), list.end());
    }
    if (positions.empty()) return {};
    std::sort(positions.begin(), positions.end());
    for (int p : positions) {
      if (!runs[i].empty() && runs[i].back().second + 1 == p)
        runs[i].back().second = p;
      else
        runs[i].push_back({p, p});
    }
  }
  std::vector<IndexHit> hits;
  for (const PositionRun& first : runs[0]) {
    int end = first.second;
    bool found = true;
    for (std::size_t i = 1; i < sets.size() && found; ++i) {
      const int next = end + 1;  // The next part starts right after this one, and runs as far as it goes.
      auto it = std::upper_bound(runs[i].begin(), runs[i].end(), next,
                                 [](int p, const PositionRun& r) { return p < r.first; });
      found = it != runs[i].begin() && (--it)->second >= next;
      if (found) end = it->second;
    }
    if (!found) continue;
    const FeatureSegment &a = segments_[SegmentAt(first.first)], &b = segments_[SegmentAt(end)];
    hits.push_back({a.clip, a.first_frame, b.last_frame, SegmentAt(end) - SegmentAt(first.first) + 1});
  }
  return hits;
}

std::vector<IndexHit> MotionIndex::QueryKeyframes(const std::vector<std::vector<std::uint64_t>>& keyframes,
                                                  int max_gap_frames) const {
  const std::size_t k = keyframes.size();
  if (k == 0) return {};
  // kept[i]: the sorted positions of keyframe i from which the rest of the chain can be completed.
  std::vector<std::vector<int>> kept(k);
  for (std::size_t i = k; i-- > 0;) {
    std::vector<int> positions;
    for (std::uint64_t v : Sorted(keyframes[i])) {
      const std::vector<int> list = List(v);
      positions.insert(positions.end(), list.begin(), list.end());
    }
    std::sort(positions.begin(), positions.end());
    for (int p : positions) {
      if (i + 1 == k) {
        kept[i].push_back(p);
        continue;
      }
      const auto next = std::upper_bound(kept[i + 1].begin(), kept[i + 1].end(), p);
      if (next == kept[i + 1].end()) continue;
      const FeatureSegment &a = segments_[SegmentAt(p)], &b = segments_[SegmentAt(*next)];
      if (a.clip == b.clip && b.first_frame - a.last_frame - 1 <= max_gap_frames) kept[i].push_back(p);
    }
  }
  std::vector<IndexHit> hits;
  for (int p0 : kept[0]) {
    int p = p0;
    for (std::size_t i = 1; i < k; ++i) p = *std::upper_bound(kept[i].begin(), kept[i].end(), p);
    const FeatureSegment &a = segments_[SegmentAt(p0)], &b = segments_[SegmentAt(p)];
    hits.push_back({a.clip, a.first_frame, b.last_frame, SegmentAt(p) - SegmentAt(p0) + 1});
  }
  return hits;
}

void MotionIndex::Write(std::string& out) const {
  AppendField<std::int32_t>(out, num_clips_);
  AppendField<std::int32_t>(out, NumSegments());
  for (const FeatureSegment& s : segments_) {
    AppendField<std::int32_t>(out, s.clip);
    AppendField<std::int32_t>(out, s.first_frame);
    AppendField<std::int32_t>(out, s.last_frame);
    AppendField<std::uint64_t>(out, s.vector);
  }
  // The inverted file: per distinct vector, its list.
  AppendField<std::int32_t>(out, NumDistinctVectors());
  for (std::size_t k = 0; k < keys_.size(); ++k) {
    AppendField<std::uint64_t>(out, keys_[k]);
    AppendField<std::int32_t>(out, list_begin_[k + 1] - list_begin_[k]);
    for (int i = list_begin_[k]; i < list_begin_[k + 1]; ++i) AppendField<std::int32_t>(out, positions_[i]);
  }
}

MotionIndex MotionIndex::Read(const std::string& bytes, std::size_t& offset, const std::string& name) {
  MotionIndex index;
  ByteReader r(bytes, offset, name);
  const std::size_t clips_at = r.offset();
  index.num_clips_ = r.Take<std::int32_t>();
  if (index.num_clips_ < 0) r.Fail("negative clip count " + std::to_string(index.num_clips_), clips_at);
  const int n = r.TakeCount(20, "segment");
  for (int s = 0; s < n; ++s) {
    const std::size_t at = r.offset();
    FeatureSegment seg;
    seg.clip = r.Take<std::int32_t>();
    seg.first_frame = r.Take<std::int32_t>();
    seg.last_frame = r.Take<std::int32_t>();
    seg.vector = r.Take<std::uint64_t>();
    const FeatureSegment* prev = s > 0 ? &index.segments_.back() : nullptr;
    const bool ordered = seg.clip >= 0 && seg.clip < index.num_clips_ && seg.last_frame >= seg.first_frame &&
                         (!prev ? seg.first_frame == 0
                                : ((seg.clip > prev->clip && seg.first_frame == 0) ||
                                   (seg.clip == prev->clip && seg.first_frame == prev->last_frame + 1)));
    if (!ordered) {
      std::ostringstream m;
      m << "segment " << s << " (clip " << seg.clip << ", frames " << seg.first_frame << "-" << seg.last_frame
        << ") does not follow the one before it";
      r.Fail(m.str(), at);
    }
    index.segments_.push_back(seg);
  }
  index.BuildLists();
  // The stored inverted file must be the one the segments give: read it and compare.
  const std::size_t at = r.offset();
  const int keys = r.TakeCount(12, "vector");
  bool same = keys == index.NumDistinctVectors();
  for (int k = 0; k < keys && same; ++k) {
    same = r.Take<std::uint64_t>() == index.keys_[k];
    const int len = r.TakeCount(4, "list");
    same = same && len == index.list_begin_[k + 1] - index.list_begin_[k];
    for (int i = 0; i < len && same; ++i)
      same = r.Take<std::int32_t>() == index.positions_[index.list_begin_[k] + i];
  }
  if (!same) r.Fail("the inverted file does not match the segments before it", at);
  return index;
}

std::vector<std::vector<std::uint64_t>> MaskedQuery(const std::vector<std::uint64_t>& frame_vectors,
                                                    std::uint64_t mask, const MotionIndex& index) {
  std::vector<std::uint64_t> masked(frame_vectors.size());
  for (std::size_t f = 0; f < frame_vectors.size(); ++f) masked[f] = frame_vectors[f] & mask;
  std::vector<std::vector<std::uint64_t>> sets;
  for (const FeatureSegment& s : SegmentFeatureVectors(0, masked)) {
    std::vector<std::uint64_t> set;
    for (std::uint64_t v : index.distinct_vectors())
      if ((v & mask) == s.vector) set.push_back(v);
    sets.push_back(std::move(set));
  }
  return sets;
}

std::vector<IndexHit> LinearScan(const std::vector<std::vector<std::uint64_t>>& clip_frame_vectors,
                                 const std::vector<std::vector<std::uint64_t>>& sets) {
  std::vector<IndexHit> hits;
  if (sets.empty()) return hits;
  std::vector<std::vector<std::uint64_t>> sorted;
  for (const auto& s : sets) sorted.push_back(Sorted(s));
  for (int c = 0; c < static_cast<int>(clip_frame_vectors.size()); ++c) {
    const std::vector<std::uint64_t>& v = clip_frame_vectors[c];
    const int n = static_cast<int>(v.size());
    for (int f = 0; f < n; ++f) {
      if (!Contains(sorted[0], v[f]) || (f > 0 && Contains(sorted[0], v[f - 1]))) continue;
      int end = f;
      while (end + 1 < n && Contains(sorted[0], v[end + 1])) ++end;
      bool found = true;
      for (std::size_t i = 1; i < sorted.size() && found; ++i) {
        found = end + 1 < n && Contains(sorted[i], v[end + 1]);
        if (!found) break;
        ++end;
        while (end + 1 < n && Contains(sorted[i], v[end + 1])) ++end;
      }
      if (!found) continue;
      int segments = 1;
      for (int g = f + 1; g <= end; ++g) segments += v[g] != v[g - 1];
      hits.push_back({c, f, end, segments});
    }
  }
  return hits;
}

}  // namespace mocap

namespace mocap {
namespace {

// Whether a chain of keyframes from..k-1 can follow segment `after` (-1: any start) of `segs`; the end of the
// earliest such chain in *end.
bool ChainFrom(const std::vector<FeatureSegment>& segs, const std::vector<std::vector<std::uint64_t>>& sets,
               std::size_t from, int after, int max_gap, int* end) {
  if (from == sets.size()) {
    *end = after;
    return true;
  }
  for (int s = after + 1; s < static_cast<int>(segs.size()); ++s) {
    if (after >= 0 && segs[s].first_frame - segs[after].last_frame - 1 > max_gap) break;
    if (Contains(sets[from], segs[s].vector) && ChainFrom(segs, sets, from + 1, s, max_gap, end)) return true;
  }
  return false;
}

}  // namespace

std::vector<IndexHit> KeyframeScan(const std::vector<std::vector<std::uint64_t>>& clip_frame_vectors,
                                   const std::vector<std::vector<std::uint64_t>>& keyframes,
                                   int max_gap_frames) {
  std::vector<IndexHit> hits;
  if (keyframes.empty()) return hits;
  std::vector<std::vector<std::uint64_t>> sorted;
  for (const auto& s : keyframes) sorted.push_back(Sorted(s));
  for (int c = 0; c < static_cast<int>(clip_frame_vectors.size()); ++c) {
    const std::vector<FeatureSegment> segs = SegmentFeatureVectors(c, clip_frame_vectors[c]);
    for (int s = 0; s < static_cast<int>(segs.size()); ++s) {
      int end = s;
      if (Contains(sorted[0], segs[s].vector) && ChainFrom(segs, sorted, 1, s, max_gap_frames, &end))
        hits.push_back({c, segs[s].first_frame, segs[end].last_frame, end - s + 1});
    }
  }
  return hits;
}

}  // namespace mocap
