// sim/session.h — a whole simulated capture session in memory: the true rig and subject, the calibration
// captures, every take's raw 2-D blobs and the ground truth of every stage. SimulateSession runs a scenario
// (sim/scenario.h) without touching the disk (besides reading the model and motion files the scenario
// names); sim/session_writer.h writes it in the guide's layout. Later stages' tests and the pipeline run
// captures in memory this way.
//
// Same scenario and seed -> the same session, bit for bit (each random stream is seeded by the scenario's
// seed and the stream's name: "take/<name>", "calibration/wand", ...). Bad input that stops the run (an
// unknown joint, a missing file, an impossible option) throws mocap::Error naming the file, or the scenario
// and the part of it being run ("scenario.json:takes[1].motion: range of motion: unknown joint 'x'");
// problems that leave a usable capture (a camera inside the volume or looking away, a camera that sees no
// marker, a marker seen by fewer than two cameras per frame on average) are warnings in the summary.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/camera_rig.h"
#include "core/kinematic_model.h"
#include "core/marker_trajectories.h"
#include "core/motion.h"
#include "core/summary.h"
#include "sim/observation_synthesis.h"
#include "sim/scenario.h"

namespace mocap::sim {

// One capture of points seen by the rig: a calibration object or a subject's markers.
struct SimulatedCapture {
  SynthesizedTake observed;    // The raw blobs (take) and the truth of every blob and hidden marker.
  MarkerTrajectories markers;  // True 3-D positions: what the cameras saw.
  std::vector<std::string> point_names;  // Names of the points that blob truth refers to.
  std::vector<std::string>
      segment_names;  // Names of the occluders' segments (the model's joints); may be empty.
};

struct SimulatedTake {
  std::string name;
  SimulatedCapture capture;
  KinematicModel model;  // The subject, or for file motions the file's skeleton with the marker set (scaled).
  Motion motion;         // Joint-angle truth.
  bool moves_subject = true;  // The scenario's subject moves (soft tissue applies), not a file's skeleton.
  // For a warp of an earlier take: where each frame of this take falls on that take's timeline.
  std::optional<std::string> warp_of;
  std::vector<double> warp_a_frame;
};

// Figures of a simulated session, per capture (what report.json says).
struct CaptureFigures {
  int num_frames = 0;
  std::int64_t num_observations = 0;
  ObservationCounts counts;
};

struct SimulationSummary : StageSummary {
  std::string scenario;
  std::uint64_t seed = 0;
  int num_cameras = 0;
  std::string rig_source;  // "generated" or the rig file.
  // Subject variation against the template.
  std::string template_model;
  int num_joints = 0, num_markers = 0;
  double segment_scale_min = 1, segment_scale_max = 1;
  double max_marker_displacement_m = 0;
  std::map<std::string, CaptureFigures> calibration;  // "wand", "lframe".
  struct TakeFigures : CaptureFigures {
    std::string motion;  // The motion type's name.
    double duration_s = 0;
    int num_markers = 0;
  };
  std::vector<std::pair<std::string, TakeFigures>> takes;  // In the scenario's order.

  std::string BriefReport() const;  // A few lines for the console.
};

struct SimulatedSession {
  Scenario scenario;  // Resolved: every default filled in.
  CameraRig rig;      // The true cameras.
  KinematicModel subject;
  std::optional<SimulatedCapture> wand, lframe;
  std::vector<SimulatedTake> takes;  // In the scenario's order.
  SimulationSummary summary;
};

struct SimulationOptions {
  bool show_progress = true;  // A progress bar per take on stderr when it is a terminal.
};

SimulatedSession SimulateSession(const Scenario& scenario, const SimulationOptions& options = {});

}  // namespace mocap::sim
