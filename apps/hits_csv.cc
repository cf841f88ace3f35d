#include "apps/hits_csv.h"

#include <algorithm>
#include <set>
#include <sstream>

#include "core/io/file_util.h"

namespace mocap::apps {

void WriteHitsCsv(const std::filesystem::path& path, std::vector<Hit> hits) {
  std::stable_sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) {
    if (a.cost != b.cost) return a.cost < b.cost;
    if (a.file != b.file) return a.file < b.file;
    return a.first_frame < b.first_frame;
  });
  std::ostringstream csv;
  csv << "file,first_frame,last_frame,cost\n";
  for (const Hit& h : hits)
    csv << h.file << ',' << h.first_frame << ',' << h.last_frame << ',' << h.cost << '\n';
  WriteFileAtomically(path, csv.str());
}

int NumFilesHit(const std::vector<Hit>& hits) {
  std::set<std::string> files;
  for (const Hit& h : hits) files.insert(h.file);
  return static_cast<int>(files.size());
}

}  // namespace mocap::apps
