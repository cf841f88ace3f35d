// core/io/osim.h — OpenSim 4 models (.osim) and IK setups (Setup_IK.xml) into the core model.
//
// A model (OpenSimDocument Version >= 40000 > Model) maps onto a KinematicModel as follows.
// - One core joint per OpenSim joint, named after its child body: the joint's segment frame is the child
//   body's frame, so markers and the chain's segments are the bodies. The joint whose parent frame is on
//   Ground is the root; the others follow parents-first (the JointSet's order need not be).
// - The joint's parent and child frames (socket_parent_frame, socket_child_frame) are PhysicalOffsetFrames
//   listed in the joint's <frames>, each fixed in a body (socket_parent, a path whose last element names a
//   body or "ground", or another of the joint's frames) by <translation> (metres) and <orientation> (body-
//   fixed X-Y-Z Euler angles in radians: R = Rx(a) Ry(b) Rz(c)), or a body or Ground itself. The parent frame
//   becomes offset_in_parent and rest_rotation, the child frame segment_from_child_frame (kinematic_model.h).
// - CustomJoint: a kCoordinate joint with its coordinates (in the joint's order) and its SpatialTransform,
//   whose functions may be Constant, LinearFunction (coefficients slope intercept), SimmSpline (kSimm end
//   conditions), NaturalCubicSpline (kNatural) or a MultiplierFunction of one of them (folded into it,
//   CoordinateFunction::Scaled). A coordinate is rotational when a rotation axis uses it, else translational.
// - PinJoint (one rotation about the frames' common z axis), SliderJoint (a translation along x),
//   UniversalJoint (x then y), GimbalJoint (body-fixed x, y, z): kCoordinate joints of the same motion.
//   WeldJoint: a kFixed joint (a welded root is a fixed base).
// - Any other joint kind, a function of another kind or of several coordinates: mocap::Error naming the joint
//   and its kind or function (the command exits 1).
// - Markers (MarkerSet): socket_parent_frame names a body (last path element), location is in its frame
//   (metres); weight 1.
// Ground is the world: OpenSim's Y is up, as ours. Bodies' inertial properties, geometry, forces,
// constraints and muscles are not read.
//
// A marker-set file (OpenSimDocument > MarkerSet, as gait2354_Scale_MarkerSet.xml; OpenSim 3's <body> or
// OpenSim 4's socket_parent_frame) replaces the model's markers: the generic gait2354 has none.
//
// An IK setup (InverseKinematicsTool > IKTaskSet) sets marker weights and coordinate tasks:
// - IKMarkerTask: the named marker's weight, 0 when apply is false. A marker without a task gets weight 0:
//   OpenSim's IK uses the markers of its task set only.
// - IKCoordinateTask with apply true: a CoordinateTask on the model (value_type default_value,
//   manual_value with value in the coordinate's unit, or from_file); apply false: no task.
// A task naming a marker or coordinate the model lacks is a mocap::Error naming it.
//
// A Scale setup (OpenSimDocument > ScaleTool > ModelScaler, OpenSim 3 or 4) is read as its scaling steps:
// - <scaling_order>: "measurements" and "manualScale", in the order given (a later step sets a body again);
//   none when ModelScaler's <apply> is false.
// - MeasurementSet: each applied Measurement's marker pairs and the bodies its BodyScaleSet scales.
// - ScaleSet: each applied Scale's body (<segment>) and its factor.
// - <time_range> of the static trial (seconds), <marker_file> as written (not opened).
// Only uniform scaling is read: a BodyScale whose <axes> is not "X Y Z", or a Scale whose three factors
// differ, is a mocap::Error naming it. The GenericModelMaker, MarkerPlacer and the subject's mass are not read.
//
// Errors: mocap::Error("FILE:PLACE: message"), PLACE naming the element ("JointSet/knee_r: ...").
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "core/kinematic_model.h"

namespace mocap {

KinematicModel ReadOsimModel(const std::string& path);
// The OpenSim document as text (source_name names it in errors).
KinematicModel OsimModelFromString(const std::string& xml, const std::string& source_name);

// model with the markers of a marker-set file instead of its own.
KinematicModel ApplyOsimMarkerSet(const KinematicModel& model, const std::string& marker_set_path);
KinematicModel ApplyOsimMarkerSetFromString(const KinematicModel& model, const std::string& xml,
                                            const std::string& source_name);

// model with the IK setup's marker weights and coordinate tasks.
KinematicModel ApplyOsimIkSetup(const KinematicModel& model, const std::string& setup_path);
KinematicModel ApplyOsimIkSetupFromString(const KinematicModel& model, const std::string& xml,
                                          const std::string& source_name);

struct OsimScaleMeasurement {
  std::string name;
  std::vector<std::array<std::string, 2>> marker_pairs;
  std::vector<std::string> bodies;  // Scaled uniformly by the measurement's factor.
};

struct OsimManualScale {
  std::string body;
  double factor = 1;
};

struct OsimScaleSetup {
  std::vector<std::string> scaling_order;  // "measurements", "manualScale".
  std::vector<OsimScaleMeasurement> measurements;
  std::vector<OsimManualScale> manual_scales;
  double start_time_s = -std::numeric_limits<double>::infinity();
  double end_time_s = std::numeric_limits<double>::infinity();
  std::string marker_file;
};

OsimScaleSetup ReadOsimScaleSetup(const std::string& setup_path);
OsimScaleSetup OsimScaleSetupFromString(const std::string& xml, const std::string& source_name);

}  // namespace mocap
