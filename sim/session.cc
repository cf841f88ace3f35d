#include "sim/session.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>
#include <variant>

#include "core/error.h"
#include "core/forward_kinematics.h"
#include "core/io/model_json.h"
#include "core/io/motion_file.h"
#include "core/io/rig_json.h"
#include "core/progress.h"
#include "core/stopwatch.h"
#include "sim/marker_set.h"

namespace mocap::sim {

namespace {

// A procedural motion from the model alone.
Motion BuildProcedural(const MotionSpec& spec, const KinematicModel& model, double rate) {
  return std::visit(
      [&](const auto& o) -> Motion {
        using T = std::decay_t<decltype(o)>;
        if constexpr (std::is_same_v<T, StaticOptions>) return StaticPose(model, o, rate);
        if constexpr (std::is_same_v<T, WalkOptions>) return Walk(model, o, rate);
        if constexpr (std::is_same_v<T, HopsOptions>) return Hops(model, o, rate);
        if constexpr (std::is_same_v<T, JumpingJacksOptions>) return JumpingJacks(model, o, rate);
        if constexpr (std::is_same_v<T, StepsInPlaceOptions>) return StepsInPlace(model, o, rate);
        if constexpr (std::is_same_v<T, SquatsOptions>) return Squats(model, o, rate);
        if constexpr (std::is_same_v<T, KneeToElbowOptions>) return KneeToElbow(model, o, rate);
        if constexpr (std::is_same_v<T, ArmCirclesOptions>) return ArmCircles(model, o, rate);
        if constexpr (std::is_same_v<T, RangeOfMotionOptions>) {
          StaticOptions base_options;
          base_options.duration_s = 1.0 / rate;
          return RangeOfMotion(model, StaticPose(model, base_options, rate), o);
        }
        if constexpr (std::is_same_v<T, SequenceSpec>) {
          std::vector<Motion> parts;
          for (const MotionSpec& part : o.parts) parts.push_back(BuildProcedural(part, model, rate));
          return Sequence(parts, o.blend_s);
        }
        // The scenario reader keeps warps and files out of sequences.
        MOCAP_INTERNAL_CHECK(false, "motion type '" << spec.TypeName() << "' is not a procedural motion");
        return Motion();
      },
      spec.parameters);
}

// The file's skeleton and motion, resampled to the scenario's frame rate, with the marker set.
void LoadFileMotion(const FileMotionSpec& m, const Scenario& s, const std::string& where,
                    SimulatedTake* take) {
  const MotionFile file = ReadMotionFile(
      ResolvePath(m.path, s.base_dir, where + " motion.path"),
      m.skeleton.empty() ? "" : ResolvePath(m.skeleton, s.base_dir, where + " motion.skeleton"));
  take->model = ApplyMarkerSet(file.model, ResolvePath(m.markerset, s.base_dir, where + " motion.markerset"));
  const int first = m.first_frame;
  MOCAP_CHECK(first >= 0 && first < file.motion.NumFrames(), where << ": first_frame " << first
                                                                   << " outside the file's "
                                                                   << file.motion.NumFrames() << " frames");
  const int available = file.motion.NumFrames() - first;
  const int count = m.num_frames < 0 ? available : std::min(m.num_frames, available);
  // Resample the file's frames [first, first + count) to the scenario's frame rate.
  const double ratio = file.motion.FrameRateHz() / s.frame_rate_hz;
  const int n = static_cast<int>(std::floor((count - 1) / ratio)) + 1;
  std::vector<double> frames;
  for (int b = 0; b < n; ++b) frames.push_back(first + b * ratio);
  take->motion = SampleMotion(file.motion, frames);
  take->motion.SetFrameRateHz(s.frame_rate_hz);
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

// Warnings about what the cameras saw in one capture.
void VisibilityWarnings(const std::string& what, const SimulatedCapture& capture,
                        std::vector<std::string>* warnings) {
  const SynthesizedTake& st = capture.observed;
  for (std::size_t c = 0; c < st.marker_blobs_per_camera.size(); ++c) {
    if (st.marker_blobs_per_camera[c] == 0)
      warnings->push_back(what + ": camera " + st.take.cameras[c] + " sees no marker");
  }
  // A marker recorded by fewer than two cameras per frame on average cannot be triangulated most of the time.
  const int num_points = static_cast<int>(capture.point_names.size());
  std::vector<std::int64_t> seen(num_points, 0);
  for (const BlobTruth& b : st.blobs) {
    for (int p : b.points) ++seen[p];
  }
  std::string few;
  for (int p = 0; p < num_points; ++p) {
    if (seen[p] < 2 * static_cast<std::int64_t>(st.take.num_frames))
      few += (few.empty() ? "" : ", ") + capture.point_names[p];
  }
  if (!few.empty()) {
    warnings->push_back(what + ": recorded by fewer than two cameras per frame on average: " + few);
  }
}

CaptureFigures FiguresOf(const SimulatedCapture& capture) {
  return {capture.observed.take.num_frames,
          static_cast<std::int64_t>(capture.observed.take.observations.size()), capture.observed.counts};
}

// Step: a calibration object's points seen by the rig.
SimulatedCapture CapturePoints(const Scenario& s, const CameraRig& rig, const std::string& stream,
                               const PointTrack& track, double frame_rate_hz) {
  ObservationSynthesizer synth(rig, s.observation, frame_rate_hz, s.seed, stream);
  SimulatedCapture capture{
      {}, MarkerTrajectories(track.names, track.NumFrames(), frame_rate_hz), track.names, {}};
  for (int f = 0; f < track.NumFrames(); ++f) {
    synth.AddFrame(track.frames[f], track.diameters_m, {});
    for (std::size_t i = 0; i < track.names.size(); ++i)
      capture.markers.Set(f, static_cast<int>(i), {track.frames[f][i], {}, {}});
  }
  capture.observed = synth.Finish();
  return capture;
}

// Step: a take's model and motion, from its spec (warps refer to takes simulated before).
void BuildTakeMotion(const Scenario& s, const Subject& subject, const TakeSpec& spec,
                     const std::vector<SimulatedTake>& earlier, SimulatedTake* take) {
  const std::string where = "take '" + spec.name + "'";
  take->model = subject.model;
  take->moves_subject = true;
  if (const auto* warp = std::get_if<WarpSpec>(&spec.motion.parameters)) {
    const auto a = std::find_if(earlier.begin(), earlier.end(),
                                [&](const SimulatedTake& t) { return t.name == warp->of; });
    MOCAP_CHECK(a != earlier.end(), where << ": warp of unknown take '" << warp->of << "'");
    WarpedMotion w = TimeWarp(a->motion, warp->options);
    take->model = a->model;
    take->moves_subject = a->moves_subject;
    take->motion = std::move(w.motion);
    take->warp_of = warp->of;
    take->warp_a_frame = std::move(w.a_frame);
  } else if (const auto* file = std::get_if<FileMotionSpec>(&spec.motion.parameters)) {
    LoadFileMotion(*file, s, where, take);
    take->moves_subject = false;
  } else {
    take->motion = BuildProcedural(spec.motion, subject.model, s.frame_rate_hz);
  }
  if (spec.scale != 1) {
    take->model = ScaleModel(take->model, spec.scale);
    take->motion = ScaleMotion(take->motion, spec.scale);
  }
  if (spec.yaw_deg != 0 || spec.translation_m != Eigen::Vector3d::Zero()) {
    take->motion = RotateTranslate(take->motion, spec.yaw_deg, spec.translation_m);
  }
}

// Step: the take's markers seen by the rig, frame by frame.
void ObserveTake(const Scenario& s, const CameraRig& rig, const Subject& subject, bool soft_tissue,
                 const SimulationOptions& options, SimulatedTake* take) {
  const KinematicModel& model = take->model;
  const Motion& motion = take->motion;
  ObservationSynthesizer synth(rig, s.observation, s.frame_rate_hz, s.seed, "take/" + take->name);
  SimulatedCapture& capture = take->capture;
  capture.markers = MarkerTrajectories(model.MarkerNames(), motion.NumFrames(), s.frame_rate_hz);
  capture.point_names = model.MarkerNames();
  capture.segment_names = model.JointNames();
  std::vector<double> diameters;
  for (const Marker& mk : model.markers()) diameters.push_back(mk.diameter_m);
  std::vector<Rigid3d> poses(model.NumJoints());
  Progress progress("simulate " + take->name, motion.NumFrames(), "frames", options.show_progress ? -1 : 0);
  for (int f = 0; f < motion.NumFrames(); ++f) {
    SegmentPosesInWorld<double>(model, motion.RootPositionInWorld(f), motion.FrameRotations(f), poses.data());
    const std::vector<Eigen::Vector3d> markers = soft_tissue
                                                     ? subject.SkinMarkerPositions(poses, motion.TimeS(f))
                                                     : MarkerPositionsInWorld(model, poses);
    synth.AddFrame(markers, diameters, Occluders(model, poses));
    for (int i = 0; i < model.NumMarkers(); ++i) capture.markers.Set(f, i, {markers[i], {}, {}});
    progress.Add();
  }
  progress.Finish();
  capture.observed = synth.Finish();
}

void SummariseSubject(const KinematicModel& template_model, const Subject& subject,
                      SimulationSummary* summary) {
  double lo = 1e9, hi = 0, max_marker = 0;
  for (double f : subject.segment_scale) lo = std::min(lo, f), hi = std::max(hi, f);
  for (int i = 0; i < subject.model.NumMarkers(); ++i) {
    const Marker& m = subject.model.marker(i);
    const Marker& t = template_model.marker(i);
    max_marker = std::max(
        max_marker, (m.offset_in_segment - t.offset_in_segment * subject.segment_scale[m.segment]).norm());
  }
  summary->template_model = template_model.Name();
  summary->num_joints = subject.model.NumJoints();
  summary->num_markers = subject.model.NumMarkers();
  summary->segment_scale_min = lo;
  summary->segment_scale_max = hi;
  summary->max_marker_displacement_m = max_marker;
}

}  // namespace

std::string SimulationSummary::BriefReport() const {
  std::ostringstream out;
  out << "simulated " << scenario << " (seed " << seed << ", " << num_cameras << " cameras) in " << elapsed_s
      << " s\n";
  for (const auto& [name, take] : takes) {
    out << "  " << name << ": " << take.num_frames << " frames, " << take.num_observations << " blobs\n";
  }
  for (const std::string& w : warnings) out << "  warning: " << w << "\n";
  return out.str();
}

namespace {

// SimulateSession's work; `place` follows it through the scenario ("rig", "takes[2].motion") for its errors.
SimulatedSession SimulateSessionAt(const Scenario& s, const SimulationOptions& options, std::string& place) {
  const Stopwatch stopwatch;
  SimulatedSession session;
  session.scenario = s;
  SimulationSummary& summary = session.summary;
  summary.scenario = s.name;
  summary.seed = s.seed;

  // Subject and rig.
  const KinematicModel template_model = ReadModelJson(ResolvePath(s.model, s.base_dir, "subject.model"));
  place = "subject";
  const Subject subject = MakeSubject(template_model, s.subject, s.seed);
  session.subject = subject.model;
  SummariseSubject(template_model, subject, &summary);
  place = "rig";
  session.rig = s.rig_file.empty() ? GenerateRig(s.rig, s.seed)
                                   : ReadRigJson(ResolvePath(s.rig_file, s.base_dir, "rig.file"));
  summary.num_cameras = session.rig.NumCameras();
  summary.rig_source = s.rig_file.empty() ? "generated" : s.rig_file;
  for (const std::string& w : RigWarnings(session.rig, s.volume_min_m, s.volume_max_m))
    summary.warnings.push_back("rig: " + w);

  // Calibration captures.
  place = "observation";
  s.observation.Check();
  place = "wand";
  if (s.wand_enabled) {
    WandOptions wand = s.wand;
    wand.volume_min_m = s.volume_min_m + Eigen::Vector3d(0.3, 0.2, 0.3);
    wand.volume_max_m = s.volume_max_m - Eigen::Vector3d(0.3, 0.1, 0.3);
    session.wand =
        CapturePoints(s, session.rig, "calibration/wand", WandWave(wand, s.seed), WandFrameRateHz(wand));
    VisibilityWarnings("calibration/wand", *session.wand, &summary.warnings);
    summary.calibration["wand"] = FiguresOf(*session.wand);
  }
  place = "lframe";
  if (s.lframe_enabled) {
    session.lframe = CapturePoints(s, session.rig, "calibration/lframe", LFrame(s.lframe), s.frame_rate_hz);
    VisibilityWarnings("calibration/lframe", *session.lframe, &summary.warnings);
    summary.calibration["lframe"] = FiguresOf(*session.lframe);
  }

  // Takes.
  for (std::size_t t = 0; t < s.takes.size(); ++t) {
    const TakeSpec& spec = s.takes[t];
    SimulatedTake take;
    take.name = spec.name;
    place = "takes[" + std::to_string(t) + "].motion";
    BuildTakeMotion(s, subject, spec, session.takes, &take);
    place = "takes[" + std::to_string(t) + "]";
    const bool soft_tissue = take.moves_subject && subject.HasSoftTissue() && spec.scale == 1;
    ObserveTake(s, session.rig, subject, soft_tissue, options, &take);
    VisibilityWarnings("take '" + spec.name + "'", take.capture, &summary.warnings);
    SimulationSummary::TakeFigures figures;
    static_cast<CaptureFigures&>(figures) = FiguresOf(take.capture);
    figures.motion = spec.motion.TypeName();
    figures.duration_s = (take.motion.NumFrames() - 1) / s.frame_rate_hz;
    figures.num_markers = take.model.NumMarkers();
    summary.takes.emplace_back(spec.name, figures);
    session.takes.push_back(std::move(take));
  }
  summary.termination = Termination::kConverged;
  summary.elapsed_s = stopwatch.ElapsedS();
  return session;
}

}  // namespace

SimulatedSession SimulateSession(const Scenario& s, const SimulationOptions& options) {
  // A bad value met while running (an unknown joint in a range of motion, an impossible option) is the
  // scenario's content: the error names the scenario and the part being run.
  std::string place;
  return WithInputContext(s.source, place, [&] { return SimulateSessionAt(s, options, place); });
}

}  // namespace mocap::sim
