// End-to-end tests of `mocap index build` and `mocap index query` on HDM05 (../shared/data/motion/
// hdm05-cut-11): the index's report, a clip's query that finds itself first, a fuzzy query that finds more of
// its class, and the errors: a skeleton that cannot be found, a damaged index, bad options.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "similarity/retrieval_index.h"
#include "tests/apps/run_mocap.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;
using testing::ReadFile;
using testing::RunMocap;
namespace fs = std::filesystem;

std::vector<std::vector<std::string>> CsvRows(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) {
    rows.emplace_back();
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) rows.back().push_back(f);
  }
  return rows;
}

TEST(IndexCommand, BuildsHdm05AndAnswersExactAndFuzzyQueries) {
  MOCAP_TEST_DATA_PATH(db, "motion/hdm05-cut-11");
  const fs::path dir = testing::ScratchDir("index_command");
  std::string out;
  ASSERT_EQ(RunMocap(dir, "index build '" + db + "' --out idx", &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("indexed 188 clips"));
  const nlohmann::json report = nlohmann::json::parse(ReadFile(dir / "idx/report.json"));
  EXPECT_EQ(report["clips"], 188);
  EXPECT_EQ(report["source_frames"], 44740);  // SOURCE.txt's count.
  EXPECT_TRUE(report["skipped"].empty());
  for (const char* g : {"upper", "lower", "mix", "all"}) EXPECT_GT(report["groups"][g]["segments"], 188) << g;
  // Every clip is an AMC; its skeleton is kept relative to the database folder, as its file is.
  const RetrievalIndex index = DecodeRetrievalIndex(ReadFile(dir / "idx/index.bin"), "index.bin");
  ASSERT_EQ(index.clips.size(), 188u);
  for (const IndexedClip& c : index.clips) {
    EXPECT_EQ(fs::path(c.skeleton).parent_path(), "skeletons") << c.file << ": " << c.skeleton;
    EXPECT_TRUE(fs::exists(fs::path(db) / c.skeleton)) << c.skeleton;
  }

  const std::string clip = "squat1Reps/HDM_bd_squat1Reps_001_120.amc";
  ASSERT_EQ(RunMocap(dir,
                     "index query idx --example '" + db + "/" + clip + "' --skeleton '" + db +
                         "/skeletons/HDM_bd.asf' --group lower --out q",
                     &out),
            0)
      << out;
  const auto rows = CsvRows(dir / "q/hits.csv");
  ASSERT_GE(rows.size(), 2u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"file", "first_frame", "last_frame", "cost"}));
  // The clip itself first: from its first frame, cost 0.
  EXPECT_EQ(rows[1][0], clip);
  EXPECT_EQ(rows[1][1], "0");
  EXPECT_EQ(rows[1][3], "0");
  const nlohmann::json q = nlohmann::json::parse(ReadFile(dir / "q/report.json"));
  EXPECT_EQ(q["hits"], rows.size() - 1);
  EXPECT_EQ(q["group"], "lower");

  // Leaving every lower-body feature free but the knees (20, 21) finds at least as many clips.
  ASSERT_EQ(RunMocap(dir,
                     "index query idx --example '" + db + "/" + clip + "' --skeleton '" + db +
                         "/skeletons/HDM_bd.asf' --group lower --fuzzy 15,16,17,18,19,22,23,24,25,26 --out f",
                     &out),
            0)
      << out;
  const nlohmann::json f = nlohmann::json::parse(ReadFile(dir / "f/report.json"));
  EXPECT_GE(f["clips_hit"], q["clips_hit"]);
  EXPECT_LE(f["query_segments"], q["query_segments"]);

  // A keyframe query: the example's vectors at three of its frames, in order, within 1 s of each other.
  ASSERT_EQ(RunMocap(dir,
                     "index query idx --example '" + db + "/" + clip + "' --skeleton '" + db +
                         "/skeletons/HDM_bd.asf' --group lower --keyframes 0,60,120 --out k",
                     &out),
            0)
      << out;
  const auto keyframe_rows = CsvRows(dir / "k/hits.csv");
  bool self = false;
  for (const auto& row : keyframe_rows) self = self || (row[0] == clip && row[1] == "0");
  EXPECT_TRUE(self) << "the example's own keyframes are a chain within it";
  EXPECT_EQ(
      RunMocap(dir, "index query idx --example '" + db + "/" + clip + "' --keyframes 0,99999 --out x", &out),
      2);
  EXPECT_THAT(out, HasSubstr("'99999' is not a frame of the example"));

  // Bad options: exit 2 naming them.
  EXPECT_EQ(
      RunMocap(dir, "index query idx --example '" + db + "/" + clip + "' --fuzzy 3 --group lower --out x",
               &out),
      2);
  EXPECT_THAT(out, HasSubstr("feature 3 is not in the lower group"));
  EXPECT_EQ(RunMocap(dir, "index query idx --example '" + db + "/" + clip + "' --group hands --out x", &out),
            2);
  EXPECT_THAT(out, HasSubstr("unknown feature group 'hands'"));

  // A damaged index: exit 1 naming the file and the byte.
  fs::create_directories(dir / "bad");
  const std::string bytes = ReadFile(dir / "idx/index.bin");
  std::ofstream(dir / "bad/index.bin", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_EQ(RunMocap(dir, "index query bad --example '" + db + "/" + clip + "' --out x", &out), 1);
  EXPECT_THAT(out, HasSubstr("bad/index.bin: byte "));
}

TEST(IndexCommand, SkipsAndReportsAnAmcWithoutItsSkeleton) {
  MOCAP_TEST_DATA_PATH(db, "motion/hdm05-cut-11");
  const fs::path dir = testing::ScratchDir("index_command_skeleton");
  fs::create_directories(dir / "db/a");
  fs::copy_file(fs::path(db) / "squat1Reps/HDM_bd_squat1Reps_001_120.amc",
                dir / "db/a/HDM_bd_squat_1_120.amc");
  fs::copy_file(fs::path(db) / "squat1Reps/HDM_bk_squat1Reps_024_120.amc",
                dir / "db/a/HDM_bk_squat_2_120.amc");
  fs::copy_file(fs::path(db) / "skeletons/HDM_bd.asf", dir / "db/a/HDM_bd.asf");
  std::string out;
  ASSERT_EQ(RunMocap(dir, "index build db --out idx", &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("skipped"));
  EXPECT_THAT(out, HasSubstr("HDM_bk_squat_2_120.amc: no ASF skeleton"));
  const nlohmann::json report = nlohmann::json::parse(ReadFile(dir / "idx/report.json"));
  EXPECT_EQ(report["clips"], 1);
  ASSERT_EQ(report["skipped"].size(), 1u);
  EXPECT_EQ(report["skipped"][0]["file"], "a/HDM_bk_squat_2_120.amc");
  // With the skeletons folder given, both are indexed.
  ASSERT_EQ(RunMocap(dir, "index build db --skeletons '" + db + "/skeletons' --out idx2", &out), 0) << out;
  EXPECT_EQ(nlohmann::json::parse(ReadFile(dir / "idx2/report.json"))["clips"], 2);
  // Nothing indexable: exit 1.
  fs::create_directories(dir / "empty");
  EXPECT_EQ(RunMocap(dir, "index build empty --out idx3", &out), 1);
  EXPECT_THAT(out, HasSubstr("no motion could be indexed"));
}

}  // namespace
}  // namespace mocap
