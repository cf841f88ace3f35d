#include "core/io/asf_amc.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/text_tokens.h"
#include "core/units.h"

namespace mocap {

namespace {

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// A line of an Acclaim file as tokens: '#' starts a comment, '(' ')' ',' are whitespace (the specification's
// rule).
struct AcclaimLine {
  std::vector<std::string> tokens;
  int number = 0;
};

std::vector<AcclaimLine> AcclaimLines(std::string_view text) {
  std::vector<AcclaimLine> lines;
  for (const TextLine& line : SplitLines(text)) {
    std::string cleaned(line.text.substr(0, line.text.find('#')));
    for (char& c : cleaned) {
      if (c == '(' || c == ')' || c == ',') c = ' ';
    }
    AcclaimLine out;
    out.number = line.number;
    for (std::string_view t : SplitWhitespace(cleaned)) out.tokens.emplace_back(t);
    if (!out.tokens.empty()) lines.push_back(std::move(out));
  }
  return lines;
}

Eigen::Vector3d AxisVector(char axis) {
  return axis == 'x'   ? Eigen::Vector3d::UnitX()
         : axis == 'y' ? Eigen::Vector3d::UnitY()
                       : Eigen::Vector3d::UnitZ();
}

struct Bone {
  std::string name;
  Eigen::Vector3d direction{0, 0, 0};                     // Unit, world frame at rest.
  double length = 0;                                      // File units.
  Eigen::Quaterniond c = Eigen::Quaterniond::Identity();  // world_from_bone-axis rotation C.
  std::string dof;                                    // Axes of the AMC values in order, e.g. "xyz", "xz".
  std::vector<std::pair<double, double>> limits_rad;  // One per dof, when given and finite.
  int line = 0;
};

struct Skeleton {
  std::string source;
  double length_to_m = 0;
  bool degrees = true;
  std::string
      root_order;  // Six tokens' axes in AMC order: 't' or 'r' paired with an axis, e.g. "txtytzrxryrz".
  Eigen::Quaterniond root_c = Eigen::Quaterniond::Identity();
  Eigen::Vector3d root_position{0, 0, 0};  // File units.
  std::vector<Bone> bones;                 // Model order (depth first); bones[i] is model joint i + 1.
  std::vector<int> parent;                 // Per bone: index of the parent bone, -1 for the root.
  std::map<std::string, int> index;        // Lower-case name -> bone.
};

class AsfParser {
 public:
  AsfParser(const std::string& source, std::string_view text, const AsfReadOptions& options)
      : source_(source), lines_(AcclaimLines(text)), options_(options) {}

  Skeleton Parse() {
    MOCAP_CHECK(options_.length_to_m >= 0 && std::isfinite(options_.length_to_m),
                "AsfReadOptions::length_to_m must be 0 (from the file) or positive");
    if (lines_.empty()) throw Error(source_, "line 1", "empty file (expected an Acclaim skeleton)");
    skeleton_.source = source_;
    std::string section;
    bool saw_bonedata = false, saw_hierarchy = false, saw_root = false;
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      const AcclaimLine& line = lines_[i];
      const std::string head = Lower(line.tokens[0]);
      if (head[0] == ':') {
        section = head;
        if (section == ":bonedata") saw_bonedata = true;
        if (section == ":hierarchy") saw_hierarchy = true;
        if (section == ":root") saw_root = true;
        if (section == ":units" && line.tokens.size() > 1) Fail(line, "unexpected values after :units");
        continue;
      }
      if (section.empty()) Fail(line, "expected a ':' keyword, got '" + line.tokens[0] + "'");
      if (section == ":units") {
        ParseUnit(line);
      } else if (section == ":root") {
        ParseRoot(line);
      } else if (section == ":bonedata") {
        if (head != "begin") Fail(line, "expected 'begin' of a bone, got '" + line.tokens[0] + "'");
        i = ParseBone(i + 1);
      } else if (section == ":hierarchy") {
        if (head == "begin" || head == "end") continue;
        ParseHierarchyLine(line);
      }
      // Other sections (:documentation, :skin, ...) are free text or not needed: skipped.
    }
    const int last_line = lines_.back().number;
    if (!saw_root) throw Error(source_, "line " + std::to_string(last_line), "no :root section");
    if (!saw_bonedata) throw Error(source_, "line " + std::to_string(last_line), "no :bonedata section");
    if (!saw_hierarchy) throw Error(source_, "line " + std::to_string(last_line), "no :hierarchy section");
    if (skeleton_.root_order.empty()) skeleton_.root_order = "txtytzrxryrz";
    skeleton_.length_to_m = options_.length_to_m > 0 ? options_.length_to_m : 0.0254 / length_unit_;
    Order();
    return std::move(skeleton_);
  }

 private:
  [[noreturn]] void Fail(const AcclaimLine& line, const std::string& message) const {
    throw Error(source_, "line " + std::to_string(line.number), message);
  }
  double Number(const AcclaimLine& line, std::size_t token) const {
    if (token >= line.tokens.size()) Fail(line, "missing number after '" + line.tokens[0] + "'");
    double v = 0;
    if (!ParseFiniteDouble(line.tokens[token], &v)) Fail(line, "bad number '" + line.tokens[token] + "'");
    return v;
  }
  Eigen::Vector3d Vector3(const AcclaimLine& line, std::size_t first) const {
    return {Number(line, first), Number(line, first + 1), Number(line, first + 2)};
  }
  double Angle(double value) const { return degrees_ ? DegToRad(value) : value; }
  // Rotation from three angles about the axes of `order` (e.g. "XYZ"), the first applied first.
  Eigen::Quaterniond OrderedRotation(const AcclaimLine& line, const std::string& order_token,
                                     const Eigen::Vector3d& angles) const {
    const std::string order = Lower(order_token);
    if (order.size() != 3 || !std::is_permutation(order.begin(), order.end(), std::string("xyz").begin())) {
      Fail(line, "bad axis order '" + order_token + "' (expected a permutation of XYZ)");
    }
    Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
    for (int k = 0; k < 3; ++k) r = Eigen::AngleAxisd(Angle(angles[k]), AxisVector(order[k])) * r;
    return r;
  }

  void ParseUnit(const AcclaimLine& line) {
    const std::string key = Lower(line.tokens[0]);
    if (line.tokens.size() != 2) Fail(line, "expected '" + line.tokens[0] + " VALUE'");
    if (key == "length") {
      length_unit_ = Number(line, 1);
      if (length_unit_ <= 0) Fail(line, "length unit must be positive");
    } else if (key == "angle") {
      const std::string unit = Lower(line.tokens[1]);
      if (unit != "deg" && unit != "rad")
        Fail(line, "angle unit must be deg or rad, got '" + line.tokens[1] + "'");
      degrees_ = unit == "deg";
      skeleton_.degrees = degrees_;
    }  // mass and others: not needed.
  }

  void ParseRoot(const AcclaimLine& line) {
    const std::string key = Lower(line.tokens[0]);
    if (key == "order") {
      std::string order;
      for (std::size_t k = 1; k < line.tokens.size(); ++k) {
        const std::string t = Lower(line.tokens[k]);
        bool repeated = false;
        for (std::size_t p = 0; p < order.size(); p += 2) repeated |= order.compare(p, 2, t) == 0;
        if (t.size() != 2 || (t[0] != 't' && t[0] != 'r') || t[1] < 'x' || t[1] > 'z' || repeated) {
          Fail(line, "bad or repeated root order entry '" + line.tokens[k] + "'");
        }
        order += t;
      }
      if (order.empty()) Fail(line, "empty root order");
      skeleton_.root_order = order;
    } else if (key == "axis") {
      if (line.tokens.size() != 2) Fail(line, "expected 'axis ORDER'");
      root_axis_ = line.tokens[1];
      OrderedRotation(line, root_axis_, Eigen::Vector3d::Zero());  // Validates.
    } else if (key == "position") {
      skeleton_.root_position = Vector3(line, 1);
    } else if (key == "orientation") {
      skeleton_.root_c = OrderedRotation(line, root_axis_, Vector3(line, 1));
    } else {
      Fail(line, "unknown :root entry '" + line.tokens[0] + "'");
    }
  }

  // Lines after 'begin' up to 'end'; returns the index of the 'end' line.
  std::size_t ParseBone(std::size_t i) {
    Bone bone;
    bone.line = lines_[i - 1].number;
    bool has_direction = false, has_length = false;
    std::vector<std::pair<double, double>> limits;
    bool limits_finite = true;
    bool in_limits = false;
    for (; i < lines_.size(); ++i) {
      const AcclaimLine& line = lines_[i];
      const std::string key = Lower(line.tokens[0]);
      if (key == "end") break;
      const auto is_bound = [](const std::string& t) {
        double v;
        const std::string l = Lower(t);
        return ParseFiniteDouble(t, &v) || l == "inf" || l == "+inf" || l == "-inf";
      };
      const bool continues_limits = in_limits && is_bound(line.tokens[0]);
      if (continues_limits || key == "limits") {
        in_limits = true;
        const std::size_t first = continues_limits ? 0 : 1;
        if ((line.tokens.size() - first) % 2 != 0 || line.tokens.size() == first) {
          Fail(line, "expected limit pairs (lower upper)");
        }
        for (std::size_t k = first; k < line.tokens.size(); k += 2) {
          double bounds[2];
          for (int e = 0; e < 2; ++e) {
            const std::string t = Lower(line.tokens[k + e]);
            if (t == "inf" || t == "+inf" || t == "-inf") {
              bounds[e] = (t[0] == '-' ? -1 : 1) * HUGE_VAL;
              limits_finite = false;
            } else {
              bounds[e] = Number(line, k + e);
            }
          }
          limits.emplace_back(Angle(bounds[0]), Angle(bounds[1]));
        }
        continue;
      }
      in_limits = false;
      if (key[0] == ':') Fail(line, "missing 'end' of bone '" + bone.name + "'");
      if (key == "name") {
        if (line.tokens.size() != 2) Fail(line, "expected 'name NAME'");
        bone.name = line.tokens[1];
      } else if (key == "direction") {
        bone.direction = Vector3(line, 1);
        has_direction = true;
      } else if (key == "length") {
        bone.length = Number(line, 1);
        if (bone.length < 0) Fail(line, "negative bone length");
        has_length = true;
      } else if (key == "axis") {
        if (line.tokens.size() != 5) Fail(line, "expected 'axis A B C ORDER'");
        bone.c = OrderedRotation(line, line.tokens[4], Vector3(line, 1));
      } else if (key == "dof") {
        for (std::size_t k = 1; k < line.tokens.size(); ++k) {
          const std::string t = Lower(line.tokens[k]);
          if (t != "rx" && t != "ry" && t != "rz") {
            Fail(line,
                 "unsupported dof '" + line.tokens[k] + "' (only rx, ry, rz map onto the kinematic chain)");
          }
          if (bone.dof.find(t[1]) != std::string::npos)
            Fail(line, "dof '" + line.tokens[k] + "' listed twice");
          bone.dof += t[1];
        }
      } else if (key == "id" || key == "bodymass" || key == "cofmass") {
        // Not needed.
      } else {
        Fail(line, "unknown bone entry '" + line.tokens[0] + "'");
      }
    }
    if (i >= lines_.size())
      throw Error(source_, "line " + std::to_string(lines_.back().number),
                  "unexpected end of file inside a bone (missing 'end')");
    const AcclaimLine& end = lines_[i];
    if (bone.name.empty()) Fail(end, "bone without a name");
    if (!has_direction || !has_length) Fail(end, "bone '" + bone.name + "' needs a direction and a length");
    const double norm = bone.direction.norm();
    if (norm == 0 && bone.length != 0) Fail(end, "bone '" + bone.name + "' has a zero direction");
    if (norm > 0) bone.direction /= norm;
    if (!limits.empty() && limits.size() != bone.dof.size()) {
      Fail(end, "bone '" + bone.name + "' has " + std::to_string(limits.size()) + " limits for " +
                    std::to_string(bone.dof.size()) + " dof");
    }
    for (const auto& [lo, hi] : limits) {
      if (lo > hi) Fail(end, "bone '" + bone.name + "' has a lower limit above its upper limit");
    }
    if (limits_finite) bone.limits_rad = limits;
    const std::string key = Lower(bone.name);
    if (key == "root") Fail(end, "a bone may not be called 'root'");
    if (!raw_index_.emplace(key, static_cast<int>(raw_bones_.size())).second) {
      Fail(end, "bone '" + bone.name + "' defined twice");
    }
    raw_bones_.push_back(std::move(bone));
    return i;
  }

  void ParseHierarchyLine(const AcclaimLine& line) {
    const std::string parent = Lower(line.tokens[0]);
    if (parent != "root" && !raw_index_.count(parent)) Fail(line, "unknown bone '" + line.tokens[0] + "'");
    for (std::size_t k = 1; k < line.tokens.size(); ++k) {
      const std::string child = Lower(line.tokens[k]);
      const auto it = raw_index_.find(child);
      if (it == raw_index_.end()) Fail(line, "unknown bone '" + line.tokens[k] + "'");
      if (!raw_parent_.emplace(it->second, parent).second) {
        Fail(line, "bone '" + line.tokens[k] + "' has two parents");
      }
      children_[parent].push_back(it->second);
      hierarchy_line_ = line.number;
    }
  }

  // Depth first from the root: model order, parents before children.
  void Order() {
    std::vector<std::pair<int, int>> stack;  // (raw bone, parent in the ordered list)
    const auto push_children = [&](const std::string& name, int ordered_parent) {
      const auto it = children_.find(name);
      if (it == children_.end()) return;
      for (auto c = it->second.rbegin(); c != it->second.rend(); ++c) stack.emplace_back(*c, ordered_parent);
    };
    push_children("root", -1);
    std::vector<bool> visited(raw_bones_.size(), false);
    while (!stack.empty()) {
      const auto [raw, ordered_parent] = stack.back();
      stack.pop_back();
      if (visited[raw]) {
        throw Error(source_, "line " + std::to_string(hierarchy_line_), "the hierarchy has a cycle");
      }
      visited[raw] = true;
      const int ordered = static_cast<int>(skeleton_.bones.size());
      skeleton_.index[Lower(raw_bones_[raw].name)] = ordered;
      skeleton_.bones.push_back(raw_bones_[raw]);
      skeleton_.parent.push_back(ordered_parent);
      push_children(Lower(raw_bones_[raw].name), ordered);
    }
    for (std::size_t b = 0; b < raw_bones_.size(); ++b) {
      if (!visited[b]) {
        throw Error(source_, "line " + std::to_string(raw_bones_[b].line),
                    "bone '" + raw_bones_[b].name + "' is not connected to the root in the :hierarchy");
      }
    }
  }

  const std::string& source_;
  std::vector<AcclaimLine> lines_;
  const AsfReadOptions options_;
  Skeleton skeleton_;
  double length_unit_ = 1;
  bool degrees_ = true;
  std::string root_axis_ = "XYZ";
  std::vector<Bone> raw_bones_;
  std::map<std::string, int> raw_index_;
  std::map<int, std::string> raw_parent_;
  std::map<std::string, std::vector<int>> children_;
  int hierarchy_line_ = 0;
};

KinematicModel BuildModel(const Skeleton& s, const std::string& name) {
  std::vector<Joint> joints;
  Joint root;
  root.name = "root";
  root.type = JointType::kFree;
  joints.push_back(root);
  const int num_bones = static_cast<int>(s.bones.size());
  std::vector<bool> has_children(num_bones, false);
  for (int b = 0; b < num_bones; ++b) {
    if (s.parent[b] >= 0) has_children[s.parent[b]] = true;
  }
  // Bones in model order, each leaf followed by its end joint; joint_of[b] = model index of bone b.
  std::vector<int> joint_of(num_bones);
  for (int b = 0; b < num_bones; ++b) {
    const Bone& bone = s.bones[b];
    Joint j;
    j.name = bone.name;
    const int p = s.parent[b];
    j.parent = p < 0 ? 0 : joint_of[p];
    if (p >= 0) j.offset_in_parent = s.bones[p].direction * s.bones[p].length * s.length_to_m;
    const auto axis = [&](int k) { return (bone.c * AxisVector(bone.dof[k])).normalized(); };
    switch (bone.dof.size()) {
      case 0:
        j.type = JointType::kFixed;
        break;
      case 1:
        j.type = JointType::kHinge;
        j.axes = {axis(0)};
        j.limits_rad = bone.limits_rad;
        break;
      case 2:
        j.type = JointType::kUniversal;
        j.axes = {axis(1), axis(0)};
        if (!bone.limits_rad.empty()) j.limits_rad = {bone.limits_rad[1], bone.limits_rad[0]};
        break;
      default:
        j.type = JointType::kBall;
        break;
    }
    joint_of[b] = static_cast<int>(joints.size());
    joints.push_back(j);
    if (!has_children[b]) {
      Joint end;
      end.name = bone.name + "_end";
      end.parent = joint_of[b];
      end.type = JointType::kFixed;
      end.offset_in_parent = bone.direction * bone.length * s.length_to_m;
      joints.push_back(end);
    }
  }
  return WithInputContext(s.source, "", [&] { return KinematicModel(name, std::move(joints)); });
}

Motion RestMotion(const KinematicModel& model, const Skeleton& s, double rate_hz) {
  Motion motion(model.JointNames(), 1, rate_hz);
  motion.RootPositionInWorld(0) = s.root_position * s.length_to_m;
  return motion;
}

MotionFile ParseAmc(const Skeleton& s, KinematicModel model, const std::string& amc_name,
                    std::string_view text, const AsfReadOptions& options) {
  MOCAP_CHECK(options.amc_frame_rate_hz > 0 && std::isfinite(options.amc_frame_rate_hz),
              "AsfReadOptions::amc_frame_rate_hz must be positive");
  const std::vector<AcclaimLine> lines = AcclaimLines(text);
  if (lines.empty()) throw Error(amc_name, "line 1", "empty file (expected Acclaim motion)");
  std::vector<int> joint_of(s.bones.size());
  for (std::size_t b = 0; b < s.bones.size(); ++b) joint_of[b] = *model.JointIndex(s.bones[b].name);
  const int num_joints = model.NumJoints();
  bool degrees = s.degrees;
  std::vector<Eigen::Vector3d> root_positions;
  std::vector<Eigen::Quaterniond> rotations;  // Frame-major, num_joints per frame.
  std::vector<bool> seen;
  long long frame_number = 0;
  const auto fail = [&](const AcclaimLine& line, const std::string& message) -> void {
    throw Error(amc_name, "line " + std::to_string(line.number), message);
  };
  // Every frame lists the root and every bone with dof (Acclaim's fully specified form): a missing bone is an
  // error rather than a silent identity, and the frames a file can claim are bounded by its lines.
  const auto require_complete_frame = [&](const AcclaimLine& line) {
    if (!seen[0]) fail(line, "frame " + std::to_string(frame_number) + " has no root line");
    for (std::size_t b = 0; b < s.bones.size(); ++b) {
      if (!s.bones[b].dof.empty() && !seen[b + 1]) {
        fail(line,
             "frame " + std::to_string(frame_number) + " has no line for bone '" + s.bones[b].name + "'");
      }
    }
  };
  for (const AcclaimLine& line : lines) {
    const std::string& head = line.tokens[0];
    if (head[0] == ':') {
      if (!root_positions.empty()) fail(line, "keyword '" + head + "' after the first frame");
      const std::string key = Lower(head);
      if (key == ":degrees") degrees = true;
      if (key == ":radians") degrees = false;
      continue;
    }
    long long number = 0;
    if (line.tokens.size() == 1 && ParseInteger(head, -(1LL << 40), 1LL << 40, &number)) {
      if (!root_positions.empty()) require_complete_frame(line);
      if (!root_positions.empty() && number != frame_number + 1) {
        fail(line, "frame " + head + " follows frame " + std::to_string(frame_number) + " (expected " +
                       std::to_string(frame_number + 1) + ")");
      }
      frame_number = number;
      root_positions.emplace_back(Eigen::Vector3d::Zero());
      rotations.resize(rotations.size() + num_joints, Eigen::Quaterniond::Identity());
      seen.assign(s.bones.size() + 1, false);
      continue;
    }
    if (root_positions.empty()) fail(line, "expected a frame number, got '" + head + "'");
    Eigen::Quaterniond* frame = &rotations[rotations.size() - num_joints];
    const std::size_t num_values = line.tokens.size() - 1;
    std::vector<double> values(num_values);
    for (std::size_t k = 0; k < num_values; ++k) {
      if (!ParseFiniteDouble(line.tokens[k + 1], &values[k])) {
        fail(line, "bad number '" + line.tokens[k + 1] + "'");
      }
    }
    const auto angle = [&](double v) { return degrees ? DegToRad(v) : v; };
    const std::string key = Lower(head);
    if (key == "root") {
      if (seen[0]) fail(line, "root given twice in frame " + std::to_string(frame_number));
      seen[0] = true;
      const std::size_t expected = s.root_order.size() / 2;
      if (num_values != expected) {
        fail(line, "root needs " + std::to_string(expected) + " values, got " + std::to_string(num_values));
      }
      Eigen::Quaterniond m = Eigen::Quaterniond::Identity();
      Eigen::Vector3d t = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < expected; ++k) {
        const char kind = s.root_order[2 * k], axis = s.root_order[2 * k + 1];
        if (kind == 't') {
          t[axis - 'x'] = values[k];
        } else {
          m = Eigen::AngleAxisd(angle(values[k]), AxisVector(axis)) * m;
        }
      }
      root_positions.back() = t * s.length_to_m;
      frame[0] = (s.root_c * m * s.root_c.conjugate()).normalized();
      continue;
    }
    const auto it = s.index.find(key);
    if (it == s.index.end()) fail(line, "bone '" + head + "' is not in the skeleton " + s.source);
    const Bone& bone = s.bones[it->second];
    if (seen[it->second + 1])
      fail(line, "bone '" + head + "' given twice in frame " + std::to_string(frame_number));
    seen[it->second + 1] = true;
    if (num_values != bone.dof.size()) {
      fail(line, "bone '" + head + "' has " + std::to_string(bone.dof.size()) + " dof, got " +
                     std::to_string(num_values) + " values");
    }
    Eigen::Quaterniond m = Eigen::Quaterniond::Identity();
    for (std::size_t k = 0; k < num_values; ++k) {
      m = Eigen::AngleAxisd(angle(values[k]), AxisVector(bone.dof[k])) * m;
    }
    frame[joint_of[it->second]] = (bone.c * m * bone.c.conjugate()).normalized();
  }
  if (root_positions.empty())
    throw Error(amc_name, "line " + std::to_string(lines.back().number), "no frames");
  require_complete_frame(lines.back());
  Motion motion(model.JointNames(), static_cast<int>(root_positions.size()), options.amc_frame_rate_hz);
  for (int f = 0; f < motion.NumFrames(); ++f) {
    motion.RootPositionInWorld(f) = root_positions[f];
    for (int j = 0; j < num_joints; ++j)
      motion.LocalRotation(f, j) = rotations[std::size_t(f) * num_joints + j];
  }
  return {std::move(model), std::move(motion)};
}

std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

}  // namespace

MotionFile ParseAsf(const std::string& asf_name, const std::string& asf_text, const AsfReadOptions& options) {
  const Skeleton s = AsfParser(asf_name, asf_text, options).Parse();
  KinematicModel model = BuildModel(s, Stem(asf_name));
  Motion motion = RestMotion(model, s, options.amc_frame_rate_hz);
  return {std::move(model), std::move(motion)};
}

MotionFile ParseAsfAmc(const std::string& asf_name, const std::string& asf_text, const std::string& amc_name,
                       const std::string& amc_text, const AsfReadOptions& options) {
  const Skeleton s = AsfParser(asf_name, asf_text, options).Parse();
  return ParseAmc(s, BuildModel(s, Stem(amc_name)), amc_name, amc_text, options);
}

MotionFile ReadAsf(const std::string& asf_path, const AsfReadOptions& options) {
  return ParseAsf(asf_path, ReadFileToString(asf_path), options);
}

MotionFile ReadAsfAmc(const std::string& asf_path, const std::string& amc_path,
                      const AsfReadOptions& options) {
  return ParseAsfAmc(asf_path, ReadFileToString(asf_path), amc_path, ReadFileToString(amc_path), options);
}

}  // namespace mocap
