// core/io/byte_buffer.h — fixed-size fields in a byte string, for the project's binary files (index.bin):
// AppendField writes a value's bytes in the host's order (little-endian on every machine we build for),
// ByteReader reads them back with every length checked. Errors are mocap::Error("NAME: byte N: ...").
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>

namespace mocap {

template <typename T>
void AppendField(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

// A uint32 length, then the bytes.
void AppendString(std::string& out, const std::string& s);

// Reads `bytes` from `offset` on, advancing it (several readers may share one offset, one after the other);
// bytes and offset must outlive the reader.
class ByteReader {
 public:
  ByteReader(const std::string& bytes, std::size_t& offset, std::string name)
      : bytes_(bytes), offset_(offset), name_(std::move(name)) {}

  template <typename T>
  T Take() {
    Need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return value;
  }
  std::string TakeString();  // AppendString's layout.
  // An int32 count of items of item_bytes each, which must fit the bytes left ("WHAT count N does not fit").
  int TakeCount(std::size_t item_bytes, const char* what);
  [[noreturn]] void Fail(const std::string& what, std::size_t at) const;
  std::size_t offset() const { return offset_; }
  std::size_t left() const { return bytes_.size() - offset_; }

 private:
  void Need(std::size_t n) const;
  const std::string& bytes_;
  std::size_t& offset_;
  std::string name_;
};

}  // namespace mocap
