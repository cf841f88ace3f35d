#include "calib/qualisys_import.h"

#include <charconv>
#include <cmath>
#include <set>
#include <string_view>

#include <Eigen/SVD>
#include <tinyxml2.h>

#include "core/error.h"
#include "core/io/file_util.h"

namespace mocap {

namespace {

constexpr double kSubPixelsPerPixel = 64;
constexpr double kMaxRotationDefect = 1e-6;  // |M M^T - I|, as rig.json.

class ElementReader {
 public:
  ElementReader(const tinyxml2::XMLElement* element, const std::string& source, std::string where)
      : element_(element), source_(source), where_(std::move(where)) {}

  const tinyxml2::XMLElement* element() const { return element_; }
  const std::string& source() const { return source_; }
  std::string Place() const { return "line " + std::to_string(element_->GetLineNum()) + ", " + where_; }
  [[noreturn]] void Fail(const std::string& message) const { throw Error(source_, Place(), message); }

  ElementReader Child(const char* name) const {
    const tinyxml2::XMLElement* child = element_->FirstChildElement(name);
    if (!child) Fail(std::string("missing element <") + name + ">");
    return ElementReader(child, source_, where_ + " <" + name + ">");
  }
  bool Has(const char* attribute) const { return element_->Attribute(attribute) != nullptr; }
  std::string String(const char* attribute) const {
    const char* value = element_->Attribute(attribute);
    if (!value) Fail(std::string("missing attribute '") + attribute + "'");
    return value;
  }
  // The whole attribute must be a number (tinyxml2's own query accepts a numeric prefix: "12abc").
  double Double(const char* attribute) const {
    const std::string text = String(attribute);
    double value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size()) {
      Fail(std::string("attribute '") + attribute + "' is not a number: '" + text + "'");
    }
    if (!std::isfinite(value))
      Fail(std::string("attribute '") + attribute + "' is not finite: '" + text + "'");
    return value;
  }
  int Int(const char* attribute) const {
    const std::string text = String(attribute);
    int value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size()) {
      Fail(std::string("attribute '") + attribute + "' is not an integer: '" + text + "'");
    }
    return value;
  }

 private:
  const tinyxml2::XMLElement* element_;
  const std::string& source_;
  std::string where_;
};

Camera ReadCamera(const ElementReader& c, const QualisysImportOptions& options) {
  Camera camera;
  camera.name = c.String("serial");
  if (camera.name.empty()) c.Fail("empty attribute 'serial'");
  if (c.Has("viewrotation") && c.Double("viewrotation") != 0) {
    c.Fail("viewrotation " + c.String("viewrotation") + " is not supported (only 0: an unrotated image)");
  }

  const ElementReader fov = c.Child("fov_video");
  const int left = fov.Int("left"), top = fov.Int("top");
  camera.width_px = fov.Int("right") - left + 1;
  camera.height_px = fov.Int("bottom") - top + 1;
  if (camera.width_px <= 0 || camera.height_px <= 0) fov.Fail("empty window: right < left or bottom < top");

  const ElementReader tr = c.Child("transform");
  Eigen::Matrix3d m;
  const char* names[3][3] = {{"r11", "r12", "r13"}, {"r21", "r22", "r23"}, {"r31", "r32", "r33"}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = tr.Double(names[i][j]);
  }
  if (!((m * m.transpose() - Eigen::Matrix3d::Identity()).norm() < kMaxRotationDefect &&
        m.determinant() > 0)) {
    tr.Fail("r11..r33 are not a rotation matrix (orthonormal with determinant +1)");
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d r =
      Eigen::Vector3d(1, -1, -1).asDiagonal() * (svd.matrixU() * svd.matrixV().transpose());
  const Eigen::Vector3d position_m = Eigen::Vector3d(tr.Double("x"), tr.Double("y"), tr.Double("z")) / 1000;
  camera.cam_from_world = Rigid3d::FromMatrix(r, -r * position_m);

  const ElementReader in = c.Child("intrinsic");
  camera.fx_px() = in.Double("focalLengthU") / kSubPixelsPerPixel;
  camera.fy_px() = in.Double("focalLengthV") / kSubPixelsPerPixel;
  if (camera.fx_px() <= 0) in.Fail("focalLengthU must be positive");
  if (camera.fy_px() <= 0) in.Fail("focalLengthV must be positive");
  camera.cx_px() = in.Double("centerPointU") / kSubPixelsPerPixel - left;
  camera.cy_px() = in.Double("centerPointV") / kSubPixelsPerPixel - top;
  Distortion d{.k1 = in.Double("radialDistortion1"),
               .k2 = in.Double("radialDistortion2"),
               .p1 = in.Double("tangentalDistortion1"),
               .p2 = in.Double("tangentalDistortion2"),
               .k3 = in.Double("radialDistortion3")};
  if (options.distortion == QualisysDistortion::kNone) d = {};
  if (options.distortion == QualisysDistortion::kDividedBy64) {
    for (double* k : {&d.k1, &d.k2, &d.p1, &d.p2, &d.k3}) *k /= kSubPixelsPerPixel;
  }
  camera.SetDistortion(d);
  WithInputContext(c.source(), c.Place(), [&] { camera.Check(); });
  return camera;
}

}  // namespace

CameraRig QualisysCalibrationFromXml(const std::string& xml, const std::string& source_name,
                                     const QualisysImportOptions& options) {
  tinyxml2::XMLDocument doc;
  // tinyxml2 places an empty document at line 0.
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos)
    throw Error(source_name, "line 1", "empty file (expected a QTM calibration, XML)");
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw Error(source_name, "line " + std::to_string(doc.ErrorLineNum()),
                std::string("malformed XML: ") + doc.ErrorStr());
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::string_view(root->Name()) != "calibration") {
    throw Error(source_name, "", "expected a Qualisys calibration: the root element must be <calibration>");
  }
  const ElementReader cameras = ElementReader(root, source_name, "<calibration>").Child("cameras");
  CameraRig rig;
  std::set<std::string> names;
  int index = 0;
  for (const tinyxml2::XMLElement* e = cameras.element()->FirstChildElement("camera"); e;
       e = e->NextSiblingElement("camera"), ++index) {
    const ElementReader c(e, source_name, "<camera> #" + std::to_string(index + 1));
    rig.cameras.push_back(ReadCamera(c, options));
    if (!names.insert(rig.cameras.back().name).second) {
      c.Fail("serial '" + rig.cameras.back().name + "' used by two cameras");
    }
  }
  if (rig.cameras.empty()) cameras.Fail("no <camera> elements");
  return RigInYUpWorld(rig, options.up_axis);
}

CameraRig ReadQualisysCalibration(const std::string& path, const QualisysImportOptions& options) {
  return QualisysCalibrationFromXml(ReadFileToString(path), path, options);
}

}  // namespace mocap
