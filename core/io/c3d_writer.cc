// The C3D writer (core/io/c3d.h): shape checks, scales, the parameters that describe the data, header,
// parameter section and data, in named steps.
#include <algorithm>
#include <cmath>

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

// What the data section holds, checked against what C3D can store.
struct DataShape {
  int num_points = 0;
  long long num_frames = 0;
  int num_channels = 0;
  int samples_per_frame = 0;
  double rate_hz = 0;
};

DataShape CheckedShape(const C3dFile& file) {
  DataShape shape;
  const MarkerTrajectories& points = file.points;
  shape.num_points = points.NumMarkers();
  shape.num_frames = points.NumFrames();
  MOCAP_CHECK(shape.num_points <= 65535, "C3D holds at most 65535 points, got " << shape.num_points);
  const C3dAnalog& analog = file.analog;
  shape.num_channels = analog.NumChannels();
  shape.samples_per_frame = shape.num_channels > 0 ? analog.samples_per_frame : 0;
  MOCAP_CHECK(shape.num_channels == 0 || shape.samples_per_frame > 0,
              "C3D analog data need samples_per_frame > 0");
  MOCAP_CHECK(analog.values.cols() == shape.num_channels &&
                  analog.values.rows() == shape.num_frames * shape.samples_per_frame,
              "C3D analog values must be (frames x samples_per_frame) x channels");
  MOCAP_CHECK(static_cast<long long>(shape.num_channels) * shape.samples_per_frame <= 65535,
              "too many analog values per frame");
  shape.rate_hz = points.FrameRateHz();
  MOCAP_CHECK(std::isfinite(shape.rate_hz) && shape.rate_hz >= 0, "C3D point rate must be finite");
  return shape;
}

// |POINT:SCALE| (point units per count for integer storage, per residual unit for float storage), from the
// extremes of the data in point units (see C3dWriteOptions::scale).
double ChoosePointScale(const C3dFile& file, const C3dWriteOptions& options, double to_m,
                        const std::string& written_units) {
  const MarkerTrajectories& points = file.points;
  double max_abs = 0, max_residual = 0;
  for (int f = 0; f < points.NumFrames(); ++f) {
    for (int i = 0; i < points.NumMarkers(); ++i) {
      const auto& s = points.At(f, i);
      if (!s) continue;
      MOCAP_CHECK(s->position_in_world.allFinite(),
                  "C3D point " << points.MarkerNames()[i] << " frame " << f << " is not finite");
      max_abs = std::max(max_abs, s->position_in_world.cwiseAbs().maxCoeff() / to_m);
      if (s->residual_m) max_residual = std::max(max_residual, *s->residual_m / to_m);
    }
  }
  const double file_scale = std::abs(file.point_scale);
  if (!options.integer) {
    return options.scale > 0 ? options.scale
           : file_scale > 0  ? file_scale
                             : std::max(max_residual / 255, 0.01);
  }
  if (options.scale > 0) {
    MOCAP_CHECK(max_abs / options.scale <= 32767, "C3D integer scale " << options.scale
                                                                       << " too small for coordinates up to "
                                                                       << max_abs << " " << written_units);
    return options.scale;
  }
  if (file_scale > 0 && max_abs / file_scale <= 32767) return file_scale;
  return max_abs > 0 ? max_abs / 32000 : 1e-3;
}

// raw = value / (general_scale x scale[c]) + offset[c], as stored.
struct AnalogConversion {
  std::vector<double> scale, offset;
  double general_scale = 1;
  bool is_unsigned = false;
};

// The file's own conversion when the raw values fit the storage, else per-channel scales from the data.
AnalogConversion ChooseAnalogConversion(const C3dFile& file, const C3dWriteOptions& options) {
  const C3dAnalog& analog = file.analog;
  const int num_channels = analog.NumChannels();
  AnalogConversion conversion{analog.scale, analog.offset, analog.general_scale, false};
  if (num_channels == 0) return conversion;
  std::vector<double>& a_scale = conversion.scale;
  const double gen_scale = conversion.general_scale;
  bool ok = static_cast<int>(a_scale.size()) == num_channels &&
            static_cast<int>(conversion.offset.size()) == num_channels && std::isfinite(gen_scale) &&
            gen_scale != 0;
  for (int c = 0; ok && c < num_channels; ++c) ok = std::isfinite(a_scale[c]) && a_scale[c] != 0;
  conversion.is_unsigned =
      options.integer && Upper(file.parameters.String("ANALOG", "FORMAT").value_or("")) == "UNSIGNED";
  if (ok && options.integer) {
    const double lo = conversion.is_unsigned ? 0 : -32768, hi = conversion.is_unsigned ? 65535 : 32767;
    for (int c = 0; ok && c < num_channels; ++c) {
      for (Eigen::Index r = 0; ok && r < analog.values.rows(); ++r) {
        const double raw = std::round(analog.values(r, c) / (gen_scale * a_scale[c]) + conversion.offset[c]);
        ok = raw >= lo && raw <= hi;
      }
    }
  }
  if (ok) return conversion;
  conversion.general_scale = 1;
  conversion.is_unsigned = false;
  conversion.offset.assign(num_channels, 0.0);
  a_scale.assign(num_channels, 1.0);
  if (options.integer) {
    for (int c = 0; c < num_channels; ++c) {
      double m = 0;
      for (Eigen::Index r = 0; r < analog.values.rows(); ++r) m = std::max(m, std::abs(analog.values(r, c)));
      // float(scale) is what the file stores: use that value so the reader's conversion is the writer's.
      a_scale[c] = m > 0 ? static_cast<double>(static_cast<float>(m / 32000)) : 1.0;
    }
  }
  return conversion;
}

// The file's parameter tree with the parameters that describe the points replaced where they changed.
void DescribePoints(const C3dFile& file, const DataShape& shape, double point_scale,
                    const std::string& written_units, long long first_frame, C3dParameterTree* tree) {
  SetNumber(*tree, "POINT", "USED", C3dParameterType::kInt16, AsInt16Value(shape.num_points));
  SetNumber(*tree, "POINT", "SCALE", C3dParameterType::kFloat, static_cast<float>(point_scale));
  SetNumber(*tree, "POINT", "RATE", C3dParameterType::kFloat, static_cast<float>(shape.rate_hz));
  SetNumber(*tree, "POINT", "FRAMES", C3dParameterType::kInt16,
            AsInt16Value(std::min(shape.num_frames, 65535LL)));
  const std::string old_units = file.parameters.String("POINT", "UNITS").value_or("");
  if (old_units != written_units) tree->Set("POINT", C3dParameter::Strings("UNITS", {written_units}, 4));
  // Descriptions belong to the labels: kept with them, blank when the labels are new.
  const bool new_labels = SetStringList(*tree, "POINT", "LABELS", file.points.MarkerNames(), 4, true);
  if (new_labels || !tree->Find("POINT", "DESCRIPTIONS")) {
    SetStringList(*tree, "POINT", "DESCRIPTIONS", std::vector<std::string>(shape.num_points, " "), 1, false);
  }
  if (shape.num_frames > 65535 || tree->Find("TRIAL", "ACTUAL_START_FIELD")) {
    const long long last = first_frame + shape.num_frames - 1;
    SetNumbers(*tree, "TRIAL", "ACTUAL_START_FIELD", C3dParameterType::kInt16,
               {double(AsInt16Value(first_frame)), double(AsInt16Value(first_frame >> 16))});
    SetNumbers(*tree, "TRIAL", "ACTUAL_END_FIELD", C3dParameterType::kInt16,
               {double(AsInt16Value(last)), double(AsInt16Value(last >> 16))});
  }
}

// Likewise for the analog channels; rounds `conversion` to what the file stores (float scales, integer
// offsets), so that the data are written with the conversion a reader applies.
void DescribeAnalog(const C3dFile& file, const DataShape& shape, const C3dWriteOptions& options,
                    AnalogConversion* conversion, C3dParameterTree* tree) {
  const C3dAnalog& analog = file.analog;
  const int num_channels = shape.num_channels;
  SetNumber(*tree, "ANALOG", "USED", C3dParameterType::kInt16, num_channels);
  const double analog_rate =
      num_channels > 0 ? analog.rate_hz : (analog.rate_hz > 0 ? analog.rate_hz : shape.rate_hz);
  SetNumber(*tree, "ANALOG", "RATE", C3dParameterType::kFloat, static_cast<float>(analog_rate));
  if (num_channels > 0 || tree->Find("ANALOG", "LABELS")) {
    SetStringList(*tree, "ANALOG", "LABELS", analog.names, 4, true);
  }
  if (num_channels == 0) return;
  std::vector<double> scale_f(num_channels), offset_i(num_channels);
  for (int c = 0; c < num_channels; ++c) {
    scale_f[c] = static_cast<float>(conversion->scale[c]);
    offset_i[c] = std::round(conversion->offset[c]);
    conversion->scale[c] = scale_f[c];
    conversion->offset[c] = offset_i[c];
  }
  SetNumbers(*tree, "ANALOG", "SCALE", C3dParameterType::kFloat, scale_f);
  SetNumbers(*tree, "ANALOG", "OFFSET", C3dParameterType::kInt16, offset_i);
  conversion->general_scale = static_cast<float>(conversion->general_scale);
  SetNumber(*tree, "ANALOG", "GEN_SCALE", C3dParameterType::kFloat, conversion->general_scale);
  std::vector<std::string> analog_units = analog.units;
  analog_units.resize(num_channels);
  SetStringList(*tree, "ANALOG", "UNITS", analog_units, 1, true);
  if (!options.integer || !conversion->is_unsigned) {
    if (tree->Find("ANALOG", "FORMAT") &&
        conversion->is_unsigned != (Upper(tree->String("ANALOG", "FORMAT").value_or("")) == "UNSIGNED")) {
      tree->Set("ANALOG", C3dParameter::Strings("FORMAT", {"SIGNED"}));
    } else if (!options.integer && Upper(tree->String("ANALOG", "FORMAT").value_or("")) == "UNSIGNED") {
      tree->Set("ANALOG", C3dParameter::Strings("FORMAT", {"SIGNED"}));
    }
  }
}

// The parameter section with POINT:DATA_START set to the block after it (its size does not depend on the
// value: serialise once to learn the size, then with the value). Returns the section, *data_start the block.
std::string ParameterSection(C3dParameterTree* tree, const Codec& codec, C3dProcessor processor,
                             int* data_start) {
  SetNumber(*tree, "POINT", "DATA_START", C3dParameterType::kInt16, 2);
  int num_blocks = 0;
  SerialiseParameters(*tree, codec, processor, &num_blocks);
  *data_start = 2 + num_blocks;
  SetNumber(*tree, "POINT", "DATA_START", C3dParameterType::kInt16, *data_start);
  return SerialiseParameters(*tree, codec, processor, &num_blocks);
}

// The 512-byte header block.
std::string HeaderBlock(const DataShape& shape, const Codec& codec, double point_scale, int data_start,
                        long long first_frame) {
  std::string out;
  out.push_back(2);
  out.push_back(static_cast<char>(kKey));
  codec.PutU16(out, AsUnsignedWord(shape.num_points));
  codec.PutU16(out, AsUnsignedWord(shape.num_channels * shape.samples_per_frame));
  codec.PutU16(out, AsUnsignedWord(first_frame));
  codec.PutU16(out, AsUnsignedWord(std::min(first_frame + std::max(shape.num_frames, 1LL) - 1, 65535LL)));
  codec.PutU16(out, 0);  // Maximum interpolation gap.
  codec.PutF32(out, static_cast<float>(point_scale));
  codec.PutU16(out, AsUnsignedWord(data_start));
  codec.PutU16(out, AsUnsignedWord(shape.samples_per_frame));
  codec.PutF32(out, static_cast<float>(shape.rate_hz));
  out.resize(2 * 149, '\0');
  codec.PutU16(out, 12345);  // Word 150: 4-character event labels.
  out.resize(kBlockBytes, '\0');
  return out;
}

// The data section: per frame each point (x, y, z, residual word; a missing one 0, 0, 0, -1), then the
// analog samples; padded to whole blocks.
void AppendData(const C3dFile& file, const DataShape& shape, const C3dWriteOptions& options,
                const Codec& codec, double scale, double to_m, const AnalogConversion& conversion,
                std::string* out) {
  const MarkerTrajectories& points = file.points;
  const double inverse_scale = 1.0 / scale;
  for (long long f = 0; f < shape.num_frames; ++f) {
    for (int i = 0; i < shape.num_points; ++i) {
      const auto& s = points.At(static_cast<int>(f), i);
      if (!s) {
        for (int k = 0; k < 3; ++k) options.integer ? codec.PutI16(*out, 0) : codec.PutF32(*out, 0.0f);
        options.integer ? codec.PutI16(*out, -1) : codec.PutF32(*out, -1.0f);
        continue;
      }
      const Eigen::Vector3d xyz = s->position_in_world / to_m;
      // Residual 0 marks a processed point (C3D convention): a measured residual keeps at least one unit.
      const int residual =
          s->residual_m && !s->filled
              ? static_cast<int>(std::clamp(std::round(*s->residual_m / to_m * inverse_scale), 1.0, 255.0))
              : 0;
      const int mask = s->cameras && !s->filled ? static_cast<int>(s->cameras->Mask(kC3dCameraMaskBits)) : 0;
      const int word = mask << 8 | residual;
      if (options.integer) {
        for (int k = 0; k < 3; ++k) codec.PutI16(*out, static_cast<int>(std::lround(xyz[k] * inverse_scale)));
        codec.PutI16(*out, word);
      } else {
        for (int k = 0; k < 3; ++k) codec.PutF32(*out, static_cast<float>(xyz[k]));
        codec.PutF32(*out, static_cast<float>(word));
      }
    }
    for (int s = 0; s < shape.samples_per_frame; ++s) {
      for (int c = 0; c < shape.num_channels; ++c) {
        const double raw = file.analog.values(f * shape.samples_per_frame + s, c) /
                               (conversion.general_scale * conversion.scale[c]) +
                           conversion.offset[c];
        if (options.integer) {
          const double r = std::round(raw);
          conversion.is_unsigned ? codec.PutU16(*out, static_cast<std::uint16_t>(r))
                                 : codec.PutI16(*out, static_cast<int>(r));
        } else {
          codec.PutF32(*out, static_cast<float>(raw));
        }
      }
    }
  }
  out->resize((out->size() + kBlockBytes - 1) / kBlockBytes * kBlockBytes, '\0');
}

}  // namespace

void C3dWriteOptions::Check() const {
  MOCAP_CHECK(std::isfinite(scale) && scale >= 0, "C3dWriteOptions::scale must be 0 (automatic) or positive");
  MOCAP_CHECK(processor == C3dProcessor::kIntel || processor == C3dProcessor::kDec ||
                  processor == C3dProcessor::kMips,
              "C3dWriteOptions::processor is not a C3D processor type");
}

std::string FormatC3d(const C3dFile& file, const C3dWriteOptions& options) {
  options.Check();
  const Codec codec(options.processor);
  const DataShape shape = CheckedShape(file);
  bool units_known = true;
  const std::string units = file.point_units.empty() ? "mm" : file.point_units;
  const double to_m = UnitToMetres(units, &units_known);
  const std::string written_units = units_known ? units : "mm";
  const double scale = ChoosePointScale(file, options, to_m, written_units);
  const double point_scale = options.integer ? scale : -scale;
  AnalogConversion conversion = ChooseAnalogConversion(file, options);
  const long long first_frame = std::clamp<long long>(file.first_frame, 1, 65535);

  C3dParameterTree tree = file.parameters;
  DescribePoints(file, shape, point_scale, written_units, first_frame, &tree);
  DescribeAnalog(file, shape, options, &conversion, &tree);
  int data_start = 0;
  const std::string parameter_section = ParameterSection(&tree, codec, options.processor, &data_start);

  std::string out = HeaderBlock(shape, codec, point_scale, data_start, first_frame);
  out += parameter_section;
  AppendData(file, shape, options, codec, scale, to_m, conversion, &out);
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
