// Plug-in Gait's joint centres on a constructed subject: the hip centres on the right sides of the pelvis, the
// chord function's three conditions, and the measurements' errors.
#include "ik/plugin_gait_joint_centres.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"

namespace mocap {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

PluginGaitSubject Subject() {
  PluginGaitSubject s;
  s.leg_length_m = {0.92, 0.90};
  s.knee_width_m = {0.10, 0.10};
  s.ankle_width_m = {0.07, 0.07};
  return s;
}

// Y up, the subject facing +z, its left at +x: a standing pose with the wands out to the sides.
MarkerTrajectories Standing() {
  const std::vector<std::pair<std::string, Eigen::Vector3d>> points = {
      {"LASI", {0.12, 1.0, 0.10}},    {"RASI", {-0.12, 1.0, 0.10}},  {"LPSI", {0.05, 1.02, -0.08}},
      {"RPSI", {-0.05, 1.02, -0.08}}, {"LTHI", {0.16, 0.72, 0.03}},  {"LKNE", {0.14, 0.50, 0.0}},
      {"LTIB", {0.13, 0.28, 0.01}},   {"LANK", {0.12, 0.08, 0.0}},   {"RTHI", {-0.16, 0.72, 0.03}},
      {"RKNE", {-0.14, 0.50, 0.0}},   {"RTIB", {-0.13, 0.28, 0.01}}, {"RANK", {-0.12, 0.08, 0.0}}};
  std::vector<std::string> names;
  for (const auto& p : points) names.push_back(p.first);
  MarkerTrajectories m(names, 2, 100);
  for (std::size_t i = 0; i < points.size(); ++i)
    m.Set(0, static_cast<int>(i), {points[i].second, {}, {}, false});
  // Frame 1 lacks the left knee marker.
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].first != "LKNE") m.Set(1, static_cast<int>(i), {points[i].second, {}, {}, false});
  return m;
}

Eigen::Vector3d Point(const MarkerTrajectories& m, const std::string& name, int frame = 0) {
  return m.At(frame, *m.IndexOf(name))->position_in_world;
}

TEST(PluginGaitJointCentres, HipsLieBelowBehindAndInsideTheAsis) {
  const MarkerTrajectories markers = Standing();
  const MarkerTrajectories c = PluginGaitJointCentres(markers, Subject(), "static.c3d");
  const Eigen::Vector3d l = Point(c, "LHJC"), r = Point(c, "RHJC");
  EXPECT_GT(l.x(), 0);
  EXPECT_LT(l.x(), 0.12);  // Inside the left ASIS.
  EXPECT_LT(r.x(), 0);
  EXPECT_GT(r.x(), -0.12);
  for (const Eigen::Vector3d& h : {l, r}) {
    EXPECT_LT(h.y(), 1.0 - 0.05);   // Below the ASIS.
    EXPECT_LT(h.z(), 0.10 - 0.02);  // Behind them.
  }
  // The longer left leg puts its centre further from the ASIS.
  EXPECT_GT((l - Point(markers, "LASI")).norm(), (r - Point(markers, "RASI")).norm());
}

TEST(PluginGaitJointCentres, ChordFunctionMeetsItsThreeConditions) {
  const MarkerTrajectories markers = Standing();
  const PluginGaitSubject subject = Subject();
  const MarkerTrajectories c = PluginGaitJointCentres(markers, subject, "static.c3d");
  struct Chord {
    const char *proximal, *centre, *wand, *marker;
    double offset_m;
  };
  for (const Chord& k : {Chord{"LHJC", "LKJC", "LTHI", "LKNE", 0.5 * (0.10 + 0.014)},
                         Chord{"RKJC", "RAJC", "RTIB", "RANK", 0.5 * (0.07 + 0.014)}}) {
    const Eigen::Vector3d p = Point(c, k.proximal), j = Point(c, k.centre);
    const Eigen::Vector3d w = Point(markers, k.wand), m = Point(markers, k.marker);
    EXPECT_NEAR((j - m).norm(), k.offset_m, 1e-12) << k.centre;
    EXPECT_NEAR((p - j).normalized().dot((m - j).normalized()), 0, 1e-12) << k.centre;
    const Eigen::Vector3d normal = (w - m).cross(p - m).normalized();
    EXPECT_NEAR(normal.dot(j - m), 0, 1e-12) << k.centre;  // In the plane.
    // Medial: on the other side of the proximal-marker line from the wand.
    const Eigen::Vector3d u = (p - m).normalized();
    const auto off_line = [&](const Eigen::Vector3d& x) { return (x - m) - (x - m).dot(u) * u; };
    EXPECT_LT(off_line(j).dot(off_line(w)), 0) << k.centre;
  }
  // No knee marker: no knee or ankle centre that frame, the hip still.
  EXPECT_TRUE(c.At(1, *c.IndexOf("LHJC")).has_value());
  EXPECT_FALSE(c.At(1, *c.IndexOf("LKJC")).has_value());
  EXPECT_FALSE(c.At(1, *c.IndexOf("LAJC")).has_value());
  EXPECT_TRUE(c.At(1, *c.IndexOf("RAJC")).has_value());
}

TEST(PluginGaitJointCentres, MissingMarkersAndMeasurementsAreNamed) {
  MarkerTrajectories no_ankle({"LASI", "RASI", "SACR"}, 1, 100);
  EXPECT_THAT([&] { PluginGaitJointCentres(no_ankle, Subject(), "static.c3d"); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("static.c3d"), HasSubstr("LTHI"))));
  C3dParameterTree parameters;
  EXPECT_THAT(
      [&] { PluginGaitSubjectFromC3d(parameters, "static.c3d"); },
      ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("static.c3d"), HasSubstr("PROCESSING:LLegLength"))));
  for (const char* side : {"L", "R"}) {
    parameters.Set("PROCESSING", C3dParameter::Float(std::string(side) + "LegLength", {900}));
    parameters.Set("PROCESSING", C3dParameter::Float(std::string(side) + "KneeWidth", {100}));
    parameters.Set("PROCESSING", C3dParameter::Float(std::string(side) + "AnkleWidth", {70}));
  }
  const PluginGaitSubject s = PluginGaitSubjectFromC3d(parameters, "static.c3d");
  EXPECT_DOUBLE_EQ(s.leg_length_m[1], 0.9);
  EXPECT_EQ(s.inter_asis_m, 0);  // From the markers.
  parameters.Set("PROCESSING", C3dParameter::Float("RTibialTorsion", {12}));
  EXPECT_THAT([&] { PluginGaitSubjectFromC3d(parameters, "static.c3d"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("PROCESSING:RTibialTorsion")));
}

}  // namespace
}  // namespace mocap
