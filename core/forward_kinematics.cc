#include "core/forward_kinematics.h"

#include "core/error.h"

namespace mocap {

void CheckMotionMatchesModel(const KinematicModel& model, const Motion& motion) {
  MOCAP_CHECK(motion.NumJoints() == model.NumJoints(), "motion has " << motion.NumJoints()
                                                                     << " joints, model '" << model.Name()
                                                                     << "' has " << model.NumJoints());
  for (int j = 0; j < model.NumJoints(); ++j) {
    MOCAP_CHECK(motion.JointNames()[j] == model.joint(j).name,
                "motion joint " << j << " is '" << motion.JointNames()[j] << "', model has '"
                                << model.joint(j).name << "'");
  }
}

std::vector<Rigid3d> SegmentPosesInWorld(const KinematicModel& model, const Motion& motion, int frame) {
  CheckMotionMatchesModel(model, motion);
  std::vector<Rigid3d> poses(model.NumJoints());
  SegmentPosesInWorld<double>(model, motion.RootPositionInWorld(frame), motion.FrameRotations(frame),
                              poses.data());
  return poses;
}

std::vector<Rigid3d> SegmentPosesInWorld(const KinematicModel& model, const Eigen::VectorXd& q) {
  MOCAP_CHECK(q.size() == model.nq(), "configuration of size " << q.size() << ", model '" << model.Name()
                                                               << "' has nq = " << model.nq());
  std::vector<Rigid3d> poses(model.NumJoints());
  ForwardKinematics(model, q.data(), poses.data());
  return poses;
}

std::vector<Eigen::Vector3d> JointPositionsInWorld(const KinematicModel& model, const Motion& motion,
                                                   int frame) {
  std::vector<Eigen::Vector3d> positions;
  for (const Rigid3d& pose : SegmentPosesInWorld(model, motion, frame)) positions.push_back(pose.translation);
  return positions;
}

std::vector<Eigen::Vector3d> MarkerPositionsInWorld(const KinematicModel& model,
                                                    const std::vector<Rigid3d>& world_from_segment) {
  MOCAP_CHECK(static_cast<int>(world_from_segment.size()) == model.NumJoints(),
              "one pose per segment expected");
  std::vector<Eigen::Vector3d> positions;
  for (int i = 0; i < model.NumMarkers(); ++i) {
    positions.push_back(MarkerPositionInWorld(model, i, world_from_segment.data()));
  }
  return positions;
}

}  // namespace mocap
