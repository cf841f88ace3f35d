// core/data_dir.h — where mocap finds the data it ships (data/ in the source tree: the body model, the
// marker sets), so that an installed binary runs without its source tree.
//
// DataDir() is the first of these that is a folder:
//   1. $MOCAP_DATA_DIR, when set and not empty (then it must be a folder: a wrong setting is an error, not
//      skipped);
//   2. <folder of the running binary>/../share/mocap, where `cmake --install` puts data/ beside bin/mocap;
//   3. the data/ folder of the source tree the binary was built from, while that tree exists.
// It throws mocap::Error naming every place it looked when none is.
#pragma once

#include <filesystem>
#include <optional>

namespace mocap {

std::filesystem::path DataDir();

// The source tree the binary was built from, while it exists (for files that only a build tree has, such
// as the real test data beside it); std::nullopt for an installed binary whose source tree is gone.
std::optional<std::filesystem::path> SourceTreeDir();

}  // namespace mocap
