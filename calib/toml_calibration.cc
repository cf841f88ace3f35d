#include "calib/toml_calibration.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <vector>

#include <Eigen/SVD>
#include <toml++/toml.h>

#include "core/error.h"
#include "core/io/file_util.h"
#include "core/rotation_vector.h"

namespace mocap {

namespace {

constexpr double kMaxRotationDefect = 1e-6;  // |R R^T - I| of a 3x3 rotation, as rig.json.

double MetresPerUnit(LengthUnit unit) { return unit == LengthUnit::kMillimetre ? 1e-3 : 1.0; }

// A value in a camera table, with its file and dotted key for errors.
class TomlValue {
 public:
  TomlValue(const toml::node* node, const std::string& source, std::string key, int line)
      : node_(node), source_(source), key_(std::move(key)), line_(line) {
    if (node_) line_ = static_cast<int>(node_->source().begin.line);
  }

  [[noreturn]] void Fail(const std::string& message) const {
    throw Error(source_, "line " + std::to_string(line_) + ", " + key_, message);
  }
  bool Exists() const { return node_ != nullptr; }
  const toml::node& Node() const {
    if (!node_) Fail("missing key");
    return *node_;
  }
  std::size_t Size() const {
    const toml::array* a = Node().as_array();
    if (!a) Fail("expected an array");
    return a->size();
  }
  TomlValue operator[](std::size_t i) const {
    const toml::array* a = Node().as_array();
    if (!a || i >= a->size()) Fail("expected an array of at least " + std::to_string(i + 1) + " entries");
    return TomlValue(a->get(i), source_, key_ + "[" + std::to_string(i) + "]", line_);
  }
  double Double() const {
    const toml::node& n = Node();
    double value = 0;
    if (const auto* f = n.as_floating_point()) {
      value = f->get();
    } else if (const auto* i = n.as_integer()) {
      value = static_cast<double>(i->get());
    } else {
      Fail("expected a number");
    }
    if (!std::isfinite(value)) Fail("not a finite number");
    return value;
  }
  // Integers, and floats holding an integer (Pose2Sim writes sizes as 1088.0).
  int Int() const {
    const double value = Double();
    if (value != std::floor(value) || std::abs(value) > 1e9) Fail("expected an integer");
    return static_cast<int>(value);
  }
  Eigen::Vector3d Vector3() const {
    if (Size() != 3) Fail("expected 3 numbers");
    return {(*this)[0].Double(), (*this)[1].Double(), (*this)[2].Double()};
  }
  Eigen::Matrix3d Matrix3() const {
    if (Size() != 3) Fail("expected a 3x3 matrix (3 rows of 3 numbers)");
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i) m.row(i) = (*this)[i].Vector3().transpose();
    return m;
  }
  bool IsArrayOfArrays() const {
    const toml::array* a = Node().as_array();
    return a && !a->empty() && a->get(0)->is_array();
  }

 private:
  const toml::node* node_;
  const std::string& source_;
  std::string key_;
  int line_;
};

Camera ReadCamera(const std::string& key, const toml::table& table, int line, const std::string& source,
                  const TomlCalibrationOptions& options) {
  const auto value = [&](const char* name) {
    return TomlValue(table.get(name), source, key + "." + name, line);
  };
  Camera camera;
  const TomlValue name = value("name");
  if (name.Exists()) {
    const auto* s = name.Node().as_string();
    if (!s) name.Fail("expected a string");
    camera.name = s->get();
  } else {
    camera.name = key;
  }
  if (camera.name.empty()) name.Fail("empty camera name");
  const TomlValue fisheye = value("fisheye");
  if (fisheye.Exists()) {
    const auto* b = fisheye.Node().as_boolean();
    if (!b) fisheye.Fail("expected true or false");
    if (b->get()) fisheye.Fail("the fisheye model is not supported (only the pinhole OpenCV model)");
  }

  const TomlValue size = value("size");
  if (size.Size() != 2) size.Fail("expected [width, height]");
  camera.width_px = size[0].Int();
  camera.height_px = size[1].Int();
  if (camera.width_px <= 0 || camera.height_px <= 0) size.Fail("width and height must be positive");

  const TomlValue matrix = value("matrix");
  const Eigen::Matrix3d k = matrix.Matrix3();
  if (k(0, 1) != 0 || k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0 || k(2, 2) != 1) {
    matrix.Fail("not a pinhole intrinsic matrix: expected [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
  }
  camera.fx_px() = k(0, 0);
  camera.fy_px() = k(1, 1);
  camera.cx_px() = k(0, 2);
  camera.cy_px() = k(1, 2);
  if (camera.fx_px() <= 0 || camera.fy_px() <= 0) matrix.Fail("focal lengths must be positive");

  const TomlValue distortions = value("distortions");
  const std::size_t n = distortions.Size();
  if (n != 4 && n != 5) distortions.Fail("expected [k1, k2, p1, p2] or [k1, k2, p1, p2, k3]");
  camera.SetDistortion({distortions[0].Double(), distortions[1].Double(), distortions[2].Double(),
                        distortions[3].Double(), n == 5 ? distortions[4].Double() : 0.0});

  const TomlValue rotation = value("rotation");
  Eigen::Quaterniond q;
  if (rotation.IsArrayOfArrays()) {
    const Eigen::Matrix3d r = rotation.Matrix3();
    if (!((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < kMaxRotationDefect &&
          r.determinant() > 0)) {
      rotation.Fail("not a rotation matrix (orthonormal with determinant +1)");
    }
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
    q = Eigen::Quaterniond(Eigen::Matrix3d(svd.matrixU() * svd.matrixV().transpose()));
  } else {
    q = QuaternionFromRotationVector(rotation.Vector3());
  }
  camera.cam_from_world =
      Rigid3d(q.normalized(), value("translation").Vector3() * MetresPerUnit(options.length_unit));
  WithInputContext(source, "line " + std::to_string(line) + ", " + key, [&] { camera.Check(); });
  return camera;
}

}  // namespace

CameraRig TomlCalibrationFromText(const std::string& text, const std::string& source_name,
                                  const TomlCalibrationOptions& options) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw Error(source_name,
                "line " + std::to_string(e.source().begin.line) + ", column " +
                    std::to_string(e.source().begin.column),
                "invalid TOML: " + std::string(e.description()));
  }
  // toml::table orders keys by name: restore the file's order of camera tables.
  struct Entry {
    int line;
    std::string key;
    const toml::table* table;
  };
  std::vector<Entry> entries;
  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    if (k == "metadata" || !node.is_table()) continue;
    entries.push_back({static_cast<int>(node.source().begin.line), k, node.as_table()});
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.line < b.line; });
  if (entries.empty()) throw Error(source_name, "", "no camera tables (expected [cam_...] tables)");
  CameraRig rig;
  std::set<std::string> names;
  for (const Entry& e : entries) {
    rig.cameras.push_back(ReadCamera(e.key, *e.table, e.line, source_name, options));
    if (!names.insert(rig.cameras.back().name).second) {
      throw Error(source_name, "line " + std::to_string(e.line) + ", " + e.key,
                  "camera name '" + rig.cameras.back().name + "' used twice");
    }
  }
  return RigInYUpWorld(rig, options.up_axis);
}

CameraRig ReadTomlCalibration(const std::string& path, const TomlCalibrationOptions& options) {
  return TomlCalibrationFromText(ReadFileToString(path), path, options);
}

std::string TomlCalibrationText(const CameraRig& rig, const TomlCalibrationOptions& options) {
  rig.Check();
  const CameraRig file_rig = RigInFileWorld(rig, options.up_axis);
  const double units_per_metre = 1 / MetresPerUnit(options.length_unit);
  std::ostringstream out;
  // One table per stream insertion, so that cameras keep the rig's order (a toml::table sorts its keys).
  for (const Camera& c : file_rig.cameras) {
    MOCAP_CHECK(c.name != "metadata", "a camera named 'metadata' would be read as the TOML's metadata table");
    const Distortion d = c.distortion();
    const Eigen::Vector3d rotation = RotationVectorFromQuaternion(c.cam_from_world.rotation);
    const Eigen::Vector3d t = c.cam_from_world.translation * units_per_metre;
    toml::table camera{
        {"name", c.name},
        {"size", toml::array{c.width_px, c.height_px}},
        {"matrix", toml::array{toml::array{c.fx_px(), 0.0, c.cx_px()}, toml::array{0.0, c.fy_px(), c.cy_px()},
                               toml::array{0.0, 0.0, 1.0}}},
        {"distortions", toml::array{d.k1, d.k2, d.p1, d.p2, d.k3}},
        {"rotation", toml::array{rotation.x(), rotation.y(), rotation.z()}},
        {"translation", toml::array{t.x(), t.y(), t.z()}},
        {"fisheye", false},
    };
    out << toml::table{{c.name, std::move(camera)}} << "\n\n";
  }
  out << toml::table{{"metadata", toml::table{{"adjusted", false}, {"error", 0.0}}}} << "\n";
  return out.str();
}

void WriteTomlCalibration(const std::string& path, const CameraRig& rig,
                          const TomlCalibrationOptions& options) {
  WriteFileAtomically(path, TomlCalibrationText(rig, options));
}

}  // namespace mocap
