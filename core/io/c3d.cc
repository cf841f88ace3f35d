#include "core/io/c3d.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>

#include "core/error.h"
#include "core/io/file_util.h"

namespace mocap {

namespace {

constexpr std::size_t kBlockBytes = 512;
constexpr int kKey = 0x50;

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// Number coding of one processor type.
class Codec {
 public:
  explicit Codec(C3dProcessor processor) : processor_(processor) {}

  std::uint16_t U16(const unsigned char* b) const {
    return processor_ == C3dProcessor::kMips ? static_cast<std::uint16_t>(b[0] << 8 | b[1])
                                             : static_cast<std::uint16_t>(b[1] << 8 | b[0]);
  }
  std::int16_t I16(const unsigned char* b) const { return static_cast<std::int16_t>(U16(b)); }
  float F32(const unsigned char* b) const {
    std::uint32_t bits = 0;
    switch (processor_) {
      case C3dProcessor::kIntel:
        bits = std::uint32_t(b[3]) << 24 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[1]) << 8 | b[0];
        return std::bit_cast<float>(bits);
      case C3dProcessor::kMips:
        bits = std::uint32_t(b[0]) << 24 | std::uint32_t(b[1]) << 16 | std::uint32_t(b[2]) << 8 | b[3];
        return std::bit_cast<float>(bits);
      case C3dProcessor::kDec:
        // VAX F: 16-bit little-endian words, the word with sign and exponent first; exponent bias 128 with
        // the fraction read as 0.1f, i.e. the IEEE value of the same bits divided by 4. Exponent 0 is zero.
        bits = std::uint32_t(b[1]) << 24 | std::uint32_t(b[0]) << 16 | std::uint32_t(b[3]) << 8 | b[2];
        if (((bits >> 23) & 0xff) == 0) return 0.0f;
        return static_cast<float>(static_cast<double>(std::bit_cast<float>(bits)) / 4.0);
    }
    return 0;
  }

  void PutU16(std::string& out, std::uint16_t v) const {
    if (processor_ == C3dProcessor::kMips) {
      out.push_back(static_cast<char>(v >> 8));
      out.push_back(static_cast<char>(v & 0xff));
    } else {
      out.push_back(static_cast<char>(v & 0xff));
      out.push_back(static_cast<char>(v >> 8));
    }
  }
  void PutI16(std::string& out, int v) const {
    PutU16(out, static_cast<std::uint16_t>(static_cast<std::int16_t>(v)));
  }
  void PutF32(std::string& out, float v) const {
    std::uint32_t bits = std::bit_cast<std::uint32_t>(v);
    if (processor_ == C3dProcessor::kDec) {
      // Values too small for VAX F (exponent below its range) become 0; zero is all zero bits.
      const float scaled = v * 4.0f;
      bits = std::bit_cast<std::uint32_t>(scaled);
      if (v == 0.0f || ((bits >> 23) & 0xff) == 0 || !std::isfinite(scaled)) bits = 0;
      out.push_back(static_cast<char>((bits >> 16) & 0xff));
      out.push_back(static_cast<char>(bits >> 24));
      out.push_back(static_cast<char>(bits & 0xff));
      out.push_back(static_cast<char>((bits >> 8) & 0xff));
      return;
    }
    if (processor_ == C3dProcessor::kMips) {
      for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((bits >> shift) & 0xff));
    } else {
      for (int shift = 0; shift <= 24; shift += 8) out.push_back(static_cast<char>((bits >> shift) & 0xff));
    }
  }

 private:
  C3dProcessor processor_;
};

double UnitToMetres(const std::string& units, bool* known) {
  std::string u;
  for (char c : units) {
    if (!std::isspace(static_cast<unsigned char>(c)))
      u += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  *known = true;
  if (u == "mm") return 1e-3;
  if (u == "cm") return 1e-2;
  if (u == "m") return 1;
  *known = false;
  return 1e-3;
}

// Names of LABELS, LABELS2, LABELS3, ... of a group, concatenated.
std::vector<std::string> AllStrings(const C3dParameterTree& tree, const std::string& group,
                                    const std::string& name) {
  std::vector<std::string> out = tree.Strings(group, name);
  for (int k = 2; tree.Find(group, name + std::to_string(k)); ++k) {
    const auto more = tree.Strings(group, name + std::to_string(k));
    out.insert(out.end(), more.begin(), more.end());
  }
  return out;
}

// A 16-bit word as unsigned (int16 parameters hold counts up to 65535 as negative numbers); std::nullopt
// for anything a 16-bit word cannot hold (a float parameter with a fraction, NaN or a huge value).
std::optional<long long> WordAsUnsigned(double w) {
  if (!std::isfinite(w) || w != std::floor(w) || w < -32768 || w > 65535) return std::nullopt;
  const long long n = static_cast<long long>(w);
  return n < 0 ? n + 65536 : n;
}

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

  void ReadData() {
    const C3dParameterTree& tree = file_.parameters;
    const long long num_points =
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
    const long long data_start = FromParameterOrHeader<long long>(UnsignedCount(tree, "POINT", "DATA_START"),
                                                                  HeaderWord(9), "data start");
    if (data_start < 2) Fail(16, "bad data start block " + std::to_string(data_start));
    const std::size_t data_offset = (data_start - 1) * kBlockBytes;
    if (data_offset > size_) {
      Fail(size_, "the data section starts at byte " + std::to_string(data_offset) + " (block " +
                      std::to_string(data_start) + "), past the end of the file");
    }
    file_.first_frame = HeaderWord(4);
    const long long header_frames = std::max(0, int(HeaderWord(5)) - int(HeaderWord(4)) + 1);
    long long num_frames = header_frames;
    if (const auto frames = UnsignedCount(tree, "POINT", "FRAMES")) {
      num_frames = *frames;
      const auto start = TrialField(tree, "ACTUAL_START_FIELD"), end = TrialField(tree, "ACTUAL_END_FIELD");
      if (start && end && *end - *start + 1 > num_frames) num_frames = *end - *start + 1;
      if (num_frames != header_frames && num_frames < 65535) {
        Warn("frame count: the parameters say " + std::to_string(num_frames) + ", the header " +
             std::to_string(header_frames) + "; using the parameters");
      }
    }
    // Analog values per frame: header word 3 (all channels x samples per frame).
    const long long analog_per_frame = HeaderWord(3);
    long long num_channels = analog_per_frame;
    if (const auto used = UnsignedCount(tree, "ANALOG", "USED")) {
      num_channels = *used;
    } else if (analog_per_frame > 0) {
      Warn("no ANALOG:USED; taking each of the " + std::to_string(analog_per_frame) +
           " analog values per frame "
           "as a channel");
    }
    long long samples_per_frame = 0;
    if (num_channels > 0) {
      samples_per_frame = analog_per_frame / num_channels;
      if (analog_per_frame % num_channels != 0) {
        Warn("header word 3 (" + std::to_string(analog_per_frame) +
             " analog values per frame) is not a multiple of "
             "ANALOG:USED (" +
             std::to_string(num_channels) + ")");
      }
    } else if (analog_per_frame > 0) {
      Warn("analog values in the data but ANALOG:USED is 0: skipped");
    }
    if (samples_per_frame == 0) num_channels = 0;

    // The frames the file holds; nothing is allocated for frames it does not hold.
    const std::size_t value_bytes = file_.float_storage ? 4 : 2;
    const std::size_t frame_bytes = (num_points * 4 + analog_per_frame) * value_bytes;
    if (frame_bytes > 0) {
      const long long stored = static_cast<long long>((size_ - data_offset) / frame_bytes);
      if (stored < num_frames) {
        Warn("the file claims " + std::to_string(num_frames) + " frames but holds " + std::to_string(stored) +
             " complete frames; reading " + std::to_string(stored));
        num_frames = stored;
      }
    } else if (num_frames > 0) {
      num_frames = 0;
      Warn("no points and no analog data: no frames read");
    }

    // Names.
    std::vector<std::string> labels = AllStrings(tree, "POINT", "LABELS");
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
    bool units_known = true;
    file_.point_units = tree.String("POINT", "UNITS").value_or("");
    const double to_m = UnitToMetres(file_.point_units, &units_known);
    if (!units_known) Warn("unknown POINT:UNITS '" + file_.point_units + "'; taken as mm");

    file_.points = MarkerTrajectories(labels, static_cast<int>(num_frames), rate_hz);
    C3dAnalog& analog = file_.analog;
    analog.samples_per_frame = static_cast<int>(samples_per_frame);
    analog.names = AllStrings(tree, "ANALOG", "LABELS");
    analog.names.resize(num_channels);
    for (long long c = 0; c < num_channels; ++c) {
      if (analog.names[c].empty()) analog.names[c] = "A" + std::to_string(c + 1);
    }
    analog.units = AllStrings(tree, "ANALOG", "UNITS");
    analog.units.resize(num_channels);
    analog.rate_hz = tree.Number("ANALOG", "RATE").value_or(rate_hz * samples_per_frame);
    analog.general_scale = tree.Number("ANALOG", "GEN_SCALE").value_or(1);
    analog.scale = tree.Numbers("ANALOG", "SCALE");
    analog.offset = tree.Numbers("ANALOG", "OFFSET");
    if (num_channels > 0 && (static_cast<long long>(analog.scale.size()) < num_channels ||
                             static_cast<long long>(analog.offset.size()) < num_channels)) {
      Warn("ANALOG:SCALE or ANALOG:OFFSET has fewer entries than channels; missing ones are 1 and 0");
    }
    analog.scale.resize(num_channels, 1.0);
    analog.offset.resize(num_channels, 0.0);
    const bool analog_unsigned = Upper(tree.String("ANALOG", "FORMAT").value_or("")) == "UNSIGNED";
    analog.values.setZero(num_frames * samples_per_frame, num_channels);

    const double abs_scale = std::abs(scale);
    const float float_scale = static_cast<float>(scale);
    long long num_non_finite = 0;
    for (long long f = 0; f < num_frames; ++f) {
      std::size_t pos = data_offset + f * frame_bytes;
      for (long long i = 0; i < num_points; ++i, pos += 4 * value_bytes) {
        Eigen::Vector3d xyz;
        long long word;
        if (file_.float_storage) {
          for (int k = 0; k < 3; ++k) xyz[k] = codec_->F32(At(pos + 4 * k));
          const float w = codec_->F32(At(pos + 12));
          word = (w >= 0 && std::isfinite(w)) ? std::min<long long>(static_cast<long long>(w), 32767) : -1;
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
        file_.points.Set(static_cast<int>(f), static_cast<int>(i), sample);
      }
      for (long long s = 0; s < samples_per_frame; ++s) {
        for (long long c = 0; c < num_channels; ++c, pos += value_bytes) {
          double raw;
          if (file_.float_storage) {
            raw = codec_->F32(At(pos));
          } else {
            raw = analog_unsigned ? double(codec_->U16(At(pos))) : double(codec_->I16(At(pos)));
          }
          analog.values(f * samples_per_frame + s, c) =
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

// ---- Writing ----

std::uint16_t AsUnsignedWord(long long v) { return static_cast<std::uint16_t>(v & 0xffff); }
int AsInt16Value(long long v) { return static_cast<std::int16_t>(AsUnsignedWord(v)); }

// Sets a scalar numeric parameter unless the tree already holds the same value (then the original is kept).
void SetNumber(C3dParameterTree& tree, const std::string& group, const std::string& name,
               C3dParameterType type, double value) {
  if (const C3dParameter* p = tree.Find(group, name)) {
    if (p->type == type && p->numbers.size() == 1 && p->numbers[0] == value) return;
  }
  tree.Set(group, type == C3dParameterType::kFloat
                      ? C3dParameter::FloatScalar(name, value)
                      : C3dParameter::Int16Scalar(name, static_cast<int>(value)));
}

void SetNumbers(C3dParameterTree& tree, const std::string& group, const std::string& name,
                C3dParameterType type, const std::vector<double>& values) {
  if (const C3dParameter* p = tree.Find(group, name)) {
    if (p->type == type && p->numbers.size() >= values.size() &&
        std::equal(values.begin(), values.end(), p->numbers.begin())) {
      return;
    }
  }
  if (type == C3dParameterType::kFloat) {
    tree.Set(group, C3dParameter::Float(name, values));
  } else {
    tree.Set(group, C3dParameter::Int16(name, std::vector<int>(values.begin(), values.end())));
  }
}

// LABELS (+ LABELS2, ...) unless the tree's lists already start with these names.
// Returns true when it replaced the list.
bool SetStringList(C3dParameterTree& tree, const std::string& group, const std::string& name,
                   const std::vector<std::string>& values, int min_length, bool prefix_is_enough) {
  const std::vector<std::string> existing = AllStrings(tree, group, name);
  if (existing.size() >= values.size() && (prefix_is_enough || existing.size() == values.size()) &&
      std::equal(values.begin(), values.end(), existing.begin()) &&
      (!values.empty() || tree.Find(group, name))) {
    return false;
  }
  tree.Remove(group, name);
  for (int k = 2; tree.Find(group, name + std::to_string(k)); ++k)
    tree.Remove(group, name + std::to_string(k));
  for (std::size_t start = 0, k = 1; start < values.size() || k == 1; start += 255, ++k) {
    const std::vector<std::string> chunk(values.begin() + std::min(start, values.size()),
                                         values.begin() + std::min(start + 255, values.size()));
    tree.Set(group, C3dParameter::Strings(k == 1 ? name : name + std::to_string(k), chunk, min_length));
    if (start + 255 >= values.size()) break;
  }
  return true;
}

std::string SerialiseParameters(const C3dParameterTree& tree, const Codec& codec, C3dProcessor processor,
                                int* num_blocks) {
  std::string records;
  struct Pending {
    std::size_t offset_field;
  };
  std::vector<std::size_t> offset_fields;
  std::vector<std::size_t> record_starts;
  const auto put_name = [&](const std::string& name, bool locked, int id) {
    MOCAP_CHECK(!name.empty() && name.size() <= 127, "C3D name '" << name << "' must have 1-127 characters");
    record_starts.push_back(records.size());
    const int length = static_cast<int>(name.size());
    records.push_back(static_cast<char>(locked ? -length : length));
    records.push_back(static_cast<char>(id));
    records += name;
    offset_fields.push_back(records.size());
    records += "  ";  // Offset to the next record, filled below.
  };
  const auto put_description = [&](const std::string& description) {
    const std::string d = description.substr(0, 255);
    records.push_back(static_cast<char>(d.size()));
    records += d;
  };
  for (std::size_t g = 0; g < tree.groups.size(); ++g) {
    const C3dGroup& group = tree.groups[g];
    MOCAP_CHECK(tree.groups.size() <= 127, "C3D files hold at most 127 groups");
    const int id = static_cast<int>(g) + 1;
    put_name(group.name, group.locked, -id);
    put_description(group.description);
    for (const C3dParameter& p : group.parameters) {
      put_name(p.name, p.locked, id);
      records.push_back(static_cast<char>(static_cast<int>(p.type)));
      MOCAP_CHECK(p.dimensions.size() <= 7, "C3D parameter '" << p.name << "' has more than 7 dimensions");
      records.push_back(static_cast<char>(p.dimensions.size()));
      for (int d : p.dimensions) {
        MOCAP_CHECK(d >= 0 && d <= 255, "C3D parameter '" << p.name << "' has a dimension outside 0-255");
        records.push_back(static_cast<char>(d));
      }
      const std::size_t count = p.NumElements();
      if (p.type == C3dParameterType::kChar) {
        MOCAP_CHECK(p.chars.size() == count, "C3D parameter '" << p.name << "' holds " << p.chars.size()
                                                               << " characters for dimensions of " << count);
        records += p.chars;
      } else {
        MOCAP_CHECK(p.numbers.size() == count, "C3D parameter '" << p.name << "' holds " << p.numbers.size()
                                                                 << " values for dimensions of " << count);
        for (double v : p.numbers) {
          if (p.type == C3dParameterType::kByte) {
            records.push_back(static_cast<char>(static_cast<int>(v) & 0xff));
          } else if (p.type == C3dParameterType::kInt16) {
            codec.PutI16(records, static_cast<int>(v));
          } else {
            codec.PutF32(records, static_cast<float>(v));
          }
        }
      }
      put_description(p.description);
    }
  }
  // Offsets: from each offset field to the next record's start; the last record says 0 (end of the list).
  for (std::size_t r = 0; r < offset_fields.size(); ++r) {
    long long offset = 0;
    if (r + 1 < offset_fields.size())
      offset = static_cast<long long>(record_starts[r + 1] - offset_fields[r]);
    MOCAP_CHECK(offset <= 32767, "C3D parameter record too large");
    std::string word;
    codec.PutI16(word, static_cast<int>(offset));
    records[offset_fields[r]] = word[0];
    records[offset_fields[r] + 1] = word[1];
  }
  std::string section;
  const std::size_t total =
      4 + records.size() + 2;  // Two zero bytes end the list for readers that look for them.
  *num_blocks = static_cast<int>((total + kBlockBytes - 1) / kBlockBytes);
  MOCAP_CHECK(*num_blocks <= 255, "C3D parameter section over 255 blocks");
  section.push_back(1);
  section.push_back(static_cast<char>(kKey));
  section.push_back(static_cast<char>(*num_blocks));
  section.push_back(static_cast<char>(static_cast<int>(processor)));
  section += records;
  section.resize(*num_blocks * kBlockBytes, '\0');
  return section;
}

}  // namespace

const char* C3dProcessorName(C3dProcessor processor) {
  switch (processor) {
    case C3dProcessor::kIntel:
      return "Intel";
    case C3dProcessor::kDec:
      return "DEC";
    case C3dProcessor::kMips:
      return "SGI/MIPS";
  }
  return "?";
}

C3dFile ParseC3d(const std::string& source_name, const std::string& bytes) {
  return C3dReader(source_name, bytes).Read();
}

C3dFile ReadC3d(const std::string& path) { return ParseC3d(path, ReadFileToString(path)); }

void C3dWriteOptions::Check() const {
  MOCAP_CHECK(std::isfinite(scale) && scale >= 0, "C3dWriteOptions::scale must be 0 (automatic) or positive");
  MOCAP_CHECK(processor == C3dProcessor::kIntel || processor == C3dProcessor::kDec ||
                  processor == C3dProcessor::kMips,
              "C3dWriteOptions::processor is not a C3D processor type");
}

std::string FormatC3d(const C3dFile& file, const C3dWriteOptions& options) {
  options.Check();
  const Codec codec(options.processor);
  const MarkerTrajectories& points = file.points;
  const int num_points = points.NumMarkers();
  const long long num_frames = points.NumFrames();
  MOCAP_CHECK(num_points <= 65535, "C3D holds at most 65535 points, got " << num_points);
  const C3dAnalog& analog = file.analog;
  const int num_channels = analog.NumChannels();
  const int samples_per_frame = num_channels > 0 ? analog.samples_per_frame : 0;
  MOCAP_CHECK(num_channels == 0 || samples_per_frame > 0, "C3D analog data need samples_per_frame > 0");
  MOCAP_CHECK(analog.values.cols() == num_channels && analog.values.rows() == num_frames * samples_per_frame,
              "C3D analog values must be (frames x samples_per_frame) x channels");
  MOCAP_CHECK(static_cast<long long>(num_channels) * samples_per_frame <= 65535,
              "too many analog values per frame");
  const double rate_hz = points.FrameRateHz();
  MOCAP_CHECK(std::isfinite(rate_hz) && rate_hz >= 0, "C3D point rate must be finite");

  bool units_known = true;
  const std::string units = file.point_units.empty() ? "mm" : file.point_units;
  double to_m = UnitToMetres(units, &units_known);
  const std::string written_units = units_known ? units : "mm";

  // Extremes, in point units.
  double max_abs = 0, max_residual = 0;
  for (long long f = 0; f < num_frames; ++f) {
    for (int i = 0; i < num_points; ++i) {
      const auto& s = points.At(static_cast<int>(f), i);
      if (!s) continue;
      MOCAP_CHECK(s->position_in_world.allFinite(),
                  "C3D point " << points.MarkerNames()[i] << " frame " << f << " is not finite");
      max_abs = std::max(max_abs, s->position_in_world.cwiseAbs().maxCoeff() / to_m);
      if (s->residual_m) max_residual = std::max(max_residual, *s->residual_m / to_m);
    }
  }
  double scale;  // |POINT:SCALE|, point units per count (integer) or per residual unit (float).
  const double file_scale = std::abs(file.point_scale);
  if (options.integer) {
    if (options.scale > 0) {
      scale = options.scale;
      MOCAP_CHECK(max_abs / scale <= 32767, "C3D integer scale "
                                                << scale << " too small for coordinates up to " << max_abs
                                                << " " << written_units);
    } else if (file_scale > 0 && max_abs / file_scale <= 32767) {
      scale = file_scale;
    } else {
      scale = max_abs > 0 ? max_abs / 32000 : 1e-3;
    }
  } else {
    scale = options.scale > 0 ? options.scale
            : file_scale > 0  ? file_scale
                              : std::max(max_residual / 255, 0.01);
  }
  const double point_scale = options.integer ? scale : -scale;

  // Analog conversion: the file's own when the raw values fit, else per-channel scales from the data.
  std::vector<double> a_scale = analog.scale, a_offset = analog.offset;
  double gen_scale = analog.general_scale;
  bool analog_unsigned = false;
  if (num_channels > 0) {
    bool ok = static_cast<int>(a_scale.size()) == num_channels &&
              static_cast<int>(a_offset.size()) == num_channels && std::isfinite(gen_scale) && gen_scale != 0;
    for (int c = 0; ok && c < num_channels; ++c) ok = std::isfinite(a_scale[c]) && a_scale[c] != 0;
    analog_unsigned =
        options.integer && Upper(file.parameters.String("ANALOG", "FORMAT").value_or("")) == "UNSIGNED";
    if (ok && options.integer) {
      const double lo = analog_unsigned ? 0 : -32768, hi = analog_unsigned ? 65535 : 32767;
      for (int c = 0; ok && c < num_channels; ++c) {
        for (Eigen::Index r = 0; ok && r < analog.values.rows(); ++r) {
          const double raw = std::round(analog.values(r, c) / (gen_scale * a_scale[c]) + a_offset[c]);
          ok = raw >= lo && raw <= hi;
        }
      }
    }
    if (!ok) {
      gen_scale = 1;
      analog_unsigned = false;
      a_offset.assign(num_channels, 0.0);
      a_scale.assign(num_channels, 1.0);
      if (options.integer) {
        for (int c = 0; c < num_channels; ++c) {
          double m = 0;
          for (Eigen::Index r = 0; r < analog.values.rows(); ++r)
            m = std::max(m, std::abs(analog.values(r, c)));
          // float(scale) is what the file stores: use that value so the reader's conversion is the writer's.
          a_scale[c] = m > 0 ? static_cast<double>(static_cast<float>(m / 32000)) : 1.0;
        }
      }
    }
  }

  // Parameters.
  C3dParameterTree tree = file.parameters;
  SetNumber(tree, "POINT", "USED", C3dParameterType::kInt16, AsInt16Value(num_points));
  SetNumber(tree, "POINT", "SCALE", C3dParameterType::kFloat, static_cast<float>(point_scale));
  SetNumber(tree, "POINT", "RATE", C3dParameterType::kFloat, static_cast<float>(rate_hz));
  SetNumber(tree, "POINT", "FRAMES", C3dParameterType::kInt16, AsInt16Value(std::min(num_frames, 65535LL)));
  const std::string old_units = file.parameters.String("POINT", "UNITS").value_or("");
  if (old_units != written_units) tree.Set("POINT", C3dParameter::Strings("UNITS", {written_units}, 4));
  // Descriptions belong to the labels: kept with them, blank when the labels are new.
  const bool new_labels = SetStringList(tree, "POINT", "LABELS", points.MarkerNames(), 4, true);
  if (new_labels || !tree.Find("POINT", "DESCRIPTIONS")) {
    SetStringList(tree, "POINT", "DESCRIPTIONS", std::vector<std::string>(num_points, " "), 1, false);
  }
  const long long first_frame = std::clamp<long long>(file.first_frame, 1, 65535);
  if (num_frames > 65535 || tree.Find("TRIAL", "ACTUAL_START_FIELD")) {
    const long long last = first_frame + num_frames - 1;
    SetNumbers(tree, "TRIAL", "ACTUAL_START_FIELD", C3dParameterType::kInt16,
               {double(AsInt16Value(first_frame)), double(AsInt16Value(first_frame >> 16))});
    SetNumbers(tree, "TRIAL", "ACTUAL_END_FIELD", C3dParameterType::kInt16,
               {double(AsInt16Value(last)), double(AsInt16Value(last >> 16))});
  }
  SetNumber(tree, "ANALOG", "USED", C3dParameterType::kInt16, num_channels);
  const double analog_rate =
      num_channels > 0 ? analog.rate_hz : (analog.rate_hz > 0 ? analog.rate_hz : rate_hz);
  SetNumber(tree, "ANALOG", "RATE", C3dParameterType::kFloat, static_cast<float>(analog_rate));
  if (num_channels > 0 || tree.Find("ANALOG", "LABELS")) {
    SetStringList(tree, "ANALOG", "LABELS", analog.names, 4, true);
  }
  if (num_channels > 0) {
    std::vector<double> scale_f(num_channels), offset_i(num_channels);
    for (int c = 0; c < num_channels; ++c) {
      scale_f[c] = static_cast<float>(a_scale[c]);
      offset_i[c] = std::round(a_offset[c]);
      a_scale[c] = scale_f[c];
      a_offset[c] = offset_i[c];
    }
    SetNumbers(tree, "ANALOG", "SCALE", C3dParameterType::kFloat, scale_f);
    SetNumbers(tree, "ANALOG", "OFFSET", C3dParameterType::kInt16, offset_i);
    gen_scale = static_cast<float>(gen_scale);
    SetNumber(tree, "ANALOG", "GEN_SCALE", C3dParameterType::kFloat, gen_scale);
    std::vector<std::string> analog_units = analog.units;
    analog_units.resize(num_channels);
    SetStringList(tree, "ANALOG", "UNITS", analog_units, 1, true);
    if (!options.integer || !analog_unsigned) {
      if (tree.Find("ANALOG", "FORMAT") &&
          analog_unsigned != (Upper(tree.String("ANALOG", "FORMAT").value_or("")) == "UNSIGNED")) {
        tree.Set("ANALOG", C3dParameter::Strings("FORMAT", {"SIGNED"}));
      } else if (!options.integer && Upper(tree.String("ANALOG", "FORMAT").value_or("")) == "UNSIGNED") {
        tree.Set("ANALOG", C3dParameter::Strings("FORMAT", {"SIGNED"}));
      }
    }
  }
  // DATA_START does not change the section's size: serialise once to learn the size, then with the value.
  SetNumber(tree, "POINT", "DATA_START", C3dParameterType::kInt16, 2);
  int num_blocks = 0;
  SerialiseParameters(tree, codec, options.processor, &num_blocks);
  const int data_start = 2 + num_blocks;
  SetNumber(tree, "POINT", "DATA_START", C3dParameterType::kInt16, data_start);
  const std::string parameter_section = SerialiseParameters(tree, codec, options.processor, &num_blocks);

  // Header.
  std::string out;
  out.push_back(2);
  out.push_back(static_cast<char>(kKey));
  codec.PutU16(out, AsUnsignedWord(num_points));
  codec.PutU16(out, AsUnsignedWord(num_channels * samples_per_frame));
  codec.PutU16(out, AsUnsignedWord(first_frame));
  codec.PutU16(out, AsUnsignedWord(std::min(first_frame + std::max(num_frames, 1LL) - 1, 65535LL)));
  codec.PutU16(out, 0);  // Maximum interpolation gap.
  codec.PutF32(out, static_cast<float>(point_scale));
  codec.PutU16(out, AsUnsignedWord(data_start));
  codec.PutU16(out, AsUnsignedWord(samples_per_frame));
  codec.PutF32(out, static_cast<float>(rate_hz));
  out.resize(2 * 149, '\0');
  codec.PutU16(out, 12345);  // Word 150: 4-character event labels.
  out.resize(kBlockBytes, '\0');
  out += parameter_section;

  // Data.
  const double inverse_scale = 1.0 / scale;
  for (long long f = 0; f < num_frames; ++f) {
    for (int i = 0; i < num_points; ++i) {
      const auto& s = points.At(static_cast<int>(f), i);
      if (!s) {
        for (int k = 0; k < 3; ++k) options.integer ? codec.PutI16(out, 0) : codec.PutF32(out, 0.0f);
        options.integer ? codec.PutI16(out, -1) : codec.PutF32(out, -1.0f);
        continue;
      }
      const Eigen::Vector3d xyz = s->position_in_world / to_m;
      const int residual =
          s->residual_m
              ? static_cast<int>(std::clamp(std::round(*s->residual_m / to_m * inverse_scale), 0.0, 255.0))
              : 0;
      const int mask = s->cameras ? static_cast<int>(s->cameras->Mask(kC3dCameraMaskBits)) : 0;
      const int word = mask << 8 | residual;
      if (options.integer) {
        for (int k = 0; k < 3; ++k) codec.PutI16(out, static_cast<int>(std::lround(xyz[k] * inverse_scale)));
        codec.PutI16(out, word);
      } else {
        for (int k = 0; k < 3; ++k) codec.PutF32(out, static_cast<float>(xyz[k]));
        codec.PutF32(out, static_cast<float>(word));
      }
    }
    for (int s = 0; s < samples_per_frame; ++s) {
      for (int c = 0; c < num_channels; ++c) {
        const double raw =
            analog.values(f * samples_per_frame + s, c) / (gen_scale * a_scale[c]) + a_offset[c];
        if (options.integer) {
          const double r = std::round(raw);
          analog_unsigned ? codec.PutU16(out, static_cast<std::uint16_t>(r))
                          : codec.PutI16(out, static_cast<int>(r));
        } else {
          codec.PutF32(out, static_cast<float>(raw));
        }
      }
    }
  }
  out.resize((out.size() + kBlockBytes - 1) / kBlockBytes * kBlockBytes, '\0');
  return out;
}

void WriteC3d(const std::string& path, const C3dFile& file, const C3dWriteOptions& options) {
  WriteFileAtomically(path, FormatC3d(file, options));
}

C3dFile C3dFromMarkers(const MarkerTrajectories& markers) {
  C3dFile file;
  file.points = markers;
  file.point_units = "mm";
  file.float_storage = true;
  file.point_scale = 0;
  file.analog.rate_hz = 0;
  return file;
}

}  // namespace mocap
