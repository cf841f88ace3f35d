// sim/procedural_motions.h — procedural motions with joint-angle ground truth, for the full-body topology of
// data/models/fullbody.json (joints pelvis, lumbar, thorax, neck, head, l_/r_ clavicle, shoulder, elbow,
// forearm, wrist, hip, knee, ankle, toes). Any model with those joint names works (a scaled subject, another
// template); a model that lacks one throws std::invalid_argument naming it.
//
// Conventions (the model's, see fullbody.json): at rest the subject stands upright facing +z, x to its left,
// y up, and every joint frame is parallel to the world. Angles below are in degrees with anatomical signs:
// flexion positive (hip and shoulder: limb forward; knee: shank back; elbow: forearm forward; trunk: bend
// forward), abduction positive away from the midline, ankle dorsiflexion positive.
//
// Every generator returns a Motion on the given model at `frame_rate_hz`, standing on the floor: after the
// joint angles of a frame are set, the root is moved vertically so that the lowest capsule point of the body
// touches y = 0 (plus the motion's own flight height for hops and jumps), and, for motions in place,
// horizontally so that the supporting foot does not slide (PlaceOnFloor). Motions in place start and end in
// the neutral standing pose, so they can be concatenated (Sequence).
#pragma once

#include <vector>

#include "core/kinematic_model.h"
#include "core/motion.h"

namespace mocap::sim {

inline constexpr double kDefaultFrameRateHz = 120.0;

struct StaticOptions {
  double duration_s = 2.0;
  double arm_abduction_deg = 15;  // Arms slightly away from the body so that arm and trunk markers separate.
};

struct WalkOptions {
  double speed_m_s = 1.3;
  double cadence_steps_per_min = 110;  // Step length = speed / (cadence / 60).
  int num_steps = 5;
  double arm_swing_deg = 20;           // Peak shoulder flexion/extension.
  double knee_swing_flexion_deg = 60;  // Peak knee flexion in swing ("fast, dynamic" ~65, "slow" ~50).
  double stance_knee_flexion_deg = 15;
  double trunk_lean_deg = 3;       // Forward lean of the lumbar joint.
  double pelvis_rotation_deg = 5;  // Peak pelvis yaw.
  double lateral_sway_m = 0.02;    // Peak side-to-side root motion.
  double heading_deg = 0;          // Walking direction about +y; 0 walks along +z.
  // The path is centred on (centre_x_m, centre_z_m): the walk starts half its length before it.
  double centre_x_m = 0, centre_z_m = 0;
};

struct HopsOptions {
  int num_hops = 3;
  double period_s = 0.8;
  double height_m = 0.12;  // Peak flight height of the root.
  double crouch_knee_flexion_deg = 50;
};

struct JumpingJacksOptions {
  int count = 2;
  double period_s = 1.2;
  double arm_abduction_deg = 160;
  double leg_abduction_deg = 14;
  double hop_height_m = 0.05;
};

struct StepsInPlaceOptions {
  int count = 10;  // Steps (alternating right, left).
  double period_s = 0.6;
  double hip_flexion_deg = 45;
  double knee_flexion_deg = 70;
  double arm_swing_deg = 20;
};

struct SquatsOptions {
  int count = 2;
  double period_s = 2.5;
  double depth = 1.0;           // 1: knees at 100 deg, thighs near horizontal.
  double arm_flexion_deg = 80;  // Arms forward for balance at the bottom.
};

struct KneeToElbowOptions {
  int count = 4;  // Alternating: right knee to left elbow, then left knee to right elbow.
  double period_s = 1.2;
  double hip_flexion_deg = 90;
  double trunk_twist_deg = 30;
  double trunk_flexion_deg = 20;
};

struct ArmCirclesOptions {
  int forward = 3;   // Full circles with the arms going forward and up ...
  int backward = 3;  // ... then backward.
  double period_s = 1.2;
  double arm_abduction_deg = 10;
};

Motion StaticPose(const KinematicModel& model, const StaticOptions& options, double frame_rate_hz);
Motion Walk(const KinematicModel& model, const WalkOptions& options, double frame_rate_hz);
Motion Hops(const KinematicModel& model, const HopsOptions& options, double frame_rate_hz);
Motion JumpingJacks(const KinematicModel& model, const JumpingJacksOptions& options, double frame_rate_hz);
Motion StepsInPlace(const KinematicModel& model, const StepsInPlaceOptions& options, double frame_rate_hz);
Motion Squats(const KinematicModel& model, const SquatsOptions& options, double frame_rate_hz);
Motion KneeToElbow(const KinematicModel& model, const KneeToElbowOptions& options, double frame_rate_hz);
Motion ArmCircles(const KinematicModel& model, const ArmCirclesOptions& options, double frame_rate_hz);

// Motions one after the other (same model, same frame rate: checked), with a blend of blend_s seconds between
// consecutive parts (root position and every rotation interpolated, slerp, from the last frame of one part to
// the first of the next), and each part's root moved horizontally to continue where the previous one stopped.
Motion Sequence(const std::vector<Motion>& parts, double blend_s = 0.25);

// Puts every frame on the floor (see above). `flight_m` (empty, or one per frame) is added to the root
// height. With plant_feet, the root is also moved in x and z so that the supporting ankle (the lower of
// l_ankle and r_ankle; their mean when both are within 3 cm of each other's height) keeps its frame-0
// position. Models without capsules use joint positions instead of capsule bottoms.
void PlaceOnFloor(const KinematicModel& model, Motion* motion, const std::vector<double>& flight_m = {},
                  bool plant_feet = true);

// The lowest point of the body (capsule bottoms, or joint positions without capsules) at the model's rest
// pose with the root at the origin; minus it is the standing root height.
double LowestRestPointY(const KinematicModel& model);

}  // namespace mocap::sim
