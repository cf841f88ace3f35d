// apps/hits_csv.h — hits.csv, what `mocap index query` and `mocap templates search` find in a motion
// database: the header file,first_frame,last_frame,cost, one row per hit (file relative to the database
// folder, frames of that file, inclusive), best first: lowest cost, then file, then first frame.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace mocap::apps {

struct Hit {
  std::string file;
  int first_frame = 0, last_frame = 0;
  double cost = 0;
};

// Writes hits best first to path, atomically.
void WriteHitsCsv(const std::filesystem::path& path, std::vector<Hit> hits);

// The number of distinct files among hits.
int NumFilesHit(const std::vector<Hit>& hits);

}  // namespace mocap::apps
