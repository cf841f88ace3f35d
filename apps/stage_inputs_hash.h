// apps/stage_inputs_hash.h — a fingerprint of what a stage command's result depends on, so that
// `mocap pipeline --resume` can tell a stage whose outputs are up to date from one to re-run.
#pragma once

#include <string>
#include <vector>

namespace mocap::apps {

// 64-bit FNV-1a, as 16 hex digits, over: the mocap version; every argument (the command and its options,
// as typed); and the bytes of every argument that names an existing file, or of every file under an
// existing folder (sorted by relative path, names included). The value after --out is left out (it is where
// the results go, not an input). Throws mocap::Error when an input file cannot be read.
std::string StageInputsHash(const std::vector<std::string>& args);

}  // namespace mocap::apps
