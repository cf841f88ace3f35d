// End-to-end tests of `mocap templates learn` and `mocap templates search` on HDM05: a squat template learned
// from two actors finds the third actor's squats first, the files' contracts, and the errors.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/run_mocap.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;
using testing::ReadFile;
using testing::RunMocap;
namespace fs = std::filesystem;

TEST(TemplatesCommand, ASquatTemplateFindsTheThirdActorsSquatsFirst) {
  MOCAP_TEST_DATA_PATH(db, "motion/hdm05-cut-11");
  const fs::path dir = testing::ScratchDir("templates_command");
  std::string clips;
  for (const auto& e : fs::directory_iterator(fs::path(db) / "squat1Reps")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("HDM_bd_", 0) == 0 || name.rfind("HDM_bk_", 0) == 0)
      clips += " '" + e.path().string() + "'";
  }
  std::string out;
  ASSERT_EQ(RunMocap(dir, "templates learn" + clips + " --out squat", &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("template 'squat' from 24 examples"));
  const nlohmann::json t = nlohmann::json::parse(ReadFile(dir / "squat/template.json"));
  EXPECT_EQ(t["format"], "mocap-template/1");
  EXPECT_EQ(t["features"].size(), 39u);
  EXPECT_EQ(t["values"].size(), t["weights"].size());

  // Search the third actor's clips only: a database folder of links to them.
  fs::create_directories(dir / "dg");
  fs::create_directories(dir / "dg/skeletons");
  fs::create_symlink(fs::path(db) / "skeletons/HDM_dg.asf", dir / "dg/skeletons/HDM_dg.asf");
  int dg_squats = 0;
  for (const auto& cls : fs::directory_iterator(db)) {
    if (!cls.is_directory() || cls.path().filename() == "skeletons") continue;
    for (const auto& e : fs::directory_iterator(cls.path()))
      if (e.path().filename().string().rfind("HDM_dg_", 0) == 0) {
        fs::create_symlink(e.path(), dir / "dg" / e.path().filename());
        dg_squats += cls.path().filename() == "squat1Reps";
      }
  }
  ASSERT_EQ(RunMocap(dir, "templates search squat dg --out hits", &out), 0) << out;
  std::istringstream csv(ReadFile(dir / "hits/hits.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "file,first_frame,last_frame,cost");
  // The best hits are squats: among the first dg_squats distinct clips hit, most are squats (the template
  // test in tests/similarity measures precision and recall; here the command's ranking is checked).
  std::vector<std::string> seen;
  int squats = 0;
  while (std::getline(csv, line) && static_cast<int>(seen.size()) < dg_squats) {
    const std::string file = line.substr(0, line.find(','));
    if (std::find(seen.begin(), seen.end(), file) != seen.end()) continue;
    seen.push_back(file);
    squats += file.find("squat1Reps") != std::string::npos;
  }
  EXPECT_EQ(dg_squats, 12);
  EXPECT_GE(squats, dg_squats - 1) << "of the first " << dg_squats << " clips hit";
  const nlohmann::json report = nlohmann::json::parse(ReadFile(dir / "hits/report.json"));
  EXPECT_EQ(report["clips_searched"], 61);  // SOURCE.txt: actor dg has 61 clips.

  // Errors: a template file that is not one (exit 1 naming it), a bad option value (exit 2).
  fs::create_directories(dir / "bad");
  std::ofstream(dir / "bad/template.json") << "{\"format\": \"mocap-model/1\"}";
  EXPECT_EQ(RunMocap(dir, "templates search bad dg --out x", &out), 1);
  EXPECT_THAT(out, HasSubstr("bad/template.json:format: expected \"mocap-template/1\""));
  EXPECT_EQ(RunMocap(dir, "templates learn" + clips + " --iterations 0 --out y", &out), 2);
  EXPECT_THAT(out, HasSubstr("iterations must be >= 1"));
}

}  // namespace
}  // namespace mocap
