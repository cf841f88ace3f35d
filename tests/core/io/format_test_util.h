// tests/core/io/format_test_util.h — helpers shared by the file-format tests: bad-input checks and scratch
// files.
#pragma once

#include <functional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/forward_kinematics.h"
#include "core/io/file_util.h"
#include "core/io/motion_file.h"
#include "tests/testing/test_data.h"

namespace mocap::testing {

// Runs `read` and expects a mocap::Error whose message names `file` and contains `place` ("line", "byte",
// ...). Anything else (no throw, another exception) fails the test. Returns the message.
inline std::string ExpectFileError(const std::function<void()>& read, const std::string& file,
                                   const std::string& place) {
  try {
    read();
  } catch (const mocap::Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(message.find(place), std::string::npos) << message;
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected mocap::Error, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected mocap::Error for " << file << ", nothing was thrown";
  return "";
}

inline std::string RandomBytes(unsigned seed, std::size_t size) {
  std::mt19937 rng(seed);
  std::string bytes(size, '\0');
  for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
  return bytes;
}

// Writes bytes to a fresh scratch file and returns its path.
inline std::string WriteScratchFile(const std::string& folder, const std::string& name,
                                    const std::string& bytes) {
  const std::string path = (ScratchDir(folder) / name).string();
  WriteFileAtomically(path, bytes);
  return path;
}

// Positions of every joint of every frame; the largest distance between two motions on models with the same
// joint names (matched by name).
inline double MaxJointDistanceM(const MotionFile& a, const MotionFile& b) {
  EXPECT_EQ(a.motion.NumFrames(), b.motion.NumFrames());
  double max_m = 0;
  for (int f = 0; f < std::min(a.motion.NumFrames(), b.motion.NumFrames()); ++f) {
    const auto pa = JointPositionsInWorld(a.model, a.motion, f);
    const auto pb = JointPositionsInWorld(b.model, b.motion, f);
    for (int j = 0; j < a.model.NumJoints(); ++j) {
      const auto jb = b.model.JointIndex(a.model.joint(j).name);
      if (!jb) {
        ADD_FAILURE() << "joint " << a.model.joint(j).name << " missing";
        return 1e9;
      }
      max_m = std::max(max_m, (pa[j] - pb[*jb]).norm());
    }
  }
  return max_m;
}

}  // namespace mocap::testing
