// calib/world_frame.h — the world frame of a calibrated rig from an L-frame lying on the floor, as optical
// labs set it: origin at the L-frame's corner marker, x along its long arm, z along its short arm, y up (the
// guide's world: right-handed, Y up, floor = the x-z plane), so that a calibration needs no alignment later.
//
// Method: in every frame of the L-frame take, blobs of camera pairs whose rays meet (reprojection within a
// pixel tolerance in both) are triangulated and kept when at least min_cameras cameras see the point
// (DLT over all of them, refined to the least reprojection error), each blob in one point; the points found
// in the frames before are looked for first at their projections, so that the pairs search only the blobs
// they leave. The L-frame does not move, so the points of all frames are clustered and averaged.
// The clusters that best fit the L-frame's known marker positions under a rigid motion (Umeyama, no scale:
// the rig is metric already) give rig_from_world; every ordered choice of clusters is tried.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/camera_rig.h"
#include "core/observation.h"
#include "core/rigid3.h"
#include "core/summary.h"

namespace mocap {

struct LFrameGeometry {
  // Marker positions on the floor (y = 0) in the world frame the L-frame defines: the corner, two markers on
  // the long arm (+x) and one on the short arm (+z). The simulator's default L-frame.
  std::vector<Eigen::Vector3d> points_m = {{0, 0, 0}, {0.2, 0, 0}, {0.6, 0, 0}, {0, 0, 0.3}};
  double marker_height_m = 0.007;  // Marker centres above the floor (a 14 mm marker resting on it).
  void Check() const;              // Three or more non-collinear points.
};

struct WorldFrameOptions {
  LFrameGeometry lframe;
  double max_reprojection_px = 2.0;  // A view supports a point when it reprojects within this.
  int min_cameras = 3;               // Views a point needs.
  double cluster_radius_m = 0.01;    // Points of different frames closer than this are one marker.
  double min_frame_fraction = 0.3;   // A cluster must be seen in this share of the frames.
  double max_fit_rms_m = 0.005;      // The L-frame fit must be this good, or no world frame.
  void Check() const;
};

struct WorldFrameSummary : StageSummary {
  int num_frames = 0;                           // Of the take.
  int num_clusters = 0;                         // Static points found.
  std::vector<Eigen::Vector3d> markers_in_rig;  // The L-frame markers as measured, in the input rig's frame.
  double fit_rms_m = 0, fit_max_m = 0;          // Of the known points against the measured ones.
};

struct WorldFrame {
  Rigid3d world_from_rig;  // Maps the input rig's frame to the L-frame's world.
  WorldFrameSummary summary;
};

WorldFrame WorldFrameFromLFrame(const CameraRig& rig, const Take& lframe_take,
                                const WorldFrameOptions& options);

// The rig with every camera re-expressed in a new world: cam_from_new = cam_from_old * (new_from_old)^-1.
CameraRig TransformRig(const CameraRig& rig, const Rigid3d& new_from_old);

}  // namespace mocap
