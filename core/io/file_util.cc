#include "core/io/file_util.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

#include "core/error.h"
#include "core/interrupt.h"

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

namespace {

// The system's reason for the last failure ("No space left on device").
std::string LastError() { return std::strerror(errno); }

// Writes all of bytes to fd and flushes them to the disk.
bool WriteAllAndSync(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return ::fsync(fd) == 0;
}

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  const std::filesystem::path temporary = path.string() + ".tmp-" + std::to_string(::getpid());
  const TemporaryFileGuard removed_on_interrupt(temporary.c_str());  // core/interrupt.h
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw Error(path.string(), "", "cannot open for writing: " + LastError());
  // The data reaches the disk before the rename makes it visible, so a crash leaves the old file or the new.
  const bool written = WriteAllAndSync(fd, bytes);
  const std::string reason = written ? "" : LastError();
  if (::close(fd) != 0 || !written) {
    std::filesystem::remove(temporary, ec);
    throw Error(path.string(), "", "write failed: " + (written ? LastError() : reason));
  }
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    const std::string rename_reason = ec.message();  // Before remove() overwrites ec.
    std::filesystem::remove(temporary, ec);
    throw Error(path.string(), "", "cannot rename the temporary file into place: " + rename_reason);
  }
  // And the rename itself reaches the disk with the folder's entry.
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  const int dir_fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd < 0) throw Error(path.string(), "", "cannot open its folder to sync the rename: " + LastError());
  const bool synced = ::fsync(dir_fd) == 0;
  const std::string dir_reason = synced ? "" : LastError();
  ::close(dir_fd);
  if (!synced) throw Error(path.string(), "", "cannot sync its folder after the rename: " + dir_reason);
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

std::string LowerCaseExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

}  // namespace mocap
