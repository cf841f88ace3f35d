// sim/motion_spec.h — what a scenario's take moves: one motion type with its parameters.
//
// The type is the alternative a MotionSpec holds, so code switches on it with std::visit or
// std::holds_alternative, never on a string. In scenario files the type is "type": NAME with NAME the
// alternative's name below (sim/scenario.h lists the parameters of each).
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "sim/motion_modifiers.h"
#include "sim/procedural_motions.h"

namespace mocap::sim {

struct MotionSpec;

// "sequence": procedural parts played one after the other, blended over blend_s seconds.
struct SequenceSpec {
  std::vector<MotionSpec> parts;
  double blend_s = 0.25;
};

// "warp": an earlier take of the same scenario, warped in time (the pair's warp.csv is its truth).
struct WarpSpec {
  std::string of;  // The earlier take's name.
  TimeWarpOptions options;
};

// "file": a BVH file, or an AMC file with its ASF skeleton, with the markers of a marker-set file.
struct FileMotionSpec {
  std::string path, skeleton;
  std::string markerset = "data/markersets/cmu.json";
  int first_frame = 0;
  int num_frames = -1;  // -1: to the end of the file.
};

// Alternatives and their names, in this order: static, walk, hops, jumping_jacks, steps_in_place, squats,
// knee_to_elbow, arm_circles, rom (range of motion from the static pose), sequence, warp, file.
using MotionParameters =
    std::variant<StaticOptions, WalkOptions, HopsOptions, JumpingJacksOptions, StepsInPlaceOptions,
                 SquatsOptions, KneeToElbowOptions, ArmCirclesOptions, RangeOfMotionOptions, SequenceSpec,
                 WarpSpec, FileMotionSpec>;

struct MotionSpec {
  MotionParameters parameters;  // A static pose by default.

  const char* TypeName() const;
  // Procedural: generated from the model alone (everything but warp and file; a sequence's parts are
  // procedural by construction of the scenario reader).
  bool IsProcedural() const;
};

// The names above, in order ("static", ..., "file"), for messages.
const std::vector<std::string>& MotionTypeNames();
// A default-constructed alternative of that name; std::nullopt for an unknown name.
std::optional<MotionParameters> DefaultMotionParameters(const std::string& type_name);

}  // namespace mocap::sim
