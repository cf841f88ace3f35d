#include "core/model_parameters.h"

#include "core/error.h"

namespace mocap {

KinematicModel ModelWithParameters(const KinematicModel& model, const ModelParameters<double>& parameters) {
  MOCAP_CHECK(parameters.Fits(model), "model '" << model.Name() << "' has " << model.NumJoints()
                                                << " joints and " << model.NumMarkers()
                                                << " markers, the parameters "
                                                << parameters.offset_in_parent.size() << " and "
                                                << parameters.offset_in_segment.size());
  std::vector<Joint> joints = model.joints();
  for (size_t j = 0; j < joints.size(); ++j) joints[j].offset_in_parent = parameters.offset_in_parent[j];
  std::vector<Marker> markers = model.markers();
  for (size_t i = 0; i < markers.size(); ++i) markers[i].offset_in_segment = parameters.offset_in_segment[i];
  return KinematicModel(model.Name(), std::move(joints), std::move(markers));
}

}  // namespace mocap
