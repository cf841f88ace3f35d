// End-to-end tests of `mocap compare`, `mocap selfsim` and `mocap bench similarity`: the built binary run on
// small BVH files written into the test's scratch folder (and on one real take when the data is present).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "tests/apps/run_mocap.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;
using testing::ReadFile;
using testing::RunMocap;

namespace fs = std::filesystem;

// d^q of a frame with itself is 1 - sum_j w_j |<q, q>|, d^p a difference of sums of squares: both zero up to
// the rounding of unit quaternion dot products and sums over a few joints (about 1e-16 per cell), so a
// self-comparison of a few hundred cells totals far below this.
constexpr double kMaxSelfCost = 1e-9;

// A small BVH: Hips (6 channels) with Spine -> Head and a leg. Frame f's angles grow with f, so every frame's
// pose differs from every other frame's; `repeat` writes each pose that many times (a slowed-down copy).
// `head` names the head joint (another name makes another skeleton).
std::string SmallBvh(int frames, int repeat = 1, const std::string& head = "Head") {
  std::ostringstream out;
  out << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n"
         "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
         "  JOINT Spine\n  {\n    OFFSET 0 5 0\n    CHANNELS 3 Zrotation Yrotation Xrotation\n"
         "    JOINT "
      << head
      << "\n    {\n      OFFSET 0 5 0\n      CHANNELS 3 Zrotation Yrotation Xrotation\n"
         "      End Site\n      {\n        OFFSET 0 2 0\n      }\n    }\n  }\n"
         "  JOINT LeftLeg\n  {\n    OFFSET 1 -8 0\n    CHANNELS 3 Zrotation Yrotation Xrotation\n"
         "    End Site\n    {\n      OFFSET 0 -8 0\n    }\n  }\n}\n"
         "MOTION\nFrames: "
      << frames * repeat << "\nFrame Time: 0.0333333\n";
  for (int f = 0; f < frames; ++f) {
    for (int r = 0; r < repeat; ++r) {
      out << 0.2 * f << " 17 " << -0.1 * f << " " << 2.0 * f << " " << 5.0 * f << " 0 "  // Hips.
          << 4.0 * f << " " << 1.5 * f << " " << -3.0 * f << " "                         // Spine.
          << -2.5 * f << " 0 " << 3.5 * f << " "                                         // Head.
          << 0 << " " << 2.0 * f << " " << 6.0 * f << "\n";                              // LeftLeg.
    }
  }
  return out.str();
}

fs::path WriteText(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path path = dir / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::vector<std::pair<int, int>> ReadPath(const fs::path& path_csv) {
  std::ifstream in(path_csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "a_frame,b_frame");
  std::vector<std::pair<int, int>> path;
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    path.emplace_back(std::stoi(line.substr(0, comma)), std::stoi(line.substr(comma + 1)));
  }
  return path;
}

std::string Quote(const fs::path& path) { return "'" + path.string() + "'"; }

TEST(SimilarityCommands, CompareWithItselfCostsNothingAlongTheDiagonal) {
  const fs::path dir = testing::ScratchDir("in");
  const fs::path a = WriteText(dir, "a.bvh", SmallBvh(20));
  for (const std::string measure : {"quat", "points"}) {
    const fs::path out = testing::ScratchDir("out_" + measure);
    std::string output;
    ASSERT_EQ(RunMocap("compare " + Quote(a) + " " + Quote(a) + " --cost " + measure + " --out " + Quote(out),
                       &output),
              0)
        << output;
    const nlohmann::json report = nlohmann::json::parse(ReadFile(out / "report.json"));
    EXPECT_EQ(report["mode"], "dtw");
    EXPECT_EQ(report["a_frames"], 20);
    EXPECT_EQ(report["path_length"], 20);
    EXPECT_LE(std::abs(report["total_cost"].get<double>()), kMaxSelfCost) << measure;
    const auto path = ReadPath(out / "path.csv");
    ASSERT_EQ(path.size(), 20u);
    for (int k = 0; k < 20; ++k) EXPECT_EQ(path[k], std::make_pair(k, k)) << measure;
    EXPECT_EQ(ReadFile(out / "cost.png").substr(1, 3), "PNG");
  }
}

TEST(SimilarityCommands, CompareMatchesEachFrameToItsCopiesInASlowedDownTake) {
  // B shows each of A's poses twice: the path must pair frame a only with B's frames 2a and 2a + 1, at no
  // cost, and the warped B written with --warp has A's length.
  const fs::path dir = testing::ScratchDir("in");
  const fs::path a = WriteText(dir, "a.bvh", SmallBvh(15)), b = WriteText(dir, "b.bvh", SmallBvh(15, 2));
  const fs::path out = testing::ScratchDir("out");
  std::string output;
  ASSERT_EQ(RunMocap("compare " + Quote(a) + " " + Quote(b) + " --warp --out " + Quote(out), &output), 0)
      << output;
  const nlohmann::json report = nlohmann::json::parse(ReadFile(out / "report.json"));
  EXPECT_EQ(report["b_frames"], 30);
  EXPECT_LE(std::abs(report["total_cost"].get<double>()), kMaxSelfCost);
  const auto path = ReadPath(out / "path.csv");
  EXPECT_EQ(path.size(), 30u);
  for (const auto& [fa, fb] : path) EXPECT_EQ(fb / 2, fa) << fa << "," << fb;
  EXPECT_NE(ReadFile(out / "warped.bvh").find("Frames: 15"), std::string::npos);
}

// The linear-memory strategy (the default: one pass when the budget allows, divided when it does not) finds
// the full matrix's path; report.json says which ran and why.
TEST(SimilarityCommands, CompareInLinearMemoryFindsTheFullMatrixPath) {
  const fs::path dir = testing::ScratchDir("in");
  const fs::path a = WriteText(dir, "a.bvh", SmallBvh(3000)), b = WriteText(dir, "b.bvh", SmallBvh(1500, 2));
  const fs::path full = testing::ScratchDir("full"), linear = testing::ScratchDir("linear"),
                 budget = testing::ScratchDir("budget");
  std::string output;
  const std::string ab = "compare " + Quote(a) + " " + Quote(b) + " --cost points";
  ASSERT_EQ(RunMocap(ab + " --strategy full --out " + Quote(full), &output), 0) << output;
  ASSERT_EQ(RunMocap(ab + " --out " + Quote(linear), &output), 0) << output;
  // 3000 x 3000 cells: 72 MB as a matrix. The linear path needs about 11.1 MiB (three 128-row chunks of
  // costs, the features), so a 12 MiB budget leaves too little for the 2.2 MiB of directions of one pass: it
  // divides.
  ASSERT_EQ(RunMocap(ab + " --max-memory 12M --out " + Quote(budget), &output), 0) << output;
  const nlohmann::json rf = nlohmann::json::parse(ReadFile(full / "report.json"));
  const nlohmann::json rl = nlohmann::json::parse(ReadFile(linear / "report.json"));
  const nlohmann::json rb = nlohmann::json::parse(ReadFile(budget / "report.json"));
  EXPECT_EQ(rf["strategy"]["name"], "full");
  EXPECT_EQ(rl["strategy"]["name"], "linear");
  EXPECT_EQ(rb["strategy"]["name"], "linear") << rb["strategy"].dump();
  EXPECT_EQ(rl["strategy"]["max_depth"], 0);
  EXPECT_GT(rb["strategy"]["max_depth"].get<int>(), 0) << rb["strategy"].dump();
  EXPECT_THAT(rb["strategy"]["reason"].get<std::string>(), HasSubstr("levels deep"));
  EXPECT_EQ(ReadPath(linear / "path.csv"), ReadPath(full / "path.csv"));
  EXPECT_EQ(ReadPath(budget / "path.csv"), ReadPath(full / "path.csv"));
  EXPECT_NEAR(rl["total_cost"].get<double>(), rf["total_cost"].get<double>(),
              1e-9 * rf["total_cost"].get<double>());
  // d^p's window sums start at each block's first row: blocks of another height round differently.
  constexpr double kBlockRounding = 1e-12;
  EXPECT_NEAR(rl["cost_min"].get<double>(), rf["cost_min"].get<double>(), kBlockRounding);
  EXPECT_NEAR(rl["cost_max"].get<double>(), rf["cost_max"].get<double>(),
              kBlockRounding * rf["cost_max"].get<double>());
  for (const char* stage : {"read", "cost_matrix", "dtw", "figure", "write", "total"})
    EXPECT_TRUE(rb["timings_s"].contains(stage)) << stage;
}

// A budget that not even the linear-memory path fits, or a full matrix forced over the budget: exit 1 with
// the sizes and the option that helps, never an allocation failure.
TEST(SimilarityCommands, CompareOverTheMemoryBudgetSaysWhatItNeeds) {
  const fs::path dir = testing::ScratchDir("in");
  const fs::path a = WriteText(dir, "a.bvh", SmallBvh(3000)), b = WriteText(dir, "b.bvh", SmallBvh(3000));
  std::string output;
  const std::string ab =
      "compare " + Quote(a) + " " + Quote(b) + " --out " + Quote(testing::ScratchDir("out"));
  EXPECT_EQ(RunMocap(ab + " --strategy full --max-memory 16M", &output), 1) << output;
  EXPECT_THAT(output, HasSubstr("3000 x 3000 cost matrix needs"));
  EXPECT_THAT(output, HasSubstr("raise --max-memory"));
  EXPECT_EQ(RunMocap(ab + " --subsequence --max-memory 16M", &output), 1) << output;
  EXPECT_THAT(output, HasSubstr("--subsequence needs the whole matrix"));
  EXPECT_EQ(RunMocap(ab + " --max-memory 1M", &output), 1) << output;
  EXPECT_THAT(output, HasSubstr("even in linear memory"));
  EXPECT_EQ(RunMocap(ab + " --max-memory lots", &output), 2) << output;
  EXPECT_THAT(output, HasSubstr("--max-memory"));
}

// --multiscale with --check-exact reports the deviation from the exact path (none on this easy pair).
TEST(SimilarityCommands, CompareMultiscaleReportsItsDeviationFromTheExactPath) {
  const fs::path dir = testing::ScratchDir("in");
  const fs::path a = WriteText(dir, "a.bvh", SmallBvh(600)), b = WriteText(dir, "b.bvh", SmallBvh(600, 2));
  const fs::path out = testing::ScratchDir("out");
  std::string output;
  ASSERT_EQ(
      RunMocap("compare " + Quote(a) + " " + Quote(b) + " --multiscale --check-exact --out " + Quote(out),
               &output),
      0)
      << output;
  const nlohmann::json r = nlohmann::json::parse(ReadFile(out / "report.json"));
  EXPECT_EQ(r["strategy"]["name"], "multiscale");
  EXPECT_GT(r["strategy"]["levels"].get<int>(), 1);
  ASSERT_TRUE(r["strategy"].contains("exact")) << r["strategy"].dump();
  EXPECT_GE(r["strategy"]["exact"]["cost_excess_rel"].get<double>(), -1e-12);
  EXPECT_LE(r["strategy"]["exact"]["mean_abs_frames"].get<double>(), 0.5);
  EXPECT_EQ(RunMocap("compare " + Quote(a) + " " + Quote(b) + " --check-exact --out " + Quote(out), &output),
            2);
}

TEST(SimilarityCommands, CompareOfDifferentSkeletonsFailsListingTheMismatch) {
  const fs::path dir = testing::ScratchDir("in");
  const fs::path a = WriteText(dir, "a.bvh", SmallBvh(10)),
                 b = WriteText(dir, "b.bvh", SmallBvh(10, 1, "Neck"));
  std::string output;
  EXPECT_EQ(RunMocap("compare " + Quote(a) + " " + Quote(b) + " --out " + Quote(testing::ScratchDir("out")),
                     &output),
            1);
  EXPECT_NE(output.find("different skeletons"), std::string::npos) << output;
  EXPECT_NE(output.find("only in A: 'Head'"), std::string::npos) << output;
  EXPECT_NE(output.find("only in B: 'Neck'"), std::string::npos) << output;
  EXPECT_NE(output.find("--joint-map"), std::string::npos) << output;
}

TEST(SimilarityCommands, CompareWithABandTooNarrowNamesTheSmallestRadius) {
  // 10 x 40 frames: the band's centre line climbs 39/9 = 4.3 columns per row, so radius 0 cannot connect
  // consecutive rows; radius 2 (the rule of dtw.h: rows must touch) can.
  const fs::path dir = testing::ScratchDir("in");
  const fs::path a = WriteText(dir, "a.bvh", SmallBvh(10)), b = WriteText(dir, "b.bvh", SmallBvh(10, 4));
  std::string output;
  EXPECT_EQ(RunMocap("compare " + Quote(a) + " " + Quote(b) + " --band 0 --out " +
                         Quote(testing::ScratchDir("out")),
                     &output),
            2);
  EXPECT_NE(output.find("Sakoe-Chiba band of radius 0 cannot connect"), std::string::npos) << output;
  EXPECT_NE(output.find("the smallest radius that does is 2"), std::string::npos) << output;
  EXPECT_EQ(RunMocap("compare " + Quote(a) + " " + Quote(b) + " --band 2 --out " +
                         Quote(testing::ScratchDir("out2")),
                     &output),
            0)
      << output;
}

TEST(SimilarityCommands, SelfsimWritesItsImageMatrixAndReport) {
  const fs::path dir = testing::ScratchDir("in");
  const fs::path a = WriteText(dir, "a.bvh", SmallBvh(12));
  const fs::path out = testing::ScratchDir("out");
  std::string output;
  ASSERT_EQ(RunMocap("selfsim " + Quote(a) + " --out " + Quote(out), &output), 0) << output;
  EXPECT_EQ(ReadFile(out / "selfsim.png").substr(1, 3), "PNG");
  const nlohmann::json report = nlohmann::json::parse(ReadFile(out / "report.json"));
  EXPECT_EQ(report["frames"], 12);
  EXPECT_EQ(report["binary"], "selfsim.bin");
  // selfsim.bin: "MOCAPMAT", uint32 version 1, rows, cols, type 1 (float64), then rows*cols doubles.
  const std::string bin = ReadFile(out / "selfsim.bin");
  ASSERT_EQ(bin.size(), 8 + 4 * 4 + 8 * 12 * 12u);
  EXPECT_EQ(bin.substr(0, 8), "MOCAPMAT");
  auto u32 = [&](int k) {
    std::uint32_t v;
    std::memcpy(&v, bin.data() + 8 + 4 * k, 4);
    return v;
  };
  EXPECT_EQ(u32(0), 1u);
  EXPECT_EQ(u32(1), 12u);
  EXPECT_EQ(u32(2), 12u);
  EXPECT_EQ(u32(3), 1u);
  auto at = [&](int i, int j) {
    double v;
    std::memcpy(&v, bin.data() + 24 + 8 * (12 * i + j), 8);
    return v;
  };
  for (int i = 0; i < 12; ++i) {
    EXPECT_LE(std::abs(at(i, i)), kMaxSelfCost);
    for (int j = 0; j < 12; ++j) EXPECT_EQ(at(i, j), at(j, i));
    if (i > 0) {
      EXPECT_GT(at(i, 0), at(i - 1, 0));  // The poses drift away from frame 0.
    }
  }
  EXPECT_DOUBLE_EQ(report["cost_max"].get<double>(), at(11, 0));
}

// Over the budget, selfsim pools its figure from blocks of rows and writes no selfsim.bin, saying why; the
// figure's extremes equal the full matrix's.
TEST(SimilarityCommands, SelfsimOverTheBudgetStreamsItsFigureWithoutTheMatrix) {
  const fs::path dir = testing::ScratchDir("in");
  const fs::path a = WriteText(dir, "a.bvh", SmallBvh(700));
  const fs::path full = testing::ScratchDir("full"), streamed = testing::ScratchDir("streamed");
  std::string output;
  ASSERT_EQ(RunMocap("selfsim " + Quote(a) + " --out " + Quote(full), &output), 0) << output;
  // 700 x 700 cells: 7.8 MB for the matrix and its file, over 2 MiB.
  ASSERT_EQ(RunMocap("selfsim " + Quote(a) + " --max-memory 2M --out " + Quote(streamed), &output), 0)
      << output;
  const nlohmann::json rf = nlohmann::json::parse(ReadFile(full / "report.json"));
  const nlohmann::json rs = nlohmann::json::parse(ReadFile(streamed / "report.json"));
  EXPECT_EQ(rf["strategy"]["name"], "full");
  EXPECT_EQ(rs["strategy"]["name"], "streamed");
  EXPECT_THAT(rs["strategy"]["reason"].get<std::string>(), HasSubstr("selfsim.bin not written"));
  EXPECT_TRUE(rs["binary"].is_null());
  EXPECT_FALSE(fs::exists(streamed / "selfsim.bin"));
  EXPECT_EQ(ReadFile(streamed / "selfsim.png").substr(1, 3), "PNG");
  EXPECT_NEAR(rs["cost_max"].get<double>(), rf["cost_max"].get<double>(),
              1e-12 * rf["cost_max"].get<double>());
  EXPECT_NEAR(rs["cost_min"].get<double>(), rf["cost_min"].get<double>(), 1e-12);
}

TEST(SimilarityCommands, BenchQuickJsonHasTheDocumentedKeys) {
  std::string output;
  ASSERT_EQ(RunMocap("bench similarity --json --quick", &output), 0) << output;
  const nlohmann::json bench = nlohmann::json::parse(output);
  ASSERT_TRUE(bench.contains("machine"));
  EXPECT_GE(bench["machine"]["hardware_threads"].get<int>(), 1);
  ASSERT_TRUE(bench.contains("similarity"));
  const nlohmann::json& figures = bench["similarity"];
  ASSERT_GE(figures.size(), 10u);
  int with_reference = 0;
  for (const nlohmann::json& f : figures) {
    for (const char* key : {"name", "seconds", "work", "unit", "rate_per_s", "note"})
      EXPECT_TRUE(f.contains(key)) << key << " missing in " << f.dump();
    EXPECT_GT(f["seconds"].get<double>(), 0) << f.dump();
    if (f.contains("reference")) {
      ++with_reference;
      EXPECT_GT(f["ratio"].get<double>(), 0) << f.dump();
      EXPECT_GT(f["reference_seconds"].get<double>(), 0) << f.dump();
    }
    // The fast DTW kernels are checked against the plain loops in the same run.
    if (f["name"].get<std::string>().rfind("DTW full path", 0) == 0) {
      EXPECT_NE(f["note"].get<std::string>().find("ame path"), std::string::npos) << f.dump();
      EXPECT_EQ(f["note"].get<std::string>().find("NO"), std::string::npos) << f.dump();
    }
  }
  EXPECT_GE(with_reference, 8);
}

TEST(SimilarityCommands, CompareARealTakeWithItself) {
  MOCAP_TEST_DATA_PATH(take, "motion/cmu-131-bvh/131_03.bvh");
  const fs::path out = testing::ScratchDir("out");
  std::string output;
  ASSERT_EQ(
      RunMocap("compare " + Quote(take) + " " + Quote(take) + " --band 20 --out " + Quote(out), &output), 0)
      << output;
  const nlohmann::json report = nlohmann::json::parse(ReadFile(out / "report.json"));
  EXPECT_EQ(report["a_frames"], 1102);
  // 1102 cells of d^q over 30 joints, each zero up to rounding (see kMaxSelfCost): far below 1e-9.
  EXPECT_LE(std::abs(report["total_cost"].get<double>()), kMaxSelfCost);
  const auto path = ReadPath(out / "path.csv");
  ASSERT_EQ(path.size(), 1102u);
  for (int k = 0; k < 1102; ++k) ASSERT_EQ(path[k], std::make_pair(k, k));
}

}  // namespace
}  // namespace mocap
