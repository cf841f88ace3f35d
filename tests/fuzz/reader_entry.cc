#include "tests/fuzz/reader_entry.h"

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "calib/qualisys_import.h"
#include "calib/toml_calibration.h"
#include "core/error.h"
#include "core/io/asf_amc.h"
#include "core/io/bvh.h"
#include "core/io/c3d.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/markers_csv.h"
#include "core/io/model_json.h"
#include "core/io/motion_csv.h"
#include "core/io/openpose_json.h"
#include "core/io/osim.h"
#include "core/io/rig_json.h"
#include "core/io/take_io.h"
#include "core/io/trc.h"
#include "reconstruct/blob_detection.h"
#include "reconstruct/grey_image.h"
#include "sim/scenario.h"
#include "similarity/motion_template_file.h"
#include "similarity/retrieval_index.h"

namespace mocap::fuzz {
namespace {

namespace fs = std::filesystem;

// Plain writes (no fsync, no rename): the scratch folder is private to the process and rewritten per input.
void WriteScratchFile(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write scratch file " + path.string());
}

// The input's parts between NUL bytes; at least `min_parts` (missing ones empty).
std::vector<std::string_view> SplitAtNul(std::string_view bytes, std::size_t min_parts) {
  std::vector<std::string_view> parts;
  std::size_t begin = 0;
  while (true) {
    const std::size_t nul = bytes.find('\0', begin);
    if (nul == std::string_view::npos) {
      parts.push_back(bytes.substr(begin));
      break;
    }
    parts.push_back(bytes.substr(begin, nul - begin));
    begin = nul + 1;
  }
  while (parts.size() < min_parts) parts.emplace_back();
  return parts;
}

// A sub-folder of the scratch folder, emptied: readers that list a folder see this input's files only.
fs::path FreshFolder(const fs::path& scratch_dir, const char* name) {
  const fs::path dir = scratch_dir / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The joints the angles.csv entry reads against (the seeds use them).
const std::vector<std::string>& FuzzJointNames() {
  static const std::vector<std::string> names = {"pelvis", "lumbar", "thorax"};
  return names;
}

void ReadOneFile(std::string_view bytes, const fs::path& scratch_dir, const char* file_name, auto&& reader) {
  const fs::path path = scratch_dir / file_name;
  WriteScratchFile(path, bytes);
  reader(path.string());
}

const ReaderEntry kEntries[] = {
    {"c3d", "ReadC3d(in.c3d)", 8192,
     [](std::string_view b, const fs::path& d) {
       ReadOneFile(b, d, "in.c3d", [](const auto& p) { ReadC3d(p); });
     }},
    {"trc", "ReadTrc(in.trc)", 16384,
     [](std::string_view b, const fs::path& d) {
       ReadOneFile(b, d, "in.trc", [](const auto& p) { ReadTrc(p); });
     }},
    {"bvh", "ReadBvh(in.bvh)", 32768,
     [](std::string_view b, const fs::path& d) {
       ReadOneFile(b, d, "in.bvh", [](const auto& p) { ReadBvh(p); });
     }},
    {"asf", "ReadAsf(in.asf)", 16384,
     [](std::string_view b, const fs::path& d) {
       ReadOneFile(b, d, "in.asf", [](const auto& p) { ReadAsf(p); });
     }},
    {"amc", "ReadAsfAmc(in.asf NUL in.amc)", 32768,
     [](std::string_view b, const fs::path& d) {
       const auto parts = SplitAtNul(b, 2);
       WriteScratchFile(d / "in.asf", parts[0]);
       WriteScratchFile(d / "in.amc", parts[1]);
       ReadAsfAmc((d / "in.asf").string(), (d / "in.amc").string());
     }},
    {"rig_json", "ReadRigJson(rig.json)", 8192,
     [](std::string_view b, const fs::path& d) {
       ReadOneFile(b, d, "rig.json", [](const auto& p) { ReadRigJson(p); });
     }},
    {"model_json", "ReadModelJson(model.json)", 16384,
     [](std::string_view b, const fs::path& d) {
       ReadOneFile(b, d, "model.json", [](const auto& p) { ReadModelJson(p); });
     }},
    {"scenario_json", "LoadScenario(scenario.json)", 8192,
     [](std::string_view b, const fs::path& d) {
       ReadOneFile(b, d, "scenario.json", [](const auto& p) { sim::LoadScenario(p); });
     }},
    {"take", "ReadTake(take.json NUL obs.csv)", 16384,
     [](std::string_view b, const fs::path& d) {
       const auto parts = SplitAtNul(b, 2);
       const fs::path dir = FreshFolder(d, "take");
       WriteScratchFile(dir / "take.json", parts[0]);
       WriteScratchFile(dir / "obs.csv", parts[1]);
       ReadTake(dir.string());
     }},
    {"markers_csv", "ReadMarkersCsv(markers.csv, 100 Hz)", 16384,
     [](std::string_view b, const fs::path& d) {
       ReadOneFile(b, d, "markers.csv", [](const auto& p) { ReadMarkersCsv(p, 100.0); });
     }},
    {"angles_csv", "ReadMotionCsv(angles.csv NUL root.csv, joints pelvis lumbar thorax, 120 Hz)", 16384,
     [](std::string_view b, const fs::path& d) {
       const auto parts = SplitAtNul(b, 2);
       WriteScratchFile(d / "angles.csv", parts[0]);
       WriteScratchFile(d / "root.csv", parts[1]);
       ReadMotionCsv((d / "angles.csv").string(), (d / "root.csv").string(), FuzzJointNames(), 120.0);
     }},
    {"qualisys", "ReadQualisysCalibration(calib.qca.txt)", 16384,
     [](std::string_view b, const fs::path& d) {
       ReadOneFile(b, d, "calib.qca.txt", [](const auto& p) { ReadQualisysCalibration(p); });
     }},
    {"toml", "ReadTomlCalibration(calib.toml)", 8192,
     [](std::string_view b, const fs::path& d) {
       ReadOneFile(b, d, "calib.toml", [](const auto& p) { ReadTomlCalibration(p); });
     }},
    {"openpose", "ReadOpenPoseTake(one camera, one frame file per NUL-separated part)", 16384,
     [](std::string_view b, const fs::path& d) {
       const auto parts = SplitAtNul(b, 1);
       const fs::path dir = FreshFolder(d, "openpose");
       for (std::size_t i = 0; i < parts.size(); ++i) {
         WriteScratchFile(dir / ("cam01." + std::to_string(1000 + i) + ".json"), parts[i]);
       }
       ReadOpenPoseTake({OpenPoseCamera{"cam01", dir.string()}});
     }},
    {"osim", "ReadOsimModel(model.osim)", 65536,
     [](std::string_view b, const fs::path& d) {
       ReadOneFile(b, d, "model.osim", [](const auto& p) { ReadOsimModel(p); });
     }},
    {"index_bin", "DecodeRetrievalIndex(index.bin)", 65536,
     [](std::string_view b, const fs::path& d) {
       ReadOneFile(b, d, "index.bin", [](const auto& p) { DecodeRetrievalIndex(ReadFileToString(p), p); });
     }},
    {"template_json", "MotionTemplateFromJson(template.json)", 65536,
     [](std::string_view b, const fs::path& d) {
       ReadOneFile(b, d, "template.json", [](const auto& p) { MotionTemplateFromJson(ReadJsonFile(p), p); });
     }},
    {"png_blobs", "ReadGreyImagePng(image.png), then DetectBlobs with default options", 16384,
     [](std::string_view b, const fs::path& d) {
       ReadOneFile(b, d, "image.png",
                   [](const auto& p) { DetectBlobs(ReadGreyImagePng(p), BlobDetectionOptions{}); });
     }},
};

}  // namespace

std::span<const ReaderEntry> ReaderEntries() { return kEntries; }

const ReaderEntry& FindReaderEntry(std::string_view name) {
  std::string names;
  for (const ReaderEntry& entry : kEntries) {
    if (name == entry.name) return entry;
    names += std::string(names.empty() ? "" : ", ") + entry.name;
  }
  throw std::invalid_argument("unknown reader entry '" + std::string(name) + "' (known: " + names + ")");
}

const std::filesystem::path& ScratchDir() {
  static const fs::path dir = [] {
    const fs::path base = fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    fs::path path = base / ("mocap-fuzz-" + std::to_string(getpid()));
    fs::create_directories(path);
    return path;
  }();
  static const bool registered = [] {
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    });
    return true;
  }();
  (void)registered;
  return dir;
}

bool ReadAcceptsOrRejects(const ReaderEntry& entry, std::string_view bytes) {
  try {
    entry.read(bytes, ScratchDir());
    return true;
  } catch (const Error&) {
    return false;
  }
}

}  // namespace mocap::fuzz
