// apps/marker_file.h — a labelled marker file of any format the project reads, by extension: C3D, TRC or
// markers.csv (which stores no frame rate: rate_hz must be given for it). Warnings of the readers go to
// stderr, prefixed with the file.
#pragma once

#include <string>

#include "core/io/c3d_parameters.h"
#include "core/marker_trajectories.h"

namespace mocap::apps {

// Throws UsageError for an unknown extension or a markers.csv without a rate; the readers' errors otherwise.
// c3d_parameters, when given, receives a C3D's parameter tree (left as it is for other formats).
MarkerTrajectories ReadMarkerFile(const std::string& path, double rate_hz,
                                  C3dParameterTree* c3d_parameters = nullptr);

}  // namespace mocap::apps
