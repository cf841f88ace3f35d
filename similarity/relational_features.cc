#include "similarity/relational_features.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/error.h"

namespace mocap {
namespace {

using enum JointRole;

struct RoleNames {
  JointRole role;
  const char* name;
  std::vector<const char*> candidates;  // Joint names, compared case-insensitively, first found wins.
  bool required;
  JointRole fallback;  // When not required and not found.
};

// CMU/HDM05 ASF first, then CMU BVH (the 131 style with LeftShoulder as the humerus, and the common style
// with LeftArm), then the project's fullbody model. Order matters where a name means different bones in
// different skeletons: "LeftArm" (the humerus where it exists) is tried before "LeftShoulder".
const std::vector<RoleNames>& JointRoleNames() {
  static const std::vector<RoleNames> table = {
      {kRoot, "root", {"root", "hips", "pelvis", "hip"}, true, kRoot},
      {kLeftHip, "lhip", {"lfemur", "lefthip", "leftupleg", "l_hip"}, true, kRoot},
      {kRightHip, "rhip", {"rfemur", "righthip", "rightupleg", "r_hip"}, true, kRoot},
      {kLeftKnee, "lknee", {"ltibia", "leftknee", "leftleg", "l_knee"}, true, kRoot},
      {kRightKnee, "rknee", {"rtibia", "rightknee", "rightleg", "r_knee"}, true, kRoot},
      {kLeftAnkle, "lankle", {"lfoot", "leftankle", "leftfoot", "l_ankle"}, true, kRoot},
      {kRightAnkle, "rankle", {"rfoot", "rightankle", "rightfoot", "r_ankle"}, true, kRoot},
      {kLeftToes, "ltoes", {"ltoes", "lefttoe", "lefttoebase", "l_toes"}, false, kLeftAnkle},
      {kRightToes, "rtoes", {"rtoes", "righttoe", "righttoebase", "r_toes"}, false, kRightAnkle},
      {kChest, "chest", {"thorax", "chest2", "spine2", "spine1", "chest", "spine"}, true, kRoot},
      {kNeck, "neck", {"lowerneck", "neck"}, true, kRoot},
      {kHead, "head", {"head"}, true, kRoot},
      {kHeadTop, "headtop", {"head_end", "headtop_end", "headtop", "head_site"}, false, kHead},
      {kLeftShoulder, "lshoulder", {"lhumerus", "leftarm", "leftshoulder", "l_shoulder"}, true, kRoot},
      {kRightShoulder, "rshoulder", {"rhumerus", "rightarm", "rightshoulder", "r_shoulder"}, true, kRoot},
      {kLeftElbow, "lelbow", {"lradius", "leftforearm", "leftelbow", "l_elbow"}, true, kRoot},
      {kRightElbow, "relbow", {"rradius", "rightforearm", "rightelbow", "r_elbow"}, true, kRoot},
      {kLeftWrist, "lwrist", {"lwrist", "lefthand", "leftwrist", "l_wrist"}, true, kRoot},
      {kRightWrist, "rwrist", {"rwrist", "righthand", "rightwrist", "r_wrist"}, true, kRoot},
      {kLeftHand, "lhand", {"lfingers", "leftfingerbase", "lefthandindex1"}, false, kLeftWrist},
      {kRightHand, "rhand", {"rfingers", "rightfingerbase", "righthandindex1"}, false, kRightWrist},
  };
  return table;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

using FG = FeatureGroup;
using RK = RelationKind;
using BU = BodyUnit;

// The motion-template paper's 39 features (Müller and Röder 2006, Table 1; HDM05 documentation), with the
// thresholds of the Bonn group's definitions. Left-side features mirror the right-side ones; where a plane's
// orientation would flip under mirroring, its points are listed in the order that keeps the normal's meaning.
const std::vector<RelationalFeatureDef>& Table() {
  static const std::vector<RelationalFeatureDef> table = {
      {1, FG::kUpper, "rhand_moving_forward", "right wrist moving forward, relative to the neck",
       RK::kPlaneVelocity, kNeck, kRightHip, kLeftHip, kRightWrist, kRoot, false, BU::kHumerus, 1.8, 1.3,
       0.25},
      {2, FG::kUpper, "lhand_moving_forward", "left wrist moving forward, relative to the neck",
       RK::kPlaneVelocity, kNeck, kRightHip, kLeftHip, kLeftWrist, kRoot, false, BU::kHumerus, 1.8, 1.3,
       0.25},
      {3, FG::kUpper, "rhand_above_neck", "right wrist above the neck, along the upper spine",
       RK::kDirectionDistance, kChest, kNeck, kRoot, kRightWrist, kNeck, true, BU::kUpperSpine, 0.2, 0, 0},
      {4, FG::kUpper, "lhand_above_neck", "left wrist above the neck, along the upper spine",
       RK::kDirectionDistance, kChest, kNeck, kRoot, kLeftWrist, kNeck, true, BU::kUpperSpine, 0.2, 0, 0},
      {5, FG::kUpper, "rhand_moving_up", "right wrist moving up the spine's direction, relative to the neck",
       RK::kDirectionVelocity, kChest, kNeck, kRoot, kRightWrist, kNeck, true, BU::kHumerus, 1.8, 1.3, 0.25},
      {6, FG::kUpper, "lhand_moving_up", "left wrist moving up the spine's direction, relative to the neck",
       RK::kDirectionVelocity, kChest, kNeck, kRoot, kLeftWrist, kNeck, true, BU::kHumerus, 1.8, 1.3, 0.25},
      {7, FG::kUpper, "relbow_bent", "right elbow bent", RK::kJointAngle, kRightShoulder, kRightElbow,
       kRightWrist, kRoot, kRoot, false, BU::kDegrees, 110, 120, 0},
      {8, FG::kUpper, "lelbow_bent", "left elbow bent", RK::kJointAngle, kLeftShoulder, kLeftElbow,
       kLeftWrist, kRoot, kRoot, false, BU::kDegrees, 110, 120, 0},
      {9, FG::kUpper, "hands_apart_sideways", "wrists far apart along the shoulder line",
       RK::kDirectionDistance, kLeftShoulder, kRightShoulder, kRoot, kRightWrist, kLeftWrist, true,
       BU::kShoulderWidth, 2.5, 2.0, 0},
      {10, FG::kUpper, "hands_approaching", "wrists approaching each other", RK::kDistanceRate, kRoot, kRoot,
       kRoot, kRightWrist, kLeftWrist, true, BU::kHumerus, -1.4, -1.2, 0.1},
      {11, FG::kUpper, "rhand_moving_away_from_root", "right wrist moving away from the root",
       RK::kDistanceRate, kRoot, kRoot, kRoot, kRightWrist, kRoot, true, BU::kHumerus, 1.4, 1.2, 0.1},
      {12, FG::kUpper, "lhand_moving_away_from_root", "left wrist moving away from the root",
       RK::kDistanceRate, kRoot, kRoot, kRoot, kLeftWrist, kRoot, true, BU::kHumerus, 1.4, 1.2, 0.1},
      {13, FG::kUpper, "rhand_fast", "right hand fast", RK::kSpeed, kRoot, kRoot, kRoot, kRightHand, kRoot,
       false, BU::kHumerus, 2.5, 2.0, 0.1},
      {14, FG::kUpper, "lhand_fast", "left hand fast", RK::kSpeed, kRoot, kRoot, kRoot, kLeftHand, kRoot,
       false, BU::kHumerus, 2.5, 2.0, 0.1},
      {15, FG::kLower, "rfoot_behind_lleg", "right ankle behind the plane of the left leg",
       RK::kPlaneDistance, kRoot, kLeftHip, kLeftAnkle, kRightAnkle, kRoot, false, BU::kHumerus, 0.375, 0, 0},
      {16, FG::kLower, "lfoot_behind_rleg", "left ankle behind the plane of the right leg",
       RK::kPlaneDistance, kRoot, kRightAnkle, kRightHip, kLeftAnkle, kRoot, false, BU::kHumerus, 0.375, 0,
       0},
      {17, FG::kLower, "rfoot_raised", "right toes raised above the body's lowest point",
       RK::kHeightAboveLowest, kRoot, kRoot, kRoot, kRightToes, kRoot, false, BU::kHumerus, 1.2, 1.0, 0},
      {18, FG::kLower, "lfoot_raised", "left toes raised above the body's lowest point",
       RK::kHeightAboveLowest, kRoot, kRoot, kRoot, kLeftToes, kRoot, false, BU::kHumerus, 1.2, 1.0, 0},
      {19, FG::kLower, "feet_apart_sideways", "ankles far apart along the hip line", RK::kDirectionDistance,
       kLeftHip, kRightHip, kRoot, kRightAnkle, kLeftAnkle, true, BU::kHumerus, 2.1, 1.8, 0},
      {20, FG::kLower, "rknee_bent", "right knee bent", RK::kJointAngle, kRightHip, kRightKnee, kRightAnkle,
       kRoot, kRoot, false, BU::kDegrees, 110, 120, 0},
      {21, FG::kLower, "lknee_bent", "left knee bent", RK::kJointAngle, kLeftHip, kLeftKnee, kLeftAnkle,
       kRoot, kRoot, false, BU::kDegrees, 110, 120, 0},
      {22, FG::kLower, "feet_crossed", "ankles crossed over along the hip line", RK::kDirectionDistance,
       kLeftHip, kRightHip, kRoot, kRightAnkle, kLeftAnkle, true, BU::kHipWidth, -0.125, 0, 0},
      {23, FG::kLower, "feet_moving_together", "ankles approaching along the hip line",
       RK::kDirectionVelocity, kLeftHip, kRightHip, kRoot, kLeftAnkle, kRightAnkle, true, BU::kHumerus, 1.5,
       1.3, 0.1},
      {24, FG::kLower, "feet_moving_apart", "ankles moving apart along the hip line", RK::kDirectionVelocity,
       kLeftHip, kRightHip, kRoot, kRightAnkle, kLeftAnkle, true, BU::kHumerus, 1.5, 1.3, 0.1},
      {25, FG::kLower, "rfoot_fast", "right foot fast (the slower of toes and ankle)", RK::kSpeed, kRoot,
       kRoot, kRoot, kRightToes, kRightAnkle, true, BU::kHumerus, 2.5, 2.0, 0.1},
      {26, FG::kLower, "lfoot_fast", "left foot fast (the slower of toes and ankle)", RK::kSpeed, kRoot,
       kRoot, kRoot, kLeftToes, kLeftAnkle, true, BU::kHumerus, 2.5, 2.0, 0.1},
      {27, FG::kMix, "rhumerus_abducted", "right upper arm away from the spine's direction",
       RK::kSegmentAngle, kNeck, kRoot, kRoot, kRightElbow, kRightShoulder, true, BU::kDegrees, 30, 25, 0},
      {28, FG::kMix, "lhumerus_abducted", "left upper arm away from the spine's direction", RK::kSegmentAngle,
       kNeck, kRoot, kRoot, kLeftElbow, kLeftShoulder, true, BU::kDegrees, 30, 25, 0},
      {29, FG::kMix, "rfemur_abducted", "right thigh away from the spine's direction", RK::kSegmentAngle,
       kNeck, kRoot, kRoot, kRightKnee, kRightHip, true, BU::kDegrees, 50, 45, 0},
      {30, FG::kMix, "lfemur_abducted", "left thigh away from the spine's direction", RK::kSegmentAngle,
       kNeck, kRoot, kRoot, kLeftKnee, kLeftHip, true, BU::kDegrees, 50, 45, 0},
      {31, FG::kMix, "root_behind_frontal_plane", "root behind the plane of the ankles and the neck",
       RK::kPlaneDistance, kLeftAnkle, kNeck, kRightAnkle, kRoot, kRoot, false, BU::kHumerus, -0.5, -0.35, 0},
      {32, FG::kMix, "spine_horizontal", "root-to-neck direction horizontal", RK::kVerticalTilt, kRoot, kNeck,
       kRoot, kRoot, kRoot, false, BU::kDegrees, 20, 30, 0},
      {33, FG::kMix, "rhand_low", "right hand low, above the lowest other point", RK::kHeightAboveLowest,
       kRoot, kRoot, kRoot, kRightHand, kRightWrist, true, BU::kHumerus, 1.2, 1.4, 0},
      {34, FG::kMix, "lhand_low", "left hand low, above the lowest other point", RK::kHeightAboveLowest,
       kRoot, kRoot, kRoot, kLeftHand, kLeftWrist, true, BU::kHumerus, 1.2, 1.4, 0},
      {35, FG::kMix, "shoulders_rotated_right", "left shoulder ahead of the right, relative to the hips",
       RK::kPlaneDistance, kRightHip, kLeftHip, kNeck, kLeftShoulder, kRightShoulder, true, BU::kHumerus, 0.4,
       0.35, 0},
      {36, FG::kMix, "shoulders_rotated_left", "right shoulder ahead of the left, relative to the hips",
       RK::kPlaneDistance, kRightHip, kLeftHip, kNeck, kLeftShoulder, kRightShoulder, true, BU::kHumerus,
       -0.4, -0.35, 0},
      {37, FG::kMix, "body_low", "vertical extent of the body small", RK::kVerticalExtent, kRoot, kRoot,
       kRoot, kRoot, kRoot, false, BU::kBodyHeight, 0.8, 0.9, 0},
      {38, FG::kMix, "body_spread", "extremities far apart on the floor plane", RK::kFloorDiameter, kRoot,
       kRoot, kRoot, kRoot, kRoot, false, BU::kHumerus, 3.25, 3.0, 0},
      {39, FG::kMix, "root_fast", "root fast", RK::kSpeed, kRoot, kRoot, kRoot, kRoot, kRoot, false,
       BU::kHumerus, 2.3, 2.0, 0.1},
  };
  return table;
}

using Track = std::vector<Eigen::Vector3d>;  // One role's position per feature frame.

Eigen::Vector3d Unit(const Eigen::Vector3d& v) {
  const double n = v.norm();
  return n > 1e-12 ? Eigen::Vector3d(v / n) : Eigen::Vector3d::Zero();
}

double AngleDeg(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  const double nu = u.norm(), nv = v.norm();
  if (nu < 1e-12 || nv < 1e-12) return 0;
  return std::acos(std::clamp(u.dot(v) / (nu * nv), -1.0, 1.0)) * 180 / M_PI;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The central difference of a per-frame quantity over ±k frames, one-sided at the ends.
template <typename T, typename F>
T Derivative(int frames, int t, int k, double dt, F&& at) {
  const int lo = std::max(0, t - k), hi = std::min(frames - 1, t + k);
  if (hi == lo) return at(t) * 0.0;
  return (at(hi) - at(lo)) / ((hi - lo) * dt);
}

}  // namespace

const char* JointRoleName(JointRole role) { return JointRoleNames()[static_cast<int>(role)].name; }

JointRoles MapJointRoles(const std::vector<std::string>& joint_names) {
  std::vector<std::string> lower;
  for (const std::string& n : joint_names) lower.push_back(Lower(n));
  JointRoles roles;
  roles.fill(-1);
  std::vector<std::string> missing;
  for (const RoleNames& r : JointRoleNames()) {
    for (const char* candidate : r.candidates) {
      const auto it = std::find(lower.begin(), lower.end(), candidate);
      if (it != lower.end()) {
        roles[static_cast<int>(r.role)] = static_cast<int>(it - lower.begin());
        break;
      }
    }
    if (roles[static_cast<int>(r.role)] < 0 && r.required) {
      std::ostringstream m;
      m << r.name << " (tried";
      for (const char* candidate : r.candidates) m << ' ' << candidate;
      m << ')';
      missing.push_back(m.str());
    }
  }
  if (!missing.empty()) {
    std::ostringstream m;
    m << "the skeleton lacks joints the relational features need: ";
    for (size_t i = 0; i < missing.size(); ++i) m << (i ? "; " : "") << missing[i];
    throw std::invalid_argument(m.str());
  }
  for (const RoleNames& r : JointRoleNames()) {  // Fallbacks are required roles, found above.
    int& index = roles[static_cast<int>(r.role)];
    if (index < 0) index = roles[static_cast<int>(r.fallback)];
  }
  return roles;
}

const char* FeatureGroupName(FeatureGroup group) {
  switch (group) {
    case FeatureGroup::kUpper:
      return "upper";
    case FeatureGroup::kLower:
      return "lower";
    case FeatureGroup::kMix:
      return "mix";
  }
  return "?";
}

FeatureGroup ParseFeatureGroup(const std::string& name) {
  for (FeatureGroup g : {FeatureGroup::kUpper, FeatureGroup::kLower, FeatureGroup::kMix})
    if (name == FeatureGroupName(g)) return g;
  throw std::invalid_argument("unknown feature group '" + name + "' (expected upper, lower or mix)");
}

const std::vector<RelationalFeatureDef>& RelationalFeatureTable() { return Table(); }

std::vector<int> FeatureGroupMembers(FeatureGroup group) {
  std::vector<int> members;
  for (int i = 0; i < kNumRelationalFeatures; ++i)
    if (Table()[i].group == group) members.push_back(i);
  return members;
}

int FeatureToSourceFrame(int feature_frame, double feature_rate_hz, double source_rate_hz,
                         int source_frames) {
  const double t = feature_frame / feature_rate_hz;
  return std::clamp(static_cast<int>(std::lround(t * source_rate_hz)), 0, std::max(0, source_frames - 1));
}

int RelationalFeatures::SourceFrame(int feature_frame) const {
  return FeatureToSourceFrame(feature_frame, frame_rate_hz, source_frame_rate_hz, source_frames);
}

std::uint64_t GroupBits(std::uint64_t all_bits, FeatureGroup group) {
  std::uint64_t out = 0;
  int k = 0;
  for (int i : FeatureGroupMembers(group)) out |= ((all_bits >> i) & 1u) << k++;
  return out;
}

RelationalFeatures ComputeRelationalFeatures(const PoseFeatures& positions,
                                             const RelationalFeatureOptions& options) {
  MOCAP_CHECK(positions.NumFrames() > 0, "relational features: the motion has no frames");
  MOCAP_CHECK(positions.frame_rate_hz > 0, "relational features: the motion's frame rate is not positive");
  MOCAP_CHECK(options.frame_rate_hz > 0, "relational features: frame_rate_hz must be positive");
  const JointRoles roles = MapJointRoles(positions.joint_names);
  RelationalFeatures out;
  out.frame_rate_hz = options.frame_rate_hz;
  out.source_frame_rate_hz = positions.frame_rate_hz;
  out.source_frames = positions.NumFrames();

  // Resample the roles' joints to the feature rate.
  const int n_src = positions.NumFrames();
  const double ratio = positions.frame_rate_hz / options.frame_rate_hz;  // Source frames per feature frame.
  const int frames = static_cast<int>(std::floor((n_src - 1) / ratio + 1e-9)) + 1;
  std::array<Track, kNumJointRoles> track;
  for (int r = 0; r < kNumJointRoles; ++r) {
    const int j = roles[r];
    track[r].resize(frames);
    for (int t = 0; t < frames; ++t) {
      const double u = t * ratio;
      const int i0 = std::min(static_cast<int>(std::floor(u + 1e-9)), n_src - 1),
                i1 = std::min(i0 + 1, n_src - 1);
      const double w = std::clamp(u - i0, 0.0, 1.0);
      const Eigen::Vector3d p0(positions.x_m(i0, j), positions.y_m(i0, j), positions.z_m(i0, j));
      const Eigen::Vector3d p1(positions.x_m(i1, j), positions.y_m(i1, j), positions.z_m(i1, j));
      track[r][t] = (1 - w) * p0 + w * p1;
    }
  }
  const auto at = [&](JointRole role) -> const Track& { return track[static_cast<int>(role)]; };
  const auto median_distance = [&](JointRole a, JointRole b) {
    std::vector<double> d(frames);
    for (int t = 0; t < frames; ++t) d[t] = (at(a)[t] - at(b)[t]).norm();
    return Median(std::move(d));
  };
  BodyLengths& body = out.body;
  body.humerus_m =
      0.5 * (median_distance(kRightShoulder, kRightElbow) + median_distance(kLeftShoulder, kLeftElbow));
  body.shoulder_width_m = median_distance(kLeftShoulder, kRightShoulder);
  body.hip_width_m = median_distance(kLeftHip, kRightHip);
  body.upper_spine_m = median_distance(kChest, kNeck);
  body.body_height_m =
      0.5 * (median_distance(kLeftAnkle, kLeftKnee) + median_distance(kLeftKnee, kLeftHip) +
             median_distance(kRightAnkle, kRightKnee) + median_distance(kRightKnee, kRightHip)) +
      median_distance(kRoot, kNeck) + median_distance(kNeck, kHeadTop);
  const std::pair<const char*, double> lengths[] = {
      {"humerus length", body.humerus_m},
      {"shoulder width", body.shoulder_width_m},
      {"hip width", body.hip_width_m},
      {"upper-spine length (chest to neck)", body.upper_spine_m},
      {"body height", body.body_height_m}};
  for (const auto& [name, value] : lengths)
    MOCAP_CHECK(value > 1e-6, "relational features: the skeleton's " << name << " is zero");
  const auto unit_length = [&](BodyUnit u) {
    switch (u) {
      case BodyUnit::kDegrees:
        return 1.0;
      case BodyUnit::kHumerus:
        return body.humerus_m;
      case BodyUnit::kShoulderWidth:
        return body.shoulder_width_m;
      case BodyUnit::kHipWidth:
        return body.hip_width_m;
      case BodyUnit::kUpperSpine:
        return body.upper_spine_m;
      case BodyUnit::kBodyHeight:
        return body.body_height_m;
    }
    return 1.0;
  };

  // The distinct joints behind the roles, for the lowest and highest points of the body.
  std::vector<int> distinct_roles;
  for (int r = 0; r < kNumJointRoles; ++r) {
    bool seen = false;
    for (int s : distinct_roles) seen = seen || roles[s] == roles[r];
    if (!seen) distinct_roles.push_back(r);
  }
  const JointRole spread_roles[] = {kLeftAnkle, kRightAnkle, kLeftWrist, kRightWrist, kHeadTop, kRoot};

  const double dt = 1 / options.frame_rate_hz;
  out.values.resize(frames, kNumRelationalFeatures);
  out.strength.resize(frames, kNumRelationalFeatures);
  out.bits.assign(frames, 0);
  for (int f = 0; f < kNumRelationalFeatures; ++f) {
    const RelationalFeatureDef& d = Table()[f];
    const Track &A = at(d.a), &B = at(d.b), &C = at(d.c), &P = at(d.p);
    const Track& R = d.has_ref ? at(d.ref) : A;
    const int k = std::max(1, static_cast<int>(std::lround(d.window_s * options.frame_rate_hz / 2)));
    const auto normal = [&](int t) { return Unit((B[t] - A[t]).cross(C[t] - A[t])); };
    const auto direction = [&](int t) { return Unit(B[t] - A[t]); };
    const auto relative = [&](int t) { return Eigen::Vector3d(P[t] - R[t]); };
    const auto lowest_other = [&](int t) {
      double lowest = INFINITY;
      for (int r : distinct_roles) {
        if (d.has_ref &&
            (roles[r] == roles[static_cast<int>(d.p)] || roles[r] == roles[static_cast<int>(d.ref)]))
          continue;
        lowest = std::min(lowest, track[r][t].y());
      }
      return lowest;
    };
    for (int t = 0; t < frames; ++t) {
      double v = 0;
      switch (d.kind) {
        case RK::kPlaneDistance:
          v = relative(t).dot(normal(t));
          break;
        case RK::kDirectionDistance:
          v = relative(t).dot(direction(t));
          break;
        case RK::kPlaneVelocity:
          v = Derivative<Eigen::Vector3d>(frames, t, k, dt, relative).dot(normal(t));
          break;
        case RK::kDirectionVelocity:
          v = Derivative<Eigen::Vector3d>(frames, t, k, dt, relative).dot(direction(t));
          break;
        case RK::kDistanceRate:
          v = Derivative<double>(frames, t, k, dt, [&](int s) { return relative(s).norm(); });
          break;
        case RK::kJointAngle:
          v = AngleDeg(A[t] - B[t], C[t] - B[t]);
          break;
        case RK::kSegmentAngle:
          v = AngleDeg(B[t] - A[t], relative(t));
          break;
        case RK::kSpeed: {
          v = Derivative<Eigen::Vector3d>(frames, t, k, dt, [&](int s) { return P[s]; }).norm();
          if (d.has_ref)
            v = std::min(v,
                         Derivative<Eigen::Vector3d>(frames, t, k, dt, [&](int s) { return R[s]; }).norm());
          break;
        }
        case RK::kHeightAboveLowest:
          v = P[t].y() - lowest_other(t);
          break;
        case RK::kVerticalTilt:
          v = std::abs(AngleDeg(B[t] - A[t], Eigen::Vector3d::UnitY()) - 90);
          break;
        case RK::kVerticalExtent: {
          double lo = INFINITY, hi = -INFINITY;
          for (int r : distinct_roles) lo = std::min(lo, track[r][t].y()), hi = std::max(hi, track[r][t].y());
          v = hi - lo;
          break;
        }
        case RK::kFloorDiameter: {
          for (const JointRole r1 : spread_roles)
            for (const JointRole r2 : spread_roles) {
              const Eigen::Vector3d delta = at(r1)[t] - at(r2)[t];
              v = std::max(v, std::hypot(delta.x(), delta.z()));
            }
          break;
        }
      }
      out.values(t, f) = v / unit_length(d.unit);
    }
    // Hysteresis on the strength: on at >= 1, off at <= 0, else the previous frame's bit.
    bool on = false;
    for (int t = 0; t < frames; ++t) {
      const double s = (out.values(t, f) - d.off_threshold) / (d.on_threshold - d.off_threshold);
      out.strength(t, f) = s;
      if (s >= 1)
        on = true;
      else if (s <= 0)
        on = false;
      if (on) out.bits[t] |= std::uint64_t{1} << f;
    }
  }
  return out;
}

}  // namespace mocap
