#include "sim/motion_spec.h"

#include <utility>

namespace mocap::sim {

namespace {

constexpr const char* kTypeNames[] = {
    "static",        "walk",        "hops", "jumping_jacks", "steps_in_place", "squats",
    "knee_to_elbow", "arm_circles", "rom",  "sequence",      "warp",           "file"};
static_assert(std::size(kTypeNames) == std::variant_size_v<MotionParameters>);

template <std::size_t... I>
std::optional<MotionParameters> DefaultAlternative(std::size_t index, std::index_sequence<I...>) {
  std::optional<MotionParameters> out;
  ((I == index ? (out.emplace(std::in_place_index<I>), 0) : 0), ...);
  return out;
}

}  // namespace

const char* MotionSpec::TypeName() const { return kTypeNames[parameters.index()]; }

bool MotionSpec::IsProcedural() const {
  return !std::holds_alternative<WarpSpec>(parameters) && !std::holds_alternative<FileMotionSpec>(parameters);
}

const std::vector<std::string>& MotionTypeNames() {
  static const std::vector<std::string> names(std::begin(kTypeNames), std::end(kTypeNames));
  return names;
}

std::optional<MotionParameters> DefaultMotionParameters(const std::string& type_name) {
  for (std::size_t i = 0; i < std::size(kTypeNames); ++i) {
    if (type_name == kTypeNames[i])
      return DefaultAlternative(i, std::make_index_sequence<std::variant_size_v<MotionParameters>>());
  }
  return std::nullopt;
}

}  // namespace mocap::sim
