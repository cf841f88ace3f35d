// `mocap bench core`: the memory and the speed of a lab-sized take (the 40 cameras x 50 blobs per
// camera frame, 10 million observations; --quick 100 000): bytes per observation held in memory, obs.csv
// written and read through WriteTake/ReadTake, against the limits a text reader meets: memcpy of the same
// bytes (memory bandwidth), a plain strtod loop and a plain std::from_chars loop over the same text (parsing
// every number, checking nothing, storing nothing).
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "bench/bench.h"
#include "core/io/file_util.h"
#include "core/io/take_io.h"
#include "core/observation.h"

namespace mocap::bench {

namespace {

// Unlabelled blobs as blob detection writes them: full-precision noisy centroids, weight 1, a diameter.
Take LabTake(std::size_t num_observations) {
  constexpr int kCameras = 40, kBlobsPerCameraFrame = 50;
  constexpr int kBlobsPerFrame = kCameras * kBlobsPerCameraFrame;
  Take take;
  take.frame_rate_hz = 120;
  take.num_frames = static_cast<int>((num_observations + kBlobsPerFrame - 1) / kBlobsPerFrame);
  for (int c = 0; c < kCameras; ++c) {
    take.cameras.push_back(Format("cam%02.0f", c + 1));
    take.image_sizes.push_back(ImageSize{1920, 1080});
  }
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-0.5, 1919.5), v(-0.5, 1079.5), d(2, 9);
  take.observations.Reserve(num_observations);
  for (std::size_t i = 0; i < num_observations; ++i) {
    Observation2d o;
    o.camera = static_cast<std::uint16_t>(i / kBlobsPerCameraFrame % kCameras);
    o.pixel_px = {u(rng), v(rng)};
    o.SetDiameterPx(d(rng));
    take.observations.Add(static_cast<int>(i / kBlobsPerFrame), o);
  }
  return take;
}

std::size_t TakeBytes(const Take& take) {
  std::size_t bytes = sizeof(Take) + take.observations.MemoryBytes();
  for (const std::string& s : take.cameras) bytes += sizeof(s) + s.capacity();
  for (const std::string& s : take.labels) bytes += sizeof(s) + s.capacity();
  return bytes + take.image_sizes.capacity() * sizeof(take.image_sizes[0]);
}

// Every field parsed as a number where it starts like one, skipped otherwise: the work of the numbers alone.
double StrtodLoop(const std::string& text) {
  double sum = 0;
  const char* p = text.c_str();
  const char* end = p + text.size();
  while (p < end) {
    char* next = nullptr;
    const double value = std::strtod(p, &next);
    if (next == p) {
      while (p < end && *p != ',' && *p != '\n') ++p;
    } else {
      sum += value;
      p = next;
    }
    ++p;
  }
  return sum;
}

double FromCharsLoop(const std::string& text) {
  double sum = 0;
  const char* p = text.data();
  const char* end = p + text.size();
  while (p < end) {
    double value = 0;
    const auto [next, ec] = std::from_chars(p, end, value);
    if (ec != std::errc()) {
      while (p < end && *p != ',' && *p != '\n') ++p;
    } else {
      sum += value;
      p = next;
    }
    ++p;
  }
  return sum;
}

bool SameObservations(const Take& a, const Take& b) {
  if (a.NumObservations() != b.NumObservations() || a.cameras != b.cameras || a.image_sizes != b.image_sizes)
    return false;
  for (int f = 0; f < a.num_frames; ++f) {
    if (a.observations.FrameBegin(f) != b.observations.FrameBegin(f)) return false;
  }
  for (std::size_t i = 0; i < a.observations.size(); ++i) {
    const Observation2d &x = a.observations[i], &y = b.observations[i];
    if (x.pixel_px != y.pixel_px || x.camera != y.camera || x.label != y.label || x.weight != y.weight ||
        x.DiameterPx() != y.DiameterPx())
      return false;
  }
  return true;
}

}  // namespace

std::vector<BenchFigure> RunCoreBench(const BenchOptions& options) {
  const bool quick = options.quick;
  const std::size_t n = quick ? 100'000 : 10'000'000;
  auto timed = [&](const std::function<void()>& run) {
    return quick ? BestTimeS(run, 1, 0) : BestTimeS(run, 2, 0);
  };
  std::vector<BenchFigure> figures;
  const std::string count = quick ? "100k" : "10M";

  Take take;
  const double build_s = timed([&] { take = LabTake(n); });
  const double bytes_per_observation = static_cast<double>(TakeBytes(take)) / n;
  {
    BenchFigure f{"take in memory (" + count + " obs, 40 cameras)",
                  build_s,
                  static_cast<double>(n),
                  "obs",
                  "",
                  0,
                  Format("%.2f bytes per observation held (sizeof(Observation2d) = %.0f, frame offsets "
                         "%.3f); goal <= 32",
                         bytes_per_observation, sizeof(Observation2d),
                         8.0 * (take.observations.NumIndexedFrames() + 1) / n)};
    f.values["bytes_per_observation"] = bytes_per_observation;
    figures.push_back(f);
  }

  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mocap_bench_core_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const double write_s = timed([&] { WriteTake(dir.string(), take); });
  const std::string text = ReadFileToString(dir / "obs.csv");
  const double file_bytes = static_cast<double>(text.size());

  // Limits: the same bytes copied, and parsed by plain loops.
  std::string copy(text.size(), '\0');
  const double memcpy_s = timed([&] { std::memcpy(copy.data(), text.data(), text.size()); });
  double checksum = 0;
  const double strtod_s = timed([&] { checksum = StrtodLoop(text); });
  const double from_chars_s = timed([&] { checksum += FromCharsLoop(text); });
  // Fresh memory costs a page fault per 4 KiB page on first touch; the reader fills fresh memory with the
  // text and the observations.
  const double first_touch_s = timed([&] {
    std::string fresh(text.size(), '\1');
    checksum += fresh[fresh.size() / 2];
  });
  std::size_t read_bytes = 0;
  const double file_read_s = timed([&] { read_bytes = ReadFileToString(dir / "obs.csv").size(); });
  copy = std::string();

  Take back;
  const double read_s = timed([&] { back = ReadTake(dir.string()); });
  std::filesystem::remove_all(dir);
  const bool same = SameObservations(take, back);
  const double read_bytes_per_observation = static_cast<double>(TakeBytes(back)) / n;

  figures.push_back({"obs.csv write (WriteTake)", write_s, static_cast<double>(n), "obs", "", 0,
                     Format("%.0f MB of text, %.3g B/s", file_bytes / 1e6, file_bytes / write_s)});
  {
    BenchFigure f{"obs.csv read (ReadTake)",
                  read_s,
                  static_cast<double>(n),
                  "obs",
                  "strtod loop",
                  strtod_s,
                  Format("%.3g B/s = %.1f%% of memcpy, %.2fx the from_chars loop", file_bytes / read_s,
                         100 * memcpy_s / read_s, from_chars_s / read_s) +
                      Format(", %.0f%% of it reading the file; ", 100 * file_read_s / read_s) +
                      "read back identical: " + (same ? "yes" : "NO") +
                      Format("; %.2f bytes per observation held", read_bytes_per_observation)};
    f.values["bytes_per_observation"] = read_bytes_per_observation;
    f.values["bytes_per_s"] = file_bytes / read_s;
    figures.push_back(f);
  }
  figures.push_back({"limit: memcpy of the obs.csv text", memcpy_s, file_bytes, "B", "", 0,
                     "memory bandwidth (read + write of the same bytes)"});
  figures.push_back({"limit: first touch of fresh memory", first_touch_s, file_bytes, "B", "", 0,
                     Format("page faults: %.1f us per 4 KiB page (a second touch costs a memset)",
                            1e6 * first_touch_s / (file_bytes / 4096))});
  figures.push_back({"limit: ReadFileToString of obs.csv", file_read_s, static_cast<double>(read_bytes), "B",
                     "", 0, "the reader's first step: the file into memory (page cache, fresh pages)"});
  figures.push_back(
      {"limit: strtod loop over the text", strtod_s, file_bytes, "B", "", 0,
       Format("%.3g obs/s; every number parsed, nothing checked (checksum %.3g)", n / strtod_s, checksum)});
  figures.push_back({"limit: std::from_chars loop over the text", from_chars_s, file_bytes, "B", "", 0,
                     Format("%.3g obs/s; the parser ReadTake uses, nothing checked", n / from_chars_s)});
  return figures;
}

}  // namespace mocap::bench
