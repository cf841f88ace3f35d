// mocap selfsim A --out DIR: the self-similarity matrix of one motion as selfsim.png and selfsim.bin, with
// report.json.
//
// selfsim.bin format (little-endian): bytes 0-7 the magic "MOCAPMAT", then uint32 version (1), uint32 rows,
// uint32 cols, uint32 element type (1 = float64), then rows * cols float64 values, row-major: value (i, j) is
// the cost between frames i and j.
#include <bit>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "apps/cost_matrix_image.h"
#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/motion_file.h"
#include "similarity/pose_features.h"

namespace mocap::apps {

namespace {

std::string EncodeMatrix(const CostMatrix& m) {
  std::string bytes = "MOCAPMAT";
  auto put32 = [&](std::uint32_t v) {
    for (int k = 0; k < 4; ++k) bytes.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
  };
  put32(1);
  put32(static_cast<std::uint32_t>(m.rows()));
  put32(static_cast<std::uint32_t>(m.cols()));
  put32(1);
  static_assert(std::endian::native == std::endian::little, "selfsim.bin is written little-endian");
  const std::size_t offset = bytes.size();
  bytes.resize(offset + sizeof(double) * m.size());
  std::memcpy(bytes.data() + offset, m.data(), sizeof(double) * m.size());
  return bytes;
}

}  // namespace

Command SelfsimCommand() {
  return {
      "selfsim", "Self-similarity matrix of one motion: selfsim.png, selfsim.bin, report.json",
      [](CLI::App& app) {
        auto a = std::make_shared<std::string>();
        auto skeleton = std::make_shared<std::string>();
        auto out = std::make_shared<std::string>();
        auto cost = std::make_shared<CostCommandOptions>();
        app.add_option("A", *a, "Motion (.bvh or .amc)")->required();
        app.add_option("--skeleton", *skeleton, "ASF skeleton (default: the .asf beside the .amc)");
        cost->Add(app);
        app.add_option("--out", *out, "Output folder")->required();
        app.footer(
            "selfsim.bin: \"MOCAPMAT\", uint32 version 1, uint32 rows, uint32 cols, uint32 type 1 (float64), "
            "then rows*cols little-endian float64, row-major.");
        return [a, skeleton, out, cost]() {
          namespace fs = std::filesystem;
          const auto start = std::chrono::steady_clock::now();
          const MotionFile file = ReadMotionFile(*a, *skeleton);
          if (file.motion.NumFrames() == 0) throw Error(*a, "", "empty motion (no frames)");
          const PoseFeatures f =
              WithInputContext(*a, "", [&] { return ComputePoseFeatures(file.model, file.motion); });
          const CostOptions options = cost->Resolve(f.joint_names);
          const auto t_cost = std::chrono::steady_clock::now();
          const CostMatrix s = ComputeSelfSimilarityMatrix(f, options);
          const double cost_s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t_cost).count();
          fs::create_directories(*out);
          const std::string name = TakeName(*a);
          WriteCostMatrixPng(fs::path(*out) / "selfsim.png", s, {},
                             {name, name, CostLabel(options), "Self-similarity of " + name});
          WriteFileAtomically(fs::path(*out) / "selfsim.bin", EncodeMatrix(s));
          const double total_s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          WriteJsonFile((fs::path(*out) / "report.json").string(),
                        {{"a", *a},
                         {"frames", f.NumFrames()},
                         {"num_joints", f.NumJoints()},
                         {"measure", CostMeasureName(options.measure)},
                         {"rho", cost->rho},
                         {"cost_min", s.minCoeff()},
                         {"cost_max", s.maxCoeff()},
                         {"binary", "selfsim.bin"},
                         {"timings_s", {{"cost_matrix", cost_s}, {"total", total_s}}}});
          std::cout << "self-similarity " << f.NumFrames() << " x " << f.NumFrames() << " ("
                    << CostMeasureName(options.measure) << ") in " << cost_s << " s\n";
          return kExitSuccess;
        };
      }};
}

}  // namespace mocap::apps
