#include "sim/session_writer.h"

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/io/bvh.h"
#include "core/io/c3d.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/markers_csv.h"
#include "core/io/model_json.h"
#include "core/io/motion_csv.h"
#include "core/io/number_format.h"
#include "core/io/rig_json.h"
#include "core/io/summary_json.h"
#include "core/io/take_io.h"
#include "sim/random.h"

namespace mocap::sim {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void WriteBlobTruth(const fs::path& dir, const SimulatedCapture& capture) {
  const SynthesizedTake& st = capture.observed;
  std::string blobs = "frame,camera,x_px,y_px,kind,markers,true_x_px,true_y_px,reflection\n";
  for (std::size_t i = 0; i < st.blobs.size(); ++i) {
    const Observation2d& o = st.take.observations[i];
    const BlobTruth& b = st.blobs[i];
    std::string markers;
    for (std::size_t k = 0; k < b.points.size(); ++k)
      markers += (k ? ";" : "") + capture.point_names[b.points[k]];
    blobs += std::to_string(st.take.observations.FrameOf(i)) + "," + st.take.cameras[o.camera] + "," +
             FormatDouble(o.pixel_px.x()) + "," + FormatDouble(o.pixel_px.y()) + "," + BlobKindName(b.kind) +
             "," + markers + "," + FormatDouble(b.true_pixel_px.x()) + "," +
             FormatDouble(b.true_pixel_px.y()) + "," +
             (b.reflection_id >= 0 ? std::to_string(b.reflection_id) : "") + "\n";
  }
  WriteFileAtomically(dir / "blobs.csv", blobs);
  std::string hidden = "frame,camera,marker,reason,occluder\n";
  for (const HiddenTruth& h : st.hidden) {
    hidden += std::to_string(h.frame) + "," + st.take.cameras[h.camera] + "," + capture.point_names[h.point] +
              "," + HiddenReasonName(h.reason) + "," +
              (h.occluder_segment >= 0 ? capture.segment_names.at(h.occluder_segment) : "") + "\n";
  }
  WriteFileAtomically(dir / "hidden.csv", hidden);
}

// A capture's raw blobs and its point truth: DIR/{obs.csv,take.json},
// DIR/truth/{markers.csv,blobs.csv,hidden.csv}.
void WriteCapture(const fs::path& dir, const SimulatedCapture& capture) {
  WriteTake(dir.string(), capture.observed.take);
  WriteMarkersCsv((dir / "truth" / "markers.csv").string(), capture.markers);
  WriteBlobTruth(dir / "truth", capture);
}

// Renders the blobs of a take (with their true diameters; ghosts and reflections drawn at random sizes) and
// writes one image per camera and rendered frame.
void RenderImages(const Scenario& s, const SessionWriteOptions& options, const CameraRig& rig,
                  const SynthesizedTake& st, const fs::path& dir, const std::string& stream) {
  std::mt19937_64 rng = StreamRng(s.seed, stream + "/images");
  const ImageRenderOptions& ro = s.images.render;
  std::vector<int> rendered(rig.NumCameras(), 0);
  for (int f = 0; f < st.take.num_frames; ++f) {
    std::size_t i = st.take.observations.FrameBegin(f);
    const std::size_t frame_end = i + st.take.observations.Frame(f).size();
    for (int c = 0; c < rig.NumCameras(); ++c) {
      std::vector<Disc> discs;
      for (; i < frame_end && st.take.observations[i].camera == c; ++i) {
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

void WriteTakeFiles(const SimulatedSession& session, const SimulatedTake& take, const fs::path& dir,
                    const SessionWriteOptions& options) {
  const fs::path take_dir = dir / "takes" / take.name;
  const fs::path truth_dir = take_dir / "truth";
  WriteCapture(take_dir, take.capture);
  WriteC3d((truth_dir / "markers.c3d").string(), C3dFromMarkers(take.capture.markers));
  WriteMotionCsv((truth_dir / "angles.csv").string(), (truth_dir / "root.csv").string(), take.motion);
  WriteBvh((truth_dir / "motion.bvh").string(), take.model, take.motion);
  WriteModelJson((truth_dir / "model.json").string(), take.model);
  if (session.scenario.images.enabled) {
    RenderImages(session.scenario, options, session.rig, take.capture.observed, take_dir / "images",
                 "take/" + take.name);
  }
  if (take.warp_of) {
    std::string warp = "b_frame,a_frame\n";
    for (std::size_t b = 0; b < take.warp_a_frame.size(); ++b) {
      warp += std::to_string(b) + "," + FormatDouble(take.warp_a_frame[b]) + "\n";
    }
    WriteFileAtomically(dir / "pairs" / (*take.warp_of + "__" + take.name) / "warp.csv", warp);
  }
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

json FiguresJson(const CaptureFigures& f) {
  return {{"num_frames", f.num_frames},
          {"num_observations", f.num_observations},
          {"counts", CountsJson(f.counts)}};
}

}  // namespace

json SimulationSummaryToJson(const SimulationSummary& s) {
  json report = StageSummaryToJson(s);
  report["command"] = "simulate";
  report["scenario"] = s.scenario;
  report["seed"] = s.seed;
  report["subject"] = {{"template", s.template_model},
                       {"num_joints", s.num_joints},
                       {"num_markers", s.num_markers},
                       {"segment_scale_min", s.segment_scale_min},
                       {"segment_scale_max", s.segment_scale_max},
                       {"max_marker_displacement_m", s.max_marker_displacement_m}};
  report["rig"] = {{"num_cameras", s.num_cameras}, {"source", s.rig_source}};
  json calibration = json::object();
  for (const auto& [name, figures] : s.calibration) calibration[name] = FiguresJson(figures);
  report["calibration"] = calibration;
  json takes = json::object();
  for (const auto& [name, figures] : s.takes) {
    json t = FiguresJson(figures);
    t["motion"] = figures.motion;
    t["duration_s"] = figures.duration_s;
    t["num_markers"] = figures.num_markers;
    takes[name] = t;
  }
  report["takes"] = takes;
  report["errors"] = json::array();
  return report;
}

void WriteSession(const SimulatedSession& session, const std::string& out_dir,
                  const SessionWriteOptions& options) {
  // The caller's options, not the scenario's content: checked before anything is written.
  MOCAP_CHECK(!session.scenario.images.enabled || options.write_image,
              "images are enabled but no image writer was given");
  const fs::path dir(out_dir);
  WriteJsonFile((dir / "scenario.json").string(), ScenarioToJson(session.scenario));
  WriteRigJson((dir / "truth" / "rig.json").string(), session.rig);
  WriteModelJson((dir / "truth" / "model.json").string(), session.subject);
  if (session.wand) WriteCapture(dir / "calibration" / "wand", *session.wand);
  if (session.lframe) WriteCapture(dir / "calibration" / "lframe", *session.lframe);
  for (const SimulatedTake& take : session.takes) WriteTakeFiles(session, take, dir, options);
  WriteJsonFile((dir / "report.json").string(), SimulationSummaryToJson(session.summary));
}

}  // namespace mocap::sim
