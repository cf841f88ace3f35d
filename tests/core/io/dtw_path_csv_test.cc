#include "core/io/dtw_path_csv.h"

#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/core/io/format_test_util.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;

std::string WritePath(const std::string& text) {
  const std::string path = (testing::ScratchDir("path") / "path.csv").string();
  std::ofstream(path) << text;
  return path;
}

TEST(DtwPathCsv, ReadsTheCellsInOrder) {
  const std::vector<std::pair<int, int>> cells =
      ReadDtwPathCsv(WritePath("a_frame,b_frame\n0,3\n1,3\n2,4\n2,5\n"));
  EXPECT_EQ(cells, (std::vector<std::pair<int, int>>{{0, 3}, {1, 3}, {2, 4}, {2, 5}}));
}

TEST(DtwPathCsv, RejectsACellThatGoesBackOrRepeats) {
  const std::string back = WritePath("a_frame,b_frame\n0,0\n1,1\n2,0\n");
  EXPECT_THAT(testing::ExpectFileError([&] { ReadDtwPathCsv(back); }, back, "line 4"),
              HasSubstr("cell (2, 0) after (1, 1)"));
  const std::string repeat = WritePath("a_frame,b_frame\n0,0\n0,0\n");
  testing::ExpectFileError([&] { ReadDtwPathCsv(repeat); }, repeat, "line 3");
}

TEST(DtwPathCsv, RejectsNegativeFramesAndAPathWithoutCells) {
  const std::string negative = WritePath("a_frame,b_frame\n-1,0\n");
  EXPECT_THAT(testing::ExpectFileError([&] { ReadDtwPathCsv(negative); }, negative, "line 2"),
              HasSubstr("negative frame -1"));
  const std::string empty = WritePath("a_frame,b_frame\n");
  EXPECT_THAT(testing::ExpectFileError([&] { ReadDtwPathCsv(empty); }, empty, ""), HasSubstr("no cells"));
  const std::string no_column = WritePath("a,b\n0,0\n");
  testing::ExpectFileError([&] { ReadDtwPathCsv(no_column); }, no_column, "a_frame");
}

}  // namespace
}  // namespace mocap
