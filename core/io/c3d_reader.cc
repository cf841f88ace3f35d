// The C3D reader (core/io/c3d.h): header, parameter section, data, in named steps.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/error.h"
#include "core/io/c3d.h"
#include "core/io/c3d_codec.h"
#include "core/io/file_util.h"

namespace mocap {

namespace {

using c3d::AllStrings;
using c3d::Codec;
using c3d::kBlockBytes;
using c3d::kKey;
using c3d::UnitToMetres;
using c3d::Upper;
using c3d::WordAsUnsigned;

// TRIAL:ACTUAL_START_FIELD / END_FIELD: two int16 words, low then high.
std::optional<long long> TrialField(const C3dParameterTree& tree, const std::string& name) {
  const std::vector<double> words = tree.Numbers("TRIAL", name);
  if (words.size() < 2) return std::nullopt;
  const auto low = WordAsUnsigned(words[0]), high = WordAsUnsigned(words[1]);
  if (!low || !high) return std::nullopt;
  return *low + 65536 * *high;
}

class C3dReader {
 public:
  C3dReader(const std::string& source, const std::string& bytes)
      : source_(source), data_(reinterpret_cast<const unsigned char*>(bytes.data())), size_(bytes.size()) {}

  C3dFile Read() {
    if (size_ == 0) Fail(0, "empty file (expected a C3D header of 512 bytes)");
    if (size_ < kBlockBytes)
      Fail(size_, "file ends inside the 512-byte header (" + std::to_string(size_) + " bytes)");
    if (data_[1] != kKey)
      Fail(1, "not a C3D file (header key " + std::to_string(data_[1]) + ", expected 80)");
    const int parameter_block = data_[0];
    if (parameter_block < 2) Fail(0, "bad parameter block number " + std::to_string(parameter_block));
    const std::size_t parameter_start = (parameter_block - 1) * kBlockBytes;
    parameter_start_ = parameter_start;
    Need(parameter_start, 4,
         "the parameter section header (header byte 1 points to block " + std::to_string(parameter_block) +
             ")");
    const int processor_byte = data_[parameter_start + 3];
    if (processor_byte < 84 || processor_byte > 86) {
      Fail(parameter_start + 3,
           "unknown processor type " + std::to_string(processor_byte) + " (expected 84-86)");
    }
    file_.processor = static_cast<C3dProcessor>(processor_byte);
    const Codec codec(file_.processor);
    codec_ = &codec;
    const std::size_t num_parameter_blocks = data_[parameter_start + 2];
    ReadParameters(parameter_start, num_parameter_blocks);
    ReadData();
    return std::move(file_);
  }

 private:
  [[noreturn]] void Fail(std::size_t byte, const std::string& message) const {
    throw Error(source_, "byte " + std::to_string(byte), message);
  }
  void Need(std::size_t offset, std::size_t count, const std::string& what) const {
    if (offset > size_ || count > size_ - offset) {
      Fail(std::min(offset, size_), "file ends at byte " + std::to_string(size_) + " while reading " + what);
    }
  }
  void Warn(const std::string& message) { file_.warnings.push_back(message); }
  // An unsigned 16-bit count parameter (POINT:USED, FRAMES, DATA_START, ANALOG:USED); std::nullopt when
  // absent, an error when it holds no such count (the value would drive allocations).
  std::optional<long long> UnsignedCount(const C3dParameterTree& tree, const std::string& group,
                                         const std::string& name) const {
    const auto v = tree.Number(group, name);
    if (!v) return std::nullopt;
    const auto n = WordAsUnsigned(*v);
    if (!n) {
      Fail(parameter_start_,
           group + ":" + name + " is " + std::to_string(*v) + " (expected a count of 0 to 65535)");
    }
    return n;
  }
  const unsigned char* At(std::size_t offset) const { return data_ + offset; }
  std::uint16_t HeaderWord(int word) const { return codec_->U16(At(2 * (word - 1))); }
  float HeaderFloat(int word) const { return codec_->F32(At(2 * (word - 1))); }

  void ReadParameters(std::size_t start, std::size_t num_blocks) {
    std::size_t section_end = start + num_blocks * kBlockBytes;
    if (num_blocks == 0 || section_end > size_) {
      Warn("the parameter section claims " + std::to_string(num_blocks) +
           " blocks; reading records up to the end");
      section_end = size_;
    }
    std::map<int, std::size_t> group_of_id;
    std::map<int, std::vector<C3dParameter>> pending;  // Parameters by group id, in file order.
    std::vector<int> group_ids;
    std::size_t pos = start + 4;
    bool past_section = false;
    while (pos + 2 <= size_) {
      const int name_length = static_cast<std::int8_t>(data_[pos]);
      const int group_id = static_cast<std::int8_t>(data_[pos + 1]);
      if (name_length == 0 || group_id == 0) break;
      const std::size_t length = std::abs(name_length);
      Need(pos + 2, length + 2, "a parameter record name");
      std::string name(reinterpret_cast<const char*>(At(pos + 2)), length);
      const std::size_t offset_field = pos + 2 + length;
      const int offset = codec_->I16(At(offset_field));
      std::size_t p = offset_field + 2;
      const auto read_description = [&]() {
        Need(p, 1, "the description length of '" + name + "'");
        const std::size_t n = data_[p];
        Need(p + 1, n, "the description of '" + name + "'");
        std::string description(reinterpret_cast<const char*>(At(p + 1)), n);
        p += 1 + n;
        return description;
      };
      if (group_id < 0) {
        C3dGroup group;
        group.name = name;
        group.locked = name_length < 0;
        group.description = read_description();
        if (group_of_id.count(-group_id)) {
          Warn("group id " + std::to_string(-group_id) + " defined twice ('" + name + "'); merged");
        } else {
          group_of_id[-group_id] = file_.parameters.groups.size();
          group_ids.push_back(-group_id);
          file_.parameters.groups.push_back(std::move(group));
        }
      } else {
        C3dParameter parameter;
        parameter.name = name;
        parameter.locked = name_length < 0;
        Need(p, 2, "the type of parameter '" + name + "'");
        const int type = static_cast<std::int8_t>(data_[p]);
        if (type != -1 && type != 1 && type != 2 && type != 4) {
          Fail(p, "parameter '" + name + "' has unknown type " + std::to_string(type));
        }
        parameter.type = static_cast<C3dParameterType>(type);
        const std::size_t num_dimensions = data_[p + 1];
        if (num_dimensions > 7) {
          Fail(p + 1,
               "parameter '" + name + "' has " + std::to_string(num_dimensions) + " dimensions (at most 7)");
        }
        Need(p + 2, num_dimensions, "the dimensions of parameter '" + name + "'");
        std::size_t count = 1;
        for (std::size_t d = 0; d < num_dimensions; ++d) {
          parameter.dimensions.push_back(data_[p + 2 + d]);
          count *= data_[p + 2 + d];
        }
        p += 2 + num_dimensions;
        const std::size_t element_bytes = std::abs(type);
        Need(p, count * element_bytes,
             "the data of parameter '" + name + "'");  // count <= 255^7: no overflow.
        if (parameter.type == C3dParameterType::kChar) {
          parameter.chars.assign(reinterpret_cast<const char*>(At(p)), count);
        } else {
          parameter.numbers.resize(count);
          for (std::size_t k = 0; k < count; ++k) {
            const unsigned char* b = At(p + k * element_bytes);
            parameter.numbers[k] = type == 1   ? double(b[0])
                                   : type == 2 ? double(codec_->I16(b))
                                               : double(codec_->F32(b));
          }
        }
        p += count * element_bytes;
        parameter.description = read_description();
        pending[group_id].push_back(std::move(parameter));
      }
      if (p > section_end) past_section = true;
      if (offset == 0) break;
      const std::size_t next = offset_field + offset;
      if (offset < 0 || next <= pos) Fail(offset_field, "parameter record '" + name + "' points backwards");
      pos = next;
    }
    if (past_section) Warn("parameter records run past the section's declared block count");
    for (auto& [id, parameters] : pending) {
      auto it = group_of_id.find(id);
      if (it == group_of_id.end()) {
        Warn("parameters of group id " + std::to_string(id) + " without a group record: kept as GROUP" +
             std::to_string(id));
        group_of_id[id] = file_.parameters.groups.size();
        file_.parameters.groups.push_back({"GROUP" + std::to_string(id), "", false, {}});
        it = group_of_id.find(id);
      }
      auto& list = file_.parameters.groups[it->second].parameters;
      for (C3dParameter& parameter : parameters) list.push_back(std::move(parameter));
    }
  }

  template <typename T>
  T FromParameterOrHeader(const std::optional<T>& parameter, T header, const std::string& what) {
    if (!parameter) return header;
    if (*parameter != header) {
      Warn(what + ": the parameter says " + std::to_string(*parameter) + ", the header " +
           std::to_string(header) + "; using the parameter");
    }
    return *parameter;
  }

  // The point section's layout: counts, scale, rate, where the data start, the frames claimed.
  struct PointLayout {
    long long num_points = 0;
    double scale = 0;  // POINT:SCALE: negative for float storage.
    double rate_hz = 0;
    std::size_t data_offset = 0;
    long long num_frames = 0;
  };
  struct AnalogLayout {
    long long values_per_frame = 0;  // Header word 3: channels x samples per frame.
    long long num_channels = 0;
    long long samples_per_frame = 0;
  };

  void ReadData() {
    PointLayout points = ReadPointLayout();
    const AnalogLayout analog = ReadAnalogLayout();
    const std::size_t value_bytes = file_.float_storage ? 4 : 2;
    const std::size_t frame_bytes = (points.num_points * 4 + analog.values_per_frame) * value_bytes;
    points.num_frames = FramesHeld(points, frame_bytes);
    std::vector<std::string> names = PointNames(points.num_points);
    bool units_known = true;
    file_.point_units = file_.parameters.String("POINT", "UNITS").value_or("");
    const double to_m = UnitToMetres(file_.point_units, &units_known);
    if (!units_known) Warn("unknown POINT:UNITS '" + file_.point_units + "'; taken as mm");
    file_.points = MarkerTrajectories(std::move(names), static_cast<int>(points.num_frames), points.rate_hz);
    SetUpAnalog(analog, points);
    DecodeFrames(points, analog, frame_bytes, to_m);
  }

  PointLayout ReadPointLayout() {
    const C3dParameterTree& tree = file_.parameters;
    PointLayout layout;
    layout.num_points =
        FromParameterOrHeader<long long>(UnsignedCount(tree, "POINT", "USED"), HeaderWord(2), "point count");
    const float header_scale = HeaderFloat(7);
    double scale = header_scale;
    if (const auto p = tree.Number("POINT", "SCALE")) {
      if (std::abs(*p - header_scale) > 1e-6 * std::abs(*p)) {
        Warn("point scale: the parameter says " + std::to_string(*p) + ", the header " +
             std::to_string(header_scale) + "; using the parameter");
      }
      scale = *p;
    }
    if (!std::isfinite(scale) || scale == 0) Fail(12, "bad point scale " + std::to_string(scale));
    layout.scale = scale;
    file_.point_scale = scale;
    file_.float_storage = scale < 0;
    double rate_hz = HeaderFloat(11);
    if (const auto p = tree.Number("POINT", "RATE")) {
      if (std::abs(*p - rate_hz) > 1e-6 * std::abs(*p)) {
        Warn("point rate: the parameter says " + std::to_string(*p) + " Hz, the header " +
             std::to_string(rate_hz) + " Hz; using the parameter");
      }
      rate_hz = *p;
    }
    if (!std::isfinite(rate_hz) || rate_hz <= 0) {
      Warn("no valid point rate (" + std::to_string(rate_hz) + "); set to 0");
      rate_hz = 0;
    }
    layout.rate_hz = rate_hz;
    const long long data_start = FromParameterOrHeader<long long>(UnsignedCount(tree, "POINT", "DATA_START"),
                                                                  HeaderWord(9), "data start");
    if (data_start < 2) Fail(16, "bad data start block " + std::to_string(data_start));
    layout.data_offset = (data_start - 1) * kBlockBytes;
    if (layout.data_offset > size_) {
      Fail(size_, "the data section starts at byte " + std::to_string(layout.data_offset) + " (block " +
                      std::to_string(data_start) + "), past the end of the file");
    }
    file_.first_frame = HeaderWord(4);
    const long long header_frames = std::max(0, int(HeaderWord(5)) - int(HeaderWord(4)) + 1);
    layout.num_frames = header_frames;
    if (const auto frames = UnsignedCount(tree, "POINT", "FRAMES")) {
      long long num_frames = *frames;
      const auto start = TrialField(tree, "ACTUAL_START_FIELD"), end = TrialField(tree, "ACTUAL_END_FIELD");
      if (start && end && *end - *start + 1 > num_frames) num_frames = *end - *start + 1;
      if (num_frames != header_frames && num_frames < 65535) {
        Warn("frame count: the parameters say " + std::to_string(num_frames) + ", the header " +
             std::to_string(header_frames) + "; using the parameters");
      }
      layout.num_frames = num_frames;
    }
    return layout;
  }

  AnalogLayout ReadAnalogLayout() {
    AnalogLayout layout;
    layout.values_per_frame = HeaderWord(3);
    layout.num_channels = layout.values_per_frame;
    if (const auto used = UnsignedCount(file_.parameters, "ANALOG", "USED")) {
      layout.num_channels = *used;
    } else if (layout.values_per_frame > 0) {
      Warn("no ANALOG:USED; taking each of the " + std::to_string(layout.values_per_frame) +
           " analog values per frame as a channel");
    }
    if (layout.num_channels > 0) {
      layout.samples_per_frame = layout.values_per_frame / layout.num_channels;
      if (layout.values_per_frame % layout.num_channels != 0) {
        Warn("header word 3 (" + std::to_string(layout.values_per_frame) +
             " analog values per frame) is not a multiple of ANALOG:USED (" +
             std::to_string(layout.num_channels) + ")");
      }
    } else if (layout.values_per_frame > 0) {
      Warn("analog values in the data but ANALOG:USED is 0: skipped");
    }
    if (layout.samples_per_frame == 0) layout.num_channels = 0;
    return layout;
  }

  // The frames the file holds (at most the frames claimed): nothing is allocated for frames it does not hold.
  long long FramesHeld(const PointLayout& points, std::size_t frame_bytes) {
    if (frame_bytes == 0) {
      if (points.num_frames > 0) Warn("no points and no analog data: no frames read");
      return 0;
    }
    const long long stored = static_cast<long long>((size_ - points.data_offset) / frame_bytes);
    if (stored >= points.num_frames) return points.num_frames;
    Warn("the file claims " + std::to_string(points.num_frames) + " frames but holds " +
         std::to_string(stored) + " complete frames; reading " + std::to_string(stored));
    return stored;
  }

  // POINT:LABELS, P<n> for points without a name, repeated names made unique.
  std::vector<std::string> PointNames(long long num_points) {
    std::vector<std::string> labels = AllStrings(file_.parameters, "POINT", "LABELS");
    if (static_cast<long long>(labels.size()) < num_points) {
      if (!labels.empty() || num_points > 0) {
        Warn("POINT:LABELS has " + std::to_string(labels.size()) + " names for " +
             std::to_string(num_points) + " points; the others are named P<n>");
      }
    }
    labels.resize(num_points);
    std::set<std::string> used_names;
    for (long long i = 0; i < num_points; ++i) {
      std::string& name = labels[i];
      if (name.empty()) name = "P" + std::to_string(i + 1);
      if (!used_names.insert(name).second) {
        const std::string original = name;
        for (int k = 2; !used_names.insert(name = original + "_" + std::to_string(k)).second; ++k) {
        }
        Warn("point name '" + original + "' used twice; renamed '" + name + "'");
      }
    }
    return labels;
  }

  // Channel names, units, rate and conversion; the values sized for the frames held.
  void SetUpAnalog(const AnalogLayout& layout, const PointLayout& points) {
    const C3dParameterTree& tree = file_.parameters;
    const long long num_channels = layout.num_channels;
    C3dAnalog& analog = file_.analog;
    analog.samples_per_frame = static_cast<int>(layout.samples_per_frame);
    analog.names = AllStrings(tree, "ANALOG", "LABELS");
    analog.names.resize(num_channels);
    for (long long c = 0; c < num_channels; ++c) {
      if (analog.names[c].empty()) analog.names[c] = "A" + std::to_string(c + 1);
    }
    analog.units = AllStrings(tree, "ANALOG", "UNITS");
    analog.units.resize(num_channels);
    analog.rate_hz = tree.Number("ANALOG", "RATE").value_or(points.rate_hz * layout.samples_per_frame);
    analog.general_scale = tree.Number("ANALOG", "GEN_SCALE").value_or(1);
    analog.scale = tree.Numbers("ANALOG", "SCALE");
    analog.offset = tree.Numbers("ANALOG", "OFFSET");
    if (num_channels > 0 && (static_cast<long long>(analog.scale.size()) < num_channels ||
                             static_cast<long long>(analog.offset.size()) < num_channels)) {
      Warn("ANALOG:SCALE or ANALOG:OFFSET has fewer entries than channels; missing ones are 1 and 0");
    }
    analog.scale.resize(num_channels, 1.0);
    analog.offset.resize(num_channels, 0.0);
    analog.values.setZero(points.num_frames * layout.samples_per_frame, num_channels);
  }

  // Per frame: each point's three coordinates and its residual word, then the analog samples.
  void DecodeFrames(const PointLayout& points, const AnalogLayout& layout, std::size_t frame_bytes,
                    double to_m) {
    C3dAnalog& analog = file_.analog;
    const bool analog_unsigned =
        Upper(file_.parameters.String("ANALOG", "FORMAT").value_or("")) == "UNSIGNED";
    const std::size_t value_bytes = file_.float_storage ? 4 : 2;
    const double abs_scale = std::abs(points.scale);
    const float float_scale = static_cast<float>(points.scale);
    long long num_non_finite = 0;
    for (long long f = 0; f < points.num_frames; ++f) {
      std::size_t pos = points.data_offset + f * frame_bytes;
      for (long long i = 0; i < points.num_points; ++i, pos += 4 * value_bytes) {
        Eigen::Vector3d xyz;
        long long word;
        if (file_.float_storage) {
          for (int k = 0; k < 3; ++k) xyz[k] = codec_->F32(At(pos + 4 * k));
          const float w = codec_->F32(At(pos + 12));
          // Clamped as a float: converting a float beyond long long's range is undefined.
          word = (w >= 0 && std::isfinite(w)) ? static_cast<long long>(std::min(w, 32767.0f)) : -1;
        } else {
          // In float arithmetic, the value a float file of the same data holds: integer and float versions
          // agree. (count and scale are exact floats, so the float product is the correctly rounded exact
          // product.)
          for (int k = 0; k < 3; ++k) xyz[k] = static_cast<float>(codec_->I16(At(pos + 2 * k))) * float_scale;
          word = codec_->I16(At(pos + 6));
        }
        if (word < 0) continue;
        if (!xyz.allFinite()) {
          ++num_non_finite;
          continue;
        }
        MarkerSample sample;
        sample.position_in_world = xyz * to_m;
        sample.residual_m = (word & 0xff) * abs_scale * to_m;
        sample.cameras = CameraSet::FromMask((word >> 8) & 0x7f);
        sample.filled = (word & 0xff) == 0;
        file_.points.Set(static_cast<int>(f), static_cast<int>(i), sample);
      }
      for (long long s = 0; s < layout.samples_per_frame; ++s) {
        for (long long c = 0; c < layout.num_channels; ++c, pos += value_bytes) {
          double raw;
          if (file_.float_storage) {
            raw = codec_->F32(At(pos));
          } else {
            raw = analog_unsigned ? double(codec_->U16(At(pos))) : double(codec_->I16(At(pos)));
          }
          analog.values(f * layout.samples_per_frame + s, c) =
              (raw - analog.offset[c]) * analog.general_scale * analog.scale[c];
        }
      }
    }
    if (num_non_finite > 0) {
      Warn(std::to_string(num_non_finite) + " point samples with non-finite coordinates: taken as missing");
    }
  }

  const std::string& source_;
  const unsigned char* data_;
  std::size_t size_;
  const Codec* codec_ = nullptr;
  std::size_t parameter_start_ = 0;  // Byte offset of the parameter section (where count errors point).
  C3dFile file_;
};

}  // namespace

C3dFile ParseC3d(const std::string& source_name, const std::string& bytes) {
  return C3dReader(source_name, bytes).Read();
}

C3dFile ReadC3d(const std::string& path) { return ParseC3d(path, ReadFileToString(path)); }

}  // namespace mocap
