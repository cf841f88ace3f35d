#include "sim/scenario.h"

#include <filesystem>
#include <optional>
#include <set>
#include <sstream>
#include <utility>
#include <variant>

#include "core/data_dir.h"
#include "core/error.h"
#include "core/io/json_util.h"

namespace mocap::sim {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Reads optional members of one JSON object into variables, and rejects members nobody asked for.
class Reader {
 public:
  Reader(const json& j, const std::string& source, std::string path)
      : j_(j), source_(source), path_(std::move(path)) {
    if (!j.is_object()) Fail("", "expected a JSON object");
  }
  ~Reader() noexcept(false) {
    if (std::uncaught_exceptions() > 0) return;
    for (const auto& [key, value] : j_.items()) {
      if (!used_.count(key)) Fail(key, "unknown key '" + key + "'");
    }
  }
  static constexpr bool kReading = true;

  [[noreturn]] void Fail(const std::string& key, const std::string& message) const {
    throw Error(source_, Join(key), message);
  }
  std::string Join(const std::string& key) const {
    return path_.empty() ? key : key.empty() ? path_ : path_ + "." + key;
  }
  const json* Find(const std::string& key) {
    used_.insert(key);
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  void operator()(const std::string& key, double& v) {
    if (const json* x = Find(key)) {
      if (!x->is_number()) Fail(key, "expected a number");
      v = x->get<double>();
    }
  }
  void operator()(const std::string& key, int& v) {
    if (const json* x = Find(key)) {
      const std::optional<int> i = ExactInteger<int>(*x);
      if (!i) Fail(key, "expected an integer that fits 32 bits, found " + x->dump());
      v = *i;
    }
  }
  void operator()(const std::string& key, std::uint64_t& v) {
    if (const json* x = Find(key)) {
      const std::optional<std::uint64_t> i = ExactInteger<std::uint64_t>(*x);
      if (!i) Fail(key, "expected a non-negative integer below 2^64, found " + x->dump());
      v = *i;
    }
  }
  void operator()(const std::string& key, bool& v) {
    if (const json* x = Find(key)) {
      if (!x->is_boolean()) Fail(key, "expected true or false");
      v = x->get<bool>();
    }
  }
  void operator()(const std::string& key, std::string& v) {
    if (const json* x = Find(key)) {
      if (!x->is_string()) Fail(key, "expected a string");
      v = x->get<std::string>();
    }
  }
  void operator()(const std::string& key, std::vector<double>& v) {
    if (const json* x = Find(key)) {
      if (!x->is_array()) Fail(key, "expected an array of numbers");
      v.clear();
      for (const json& e : *x) {
        if (!e.is_number()) Fail(key, "expected an array of numbers");
        v.push_back(e.get<double>());
      }
    }
  }
  void operator()(const std::string& key, std::vector<std::string>& v) {
    if (const json* x = Find(key)) {
      if (!x->is_array()) Fail(key, "expected an array of strings");
      v.clear();
      for (const json& e : *x) {
        if (!e.is_string()) Fail(key, "expected an array of strings");
        v.push_back(e.get<std::string>());
      }
    }
  }
  void operator()(const std::string& key, Eigen::Vector3d& v) {
    if (const json* x = Find(key)) {
      if (!x->is_array() || x->size() != 3 || !(*x)[0].is_number() || !(*x)[1].is_number() ||
          !(*x)[2].is_number()) {
        Fail(key, "expected [x, y, z]");
      }
      v = {(*x)[0].get<double>(), (*x)[1].get<double>(), (*x)[2].get<double>()};
    }
  }
  void operator()(const std::string& key, Range& v) {
    if (const json* x = Find(key)) {
      if (x->is_number()) {
        v.lo = v.hi = x->get<double>();
      } else if (x->is_array() && x->size() == 2 && (*x)[0].is_number() && (*x)[1].is_number()) {
        v = {(*x)[0].get<double>(), (*x)[1].get<double>()};
        if (v.lo > v.hi) Fail(key, "expected [lo, hi] with lo <= hi");
      } else {
        Fail(key, "expected a number or [lo, hi]");
      }
    }
  }
  void operator()(const std::string& key, std::vector<Eigen::Vector3d>& v) {
    if (const json* x = Find(key)) {
      if (!x->is_array()) Fail(key, "expected an array of [x, y, z]");
      v.clear();
      for (const json& e : *x) {
        if (!e.is_array() || e.size() != 3 || !e[0].is_number() || !e[1].is_number() || !e[2].is_number()) {
          Fail(key, "expected an array of [x, y, z]");
        }
        v.emplace_back(e[0].get<double>(), e[1].get<double>(), e[2].get<double>());
      }
    }
  }
  // Visits a nested object with `visit(Reader&)` when present.
  template <typename F>
  void Object(const std::string& key, F&& visit) {
    if (const json* x = Find(key)) {
      Reader child(*x, source_, Join(key));
      visit(child);
    }
  }
  // Arrays of objects: `make(Reader&, index)` per element.
  template <typename T, typename F>
  void Array(const std::string& key, std::vector<T>& out, F&& visit) {
    if (const json* x = Find(key)) {
      if (!x->is_array()) Fail(key, "expected an array");
      out.clear();
      for (std::size_t i = 0; i < x->size(); ++i) {
        Reader child((*x)[i], source_, Join(key) + "[" + std::to_string(i) + "]");
        T item{};
        visit(child, item);
        out.push_back(std::move(item));
      }
    }
  }

 private:
  const json& j_;
  const std::string& source_;
  std::string path_;
  std::set<std::string> used_;
};

// Writes the same members.
class Writer {
 public:
  static constexpr bool kReading = false;
  json j = json::object();
  [[noreturn]] void Fail(const std::string&, const std::string& message) const {
    throw std::logic_error(message);
  }
  template <typename T>
  void operator()(const std::string& key, T& v) {
    j[key] = v;
  }
  void operator()(const std::string& key, Eigen::Vector3d& v) { j[key] = {v.x(), v.y(), v.z()}; }
  void operator()(const std::string& key, Range& v) { j[key] = {v.lo, v.hi}; }
  void operator()(const std::string& key, std::vector<Eigen::Vector3d>& v) {
    j[key] = json::array();
    for (const auto& p : v) j[key].push_back({p.x(), p.y(), p.z()});
  }
  template <typename F>
  void Object(const std::string& key, F&& visit) {
    Writer child;
    visit(child);
    j[key] = child.j;
  }
  template <typename T, typename F>
  void Array(const std::string& key, std::vector<T>& items, F&& visit) {
    j[key] = json::array();
    for (T& item : items) {
      Writer child;
      visit(child, item);
      j[key].push_back(child.j);
    }
  }
};

template <typename V>
void VisitMotion(V& v, MotionSpec& m);

template <typename V>
void VisitParameters(V& v, StaticOptions& o) {
  v("duration_s", o.duration_s);
  v("arm_abduction_deg", o.arm_abduction_deg);
}
template <typename V>
void VisitParameters(V& v, WalkOptions& o) {
  v("speed_m_s", o.speed_m_s);
  v("cadence_steps_per_min", o.cadence_steps_per_min);
  v("num_steps", o.num_steps);
  v("arm_swing_deg", o.arm_swing_deg);
  v("knee_swing_flexion_deg", o.knee_swing_flexion_deg);
  v("stance_knee_flexion_deg", o.stance_knee_flexion_deg);
  v("trunk_lean_deg", o.trunk_lean_deg);
  v("pelvis_rotation_deg", o.pelvis_rotation_deg);
  v("lateral_sway_m", o.lateral_sway_m);
  v("heading_deg", o.heading_deg);
  v("centre_x_m", o.centre_x_m);
  v("centre_z_m", o.centre_z_m);
}
template <typename V>
void VisitParameters(V& v, HopsOptions& o) {
  v("num_hops", o.num_hops);
  v("period_s", o.period_s);
  v("height_m", o.height_m);
  v("crouch_knee_flexion_deg", o.crouch_knee_flexion_deg);
}
template <typename V>
void VisitParameters(V& v, JumpingJacksOptions& o) {
  v("count", o.count);
  v("period_s", o.period_s);
  v("arm_abduction_deg", o.arm_abduction_deg);
  v("leg_abduction_deg", o.leg_abduction_deg);
  v("hop_height_m", o.hop_height_m);
}
template <typename V>
void VisitParameters(V& v, StepsInPlaceOptions& o) {
  v("count", o.count);
  v("period_s", o.period_s);
  v("hip_flexion_deg", o.hip_flexion_deg);
  v("knee_flexion_deg", o.knee_flexion_deg);
  v("arm_swing_deg", o.arm_swing_deg);
}
template <typename V>
void VisitParameters(V& v, SquatsOptions& o) {
  v("count", o.count);
  v("period_s", o.period_s);
  v("depth", o.depth);
  v("arm_flexion_deg", o.arm_flexion_deg);
}
template <typename V>
void VisitParameters(V& v, KneeToElbowOptions& o) {
  v("count", o.count);
  v("period_s", o.period_s);
  v("hip_flexion_deg", o.hip_flexion_deg);
  v("trunk_twist_deg", o.trunk_twist_deg);
  v("trunk_flexion_deg", o.trunk_flexion_deg);
}
template <typename V>
void VisitParameters(V& v, ArmCirclesOptions& o) {
  v("forward", o.forward);
  v("backward", o.backward);
  v("period_s", o.period_s);
  v("arm_abduction_deg", o.arm_abduction_deg);
}
template <typename V>
void VisitParameters(V& v, RangeOfMotionOptions& o) {
  v("joints", o.joints);
  v("seconds_per_axis", o.seconds_per_axis);
  v("fraction_of_limits", o.fraction_of_limits);
  v("default_limit_deg", o.default_limit_deg);
}
template <typename V>
void VisitParameters(V& v, SequenceSpec& o) {
  v.Array("parts", o.parts, [](V& c, MotionSpec& part) {
    VisitMotion(c, part);
    if constexpr (V::kReading) {
      if (!part.IsProcedural()) c.Fail("type", "sequence parts must be procedural motions");
    }
  });
  v("blend_s", o.blend_s);
}
template <typename V>
void VisitParameters(V& v, WarpSpec& o) {
  v("of", o.of);
  v("duration_ratio", o.options.duration_ratio);
  v("wiggle", o.options.wiggle);
  v("cycles", o.options.cycles);
}
template <typename V>
void VisitParameters(V& v, FileMotionSpec& o) {
  v("path", o.path);
  v("skeleton", o.skeleton);
  v("markerset", o.markerset);
  v("first_frame", o.first_frame);
  v("num_frames", o.num_frames);
}

template <typename V>
void VisitMotion(V& v, MotionSpec& m) {
  std::string type = m.TypeName();
  v("type", type);
  if constexpr (V::kReading) {
    std::optional<MotionParameters> parameters = DefaultMotionParameters(type);
    if (!parameters) {
      std::string expected;
      for (const std::string& name : MotionTypeNames()) expected += (expected.empty() ? "" : ", ") + name;
      v.Fail("type", "unknown motion type '" + type + "' (expected one of " + expected + ")");
    }
    m.parameters = std::move(*parameters);
  }
  std::visit([&v](auto& parameters) { VisitParameters(v, parameters); }, m.parameters);
}

template <typename V>
void VisitScenario(V& v, Scenario& s) {
  std::string format = "mocap-scenario/1";
  v("format", format);
  if (format != "mocap-scenario/1") v.Fail("format", "expected \"mocap-scenario/1\"");
  v("name", s.name);
  v("description", s.description);
  v("seed", s.seed);
  v("frame_rate_hz", s.frame_rate_hz);
  v.Object("subject", [&](V& c) {
    c("model", s.model);
    c("height_scale", s.subject.height_scale);
    c("segment_length_variation", s.subject.segment_length_variation);
    c("marker_offset_variation_m", s.subject.marker_offset_variation_m);
    c("soft_tissue_amplitude_m", s.subject.soft_tissue_amplitude_m);
    c("soft_tissue_frequency_hz", s.subject.soft_tissue_frequency_hz);
  });
  v.Object("rig", [&](V& c) {
    RigOptions& r = s.rig;
    c("file", s.rig_file);
    c("num_cameras", r.num_cameras);
    c.Array("rings", r.rings, [](V& rc, RingOptions& ring) {
      rc("radius_m", ring.radius_m);
      rc("height_m", ring.height_m);
      rc("fraction", ring.fraction);
    });
    c("aim_point_m", r.aim_point_m);
    c("aim_jitter_m", r.aim_jitter_m);
    c("azimuth_jitter_deg", r.azimuth_jitter_deg);
    std::vector<double> size = {static_cast<double>(r.width_px), static_cast<double>(r.height_px)};
    c("image_size_px", size);
    if (size.size() != 2) c.Fail("image_size_px", "expected [width, height]");
    r.width_px = static_cast<int>(size[0]);
    r.height_px = static_cast<int>(size[1]);
    c("fx_px", r.fx_px);
    c("aspect_jitter", r.aspect_jitter);
    c("principal_offset_px", r.principal_offset_px);
    c("k1", r.k1);
    c("k2", r.k2);
    c("p1", r.p1);
    c("p2", r.p2);
    c("k3", r.k3);
  });
  v.Object("volume", [&](V& c) {
    c("min_m", s.volume_min_m);
    c("max_m", s.volume_max_m);
  });
  v.Object("observation", [&](V& c) {
    ObservationOptions& o = s.observation;
    c("noise_px", o.noise_px);
    c("dropout_rate", o.dropout_rate);
    c("occlusion", o.occlusion);
    c("merging", o.merging);
    c("min_blob_diameter_px", o.min_blob_diameter_px);
    c("ghost_rate", o.ghost_rate);
    c("reflection_rate", o.reflection_rate);
    c("reflection_min_frames", o.reflection_min_frames);
    c("reflection_max_frames", o.reflection_max_frames);
    c("near_m", o.near_m);
  });
  v.Object("wand", [&](V& c) {
    c("enabled", s.wand_enabled);
    c("marker_positions_m", s.wand.marker_positions_m);
    c("num_frames", s.wand.num_frames);
    c("duration_s", s.wand.duration_s);
    c("marker_diameter_m", s.wand.marker_diameter_m);
  });
  v.Object("lframe", [&](V& c) {
    c("enabled", s.lframe_enabled);
    c("points_m", s.lframe.points_m);
    c("names", s.lframe.names);
    c("marker_height_m", s.lframe.marker_height_m);
    c("num_frames", s.lframe.num_frames);
    c("marker_diameter_m", s.lframe.marker_diameter_m);
  });
  v.Object("images", [&](V& c) {
    ImageOptions& im = s.images;
    c("enabled", im.enabled);
    c("every_n_frames", im.every_n_frames);
    c("max_frames", im.max_frames);
    c("background", im.render.background);
    c("peak", im.render.peak);
    c("sensor_noise", im.render.sensor_noise);
    c("edge_px", im.render.edge_px);
    c("ghost_diameter_min_px", im.render.ghost_diameter_min_px);
    c("ghost_diameter_max_px", im.render.ghost_diameter_max_px);
  });
  v.Array("takes", s.takes, [](V& c, TakeSpec& take) {
    c("name", take.name);
    if constexpr (V::kReading) {
      if (take.name.empty()) c.Fail("name", "every take needs a non-empty name");
    }
    c.Object("motion", [&](V& mc) { VisitMotion(mc, take.motion); });
    c("yaw_deg", take.yaw_deg);
    c("translation_m", take.translation_m);
    c("scale", take.scale);
  });
}

// Built-in scenarios, as scenario documents (so they go through the same parser as files).
struct Builtin {
  const char* name;
  const char* summary;
  const char* json;
};

const Builtin kBuiltins[] = {
    {"walk-two-speeds",
     "the default session: wand, L-frame, static, range of motion, a fast and a slow walk (five steps each)",
     R"({"takes": [
          {"name": "static", "motion": {"type": "static", "duration_s": 2}},
          {"name": "rom", "motion": {"type": "rom", "seconds_per_axis": 1.5,
             "joints": ["l_hip", "r_hip", "l_knee", "r_knee", "l_shoulder", "r_shoulder", "l_elbow", "r_elbow",
                        "lumbar", "neck"]}},
          {"name": "walk_fast", "motion": {"type": "walk", "speed_m_s": 1.6, "cadence_steps_per_min": 125,
             "num_steps": 5, "arm_swing_deg": 28, "knee_swing_flexion_deg": 65, "trunk_lean_deg": 6,
             "pelvis_rotation_deg": 7}},
          {"name": "walk_slow", "motion": {"type": "walk", "speed_m_s": 0.8, "cadence_steps_per_min": 90,
             "num_steps": 5, "arm_swing_deg": 12, "knee_swing_flexion_deg": 52, "trunk_lean_deg": 2,
             "pelvis_rotation_deg": 4}}]})"},
    {"gymnastics", "static, then the sequence 2 jumping jacks, 10 steps in place, 2 squats, 4 knee-to-elbow",
     R"({"takes": [
          {"name": "static", "motion": {"type": "static"}},
          {"name": "gymnastics", "motion": {"type": "sequence", "parts": [
             {"type": "jumping_jacks", "count": 2}, {"type": "steps_in_place", "count": 10},
             {"type": "squats", "count": 2}, {"type": "knee_to_elbow", "count": 4}]}}]})"},
    {"arm-circles", "static, then arm circles: 3 forward, then 3 backward",
     R"({"takes": [
          {"name": "static", "motion": {"type": "static"}},
          {"name": "arm_circles", "motion": {"type": "arm_circles", "forward": 3, "backward": 3}}]})"},
    {"hops", "static, then 3 hops in place",
     R"({"takes": [
          {"name": "static", "motion": {"type": "static"}},
          {"name": "hops", "motion": {"type": "hops", "num_hops": 3}}]})"},
    {"warped-walk",
     "a static, walk_a, and walk_b = walk_a time-warped, rotated 30 deg about the vertical and translated "
     "(warp.csv truth)",
     R"({"takes": [
          {"name": "static", "motion": {"type": "static", "duration_s": 2}},
          {"name": "walk_a", "motion": {"type": "walk", "speed_m_s": 1.2, "num_steps": 5}},
          {"name": "walk_b", "motion": {"type": "warp", "of": "walk_a", "duration_ratio": 1.3, "wiggle": 0.3,
             "cycles": 2}, "yaw_deg": 30, "translation_m": [0.4, 0, -0.3]}]})"},
    {"from-file",
     "CMU 131_01.bvh (../shared/data/motion/cmu-131-bvh) with the CMU marker set data/markersets/cmu.json",
     R"({"wand": {"enabled": false}, "lframe": {"enabled": false},
         "takes": [
          {"name": "cmu_131_01", "motion": {"type": "file",
             "path": "../shared/data/motion/cmu-131-bvh/131_01.bvh", "markerset": "data/markersets/cmu.json"}}]})"},
};

// Defaults of the built-ins that differ from the option structs' own: a varied subject and a realistic
// observation model.
void ApplyLabDefaults(Scenario& s) {
  s.subject.segment_length_variation = 0.1;
  s.subject.marker_offset_variation_m = 0.02;
  s.observation.noise_px = 0.2;
  s.observation.dropout_rate = 0.002;
  s.observation.ghost_rate = 0.02;
  s.observation.reflection_rate = 0.001;
}

}  // namespace

Scenario ScenarioFromJson(const json& j, const std::string& source_name, const std::string& base_dir) {
  Scenario s;
  s.base_dir = base_dir;
  s.source = source_name;
  {
    Reader reader(j, source_name, "");
    VisitScenario(reader, s);
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < s.takes.size(); ++i) {
    const TakeSpec& t = s.takes[i];
    const std::string where = "takes[" + std::to_string(i) + "]";
    if (!names.insert(t.name).second)
      throw Error(source_name, where + ".name", "duplicate take name '" + t.name + "'");
    if (t.name.find_first_of("/\\ ") != std::string::npos || t.name == "." || t.name == "..") {
      throw Error(source_name, where + ".name",
                  "take names must be plain folder names, got '" + t.name + "'");
    }
    if (const auto* warp = std::get_if<WarpSpec>(&t.motion.parameters)) {
      if (warp->of.empty() || !names.count(warp->of) || warp->of == t.name) {
        throw Error(source_name, where + ".motion.of",
                    "a warp needs 'of' naming an earlier take, got '" + warp->of + "'");
      }
    }
    if (const auto* file = std::get_if<FileMotionSpec>(&t.motion.parameters); file && file->path.empty()) {
      throw Error(source_name, where + ".motion.path",
                  "a file motion needs a path (.bvh, or .amc with skeleton)");
    }
  }
  if (!(s.frame_rate_hz > 0 && s.frame_rate_hz <= 2000)) {
    throw Error(source_name, "frame_rate_hz", "must be in (0, 2000]");
  }
  return s;
}

json ScenarioToJson(const Scenario& scenario) {
  Scenario copy = scenario;
  Writer writer;
  VisitScenario(writer, copy);
  return writer.j;
}

std::vector<std::string> BuiltinScenarioNames() {
  std::vector<std::string> names;
  for (const Builtin& b : kBuiltins) names.push_back(b.name);
  return names;
}

std::string BuiltinScenarioSummary(const std::string& name) {
  for (const Builtin& b : kBuiltins) {
    if (name == b.name) return b.summary;
  }
  return "";
}

Scenario BuiltinScenario(const std::string& name) {
  for (const Builtin& b : kBuiltins) {
    if (name != b.name) continue;
    const std::string source = "builtin:" + name;
    json j = ParseJson(source, b.json);
    // Lab defaults first, then the built-in's own document on top.
    Scenario defaults;
    ApplyLabDefaults(defaults);
    defaults.name = name;
    defaults.description = b.summary;
    json merged = ScenarioToJson(defaults);
    merged.erase("takes");
    merged.merge_patch(j);
    return ScenarioFromJson(merged, source, "");
  }
  std::ostringstream list;
  for (const Builtin& b : kBuiltins) list << " " << b.name;
  throw std::invalid_argument("unknown scenario '" + name + "' (built-ins:" + list.str() +
                              "; or a scenario .json file)");
}

Scenario LoadScenario(const std::string& name_or_path) {
  const fs::path p(name_or_path);
  if (p.extension() == ".json" || fs::is_regular_file(p)) {
    return ScenarioFromJson(ReadJsonFile(name_or_path), name_or_path, p.parent_path().string());
  }
  return BuiltinScenario(name_or_path);
}

std::string ResolvePath(const std::string& path, const std::string& base_dir, const std::string& what) {
  const fs::path p(path);
  std::string looked;
  const auto found = [&](const fs::path& candidate) {
    if (fs::exists(candidate)) return true;
    looked += (looked.empty() ? "" : ", ") + candidate.string();
    return false;
  };
  if (p.is_absolute()) {
    if (found(p)) return p.string();
  } else {
    if (!base_dir.empty() && found(fs::path(base_dir) / p)) return (fs::path(base_dir) / p).string();
    if (found(p)) return p.string();
    if (auto it = p.begin(); it != p.end() && *it == "data") {
      // mocap's own data: installed or in the build's source tree, as DataDir() finds it.
      fs::path in_data = DataDir();
      for (++it; it != p.end(); ++it) in_data /= *it;
      if (found(in_data)) return in_data.string();
    } else if (const auto source = SourceTreeDir(); source && found(*source / p)) {
      return (*source / p).string();
    }
  }
  throw Error(what, "", "cannot find '" + path + "' (looked in " + looked + ")");
}

}  // namespace mocap::sim
