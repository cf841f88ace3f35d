// core/io/openpose_json.h — OpenPose keypoint files (one JSON per frame and camera) into a labelled take.
//
// OpenPose writes, per video frame, {"version": ..., "people": [{"person_id": [...], "pose_keypoints_2d":
// [x0, y0, c0, x1, y1, c1, ...], ...}]}: raw image pixels (OpenCV's convention: pixel centres on integers)
// and a confidence c in [0, 1] per keypoint; a keypoint it did not find is (0, 0, 0), and a person Pose2Sim's
// association did not find in a camera is an empty object {}. A camera's folder
// holds one such file per frame; the frames are the folder's *.json files in file-name order (OpenPose
// numbers them with leading zeros, `<video>_000000000000_keypoints.json`, Pose2Sim `cam01.0000.json`).
//
// Keypoint names come from a table by the model's name: "body25b" is OpenPose's experimental BODY_25B
// (25 keypoints: 0 Nose, 1 LEye, 2 REye, 3 LEar, 4 REar, 5 LShoulder, 6 RShoulder, 7 LElbow, 8 RElbow,
// 9 LWrist, 10 RWrist, 11 LHip, 12 RHip, 13 LKnee, 14 RKnee, 15 LAnkle, 16 RAnkle, 17 Neck, 18 Head,
// 19 LBigToe, 20 LSmallToe, 21 LHeel, 22 RBigToe, 23 RSmallToe, 24 RHeel), "body25" OpenPose's default
// BODY_25. Every keypoint becomes an Observation2d labelled with its name and weighted by its confidence;
// keypoints with confidence 0 (not found) are left out, so that a missing keypoint is no observation.
#pragma once

#include <string>
#include <vector>

#include "core/observation.h"

namespace mocap {

// The keypoint names of a model, by index ("body25b", "body25"). Throws std::invalid_argument naming the
// known tables for an unknown name.
const std::vector<std::string>& OpenPoseKeypointNames(const std::string& table_name);

struct OpenPoseCamera {
  std::string name;    // The take's (and the rig's) camera name.
  std::string folder;  // Its per-frame *.json files.
};

struct OpenPoseImportOptions {
  std::string names = "body25b";  // The keypoint table (OpenPoseKeypointNames).
  int person = 0;                 // Index into "people"; a frame without that person has no observations.
  double frame_rate_hz = 60;      // OpenPose files do not record it. > 0.
  void Check() const;             // Throws std::invalid_argument naming the bad field.
};

// Reads every camera's folder into one take: cameras in the given order, labels = the table's names (all
// of them, in table order, so that label indices equal keypoint indices), weights = confidences,
// num_frames = the largest file count (a camera with fewer files has no observations in the last frames).
// Errors (mocap::Error naming the file and the JSON path): a folder that is missing or holds no *.json, a
// file that is not JSON, "people" or "pose_keypoints_2d" missing or of the wrong type, a keypoint array
// whose length is not 3 x the table's size, a non-finite number, a confidence outside [0, 1]. Camera names
// must be distinct and not empty (std::invalid_argument).
Take ReadOpenPoseTake(const std::vector<OpenPoseCamera>& cameras, const OpenPoseImportOptions& options = {});

// The observations of one file's person, with Observation2d::camera = `camera` and label = keypoint index;
// empty when the file lists fewer people. `source_name` names the file in errors.
std::vector<Observation2d> ParseOpenPoseFrame(const std::string& source_name, const std::string& text,
                                              int num_keypoints, int person, int camera);

}  // namespace mocap
