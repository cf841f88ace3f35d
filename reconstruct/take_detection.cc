#include "reconstruct/take_detection.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <tuple>

#include "core/error.h"
#include "core/parallel.h"
#include "core/stopwatch.h"

namespace mocap {

namespace {

namespace fs = std::filesystem;

struct ImageJob {
  int camera;
  int frame;
  fs::path path;
  std::vector<DetectedBlob> blobs;
  BlobDetectionCounts counts;
};

bool IsFrameNumber(const std::string& stem) {
  return !stem.empty() && stem.size() <= 9 &&
         std::all_of(stem.begin(), stem.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
}

}  // namespace

void TakeDetectionOptions::Check() const {
  blobs.Check();
  MOCAP_CHECK(frame_rate_hz > 0 && std::isfinite(frame_rate_hz),
              "frame_rate_hz must be positive, got " << frame_rate_hz);
  MOCAP_CHECK(flagged_weight >= 0 && flagged_weight <= 1, "flagged_weight must be in [0, 1]");
}

DetectedTake DetectTake(const std::string& images_dir, const CameraRig& rig,
                        const TakeDetectionOptions& options) {
  const Stopwatch stopwatch;
  options.Check();
  rig.Check();
  for (const auto& [name, mask] : options.masks) {
    const std::optional<int> c = rig.IndexOf(name);
    MOCAP_CHECK(c, "a mask for camera '" << name << "', which the rig lacks");
    MOCAP_CHECK(mask.width_px == rig.cameras[*c].width_px && mask.height_px == rig.cameras[*c].height_px,
                "the mask of camera '" << name << "' is " << mask.width_px << " x " << mask.height_px
                                       << ", its images " << rig.cameras[*c].width_px << " x "
                                       << rig.cameras[*c].height_px);
  }
  const fs::path dir(images_dir);
  if (!fs::is_directory(dir)) throw Error(images_dir, "", "no such folder of camera images");

  DetectedTake out;
  TakeDetectionSummary& summary = out.summary;
  std::vector<ImageJob> jobs;
  std::vector<bool> has_folder(rig.NumCameras(), false);
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    if (!entry.is_directory()) continue;
    const std::string name = entry.path().filename().string();
    const std::optional<int> c = rig.IndexOf(name);
    if (!c) throw Error(entry.path().string(), "", "a folder for camera '" + name + "', which the rig lacks");
    has_folder[*c] = true;
    for (const fs::directory_entry& file : fs::directory_iterator(entry.path())) {
      if (!file.is_regular_file() || file.path().extension() != ".png") continue;
      const std::string stem = file.path().stem().string();
      if (!IsFrameNumber(stem)) {
        throw Error(file.path().string(), "", "expected a frame number as the file name (e.g. 000042.png)");
      }
      jobs.push_back({*c, std::stoi(stem), file.path(), {}, {}});
    }
  }
  std::sort(jobs.begin(), jobs.end(), [](const ImageJob& a, const ImageJob& b) {
    return std::tie(a.frame, a.camera) < std::tie(b.frame, b.camera);
  });

  // Detection is per image; an error is rethrown on this thread (ParallelFor carries the first one over).
  ParallelFor(0, static_cast<int>(jobs.size()), [&](int i) {
    ImageJob& job = jobs[i];
    const Camera& cam = rig.cameras[job.camera];
    const GreyImage image = ReadGreyImagePng(job.path.string());
    if (image.width_px != cam.width_px || image.height_px != cam.height_px) {
      throw Error(job.path.string(), "",
                  "image of " + std::to_string(image.width_px) + " x " + std::to_string(image.height_px) +
                      " px, camera '" + cam.name + "' has " + std::to_string(cam.width_px) + " x " +
                      std::to_string(cam.height_px));
    }
    const auto mask = options.masks.find(cam.name);
    job.blobs =
        DetectBlobs(image, options.blobs, mask == options.masks.end() ? nullptr : &mask->second, &job.counts);
  });

  Take& take = out.take;
  take.frame_rate_hz = options.frame_rate_hz;
  take.cameras = rig.Names();
  for (const Camera& cam : rig.cameras) take.image_sizes.push_back(ImageSize{cam.width_px, cam.height_px});
  take.num_frames = jobs.empty() ? 0 : jobs.back().frame + 1;
  summary.blobs_per_frame.assign(take.num_frames, 0);
  summary.cameras.resize(rig.NumCameras());
  for (int c = 0; c < rig.NumCameras(); ++c) {
    summary.cameras[c].camera = rig.cameras[c].name;
    if (!has_folder[c])
      summary.warnings.push_back("camera '" + rig.cameras[c].name + "' has no image folder");
  }
  for (const ImageJob& job : jobs) {
    CameraDetectionSummary& cs = summary.cameras[job.camera];
    ++cs.num_images;
    cs.counts += job.counts;
    cs.counts.threshold = job.counts.threshold;
    cs.counts.background = job.counts.background;
    cs.counts.noise = job.counts.noise;
    summary.blobs_per_frame[job.frame] += static_cast<int>(job.blobs.size());
    for (const DetectedBlob& b : job.blobs) {
      Observation2d o;
      o.pixel_px = b.centre_px;
      o.camera = static_cast<std::uint16_t>(job.camera);
      o.weight = b.merged || b.partly_hidden ? options.flagged_weight : 1.0f;
      o.SetDiameterPx(b.diameter_px);
      take.observations.Add(job.frame, o);
    }
  }
  summary.num_images = static_cast<int>(jobs.size());
  summary.elapsed_s = stopwatch.ElapsedS();
  summary.seconds_per_image = jobs.empty() ? 0 : summary.elapsed_s / jobs.size();
  summary.termination = jobs.empty() ? Termination::kFailed : Termination::kConverged;
  if (jobs.empty()) summary.message = "no images in " + images_dir;
  return out;
}

}  // namespace mocap
