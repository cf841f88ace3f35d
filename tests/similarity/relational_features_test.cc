// Relational features: each of the 39 relations on and off at its stated thresholds on constructed poses, hysteresis
// under noise smaller than its gap, the left and right features as mirror images, invariance to rotation about
// the vertical, floor translation and body size, and the CMU 35 walk's foot features toggling at its steps.
#include "similarity/relational_features.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "core/io/motion_file.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

// A standing body facing +z (left is +x, Y up) with ASF joint names, metres; humerus 0.3007 m, shoulder width
// 0.36 m, hip width 0.2 m, upper spine 0.2 m.
std::map<std::string, Eigen::Vector3d> StandingPose() {
  return {
      {"root", {0, 1.0, 0}},       {"lfemur", {0.1, 0.95, 0}},    {"rfemur", {-0.1, 0.95, 0}},
      {"ltibia", {0.1, 0.5, 0}},   {"rtibia", {-0.1, 0.5, 0}},    {"lfoot", {0.1, 0.08, 0}},
      {"rfoot", {-0.1, 0.08, 0}},  {"ltoes", {0.1, 0.02, 0.12}},  {"rtoes", {-0.1, 0.02, 0.12}},
      {"thorax", {0, 1.3, 0}},     {"lowerneck", {0, 1.5, 0}},    {"head", {0, 1.6, 0}},
      {"head_end", {0, 1.78, 0}},  {"lhumerus", {0.18, 1.45, 0}}, {"rhumerus", {-0.18, 1.45, 0}},
      {"lradius", {0.2, 1.15, 0}}, {"rradius", {-0.2, 1.15, 0}},  {"lwrist", {0.21, 0.9, 0}},
      {"rwrist", {-0.21, 0.9, 0}}, {"lfingers", {0.21, 0.8, 0}},  {"rfingers", {-0.21, 0.8, 0}},
  };
}
using Pose = std::map<std::string, Eigen::Vector3d>;

// Frames of poses as features at 30 Hz (the features' own rate: no resampling).
PoseFeatures Features(const std::vector<Pose>& frames, double rate_hz = 30) {
  PoseFeatures f;
  for (const auto& [name, p] : frames[0]) f.joint_names.push_back(name);
  const int n = static_cast<int>(frames.size()), j = static_cast<int>(f.joint_names.size());
  f.frame_rate_hz = rate_hz;
  f.x_m.resize(n, j), f.y_m.resize(n, j), f.z_m.resize(n, j);
  for (int t = 0; t < n; ++t)
    for (int k = 0; k < j; ++k) {
      const Eigen::Vector3d& p = frames[t].at(f.joint_names[k]);
      f.x_m(t, k) = p.x(), f.y_m(t, k) = p.y(), f.z_m(t, k) = p.z();
    }
  return f;
}

bool Bit(const RelationalFeatures& r, int frame, int id) { return (r.bits[frame] >> (id - 1)) & 1u; }
double Value(const RelationalFeatures& r, int frame, int id) { return r.values(frame, id - 1); }
const RelationalFeatureDef& Def(int id) { return RelationalFeatureTable()[id - 1]; }

TEST(RelationalFeatures, TableHas39FeaturesInThreeGroups) {
  ASSERT_EQ(RelationalFeatureTable().size(), 39u);
  for (int i = 0; i < 39; ++i) EXPECT_EQ(RelationalFeatureTable()[i].id, i + 1);
  EXPECT_EQ(FeatureGroupMembers(FeatureGroup::kUpper).size(), 14u);
  EXPECT_EQ(FeatureGroupMembers(FeatureGroup::kLower).size(), 12u);
  EXPECT_EQ(FeatureGroupMembers(FeatureGroup::kMix).size(), 13u);
  for (const RelationalFeatureDef& d : RelationalFeatureTable())
    EXPECT_NE(d.on_threshold, d.off_threshold) << d.name;
}

TEST(RelationalFeatures, StandingStillHasEveryFeatureOff) {
  const RelationalFeatures r = ComputeRelationalFeatures(Features(std::vector<Pose>(10, StandingPose())));
  ASSERT_EQ(r.NumFrames(), 10);
  for (int t = 0; t < 10; ++t) EXPECT_EQ(r.bits[t], 0u) << "frame " << t;
  EXPECT_NEAR(r.body.humerus_m, std::hypot(0.02, 0.3), 1e-12);
  EXPECT_NEAR(r.body.shoulder_width_m, 0.36, 1e-12);
  EXPECT_NEAR(r.body.hip_width_m, 0.2, 1e-12);
  EXPECT_NEAR(r.body.upper_spine_m, 0.2, 1e-12);
}

// One pose per value of a parameter; returns the feature's values and bits. Values on a ramp that crosses
// both thresholds up and then down check the switch points: on first at the on threshold, off at the off one.
struct Sweep {
  std::vector<double> values;
  std::vector<bool> bits;
};
template <typename F>
Sweep SweepFeature(int id, const std::vector<double>& params, F&& pose_at) {
  std::vector<Pose> frames;
  for (double p : params) frames.push_back(pose_at(p));
  const RelationalFeatures r = ComputeRelationalFeatures(Features(frames));
  Sweep s;
  for (int t = 0; t < r.NumFrames(); ++t)
    s.values.push_back(Value(r, t, id)), s.bits.push_back(Bit(r, t, id));
  return s;
}

// A ramp of positions from `from` to `to` and back in `steps` steps each way.
std::vector<double> UpAndDown(double from, double to, int steps) {
  std::vector<double> v;
  for (int i = 0; i <= steps; ++i) v.push_back(from + (to - from) * i / steps);
  for (int i = steps - 1; i >= 0; --i) v.push_back(from + (to - from) * i / steps);
  return v;
}

// Checks that the bit follows the hysteresis of feature id over a sweep: for each frame, the expected bit from
// the stated thresholds applied to the expected value.
void ExpectHysteresis(int id, const Sweep& s, const std::vector<double>& expected_values) {
  const RelationalFeatureDef& d = Def(id);
  bool on = false;
  int switches = 0;
  for (std::size_t t = 0; t < s.values.size(); ++t) {
    EXPECT_NEAR(s.values[t], expected_values[t], 1e-9) << d.name << " frame " << t;
    const double strength = (expected_values[t] - d.off_threshold) / (d.on_threshold - d.off_threshold);
    const bool was = on;
    if (strength >= 1)
      on = true;
    else if (strength <= 0)
      on = false;
    switches += was != on;
    EXPECT_EQ(s.bits[t], on) << d.name << " frame " << t << " value " << s.values[t];
  }
  EXPECT_EQ(switches, 2) << d.name << ": the sweep should switch it on once and off once";
}

TEST(RelationalFeatures, HandAboveNeckSwitchesAtItsThresholds) {
  // The wrist raised straight up to h above the neck: value h / upper spine (0.2 m).
  const std::vector<double> heights = UpAndDown(-0.0513, 0.0787, 26);
  for (const auto& [id, wrist] : {std::pair{3, "rwrist"}, std::pair{4, "lwrist"}}) {
    const Sweep s = SweepFeature(id, heights, [&](double h) {
      Pose p = StandingPose();
      p[wrist] = Eigen::Vector3d(p[wrist].x(), 1.5 + h, 0.1);
      return p;
    });
    std::vector<double> expected;
    for (double h : heights) expected.push_back(h / 0.2);
    ExpectHysteresis(id, s, expected);
  }
}

// The standing pose with the limb at `joint` bent to deg degrees between its segments (180: straight): the
// distal joint moved to `length_m` from `joint`, swung from the line back to `proximal` towards `direction`.
Pose BentLimb(const char* proximal, const char* joint, const char* distal, double length_m,
              const Eigen::Vector3d& direction, double deg) {
  Pose p = StandingPose();
  const double a = deg * std::numbers::pi / 180;
  const Eigen::Vector3d j = p[joint], up = (p[proximal] - j).normalized();
  p[distal] = j + length_m * (std::cos(a) * up + std::sin(a) * direction);
  return p;
}

TEST(RelationalFeatures, ElbowAndKneeBentSwitchAtTheirAngles) {
  const std::vector<double> angles = UpAndDown(179, 89, 45);
  const Eigen::Vector3d forward(0, 0, 1), back(0, 0, -1);  // Forearms swing forward, shanks back.
  struct Limb {
    int id;
    const char *proximal, *joint, *distal;
    double length_m;
    Eigen::Vector3d direction;
  };
  for (const Limb& l : {Limb{7, "rhumerus", "rradius", "rwrist", 0.25, forward},
                        Limb{8, "lhumerus", "lradius", "lwrist", 0.25, forward},
                        Limb{20, "rfemur", "rtibia", "rfoot", 0.42, back},
                        Limb{21, "lfemur", "ltibia", "lfoot", 0.42, back}}) {
    const Sweep sweep = SweepFeature(l.id, angles, [&](double deg) {
      return BentLimb(l.proximal, l.joint, l.distal, l.length_m, l.direction, deg);
    });
    ExpectHysteresis(l.id, sweep, angles);
  }
}

TEST(RelationalFeatures, FootBehindTheOtherLegOnBothSides) {
  // The ankle moved back by d (z < 0): value d / humerus; moved forward it stays off.
  const double hl = std::hypot(0.02, 0.3);
  const std::vector<double> d = UpAndDown(-0.0537, 0.1463, 20);
  for (const auto& [id, ankle] : {std::pair{15, "rfoot"}, std::pair{16, "lfoot"}}) {
    const Sweep s = SweepFeature(id, d, [&](double back) {
      Pose p = StandingPose();
      p[ankle].z() = -back;
      return p;
    });
    std::vector<double> expected;
    // The plane of the other leg (root, hip, ankle) is the frontal plane x-y here: distance = back.
    for (double back : d) expected.push_back(back / hl);
    ExpectHysteresis(id, s, expected);
  }
}

TEST(RelationalFeatures, ArmsAndThighsAbductedSwitchAtTheirAngles) {
  const std::vector<double> angles = UpAndDown(0.7, 60.7, 30);
  for (const auto& [id, from, to, len] :
       {std::tuple{27, "rhumerus", "rradius", 0.3}, std::tuple{28, "lhumerus", "lradius", 0.3},
        std::tuple{29, "rfemur", "rtibia", 0.45}, std::tuple{30, "lfemur", "ltibia", 0.45}}) {
    const double side = from[0] == 'r' ? -1 : 1;
    const Sweep s = SweepFeature(id, angles, [&](double deg) {
      Pose p = StandingPose();
      const double a = deg * std::numbers::pi / 180;
      p[to] = p[from] + len * Eigen::Vector3d(side * std::sin(a), -std::cos(a), 0);
      return p;
    });
    ExpectHysteresis(id, s, angles);
  }
}

TEST(RelationalFeatures, SpineHorizontalSwitchesInItsAngleBand) {
  // The neck rotated forward about the root by `lean` degrees: the value, the spine's angle from
  // horizontal, is 90 - lean.
  const std::vector<double> lean = UpAndDown(0.5, 85.5, 85);
  const Sweep s = SweepFeature(32, lean, [](double deg) {
    Pose p = StandingPose();
    const double a = deg * std::numbers::pi / 180;
    p["lowerneck"] = p["root"] + 0.5 * Eigen::Vector3d(0, std::cos(a), std::sin(a));
    return p;
  });
  std::vector<double> expected;
  for (double l : lean) expected.push_back(90 - l);
  ExpectHysteresis(32, s, expected);
}

// A velocity feature's case: joints moved along their directions at a fraction of a speed v that ramps from 0
// to 4 humerus lengths per second and back; the feature's value is factor * v.
struct MovingCase {
  int id;
  std::vector<std::pair<std::string, Eigen::Vector3d>> moves;  // Joint, velocity per unit of v.
  double factor;
  std::function<void(Pose&)> start = nullptr;  // Changes to the standing pose before the motion.
};

TEST(RelationalFeatures, EveryVelocityFeatureSwitchesAtItsSpeeds) {
  const double hl = std::hypot(0.02, 0.3);
  const Eigen::Vector3d fwd(0, 0, 1), up(0, 1, 0), left(1, 0, 0);
  const Pose rest = StandingPose();
  const Eigen::Vector3d r_out = (rest.at("rwrist") - rest.at("root")).normalized();
  const Eigen::Vector3d l_out = (rest.at("lwrist") - rest.at("root")).normalized();
  const std::vector<MovingCase> cases = {
      {1, {{"rwrist", fwd}, {"rfingers", fwd}}, 1},  // Forward, relative to the still neck.
      {2, {{"lwrist", fwd}, {"lfingers", fwd}}, 1},
      {5, {{"rwrist", up}, {"rfingers", up}}, 1},  // Up the spine's direction.
      {6, {{"lwrist", up}, {"lfingers", up}}, 1},
      // Approaching: the distance shrinks at v (from 3 m apart: they close by 2.44 m and never meet).
      {10,
       {{"rwrist", 0.5 * left}, {"lwrist", -0.5 * left}},
       -1,
       [](Pose& p) { p["rwrist"].x() = -1.5, p["lwrist"].x() = 1.5; }},
      {11, {{"rwrist", r_out}, {"rfingers", r_out}}, 1},  // Along the ray from the root.
      {12, {{"lwrist", l_out}, {"lfingers", l_out}}, 1},
      {13, {{"rfingers", fwd}}, 1},
      {14, {{"lfingers", fwd}}, 1},
      {23, {{"lfoot", -left}}, 1},  // The left ankle moves right, toward the right one.
      {24, {{"lfoot", left}}, 1},
      {25, {{"rfoot", fwd}, {"rtoes", fwd}}, 1},
      {26, {{"lfoot", fwd}, {"ltoes", fwd}}, 1},
      {39, {{"root", fwd}}, 1},
  };
  std::vector<double> speed_hl;  // Per frame.
  for (int i = 0; i <= 60; ++i) speed_hl.push_back(4.0 * i / 60);
  for (int i = 59; i >= 0; --i) speed_hl.push_back(4.0 * i / 60);
  for (const MovingCase& c : cases) {
    std::vector<Pose> frames;
    double travelled = 0;  // In units of v's path, metres.
    Pose start = rest;
    if (c.start) c.start(start);
    for (double v : speed_hl) {
      travelled += v * hl / 30;
      Pose p = start;
      for (const auto& [joint, direction] : c.moves) p[joint] += travelled * direction;
      frames.push_back(p);
    }
    const RelationalFeatures r = ComputeRelationalFeatures(Features(frames));
    const RelationalFeatureDef& d = Def(c.id);
    bool on = false;
    int switches = 0;
    for (int t = 0; t < r.NumFrames(); ++t) {
      // The central difference over +-k frames of a speed ramping by 4/60 per frame lags by half a frame:
      // within k * 4/60 of the frame's speed (k <= 4), and exactly the hysteresis of its own values.
      EXPECT_NEAR(Value(r, t, c.id), c.factor * speed_hl[t], 4 * 4.0 / 60 + 1e-9) << d.name << " frame " << t;
      const double strength = (Value(r, t, c.id) - d.off_threshold) / (d.on_threshold - d.off_threshold);
      const bool was = on;
      if (strength >= 1)
        on = true;
      else if (strength <= 0)
        on = false;
      switches += was != on;
      EXPECT_EQ(Bit(r, t, c.id), on) << d.name << " frame " << t;
    }
    EXPECT_EQ(switches, 2) << d.name << ": the ramp should switch it on once and off once";
  }
}

TEST(RelationalFeatures, EveryOtherPositionFeatureSwitchesAtItsThresholds) {
  const double hl = std::hypot(0.02, 0.3);
  struct Sweeping {
    int id;
    std::vector<double> params;
    std::function<Pose(double)> pose;
    std::function<double(double)> value;  // The expected value at a parameter.
  };
  const auto wrists_apart = [](double s) {
    Pose p = StandingPose();
    p["rwrist"].x() = -s / 2, p["lwrist"].x() = s / 2;
    return p;
  };
  const auto ankles_apart = [](double s) {
    Pose p = StandingPose();
    p["rfoot"].x() = -s / 2, p["lfoot"].x() = s / 2;
    return p;
  };
  const auto raised = [](const char* joint) {
    return [joint](double h) {
      Pose p = StandingPose();
      p[joint].y() = h;
      return p;
    };
  };
  const auto shoulders = [](double d) {
    Pose p = StandingPose();
    p["lhumerus"].z() = d, p["rhumerus"].z() = -d;  // The elbows with them: humerus lengths stay.
    p["lradius"].z() = d, p["rradius"].z() = -d;
    return p;
  };
  const std::vector<Sweeping> cases = {
      // Wrists apart along the shoulder line: separation / shoulder width (0.36 m).
      {9, UpAndDown(0.4137, 1.0137, 30), wrists_apart, [](double s) { return s / 0.36; }},
      // Toes raised above the lowest point (the other toes, 0.02 m).
      {17, UpAndDown(0.0213, 0.4513, 43), raised("rtoes"), [&](double h) { return (h - 0.02) / hl; }},
      {18, UpAndDown(0.0213, 0.4513, 43), raised("ltoes"), [&](double h) { return (h - 0.02) / hl; }},
      // Ankles apart along the hip line, in humerus lengths; crossed over, in hip widths (0.2 m).
      {19, UpAndDown(0.2013, 0.8013, 30), ankles_apart, [&](double s) { return s / hl; }},
      {22, UpAndDown(0.1013, -0.0587, 16), ankles_apart, [](double s) { return s / 0.2; }},
      // The root moved back from the plane of the ankles and the neck (the x-y plane here).
      {31, UpAndDown(0.0513, -0.2487, 30),
       [](double z) {
         Pose p = StandingPose();
         p["root"].z() = z;
         return p;
       },
       [&](double z) { return z / hl; }},
      // A hand lowered: its height above the lowest point other than itself and its wrist (the toes).
      {33, UpAndDown(0.8013, 0.3013, 50), raised("rfingers"), [&](double h) { return (h - 0.02) / hl; }},
      {34, UpAndDown(0.8013, 0.3013, 50), raised("lfingers"), [&](double h) { return (h - 0.02) / hl; }},
      // Shoulders turned: the left one ahead by 2d (right turn), or behind (left turn).
      {35, UpAndDown(0.0013, 0.0813, 40), shoulders, [&](double d) { return 2 * d / hl; }},
      {36, UpAndDown(-0.0013, -0.0813, 40), shoulders, [&](double d) { return 2 * d / hl; }},
      // Extremities spread on the floor: the wrists' separation is the diameter once over 0.2 m.
      {38, UpAndDown(0.4213, 1.2213, 40), wrists_apart, [&](double s) { return s / hl; }},
  };
  for (const Sweeping& c : cases) {
    std::vector<double> expected;
    for (double x : c.params) expected.push_back(c.value(x));
    ExpectHysteresis(c.id, SweepFeature(c.id, c.params, c.pose), expected);
  }
  // The body compressed towards the floor by f: vertical extent 1.76 f over the body height 1.65 m (tibia 0.42
  // + femur 0.45 + root to neck 0.5 + neck to head top 0.28), measured on the standing frames, which are
  // more than half of them (body lengths are medians over frames).
  std::vector<double> f(101, 1.0);
  for (double x : UpAndDown(1.0013, 0.6013, 40)) f.push_back(x);
  const Sweep s = SweepFeature(37, f, [](double k) {
    Pose p = StandingPose();
    for (auto& [name, position] : p) position.y() = 0.02 + k * (position.y() - 0.02);
    return p;
  });
  std::vector<double> expected;
  for (double k : f) expected.push_back(1.76 * k / 1.65);
  ExpectHysteresis(37, s, expected);
}

TEST(RelationalFeatures, HysteresisHoldsUnderNoiseSmallerThanTheGap) {
  // rhand_above_neck: on at 0.2, off at 0 upper-spine lengths. The wrist goes above the on threshold, then
  // jitters around the middle of the gap by less than half the gap: the bit must stay on throughout, and
  // switch off only when the wrist goes below the off threshold.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.045, 0.045);  // In upper-spine lengths; half gap is 0.1.
  std::vector<double> h = {-0.1, 0.25};
  for (int i = 0; i < 200; ++i) h.push_back(0.1 + noise(rng));
  h.push_back(-0.05);
  for (int i = 0; i < 50; ++i) h.push_back(0.1 + noise(rng));
  const Sweep s = SweepFeature(3, h, [](double v) {
    Pose p = StandingPose();
    p["rwrist"] = Eigen::Vector3d(-0.21, 1.5 + 0.2 * v, 0.1);
    return p;
  });
  EXPECT_FALSE(s.bits[0]);
  for (int t = 1; t <= 201; ++t) EXPECT_TRUE(s.bits[t]) << "frame " << t << " value " << s.values[t];
  for (std::size_t t = 202; t < s.bits.size(); ++t) EXPECT_FALSE(s.bits[t]) << "frame " << t;
}

// Motion data as features, from the CMU 35 walk (real ASF/AMC).
PoseFeatures Cmu35Walk(const std::string& data) {
  const MotionFile file = ReadMotionFile(data + "/35_01.amc", data + "/35.asf");
  return ComputePoseFeatures(file.model, file.motion);
}

TEST(RelationalFeatures, LeftAndRightFeaturesAreMirrorImages) {
  MOCAP_TEST_DATA_PATH(data, "motion/cmu-35-asfamc");
  const PoseFeatures f = Cmu35Walk(data);
  PoseFeatures m = f;  // Reflected through x = 0, left and right names swapped.
  m.x_m = -f.x_m;
  const std::vector<std::string> names = f.joint_names;
  const auto has = [&](const std::string& n) {
    return std::find(names.begin(), names.end(), n) != names.end();
  };
  for (std::string& n : m.joint_names) {  // lfemur <-> rfemur, but lowerback stays.
    const std::string other = (n[0] == 'l' ? "r" : "l") + n.substr(1);
    if ((n[0] == 'l' || n[0] == 'r') && has(other)) n = other;
  }
  const RelationalFeatures a = ComputeRelationalFeatures(f), b = ComputeRelationalFeatures(m);
  // Right/left pairs swap, the symmetric features keep their id, the shoulder rotations swap.
  std::map<int, int> mirror;
  for (int id : {1, 3, 5, 7, 11, 13, 15, 17, 20, 25, 27, 29, 33}) mirror[id] = id + 1, mirror[id + 1] = id;
  for (int id : {9, 10, 19, 22, 23, 24, 31, 32, 37, 38, 39}) mirror[id] = id;
  mirror[35] = 36, mirror[36] = 35;
  ASSERT_EQ(mirror.size(), 39u);
  for (const auto& [id, other] : mirror) {
    int differ = 0, on = 0;
    for (int t = 0; t < a.NumFrames(); ++t) differ += Bit(a, t, id) != Bit(b, t, other), on += Bit(a, t, id);
    EXPECT_EQ(differ, 0) << Def(id).name << " against the mirror's " << Def(other).name << " (" << on
                         << " frames on)";
  }
}

TEST(RelationalFeatures, BitsAreInvariantToVerticalRotationFloorTranslationAndScale) {
  MOCAP_TEST_DATA_PATH(data, "motion/cmu-35-asfamc");
  const PoseFeatures f = Cmu35Walk(data);
  const RelationalFeatures a = ComputeRelationalFeatures(f);
  for (const auto& [deg, dx, dz, scale] :
       {std::tuple{37.0, 1.5, -2.0, 1.0}, std::tuple{-120.0, -3.0, 0.5, 1.3},
        std::tuple{200.0, 0.0, 4.0, 0.7}}) {
    const double c = std::cos(deg * std::numbers::pi / 180), s = std::sin(deg * std::numbers::pi / 180);
    PoseFeatures g = f;
    g.x_m = scale * (c * f.x_m + s * f.z_m).array() + dx;
    g.z_m = scale * (-s * f.x_m + c * f.z_m).array() + dz;
    g.y_m = scale * f.y_m;
    const RelationalFeatures b = ComputeRelationalFeatures(g);
    ASSERT_EQ(a.NumFrames(), b.NumFrames());
    EXPECT_LT((a.values - b.values).cwiseAbs().maxCoeff(), 1e-9) << deg << " deg, scale " << scale;
    int differ = 0;
    for (int t = 0; t < a.NumFrames(); ++t) differ += a.bits[t] != b.bits[t];
    EXPECT_EQ(differ, 0) << deg << " deg, scale " << scale;
  }
}

TEST(RelationalFeatures, TheCmu35WalkTogglesItsFootFeaturesAtItsSteps) {
  MOCAP_TEST_DATA_PATH(data, "motion/cmu-35-asfamc");
  const PoseFeatures f = Cmu35Walk(data);
  const RelationalFeatures r = ComputeRelationalFeatures(f);
  EXPECT_EQ(r.frame_rate_hz, 30);
  EXPECT_EQ(r.NumFrames(), static_cast<int>(std::floor((f.NumFrames() - 1) * 30 / f.frame_rate_hz)) + 1);
  // Rising edges of each foot's "behind the other leg" and "fast": once per stride of that foot.
  const auto rising = [&](int id) {
    std::vector<int> edges;
    for (int t = 1; t < r.NumFrames(); ++t)
      if (Bit(r, t, id) && !Bit(r, t - 1, id)) edges.push_back(t);
    return edges;
  };
  const double duration_s = r.NumFrames() / r.frame_rate_hz;
  for (int id : {15, 16, 25, 26}) {
    const std::vector<int> edges = rising(id);
    ASSERT_GE(edges.size(), 2u) << Def(id).name;
    // Stride times of a walk lie within 0.8-1.6 s (cadence 75-150 steps/min).
    double mean_s = static_cast<double>(edges.back() - edges.front()) / (edges.size() - 1) / r.frame_rate_hz;
    std::cout << Def(id).name << ": " << edges.size() << " rising edges in " << duration_s
              << " s, mean stride " << mean_s << " s\n";
    EXPECT_GE(mean_s, 0.8) << Def(id).name;
    EXPECT_LE(mean_s, 1.6) << Def(id).name;
  }
  // The two feet alternate: between two rising edges of rfoot_fast, one of lfoot_fast.
  const std::vector<int> right = rising(25), left = rising(26);
  for (std::size_t i = 0; i + 1 < right.size(); ++i) {
    int between = 0;
    for (int t : left) between += t > right[i] && t < right[i + 1];
    EXPECT_EQ(between, 1) << "between right steps at " << right[i] << " and " << right[i + 1];
  }
}

TEST(RelationalFeatures, MissingRolesAreNamed) {
  try {
    MapJointRoles({"root", "lfemur", "rfemur"});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lknee (tried ltibia"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rwrist"), std::string::npos) << e.what();
  }
}

TEST(RelationalFeatures, RolesMapOntoEverySkeletonTheProjectReads) {
  // The fullbody model (and so the IK output): hands fall back to the wrists, head top to the head.
  const KinematicModel model = testing::FullBody();
  const JointRoles r = MapJointRoles(model.JointNames());
  EXPECT_EQ(model.JointNames()[r[static_cast<int>(JointRole::kRightHand)]], "r_wrist");
  EXPECT_EQ(model.JointNames()[r[static_cast<int>(JointRole::kHeadTop)]], "head");
  EXPECT_EQ(model.JointNames()[r[static_cast<int>(JointRole::kChest)]], "thorax");
  // CMU BVH in the common naming: LeftArm is the humerus, LeftShoulder the clavicle.
  const JointRoles b =
      MapJointRoles({"Hips", "LeftUpLeg", "LeftLeg", "LeftFoot", "RightUpLeg", "RightLeg", "RightFoot",
                     "Spine", "Spine1", "Neck", "Head", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
                     "RightShoulder", "RightArm", "RightForeArm", "RightHand"});
  EXPECT_EQ(b[static_cast<int>(JointRole::kLeftShoulder)], 12);
  EXPECT_EQ(b[static_cast<int>(JointRole::kLeftWrist)], 14);
  EXPECT_EQ(b[static_cast<int>(JointRole::kChest)], 8);
}

}  // namespace
}  // namespace mocap
