// apps/report_figures.h — the figures the pipeline report draws itself (apps/plot.h); the others (camera
// layout, reprojection histograms, cost matrices) come from the stages that computed them.
//
// - Marker coverage of a take: markers (vertical, index from 0 at the bottom, as the report's table lists
//   them) against frames (horizontal), each cell measured, gap-filled or missing, with a colour bar that
//   names the three. Takes longer than kMaxCoverageColumns frames are pooled into blocks of frames that show
//   the worst state in the block (missing over filled over measured), which the colour bar's label says.
// - Joint angles of a take (the article's Figure 3 analogue): one panel per joint pair (hip, knee, elbow),
//   left and right as two curves with a legend, time in seconds, degrees. The angle is the signed rotation
//   about the joint's axis: a hinge's own axis (knee, elbow: its flexion), else the joint frame's x axis
//   (the sagittal axis of the default models: for a hip, flexion is negative), taken from the rotation's
//   twist about that axis (swing-twist decomposition), in (-180, 180].
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "apps/plot.h"
#include "core/kinematic_model.h"
#include "core/marker_trajectories.h"
#include "core/motion.h"

namespace mocap::apps {

inline constexpr int kMaxCoverageColumns = 1200;

enum class SampleState : std::uint8_t { kMeasured = 0, kFilled = 1, kMissing = 2 };

struct MarkerCoverage {
  std::vector<std::string> marker_names;
  int num_frames = 0;
  std::vector<SampleState> states;  // Marker-major: states[marker * num_frames + frame].
  int Count(int marker, SampleState state) const;
};

MarkerCoverage CoverageOf(const MarkerTrajectories& markers);

// Throws std::invalid_argument when the coverage has no markers or no frames.
PlotFigure CoverageFigure(const MarkerCoverage& coverage, const std::string& take);

// The signed angle (radians, in (-pi, pi]) of q's twist about the unit axis.
double TwistAngleRad(const Eigen::Quaterniond& q, const Eigen::Vector3d& axis);

struct AngleCurve {
  std::string joint;
  std::vector<double> angle_deg;  // One per frame.
};

// The curves of the joints of the motion named in `joints` (others are left out), about the axes of `model`'s
// joint of the same name (see the header comment); joints the model lacks use the x axis.
std::vector<AngleCurve> JointAngleCurves(const KinematicModel& model, const Motion& motion,
                                         const std::vector<std::string>& joints);

// Panels for the pairs l_/r_ hip, knee, elbow that have curves; throws std::invalid_argument when none has.
PlotFigure JointAngleFigure(const std::vector<AngleCurve>& curves, double frame_rate_hz,
                            const std::string& take);

}  // namespace mocap::apps
