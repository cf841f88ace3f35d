#include "core/io/motion_csv.h"

#include <cmath>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/number_format.h"
#include "core/units.h"

namespace mocap {

void WriteMotionCsv(const std::string& angles_path, const std::string& root_path, const Motion& motion) {
  std::ostringstream angles, root;
  angles << "frame,joint,qw,qx,qy,qz\n";
  root << "frame,x_m,y_m,z_m\n";
  for (const std::string& name : motion.JointNames()) {
    MOCAP_CHECK(name.find_first_of(",\r\n") == std::string::npos, "joint name '" << name << "' has a comma");
  }
  for (int f = 0; f < motion.NumFrames(); ++f) {
    const Eigen::Vector3d& p = motion.RootPositionInWorld(f);
    root << f << ',' << FormatDouble(p.x()) << ',' << FormatDouble(p.y()) << ',' << FormatDouble(p.z())
         << '\n';
    for (int j = 0; j < motion.NumJoints(); ++j) {
      const Eigen::Quaterniond& q = motion.LocalRotation(f, j);
      angles << f << ',' << motion.JointNames()[j] << ',' << FormatDouble(q.w()) << ',' << FormatDouble(q.x())
             << ',' << FormatDouble(q.y()) << ',' << FormatDouble(q.z()) << '\n';
    }
  }
  WriteFileAtomically(angles_path, angles.str());
  WriteFileAtomically(root_path, root.str());
}

void WriteEulerAnglesCsv(const std::string& path, const Motion& motion,
                         const std::vector<EulerOrder>& order_of_joint) {
  MOCAP_CHECK(static_cast<int>(order_of_joint.size()) == motion.NumJoints(),
              "euler angles: " << order_of_joint.size() << " orders for " << motion.NumJoints() << " joints");
  std::ostringstream out;
  out << "frame,joint,order,angle1_deg,angle2_deg,angle3_deg\n";
  for (int f = 0; f < motion.NumFrames(); ++f)
    for (int j = 0; j < motion.NumJoints(); ++j) {
      const Eigen::Vector3d a = EulerAnglesFromQuaternion(motion.LocalRotation(f, j), order_of_joint[j]);
      out << f << ',' << motion.JointNames()[j] << ',' << EulerOrderName(order_of_joint[j]) << ','
          << FormatDouble(RadToDeg(a[0])) << ',' << FormatDouble(RadToDeg(a[1])) << ','
          << FormatDouble(RadToDeg(a[2])) << '\n';
    }
  WriteFileAtomically(path, out.str());
}

Motion ReadMotionCsv(const std::string& angles_path, const std::string& root_path,
                     const std::vector<std::string>& joint_names, double frame_rate_hz) {
  MOCAP_CHECK(frame_rate_hz > 0, "frame rate must be positive");
  CsvReader root(root_path);
  const int frame_col = root.RequireColumn("frame");
  const int x_col = root.RequireColumn("x_m"), y_col = root.RequireColumn("y_m"),
            z_col = root.RequireColumn("z_m");
  std::map<int, Eigen::Vector3d> positions;
  while (root.Next()) {
    const int f = root.Int(frame_col);
    if (f < 0) root.Fail(frame_col, "negative frame");
    if (!positions.emplace(f, Eigen::Vector3d(root.Double(x_col), root.Double(y_col), root.Double(z_col)))
             .second) {
      root.Fail(frame_col, "frame " + std::to_string(f) + " given twice");
    }
  }
  const int num_frames = positions.empty() ? 0 : positions.rbegin()->first + 1;
  if (static_cast<int>(positions.size()) != num_frames) {
    throw Error(root_path, "",
                "frames 0.." + std::to_string(num_frames - 1) + " need a row each, " +
                    std::to_string(positions.size()) + " given");
  }
  std::map<std::string, int> joint_index;
  for (std::size_t j = 0; j < joint_names.size(); ++j) joint_index[joint_names[j]] = static_cast<int>(j);
  Motion motion(joint_names, num_frames, frame_rate_hz);
  for (const auto& [f, p] : positions) motion.RootPositionInWorld(f) = p;
  CsvReader angles(angles_path);
  const int af = angles.RequireColumn("frame"), aj = angles.RequireColumn("joint");
  const int qw = angles.RequireColumn("qw"), qx = angles.RequireColumn("qx"), qy = angles.RequireColumn("qy"),
            qz = angles.RequireColumn("qz");
  std::vector<bool> seen(static_cast<std::size_t>(num_frames) * joint_names.size(), false);
  while (angles.Next()) {
    const int f = angles.Int(af);
    if (f < 0 || f >= num_frames) angles.Fail(af, "frame " + std::to_string(f) + " not in root.csv");
    const auto it = joint_index.find(std::string(angles.Field(aj)));
    if (it == joint_index.end()) angles.Fail(aj, "unknown joint '" + std::string(angles.Field(aj)) + "'");
    const std::size_t k = static_cast<std::size_t>(f) * joint_names.size() + it->second;
    if (seen[k]) angles.Fail(aj, "joint '" + it->first + "' given twice in frame " + std::to_string(f));
    seen[k] = true;
    Eigen::Quaterniond q(angles.Double(qw), angles.Double(qx), angles.Double(qy), angles.Double(qz));
    if (std::abs(q.norm() - 1) > 1e-3)
      angles.Fail(qw, "quaternion norm " + std::to_string(q.norm()) + " is not 1");
    motion.LocalRotation(f, it->second) = q.normalized();
  }
  for (std::size_t k = 0; k < seen.size(); ++k) {
    if (!seen[k]) {
      throw Error(angles_path, "",
                  "frame " + std::to_string(k / joint_names.size()) + " has no row for joint '" +
                      joint_names[k % joint_names.size()] + "'");
    }
  }
  return motion;
}

}  // namespace mocap
