#include "apps/relational_input.h"

#include <stdexcept>
#include <vector>

#include "apps/compare_input.h"
#include "core/error.h"
#include "core/io/motion_database.h"

namespace mocap::apps {

std::filesystem::path AmcSkeletonNear(const std::filesystem::path& amc, const std::filesystem::path& extra) {
  const std::filesystem::path folder = std::filesystem::absolute(amc).parent_path();
  std::vector<std::filesystem::path> places = {folder};
  std::filesystem::path up = folder;
  for (int level = 0; level < 4; ++level, up = up.parent_path()) {
    places.push_back(up / "skeletons");
    if (up == up.parent_path()) break;
  }
  if (!extra.empty()) places.push_back(extra);
  return FindAmcSkeleton(amc, places);
}

RelationalFeatures ReadRelationalFeatures(const std::string& path, const std::string& skeleton) {
  const CompareInput input = ReadCompareInput(path, {skeleton, "", 0});
  if (input.kind == CompareInput::Kind::kMarkers)
    throw Error(path, "", "marker takes have no skeleton; relational features need joints");
  try {
    return ComputeRelationalFeatures(input.features);
  } catch (const std::invalid_argument& e) {
    throw Error(path, "", e.what());
  }
}

}  // namespace mocap::apps
