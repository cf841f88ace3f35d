// core/io/file_util.h — whole-file reads with clear errors, atomic writes (temporary file, then rename), so a
// crash never leaves a half-written output, and the lower-case extension that readers dispatch on.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace mocap {

// The file's bytes. Throws mocap::Error("PATH: cannot open ...") when it cannot be read.
std::string ReadFileToString(const std::filesystem::path& path);

// Writes bytes to PATH.tmp-<pid> in the same folder, fsyncs it, renames it over PATH, then fsyncs the folder,
// so that after a crash PATH holds the old bytes or the new ones, never a part. Creates missing parent
// folders. Throws mocap::Error naming the path and the system's reason on failure (the temporary file is
// removed). The temporary file is removed on SIGINT and SIGTERM too (core/interrupt.h).
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

// The extension with its dot, lower-cased: "take.C3D" -> ".c3d"; "" when there is none.
std::string LowerCaseExtension(const std::filesystem::path& path);

// 1-based line and column of a byte offset in text, for error messages: "line L, column C".
std::string LineColumnOfOffset(std::string_view text, std::size_t byte_offset);

}  // namespace mocap
