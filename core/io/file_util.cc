#include "core/io/file_util.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "core/error.h"

namespace mocap {

std::string ReadFileToString(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path.string(), "", "is a folder, expected a file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error(path.string(), "", "cannot open for reading");
  // One read into a string of the file's size: streaming through a growing buffer and copying it out moves
  // each byte three times (a 600 MB obs.csv spent more time there than parsing). Files without a size
  // (pipes, /proc) are streamed.
  const std::streamoff size = in.tellg();
  if (size > 0) {
    std::string text(static_cast<std::size_t>(size), '\0');
    in.seekg(0);
    in.read(text.data(), size);
    if (in.gcount() == size && in.peek() == std::char_traits<char>::eof()) return text;
    in.clear();
    in.seekg(0);
  } else {
    in.seekg(0);
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw Error(path.string(), "", "read failed");
  return buffer.str();
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  const std::filesystem::path temporary = path.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path.string(), "", "cannot open for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      std::filesystem::remove(temporary, ec);
      throw Error(path.string(), "", "write failed");
    }
  }
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    throw Error(path.string(), "", "cannot rename the temporary file into place: " + ec.message());
  }
}

std::string LineColumnOfOffset(std::string_view text, std::size_t byte_offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < byte_offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

}  // namespace mocap
