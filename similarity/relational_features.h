// similarity/relational_features.h — the boolean relational features of Müller, Röder and Clausen ("Efficient
// content-based retrieval of motion capture data", SIGGRAPH 2005) and of the motion templates (Müller and Röder,
// SCA 2006): 39 geometric relations between body parts per frame, such as "right hand above the neck" or "left
// foot fast", each switched on and off with hysteresis, and their real-valued versions for the templates.
//
// Joints by role. A relation names body parts by role (root, hips, knees, ankles, toes, chest, neck, head,
// head top, shoulders, elbows, wrists, hands); MapJointRoles finds them in a skeleton's joint names with one
// name table (kJointRoleNames in the .cc) that covers CMU and HDM05 ASF, CMU BVH (both naming styles), the
// project's fullbody model and so the IK output. A joint's position is the origin of its frame (forward
// kinematics, similarity/pose_features.h): in ASF/BVH the start of the bone. Missing optional roles fall back
// (hand -> wrist, head top -> head, toes -> ankle); a missing required role is an error naming it.
//
// Invariances. Every relation is measured in the body's own planes and directions, or along the vertical
// (Y up, the project's world), so a motion rotated about the vertical or moved on the floor gives the same
// bits; lengths are divided by a body length (humerus length, shoulder width, hip width, upper-spine length,
// body height) and velocities by a body length per second, so a scaled body gives the same bits too.
//
// Time. Positions are first resampled to 30 Hz (RelationalFeatureOptions::frame_rate_hz; linear interpolation
// in time, exact subsampling from 120 Hz). Velocities are central differences over ±k frames at that rate,
// k = max(1, round(window_s * rate / 2)): the table's 100 ms windows give ±2 frames (133 ms) at 30 Hz, its
// 250 ms windows ±4 (267 ms); at a clip's ends the difference is one-sided.
//
// Thresholds and hysteresis. Each relation has a real value v (in its unit) and two thresholds: it switches on
// when v reaches on_threshold and off when v passes back beyond off_threshold (for relations that are on when
// small, such as "elbow bent", on_threshold < off_threshold). Between the two the bit keeps its previous
// value, so noise smaller than the gap does not toggle it; the first frame is on only if it reaches the on
// threshold. The real-valued version is the strength s = (v - off) / (on - off): s >= 1 is on, s <= 0 is off,
// whatever the direction; the templates use it clamped to [0, 1].
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "similarity/pose_features.h"

namespace mocap {

enum class JointRole {
  kRoot,
  kLeftHip,
  kRightHip,
  kLeftKnee,
  kRightKnee,
  kLeftAnkle,
  kRightAnkle,
  kLeftToes,
  kRightToes,
  kChest,
  kNeck,
  kHead,
  kHeadTop,
  kLeftShoulder,
  kRightShoulder,
  kLeftElbow,
  kRightElbow,
  kLeftWrist,
  kRightWrist,
  kLeftHand,
  kRightHand,
};
inline constexpr int kNumJointRoles = 21;
const char* JointRoleName(JointRole role);  // "root", "lhip", ... as in the relational-feature literature.

// Index into the skeleton's joints of each role.
using JointRoles = std::array<int, kNumJointRoles>;
// Throws std::invalid_argument naming every required role it could not find and the names it tried.
JointRoles MapJointRoles(const std::vector<std::string>& joint_names);

enum class FeatureGroup { kUpper, kLower, kMix };
const char* FeatureGroupName(FeatureGroup group);  // "upper", "lower", "mix".
// Parses "upper", "lower", "mix"; throws std::invalid_argument otherwise.
FeatureGroup ParseFeatureGroup(const std::string& name);

// What a relation measures. Points are roles; "plane (a, b, c)" has the unit normal (b - a) x (c - a) (the
// right-hand rule over a, b, c); "the direction a -> b" is unit(b - a). A degenerate plane or direction (points
// that coincide) gives 0.
enum class RelationKind {
  kPlaneDistance,      // (p - ref) . normal of plane (a, b, c)
  kDirectionDistance,  // (p - ref) . unit(b - a)
  kPlaneVelocity,      // d/dt (p - ref) . normal of plane (a, b, c)
  kDirectionVelocity,  // d/dt (p - ref) . unit(b - a)
  kDistanceRate,       // d/dt |p - ref|
  kJointAngle,         // angle at b between a and c, degrees
  kSegmentAngle,       // angle between b - a and the segment ref -> p, degrees
  kSpeed,              // |d/dt p|, or min(|d/dt p|, |d/dt ref|) when ref is set
  kHeightAboveLowest,  // y(p) - lowest y of the roles' joints other than p and ref
  kVerticalTilt,       // |angle between b - a and +Y - 90 degrees|, degrees (0: horizontal)
  kVerticalExtent,     // highest minus lowest y of the roles' joints
  kFloorDiameter,      // largest distance in the floor plane between ankles, wrists, head top and root
};

// The length a relation's value is divided by (velocities: per second). kDegrees: angles, not divided.
enum class BodyUnit { kDegrees, kHumerus, kShoulderWidth, kHipWidth, kUpperSpine, kBodyHeight };

struct RelationalFeatureDef {
  int id;  // 1..39, the order of the motion-template paper's feature set.
  FeatureGroup group;
  const char* name;  // e.g. "rhand_above_neck".
  const char* description;
  RelationKind kind;
  JointRole a, b, c, p, ref;  // Unused roles are kRoot; see RelationKind for which are read.
  bool has_ref;
  BodyUnit unit;
  double on_threshold, off_threshold;  // In `unit` (per second for velocities).
  double window_s;                     // Velocity window; 0 for positions.
};
inline constexpr int kNumRelationalFeatures = 39;
// The 39 features, in id order. Upper body 1-14, lower body 15-26, mixed 27-39.
const std::vector<RelationalFeatureDef>& RelationalFeatureTable();
// Indices (0-based) into the table of a group's features, in id order.
std::vector<int> FeatureGroupMembers(FeatureGroup group);

// The body lengths that thresholds are in, metres: the median over frames of each distance (constant for
// forward kinematics; robust for marker-derived skeletons). humerus_m averages both arms; body_height_m is
// tibia + femur + root-to-neck + neck-to-head-top.
struct BodyLengths {
  double humerus_m = 0, shoulder_width_m = 0, hip_width_m = 0, upper_spine_m = 0, body_height_m = 0;
};

struct RelationalFeatureOptions {
  double frame_rate_hz = 30;  // Features are computed at this rate.
};

struct RelationalFeatures {
  double frame_rate_hz = 0;         // The features' rate (30).
  double source_frame_rate_hz = 0;  // The motion's.
  int source_frames = 0;
  BodyLengths body;
  // num_frames x 39: the relation's value in its unit, and its strength (v - off) / (on - off).
  Eigen::MatrixXd values, strength;
  // Per frame, bit (id - 1) set when feature id is on.
  std::vector<std::uint64_t> bits;

  int NumFrames() const { return static_cast<int>(bits.size()); }
  // The motion's frame nearest in time to a feature frame (FeatureToSourceFrame).
  int SourceFrame(int feature_frame) const;
};

// The frame of a motion at source_rate_hz with source_frames frames nearest in time to frame feature_frame
// of its features at feature_rate_hz, clamped to the motion's frames.
int FeatureToSourceFrame(int feature_frame, double feature_rate_hz, double source_rate_hz, int source_frames);

// Features of every frame of a motion's joint positions. Throws std::invalid_argument when a required role is
// missing, the motion has no frames, or a body length is zero (the message names it).
RelationalFeatures ComputeRelationalFeatures(const PoseFeatures& positions,
                                             const RelationalFeatureOptions& options = {});

// The bits of a group's features packed into the low bits (feature order as FeatureGroupMembers).
std::uint64_t GroupBits(std::uint64_t all_bits, FeatureGroup group);

}  // namespace mocap
