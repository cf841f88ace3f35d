#include "core/io/rig_json.h"

#include <optional>
#include <set>

#include <Eigen/SVD>

#include "core/io/json_util.h"

namespace mocap {

CameraRig RigFromJson(const nlohmann::json& json, const std::string& source_name) {
  const JsonCursor root(json, source_name);
  if (root["format"].String() != "mocap-rig/1") root["format"].Fail("expected \"mocap-rig/1\"");
  if (root.StringOr("units", "m") != "m") root["units"].Fail("expected \"m\"");
  if (root.StringOr("up_axis", "y") != "y")
    root["up_axis"].Fail("expected \"y\" (convert Z-up rigs explicitly)");
  CameraRig rig;
  const JsonCursor cameras = root["cameras"];
  std::set<std::string> names;
  for (std::size_t i = 0; i < cameras.Size(); ++i) {
    const JsonCursor c = cameras[i];
    Camera camera;
    camera.name = c["name"].String();
    if (camera.name.empty()) c["name"].Fail("empty camera name");
    if (!names.insert(camera.name).second) c["name"].Fail("camera name '" + camera.name + "' used twice");
    camera.width_px = c["image_size_px"][0].Int();
    camera.height_px = c["image_size_px"][1].Int();
    if (c["image_size_px"].Size() != 2 || camera.width_px <= 0 || camera.height_px <= 0) {
      c["image_size_px"].Fail("expected [width, height], both positive");
    }
    const std::string model_name = c.StringOr("model", "opencv");
    const std::optional<CameraModel> model = CameraModelFromName(model_name);
    if (!model) c["model"].Fail("unknown camera model '" + model_name + "' (known: opencv)");
    camera.model = *model;
    camera.fx_px() = c["fx_px"].Double();
    camera.fy_px() = c["fy_px"].Double();
    if (camera.fx_px() <= 0) c["fx_px"].Fail("focal length must be positive");
    if (camera.fy_px() <= 0) c["fy_px"].Fail("focal length must be positive");
    camera.cx_px() = c["cx_px"].Double();
    camera.cy_px() = c["cy_px"].Double();
    if (c.Has("distortion")) {
      const JsonCursor d = c["distortion"];
      camera.SetDistortion({d.DoubleOr("k1", 0), d.DoubleOr("k2", 0), d.DoubleOr("p1", 0),
                            d.DoubleOr("p2", 0), d.DoubleOr("k3", 0)});
    }
    const JsonCursor pose = c["cam_from_world"];
    const Eigen::Matrix3d r = pose["R"].Matrix3();
    if (!((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-6 && r.determinant() > 0)) {
      pose["R"].Fail("not a rotation matrix (orthonormal with determinant +1)");
    }
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
    camera.cam_from_world =
        Rigid3d::FromMatrix(svd.matrixU() * svd.matrixV().transpose(), pose["t_m"].Vector3());
    rig.cameras.push_back(camera);
  }
  return rig;
}

CameraRig ReadRigJson(const std::string& path) { return RigFromJson(ReadJsonFile(path), path); }

nlohmann::json RigToJson(const CameraRig& rig) {
  nlohmann::json cameras = nlohmann::json::array();
  for (const Camera& c : rig.cameras) {
    const Distortion d = c.distortion();
    cameras.push_back({{"name", c.name},
                       {"image_size_px", {c.width_px, c.height_px}},
                       {"model", CameraModelName(c.model)},
                       {"fx_px", c.fx_px()},
                       {"fy_px", c.fy_px()},
                       {"cx_px", c.cx_px()},
                       {"cy_px", c.cy_px()},
                       {"distortion", {{"k1", d.k1}, {"k2", d.k2}, {"p1", d.p1}, {"p2", d.p2}, {"k3", d.k3}}},
                       {"cam_from_world",
                        {{"R", ToJson(c.cam_from_world.RotationMatrix())},
                         {"t_m", ToJson(c.cam_from_world.translation)}}}});
  }
  return {{"format", "mocap-rig/1"}, {"units", "m"}, {"up_axis", "y"}, {"cameras", cameras}};
}

void WriteRigJson(const std::string& path, const CameraRig& rig) { WriteJsonFile(path, RigToJson(rig)); }

}  // namespace mocap
