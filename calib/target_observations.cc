#include "calib/target_observations.h"

#include <cmath>
#include <set>
#include <sstream>
#include <tuple>

#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"

namespace mocap {

bool CalibrationTarget::IsPlanar() const {
  for (const auto& [id, p] : points_in_target)
    if (p.z() != 0) return false;
  return true;
}

void CalibrationTarget::Check() const {
  MOCAP_CHECK(points_in_target.size() >= 4, "a calibration target needs at least 4 points");
  for (const auto& [id, p] : points_in_target)
    MOCAP_CHECK(p.allFinite(), "point " + std::to_string(id) + " has a non-finite coordinate");
}

void TargetObservations::Check() const {
  std::set<std::tuple<int, int, int>> seen;
  for (const TargetObservation& o : observations) {
    MOCAP_CHECK(o.camera >= 0 && o.camera < static_cast<int>(cameras.size()), "bad camera index");
    MOCAP_CHECK(o.frame >= 0, "negative frame");
    MOCAP_CHECK(o.point_id >= 0, "negative point_id");
    MOCAP_CHECK(o.pixel_px.allFinite(), "non-finite pixel");
    MOCAP_CHECK(seen.insert({o.frame, o.camera, o.point_id}).second,
                "point " + std::to_string(o.point_id) + " seen twice by " + cameras[o.camera] + " in frame " +
                    std::to_string(o.frame));
  }
}

TargetObservations ReadTargetObservationsCsv(const std::string& path) {
  CsvReader csv(path);
  const int frame = csv.RequireColumn("frame"), camera = csv.RequireColumn("camera"),
            point = csv.RequireColumn("point_id"), x = csv.RequireColumn("x_px"),
            y = csv.RequireColumn("y_px");
  TargetObservations result;
  std::map<std::string, int, std::less<>> index;
  std::set<std::tuple<int, int, int>> seen;
  while (csv.Next()) {
    TargetObservation o;
    o.frame = csv.Int(frame);
    if (o.frame < 0) csv.Fail(frame, "expected a frame >= 0");
    const std::string_view name = csv.Field(camera);
    if (csv.IsBlank(camera)) csv.Fail(camera, "empty camera name");
    auto it = index.find(name);
    if (it == index.end()) {
      it = index.emplace(std::string(name), static_cast<int>(result.cameras.size())).first;
      result.cameras.emplace_back(name);
    }
    o.camera = it->second;
    o.point_id = csv.Int(point);
    if (o.point_id < 0) csv.Fail(point, "expected a point_id >= 0");
    o.pixel_px = {csv.Double(x), csv.Double(y)};
    if (!seen.insert({o.frame, o.camera, o.point_id}).second)
      csv.Fail(point, "point " + std::to_string(o.point_id) + " already seen by this camera in this frame");
    result.observations.push_back(o);
  }
  if (result.observations.empty()) throw Error(path, "", "no observations");
  return result;
}

CalibrationTarget ReadCalibrationTargetCsv(const std::string& path) {
  CsvReader csv(path);
  const int point = csv.RequireColumn("point_id"), x = csv.RequireColumn("x_m"), y = csv.RequireColumn("y_m"),
            z = csv.RequireColumn("z_m");
  CalibrationTarget target;
  while (csv.Next()) {
    const int id = csv.Int(point);
    if (id < 0) csv.Fail(point, "expected a point_id >= 0");
    if (!target.points_in_target.emplace(id, Eigen::Vector3d(csv.Double(x), csv.Double(y), csv.Double(z)))
             .second)
      csv.Fail(point, "point " + std::to_string(id) + " is listed twice");
  }
  WithInputContext(path, "", [&] { target.Check(); });
  return target;
}

void WriteTargetObservationsCsv(const std::string& path, const TargetObservations& observations) {
  std::ostringstream out;
  out.precision(17);
  out << "frame,camera,point_id,x_px,y_px\n";
  for (const TargetObservation& o : observations.observations) {
    out << o.frame << ',' << observations.cameras[o.camera] << ',' << o.point_id << ',' << o.pixel_px.x()
        << ',' << o.pixel_px.y() << '\n';
  }
  WriteFileAtomically(path, out.str());
}

}  // namespace mocap
