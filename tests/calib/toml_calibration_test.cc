#include "calib/toml_calibration.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "sim/rig_generator.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// Doubles are written with 17 significant digits (exact); only the rotation goes through a rotation vector
// (exp/log of a few ulps each).
constexpr double kRoundTripTolerance = 1e-12;

CameraRig FiveCameraRig() {
  sim::RigOptions options;
  options.num_cameras = 5;
  options.k3 = {-0.01, 0.01};
  return sim::GenerateRig(options, 7);
}

double MaxDifference(const CameraRig& a, const CameraRig& b) {
  EXPECT_EQ(a.NumCameras(), b.NumCameras());
  double max = 0;
  for (int i = 0; i < a.NumCameras() && i < b.NumCameras(); ++i) {
    const Camera &x = a.cameras[i], &y = b.cameras[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.width_px, y.width_px);
    EXPECT_EQ(x.height_px, y.height_px);
    for (int k = 0; k < kMaxNumIntrinsics; ++k)
      max = std::max(max, std::abs(x.intrinsics[k] - y.intrinsics[k]));
    max = std::max(
        max, (x.cam_from_world.RotationMatrix() - y.cam_from_world.RotationMatrix()).cwiseAbs().maxCoeff());
    max = std::max(max, (x.cam_from_world.translation - y.cam_from_world.translation).cwiseAbs().maxCoeff());
  }
  return max;
}

std::string TomlErrorOf(const std::string& text) {
  try {
    TomlCalibrationFromText(text, "bad.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

constexpr char kOneCamera[] = R"([cam_01]
name = "cam_01"
size = [ 1088.0, 1920.0]
matrix = [ [ 1681.25, 0.0, 532.97], [ 0.0, 1681.08, 948.14], [ 0.0, 0.0, 1.0]]
distortions = [ -0.0007, 0.0021, 9.5e-06, 1.07e-05]
rotation = [ 1.688, 1.048, -0.4195]
translation = [ 0.321, 0.956, 2.890]
fisheye = false

[metadata]
adjusted = false
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

TEST(TomlCalibration, RoundTripIsExact) {
  const CameraRig rig = FiveCameraRig();
  for (const UpAxis up : {UpAxis::kY, UpAxis::kZ}) {
    for (const LengthUnit unit : {LengthUnit::kMetre, LengthUnit::kMillimetre}) {
      const TomlCalibrationOptions options{.up_axis = up, .length_unit = unit};
      EXPECT_LT(
          MaxDifference(rig, TomlCalibrationFromText(TomlCalibrationText(rig, options), "rig.toml", options)),
          kRoundTripTolerance);
    }
  }
}

TEST(TomlCalibration, WritesAndReadsAFile) {
  const CameraRig rig = FiveCameraRig();
  const std::string path = (testing::ScratchDir("toml_calibration") / "rig.toml").string();
  WriteTomlCalibration(path, rig);
  EXPECT_LT(MaxDifference(rig, ReadTomlCalibration(path)), kRoundTripTolerance);
}

TEST(TomlCalibration, KeepsTheCameraOrderOfTheFile) {
  CameraRig rig = FiveCameraRig();
  rig.cameras.resize(3);
  rig.cameras[0].name = "zeta";
  rig.cameras[1].name = "alpha";
  rig.cameras[2].name = "cam with space";
  const CameraRig back = TomlCalibrationFromText(TomlCalibrationText(rig), "rig.toml");
  EXPECT_EQ(back.Names(), rig.Names());
}

TEST(TomlCalibration, ZUpFileIsTurnedToYUp) {
  const CameraRig z_up = TomlCalibrationFromText(kOneCamera, "one.toml", {.up_axis = UpAxis::kZ});
  const CameraRig as_is = TomlCalibrationFromText(kOneCamera, "one.toml");
  const Eigen::Vector3d c = as_is.cameras[0].CentreInWorld();
  EXPECT_LT((z_up.cameras[0].CentreInWorld() - Eigen::Vector3d(c.x(), c.z(), -c.y())).norm(),
            kRoundTripTolerance);
}

TEST(TomlCalibration, ReadsCaliscopeStyleTables) {
  // No name (the table's key names the camera), five distortions, rotation as a matrix.
  const std::string text =
      Replace(Replace(Replace(kOneCamera, "name = \"cam_01\"\n", ""), "9.5e-06, 1.07e-05]",
                      "9.5e-06, 1.07e-05, 0.01]"),
              "rotation = [ 1.688, 1.048, -0.4195]", "rotation = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]");
  const Camera camera = TomlCalibrationFromText(text, "caliscope.toml").cameras[0];
  EXPECT_EQ(camera.name, "cam_01");
  EXPECT_EQ(camera.distortion().k3, 0.01);
  EXPECT_LT((camera.cam_from_world.RotationMatrix() -
             Eigen::Matrix3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())))
                .norm(),
            kRoundTripTolerance);
}

TEST(TomlCalibration, CameraWithoutMatrixNamesTheKey) {
  EXPECT_THAT(TomlErrorOf(Replace(kOneCamera, "matrix", "matrux")),
              AllOf(HasSubstr("bad.toml:line 1, cam_01.matrix"), HasSubstr("missing key")));
}

TEST(TomlCalibration, NonFiniteNumbersNameTheEntry) {
  EXPECT_THAT(TomlErrorOf(Replace(kOneCamera, "0.956", "nan")),
              AllOf(HasSubstr("bad.toml:line 7, cam_01.translation[1]"), HasSubstr("not a finite number")));
  EXPECT_THAT(TomlErrorOf(Replace(kOneCamera, "1681.25", "inf")),
              HasSubstr("cam_01.matrix[0][0]: not a finite"));
}

TEST(TomlCalibration, BadShapesAndValuesAreErrors) {
  EXPECT_THAT(TomlErrorOf(Replace(kOneCamera, "[ 0.0, 0.0, 1.0]]", "[ 0.0, 0.0, 2.0]]")),
              HasSubstr("cam_01.matrix: not a pinhole intrinsic matrix"));
  EXPECT_THAT(TomlErrorOf(Replace(kOneCamera, "[ 1088.0, 1920.0]", "[ 1088.5, 1920.0]")),
              HasSubstr("cam_01.size[0]: expected an integer"));
  EXPECT_THAT(TomlErrorOf(Replace(kOneCamera, ", 1.07e-05]", "]")),
              HasSubstr("cam_01.distortions: expected [k1"));
  EXPECT_THAT(TomlErrorOf(Replace(kOneCamera, "[ 0.321, 0.956, 2.890]", "\"far\"")),
              HasSubstr("cam_01.translation: expected an array"));
  EXPECT_THAT(TomlErrorOf(Replace(kOneCamera, "fisheye = false", "fisheye = true")),
              HasSubstr("cam_01.fisheye: the fisheye model is not supported"));
  EXPECT_THAT(TomlErrorOf(Replace(kOneCamera, "rotation = [ 1.688, 1.048, -0.4195]",
                                  "rotation = [[1, 0, 0], [0, 1, 0], [0, 0, 2]]")),
              HasSubstr("cam_01.rotation: not a rotation matrix"));
}

TEST(TomlCalibration, SyntaxErrorsAndEmptyFilesAreErrors) {
  EXPECT_THAT(TomlErrorOf(std::string(kOneCamera).substr(0, 60)),
              AllOf(HasSubstr("bad.toml:line 4, column"), HasSubstr("invalid TOML")));
  EXPECT_THAT(TomlErrorOf("[metadata]\nadjusted = false\n"), HasSubstr("no camera tables"));
}

TEST(TomlCalibration, RefusesACameraNamedMetadata) {
  CameraRig rig = FiveCameraRig();
  rig.cameras[0].name = "metadata";
  EXPECT_THROW(TomlCalibrationText(rig), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
