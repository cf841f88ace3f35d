#include "apps/report.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "apps/report_document.h"
#include "apps/report_figures.h"
#include "core/error.h"
#include "core/io/file_util.h"
#include "tests/testing/test_data.h"

namespace mocap::apps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A results folder as a pipeline leaves it when the IK of its one take failed: report.json with the stages,
// the take's markers (two markers, ten frames: one gap-filled and two missing samples), a calibration
// report that is not JSON, and no validation.
fs::path FailedOut(const std::string& name) {
  const fs::path out = testing::ScratchDir(name) / "out";
  Write(out / "report.json", R"({"stage": "pipeline", "session": "S", "num_failures": 1, "stages": [
    {"stage": "calibrate", "take": "", "command": "mocap calibrate --wand S/calibration/wand --out OUT/calibration",
     "exit_code": 0, "message": "", "seconds": 2.5},
    {"stage": "reconstruct", "take": "walk", "command": "mocap reconstruct --obs S/takes/walk --out X",
     "exit_code": 0, "message": "", "seconds": 1.25},
    {"stage": "ik", "take": "walk", "command": "mocap ik --markers X/markers.c3d --out Y",
     "exit_code": 1, "message": "no frame has three root markers", "seconds": 0.5}]})");
  Write(out / "calibration" / "report.json", "{\"cameras\": [");
  std::string csv = "frame,marker,x_m,y_m,z_m,filled\n";
  for (int f = 0; f < 10; ++f) {
    csv += std::to_string(f) + ",LASI,0,1,0," + (f == 4 ? "1" : "0") + "\n";
    if (f < 8) csv += std::to_string(f) + ",RASI,0.2,1,0,0\n";
  }
  Write(out / "takes" / "walk" / "reconstruct" / "markers.csv", csv);
  Write(out / "takes" / "walk" / "reconstruct" / "report.json", R"({"num_frames": 10})");
  return out;
}

TEST(Report, NamesTheFailedStageTheBrokenFileAndListsEveryStage) {
  const fs::path out = FailedOut("report_failed");
  const ReportFiles files = WriteReport(out);
  EXPECT_EQ(files.html, out / "report.html");
  const std::string md = ReadFileToString(out / "report.md");
  // The failed stage, in the overview and where its outputs would be.
  EXPECT_THAT(md, HasSubstr("ik walk (no frame has three root markers)"));
  EXPECT_THAT(md, HasSubstr("stage ik of walk failed (no frame has three root markers)"));
  // The broken file is named with the reader's message.
  EXPECT_THAT(md, HasSubstr("Could not read calibration/report.json"));
  EXPECT_THAT(md, HasSubstr("no truth: not validated"));
  // Every stage's row with its time, the total, and each command line.
  EXPECT_THAT(md, HasSubstr("| calibrate |  | 0 | 2.50 |"));
  EXPECT_THAT(md, HasSubstr("| reconstruct | walk | 0 | 1.25 |"));
  EXPECT_THAT(md, HasSubstr("| ik | walk | 1 | 0.50 | no frame has three root markers |"));
  EXPECT_THAT(md, HasSubstr("| total |  |  | 4.25 |"));
  EXPECT_THAT(md, HasSubstr("mocap calibrate --wand S/calibration/wand --out OUT/calibration\n"));
  EXPECT_THAT(md, HasSubstr("mocap ik --markers X/markers.c3d --out Y\n"));
  // The coverage table: LASI 9 of 10 measured, 1 filled; RASI 8 measured, 2 missing.
  EXPECT_THAT(md, HasSubstr("| 0 | LASI | 90.0 | 10.0 | 0.0 |"));
  EXPECT_THAT(md, HasSubstr("| 1 | RASI | 80.0 | 0.0 | 20.0 |"));
  EXPECT_THAT(md, HasSubstr("](report/coverage_walk.png)"));
  EXPECT_TRUE(fs::exists(out / "report" / "coverage_walk.png"));
  EXPECT_EQ(files.num_figures, 1);
  EXPECT_GE(files.num_problems, 3);  // The failed stage, the calibration report, the missing motion.
  const std::string html = ReadFileToString(out / "report.html");
  EXPECT_EQ(Count(html, "<img "), files.num_figures);
  EXPECT_THAT(html, HasSubstr("src=\"data:image/png;base64,iVBORw0KGgo"));  // A PNG's signature, embedded.
  EXPECT_THAT(html, HasSubstr("id=\"report-status\""));
  EXPECT_THAT(html, Not(HasSubstr("src=\"report/")));  // Nothing outside the page.
}

TEST(Report, AFolderWithoutReportJsonSaysSoAndAMissingFolderIsAnError) {
  const fs::path out = testing::ScratchDir("report_empty") / "out";
  fs::create_directories(out);
  const ReportFiles files = WriteReport(out, out / "page" / "index.html");
  EXPECT_EQ(files.markdown, out / "page" / "report.md");
  const std::string md = ReadFileToString(files.markdown);
  EXPECT_THAT(md, HasSubstr("No report.json"));
  EXPECT_EQ(files.num_figures, 0);
  EXPECT_THROW(WriteReport(out / "no_such"), Error);
}

TEST(Report, ValidationTablesHaveARowPerTake) {
  const fs::path out = FailedOut("report_validation");
  Write(out / "validation.json", R"({"calibration": {"max_centre_error_m": 0.0012},
    "ik": {"walk": {"joint_angle_rms_deg": 1.5, "per_joint_deg": {"l_knee": 2.25}}}})");
  WriteReport(out);
  const std::string md = ReadFileToString(out / "report.md");
  EXPECT_THAT(md, HasSubstr("| max_centre_error_m | 0.0012 |"));
  EXPECT_THAT(md, HasSubstr("| ik | joint_angle_rms_deg |"));
  EXPECT_THAT(md, HasSubstr("| walk | 1.5 |"));
  EXPECT_THAT(md, HasSubstr("| ik: per_joint_deg | l_knee |"));
  EXPECT_THAT(md, HasSubstr("| walk | 2.25 |"));
  EXPECT_THAT(md, Not(HasSubstr("not validated")));
}

TEST(ReportDocument, Base64MatchesRfc4648) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(ReportDocument, MarkdownEscapesTableCellsAndHtmlEscapesText) {
  ReportDocument d;
  d.title = "t";
  ReportSection s{"s", {}};
  s.Text("a <b> & c");
  s.Table({{"x"}, {{"1|2"}}});
  d.sections.push_back(s);
  EXPECT_THAT(RenderMarkdown(d), HasSubstr("| 1\\|2 |"));
  EXPECT_THAT(RenderHtml(d, "."), HasSubstr("<p>a &lt;b&gt; &amp; c</p>"));
}

TEST(ReportFigures, TwistAngleIsTheSignedAngleAboutTheAxis) {
  constexpr double kExactRad = 1e-12;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const double angle = 0.6;
  const Eigen::Quaterniond about_minus_x(Eigen::AngleAxisd(angle, -x));
  EXPECT_NEAR(TwistAngleRad(about_minus_x, -x), angle, kExactRad);
  EXPECT_NEAR(TwistAngleRad(about_minus_x, x), -angle, kExactRad);
  // -q is the same rotation.
  EXPECT_NEAR(TwistAngleRad(Eigen::Quaterniond(-about_minus_x.coeffs()), -x), angle, kExactRad);
  const Eigen::Quaterniond twist_then_swing =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())) *
      Eigen::Quaterniond(Eigen::AngleAxisd(angle, x));
  // Swing-twist: q = swing * twist with the swing's axis orthogonal to x; the twist is exactly angle.
  EXPECT_NEAR(TwistAngleRad(twist_then_swing, x), angle, kExactRad);
  EXPECT_NEAR(TwistAngleRad(Eigen::Quaterniond(Eigen::AngleAxisd(3.0, x)), x), 3.0, kExactRad);
  EXPECT_NEAR(TwistAngleRad(Eigen::Quaterniond(Eigen::AngleAxisd(3.5, x)), x), 3.5 - 2 * std::numbers::pi,
              kExactRad);
}

TEST(ReportFigures, JointAngleFigureHasAPanelPerJointPairWithTimeInSeconds) {
  Motion motion({"pelvis", "l_knee", "r_knee"}, 101, 100);
  for (int f = 0; f < 101; ++f)
    motion.LocalRotation(f, 1) = Eigen::Quaterniond(Eigen::AngleAxisd(f * 0.01, Eigen::Vector3d::UnitX()));
  const std::vector<AngleCurve> curves =
      JointAngleCurves(KinematicModel(), motion, {"l_knee", "r_knee", "l_hip"});
  ASSERT_EQ(curves.size(), 2u);
  constexpr double kExactDeg = 1e-9;
  EXPECT_NEAR(curves[0].angle_deg[100], 180 / std::numbers::pi, kExactDeg);  // 1 rad.
  const PlotFigure figure = JointAngleFigure(curves, motion.FrameRateHz(), "walk");
  ASSERT_EQ(figure.panels.size(), 1u);  // Only the knees have curves.
  const PlotPanel& p = figure.panels.front();
  EXPECT_EQ(p.lines.size(), 2u);
  EXPECT_DOUBLE_EQ(p.x_max, 1.0);  // 100 frames at 100 Hz.
  EXPECT_THAT(p.y_label, HasSubstr("(deg)"));
  EXPECT_THAT(p.x_label, HasSubstr("(s)"));
  EXPECT_NO_THROW(figure.Check());
  EXPECT_THROW(JointAngleFigure({}, 100, "walk"), std::invalid_argument);
}

}  // namespace
}  // namespace mocap::apps
