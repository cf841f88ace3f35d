#include "similarity/joint_weights.h"

#include <cmath>
#include <set>

#include "core/error.h"
#include "core/io/csv.h"

namespace mocap {

Eigen::VectorXd UniformJointWeights(int num_joints) {
  MOCAP_CHECK(num_joints > 0, "no joints");
  return Eigen::VectorXd::Constant(num_joints, 1.0 / num_joints);
}

Eigen::VectorXd NormalizeJointWeights(const Eigen::VectorXd& weights) {
  MOCAP_CHECK(weights.size() > 0, "no joint weights");
  for (Eigen::Index j = 0; j < weights.size(); ++j) {
    MOCAP_CHECK(std::isfinite(weights[j]) && weights[j] >= 0,
                "joint weight " << j << " must be finite and non-negative, got " << weights[j]);
  }
  const double sum = weights.sum();
  MOCAP_CHECK(sum > 0, "joint weights sum to zero");
  return weights / sum;
}

Eigen::VectorXd ReadJointWeights(const std::string& path, const std::vector<std::string>& joint_names) {
  CsvReader csv(path);
  const int joint_column = csv.RequireColumn("joint");
  const int weight_column = csv.RequireColumn("weight");
  Eigen::VectorXd weights = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(joint_names.size()));
  std::set<std::string> seen;
  while (csv.Next()) {
    const std::string name(csv.Field(joint_column));
    int index = -1;
    for (std::size_t j = 0; j < joint_names.size(); ++j) {
      if (joint_names[j] == name) index = static_cast<int>(j);
    }
    if (index < 0) csv.Fail(joint_column, "unknown joint '" + name + "' (not in the motion's skeleton)");
    if (!seen.insert(name).second) csv.Fail(joint_column, "joint '" + name + "' listed twice");
    const double weight = csv.Double(weight_column);
    if (weight < 0) csv.Fail(weight_column, "negative weight");
    weights[index] = weight;
  }
  if (!(weights.sum() > 0)) throw Error(path, "", "all joint weights are zero");
  return weights / weights.sum();
}

}  // namespace mocap
