// apps/relational_input.h — a motion file read as relational features (similarity/relational_features.h),
// for `mocap index` and `mocap templates`: BVH, ASF/AMC and IK outputs (apps/compare_input.h reads them).
#pragma once

#include <filesystem>
#include <string>

#include "similarity/relational_features.h"

namespace mocap::apps {

// An AMC's skeleton when none is given: the ASF whose name is the longest word-boundary prefix of the AMC's
// (core/io/motion_database.h), beside it, then in skeletons/ beside it or beside one of its three nearest
// parent folders, then in `extra`; empty when there is none (the AMC reader then takes the single .asf beside
// it).
std::filesystem::path AmcSkeletonNear(const std::filesystem::path& amc,
                                      const std::filesystem::path& extra = {});

// Throws mocap::Error naming the file for a file it cannot read, a marker take (no joints), or a skeleton that
// lacks a joint the features need.
RelationalFeatures ReadRelationalFeatures(const std::string& path, const std::string& skeleton);

}  // namespace mocap::apps
