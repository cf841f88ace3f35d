#include "sim/session.h"

#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/forward_kinematics.h"
#include "core/io/bvh.h"
#include "core/io/c3d.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/markers_csv.h"
#include "core/io/model_json.h"
#include "core/io/motion_csv.h"
#include "core/io/motion_file.h"
#include "core/io/rig_json.h"
#include "core/io/take_io.h"
#include "sim/marker_set.h"
#include "sim/session_writer.h"
#include "tests/testing/model_builders.h"
#include "tests/testing/test_data.h"

namespace mocap::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A small session: 4 cameras, short takes, every effect of the observation model switched on.
json SmallScenario() {
  return {{"seed", 5},
          {"subject", {{"segment_length_variation", 0.1}, {"marker_offset_variation_m", 0.02}}},
          {"rig", {{"num_cameras", 4}, {"image_size_px", {640, 480}}, {"fx_px", {480, 520}}}},
          {"observation",
           {{"noise_px", 0.2}, {"dropout_rate", 0.01}, {"ghost_rate", 0.1}, {"reflection_rate", 0.01}}},
          {"wand", {{"num_frames", 20}}},
          {"lframe", {{"num_frames", 2}}},
          {"takes",
           {{{"name", "walk_a"}, {"motion", {{"type", "walk"}, {"num_steps", 2}}}},
            {{"name", "walk_b"},
             {"motion", {{"type", "warp"}, {"of", "walk_a"}, {"duration_ratio", 1.2}}},
             {"yaw_deg", 30},
             {"translation_m", {0.3, 0, -0.2}}}}}};
}

SimulationOptions Quiet() {
  SimulationOptions options;
  options.show_progress = false;
  return options;
}

// Simulates in memory and writes the session to dir.
SimulationSummary Simulate(const json& scenario, const fs::path& dir) {
  const SimulatedSession session = SimulateSession(ScenarioFromJson(scenario, "test", ""), Quiet());
  WriteSession(session, dir.string());
  return session.summary;
}

// angles.csv + root.csv as a Motion on the model.
Motion ReadTruthMotion(const fs::path& truth, const KinematicModel& model, double rate) {
  CsvReader root((truth / "root.csv").string());
  std::vector<Eigen::Vector3d> positions;
  while (root.Next()) positions.emplace_back(root.Double(1), root.Double(2), root.Double(3));
  Motion motion(model.JointNames(), static_cast<int>(positions.size()), rate);
  for (int f = 0; f < motion.NumFrames(); ++f) motion.RootPositionInWorld(f) = positions[f];
  CsvReader angles((truth / "angles.csv").string());
  while (angles.Next()) {
    const int f = angles.Int(0);
    const int j = *model.JointIndex(std::string(angles.Field(1)));
    motion.LocalRotation(f, j) =
        Eigen::Quaterniond(angles.Double(2), angles.Double(3), angles.Double(4), angles.Double(5));
  }
  return motion;
}

TEST(Session, TruthMarkersAreForwardKinematicsOfTheTruthAngles) {
  const fs::path dir = testing::ScratchDir("out");
  Simulate(SmallScenario(), dir);
  constexpr double kMaxErrorM = 1e-9;
  for (const char* take : {"walk_a", "walk_b"}) {
    const fs::path truth = dir / "takes" / take / "truth";
    const KinematicModel model = ReadModelJson((truth / "model.json").string());
    const Motion motion = ReadTruthMotion(truth, model, 120);
    const MarkerTrajectories markers = ReadMarkersCsv((truth / "markers.csv").string(), 120);
    ASSERT_EQ(markers.NumFrames(), motion.NumFrames());
    ASSERT_EQ(markers.NumMarkers(), 40);
    for (int f = 0; f < motion.NumFrames(); ++f) {
      const auto fk = MarkerPositionsInWorld(model, SegmentPosesInWorld(model, motion, f));
      for (int i = 0; i < model.NumMarkers(); ++i) {
        const auto& sample = markers.At(f, *markers.IndexOf(model.marker(i).name));
        ASSERT_TRUE(sample.has_value());
        ASSERT_LT((sample->position_in_world - fk[i]).norm(), kMaxErrorM) << take << " frame " << f;
      }
    }
  }
  // The subject is not the template.
  const KinematicModel subject = ReadModelJson((dir / "truth/model.json").string());
  const KinematicModel templ = ReadModelJson((testing::SourceRoot() / "data/models/fullbody.json").string());
  EXPECT_NE(subject.joint(*subject.JointIndex("l_knee")).offset_in_parent,
            templ.joint(*templ.JointIndex("l_knee")).offset_in_parent);
}

TEST(Session, SameSeedGivesByteIdenticalOutput) {
  const fs::path a = testing::ScratchDir("a"), b = testing::ScratchDir("b");
  json scenario = SmallScenario();
  scenario["takes"].erase(1);
  scenario["takes"][0]["motion"]["num_steps"] = 1;
  Simulate(scenario, a);
  Simulate(scenario, b);
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    const fs::path relative = fs::relative(entry.path(), a);
    ASSERT_TRUE(fs::exists(b / relative)) << relative;
    if (relative == "report.json") {
      json ra = ReadJsonFile(entry.path().string()), rb = ReadJsonFile((b / relative).string());
      ra.erase("elapsed_s"), rb.erase("elapsed_s");
      EXPECT_EQ(ra, rb);
    } else {
      EXPECT_EQ(ReadFileToString(entry.path()), ReadFileToString(b / relative)) << relative;
    }
    ++files;
  }
  EXPECT_EQ(files, 24);  // 4 top-level and truth files, 5 per calibration take, 10 for the take.
  // Another seed gives other blobs.
  scenario["seed"] = 6;
  const fs::path c = testing::ScratchDir("c");
  Simulate(scenario, c);
  EXPECT_NE(ReadFileToString(a / "takes/walk_a/obs.csv"), ReadFileToString(c / "takes/walk_a/obs.csv"));
}

TEST(Session, WarpCsvIsMonotoneAndMatchesTakeB) {
  const fs::path dir = testing::ScratchDir("out");
  Simulate(SmallScenario(), dir);
  CsvReader warp((dir / "pairs/walk_a__walk_b/warp.csv").string());
  std::vector<double> a_frame;
  while (warp.Next()) {
    EXPECT_EQ(warp.Int(0), static_cast<int>(a_frame.size()));
    a_frame.push_back(warp.Double(1));
  }
  for (std::size_t b = 1; b < a_frame.size(); ++b) ASSERT_GT(a_frame[b], a_frame[b - 1]);
  const KinematicModel model = ReadModelJson((dir / "takes/walk_a/truth/model.json").string());
  const Motion a = ReadTruthMotion(dir / "takes/walk_a/truth", model, 120);
  const Motion b = ReadTruthMotion(dir / "takes/walk_b/truth", model, 120);
  ASSERT_EQ(static_cast<int>(a_frame.size()), b.NumFrames());
  EXPECT_EQ(a_frame.front(), 0);
  EXPECT_EQ(a_frame.back(), a.NumFrames() - 1);
  // B = R_y(30 deg) * A(a(b)) + t, with A interpolated linearly between its frames.
  const Eigen::Quaterniond r(Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitY()));
  constexpr double kMaxErrorM = 1e-9;
  for (int f = 0; f < b.NumFrames(); ++f) {
    const double x = a_frame[f];
    const int f0 = std::min(static_cast<int>(x), a.NumFrames() - 1), f1 = std::min(f0 + 1, a.NumFrames() - 1);
    const Eigen::Vector3d pa =
        a.RootPositionInWorld(f0) + (x - f0) * (a.RootPositionInWorld(f1) - a.RootPositionInWorld(f0));
    ASSERT_LT((b.RootPositionInWorld(f) - (r * pa + Eigen::Vector3d(0.3, 0, -0.2))).norm(), kMaxErrorM) << f;
  }
}

TEST(Session, NoiseFreeBlobsAreTheTruthMarkersProjectedThroughTheTruthRig) {
  const fs::path dir = testing::ScratchDir("out");
  json scenario = SmallScenario();
  scenario["observation"] = {{"noise_px", 0.0}};
  scenario["takes"].erase(1);
  Simulate(scenario, dir);
  const CameraRig rig = ReadRigJson((dir / "truth/rig.json").string());
  const MarkerTrajectories markers = ReadMarkersCsv((dir / "takes/walk_a/truth/markers.csv").string(), 120);
  CsvReader blobs((dir / "takes/walk_a/truth/blobs.csv").string());
  constexpr double kMaxErrorPx = 1e-9;
  int checked = 0;
  while (blobs.Next()) {
    if (blobs.Field(4) != "marker") continue;
    const Camera& cam = rig.cameras[*rig.IndexOf(std::string(blobs.Field(1)))];
    const auto& sample = markers.At(blobs.Int(0), *markers.IndexOf(std::string(blobs.Field(5))));
    const Eigen::Vector2d projected = *cam.Project(sample->position_in_world);
    ASSERT_LT((Eigen::Vector2d(blobs.Double(2), blobs.Double(3)) - projected).norm(), kMaxErrorPx);
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST(Session, TruthAccountsForEveryMarkerInEveryCameraFrame) {
  const fs::path dir = testing::ScratchDir("out");
  json scenario = SmallScenario();
  scenario["takes"].erase(1);
  const SimulationSummary summary = Simulate(scenario, dir);
  const fs::path truth = dir / "takes/walk_a/truth";
  std::map<std::tuple<int, std::string, std::string>, int> count;
  std::map<std::string, int> kinds, reasons;
  CsvReader blobs((truth / "blobs.csv").string());
  while (blobs.Next()) {
    ++kinds[std::string(blobs.Field(4))];
    std::string list(blobs.Field(5));
    for (std::size_t start = 0; !list.empty() && start <= list.size();) {
      const std::size_t end = std::min(list.find(';', start), list.size());
      ++count[{blobs.Int(0), std::string(blobs.Field(1)), list.substr(start, end - start)}];
      start = end + 1;
    }
  }
  CsvReader hidden((truth / "hidden.csv").string());
  while (hidden.Next()) {
    ++reasons[std::string(hidden.Field(3))];
    ++count[{hidden.Int(0), std::string(hidden.Field(1)), std::string(hidden.Field(2))}];
  }
  const Take take = ReadTake((dir / "takes/walk_a").string());
  EXPECT_EQ(count.size(), static_cast<std::size_t>(take.num_frames) * 4 * 40);
  for (const auto& [key, n] : count) ASSERT_EQ(n, 1);
  // Every effect happened and the report's counts are the truth's.
  const json counts = ReadJsonFile((dir / "report.json").string())["takes"]["walk_a"]["counts"];
  ASSERT_EQ(summary.takes.size(), 1u);
  EXPECT_EQ(summary.takes[0].second.counts.occluded, counts["occluded"].get<int>());
  EXPECT_GT(reasons["occluded"], 0);
  EXPECT_GT(reasons["dropped"], 0);
  EXPECT_GT(kinds["ghost"], 0);
  EXPECT_EQ(reasons["occluded"], counts["occluded"].get<int>());
  EXPECT_EQ(reasons["dropped"], counts["dropped_markers"].get<int>());
  EXPECT_EQ(kinds["ghost"], counts["ghosts"].get<int>());
  EXPECT_EQ(kinds["merged"], counts["merged_blobs"].get<int>());
  EXPECT_EQ(kinds["reflection"], counts["reflection_blobs"].get<int>());
}

TEST(Session, InMemorySessionIsWhatTheFilesHold) {
  json scenario = SmallScenario();
  scenario["takes"].erase(1);
  const SimulatedSession session = SimulateSession(ScenarioFromJson(scenario, "test", ""), Quiet());
  EXPECT_EQ(session.summary.termination, Termination::kConverged);
  EXPECT_TRUE(session.summary.IsUsable());
  ASSERT_TRUE(session.wand && session.lframe);
  ASSERT_EQ(session.takes.size(), 1u);
  const SimulatedTake& walk = session.takes[0];
  EXPECT_EQ(walk.name, "walk_a");
  EXPECT_EQ(walk.capture.markers.NumFrames(), walk.motion.NumFrames());
  EXPECT_EQ(walk.capture.observed.blobs.size(), walk.capture.observed.take.observations.size());
  const fs::path dir = testing::ScratchDir("out");
  WriteSession(session, dir.string());
  const Take take = ReadTake((dir / "takes/walk_a").string());
  const Take& in_memory = walk.capture.observed.take;
  ASSERT_EQ(take.observations.size(), in_memory.observations.size());
  for (std::size_t i = 0; i < take.observations.size(); ++i) {
    ASSERT_EQ(take.observations.FrameOf(i), in_memory.observations.FrameOf(i));
    ASSERT_EQ(take.observations[i].pixel_px, in_memory.observations[i].pixel_px);  // Shortest round trip.
  }
  const json report = ReadJsonFile((dir / "report.json").string());
  EXPECT_EQ(report["termination"], "converged");
  EXPECT_EQ(report["takes"]["walk_a"]["motion"], "walk");
  EXPECT_EQ(report["calibration"]["wand"]["num_observations"].get<std::int64_t>(),
            static_cast<std::int64_t>(session.wand->observed.take.observations.size()));
}

TEST(Session, EveryOutputReadsBackWithTheProjectsReaders) {
  const fs::path dir = testing::ScratchDir("out");
  Simulate(SmallScenario(), dir);
  EXPECT_EQ(ReadRigJson((dir / "truth/rig.json").string()).NumCameras(), 4);
  EXPECT_EQ(ReadModelJson((dir / "truth/model.json").string()).NumMarkers(), 40);
  for (const char* take : {"calibration/wand", "calibration/lframe", "takes/walk_a", "takes/walk_b"}) {
    const Take t = ReadTake((dir / take).string());
    EXPECT_GT(t.observations.size(), 0u) << take;
    for (const Observation2d& o : t.observations) ASSERT_EQ(o.label, Observation2d::kUnlabelled);
    EXPECT_TRUE(t.labels.empty());
  }
  const fs::path truth = dir / "takes/walk_a/truth";
  const MarkerTrajectories csv = ReadMarkersCsv((truth / "markers.csv").string(), 120);
  const C3dFile c3d = ReadC3d((truth / "markers.c3d").string());
  ASSERT_EQ(c3d.points.NumFrames(), csv.NumFrames());
  ASSERT_EQ(c3d.points.NumMarkers(), csv.NumMarkers());
  EXPECT_NEAR(c3d.points.FrameRateHz(), 120, 1e-9);
  // C3D stores 32-bit floats in mm, markers.csv shortest round-trip doubles. Below 4096 mm a float's ulp is
  // 2^-12 mm = 2.4e-7 m and rounding costs half of it; one full ulp per coordinate (a factor 2 to spare),
  // sqrt(3) of that per point.
  constexpr double kMaxC3dRoundingM = 4.3e-7;
  for (int f = 0; f < csv.NumFrames(); ++f) {
    for (int m = 0; m < csv.NumMarkers(); ++m) {
      ASSERT_EQ(c3d.points.At(f, m).has_value(), csv.At(f, m).has_value()) << f << ", " << m;
      if (!csv.At(f, m)) continue;
      ASSERT_LT(csv.At(f, m)->position_in_world.cwiseAbs().maxCoeff(), 4.0);
      ASSERT_LT((c3d.points.At(f, m)->position_in_world - csv.At(f, m)->position_in_world).norm(),
                kMaxC3dRoundingM)
          << f << ", " << m;
    }
  }
  // The BVH plays the same motion: its joints are where the truth model's are.
  const KinematicModel model = ReadModelJson((truth / "model.json").string());
  const Motion motion = ReadTruthMotion(truth, model, 120);
  EXPECT_EQ(
      ReadMotionCsv((truth / "angles.csv").string(), (truth / "root.csv").string(), model.JointNames(), 120)
          .NumFrames(),
      motion.NumFrames());
  const MotionFile bvh = ReadBvh((truth / "motion.bvh").string());
  ASSERT_EQ(bvh.motion.NumFrames(), motion.NumFrames());
  constexpr double kMaxBvhErrorM = 1e-8;  // Degrees and Euler angles in text: ~1e-12 rad.
  for (int f : {0, 50, motion.NumFrames() - 1}) {
    const auto expected = JointPositionsInWorld(model, motion, f);
    const auto actual = JointPositionsInWorld(bvh.model, bvh.motion, f);
    for (int j = 0; j < model.NumJoints(); ++j) {
      const auto k = bvh.model.JointIndex(model.joint(j).name);
      ASSERT_TRUE(k.has_value()) << model.joint(j).name;
      EXPECT_LT((actual[*k] - expected[j]).norm(), kMaxBvhErrorM) << model.joint(j).name;
    }
  }
  // obs.csv and blobs.csv list the same blobs in the same order.
  const Take t = ReadTake((dir / "takes/walk_a").string());
  CsvReader blobs((truth / "blobs.csv").string());
  std::size_t row = 0;
  while (blobs.Next()) {
    ASSERT_LT(row, t.observations.size());
    ASSERT_EQ(blobs.Double(2), t.observations[row].pixel_px.x());
    ++row;
  }
  EXPECT_EQ(row, t.observations.size());
}

TEST(Session, ProblemsAreWarningsOrErrors) {
  const fs::path dir = testing::ScratchDir("out");
  // A rig whose second camera sits inside the volume looking away: warnings, the capture still runs.
  CameraRig rig = GenerateRig(RigOptions{.num_cameras = 3}, 1);
  rig.cameras[1].cam_from_world = LookAt({0, 1, 1}, {0, 1, 8});
  rig.cameras[2].cam_from_world = LookAt({0, 1, 9}, {0, 1, 20});
  WriteRigJson((dir / "bad_rig.json").string(), rig);
  json scenario = SmallScenario();
  scenario["rig"] = {{"file", (dir / "bad_rig.json").string()}};
  scenario["takes"].erase(1);
  const SimulationSummary summary = Simulate(scenario, dir / "capture");
  const std::string warnings = json(summary.warnings).dump();
  EXPECT_NE(warnings.find("cam02 is inside the capture volume"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("cam03 sees no part of the capture volume"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("camera cam03 sees no marker"), std::string::npos) << warnings;
  EXPECT_EQ(ReadJsonFile((dir / "capture/report.json").string())["warnings"], json(summary.warnings));
  // An unknown joint stops the run with its name, as an error in the scenario's take.
  scenario = SmallScenario();
  scenario["takes"] = {{{"name", "rom"}, {"motion", {{"type", "rom"}, {"joints", {"l_knee", "l_elbw"}}}}}};
  try {
    Simulate(scenario, dir / "rom");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(":takes[0].motion: range of motion: unknown joint 'l_elbw'"),
              std::string::npos)
        << e.what();
  }
  // A missing motion file names the take.
  scenario["takes"] = {{{"name", "f"}, {"motion", {{"type", "file"}, {"path", "missing.bvh"}}}}};
  EXPECT_THROW(Simulate(scenario, dir / "file"), Error);
}

TEST(Session, FromFileMarkersFollowTheJointsOfCmu131) {
  MOCAP_TEST_DATA_PATH(bvh_path, "motion/cmu-131-bvh/131_01.bvh");
  const fs::path dir = testing::ScratchDir("out");
  json scenario = {
      {"rig", {{"num_cameras", 2}}},
      {"wand", {{"enabled", false}}},
      {"lframe", {{"enabled", false}}},
      {"takes",
       {{{"name", "cmu"},
         {"motion", {{"type", "file"}, {"path", bvh_path}, {"first_frame", 400}, {"num_frames", 40}}}}}}};
  Simulate(scenario, dir);
  const MotionFile file = ReadMotionFile(bvh_path);
  const KinematicModel model =
      ApplyMarkerSet(file.model, (testing::SourceRoot() / "data/markersets/cmu.json").string());
  const MarkerTrajectories markers = ReadMarkersCsv((dir / "takes/cmu/truth/markers.csv").string(), 120);
  ASSERT_EQ(markers.NumFrames(), 40);
  ASSERT_EQ(markers.NumMarkers(), 40);
  constexpr double kMaxErrorM = 1e-9;
  for (int f = 0; f < 40; ++f) {
    const auto poses = SegmentPosesInWorld(model, file.motion, 400 + f);
    for (int i = 0; i < model.NumMarkers(); ++i) {
      const Marker& m = model.marker(i);
      const Eigen::Vector3d p = markers.At(f, *markers.IndexOf(m.name))->position_in_world;
      // Where the file's segment puts the marker, and at a fixed distance from the segment's joint.
      ASSERT_LT((p - poses[m.segment] * m.offset_in_segment).norm(), kMaxErrorM) << m.name;
      ASSERT_NEAR((p - poses[m.segment].translation).norm(), m.offset_in_segment.norm(), kMaxErrorM);
    }
  }
  // The subject walks: the pelvis markers move.
  const int lasi = *markers.IndexOf("LASI");
  EXPECT_GT((markers.At(39, lasi)->position_in_world - markers.At(0, lasi)->position_in_world).norm(), 0.1);
}

TEST(Session, CmuMarkerSetSitsOutsideTheCapsules) {
  MOCAP_TEST_DATA_PATH(bvh_path, "motion/cmu-131-bvh/131_01.bvh");
  const KinematicModel model = ApplyMarkerSet(ReadMotionFile(bvh_path).model,
                                              (testing::SourceRoot() / "data/markersets/cmu.json").string());
  EXPECT_EQ(model.NumMarkers(), 40);
  const Motion rest(model.JointNames(), 1, 1.0);
  const auto poses = SegmentPosesInWorld(model, rest, 0);
  const auto markers = MarkerPositionsInWorld(model, poses);
  // Every marker's centre is outside every capsule, and its whole ball outside its own segment's (at rest the
  // wrist markers touch the thighs).
  auto m_segment = [&](int i) { return model.marker(i).segment; };
  for (int i = 0; i < model.NumMarkers(); ++i) {
    for (int j = 0; j < model.NumJoints(); ++j) {
      const auto& c = model.joint(j).capsule;
      if (!c) continue;
      const Eigen::Vector3d a = poses[j] * c->from_in_segment, b = poses[j] * c->to_in_segment;
      const double t =
          std::clamp((markers[i] - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-30), 0.0, 1.0);
      EXPECT_GT((a + t * (b - a) - markers[i]).norm(),
                c->radius_m + (m_segment(i) == j ? 0.5 * model.marker(i).diameter_m : 0.0))
          << model.marker(i).name << " in " << model.joint(j).name;
    }
  }
}

TEST(Session, MarkerSetErrorsNameTheEntry) {
  const fs::path dir = testing::ScratchDir("out");
  const KinematicModel skeleton("s", {testing::MakeJoint("Hips", -1, JointType::kFree)});
  WriteJsonFile((dir / "set.json").string(),
                {{"format", "mocap-markerset/1"},
                 {"markers", {{{"name", "A"}, {"segment", "Hipz"}, {"offset_m", {0, 0, 0}}}}}});
  try {
    ApplyMarkerSet(skeleton, (dir / "set.json").string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("markers[0].segment"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Hipz"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mocap::sim

namespace mocap::sim {
namespace {

TEST(Session, ImagesShowTheBlobsOfEachCameraFrame) {
  const fs::path dir = testing::ScratchDir("out");
  json scenario = {{"rig", {{"num_cameras", 2}, {"image_size_px", {320, 240}}, {"fx_px", {240, 260}}}},
                   {"wand", {{"enabled", false}}},
                   {"lframe", {{"enabled", false}}},
                   {"images", {{"enabled", true}, {"every_n_frames", 3}}},
                   {"takes", {{{"name", "still"}, {"motion", {{"type", "static"}, {"duration_s", 0.05}}}}}}};
  std::map<std::string, Image8> images;
  const SimulatedSession session = SimulateSession(ScenarioFromJson(scenario, "test", ""), Quiet());
  SessionWriteOptions options;
  options.write_image = [&](const std::string& path, const Image8& image) { images[path] = image; };
  WriteSession(session, dir.string(), options);
  // 7 frames, every third: frames 0, 3 and 6 of both cameras.
  ASSERT_EQ(images.size(), 6u);
  const std::string first = (dir / "takes/still/images/cam01/000000.png").string();
  ASSERT_TRUE(images.count(first));
  ASSERT_TRUE(images.count((dir / "takes/still/images/cam02/000006.png").string()));
  const Image8& image = images[first];
  EXPECT_EQ(image.width, 320);
  EXPECT_EQ(image.height, 240);
  // Each blob of frame 0 is bright in the image; the corner is background.
  const Take take = ReadTake((dir / "takes/still").string());
  int blobs = 0;
  for (const Observation2d& o : take.observations.Frame(0)) {
    if (o.camera != 0) continue;
    const int x = static_cast<int>(std::lround(o.pixel_px.x())),
              y = static_cast<int>(std::lround(o.pixel_px.y()));
    EXPECT_GT(image.At(x, y), 100) << x << ", " << y;
    ++blobs;
  }
  EXPECT_GT(blobs, 10);
  EXPECT_LT(image.At(0, 0), 30);
  // Without a writer, images cannot be produced.
  EXPECT_THROW(WriteSession(session, dir.string()), std::invalid_argument);
}

}  // namespace
}  // namespace mocap::sim
