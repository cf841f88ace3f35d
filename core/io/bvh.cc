#include "core/io/bvh.h"

#include <cmath>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/forward_kinematics.h"
#include "core/io/file_util.h"
#include "core/io/number_format.h"
#include "core/io/text_tokens.h"
#include "core/units.h"

namespace mocap {

namespace {

// Deeper hierarchies are errors: the parser recurses per level (200 levels stay within the stack under
// AddressSanitizer too, whose frames are larger), and real skeletons are a few dozen deep.
constexpr int kMaxJointDepth = 200;

enum class Channel { kXpos, kYpos, kZpos, kXrot, kYrot, kZrot };

struct BvhJoint {
  Joint joint;
  std::vector<Channel> channels;
  int first_channel = 0;  // Index of its first value in a frame line.
};

class BvhParser {
 public:
  BvhParser(const std::string& source, const std::string& text, const BvhReadOptions& options)
      : source_(source), text_(text), options_(options), tokens_(Tokenize(text)) {}

  MotionFile Parse() {
    MOCAP_CHECK(std::isfinite(options_.length_to_m) && options_.length_to_m > 0,
                "BvhReadOptions::length_to_m must be positive");
    if (tokens_.empty()) throw Error(source_, "line 1", "empty file (expected HIERARCHY)");
    Expect("HIERARCHY");
    Expect("ROOT");
    ParseJoint(-1, 0);
    if (!AtEnd() && Peek().text != "MOTION")
      Fail("expected MOTION after the root's closing brace, got '" + std::string(Peek().text) + "'");
    Expect("MOTION");
    ExpectKeyword("Frames");
    const TextToken frames_token = Next("a frame count");
    long long num_frames = 0;
    if (!ParseInteger(frames_token.text, 0, 1LL << 40, &num_frames)) {
      FailAt(frames_token, "bad frame count '" + std::string(frames_token.text) + "'");
    }
    Expect("Frame");
    ExpectKeyword("Time");
    const TextToken time_token = Next("a frame time");
    double frame_time_s = 0;
    if (!ParseFiniteDouble(time_token.text, &frame_time_s) || frame_time_s <= 0) {
      FailAt(time_token, "bad frame time '" + std::string(time_token.text) + "' (expected seconds > 0)");
    }
    const long long channels = num_channels_;
    if (channels == 0) FailAt(time_token, "no channels in the hierarchy");
    const long long remaining = static_cast<long long>(tokens_.size() - position_);
    // Checked before any allocation: the file must hold every value.
    if (num_frames > remaining / channels) {
      const long long complete = remaining / channels;
      const TextToken& last = tokens_.back();
      FailAt(last, "truncated: 'Frames: " + std::to_string(num_frames) + "' but the file holds " +
                       std::to_string(complete) + " complete frames of " + std::to_string(channels) +
                       " values (" + std::to_string(remaining % channels) + " values left over)");
    }
    if (remaining > num_frames * channels) {
      FailAt(tokens_[position_ + num_frames * channels],
             "unexpected value after the last of " + std::to_string(num_frames) + " frames");
    }

    std::vector<Joint> joints;
    for (const BvhJoint& j : joints_) joints.push_back(j.joint);
    KinematicModel model = WithInputContext(source_, "HIERARCHY", [&] {
      return KinematicModel(std::filesystem::path(source_).stem().string(), std::move(joints));
    });
    double rate_hz = 1.0 / frame_time_s;
    if (std::abs(rate_hz - std::round(rate_hz)) < 1e-4 * rate_hz) rate_hz = std::round(rate_hz);
    Motion motion(model.JointNames(), static_cast<int>(num_frames), rate_hz);
    std::vector<double> values(channels);
    for (int f = 0; f < num_frames; ++f) {
      for (long long c = 0; c < channels; ++c) {
        const TextToken& t = tokens_[position_++];
        if (!ParseFiniteDouble(t.text, &values[c])) {
          FailAt(t, "frame " + std::to_string(f) + ": bad channel value '" + std::string(t.text) + "'");
        }
      }
      for (int j = 0; j < static_cast<int>(joints_.size()); ++j) {
        const BvhJoint& bj = joints_[j];
        Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
        Eigen::Vector3d position = Eigen::Vector3d::Zero();
        for (std::size_t c = 0; c < bj.channels.size(); ++c) {
          const double v = values[bj.first_channel + c];
          switch (bj.channels[c]) {
            case Channel::kXpos:
              position.x() = v;
              break;
            case Channel::kYpos:
              position.y() = v;
              break;
            case Channel::kZpos:
              position.z() = v;
              break;
            case Channel::kXrot:
              q = q * Eigen::AngleAxisd(DegToRad(v), Eigen::Vector3d::UnitX());
              break;
            case Channel::kYrot:
              q = q * Eigen::AngleAxisd(DegToRad(v), Eigen::Vector3d::UnitY());
              break;
            case Channel::kZrot:
              q = q * Eigen::AngleAxisd(DegToRad(v), Eigen::Vector3d::UnitZ());
              break;
          }
        }
        motion.LocalRotation(f, j) = q.normalized();
        if (j == 0) motion.RootPositionInWorld(f) = root_offset_ + position * options_.length_to_m;
      }
    }
    return {std::move(model), std::move(motion)};
  }

 private:
  bool AtEnd() const { return position_ >= tokens_.size(); }
  const TextToken& Peek() const { return tokens_[position_]; }
  int LastLine() const { return tokens_.empty() ? 1 : tokens_.back().line; }

  [[noreturn]] void FailAt(const TextToken& token, const std::string& message) const {
    throw Error(source_, "line " + std::to_string(token.line), message);
  }
  [[noreturn]] void Fail(const std::string& message) const {
    throw Error(source_, "line " + std::to_string(AtEnd() ? LastLine() : Peek().line), message);
  }

  const TextToken& Next(const char* what) {
    if (AtEnd()) Fail(std::string("unexpected end of file (expected ") + what + ")");
    return tokens_[position_++];
  }
  void Expect(std::string_view keyword) {
    if (AtEnd()) Fail("unexpected end of file (expected '" + std::string(keyword) + "')");
    if (Peek().text != keyword) {
      Fail("expected '" + std::string(keyword) + "', got '" + std::string(Peek().text) + "'");
    }
    ++position_;
  }
  // "Frames:" or "Frames :".
  void ExpectKeyword(std::string_view keyword) {
    const std::string with_colon = std::string(keyword) + ":";
    if (!AtEnd() && Peek().text == with_colon) {
      ++position_;
      return;
    }
    Expect(keyword);
    Expect(":");
  }
  Eigen::Vector3d ParseVector3() {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      const TextToken& t = Next("a number");
      if (!ParseFiniteDouble(t.text, &v[i])) FailAt(t, "bad number '" + std::string(t.text) + "'");
    }
    return v;
  }

  void AddJoint(BvhJoint joint, const TextToken& where) {
    if (!names_.insert(joint.joint.name).second)
      FailAt(where, "joint name '" + joint.joint.name + "' used twice");
    if (joints_.size() > tokens_.size()) FailAt(where, "too many joints");
    joints_.push_back(std::move(joint));
  }

  // After ROOT/JOINT: name { OFFSET ... CHANNELS ... children }.
  void ParseJoint(int parent, int depth) {
    const TextToken name = Next("a joint name");
    if (depth > kMaxJointDepth) {
      FailAt(name, "joints nested more than " + std::to_string(kMaxJointDepth) + " levels deep");
    }
    if (name.text == "{") FailAt(name, "missing joint name");
    Expect("{");
    Expect("OFFSET");
    const Eigen::Vector3d offset = ParseVector3() * options_.length_to_m;
    BvhJoint bj;
    bj.joint.name = std::string(name.text);
    bj.joint.parent = parent;
    if (parent < 0) {
      root_offset_ = offset;
    } else {
      bj.joint.offset_in_parent = offset;
    }
    if (!AtEnd() && Peek().text == "CHANNELS") {
      ++position_;
      const TextToken count_token = Next("a channel count");
      long long count = 0;
      if (!ParseInteger(count_token.text, 0, 6, &count)) {
        FailAt(count_token, "bad channel count '" + std::string(count_token.text) + "' (expected 0 to 6)");
      }
      bool has_position = false, has_rotation = false;
      for (long long c = 0; c < count; ++c) {
        const TextToken& t = Next("a channel name");
        static const std::pair<const char*, Channel> kNames[] = {
            {"Xposition", Channel::kXpos}, {"Yposition", Channel::kYpos}, {"Zposition", Channel::kZpos},
            {"Xrotation", Channel::kXrot}, {"Yrotation", Channel::kYrot}, {"Zrotation", Channel::kZrot}};
        bool found = false;
        for (const auto& [text, channel] : kNames) {
          if (t.text == text) {
            bj.channels.push_back(channel);
            (channel <= Channel::kZpos ? has_position : has_rotation) = true;
            found = true;
          }
        }
        if (!found) FailAt(t, "unknown channel '" + std::string(t.text) + "'");
      }
      if (has_position && parent >= 0) {
        FailAt(count_token,
               "joint '" + bj.joint.name +
                   "' has position channels; only the root may translate on the kinematic chain");
      }
      bj.joint.type = parent < 0 ? JointType::kFree : (has_rotation ? JointType::kBall : JointType::kFixed);
    } else {
      bj.joint.type = parent < 0 ? JointType::kFree : JointType::kFixed;
    }
    bj.first_channel = num_channels_;
    num_channels_ += static_cast<int>(bj.channels.size());
    const int index = static_cast<int>(joints_.size());
    AddJoint(std::move(bj), name);
    int num_end_sites = 0;
    while (true) {
      const TextToken& t = Next("JOINT, End Site or '}'");
      if (t.text == "}") return;
      if (t.text == "JOINT") {
        ParseJoint(index, depth + 1);
      } else if (t.text == "End") {
        Expect("Site");
        Expect("{");
        Expect("OFFSET");
        BvhJoint end;
        ++num_end_sites;
        end.joint.name =
            joints_[index].joint.name + "_end" + (num_end_sites > 1 ? std::to_string(num_end_sites) : "");
        end.joint.parent = index;
        end.joint.type = JointType::kFixed;
        end.joint.offset_in_parent = ParseVector3() * options_.length_to_m;
        end.first_channel = num_channels_;
        AddJoint(std::move(end), t);
        Expect("}");
      } else {
        FailAt(t, "expected JOINT, End Site or '}', got '" + std::string(t.text) + "'");
      }
    }
  }

  const std::string& source_;
  const std::string& text_;
  const BvhReadOptions options_;
  std::vector<TextToken> tokens_;
  std::size_t position_ = 0;
  std::vector<BvhJoint> joints_;
  std::set<std::string> names_;
  Eigen::Vector3d root_offset_ = Eigen::Vector3d::Zero();
  int num_channels_ = 0;
};

// Angles (z, y, x) with R = Rz(z) * Ry(y) * Rx(x). y comes from atan2 of the full column norm and x from the
// remaining rotation, so the three recompose R to rounding even at the gimbal lock (y = +-90 deg).
Eigen::Vector3d EulerZyx(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  const double z = std::atan2(r(1, 0), r(0, 0));
  const double y = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  const Eigen::Matrix3d rest =
      (Eigen::AngleAxisd(z, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(y, Eigen::Vector3d::UnitY()))
          .toRotationMatrix()
          .transpose() *
      r;
  const double x = std::atan2(rest(2, 1), rest(1, 1));
  return {z, y, x};
}

bool IsEndSite(const KinematicModel& model, int j) {
  const Joint& joint = model.joint(j);
  if (joint.type != JointType::kFixed || !model.Children(j).empty() || joint.parent < 0) return false;
  const std::string prefix = model.joint(joint.parent).name + "_end";
  if (joint.name.rfind(prefix, 0) != 0) return false;
  const std::string suffix = joint.name.substr(prefix.size());
  return suffix.empty() || suffix.find_first_not_of("0123456789") == std::string::npos;
}

void WriteHierarchy(const KinematicModel& model, int j, int depth, double to_file, std::vector<int>* order,
                    std::ostringstream& out) {
  const std::string indent(depth, '\t');
  const Joint& joint = model.joint(j);
  const auto vec = [&](const Eigen::Vector3d& v) {
    return FormatDouble(v.x() * to_file) + " " + FormatDouble(v.y() * to_file) + " " +
           FormatDouble(v.z() * to_file);
  };
  if (IsEndSite(model, j)) {
    out << indent << "End Site\n"
        << indent << "{\n"
        << indent << "\tOFFSET " << vec(joint.offset_in_parent) << "\n"
        << indent << "}\n";
    return;
  }
  order->push_back(j);
  if (j == 0) {
    out << "ROOT " << joint.name << "\n{\n\tOFFSET 0 0 0\n"
        << "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n";
  } else {
    out << indent << "JOINT " << joint.name << "\n"
        << indent << "{\n"
        << indent << "\tOFFSET " << vec(joint.offset_in_parent) << "\n"
        << indent << "\tCHANNELS 3 Zrotation Yrotation Xrotation\n";
  }
  for (int child : model.Children(j)) WriteHierarchy(model, child, depth + 1, to_file, order, out);
  out << indent << "}\n";
}

}  // namespace

MotionFile ParseBvh(const std::string& source_name, const std::string& text, const BvhReadOptions& options) {
  return BvhParser(source_name, text, options).Parse();
}

MotionFile ReadBvh(const std::string& path, const BvhReadOptions& options) {
  return ParseBvh(path, ReadFileToString(path), options);
}

std::string FormatBvh(const KinematicModel& model, const Motion& motion, const BvhWriteOptions& options) {
  CheckMotionMatchesModel(model, motion);
  MOCAP_CHECK(std::isfinite(options.length_to_m) && options.length_to_m > 0,
              "BvhWriteOptions::length_to_m must be positive");
  MOCAP_CHECK(motion.FrameRateHz() > 0, "motion frame rate must be positive to write BVH");
  const double to_file = 1.0 / options.length_to_m;
  std::ostringstream out;
  out << "HIERARCHY\n";
  std::vector<int> order;
  WriteHierarchy(model, 0, 0, to_file, &order, out);
  out << "MOTION\nFrames: " << motion.NumFrames()
      << "\nFrame Time: " << FormatDouble(1.0 / motion.FrameRateHz()) << "\n";
  for (int f = 0; f < motion.NumFrames(); ++f) {
    const Eigen::Vector3d root = motion.RootPositionInWorld(f) * to_file;
    out << FormatDouble(root.x()) << ' ' << FormatDouble(root.y()) << ' ' << FormatDouble(root.z());
    for (int j : order) {
      const Eigen::Vector3d zyx =
          EulerZyx(model.joint(j).rest_rotation * motion.LocalRotation(f, j)) * kDegPerRad;
      out << ' ' << FormatDouble(zyx[0]) << ' ' << FormatDouble(zyx[1]) << ' ' << FormatDouble(zyx[2]);
    }
    out << '\n';
  }
  return out.str();
}

void WriteBvh(const std::string& path, const KinematicModel& model, const Motion& motion,
              const BvhWriteOptions& options) {
  WriteFileAtomically(path, FormatBvh(model, motion, options));
}

}  // namespace mocap
