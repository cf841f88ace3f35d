// core/io/motion_database.h — a motion database: a folder of motion files, listed with the skeleton each one
// reads with.
//
// Motion files are found recursively, sorted by their path relative to the folder: BVH (.bvh), ASF/AMC
// (.amc), and IK outputs (a folder's angles.csv with root.csv beside it: the pipeline's and `mocap ik`'s).
// .asf files are skeletons, not entries.
//
// An AMC's skeleton is the ASF whose file name (without .asf) is the longest prefix of the AMC's file name
// that ends at a word boundary (the AMC's next character is not a letter or digit): CMU's 16.asf for
// 16_15.amc, HDM05's HDM_bd.asf for HDM_bd_squat1Reps_001_120.amc. It is looked up beside the AMC, then in
// a skeletons/ folder beside the AMC or beside any folder above it up to the database folder, then in the
// extra skeletons folder given; the first place that has a match wins. An AMC without one is listed with an
// empty skeleton and the places searched, for the caller to report.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace mocap {

struct MotionDatabaseEntry {
  std::filesystem::path path;      // The motion file (angles.csv for an IK output).
  std::string relative;            // Relative to the database folder, '/'-separated: the name in hits.
  std::filesystem::path skeleton;  // An AMC's ASF; empty for other files, or when none was found.
  std::string skeleton_searched;   // An AMC without a skeleton: the folders searched, for the message.
};

// Throws mocap::Error when the folder cannot be listed (it does not exist, is not a folder).
std::vector<MotionDatabaseEntry> ListMotionDatabase(const std::filesystem::path& folder,
                                                    const std::filesystem::path& extra_skeletons = {});

// Throws mocap::Error naming the entry's file when it is an AMC without a skeleton (the folders searched).
void RequireSkeleton(const MotionDatabaseEntry& entry);

// The ASF in `folders` (in order) whose name is the longest word-boundary prefix of the AMC's name; empty when
// none matches.
std::filesystem::path FindAmcSkeleton(const std::filesystem::path& amc,
                                      const std::vector<std::filesystem::path>& folders);

}  // namespace mocap
