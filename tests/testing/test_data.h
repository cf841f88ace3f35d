// tests/testing/test_data.h — where tests find real data (../shared/data, or $MOCAP_TEST_DATA) and scratch
// folders.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/kinematic_model.h"

namespace mocap::testing {

// $MOCAP_TEST_DATA if set, else ../shared/data beside the source tree.
std::filesystem::path TestDataRoot();
// The source tree (data/ with the project's own models and marker sets lives there).
std::filesystem::path SourceRoot();
// A fresh, empty folder under the build tree for this test's outputs.
std::filesystem::path ScratchDir(const std::string& name);
// The project's default model, data/models/fullbody.json.
KinematicModel FullBody();

}  // namespace mocap::testing

// Sets `var` (a std::string) to the path of a file or folder under the test-data root, or skips the test
// loudly when it is absent. Usage: MOCAP_TEST_DATA_PATH(path, "c3d/c3dorg-sample01/Eb015pi.c3d");
#define MOCAP_TEST_DATA_PATH(var, relative)                                                             \
  const std::string var = (::mocap::testing::TestDataRoot() / (relative)).string();                     \
  if (!std::filesystem::exists(var)) {                                                                  \
    GTEST_SKIP() << "real test data not found: " << var << " (set MOCAP_TEST_DATA to the data folder)"; \
  }
