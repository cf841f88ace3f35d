#include "calib/qualisys_import.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "calib/toml_calibration.h"
#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/trc.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr char kQca[] = "calib/pose2sim-demo-qualisys4cam/Calib.qca.txt";
constexpr char kPose2SimToml[] = "calib/pose2sim-demo-qualisys4cam/Calib_qualisys.toml";
// The issue's acceptance bound, in pixels, metres and rotation-matrix entries. Measured: 0 px, 1.6e-15 in R,
// 8.9e-16 m: Pose2Sim computes the same products in float64, so only the rounding of R and t differs.
constexpr double kPose2SimAgreement = 1e-6;
constexpr double kExact = 1e-12;

// One camera in QTM's layout (values of the demo's cam_01); tests break one thing in it.
std::string OneCameraXml(const std::string& intrinsic_extra = "",
                         const std::string& focal_u = "107599.671875") {
  return R"(<?xml version='1.0' encoding='ASCII'?>
<calibration type="regular">
  <cameras>
    <camera active="1" serial="cam_01" viewrotation="0">
      <fov_video bottom="1919" left="0" right="1087" top="0"/>
      <transform r11="0.5536380477336265" r12="0.8046719867383512" r13="0.2144479094331626" r21="-0.4345300743838753" r22="0.05946489349975602" r23="0.8986921279821063" r31="0.7104002579937896" r32="-0.5907342212870501" r33="0.3825762057979294" x="1460.2323709212087" y="-1909.1590482454608" z="1896.5058524092062"/>
      <intrinsic centerPointU="34110.316406" centerPointV="60680.792969" focalLengthU=")" +
         focal_u +
         R"(" focalLengthV="107588.828125" radialDistortion1="-0.046183" radialDistortion2="0.139983" radialDistortion3="0.000000" tangentalDistortion1="0.000608" tangentalDistortion2="0.00069" )" +
         intrinsic_extra + R"(/>
    </camera>
  </cameras>
</calibration>
)";
}

std::string QcaErrorOf(const std::string& xml) {
  try {
    QualisysCalibrationFromXml(xml, "bad.qca.txt");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(QualisysImport, DemoCalibrationEqualsPose2SimsConversion) {
  MOCAP_TEST_DATA_PATH(qca, kQca);
  MOCAP_TEST_DATA_PATH(toml, kPose2SimToml);
  const CameraRig ours = ReadQualisysCalibration(qca, {.distortion = QualisysDistortion::kDividedBy64});
  const CameraRig pose2sim = ReadTomlCalibration(toml);
  ASSERT_EQ(ours.NumCameras(), 4);
  ASSERT_EQ(pose2sim.NumCameras(), 4);
  for (int i = 0; i < 4; ++i) {
    const Camera& a = ours.cameras[i];
    const Camera& b = pose2sim.cameras[i];
    SCOPED_TRACE(a.name);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.width_px, 1088);
    EXPECT_EQ(a.height_px, 1920);
    EXPECT_EQ(a.width_px, b.width_px);
    EXPECT_EQ(a.height_px, b.height_px);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(a.intrinsics[k], b.intrinsics[k], kPose2SimAgreement) << k;
    EXPECT_LT((a.cam_from_world.RotationMatrix() - b.cam_from_world.RotationMatrix()).cwiseAbs().maxCoeff(),
              kPose2SimAgreement);
    EXPECT_LT((a.cam_from_world.translation - b.cam_from_world.translation).cwiseAbs().maxCoeff(),
              kPose2SimAgreement);
    // Pose2Sim's distortions are QTM's / 64, which kDividedBy64 reproduces (k3 is 0 in the file).
    const Distortion da = a.distortion(), db = b.distortion();
    EXPECT_NEAR(da.k1, db.k1, kExact);
    EXPECT_NEAR(da.k2, db.k2, kExact);
    EXPECT_NEAR(da.p1, db.p1, kExact);
    EXPECT_NEAR(da.p2, db.p2, kExact);
  }
}

// Pose2Sim triangulated the demo's OpenPose keypoints with this calibration (no undistortion) into a TRC that
// it re-ordered to Y up as TRC(X, Y, Z) = qtm(Y, Z, X). Imported with --up z, our world is (x, z, -y) of
// QTM's, so qtm = (Z, X, Y) of the TRC and ours = (Z, Y, -X). Projecting the TRC through the imported rig
// lands on the keypoints it came from within Pose2Sim's own acceptance: it kept points whose mean
// reprojection error over the cameras it used was <= 15 px (SOURCE.txt: mean 10.0 px, median 10.6 px). A
// wrong rotation, translation, focal length or up-axis change would put them hundreds of pixels off.
TEST(QualisysImport, ProjectsPose2SimsTriangulationOntoItsKeypoints) {
  MOCAP_TEST_DATA_PATH(qca, kQca);
  MOCAP_TEST_DATA_PATH(trc_path,
                       "calib/pose2sim-demo-qualisys4cam/pose-3d/S00_P00_T01_BalancingTrial_0-100.trc");
  MOCAP_TEST_DATA_PATH(keypoints, "calib/pose2sim-demo-qualisys4cam/pose-associated");
  constexpr double kMinLikelihood = 0.3;           // Config.toml's threshold.
  constexpr double kMaxMedianReprojectionPx = 15;  // Pose2Sim's acceptance of a triangulated point.
  constexpr int kBody25bIdOfTrcMarker[] = {12, 14, 16, 22, 23, 24, 11, 13, 15, 19, 20,
                                           21, 17, 18, 0,  6,  8,  10, 5,  7,  9};
  const CameraRig rig =
      ReadQualisysCalibration(qca, {.up_axis = UpAxis::kZ, .distortion = QualisysDistortion::kNone});
  const MarkerTrajectories markers = ReadTrc(trc_path).markers;
  ASSERT_EQ(markers.NumMarkers(), 21);
  std::vector<double> errors_px;
  for (int camera = 0; camera < rig.NumCameras(); ++camera) {
    for (int frame = 0; frame < markers.NumFrames(); frame += 10) {
      char name[64];
      std::snprintf(name, sizeof(name), "/cam%02d_json/cam%02d.%04d.json", camera + 1, camera + 1, frame);
      const nlohmann::json json = ReadJsonFile(keypoints + name);
      const nlohmann::json& points = json["people"][0]["pose_keypoints_2d"];
      for (int m = 0; m < markers.NumMarkers(); ++m) {
        const auto& sample = markers.At(frame, m);
        const int id = kBody25bIdOfTrcMarker[m];
        if (!sample || points[3 * id + 2].get<double>() < kMinLikelihood) continue;
        const Eigen::Vector3d trc = sample->position_in_world;
        const auto pixel = rig.cameras[camera].Project(Eigen::Vector3d(trc.z(), trc.y(), -trc.x()));
        ASSERT_TRUE(pixel.has_value());
        errors_px.push_back(
            (*pixel - Eigen::Vector2d(points[3 * id].get<double>(), points[3 * id + 1].get<double>()))
                .norm());
      }
    }
  }
  ASSERT_GT(errors_px.size(), 500u);
  std::nth_element(errors_px.begin(), errors_px.begin() + errors_px.size() / 2, errors_px.end());
  EXPECT_LT(errors_px[errors_px.size() / 2], kMaxMedianReprojectionPx);
  std::printf("median reprojection error %.2f px over %zu views\n", errors_px[errors_px.size() / 2],
              errors_px.size());
}

// Import with --up z, then export with --up z: the TOML Pose2Sim itself wrote comes back, so a rig in our Y-up
// world is handed to Pose2Sim in the Z-up world its TRC re-ordering expects.
TEST(QualisysImport, ZUpRoundTripThroughTomlGivesPose2SimsFile) {
  MOCAP_TEST_DATA_PATH(qca, kQca);
  MOCAP_TEST_DATA_PATH(toml, kPose2SimToml);
  const CameraRig y_up =
      ReadQualisysCalibration(qca, {.up_axis = UpAxis::kZ, .distortion = QualisysDistortion::kDividedBy64});
  const CameraRig exported =
      TomlCalibrationFromText(TomlCalibrationText(y_up, {.up_axis = UpAxis::kZ}), "exported.toml");
  const CameraRig pose2sim = ReadTomlCalibration(toml);
  ASSERT_EQ(exported.NumCameras(), pose2sim.NumCameras());
  for (int i = 0; i < exported.NumCameras(); ++i) {
    const Camera &a = exported.cameras[i], &b = pose2sim.cameras[i];
    EXPECT_LT((a.cam_from_world.RotationMatrix() - b.cam_from_world.RotationMatrix()).cwiseAbs().maxCoeff(),
              kPose2SimAgreement);
    EXPECT_LT((a.cam_from_world.translation - b.cam_from_world.translation).cwiseAbs().maxCoeff(),
              kPose2SimAgreement);
    for (int k = 0; k < kMaxNumIntrinsics; ++k)
      EXPECT_NEAR(a.intrinsics[k], b.intrinsics[k], kPose2SimAgreement);
  }
}

TEST(QualisysImport, KeepsQtmDistortionAsWrittenByDefault) {
  MOCAP_TEST_DATA_PATH(qca, kQca);
  const Distortion d = ReadQualisysCalibration(qca).cameras[0].distortion();
  EXPECT_EQ(d.k1, -0.046183);
  EXPECT_EQ(d.k2, 0.139983);
  EXPECT_EQ(d.k3, 0.0);
  EXPECT_EQ(d.p1, 0.000608);
  EXPECT_EQ(d.p2, 0.00069);
  EXPECT_TRUE(ReadQualisysCalibration(qca, {.distortion = QualisysDistortion::kNone})
                  .cameras[0]
                  .distortion()
                  .IsZero());
}

TEST(QualisysImport, CameraCentreIsTheTransformPosition) {
  const Camera camera = QualisysCalibrationFromXml(OneCameraXml(), "one.qca.txt").cameras[0];
  EXPECT_LT(
      (camera.CentreInWorld() - Eigen::Vector3d(1.4602323709212087, -1.9091590482454608, 1.8965058524092062))
          .norm(),
      kExact);
}

TEST(QualisysImport, ZUpWorldIsTurnedToYUp) {
  const Camera camera =
      QualisysCalibrationFromXml(OneCameraXml(), "one.qca.txt", {.up_axis = UpAxis::kZ}).cameras[0];
  // QTM's z (height 1.897 m) becomes our y; (x, y, z) -> (x, z, -y).
  EXPECT_LT(
      (camera.CentreInWorld() - Eigen::Vector3d(1.4602323709212087, 1.8965058524092062, 1.9091590482454608))
          .norm(),
      kExact);
}

TEST(QualisysImport, TruncatedXmlNamesFileAndLine) {
  const std::string xml = OneCameraXml();
  EXPECT_THAT(QcaErrorOf(xml.substr(0, xml.size() / 2)),
              AllOf(HasSubstr("bad.qca.txt:line"), HasSubstr("malformed XML")));
}

TEST(QualisysImport, MissingAttributeNamesElementAndAttribute) {
  std::string xml = OneCameraXml();
  xml.replace(xml.find("focalLengthV"), 12, "focalLengthX");
  EXPECT_THAT(QcaErrorOf(xml), AllOf(HasSubstr("bad.qca.txt:line 7, <camera> #1 <intrinsic>"),
                                     HasSubstr("missing attribute 'focalLengthV'")));
}

TEST(QualisysImport, MissingElementIsNamed) {
  std::string xml = OneCameraXml();
  xml.replace(xml.find("<fov_video"), 10, "<fov_other");
  EXPECT_THAT(QcaErrorOf(xml),
              AllOf(HasSubstr("bad.qca.txt:line 4, <camera> #1"), HasSubstr("missing element <fov_video>")));
}

TEST(QualisysImport, NonFiniteAndUnparsableNumbersAreErrors) {
  EXPECT_THAT(QcaErrorOf(OneCameraXml("", "nan")),
              AllOf(HasSubstr("<intrinsic>"), HasSubstr("'focalLengthU' is not finite")));
  EXPECT_THAT(QcaErrorOf(OneCameraXml("", "inf")), HasSubstr("'focalLengthU' is not finite"));
  EXPECT_THAT(QcaErrorOf(OneCameraXml("", "12abc")), HasSubstr("'focalLengthU' is not a number"));
  EXPECT_THAT(QcaErrorOf(OneCameraXml("", "-5")), HasSubstr("focalLengthU must be positive"));
}

TEST(QualisysImport, NonRotationTransformIsAnError) {
  std::string xml = OneCameraXml();
  xml.replace(xml.find("r11=\"0.5536380477336265\""), 24, "r11=\"0.6536380477336265\"");
  EXPECT_THAT(QcaErrorOf(xml), AllOf(HasSubstr("<transform>"), HasSubstr("not a rotation matrix")));
}

TEST(QualisysImport, RotatedViewAndEmptyFilesAreErrors) {
  std::string xml = OneCameraXml();
  xml.replace(xml.find("viewrotation=\"0\""), 16, "viewrotation=\"90\"");
  EXPECT_THAT(QcaErrorOf(xml), HasSubstr("viewrotation 90 is not supported"));
  EXPECT_THAT(QcaErrorOf("<calibration><cameras/></calibration>"), HasSubstr("no <camera> elements"));
  EXPECT_THAT(QcaErrorOf("<other/>"), HasSubstr("root element must be <calibration>"));
  EXPECT_THAT(QcaErrorOf(""), HasSubstr("bad.qca.txt:line 1: empty file"));
}

TEST(QualisysImport, ViewRotationMayBeLeftOut) {
  std::string xml = OneCameraXml();
  xml.replace(xml.find(" viewrotation=\"0\""), 17, "");
  EXPECT_EQ(QualisysCalibrationFromXml(xml, "no_rotation.qca.txt").NumCameras(), 1);
}

TEST(QualisysImport, RepeatedSerialIsAnError) {
  std::string xml = OneCameraXml();
  const std::size_t begin = xml.find("    <camera "), end = xml.find("</camera>") + 10;
  xml.insert(end, xml.substr(begin, end - begin));
  EXPECT_THAT(QcaErrorOf(xml), HasSubstr("serial 'cam_01' used by two cameras"));
}

TEST(QualisysImport, MissingFileIsAnError) {
  EXPECT_THROW(ReadQualisysCalibration("no_such_file.qca.txt"), Error);
}

}  // namespace
}  // namespace mocap
