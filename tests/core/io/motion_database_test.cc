// Motion databases: which files are entries, and which ASF each AMC reads with (longest word-boundary prefix,
// beside it, then skeletons/ beside or above it, then the extra folder).
#include "core/io/motion_database.h"

#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {
namespace fs = std::filesystem;

void Touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "x\n";
}

TEST(MotionDatabase, ListsMotionsAndFindsEachAmcSkeleton) {
  const fs::path db = testing::ScratchDir("motion_database") / "db";
  Touch(db / "cmu/16.asf");
  Touch(db / "cmu/1.asf");     // A shorter prefix: 16 is longer.
  Touch(db / "cmu/16_1.asf");  // Not a word-boundary prefix of 16_15.
  Touch(db / "cmu/16_15.amc");
  Touch(db / "skeletons/HDM_bd.asf");
  Touch(db / "skeletons/HDM.asf");
  Touch(db / "hdm/squat/HDM_bd_squat1Reps_001_120.amc");  // skeletons/ two levels up.
  Touch(db / "hdm/squat/HDM_xx_squat1Reps_002_120.amc");  // HDM.asf: HDM_ is a boundary.
  Touch(db / "other/zz_01.amc");                          // Only in the extra folder.
  Touch(db / "other/walk.bvh");
  Touch(db / "ik/walk/angles.csv");
  Touch(db / "ik/walk/root.csv");
  Touch(db / "ik/lonely/angles.csv");  // No root.csv: not an IK output.
  Touch(db / "notes.txt");
  const fs::path extra = testing::ScratchDir("motion_database_extra");
  Touch(extra / "zz.asf");

  const std::vector<MotionDatabaseEntry> with_extra = ListMotionDatabase(db, extra);
  std::vector<std::string> names;
  for (const auto& e : with_extra) names.push_back(e.relative);
  EXPECT_EQ(names, (std::vector<std::string>{"cmu/16_15.amc", "hdm/squat/HDM_bd_squat1Reps_001_120.amc",
                                             "hdm/squat/HDM_xx_squat1Reps_002_120.amc", "ik/walk/angles.csv",
                                             "other/walk.bvh", "other/zz_01.amc"}));
  EXPECT_EQ(with_extra[0].skeleton.filename(), "16.asf");
  EXPECT_EQ(with_extra[1].skeleton, db / "skeletons/HDM_bd.asf");
  EXPECT_EQ(with_extra[2].skeleton.filename(), "HDM.asf");
  EXPECT_TRUE(with_extra[3].skeleton.empty());
  EXPECT_EQ(with_extra[5].skeleton, extra / "zz.asf");

  const std::vector<MotionDatabaseEntry> without = ListMotionDatabase(db);
  EXPECT_TRUE(without[5].skeleton.empty());
  EXPECT_NE(without[5].skeleton_searched.find("skeletons"), std::string::npos)
      << without[5].skeleton_searched;
}

TEST(MotionDatabase, ANonFolderIsAnError) {
  const fs::path file = testing::ScratchDir("motion_database_file") / "x.bvh";
  Touch(file);
  EXPECT_THROW(ListMotionDatabase(file), Error);
  EXPECT_THROW(ListMotionDatabase(file.parent_path() / "missing"), Error);
}

}  // namespace
}  // namespace mocap
