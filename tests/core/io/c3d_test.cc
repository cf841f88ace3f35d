#include "core/io/c3d.h"

#include <cstring>

#include <gtest/gtest.h>

#include "core/io/file_util.h"
#include "tests/core/io/format_test_util.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using testing::ExpectFileError;

constexpr const char* kSample01[] = {"Eb015pi", "Eb015pr", "Eb015vi", "Eb015vr", "Eb015si", "Eb015sr"};

std::string Sample01(const std::string& name) { return "c3d/c3dorg-sample01/" + name + ".c3d"; }

// Largest coordinate difference (m) between two decodings; the missing pattern, residuals, camera masks and
// filled flags must be identical. max_residual_diff_m < 0: residuals and masks not compared.
double MaxPointDifferenceM(const MarkerTrajectories& a, const MarkerTrajectories& b,
                           double max_residual_diff_m = 0) {
  EXPECT_EQ(a.MarkerNames(), b.MarkerNames());
  EXPECT_EQ(a.NumFrames(), b.NumFrames());
  double max_m = 0;
  for (int f = 0; f < std::min(a.NumFrames(), b.NumFrames()); ++f) {
    for (int i = 0; i < std::min(a.NumMarkers(), b.NumMarkers()); ++i) {
      const auto &sa = a.At(f, i), &sb = b.At(f, i);
      EXPECT_EQ(sa.has_value(), sb.has_value()) << "frame " << f << " marker " << i;
      if (!sa || !sb) continue;
      max_m = std::max(max_m, (sa->position_in_world - sb->position_in_world).cwiseAbs().maxCoeff());
      if (max_residual_diff_m < 0) continue;
      EXPECT_NEAR(sa->residual_m.value_or(-1), sb->residual_m.value_or(-1), max_residual_diff_m);
      EXPECT_EQ(sa->cameras, sb->cameras);
      EXPECT_EQ(sa->filled, sb->filled);
    }
  }
  return max_m;
}

TEST(C3d, DecodesSample01Facts) {
  MOCAP_TEST_DATA_PATH(path, Sample01("Eb015pi"));
  const C3dFile file = ReadC3d(path);
  EXPECT_EQ(file.processor, C3dProcessor::kIntel);
  EXPECT_FALSE(file.float_storage);
  EXPECT_EQ(file.points.NumMarkers(), 26);
  EXPECT_EQ(file.points.NumFrames(), 450);
  EXPECT_DOUBLE_EQ(file.points.FrameRateHz(), 50);
  EXPECT_EQ(file.point_units, "mm");
  EXPECT_EQ(file.points.NumFramesWithGaps(), 106);
  int valid = 0;
  for (int i = 0; i < 26; ++i) valid += file.points.At(0, i).has_value();
  EXPECT_EQ(valid, 22);
  const auto rft1 = file.points.At(0, *file.points.IndexOf("RFT1"));
  ASSERT_TRUE(rft1.has_value());
  constexpr double kPrintedMm = 0.5e-3;  // The facts are printed to 3 decimals (mm).
  EXPECT_NEAR(rft1->position_in_world.x() * 1e3, 248.583, kPrintedMm);
  EXPECT_NEAR(rft1->position_in_world.y() * 1e3, 226.833, kPrintedMm);
  EXPECT_NEAR(rft1->position_in_world.z() * 1e3, 37.417, kPrintedMm);
  EXPECT_NEAR(*rft1->residual_m * 1e3, 1.333, kPrintedMm);
  EXPECT_EQ(rft1->cameras->Mask(7), 62u);
  EXPECT_EQ(file.analog.NumChannels(), 16);
  EXPECT_DOUBLE_EQ(file.analog.rate_hz, 200);
  EXPECT_EQ(file.analog.samples_per_frame, 4);
  EXPECT_EQ(file.analog.values.rows(), 450 * 4);
  EXPECT_TRUE(file.warnings.empty()) << file.warnings.front();
}

TEST(C3d, SixNumberFormatsDecodeAlike) {
  MOCAP_TEST_DATA_PATH(reference_path, Sample01("Eb015pi"));
  const C3dFile reference = ReadC3d(reference_path);
  const C3dProcessor processors[] = {C3dProcessor::kIntel, C3dProcessor::kIntel, C3dProcessor::kDec,
                                     C3dProcessor::kDec,   C3dProcessor::kMips,  C3dProcessor::kMips};
  // Integer files store counts x 0.0833 mm; float files the same values rounded to float (~1.5e-5 mm at 250
  // mm).
  constexpr double kMaxDifferenceM = 1e-4 * 1e-3;  // 1e-4 mm, the acceptance bound.
  double max_m = 0, max_analog = 0;
  for (int k = 0; k < 6; ++k) {
    MOCAP_TEST_DATA_PATH(path, Sample01(kSample01[k]));
    const C3dFile file = ReadC3d(path);
    EXPECT_EQ(file.processor, processors[k]) << kSample01[k];
    EXPECT_EQ(file.float_storage, k % 2 == 1) << kSample01[k];
    const double d = MaxPointDifferenceM(reference.points, file.points);
    EXPECT_LT(d, kMaxDifferenceM) << kSample01[k];
    max_m = std::max(max_m, d);
    ASSERT_EQ(file.analog.values.rows(), reference.analog.values.rows());
    max_analog = std::max(max_analog, (file.analog.values - reference.analog.values).cwiseAbs().maxCoeff());
  }
  // Analog integer counts are stored exactly as floats in the float files.
  EXPECT_EQ(max_analog, 0);
  std::cout << "Sample01: max coordinate difference between the six formats " << max_m * 1e3 << " mm\n";
}

TEST(C3d, FollowsHeaderPointersOfSample08) {
  MOCAP_TEST_DATA_PATH(reference_path, Sample01("Eb015pi"));
  const C3dFile reference = ReadC3d(reference_path);
  const struct {
    const char* name;
    int parameter_block, data_start;
  } cases[] = {{"TESTAPI", 2, 11}, {"TESTBPI", 11, 20}, {"TESTCPI", 2, 20}, {"TESTDPI", 7, 20}};
  for (const auto& c : cases) {
    MOCAP_TEST_DATA_PATH(path, std::string("c3d/c3dorg-sample08/") + c.name + ".c3d");
    const std::string bytes = ReadFileToString(path);
    EXPECT_EQ(static_cast<unsigned char>(bytes[0]), c.parameter_block) << c.name;
    const C3dFile file = ParseC3d(path, bytes);
    EXPECT_EQ(file.parameters.Number("POINT", "DATA_START"), c.data_start) << c.name;
    EXPECT_EQ(MaxPointDifferenceM(reference.points, file.points), 0) << c.name;
    EXPECT_EQ(file.analog.values, reference.analog.values) << c.name;
  }
}

TEST(C3d, ReadsPlugInGaitStaticWithProcessingGroup) {
  MOCAP_TEST_DATA_PATH(path, "c3d/btk-plugingait-static/PiG_Calibration3_FF.c3d");
  const C3dFile file = ReadC3d(path);
  EXPECT_TRUE(file.float_storage);
  EXPECT_EQ(file.points.NumMarkers(), 66);
  EXPECT_EQ(file.points.NumFrames(), 95);
  EXPECT_DOUBLE_EQ(file.points.FrameRateHz(), 100);
  ASSERT_NE(file.parameters.FindGroup("PROCESSING"), nullptr);
  constexpr double kPrintedTolerance =
      0.05;  // SOURCE.txt prints the values to one decimal (the file: 245.244).
  EXPECT_NEAR(file.parameters.Number("PROCESSING", "Bodymass").value_or(0), 74, kPrintedTolerance);
  EXPECT_NEAR(file.parameters.Number("PROCESSING", "Height").value_or(0), 1760, kPrintedTolerance);
  EXPECT_NEAR(file.parameters.Number("PROCESSING", "InterAsisDistance").value_or(0), 245.2,
              kPrintedTolerance);
  EXPECT_TRUE(file.points.IndexOf("LASI").has_value());
}

// Every parameter of `a` is in `b` with the same type, dimensions and values, except those listed.
void ExpectSameParameters(const C3dParameterTree& a, const C3dParameterTree& b,
                          const std::set<std::string>& allowed_to_change) {
  for (const C3dGroup& group : a.groups) {
    ASSERT_NE(b.FindGroup(group.name), nullptr) << group.name;
    EXPECT_EQ(b.FindGroup(group.name)->description, group.description);
    for (const C3dParameter& p : group.parameters) {
      const C3dParameter* q = b.Find(group.name, p.name);
      ASSERT_NE(q, nullptr) << group.name << ":" << p.name;
      if (allowed_to_change.count(group.name + ":" + p.name)) continue;
      EXPECT_EQ(q->type, p.type) << group.name << ":" << p.name;
      EXPECT_EQ(q->dimensions, p.dimensions) << group.name << ":" << p.name;
      EXPECT_EQ(q->numbers, p.numbers) << group.name << ":" << p.name;
      EXPECT_EQ(q->chars, p.chars) << group.name << ":" << p.name;
      EXPECT_EQ(q->description, p.description) << group.name << ":" << p.name;
      EXPECT_EQ(q->locked, p.locked) << group.name << ":" << p.name;
    }
  }
}

TEST(C3d, FloatRoundTripIsExactInEveryProcessorAndKeepsParameters) {
  for (const char* source : {"c3d/c3dorg-sample01/Eb015pr.c3d", "c3d/c3dorg-sample01/Eb015vr.c3d",
                             "c3d/btk-plugingait-static/PiG_Calibration3_FF.c3d"}) {
    MOCAP_TEST_DATA_PATH(path, source);
    const C3dFile original = ReadC3d(path);
    for (const C3dProcessor processor : {C3dProcessor::kIntel, C3dProcessor::kDec, C3dProcessor::kMips}) {
      const C3dFile again = ParseC3d("again.c3d", FormatC3d(original, {.processor = processor}));
      EXPECT_EQ(again.processor, processor);
      EXPECT_TRUE(again.float_storage);
      EXPECT_EQ(MaxPointDifferenceM(original.points, again.points), 0) << source;
      EXPECT_DOUBLE_EQ(again.points.FrameRateHz(), original.points.FrameRateHz());
      EXPECT_EQ(again.analog.values, original.analog.values) << source;
      EXPECT_EQ(again.analog.names, original.analog.names);
      ExpectSameParameters(original.parameters, again.parameters, {"POINT:DATA_START"});
      EXPECT_EQ(again.parameters.NumParameters(), original.parameters.NumParameters()) << source;
      EXPECT_TRUE(again.warnings.empty()) << again.warnings.front();
    }
  }
}

TEST(C3d, IntegerRoundTripIsWithinTheScale) {
  MOCAP_TEST_DATA_PATH(path, Sample01("Eb015pr"));
  const C3dFile original = ReadC3d(path);
  // The file's own scale (0.0833 mm): the float values are multiples of it up to float rounding.
  const C3dFile same_scale = ParseC3d("int.c3d", FormatC3d(original, {.integer = true}));
  EXPECT_FALSE(same_scale.float_storage);
  const double scale_mm = std::abs(original.point_scale);
  EXPECT_LT(MaxPointDifferenceM(original.points, same_scale.points), 1e-4 * 1e-3);
  // A coarser scale: rounding moves each coordinate by at most half a count; residuals round to the new unit,
  // and a measured residual below half a unit keeps one unit (0 would mark it filled): within one unit.
  constexpr double kScaleMm = 0.5;
  const C3dFile coarse = ParseC3d("int.c3d", FormatC3d(original, {.integer = true, .scale = kScaleMm}));
  EXPECT_NEAR(coarse.point_scale, kScaleMm, 1e-7);
  const double d = MaxPointDifferenceM(original.points, coarse.points, kScaleMm * 1e-3 + 1e-12);
  EXPECT_LE(d, kScaleMm * 1e-3 / 2 + 1e-9);
  EXPECT_GT(d, 0);
  // Analog data: integer counts with the file's own conversion come back exactly.
  EXPECT_EQ(same_scale.analog.values, original.analog.values);
  std::cout << "integer write at " << kScaleMm << " mm: max coordinate change " << d * 1e3
            << " mm (file scale " << scale_mm << " mm)\n";
}

TEST(C3d, IntegerFileWrittenAsIntegerKeepsEveryParameterAndValue) {
  MOCAP_TEST_DATA_PATH(path, Sample01("Eb015pi"));
  const C3dFile original = ReadC3d(path);
  const C3dFile again = ParseC3d("again.c3d", FormatC3d(original, {.integer = true}));
  EXPECT_EQ(again.point_scale, original.point_scale);
  EXPECT_EQ(MaxPointDifferenceM(original.points, again.points), 0);
  EXPECT_EQ(again.analog.values, original.analog.values);
  ExpectSameParameters(original.parameters, again.parameters, {"POINT:DATA_START"});
  EXPECT_EQ(again.parameters.NumParameters(), original.parameters.NumParameters());
}

TEST(C3d, WritesMarkerTrajectories) {
  MarkerTrajectories markers({"A", "B", "C"}, 4, 120);
  for (int f = 0; f < 4; ++f) {
    markers.Set(f, 0, {Eigen::Vector3d(0.1 * f, 1.2345678, -0.5), 0.0012, CameraSet::FromMask(5)});
    if (f != 2) markers.Set(f, 1, {Eigen::Vector3d(-2.5, 0.001 * f, 3), std::nullopt, std::nullopt});
  }
  const std::string out = (testing::ScratchDir("c3d") / "markers.c3d").string();
  WriteC3d(out, C3dFromMarkers(markers));
  const C3dFile file = ReadC3d(out);
  EXPECT_EQ(file.points.MarkerNames(), markers.MarkerNames());
  EXPECT_EQ(file.points.NumFrames(), 4);
  EXPECT_DOUBLE_EQ(file.points.FrameRateHz(), 120);
  EXPECT_EQ(file.points.NumMissing(), 4 + 1);
  // Float millimetres: relative rounding 2^-24, so |x| < 3 m gives < 2e-7 m... at most 3e3 mm * 6e-8 = 1.8e-4
  // mm.
  constexpr double kFloatRoundingM = 3.0 * 6e-8;
  EXPECT_LT(MaxPointDifferenceM(markers, file.points, -1), kFloatRoundingM);
  // The residual unit is chosen from the largest residual (1.2 mm / 255, at least 0.01 mm): exact to 0.005
  // mm.
  EXPECT_NEAR(*file.points.At(0, 0)->residual_m, 0.0012, 0.005e-3);
  EXPECT_EQ(*file.points.At(0, 0)->cameras, (CameraSet{0, 2}));
  EXPECT_EQ(*file.points.At(0, 1)->residual_m, 0);  // C3D always stores a residual: unknown becomes 0.
  EXPECT_TRUE(file.points.At(0, 1)->cameras->Empty());
}

// C3D marks processed points with a residual of 0: a filled sample is written so and read back as filled; a
// measured residual far below the residual unit still keeps one unit, so it does not read as filled.
TEST(C3d, FilledSamplesHaveResidualZero) {
  MarkerTrajectories markers({"A", "B"}, 1, 100);
  MarkerSample filled{Eigen::Vector3d(0.1, 0.2, 0.3), std::nullopt, CameraSet{}};
  filled.filled = true;
  markers.Set(0, 0, filled);
  markers.Set(0, 1, {Eigen::Vector3d(0.1, 0.2, 0.4), 1e-9, CameraSet{1}});
  const std::string out = (testing::ScratchDir("c3d") / "filled.c3d").string();
  WriteC3d(out, C3dFromMarkers(markers));
  const C3dFile file = ReadC3d(out);
  EXPECT_TRUE(file.points.At(0, 0)->filled);
  EXPECT_EQ(*file.points.At(0, 0)->residual_m, 0);
  EXPECT_TRUE(file.points.At(0, 0)->cameras->Empty());
  EXPECT_FALSE(file.points.At(0, 1)->filled);
  EXPECT_GT(*file.points.At(0, 1)->residual_m, 0);
}

// A 20-camera lab: C3D's 7-bit mask keeps cameras 0-6 of a sample, markers.csv keeps them all
// (markers_csv_test).
TEST(C3d, CameraMaskKeepsTheFirstSevenCameras) {
  MarkerTrajectories markers({"A"}, 1, 100);
  const CameraSet cameras{0, 3, 6, 7, 12, 19};
  markers.Set(0, 0, {Eigen::Vector3d(0.1, 0.2, 0.3), 0.001, cameras});
  const std::string out = (testing::ScratchDir("c3d") / "mask.c3d").string();
  WriteC3d(out, C3dFromMarkers(markers));
  const C3dFile file = ReadC3d(out);
  EXPECT_EQ(*file.points.At(0, 0)->cameras, (CameraSet{0, 3, 6}));
  EXPECT_EQ(cameras.Mask(kC3dCameraMaskBits), 0b1001001u);
}

void PutU16(std::string& bytes, std::size_t offset, int value) {
  bytes[offset] = static_cast<char>(value & 0xff);
  bytes[offset + 1] = static_cast<char>((value >> 8) & 0xff);
}

TEST(C3d, BadInputNamesFileAndByte) {
  MOCAP_TEST_DATA_PATH(path, Sample01("Eb015pi"));
  const std::string good = ReadFileToString(path);
  ExpectFileError([] { ParseC3d("empty.c3d", ""); }, "empty.c3d", "byte 0");
  // Truncated inside the header and inside the parameter section: errors. Inside the data: the complete
  // frames.
  for (const std::size_t size : {1, 100, 511, 513, 700, 1500, 4000}) {
    ExpectFileError([&] { ParseC3d("cut.c3d", good.substr(0, size)); }, "cut.c3d", "byte");
  }
  const C3dFile cut = ParseC3d("cut.c3d", good.substr(0, good.size() / 2));
  EXPECT_LT(cut.points.NumFrames(), 450);
  EXPECT_GT(cut.points.NumFrames(), 200);
  ASSERT_FALSE(cut.warnings.empty());
  EXPECT_NE(cut.warnings.front().find("claims 450 frames"), std::string::npos) << cut.warnings.front();
  for (unsigned seed = 0; seed < 5; ++seed) {
    ExpectFileError([&] { ParseC3d("random.c3d", testing::RandomBytes(seed, 5000)); }, "random.c3d", "byte");
  }
  // A valid header and processor byte followed by garbage: an error or a decoded file with warnings, never a
  // crash or another exception (the sanitizer build checks memory).
  for (unsigned seed = 0; seed < 20; ++seed) {
    std::string garbage = good.substr(0, 516) + testing::RandomBytes(seed, 20000);
    garbage[515] = 84;
    try {
      ParseC3d("garbage.c3d", garbage);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("garbage.c3d:byte"), std::string::npos) << e.what();
    }
  }
  std::string key = good;
  key[1] = 0x51;
  ExpectFileError([&] { ParseC3d("key.c3d", key); }, "key.c3d", "byte 1");
  std::string processor = good;
  processor[512 + 3] = 90;
  ExpectFileError([&] { ParseC3d("proc.c3d", processor); }, "proc.c3d", "byte 515");
  std::string pointer = good;
  pointer[0] = static_cast<char>(250);
  ExpectFileError([&] { ParseC3d("pointer.c3d", pointer); }, "pointer.c3d", "byte");
  // Absurd counts, patched into the parameter records: only what the file holds is read or allocated.
  const auto patch_parameter = [&](const std::string& name, const std::string& bytes_after_name) {
    std::string bytes = good;
    for (const char length : {static_cast<char>(name.size()), static_cast<char>(-int(name.size()))}) {
      const std::size_t at = bytes.find(std::string(1, length) + "\x01" + name, 512);  // POINT is group 1.
      if (at == std::string::npos) continue;
      bytes.replace(at + 2 + name.size() + 2, bytes_after_name.size(), bytes_after_name);
      return bytes;
    }
    ADD_FAILURE() << "POINT:" << name << " not found";
    return bytes;
  };
  const C3dFile many = ParseC3d("many.c3d", patch_parameter("USED", std::string("\x02\x00\xff\x7f", 4)));
  EXPECT_EQ(many.points.NumMarkers(), 32767);
  EXPECT_EQ(many.points.NumFrames(), 0);  // One frame would need 262 kB; the file has 157 kB.
  EXPECT_FALSE(many.warnings.empty());
  const C3dFile frames =
      ParseC3d("frames.c3d", patch_parameter("FRAMES", std::string("\x02\x00\xff\xff", 4)));
  EXPECT_LE(frames.points.NumFrames(), 451);  // 65535 claimed; the data blocks hold 450 (+ padding).
  EXPECT_FALSE(frames.warnings.empty());
  // A count stored as a float that no 16-bit word holds (-1e9, 1e9, NaN; little-endian float bits): an error,
  // not a label list of a billion names or an out-of-range conversion.
  for (const char* count : {"\x28\x6b\x6e\xce", "\x28\x6b\x6e\x4e", "\x00\x00\xc0\x7f"}) {
    for (const char* name : {"USED", "FRAMES"}) {
      ExpectFileError(
          [&] {
            ParseC3d("count.c3d", patch_parameter(name, std::string("\x04\x00", 2) + std::string(count, 4)));
          },
          "count.c3d", "expected a count of 0 to 65535");
    }
  }
  // A char parameter of 255^7 elements: the record cannot fit in the file.
  ExpectFileError(
      [&] {
        ParseC3d("dims.c3d",
                 patch_parameter("LABELS", std::string("\xff\x07\xff\xff\xff\xff\xff\xff\xff", 9)));
      },
      "dims.c3d", "byte");
  std::string many_points = good;
  PutU16(many_points, 2, 65535);                                  // Header word 2.
  const C3dFile read_many = ParseC3d("header.c3d", many_points);  // POINT:USED (26) wins, with a warning.
  EXPECT_EQ(read_many.points.NumMarkers(), 26);
  EXPECT_FALSE(read_many.warnings.empty());
  std::string data_start = good;
  PutU16(data_start, 16, 60000);  // Header word 9, also POINT:DATA_START is 11: the parameter wins.
  EXPECT_EQ(ParseC3d("ds.c3d", data_start).points.NumFrames(), 450);
}

}  // namespace
}  // namespace mocap
