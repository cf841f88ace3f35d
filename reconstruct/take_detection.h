// reconstruct/take_detection.h — blob detection over a folder of camera images into a Take (obs.csv +
// take.json), as `mocap simulate --images` writes them (sim/session_writer.h):
//
//   DIR/<camera>/<frame>.png     one folder per rig camera, frames numbered from 0 ("000042.png")
//
// Every image is detected alone (reconstruct/blob_detection.h), in parallel over images (TBB). Each blob
// becomes an unlabelled Observation2d with its diameter; its weight is 1, or flagged_weight when it is
// flagged merged or partly hidden, so that later stages can prefer clean blobs.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/camera_rig.h"
#include "core/observation.h"
#include "core/summary.h"
#include "reconstruct/blob_detection.h"
#include "reconstruct/grey_image.h"

namespace mocap {

struct TakeDetectionOptions {
  BlobDetectionOptions blobs;
  double frame_rate_hz = 0;                // The take's frame rate, > 0 (images carry none).
  float flagged_weight = 0.5f;             // Weight of a merged or partly hidden blob, in [0, 1].
  std::map<std::string, GreyImage> masks;  // Static masks by camera name, the camera's image size.
  void Check() const;                      // Throws std::invalid_argument naming the bad field.
};

struct CameraDetectionSummary {
  std::string camera;
  int num_images = 0;
  BlobDetectionCounts counts;  // Summed over the camera's images (threshold etc. of its last image).
};

struct TakeDetectionSummary : StageSummary {
  std::vector<CameraDetectionSummary> cameras;  // In the rig's order.
  std::vector<int> blobs_per_frame;             // Reported blobs of every frame, all cameras.
  int num_images = 0;
  double seconds_per_image = 0;  // Wall time over images (all threads).
};

struct DetectedTake {
  Take take;  // Cameras in the rig's order, with their image sizes.
  TakeDetectionSummary summary;
};

// Reads DIR/<camera>/<frame>.png for the rig's cameras. num_frames is one past the last frame found. A rig
// camera without a folder gives no blobs and a warning. Throws mocap::Error naming the path for a missing
// DIR, a folder that is no rig camera, a PNG whose name is not a frame number, an unreadable PNG or one whose
// size is not its camera's; std::invalid_argument for bad options or a mask for an unknown camera or of
// another size.
DetectedTake DetectTake(const std::string& images_dir, const CameraRig& rig,
                        const TakeDetectionOptions& options);

}  // namespace mocap
