// mocap detect --images DIR --rig rig.json --out TAKE [--threshold N] [--mask CAMERA=mask.png ...]
//              [--frame-rate HZ]: blobs of DIR/<camera>/<frame>.png (reconstruct/take_detection.h) into
// TAKE/{obs.csv,take.json} with diameters, and TAKE/report.json (counts per camera, time).
// --frame-rate: images carry none; without it the take.json beside DIR (DIR/../take.json, as `mocap simulate
// --images` lays it out) gives it, else it is a usage error.
#include <filesystem>
#include <iostream>
#include <optional>

#include "apps/command.h"
#include "core/camera_rig.h"
#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/rig_json.h"
#include "core/io/summary_json.h"
#include "core/io/take_io.h"
#include "reconstruct/take_detection.h"

namespace mocap::apps {

namespace {

struct DetectArgs {
  std::string images, rig, out;
  std::optional<double> threshold, frame_rate_hz;
  std::vector<std::string> masks;
};

nlohmann::json CountsToJson(const BlobDetectionCounts& c) {
  return {{"blobs", c.found},
          {"merged", c.merged},
          {"partly_hidden", c.partly_hidden},
          {"rejected_size", c.rejected_size},
          {"rejected_shape", c.rejected_shape}};
}

int Run(const DetectArgs& args) {
  TakeDetectionOptions options;
  options.blobs.threshold = args.threshold;
  if (args.frame_rate_hz) {
    options.frame_rate_hz = *args.frame_rate_hz;
  } else {
    const std::filesystem::path beside = std::filesystem::path(args.images).parent_path() / "take.json";
    if (!std::filesystem::exists(beside)) {
      throw UsageError("--frame-rate HZ is required (no take.json beside " + args.images + ")");
    }
    const nlohmann::json take = ReadJsonFile(beside.string());
    if (!take.contains("frame_rate_hz") || !take["frame_rate_hz"].is_number()) {
      throw Error(beside.string(), "frame_rate_hz", "expected a number");
    }
    options.frame_rate_hz = take["frame_rate_hz"].get<double>();
    std::cout << "frame rate " << options.frame_rate_hz << " Hz from " << beside.string() << "\n";
  }
  for (const std::string& m : args.masks) {
    const std::size_t eq = m.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == m.size()) {
      throw UsageError("--mask expects CAMERA=mask.png, got '" + m + "'");
    }
    options.masks[m.substr(0, eq)] = ReadGreyImagePng(m.substr(eq + 1));
  }
  const CameraRig rig = ReadRigJson(args.rig);
  for (const auto& [camera, mask] : options.masks) {
    if (!rig.IndexOf(camera))
      throw UsageError("--mask for camera '" + camera + "', which " + args.rig + " lacks");
  }
  const DetectedTake detected =
      WithInputContext(args.rig, "", [&] { return DetectTake(args.images, rig, options); });
  const TakeDetectionSummary& s = detected.summary;
  if (!s.IsUsable()) throw Error(args.images, "", s.message);
  WriteTake(args.out, detected.take);

  nlohmann::json report = StageSummaryToJson(s);
  report["command"] = "detect";
  report["num_images"] = s.num_images;
  report["num_frames"] = detected.take.num_frames;
  report["seconds_per_image"] = s.seconds_per_image;
  BlobDetectionCounts total;
  nlohmann::json cameras = nlohmann::json::array();
  for (const CameraDetectionSummary& c : s.cameras) {
    total += c.counts;
    nlohmann::json j = CountsToJson(c.counts);
    j["camera"] = c.camera;
    j["images"] = c.num_images;
    j["threshold"] = c.counts.threshold;
    j["background"] = c.counts.background;
    j["noise"] = c.counts.noise;
    cameras.push_back(j);
  }
  report["totals"] = CountsToJson(total);
  report["cameras"] = cameras;
  report["blobs_per_frame"] = s.blobs_per_frame;
  WriteFileAtomically(std::filesystem::path(args.out) / "report.json", report.dump(2) + "\n");
  std::cout << s.BriefReport("detect") << "\n"
            << "  " << s.num_images << " images, " << total.found << " blobs (" << total.merged << " merged, "
            << total.partly_hidden << " partly hidden), rejected " << total.rejected_size << " by size and "
            << total.rejected_shape << " by shape; " << s.seconds_per_image * 1e3 << " ms per image\n"
            << "wrote " << args.out << "/{obs.csv,take.json,report.json}\n";
  return kExitSuccess;
}

}  // namespace

Command DetectCommand() {
  return {
      "detect", "Detect marker blobs in camera images into a take (obs.csv + take.json)", [](CLI::App& app) {
        auto a = std::make_shared<DetectArgs>();
        app.add_option("--images", a->images, "Folder of <camera>/<frame>.png")->required();
        app.add_option("--rig", a->rig, "rig.json naming the cameras and their image sizes")->required();
        app.add_option("--out", a->out, "Output take folder")->required();
        app.add_option("--threshold", a->threshold,
                       "Fixed grey-level threshold (default: background + max(6 sigma, 4% of full scale))");
        app.add_option("--mask", a->masks, "CAMERA=mask.png: non-zero pixels are not searched (repeatable)");
        app.add_option("--frame-rate", a->frame_rate_hz, "Frame rate, Hz (default: DIR/../take.json's)")
            ->check(CLI::PositiveNumber);
        return [a]() { return Run(*a); };
      }};
}

}  // namespace mocap::apps
