// sim/scenario.h — a simulated capture session described in one JSON document ("mocap-scenario/1"): the
// subject, the rig, the observation model, the calibration captures and the takes. Every field is optional;
// omitted fields take the defaults of the option structs they fill (sim/subject.h, rig_generator.h,
// observation_synthesis.h, calibration_captures.h, procedural_motions.h, motion_modifiers.h,
// image_rendering.h). The resolved scenario (every default filled in, seed included) is what `mocap simulate`
// writes to DIR/scenario.json, and reading that file back gives the same capture.
//
// {
//   "format": "mocap-scenario/1", "name": "...", "description": "...", "seed": 1, "frame_rate_hz": 120,
//   "subject": {"model": "data/models/fullbody.json", "height_scale": 1, "segment_length_variation": 0.1,
//               "marker_offset_variation_m": 0.02, "soft_tissue_amplitude_m": 0,
//               "soft_tissue_frequency_hz": 1.5},
//   "rig": {"file": "", "num_cameras": 12, "rings": [{"radius_m", "height_m", "fraction"}],
//           "aim_point_m": [x,y,z], "aim_jitter_m", "azimuth_jitter_deg", "image_size_px": [w, h],
//           "fx_px": [lo, hi], "aspect_jitter", "principal_offset_px": [lo, hi], "k1": [lo, hi], "k2", "p1",
//           "p2", "k3"},
//   "volume": {"min_m": [x,y,z], "max_m": [x,y,z]},          capture volume, for the rig checks and the wand
//   "observation": {"noise_px", "dropout_rate", "occlusion", "merging", "min_blob_diameter_px", "ghost_rate",
//                   "reflection_rate", "reflection_min_frames", "reflection_max_frames", "near_m"},
//   "wand": {"enabled": true, "marker_positions_m": [0, 0.2, 0.5], "num_frames": 600, "duration_s": 60,
//            "marker_diameter_m"},                  the wave's frames spread over duration_s (10 Hz here)
//   "lframe": {"enabled": true, "points_m": [[x,y,z], ...], "names": [...], "marker_height_m", "num_frames"},
//   "images": {"enabled": false, "every_n_frames": 1, "max_frames": -1, "background", "peak", "sensor_noise",
//              "edge_px", "ghost_diameter_min_px", "ghost_diameter_max_px"},
//   "takes": [{"name": "walk_fast", "motion": MOTION, "yaw_deg": 0, "translation_m": [0, 0, 0], "scale": 1}]
// }
// MOTION is {"type": T, ...parameters of T...} with T one of
//   static, walk, hops, jumping_jacks, steps_in_place, squats, knee_to_elbow, arm_circles
//              the procedural motions, parameters as in procedural_motions.h;
//   rom        {"joints": [...], "seconds_per_axis", "fraction_of_limits", "default_limit_deg"}, from the
//              static pose;
//   sequence   {"parts": [MOTION, ...], "blend_s": 0.25};
//   warp       {"of": "<earlier take>", "duration_ratio", "wiggle", "cycles"}: take B = that take warped
//              (writes pairs/<of>__<this>/warp.csv);
//   file       {"path": "x.bvh" | "x.amc", "skeleton": "x.asf", "markerset": "data/markersets/cmu.json",
//              "first_frame": 0, "num_frames": -1}: the file's skeleton and motion, resampled to the
//              scenario's frame rate, with the markers and capsules of the marker set (sim/marker_set.h).
// Files start from the option structs' defaults (no noise, the template subject); the built-ins add a lab
// observation model (noise 0.2 px, drop-out 0.2%, 0.02 ghosts and 0.001 new reflections per camera frame)
// and a varied subject (segment lengths +-10%, marker offsets up to 2 cm).
// A take's yaw_deg, translation_m and scale are applied last (motion_modifiers.h); scale != 1 also scales the
// take's model. Relative paths are looked up next to the scenario file, then in the working folder, then
// "data/..." in mocap's data folder (core/data_dir.h, also for an installed binary) and any other path in the
// source tree the binary was built from, while it exists (the from-file built-in's test data beside it).
//
// Errors: mocap::Error naming the source and the JSON path ("scenario.json:takes[2].motion.type: unknown
// motion type 'wlak' (expected ...)"), also for unknown keys, so a typo never falls back to a default.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "sim/calibration_captures.h"
#include "sim/image_rendering.h"
#include "sim/motion_modifiers.h"
#include "sim/motion_spec.h"
#include "sim/observation_synthesis.h"
#include "sim/procedural_motions.h"
#include "sim/rig_generator.h"
#include "sim/subject.h"

namespace mocap::sim {

struct TakeSpec {
  std::string name;
  MotionSpec motion;
  double yaw_deg = 0;
  Eigen::Vector3d translation_m{0, 0, 0};
  double scale = 1;
};

struct ImageOptions {
  bool enabled = false;
  int every_n_frames = 1;
  int max_frames = -1;  // Per take and camera; -1: all.
  ImageRenderOptions render;
};

struct Scenario {
  std::string name = "custom";
  std::string description;
  std::uint64_t seed = 1;
  double frame_rate_hz = 120;
  std::string model = "data/models/fullbody.json";
  SubjectOptions subject;
  std::string rig_file;  // When set, the rig is read from this rig.json instead of generated.
  RigOptions rig;
  Eigen::Vector3d volume_min_m{-2.5, 0.0, -2.5}, volume_max_m{2.5, 2.2, 2.5};
  ObservationOptions observation;
  bool wand_enabled = true;
  WandOptions wand;
  bool lframe_enabled = true;
  LFrameOptions lframe;
  ImageOptions images;
  std::vector<TakeSpec> takes;
  std::string base_dir;  // Folder of the scenario file, for relative paths (not written).
  std::string source;    // The scenario file, or "builtin:NAME", for errors (not written).
};

// Parses a scenario document; source_name names it in errors, base_dir resolves relative paths.
Scenario ScenarioFromJson(const nlohmann::json& json, const std::string& source_name,
                          const std::string& base_dir);
// The resolved document: every field, defaults filled in.
nlohmann::json ScenarioToJson(const Scenario& scenario);

// Built-in scenarios: walk-two-speeds (the default), gymnastics, arm-circles, hops, warped-walk, from-file.
std::vector<std::string> BuiltinScenarioNames();
std::string BuiltinScenarioSummary(const std::string& name);
// Throws std::invalid_argument naming the built-ins for an unknown name.
Scenario BuiltinScenario(const std::string& name);
// A built-in name, or a path to a scenario JSON file (anything ending in .json or naming an existing file).
Scenario LoadScenario(const std::string& name_or_path);

// Finds a data file: absolute, or relative to base_dir, the working folder, then DataDir() for "data/..." or
// the source tree for other paths. Throws mocap::Error("<what>: cannot find '<path>' (looked in ...)") when
// none exists.
std::string ResolvePath(const std::string& path, const std::string& base_dir, const std::string& what);

}  // namespace mocap::sim
