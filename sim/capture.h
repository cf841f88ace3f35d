// sim/capture.h — runs a scenario (sim/scenario.h) and writes the simulated capture in the layout of the
// guide's section 4:
//
//   DIR/scenario.json       the resolved scenario, seed included (reading it back reproduces the capture)
//   DIR/report.json         figures: counts per take (visible, behind, outside, occluded, merged, dropped,
//                           ghosts, reflections), subject variation, warnings, errors, elapsed_s
//   DIR/truth/rig.json      the true cameras
//   DIR/truth/model.json    the true subject (segment lengths, mean marker offsets)
//   DIR/calibration/wand/{obs.csv,take.json,truth/}     wand wave, unlabelled blobs
//   DIR/calibration/lframe/{obs.csv,take.json,truth/}   L-frame on the floor
//   DIR/takes/<take>/{obs.csv,take.json}                raw 2-D blobs of each take (unlabelled)
//   DIR/takes/<take>/truth/
//     markers.csv,          true 3-D marker positions, what the cameras saw: forward kinematics of
//     markers.c3d           angles.csv + root.csv on model.json (plus the soft-tissue artefact when the
//                           scenario enables it)
//     angles.csv, root.csv  joint-angle truth: local rotations (qw,qx,qy,qz), root position per frame
//     motion.bvh            the same motion as BVH (core/io/bvh.h)
//     model.json            the take's model: the subject, or for file motions the file's skeleton with
//                           the marker set (and the take's scale)
//     blobs.csv             frame,camera,x_px,y_px,kind,markers,true_x_px,true_y_px,reflection: row i is
//                           the truth of row i of obs.csv (kind marker|merged|ghost|reflection; markers
//                           ';'-separated; reflection id, or empty)
//     hidden.csv            frame,camera,marker,reason,occluder: every marker a camera did not record as
//                           its own blob (reason behind|outside|occluded|dropped; occluder: the segment)
//   DIR/takes/<take>/images/<camera>/<frame>.png    8-bit frames, only with images enabled
//   DIR/pairs/<a>__<b>/warp.csv                     b_frame,a_frame when take b is a known warp of take a
// The calibration folders' truth/ holds markers.csv, blobs.csv and hidden.csv.
//
// Same scenario and seed -> byte-identical files, except report.json's elapsed_s. Bad input that stops the
// run (an unknown joint, a missing file, an impossible option) throws mocap::Error naming the file, or the
// scenario and the part of it being run ("scenario.json:takes[1]: range of motion: unknown joint 'x'"); problems that leave a usable capture
// (a camera inside the volume or looking away, a camera that sees no marker, a marker seen by fewer than two
// cameras per frame on average) are warnings in report.json.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/image.h"
#include "sim/scenario.h"

namespace mocap::sim {

struct CaptureOptions {
  // Writes one image (PNG) to a path; required when scenario.images.enabled (sim links no image codec).
  std::function<void(const std::string& path, const Image8& image)> write_image;
  bool show_progress = true;  // A progress bar on stderr when it is a terminal.
};

struct CaptureSummary {
  nlohmann::json report;  // As written to DIR/report.json.
  std::vector<std::string> warnings;
  double elapsed_s = 0;
  std::string BriefReport() const;  // A few lines for the console.
};

CaptureSummary RunCapture(const Scenario& scenario, const std::string& out_dir,
                          const CaptureOptions& options = {});

// Builds the kinematic model of a file motion: the file's skeleton with the markers and capsules of a
// marker-set file
//   {"format": "mocap-markerset/1", "markers": [{"name", "segment", "offset_m", "diameter_m"}],
//    "capsules": [{"segment", "from_m", "to_m", "radius_m"}]}
// (segments name the file's joints; offsets in metres, in the segment frames of the file's world-aligned rest
// pose). Without capsules, each segment gets one along its bone. Errors name the marker-set file and entry.
KinematicModel ApplyMarkerSet(const KinematicModel& skeleton, const std::string& markerset_path);

}  // namespace mocap::sim
