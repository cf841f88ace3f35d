#include "sim/capture.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/forward_kinematics.h"
#include "core/io/bvh.h"
#include "core/io/c3d.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/markers_csv.h"
#include "core/io/model_json.h"
#include "core/io/motion_csv.h"
#include "core/io/motion_file.h"
#include "core/io/number_format.h"
#include "core/io/rig_json.h"
#include "core/io/take_io.h"
#include "core/progress.h"
#include "sim/random.h"

namespace mocap::sim {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct TakeMotion {
  KinematicModel model;
  Motion motion;
  bool subject_model = true;         // The scenario's subject (soft tissue applies).
  std::vector<double> warp_a_frame;  // For warps.
};

Motion BuildProcedural(const MotionSpec& spec, const KinematicModel& model, double rate) {
  const std::string& t = spec.type;
  if (t == "static") return StaticPose(model, spec.static_pose, rate);
  if (t == "walk") return Walk(model, spec.walk, rate);
  if (t == "hops") return Hops(model, spec.hops, rate);
  if (t == "jumping_jacks") return JumpingJacks(model, spec.jumping_jacks, rate);
  if (t == "steps_in_place") return StepsInPlace(model, spec.steps_in_place, rate);
  if (t == "squats") return Squats(model, spec.squats, rate);
  if (t == "knee_to_elbow") return KneeToElbow(model, spec.knee_to_elbow, rate);
  if (t == "arm_circles") return ArmCircles(model, spec.arm_circles, rate);
  if (t == "rom") {
    StaticOptions base_options;
    base_options.duration_s = 1.0 / rate;
    return RangeOfMotion(model, StaticPose(model, base_options, rate), spec.rom);
  }
  if (t == "sequence") {
    std::vector<Motion> parts;
    for (const MotionSpec& part : spec.parts) {
      MOCAP_CHECK(part.type != "warp" && part.type != "file", "sequence parts must be procedural motions");
      parts.push_back(BuildProcedural(part, model, rate));
    }
    return Sequence(parts, spec.blend_s);
  }
  throw std::invalid_argument("motion type '" + t + "' is not a procedural motion");
}

// Capsules along the bones, for skeletons (files) without body shape: from each joint to its child (the
// longest child offset), radius 12% of the length within [0.02, 0.07] m.
std::vector<Joint> WithBoneCapsules(const KinematicModel& model) {
  std::vector<Joint> joints = model.joints();
  for (int j = 0; j < model.NumJoints(); ++j) {
    Eigen::Vector3d longest = Eigen::Vector3d::Zero();
    for (int c : model.Children(j)) {
      if (model.joint(c).offset_in_parent.norm() > longest.norm()) longest = model.joint(c).offset_in_parent;
    }
    if (longest.norm() > 0.03)
      joints[j].capsule = Capsule{{0, 0, 0}, longest, std::clamp(0.12 * longest.norm(), 0.02, 0.07)};
  }
  return joints;
}

void WriteBlobTruth(const fs::path& dir, const SynthesizedTake& st,
                    const std::vector<std::string>& point_names,
                    const std::vector<std::string>& segment_names) {
  std::string blobs = "frame,camera,x_px,y_px,kind,markers,true_x_px,true_y_px,reflection\n";
  for (std::size_t i = 0; i < st.blobs.size(); ++i) {
    const Observation2d& o = st.take.observations[i];
    const BlobTruth& b = st.blobs[i];
    std::string markers;
    for (std::size_t k = 0; k < b.points.size(); ++k) markers += (k ? ";" : "") + point_names[b.points[k]];
    blobs += std::to_string(o.frame) + "," + st.take.cameras[o.camera] + "," + FormatDouble(o.pixel_px.x()) +
             "," + FormatDouble(o.pixel_px.y()) + "," + BlobKindName(b.kind) + "," + markers + "," +
             FormatDouble(b.true_pixel_px.x()) + "," + FormatDouble(b.true_pixel_px.y()) + "," +
             (b.reflection_id >= 0 ? std::to_string(b.reflection_id) : "") + "\n";
  }
  WriteFileAtomically(dir / "blobs.csv", blobs);
  std::string hidden = "frame,camera,marker,reason,occluder\n";
  for (const HiddenTruth& h : st.hidden) {
    hidden += std::to_string(h.frame) + "," + st.take.cameras[h.camera] + "," + point_names[h.point] + "," +
              HiddenReasonName(h.reason) + "," +
              (h.occluder_segment >= 0 ? segment_names.at(h.occluder_segment) : "") + "\n";
  }
  WriteFileAtomically(dir / "hidden.csv", hidden);
}

json CountsJson(const ObservationCounts& c) {
  auto rate = [](std::int64_t n, std::int64_t d) { return d > 0 ? static_cast<double>(n) / d : 0.0; };
  const std::int64_t blobs = c.single_blobs + c.merged_blobs;
  return {{"marker_camera_frames", c.point_views},
          {"behind", c.behind},
          {"outside", c.outside},
          {"occluded", c.occluded},
          {"occluded_fraction", rate(c.occluded, c.point_views)},
          {"single_blobs", c.single_blobs},
          {"merged_blobs", c.merged_blobs},
          {"merged_markers", c.merged_points},
          {"dropped_blobs", c.dropped_blobs},
          {"dropped_markers", c.dropped_points},
          {"dropout_fraction", rate(c.dropped_blobs, blobs)},
          {"ghosts", c.ghosts},
          {"ghosts_per_camera_frame", rate(c.ghosts, c.camera_frames)},
          {"reflections_started", c.reflections_started},
          {"reflection_blobs", c.reflection_blobs},
          {"camera_frames", c.camera_frames}};
}

// Warnings about what the cameras saw in one take.
void VisibilityWarnings(const std::string& what, const SynthesizedTake& st,
                        const std::vector<std::string>& names, int num_points,
                        std::vector<std::string>* warnings) {
  for (std::size_t c = 0; c < st.marker_blobs_per_camera.size(); ++c) {
    if (st.marker_blobs_per_camera[c] == 0)
      warnings->push_back(what + ": camera " + st.take.cameras[c] + " sees no marker");
  }
  // A marker recorded by fewer than two cameras per frame on average cannot be triangulated most of the time.
  std::vector<std::int64_t> seen(num_points, 0);
  for (const BlobTruth& b : st.blobs) {
    for (int p : b.points) ++seen[p];
  }
  std::string few;
  for (int p = 0; p < num_points; ++p) {
    if (seen[p] < 2 * static_cast<std::int64_t>(st.take.num_frames))
      few += (few.empty() ? "" : ", ") + names[p];
  }
  if (!few.empty()) {
    warnings->push_back(what + ": recorded by fewer than two cameras per frame on average: " + few);
  }
}

std::vector<WorldCapsule> Occluders(const KinematicModel& model, const std::vector<Rigid3d>& poses) {
  std::vector<WorldCapsule> out;
  for (int j = 0; j < model.NumJoints(); ++j) {
    if (const auto& c = model.joint(j).capsule) {
      if (c->radius_m > 0)
        out.push_back({poses[j] * c->from_in_segment, poses[j] * c->to_in_segment, c->radius_m, j});
    }
  }
  return out;
}

void RenderImages(const Scenario& s, const CaptureOptions& options, const CameraRig& rig,
                  const SynthesizedTake& st, const fs::path& dir, const std::string& stream) {
  std::mt19937_64 rng = StreamRng(s.seed, stream + "/images");
  const ImageRenderOptions& ro = s.images.render;
  std::vector<int> rendered(rig.NumCameras(), 0);
  std::size_t i = 0;
  for (int f = 0; f < st.take.num_frames; ++f) {
    for (int c = 0; c < rig.NumCameras(); ++c) {
      std::vector<Disc> discs;
      for (; i < st.blobs.size() && st.take.observations[i].frame == f && st.take.observations[i].camera == c;
           ++i) {
        const BlobTruth& b = st.blobs[i];
        double d = b.diameter_px;
        if (b.kind == BlobKind::kGhost) d = Uniform(rng, ro.ghost_diameter_min_px, ro.ghost_diameter_max_px);
        if (b.kind == BlobKind::kReflection) {
          std::mt19937_64 r = StreamRng(s.seed, stream + "/reflection/" + std::to_string(b.reflection_id));
          d = Uniform(r, ro.ghost_diameter_min_px, ro.ghost_diameter_max_px);
        }
        discs.push_back({st.take.observations[i].pixel_px, d});
      }
      if (f % s.images.every_n_frames != 0) continue;
      if (s.images.max_frames >= 0 && rendered[c] >= s.images.max_frames) continue;
      ++rendered[c];
      const Camera& cam = rig.cameras[c];
      char name[32];
      std::snprintf(name, sizeof(name), "%06d.png", f);
      fs::create_directories(dir / cam.name);
      options.write_image((dir / cam.name / name).string(),
                          RenderDiscs(cam.width_px, cam.height_px, discs, ro, rng));
    }
  }
}

}  // namespace

KinematicModel ApplyMarkerSet(const KinematicModel& skeleton, const std::string& markerset_path) {
  const json set = ReadJsonFile(markerset_path);
  const JsonCursor root(set, markerset_path);
  if (root["format"].String() != "mocap-markerset/1") root["format"].Fail("expected \"mocap-markerset/1\"");
  std::vector<Joint> joints = skeleton.joints();
  bool any_capsule = false;
  if (root.Has("capsules")) {
    const JsonCursor caps = root["capsules"];
    for (std::size_t i = 0; i < caps.Size(); ++i) {
      const std::string segment = caps[i]["segment"].String();
      const auto j = skeleton.JointIndex(segment);
      if (!j)
        caps[i]["segment"].Fail("unknown segment '" + segment +
                                "' (not a joint of the motion file's skeleton)");
      joints[*j].capsule =
          Capsule{caps[i]["from_m"].Vector3(), caps[i]["to_m"].Vector3(), caps[i]["radius_m"].Double()};
      any_capsule = true;
    }
  }
  KinematicModel with_capsules(skeleton.Name(), any_capsule ? joints : WithBoneCapsules(skeleton));
  json model_json = ModelToJson(with_capsules);
  model_json["markers"] = root["markers"].value();
  // The model reader checks each marker (segment exists, numbers finite) and names the entry.
  return ModelFromJson(model_json, markerset_path);
}

std::string CaptureSummary::BriefReport() const {
  std::ostringstream out;
  out << "simulated " << report.value("scenario", std::string()) << " (seed " << report.value("seed", 0ULL)
      << ", " << report["rig"].value("num_cameras", 0) << " cameras) in " << elapsed_s << " s\n";
  for (const auto& [name, take] : report["takes"].items()) {
    out << "  " << name << ": " << take.value("num_frames", 0) << " frames, "
        << take.value("num_observations", 0) << " blobs\n";
  }
  for (const std::string& w : warnings) out << "  warning: " << w << "\n";
  return out.str();
}

namespace {

// RunCapture's work; `place` follows it through the scenario ("rig", "takes[2]") for RunCapture's errors.
CaptureSummary RunCaptureAt(const Scenario& s, const std::string& out_dir, const CaptureOptions& options,
                            std::string& place) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir(out_dir);
  CaptureSummary summary;
  std::vector<std::string>& warnings = summary.warnings;
  json report = {{"command", "simulate"}, {"scenario", s.name}, {"seed", s.seed}};

  // Subject and rig.
  const KinematicModel template_model = ReadModelJson(ResolvePath(s.model, s.base_dir, "subject.model"));
  place = "subject";
  const Subject subject = MakeSubject(template_model, s.subject, s.seed);
  place = "rig";
  const CameraRig rig = s.rig_file.empty() ? GenerateRig(s.rig, s.seed)
                                           : ReadRigJson(ResolvePath(s.rig_file, s.base_dir, "rig.file"));
  for (const std::string& w : RigWarnings(rig, s.volume_min_m, s.volume_max_m))
    warnings.push_back("rig: " + w);
  WriteJsonFile((dir / "scenario.json").string(), ScenarioToJson(s));
  WriteRigJson((dir / "truth" / "rig.json").string(), rig);
  WriteModelJson((dir / "truth" / "model.json").string(), subject.model);
  {
    double lo = 1e9, hi = 0, max_marker = 0;
    for (double f : subject.segment_scale) lo = std::min(lo, f), hi = std::max(hi, f);
    for (int i = 0; i < subject.model.NumMarkers(); ++i) {
      const Marker& m = subject.model.marker(i);
      const Marker& t = template_model.marker(i);
      max_marker = std::max(
          max_marker, (m.offset_in_segment - t.offset_in_segment * subject.segment_scale[m.segment]).norm());
    }
    report["subject"] = {{"template", template_model.Name()},
                         {"num_joints", subject.model.NumJoints()},
                         {"num_markers", subject.model.NumMarkers()},
                         {"segment_scale_min", lo},
                         {"segment_scale_max", hi},
                         {"max_marker_displacement_m", max_marker}};
  }
  report["rig"] = {{"num_cameras", rig.NumCameras()},
                   {"source", s.rig_file.empty() ? "generated" : s.rig_file}};

  // Calibration captures.
  auto capture_points = [&](const std::string& what, const PointTrack& track, const fs::path& take_dir) {
    ObservationSynthesizer synth(rig, s.observation, s.frame_rate_hz, s.seed, what);
    MarkerTrajectories truth(track.names, track.NumFrames(), s.frame_rate_hz);
    for (int f = 0; f < track.NumFrames(); ++f) {
      synth.AddFrame(track.frames[f], track.diameters_m, {});
      for (std::size_t i = 0; i < track.names.size(); ++i)
        truth.Set(f, static_cast<int>(i), {track.frames[f][i], {}, {}});
    }
    SynthesizedTake st = synth.Finish();
    WriteTake(take_dir.string(), st.take);
    WriteMarkersCsv((take_dir / "truth" / "markers.csv").string(), truth);
    WriteBlobTruth(take_dir / "truth", st, track.names, {});
    VisibilityWarnings(what, st, track.names, static_cast<int>(track.names.size()), &warnings);
    json r = {{"num_frames", st.take.num_frames},
              {"num_observations", st.take.observations.size()},
              {"counts", CountsJson(st.counts)}};
    return r;
  };
  json calibration = json::object();
  place = "observation";
  s.observation.Check();
  place = "wand";
  if (s.wand_enabled) {
    WandOptions wand = s.wand;
    wand.volume_min_m = s.volume_min_m + Eigen::Vector3d(0.3, 0.2, 0.3);
    wand.volume_max_m = s.volume_max_m - Eigen::Vector3d(0.3, 0.1, 0.3);
    calibration["wand"] = capture_points("calibration/wand", WandWave(wand, s.frame_rate_hz, s.seed),
                                         dir / "calibration" / "wand");
  }
  place = "lframe";
  if (s.lframe_enabled) {
    calibration["lframe"] =
        capture_points("calibration/lframe", LFrame(s.lframe), dir / "calibration" / "lframe");
  }
  report["calibration"] = calibration;

  // Takes.
  std::map<std::string, TakeMotion> built;
  json takes = json::object();
  for (std::size_t t = 0; t < s.takes.size(); ++t) {
    const TakeSpec& spec = s.takes[t];
    place = "takes[" + std::to_string(t) + "].motion";
    TakeMotion tm{subject.model, Motion(), true, {}};
    const MotionSpec& m = spec.motion;
    const std::string where = "take '" + spec.name + "'";
    if (m.type == "warp") {
      const TakeMotion& a = built.at(m.warp_of);
      WarpedMotion w = TimeWarp(a.motion, m.warp);
      tm = {a.model, std::move(w.motion), a.subject_model, std::move(w.a_frame)};
    } else if (m.type == "file") {
      const MotionFile file = ReadMotionFile(
          ResolvePath(m.path, s.base_dir, where + " motion.path"),
          m.skeleton.empty() ? "" : ResolvePath(m.skeleton, s.base_dir, where + " motion.skeleton"));
      tm.model =
          ApplyMarkerSet(file.model, ResolvePath(m.markerset, s.base_dir, where + " motion.markerset"));
      tm.subject_model = false;
      const int first = m.first_frame;
      MOCAP_CHECK(first >= 0 && first < file.motion.NumFrames(),
                  where << ": first_frame " << first << " outside the file's " << file.motion.NumFrames()
                        << " frames");
      const int available = file.motion.NumFrames() - first;
      const int count = m.num_frames < 0 ? available : std::min(m.num_frames, available);
      // Resample the file's frames [first, first + count) to the scenario's frame rate.
      const double ratio = file.motion.FrameRateHz() / s.frame_rate_hz;
      const int n = static_cast<int>(std::floor((count - 1) / ratio)) + 1;
      std::vector<double> frames;
      for (int b = 0; b < n; ++b) frames.push_back(first + b * ratio);
      tm.motion = SampleMotion(file.motion, frames);
      tm.motion.SetFrameRateHz(s.frame_rate_hz);
    } else {
      tm.motion = BuildProcedural(m, subject.model, s.frame_rate_hz);
    }
    place = "takes[" + std::to_string(t) + "]";
    if (spec.scale != 1) {
      tm.model = ScaleModel(tm.model, spec.scale);
      tm.motion = ScaleMotion(tm.motion, spec.scale);
    }
    if (spec.yaw_deg != 0 || spec.translation_m != Eigen::Vector3d::Zero()) {
      tm.motion = RotateTranslate(tm.motion, spec.yaw_deg, spec.translation_m);
    }
    const KinematicModel& model = tm.model;
    const Motion& motion = tm.motion;
    const fs::path take_dir = dir / "takes" / spec.name;
    const std::string stream = "take/" + spec.name;
    ObservationSynthesizer synth(rig, s.observation, s.frame_rate_hz, s.seed, stream);
    MarkerTrajectories truth(model.MarkerNames(), motion.NumFrames(), s.frame_rate_hz);
    std::vector<double> diameters;
    for (const Marker& mk : model.markers()) diameters.push_back(mk.diameter_m);
    std::vector<Rigid3d> poses(model.NumJoints());
    const bool soft = tm.subject_model && subject.HasSoftTissue() && spec.scale == 1;
    Progress progress("simulate " + spec.name, motion.NumFrames(), "frames", options.show_progress ? -1 : 0);
    for (int f = 0; f < motion.NumFrames(); ++f) {
      SegmentPosesInWorld<double>(model, motion.RootPositionInWorld(f), motion.FrameRotations(f),
                                  poses.data());
      const std::vector<Eigen::Vector3d> markers =
          soft ? subject.SkinMarkerPositions(poses, motion.TimeS(f)) : MarkerPositionsInWorld(model, poses);
      synth.AddFrame(markers, diameters, Occluders(model, poses));
      for (int i = 0; i < model.NumMarkers(); ++i) truth.Set(f, i, {markers[i], {}, {}});
      progress.Add();
    }
    progress.Finish();
    SynthesizedTake st = synth.Finish();
    WriteTake(take_dir.string(), st.take);
    const fs::path truth_dir = take_dir / "truth";
    WriteMarkersCsv((truth_dir / "markers.csv").string(), truth);
    WriteC3d((truth_dir / "markers.c3d").string(), C3dFromMarkers(truth));
    WriteMotionCsv((truth_dir / "angles.csv").string(), (truth_dir / "root.csv").string(), motion);
    WriteBvh((truth_dir / "motion.bvh").string(), model, motion);
    WriteModelJson((truth_dir / "model.json").string(), model);
    WriteBlobTruth(truth_dir, st, model.MarkerNames(), model.JointNames());
    VisibilityWarnings(where, st, model.MarkerNames(), model.NumMarkers(), &warnings);
    if (s.images.enabled) RenderImages(s, options, rig, st, take_dir / "images", stream);
    if (m.type == "warp") {
      std::string warp = "b_frame,a_frame\n";
      for (std::size_t b = 0; b < tm.warp_a_frame.size(); ++b) {
        warp += std::to_string(b) + "," + FormatDouble(tm.warp_a_frame[b]) + "\n";
      }
      WriteFileAtomically(dir / "pairs" / (m.warp_of + "__" + spec.name) / "warp.csv", warp);
    }
    takes[spec.name] = {{"motion", m.type},
                        {"num_frames", motion.NumFrames()},
                        {"duration_s", (motion.NumFrames() - 1) / s.frame_rate_hz},
                        {"num_markers", model.NumMarkers()},
                        {"num_observations", st.take.observations.size()},
                        {"counts", CountsJson(st.counts)}};
    built.emplace(spec.name, std::move(tm));
  }
  report["takes"] = takes;
  report["warnings"] = warnings;
  report["errors"] = json::array();
  summary.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report["elapsed_s"] = summary.elapsed_s;
  WriteJsonFile((dir / "report.json").string(), report);
  summary.report = report;
  return summary;
}

}  // namespace

CaptureSummary RunCapture(const Scenario& s, const std::string& out_dir, const CaptureOptions& options) {
  // The caller's options are not the scenario's content.
  MOCAP_CHECK(!s.images.enabled || options.write_image, "images are enabled but no image writer was given");
  // A bad value met while running (an unknown joint in a range of motion, an impossible option) is the
  // scenario's content: the error names the scenario and the part being run.
  std::string place;
  return WithInputContext(s.source, place, [&] { return RunCaptureAt(s, out_dir, options, place); });
}

}  // namespace mocap::sim
