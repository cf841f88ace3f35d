// tests/calib/calibration_session.h — simulated calibration captures for the calibration tests.
#pragma once

#include <algorithm>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

#include "calib/rig_shape_covariance.h"
#include "calib/wand_calibration.h"
#include "core/summary.h"
#include "sim/scenario.h"
#include "sim/session.h"

namespace mocap::testing {

struct WandSessionOptions {
  int num_cameras = 6;
  int wand_frames = 300;
  double noise_px = 0.2;
  double ghost_rate = 0;
  int lframe_frames = 30;
  int seed = 11;
  bool identical_cameras = false;  // One lens for all: fx = fy = 1400 px, centred, k1 = -0.05, k2 = 0.01.
};

// The rig generator's lab cameras (1920 x 1080, fx in [1300, 1500], k1 in [-0.08, 0.02], k2 in [-0.01,
// 0.01]), a wand wave and an L-frame, no takes.
inline sim::SimulatedSession WandSession(const WandSessionOptions& o) {
  nlohmann::json rig = {{"num_cameras", o.num_cameras}, {"k1", {-0.08, 0.02}}, {"k2", {-0.01, 0.01}}};
  if (o.identical_cameras) {
    rig.update({{"fx_px", {1400, 1400}},
                {"aspect_jitter", 0},
                {"principal_offset_px", {0, 0}},
                {"k1", {-0.05, -0.05}},
                {"k2", {0.01, 0.01}},
                {"p1", {0, 0}},
                {"p2", {0, 0}}});
  }
  const nlohmann::json scenario = {{"seed", o.seed},
                                   {"rig", rig},
                                   {"observation", {{"noise_px", o.noise_px}, {"ghost_rate", o.ghost_rate}}},
                                   {"wand", {{"num_frames", o.wand_frames}}},
                                   {"lframe", {{"num_frames", o.lframe_frames}}},
                                   {"takes", nlohmann::json::array()}};
  sim::SimulationOptions quiet;
  quiet.show_progress = false;
  return sim::SimulateSession(sim::ScenarioFromJson(scenario, "test", ""), quiet);
}

// Nominal cameras of the true image sizes: 60 degrees (focal lengths 11-28% above the truth), no distortion.
inline CameraRig NominalRig(const CameraRig& truth) {
  CameraRig rig;
  for (const Camera& c : truth.cameras)
    rig.cameras.push_back(NominalCamera(c.name, c.width_px, c.height_px, 60));
  return rig;
}

// cam_from_world of a camera at `centre` looking at `aim`, image x level and y towards the floor (world -Y).
inline Rigid3d CamFromWorldLookingAt(const Eigen::Vector3d& centre, const Eigen::Vector3d& aim) {
  const Eigen::Vector3d z = (aim - centre).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d(0, 1, 0)).normalized();
  Eigen::Matrix3d r;
  r.row(0) = x;
  r.row(1) = z.cross(x);
  r.row(2) = z;
  return Rigid3d::FromMatrix(r, -r * centre);
}

// The rigid motion (no scale) that best aligns the rig's camera centres with the truth's (least squares):
// truth_from_rig. The rigs list the same cameras in the same order.
inline Rigid3d TruthFromRigByCentres(const CameraRig& rig, const CameraRig& truth) {
  std::vector<Eigen::Vector3d> from, to;
  for (int k = 0; k < rig.NumCameras(); ++k) {
    from.push_back(rig.cameras[k].CentreInWorld());
    to.push_back(truth.cameras[k].CentreInWorld());
  }
  return BestRigidAlignment(from, to);
}

// Whether one of a stage's warnings contains `text`.
inline bool Warned(const StageSummary& summary, std::string_view text) {
  return std::any_of(summary.warnings.begin(), summary.warnings.end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

inline double AngleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Eigen::AngleAxisd(a.conjugate() * b).angle() * 180 / M_PI;
}

}  // namespace mocap::testing
