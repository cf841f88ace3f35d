// reconstruct/new_point_search.h — 3-D markers from the free blobs of one frame with no prediction to go on
// (markers appearing, or every marker in the first frame): for every camera pair, blob pairs whose rays meet
// (each blob within epipolar_gate_px of the other's epipolar line) give a candidate by two-view
// triangulation; every other camera's nearest free blob within reprojection_gate_px of the candidate's
// projection supports it; a candidate with min_cameras supporting cameras (itself included) is solved with
// all of them (reconstruct/robust_triangulation.h) and, if min_cameras views survive, claims its blobs at once.
// Each blob serves at most one point. Ghosts rarely survive: a random blob pair meets an epipolar line now
// and then, but a third camera agreeing within a pixel or two is far rarer.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/camera_rig.h"
#include "reconstruct/frame_blobs.h"
#include "reconstruct/robust_triangulation.h"

namespace mocap {

struct NewPointSearchOptions {
  double epipolar_gate_px = 2.0;
  double reprojection_gate_px = 2.0;
  int min_cameras = 3;
  RobustTriangulationOptions triangulation;
  void Check() const;
};

struct FoundPoint {
  RobustTriangulation triangulation;
  std::vector<int> blobs;  // Indices into FrameBlobs::blobs of the kept views.
};

// The rig's pairwise epipolar geometry, computed once per rig: E[a][b] maps a normalised point of camera a to
// its epipolar line in camera b (x_b^T E x_a = 0).
class EpipolarGeometry {
 public:
  explicit EpipolarGeometry(const CameraRig& rig);
  const Eigen::Matrix3d& Essential(int a, int b) const { return essential_[a * n_ + b]; }

 private:
  int n_ = 0;
  std::vector<Eigen::Matrix3d> essential_;
};

// Claims blobs of `frame` (sets FrameBlob::free = false) for every point found.
std::vector<FoundPoint> FindNewPoints(FrameBlobs& frame, const EpipolarGeometry& epipolar,
                                      const NewPointSearchOptions& options);

}  // namespace mocap
