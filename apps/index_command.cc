// mocap index build DB --out INDEX: the relational-feature index of a motion database (a folder of BVH,
// ASF/AMC and IK outputs; core/io/motion_database.h) as INDEX/index.bin (similarity/retrieval_index.h) and
// INDEX/report.json. Files that cannot be read (or whose names hold a comma, which hits.csv cannot hold) are
// skipped, named on stderr and listed in the report (exit 0 while one clip is indexed).
//
// mocap index query INDEX --example CLIP [--group upper|lower|mix|all] [--fuzzy IDS] --out DIR: the clips of
// the database that hold the example's sequence of feature vectors (similarity/motion_index.h), as
// DIR/hits.csv with the header file,first_frame,last_frame,cost (file relative to the database folder, frames
// of that file, inclusive) and DIR/report.json. --fuzzy leaves the listed features (ids 1-39) free: each query
// segment allows every vector that agrees with it on the others. An index hit matches exactly, so its cost
// is how much its duration differs from the example's: |ln(hit frames / example frames)|; best first.
// --keyframes F1,F2,... asks instead for the example's feature vectors at those frames, in order, each within
// --max-gap-s of the one before (MotionIndex::QueryKeyframes; consecutive keyframes with the same vector
// count once); --fuzzy applies to them too.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/command.h"
#include "apps/hits_csv.h"
#include "apps/relational_input.h"
#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/motion_database.h"
#include "core/parallel.h"
#include "core/stopwatch.h"
#include "similarity/retrieval_index.h"

namespace mocap::apps {
namespace {
namespace fs = std::filesystem;

struct BuildArgs {
  std::string database, skeletons, out;
  int threads = 0;
};

// An AMC's skeleton as index.bin keeps it: relative to the database folder when inside it, so that the
// index and its database can move together; absolute otherwise.
std::string StoredSkeletonPath(const fs::path& skeleton, const fs::path& database) {
  if (skeleton.empty()) return "";
  const fs::path absolute = fs::absolute(skeleton).lexically_normal();
  const fs::path relative = absolute.lexically_relative(fs::absolute(database).lexically_normal());
  return !relative.empty() && *relative.begin() != ".." ? relative.generic_string() : absolute.string();
}

int RunBuild(const BuildArgs& args) {
  const Stopwatch start;
  const std::vector<MotionDatabaseEntry> entries = ListMotionDatabase(args.database, args.skeletons);
  const int n = static_cast<int>(entries.size());
  std::vector<RelationalFeatures> features(n);
  std::vector<std::string> errors(n);
  const Stopwatch t_features;
  ParallelFor(
      0, n,
      [&](int i) {
        const MotionDatabaseEntry& e = entries[i];
        if (e.relative.find_first_of(",\n\r") != std::string::npos) {
          errors[i] =
              e.path.string() + ": the name holds a comma or a line break, which hits.csv cannot hold";
          return;
        }
        try {
          RequireSkeleton(e);
          features[i] = ReadRelationalFeatures(e.path.string(), e.skeleton.string());
        } catch (const std::exception& ex) {
          errors[i] = ex.what();
        }
      },
      args.threads);
  const double features_s = t_features.ElapsedS();
  std::vector<IndexedClip> clips;
  std::vector<RelationalFeatures> kept;
  nlohmann::json skipped = nlohmann::json::array();
  long long source_frames = 0, feature_frames = 0;
  for (int i = 0; i < n; ++i) {
    if (!errors[i].empty()) {
      skipped.push_back({{"file", entries[i].relative}, {"reason", errors[i]}});
      std::cerr << "mocap index build: skipped " << errors[i] << "\n";
      continue;
    }
    const RelationalFeatures& f = features[i];
    clips.push_back({entries[i].relative, StoredSkeletonPath(entries[i].skeleton, args.database),
                     f.source_frames, f.source_frame_rate_hz, f.NumFrames()});
    source_frames += f.source_frames;
    feature_frames += f.NumFrames();
    kept.push_back(std::move(features[i]));
  }
  if (clips.empty())
    throw Error(args.database, "",
                "no motion could be indexed (" + std::to_string(n) + " motion files found)");
  const Stopwatch t_index;
  const RetrievalIndex index = BuildRetrievalIndex(clips, kept);
  const std::string bytes = EncodeRetrievalIndex(index);
  const double index_s = t_index.ElapsedS();
  fs::create_directories(args.out);
  WriteFileAtomically(fs::path(args.out) / "index.bin", bytes);
  nlohmann::json groups = nlohmann::json::object();
  for (int g = 0; g < kNumIndexGroups; ++g) {
    const MotionIndex& m = index.groups[g];
    groups[IndexGroupName(static_cast<IndexGroup>(g))] = {
        {"features", IndexGroupMembers(static_cast<IndexGroup>(g)).size()},
        {"segments", m.NumSegments()},
        {"distinct_vectors", m.NumDistinctVectors()},
        {"stored_bytes", m.StoredBytes()}};
  }
  const nlohmann::json report = {
      {"database", fs::absolute(args.database).lexically_normal().string()},
      {"motion_files", n},
      {"clips", clips.size()},
      {"skipped", skipped},
      {"source_frames", source_frames},
      {"feature_rate_hz", index.feature_rate_hz},
      {"feature_frames", feature_frames},
      {"index_bytes", bytes.size()},
      {"groups", groups},
      {"timings_s", {{"features", features_s}, {"index", index_s}, {"total", start.ElapsedS()}}}};
  WriteJsonFile((fs::path(args.out) / "report.json").string(), report);
  std::cout << "indexed " << clips.size() << " clips (" << feature_frames << " frames at "
            << index.feature_rate_hz << " Hz; " << skipped.size()
            << " skipped): " << index.group(IndexGroup::kAll).NumSegments() << " segments over all features, "
            << bytes.size() << " bytes, in " << start.ElapsedS() << " s\n";
  return kExitSuccess;
}

struct QueryArgs {
  std::string index, example, skeleton, group = "all", fuzzy, keyframes, out;
  double max_gap_s = 1;
};

// "3,5,17" -> 3, 5, 17; an item that is not one integer in [lo, hi] is a UsageError naming the option and the
// item: "OPTION: 'ITEM' is not WHAT (LO-HI)".
std::vector<int> CommaSeparatedInts(const std::string& list, const std::string& option,
                                    const std::string& what, int lo, int hi) {
  std::vector<int> values;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    int value = 0;
    std::size_t used = 0;
    try {
      value = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || value < lo || value > hi)
      throw UsageError(option + ": '" + item + "' is not " + what + " (" + std::to_string(lo) + "-" +
                       std::to_string(hi) + ")");
    values.push_back(value);
  }
  return values;
}

// "0,120,300" -> the example's feature frames nearest those source frames (UsageError outside the example).
std::vector<int> KeyframeFrames(const std::string& list, const RelationalFeatures& example) {
  std::vector<int> frames;
  for (const int frame :
       CommaSeparatedInts(list, "--keyframes", "a frame of the example", 0, example.source_frames - 1)) {
    const double t = frame / example.source_frame_rate_hz;
    frames.push_back(
        std::min(example.NumFrames() - 1, static_cast<int>(std::lround(t * example.frame_rate_hz))));
  }
  if (frames.empty()) throw UsageError("--keyframes: no frame given");
  return frames;
}

// "3,5,17" -> the mask of those features within the group's packed bits. UsageError for an id outside 1-39
// or not in the group.
std::uint64_t FreeMask(const std::string& ids, IndexGroup group) {
  std::uint64_t mask = 0;
  if (ids.empty()) return mask;
  const std::vector<int> members = IndexGroupMembers(group);
  for (const int id : CommaSeparatedInts(ids, "--fuzzy", "a feature id", 1, kNumRelationalFeatures)) {
    const auto it = std::find(members.begin(), members.end(), id - 1);
    if (it == members.end())
      throw UsageError("--fuzzy: feature " + std::to_string(id) + " is not in the " + IndexGroupName(group) +
                       " group");
    mask |= std::uint64_t{1} << (it - members.begin());
  }
  return mask;
}

int RunQuery(const QueryArgs& args) {
  const Stopwatch start;
  const IndexGroup group = ParseIndexGroup(args.group);
  const fs::path index_path = fs::path(args.index) / "index.bin";
  const Stopwatch t_load;
  const RetrievalIndex index = DecodeRetrievalIndex(ReadFileToString(index_path), index_path.string());
  const double load_s = t_load.ElapsedS();
  const std::uint64_t free = FreeMask(args.fuzzy, group);
  const std::string skeleton = args.skeleton.empty() && LowerCaseExtension(args.example) == ".amc"
                                   ? AmcSkeletonNear(args.example).string()
                                   : args.skeleton;
  const RelationalFeatures example = ReadRelationalFeatures(args.example, skeleton);
  if (example.frame_rate_hz != index.feature_rate_hz)
    throw Error(index_path.string(), "", "features at another rate than the example's");
  std::vector<std::uint64_t> frames;
  for (std::uint64_t bits : example.bits) frames.push_back(IndexGroupBits(bits, group));
  const MotionIndex& m = index.group(group);
  const Stopwatch t_query;
  const std::uint64_t all = IndexGroupMembers(group).size() == 64
                                ? ~std::uint64_t{0}
                                : (std::uint64_t{1} << IndexGroupMembers(group).size()) - 1;
  std::vector<std::vector<std::uint64_t>> sets;
  std::vector<IndexHit> hits;
  if (!args.keyframes.empty()) {
    if (!(args.max_gap_s >= 0)) throw UsageError("--max-gap-s must be >= 0");
    std::uint64_t previous = 0;
    for (int f : KeyframeFrames(args.keyframes, example)) {
      // Consecutive keyframes with the same vector are one: a chain's segments are distinct.
      if (!sets.empty() && (frames[f] & all & ~free) == previous) continue;
      previous = frames[f] & all & ~free;
      sets.emplace_back();
      for (std::uint64_t v : m.distinct_vectors())
        if ((v & all & ~free) == (frames[f] & all & ~free)) sets.back().push_back(v);
    }
    hits = m.QueryKeyframes(sets, static_cast<int>(std::floor(args.max_gap_s * index.feature_rate_hz)));
  } else {
    sets = free ? MaskedQuery(frames, all & ~free, m) : QueryFromFrames(frames);
    hits = m.Query(sets);
  }
  const double query_s = t_query.ElapsedS();
  std::vector<Hit> rows;
  for (const IndexHit& h : hits) {
    const IndexedClip& clip = index.clips[h.clip];
    const double cost = std::abs(std::log(static_cast<double>(h.last_frame - h.first_frame + 1) /
                                          static_cast<double>(example.NumFrames())));
    rows.push_back({clip.file, clip.SourceFrame(h.first_frame, index.feature_rate_hz),
                    clip.SourceFrame(h.last_frame, index.feature_rate_hz), cost});
  }
  fs::create_directories(args.out);
  WriteHitsCsv(fs::path(args.out) / "hits.csv", rows);
  const nlohmann::json report = {
      {"index", args.index},
      {"example", args.example},
      {"group", IndexGroupName(group)},
      {"fuzzy", args.fuzzy},
      {"keyframes", args.keyframes},
      {"example_frames", example.NumFrames()},
      {"query_segments", sets.size()},
      {"database_segments", m.NumSegments()},
      {"hits", rows.size()},
      {"clips_hit", NumFilesHit(rows)},
      {"timings_s", {{"load", load_s}, {"query", query_s}, {"total", start.ElapsedS()}}}};
  WriteJsonFile((fs::path(args.out) / "report.json").string(), report);
  std::cout << rows.size() << " hits for " << sets.size() << " query segments (" << IndexGroupName(group)
            << (free ? ", fuzzy" : "") << ") among " << m.NumSegments() << " segments in " << query_s * 1e3
            << " ms\n";
  return kExitSuccess;
}

}  // namespace

Command IndexCommand() {
  return {
      "index", "Relational-feature index of a motion database: build it, query it with an example clip",
      [](CLI::App& app) {
        app.require_subcommand(1);
        auto build = std::make_shared<BuildArgs>();
        CLI::App* b = app.add_subcommand("build", "Index a folder of motions: INDEX/index.bin, report.json");
        b->add_option("DB", build->database, "Database folder (BVH, ASF/AMC, IK outputs)")->required();
        b->add_option("--skeletons", build->skeletons, "Extra folder of ASF skeletons for the AMC files");
        b->add_option("--threads", build->threads, "Threads (default: all cores)");
        b->add_option("--out", build->out, "Index folder")->required();
        auto query = std::make_shared<QueryArgs>();
        CLI::App* q = app.add_subcommand("query", "Clips holding an example's feature sequence: hits.csv");
        q->add_option("INDEX", query->index, "Index folder (mocap index build)")->required();
        q->add_option("--example", query->example, "The query clip (.bvh, .amc, angles.csv)")->required();
        q->add_option("--skeleton", query->skeleton, "ASF skeleton of an .amc example");
        q->add_option("--group", query->group, "Features: upper, lower, mix or all")->capture_default_str();
        q->add_option("--fuzzy", query->fuzzy, "Feature ids (1-39, comma-separated) the query leaves free");
        q->add_option("--keyframes", query->keyframes,
                      "Keyframe query: frames of the example (comma-separated), in order");
        q->add_option("--max-gap-s", query->max_gap_s, "Keyframe query: most time between keyframes")
            ->capture_default_str();
        q->add_option("--out", query->out, "Output folder")->required();
        return [build, query, b]() { return b->parsed() ? RunBuild(*build) : RunQuery(*query); };
      }};
}

}  // namespace mocap::apps
