// sim/session_writer.h — writes a simulated session (sim/session.h) in the layout of the guide's section 4:
//
//   DIR/scenario.json       the resolved scenario, seed included (reading it back reproduces the session)
//   DIR/report.json         the summary: termination, message, warnings, elapsed_s (core/io/summary_json.h),
//                           counts per capture (visible, behind, outside, occluded, merged, dropped, ghosts,
//                           reflections), subject variation, errors (empty)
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
// Every file is written atomically; the same session gives byte-identical files, except report.json's
// elapsed_s.
#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/image.h"
#include "sim/session.h"

namespace mocap::sim {

struct SessionWriteOptions {
  // Writes one image (PNG) to a path; required when the scenario enables images (sim links no image codec).
  // Images are rendered while writing, one at a time, so a session never holds them in memory.
  std::function<void(const std::string& path, const Image8& image)> write_image;
};

void WriteSession(const SimulatedSession& session, const std::string& dir,
                  const SessionWriteOptions& options = {});

// report.json's document for a summary.
nlohmann::json SimulationSummaryToJson(const SimulationSummary& summary);

}  // namespace mocap::sim
