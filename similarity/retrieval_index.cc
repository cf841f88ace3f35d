#include "similarity/retrieval_index.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.h"
#include "core/io/byte_buffer.h"

namespace mocap {
namespace {

constexpr char kMagic[] = "MOCAPIDX";
constexpr std::uint32_t kVersion = 1;

}  // namespace

const char* IndexGroupName(IndexGroup group) {
  switch (group) {
    case IndexGroup::kUpper:
      return "upper";
    case IndexGroup::kLower:
      return "lower";
    case IndexGroup::kMix:
      return "mix";
    case IndexGroup::kAll:
      return "all";
  }
  return "?";
}

IndexGroup ParseIndexGroup(const std::string& name) {
  for (int g = 0; g < kNumIndexGroups; ++g)
    if (name == IndexGroupName(static_cast<IndexGroup>(g))) return static_cast<IndexGroup>(g);
  throw std::invalid_argument("unknown feature group '" + name + "' (expected upper, lower, mix or all)");
}

std::vector<int> IndexGroupMembers(IndexGroup group) {
  if (group == IndexGroup::kAll) {
    std::vector<int> all(kNumRelationalFeatures);
    for (int i = 0; i < kNumRelationalFeatures; ++i) all[i] = i;
    return all;
  }
  return FeatureGroupMembers(static_cast<FeatureGroup>(static_cast<int>(group)));
}

std::uint64_t IndexGroupBits(std::uint64_t all_bits, IndexGroup group) {
  if (group == IndexGroup::kAll) return all_bits;
  return GroupBits(all_bits, static_cast<FeatureGroup>(static_cast<int>(group)));
}

int IndexedClip::SourceFrame(int feature_frame, double feature_rate_hz) const {
  return FeatureToSourceFrame(feature_frame, feature_rate_hz, source_rate_hz, source_frames);
}

RetrievalIndex BuildRetrievalIndex(std::vector<IndexedClip> clips,
                                   const std::vector<RelationalFeatures>& features) {
  MOCAP_CHECK(clips.size() == features.size(),
              "BuildRetrievalIndex: " << clips.size() << " clips but " << features.size() << " feature sets");
  RetrievalIndex index;
  index.clips = std::move(clips);
  if (!features.empty()) index.feature_rate_hz = features[0].frame_rate_hz;
  for (int g = 0; g < kNumIndexGroups; ++g) {
    std::vector<std::vector<std::uint64_t>> vectors(features.size());
    for (std::size_t c = 0; c < features.size(); ++c) {
      MOCAP_CHECK(features[c].frame_rate_hz == index.feature_rate_hz,
                  "BuildRetrievalIndex: clip " << c << " has features at another rate");
      for (std::uint64_t bits : features[c].bits)
        vectors[c].push_back(IndexGroupBits(bits, static_cast<IndexGroup>(g)));
    }
    index.groups[g] = MotionIndex(vectors);
  }
  return index;
}

std::string EncodeRetrievalIndex(const RetrievalIndex& index) {
  std::string out(kMagic, 8);
  AppendField<std::uint32_t>(out, kVersion);
  AppendField<double>(out, index.feature_rate_hz);
  AppendField<std::uint32_t>(out, static_cast<std::uint32_t>(index.clips.size()));
  for (const IndexedClip& c : index.clips) {
    AppendString(out, c.file);
    AppendString(out, c.skeleton);
    AppendField<std::int32_t>(out, c.source_frames);
    AppendField<double>(out, c.source_rate_hz);
    AppendField<std::int32_t>(out, c.feature_frames);
  }
  for (const MotionIndex& g : index.groups) g.Write(out);
  return out;
}

RetrievalIndex DecodeRetrievalIndex(const std::string& bytes, const std::string& name) {
  std::size_t offset = 0;
  ByteReader r(bytes, offset, name);
  if (bytes.size() < 8 || bytes.compare(0, 8, kMagic) != 0)
    r.Fail("not a mocap index (expected the magic \"MOCAPIDX\")", 0);
  offset = 8;
  const std::size_t version_at = r.offset();
  if (const auto v = r.Take<std::uint32_t>(); v != kVersion)
    r.Fail("version " + std::to_string(v) + ", this build reads version 1", version_at);
  RetrievalIndex index;
  const std::size_t rate_at = r.offset();
  index.feature_rate_hz = r.Take<double>();
  if (!(index.feature_rate_hz > 0) || !std::isfinite(index.feature_rate_hz))
    r.Fail("feature rate not positive", rate_at);
  const auto n = r.Take<std::uint32_t>();
  for (std::uint32_t c = 0; c < n; ++c) {
    const std::size_t at = r.offset();
    IndexedClip clip;
    clip.file = r.TakeString();
    clip.skeleton = r.TakeString();
    clip.source_frames = r.Take<std::int32_t>();
    clip.source_rate_hz = r.Take<double>();
    clip.feature_frames = r.Take<std::int32_t>();
    if (clip.source_frames <= 0 || clip.feature_frames <= 0 || !(clip.source_rate_hz > 0) ||
        !std::isfinite(clip.source_rate_hz))
      r.Fail("clip " + std::to_string(c) + " ('" + clip.file + "'): frame counts or rate not positive", at);
    index.clips.push_back(std::move(clip));
  }
  for (int g = 0; g < kNumIndexGroups; ++g) {
    const std::size_t at = r.offset();
    index.groups[g] = MotionIndex::Read(bytes, offset, name);
    const MotionIndex& m = index.groups[g];
    bool fits = m.NumClips() == static_cast<int>(n);
    for (const FeatureSegment& s : m.segments())
      fits = fits && s.last_frame < index.clips[s.clip].feature_frames;
    if (!fits)
      r.Fail(std::string("the ") + IndexGroupName(static_cast<IndexGroup>(g)) +
                 " index does not fit the clip table",
             at);
  }
  if (r.offset() != bytes.size()) r.Fail("unexpected bytes after the last index", r.offset());
  return index;
}

}  // namespace mocap
