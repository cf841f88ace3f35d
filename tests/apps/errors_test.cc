// The three classes of error through the binary (guide, sections 5 and 6): bad content of an input file
// exits 1 naming the file and the place, a bad command-line value exits 2, a broken invariant is an "internal
// error" (exit 1) and the only message with the checked expression. The last one cannot be caused from
// outside, so its mapping is tested through ExitStatusFor, the function main() uses.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include "apps/exit_status.h"
#include "core/error.h"
#include "tests/apps/run_mocap.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using testing::ReadFile;
using testing::RunMocap;

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Only an internal error shows where in the source it was checked.
void ExpectNoSourceLine(const std::string& output) {
  EXPECT_THAT(output, Not(HasSubstr("check '")));
  EXPECT_THAT(output, Not(HasSubstr(".cc:")));
}

TEST(Errors, RigWithAnOverflowingNumberExitsOneNamingFileAndLine) {
  const fs::path dir = testing::ScratchDir("rig");
  WriteText(dir / "rig.json",
            "{\"format\": \"mocap-rig/1\", \"units\": \"m\", \"up_axis\": \"y\", \"cameras\": [\n"
            "  {\"name\": \"cam01\", \"image_size_px\": [1920, 1080], \"model\": \"opencv\",\n"
            "   \"fx_px\": 1e400, \"fy_px\": 1400, \"cx_px\": 960, \"cy_px\": 540}]}\n");
  std::string output;
  EXPECT_EQ(RunMocap(dir, "info rig.json", &output), 1) << output;
  EXPECT_THAT(output, HasSubstr("error: rig.json:line 3, column 13: invalid JSON: number overflow"))
      << output;
  EXPECT_THAT(output, Not(HasSubstr("json.exception")));
  ExpectNoSourceLine(output);
}

TEST(Errors, ScenarioWithAnUnknownJointExitsOneNamingFileAndPath) {
  const fs::path dir = testing::ScratchDir("scenario");
  WriteText(dir / "bad_rom.json",
            R"({"format": "mocap-scenario/1", "rig": {"num_cameras": 2},
                "wand": {"enabled": false}, "lframe": {"enabled": false},
                "takes": [{"name": "static", "motion": {"type": "static", "duration_s": 0.1}},
                          {"name": "rom", "motion": {"type": "rom", "joints": ["l_knee", "l_kneee"]}}]})");
  std::string output;
  EXPECT_EQ(RunMocap(dir, "simulate --scenario bad_rom.json --out out", &output), 1) << output;
  EXPECT_THAT(output,
              HasSubstr("error: bad_rom.json:takes[1].motion: range of motion: unknown joint 'l_kneee'"))
      << output;
  ExpectNoSourceLine(output);
}

TEST(Errors, ScenarioWithAWrappingIntegerExitsOne) {
  const fs::path dir = testing::ScratchDir("scenario-int");
  WriteText(dir / "big.json", R"({"format": "mocap-scenario/1", "rig": {"num_cameras": 4294967298}})");
  std::string output;
  EXPECT_EQ(RunMocap(dir, "simulate --scenario big.json --out out", &output), 1) << output;
  EXPECT_THAT(output, HasSubstr("big.json:rig.num_cameras: expected an integer")) << output;
}

TEST(Errors, BadCommandLineValueExitsTwo) {
  const fs::path dir = testing::ScratchDir("usage");
  std::string output;
  EXPECT_EQ(RunMocap(dir, "simulate --scenario no-such-scenario --out out", &output), 2) << output;
  EXPECT_THAT(output, HasSubstr("usage error: unknown scenario 'no-such-scenario'")) << output;
  ExpectNoSourceLine(output);
  EXPECT_EQ(RunMocap(dir, "simulate --scenario hops", &output), 2) << output;
  EXPECT_THAT(output, HasSubstr("usage error: --out DIR is required")) << output;
  EXPECT_EQ(RunMocap(dir, "simulate --cameras 0 --out out", &output), 2) << output;
}

TEST(Errors, ExitStatusMapsEachClass) {
  using apps::ExitStatusFor;
  const auto status_of = [](auto exception) { return ExitStatusFor(std::make_exception_ptr(exception)); };

  const apps::ExitStatus usage = status_of(apps::UsageError("--out DIR is required"));
  EXPECT_EQ(usage.code, apps::kExitUsage);
  EXPECT_EQ(usage.message, "usage error: --out DIR is required");
  EXPECT_EQ(status_of(std::invalid_argument("--units must be m or mm")).code, apps::kExitUsage);
  EXPECT_EQ(status_of(CLI::ValidationError("--cameras", "out of range")).code, apps::kExitUsage);

  const apps::ExitStatus file = status_of(Error("rig.json", "cameras[0].fx_px", "expected a number"));
  EXPECT_EQ(file.code, apps::kExitFailure);
  EXPECT_EQ(file.message, "error: rig.json:cameras[0].fx_px: expected a number");

  std::exception_ptr internal;
  try {
    MOCAP_INTERNAL_CHECK(1 + 1 == 3, "arithmetic");
  } catch (...) {
    internal = std::current_exception();
  }
  const apps::ExitStatus bug = ExitStatusFor(internal);
  EXPECT_EQ(bug.code, apps::kExitFailure);
  EXPECT_THAT(bug.message, HasSubstr("internal error: arithmetic (check '1 + 1 == 3' failed at "));
  EXPECT_THAT(bug.message, HasSubstr("errors_test.cc:"));
  EXPECT_THAT(bug.message, HasSubstr("(please report)"));

  EXPECT_EQ(status_of(std::bad_alloc()).message, "error: out of memory");
  EXPECT_EQ(status_of(std::bad_alloc()).code, apps::kExitFailure);
  EXPECT_EQ(status_of(std::runtime_error("disk on fire")).message, "error: disk on fire");
  const apps::ExitStatus unknown = ExitStatusFor(std::make_exception_ptr(42));
  EXPECT_EQ(unknown.code, apps::kExitFailure);
  EXPECT_THAT(unknown.message, HasSubstr("internal error"));
}

}  // namespace
}  // namespace mocap
