// core/io/c3d_codec.h — what the C3D reader and writer share (internal to core/io; the public entry is
// core/io/c3d.h): the 512-byte block, the header key, the number coding of the three processor types, and
// the parameter helpers both sides need.
#pragma once

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/io/c3d.h"
#include "core/io/c3d_parameters.h"

namespace mocap::c3d {

inline constexpr std::size_t kBlockBytes = 512;
inline constexpr int kKey = 0x50;  // Byte 2 of the header, byte 2 of the parameter section.

std::string Upper(std::string s);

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

// Metres per POINT:UNITS unit (mm, cm, m; case and spaces ignored); anything else: *known = false, mm.
double UnitToMetres(const std::string& units, bool* known);

// The strings of NAME, NAME2, NAME3, ... of a group, concatenated (C3D splits lists of over 255 entries).
std::vector<std::string> AllStrings(const C3dParameterTree& tree, const std::string& group,
                                    const std::string& name);

// A 16-bit word as unsigned (int16 parameters hold counts up to 65535 as negative numbers); std::nullopt
// for anything a 16-bit word cannot hold (a float parameter with a fraction, NaN or a huge value).
std::optional<long long> WordAsUnsigned(double w);

}  // namespace mocap::c3d
