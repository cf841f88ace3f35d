#include "core/io/osim.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include <ceres/jet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/configuration.h"
#include "core/error.h"
#include "core/forward_kinematics.h"
#include "core/io/model_json.h"
#include "core/io/mot.h"
#include "core/io/trc.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;

// The .osim stores numbers with up to 17 digits; we read them as doubles: exact.
constexpr double kReadTol = 1e-15;

// A minimal OpenSim 4 model: a pelvis on a 1-coordinate CustomJoint, a femur on a PinJoint whose child
// frame is offset and turned, and a marker on each.
std::string SmallModel(const std::string& femur_joint_kind = "PinJoint") {
  return R"(<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="small">
 <Ground name="ground"/>
 <BodySet><objects><Body name="pelvis"/><Body name="femur"/></objects></BodySet>
 <JointSet><objects>
  <)" + femur_joint_kind +
         R"( name="hip">
   <socket_parent_frame>pelvis_offset</socket_parent_frame>
   <socket_child_frame>femur_offset</socket_child_frame>
   <coordinates><Coordinate name="hip_flexion"><default_value>0.1</default_value><range>-1 2</range>
     <clamped>true</clamped><locked>false</locked></Coordinate></coordinates>
   <frames>
    <PhysicalOffsetFrame name="pelvis_offset"><socket_parent>/bodyset/pelvis</socket_parent>
     <translation>-0.07 -0.06 0.08</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
    <PhysicalOffsetFrame name="femur_offset"><socket_parent>/bodyset/femur</socket_parent>
     <translation>0 0.17 0</translation><orientation>0.1 0.2 0.3</orientation></PhysicalOffsetFrame>
   </frames>
  </)" + femur_joint_kind +
         R"(>
  <CustomJoint name="ground_pelvis">
   <socket_parent_frame>/ground</socket_parent_frame>
   <socket_child_frame>/bodyset/pelvis</socket_child_frame>
   <coordinates><Coordinate name="pelvis_ty"><default_value>0.95</default_value><range>-1 2</range></Coordinate></coordinates>
   <SpatialTransform>
    <TransformAxis name="rotation1"><coordinates></coordinates><axis>0 0 1</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
    <TransformAxis name="rotation2"><coordinates></coordinates><axis>1 0 0</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
    <TransformAxis name="rotation3"><coordinates></coordinates><axis>0 1 0</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
    <TransformAxis name="translation1"><coordinates></coordinates><axis>1 0 0</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
    <TransformAxis name="translation2"><coordinates>pelvis_ty</coordinates><axis>0 1 0</axis>
     <MultiplierFunction name="function"><function><LinearFunction><coefficients>1 0</coefficients></LinearFunction></function><scale>2</scale></MultiplierFunction></TransformAxis>
    <TransformAxis name="translation3"><coordinates></coordinates><axis>0 0 1</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
   </SpatialTransform>
  </CustomJoint>
 </objects></JointSet>
 <MarkerSet><objects>
  <Marker name="ASIS"><socket_parent_frame>/bodyset/pelvis</socket_parent_frame><location>0.02 0.03 0.13</location></Marker>
  <Marker name="KNEE"><socket_parent_frame>/bodyset/femur</socket_parent_frame><location>0 -0.4 0.05</location></Marker>
 </objects></MarkerSet>
</Model></OpenSimDocument>
)";
}

TEST(Osim, ReadsJointsParentsFirstWithTheirFrames) {
  const KinematicModel model = OsimModelFromString(SmallModel(), "small.osim");
  ASSERT_EQ(model.NumJoints(), 2);
  EXPECT_EQ(model.JointNames(), (std::vector<std::string>{"pelvis", "femur"}));
  EXPECT_EQ(model.joint(0).type, JointType::kCoordinate);
  EXPECT_EQ(model.joint(0).coordinates[0].kind, CoordinateKind::kTranslational);
  const Coordinate& hip = model.joint(1).coordinates[0];
  EXPECT_EQ(hip.name, "hip_flexion");
  EXPECT_EQ(hip.kind, CoordinateKind::kRotational);
  EXPECT_TRUE(hip.clamped);
  EXPECT_EQ(hip.range, std::make_pair(-1.0, 2.0));
  EXPECT_EQ(model.NumMarkers(), 2);
  EXPECT_EQ(model.marker(1).segment, 1);

  // FK against the frames written out: world_from_pelvis = translation 2 * ty along y; pelvis_from_femur =
  // T(pelvis offset) * Rz(q) * (T(0, 0.17, 0) Rxyz(0.1, 0.2, 0.3))^-1.
  Eigen::VectorXd q(2);
  q << 0.9, 0.4;
  const std::vector<Rigid3d> poses = SegmentPosesInWorld(model, q);
  const Eigen::Affine3d child_frame =
      Eigen::Translation3d(0, 0.17, 0) * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()) *
      Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  const Eigen::Affine3d world_from_femur =
      Eigen::Translation3d(0, 1.8, 0) * Eigen::Translation3d(-0.07, -0.06, 0.08) *
      Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * child_frame.inverse();
  const Eigen::Vector3d knee = MarkerPositionsInWorld(model, poses)[1];
  EXPECT_LT((knee - world_from_femur * Eigen::Vector3d(0, -0.4, 0.05)).norm(), 1e-12);
}

TEST(Osim, UnknownJointKindNamesTheJoint) {
  EXPECT_THAT([] { OsimModelFromString(SmallModel("EllipsoidJoint"), "small.osim"); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr("small.osim"), HasSubstr("JointSet/hip"), HasSubstr("EllipsoidJoint"))));
}

TEST(Osim, BadDocumentsAreErrors) {
  EXPECT_THROW(OsimModelFromString("<OpenSimDocument", "x.osim"), Error);
  EXPECT_THAT(
      [] { OsimModelFromString(R"(<OpenSimDocument Version="30000"><Model/></OpenSimDocument>)", "x.osim"); },
      ::testing::ThrowsMessage<Error>(HasSubstr("OpenSim 4")));
  std::string bad = SmallModel();
  bad.replace(bad.find("/bodyset/femur</socket_parent_frame>"), 14, "/bodyset/tibia");
  EXPECT_THAT([&] { OsimModelFromString(bad, "x.osim"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("KNEE")));
}

TEST(Osim, IkSetupSetsWeightsAndCoordinateTasks) {
  const KinematicModel model = OsimModelFromString(SmallModel(), "small.osim");
  const std::string setup = R"(<OpenSimDocument Version="30000"><InverseKinematicsTool><IKTaskSet><objects>
    <IKMarkerTask name="ASIS"><apply>true</apply><weight>10</weight></IKMarkerTask>
    <IKCoordinateTask name="hip_flexion"><apply>true</apply><weight>1000</weight>
      <value_type>manual_value</value_type><value>0.2</value></IKCoordinateTask>
    <IKCoordinateTask name="pelvis_ty"><apply>false</apply><weight>1</weight></IKCoordinateTask>
  </objects></IKTaskSet></InverseKinematicsTool></OpenSimDocument>)";
  const KinematicModel tasked = ApplyOsimIkSetupFromString(model, setup, "setup.xml");
  EXPECT_EQ(tasked.marker(0).weight, 10);
  EXPECT_EQ(tasked.marker(1).weight, 0);  // No task: not used, as in OpenSim's IK.
  ASSERT_EQ(tasked.coordinate_tasks().size(), 1u);
  EXPECT_EQ(tasked.coordinate_tasks()[0].coordinate, "hip_flexion");
  EXPECT_EQ(tasked.coordinate_tasks()[0].weight, 1000);
  EXPECT_EQ(tasked.coordinate_tasks()[0].target, CoordinateTask::Target::kManualValue);
  EXPECT_EQ(tasked.coordinate_tasks()[0].value, 0.2);
  std::string bad = setup;
  bad.replace(bad.find("\"ASIS\""), 6, "\"RASI\"");
  EXPECT_THAT([&] { ApplyOsimIkSetupFromString(model, bad, "setup.xml"); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("setup.xml"), HasSubstr("RASI"))));
}

TEST(Osim, ScaleSetupReadsItsStepsInOrder) {
  const std::string setup = R"(<OpenSimDocument Version="20302"><ScaleTool><ModelScaler><apply>true</apply>
    <scaling_order> manualScale measurements </scaling_order>
    <MeasurementSet><objects>
      <Measurement name="thigh"><apply>true</apply>
        <MarkerPairSet><objects><MarkerPair><markers> ASIS KNEE </markers></MarkerPair></objects></MarkerPairSet>
        <BodyScaleSet><objects><BodyScale name="femur"><axes> X Y Z </axes></BodyScale></objects></BodyScaleSet>
      </Measurement>
      <Measurement name="off"><apply>false</apply></Measurement>
    </objects></MeasurementSet>
    <ScaleSet><objects>
      <Scale><scales> 1.1 1.1 1.1 </scales><segment> tibia </segment><apply> true </apply></Scale>
      <Scale><scales> 2 2 2 </scales><segment> femur </segment><apply> false </apply></Scale>
    </objects></ScaleSet>
    <marker_file> static.trc </marker_file><time_range> 0.5 1.5 </time_range>
  </ModelScaler></ScaleTool></OpenSimDocument>)";
  const OsimScaleSetup s = OsimScaleSetupFromString(setup, "scale.xml");
  EXPECT_EQ(s.scaling_order, (std::vector<std::string>{"manualScale", "measurements"}));
  ASSERT_EQ(s.measurements.size(), 1u);
  EXPECT_EQ(s.measurements[0].name, "thigh");
  EXPECT_EQ(s.measurements[0].marker_pairs, (std::vector<std::array<std::string, 2>>{{"ASIS", "KNEE"}}));
  EXPECT_EQ(s.measurements[0].bodies, std::vector<std::string>{"femur"});
  ASSERT_EQ(s.manual_scales.size(), 1u);
  EXPECT_EQ(s.manual_scales[0].body, "tibia");
  EXPECT_EQ(s.manual_scales[0].factor, 1.1);
  EXPECT_EQ(s.start_time_s, 0.5);
  EXPECT_EQ(s.end_time_s, 1.5);
  EXPECT_EQ(s.marker_file, "static.trc");
  // What we cannot read is named: a scaling along one axis, unequal manual factors, an unknown step.
  const auto fails = [&](const std::string& from, const std::string& to, const std::string& expected) {
    std::string bad = setup;
    bad.replace(bad.find(from), from.size(), to);
    EXPECT_THAT([&] { OsimScaleSetupFromString(bad, "scale.xml"); },
                ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("scale.xml"), HasSubstr(expected))));
  };
  fails("<axes> X Y Z </axes>", "<axes> Y </axes>", "femur");
  fails("1.1 1.1 1.1", "1.1 1.2 1.1", "tibia");
  fails("manualScale measurements", "manualScale bodies", "bodies");
  fails("<time_range> 0.5 1.5", "<time_range> 1.5 0.5", "time_range");
  EXPECT_THROW(OsimScaleSetupFromString(R"(<OpenSimDocument><ScaleTool/></OpenSimDocument>)", "s.xml"),
               Error);
  // A ModelScaler that is not applied scales nothing.
  std::string off = setup;
  off.replace(off.find("<apply>true</apply>"), 19, "<apply>false</apply>");
  EXPECT_TRUE(OsimScaleSetupFromString(off, "scale.xml").scaling_order.empty());
}

TEST(Osim, MarkerSetFileReplacesTheMarkers) {
  const KinematicModel model = OsimModelFromString(SmallModel(), "small.osim");
  const std::string set = R"(<OpenSimDocument Version="20302"><MarkerSet><objects>
    <Marker name="LKNE"><body> femur </body><location> 0.01 -0.39 -0.05 </location></Marker>
  </objects></MarkerSet></OpenSimDocument>)";
  const KinematicModel with = ApplyOsimMarkerSetFromString(model, set, "markers.xml");
  ASSERT_EQ(with.NumMarkers(), 1);
  EXPECT_EQ(with.marker(0).name, "LKNE");
  EXPECT_EQ(with.marker(0).segment, 1);
  EXPECT_EQ(with.marker(0).offset_in_segment, Eigen::Vector3d(0.01, -0.39, -0.05));
  std::string bad = set;
  bad.replace(bad.find(" femur "), 7, " tibia ");
  EXPECT_THAT([&] { ApplyOsimMarkerSetFromString(model, bad, "markers.xml"); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("markers.xml"), HasSubstr("tibia"))));
}

// The model's configuration from one .mot row; columns that name no coordinate are left out.
Eigen::VectorXd ConfigurationFromMotRow(const KinematicModel& model, const MotTable& mot, int row) {
  Eigen::VectorXd q = Neutral(model);
  for (std::size_t c = 1; c < mot.columns.size(); ++c) {
    const auto ref = model.FindCoordinate(mot.columns[c]);
    if (!ref) continue;  // Speeds (name_u) and marker columns in a static pose file.
    const bool rotational =
        model.joint(ref->joint).coordinates[ref->index].kind == CoordinateKind::kRotational;
    q[ref->q_index] = mot.rows[row][c] * (rotational && mot.in_degrees ? std::numbers::pi / 180 : 1);
  }
  return q;
}

TEST(Osim, ImportsOpenSimsScaledSubject) {
  MOCAP_TEST_DATA_PATH(osim, "ik/opensim-gait2354/OutputReference/subject01_simbody.osim");
  MOCAP_TEST_DATA_PATH(setup, "ik/opensim-gait2354/subject01_Setup_IK.xml");
  const KinematicModel model = ApplyOsimIkSetup(ReadOsimModel(osim), setup);
  EXPECT_EQ(model.NumJoints(), 12);  // 12 bodies, 12 CustomJoints.
  EXPECT_EQ(model.nq(), 23);         // The 23 coordinates of gait2354.
  EXPECT_EQ(model.NumMarkers(), 39);
  EXPECT_EQ(model.coordinate_tasks().size(), 4u);  // subtalar and mtp, both sides.
  EXPECT_EQ(model.JointNames().front(), "pelvis");
  // Values as the file writes them.
  const Marker& asis = model.marker(*model.MarkerIndex("R.ASIS"));
  EXPECT_EQ(model.joint(asis.segment).name, "pelvis");
  EXPECT_NEAR((asis.offset_in_segment - Eigen::Vector3d(0.0228989, 0.0358624, 0.130116)).norm(), 0, kReadTol);
  EXPECT_EQ(asis.weight, 10);                                           // IKMarkerTask R.ASIS.
  EXPECT_EQ(model.marker(*model.MarkerIndex("R.Knee.Lat")).weight, 0);  // Static-only marker: no task.
  const auto knee = model.FindCoordinate("knee_angle_r");
  ASSERT_TRUE(knee.has_value());
  const Joint& tibia = model.joint(knee->joint);
  EXPECT_EQ(tibia.name, "tibia_r");
  EXPECT_EQ(tibia.coordinates[knee->index].range, std::make_pair(-2.0943950999999998, 0.17453293));
  // translation1 of knee_r: a SimmSpline through 12 knots, x from -2.0944.
  const CoordinateFunction& slide = tibia.transform[3].function;
  ASSERT_EQ(slide.type(), CoordinateFunctionType::kSpline);
  EXPECT_EQ(slide.x().size(), 12u);
  EXPECT_EQ(slide.x().front(), -2.0944);
  // The scaled model multiplies the knee's translations by the femur's scale factor.
  // Its y knots are the generic model's times the MultiplierFunction's scale, 1.14724 (the femur's factor).
  EXPECT_NEAR(slide.y().front(), -0.0032 * 1.14724, kReadTol);
  for (const CoordinateTask& task : model.coordinate_tasks()) EXPECT_EQ(task.weight, 1000) << task.coordinate;
}

// OpenSim's own IK result, put into our imported model, must place the model's markers where the walk's
// markers are, to within OpenSim's IK error: the importer end to end over the walk's range of knee angles.
TEST(Osim, OpenSimsIkPutsOurModelOnTheWalksMarkers) {
  MOCAP_TEST_DATA_PATH(osim, "ik/opensim-gait2354/OutputReference/subject01_simbody.osim");
  MOCAP_TEST_DATA_PATH(setup, "ik/opensim-gait2354/subject01_Setup_IK.xml");
  MOCAP_TEST_DATA_PATH(mot_path, "ik/opensim-gait2354/OutputReference/subject01_walk1_ik.mot");
  MOCAP_TEST_DATA_PATH(trc_path, "ik/opensim-gait2354/subject01_walk1.trc");
  const KinematicModel model = ApplyOsimIkSetup(ReadOsimModel(osim), setup);
  const MotTable mot = ReadMot(mot_path);
  const TrcFile trc = ReadTrc(trc_path);
  ASSERT_EQ(mot.rows.size(), 73u);
  ASSERT_EQ(mot.columns.size(), 24u);  // time and the 23 coordinates.
  double sum_squared = 0, weighted_squared = 0, weight_sum = 0, max_error = 0;
  std::string worst;
  int count = 0;
  for (int row = 0; row < static_cast<int>(mot.rows.size()); ++row) {
    const Eigen::VectorXd q = ConfigurationFromMotRow(model, mot, row);
    // TRC frame numbers: the walk's Time column is rounded, so frame = time * DataRate (frame 0 at time 0).
    const int frame = static_cast<int>(std::lround(mot.rows[row][0] * trc.markers.FrameRateHz()));
    const std::vector<Eigen::Vector3d> ours = MarkerPositionsInWorld(model, SegmentPosesInWorld(model, q));
    for (int m = 0; m < model.NumMarkers(); ++m) {
      if (model.marker(m).weight == 0) continue;  // OpenSim's IK used the task markers only.
      const auto index = trc.markers.IndexOf(model.marker(m).name);
      if (!index || !trc.markers.At(frame, *index)) continue;
      const double e = (ours[m] - trc.markers.At(frame, *index)->position_in_world).norm();
      sum_squared += e * e;
      weighted_squared += model.marker(m).weight * e * e;
      weight_sum += model.marker(m).weight;
      if (e > max_error) max_error = e, worst = model.marker(m).name;
      ++count;
    }
  }
  const double rms = std::sqrt(sum_squared / count);
  std::cout << "subject01 walk, OpenSim's IK coordinates in our model, " << count << " marker samples: RMS "
            << rms * 1000 << " mm, weighted RMS " << std::sqrt(weighted_squared / weight_sum) * 1000
            << " mm, max " << max_error * 1000 << " mm (" << worst << ")\n";
  // These are OpenSim's own IK residuals (the static test above shows our forward kinematics equal to
  // OpenSim's): 11.6 mm weighted RMS, the acromion markers (weight 0.5, no arms in the model) up to 85 mm.
  // OpenSim's IK minimises the weighted error, so its weighted RMS is held to its threshold for a good IK
  // (RMS < 2 cm). Body-fixed rotations taken in the opposite order give 22 mm: the bound catches that.
  constexpr double kMaxWeightedRmsM = 0.02;
  EXPECT_LT(std::sqrt(weighted_squared / weight_sum), kMaxWeightedRmsM);
  EXPECT_GT(count, 2000);  // 73 frames x 31 task markers, none missing.
}

// The IK solver differentiates the imported chain with Jets: at a walking pose, every marker's derivative
// with respect to every coordinate must match central differences. Step 1e-6 on a chain ~1.5 m long with
// splines of curvature ~0.1 m/rad^2: truncation ~1e-12, rounding ~1e-10; 1e-8 bounds both.
TEST(Osim, ImportedChainDifferentiatesWithJets) {
  MOCAP_TEST_DATA_PATH(osim, "ik/opensim-gait2354/OutputReference/subject01_simbody.osim");
  MOCAP_TEST_DATA_PATH(mot_path, "ik/opensim-gait2354/OutputReference/subject01_walk1_ik.mot");
  const KinematicModel model = ReadOsimModel(osim);
  const MotTable mot = ReadMot(mot_path);
  const Eigen::VectorXd q = ConfigurationFromMotRow(model, mot, 30);
  constexpr int kN = 23;
  ASSERT_EQ(model.nq(), kN);
  using Jet = ceres::Jet<double, kN>;
  std::vector<Jet> qj(kN);
  for (int i = 0; i < kN; ++i) qj[i] = Jet(q[i], i);
  std::vector<Rigid3<Jet>> poses(model.NumJoints());
  ForwardKinematics<Jet>(model, qj.data(), poses.data());
  constexpr double kStep = 1e-6, kTol = 1e-8;
  double max_difference = 0;
  for (int i = 0; i < kN; ++i) {
    Eigen::VectorXd qa = q, qb = q;
    qa[i] += kStep;
    qb[i] -= kStep;
    const auto a = MarkerPositionsInWorld(model, SegmentPosesInWorld(model, qa));
    const auto b = MarkerPositionsInWorld(model, SegmentPosesInWorld(model, qb));
    for (int m = 0; m < model.NumMarkers(); ++m) {
      const Eigen::Matrix<Jet, 3, 1> x = MarkerPositionInWorld<Jet>(model, m, poses.data());
      for (int k = 0; k < 3; ++k) {
        max_difference = std::max(max_difference, std::abs(x[k].v[i] - (a[m][k] - b[m][k]) / (2 * kStep)));
      }
    }
  }
  EXPECT_LT(max_difference, kTol);
}

// The static pose OpenSim's marker placer solved (subject01_static_output.mot: the coordinates in radians
// and the experimental markers it placed the model's markers on): the model's markers in that pose must land
// on those markers, to within the TRC's rounding and the averaging over the placer's time range.
TEST(Osim, OpenSimsStaticPosePutsOurMarkersOnThePlacedMarkers) {
  MOCAP_TEST_DATA_PATH(osim, "ik/opensim-gait2354/OutputReference/subject01_simbody.osim");
  MOCAP_TEST_DATA_PATH(mot_path, "ik/opensim-gait2354/OutputReference/subject01_static_output.mot");
  const KinematicModel model = ReadOsimModel(osim);
  const MotTable mot = ReadMot(mot_path);
  ASSERT_EQ(mot.rows.size(), 1u);
  ASSERT_FALSE(mot.in_degrees);
  const Eigen::VectorXd q = ConfigurationFromMotRow(model, mot, 0);
  const std::vector<Eigen::Vector3d> ours = MarkerPositionsInWorld(model, SegmentPosesInWorld(model, q));
  double sum_squared = 0, max_error = 0;
  int count = 0;
  std::string worst;
  for (int m = 0; m < model.NumMarkers(); ++m) {
    const auto column = std::find(mot.columns.begin(), mot.columns.end(), model.marker(m).name + "_tx");
    if (column == mot.columns.end()) continue;
    const std::size_t c = column - mot.columns.begin();
    const Eigen::Vector3d placed(mot.rows[0][c], mot.rows[0][c + 1], mot.rows[0][c + 2]);
    const double e = (ours[m] - placed).norm();
    sum_squared += e * e;
    if (e > max_error) max_error = e, worst = model.marker(m).name;
    ++count;
  }
  std::cout << "subject01 static pose, " << count << " markers: RMS " << std::sqrt(sum_squared / count) * 1000
            << " mm, max " << max_error * 1000 << " mm (" << worst << ")\n";
  EXPECT_EQ(count, 39);
  // The .osim writes marker locations with 6 significant digits (up to 5e-7 m per axis for locations under
  // 1 m), the .mot angles with 8 decimals (5e-9 rad over a chain ~1.5 m long: ~1e-8 m): 2e-6 m bounds both.
  // A wrong rotation order, offset frame or spline end condition moves markers by millimetres or more.
  constexpr double kMaxStaticErrorM = 2e-6;
  EXPECT_LT(max_error, kMaxStaticErrorM) << worst;
}

}  // namespace
}  // namespace mocap
