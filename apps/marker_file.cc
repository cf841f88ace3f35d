// apps/marker_file.cc — dispatch on the extension (see the header).
#include "apps/marker_file.h"

#include <cctype>
#include <filesystem>
#include <iostream>

#include "apps/exit_status.h"
#include "core/io/c3d.h"
#include "core/io/file_util.h"
#include "core/io/markers_csv.h"
#include "core/io/trc.h"

namespace mocap::apps {

MarkerTrajectories ReadMarkerFile(const std::string& path, double rate_hz, C3dParameterTree* c3d_parameters) {
  const std::string ext = LowerCaseExtension(path);
  if (ext == ".c3d") {
    C3dFile c3d = ReadC3d(path);
    for (const std::string& w : c3d.warnings) std::cerr << path << ": warning: " << w << "\n";
    if (c3d_parameters) *c3d_parameters = std::move(c3d.parameters);
    return c3d.points;
  }
  if (ext == ".trc") {
    TrcFile trc = ReadTrc(path);
    for (const std::string& w : trc.warnings) std::cerr << path << ": warning: " << w << "\n";
    return trc.markers;
  }
  if (ext == ".csv") {
    if (!(rate_hz > 0)) throw UsageError(path + ": a markers.csv stores no frame rate: give --rate HZ");
    return ReadMarkersCsv(path, rate_hz);
  }
  throw UsageError(path + ": not a marker file (.c3d, .trc or .csv)");
}

}  // namespace mocap::apps
