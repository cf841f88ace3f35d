#include "apps/exit_status.h"

#include <filesystem>
#include <new>
#include <string>

#include <CLI/CLI.hpp>

#include "core/error.h"

namespace mocap::apps {

namespace {

// "filesystem error: cannot create directories: Not a directory [out]" -> "out: cannot create directories: Not
// a directory": the path first, as in every other message.
std::string FilesystemErrorMessage(const std::filesystem::filesystem_error& e) {
  std::string what = e.what();
  const std::string prefix = "filesystem error: ";
  if (what.rfind(prefix, 0) == 0) what.erase(0, prefix.size());
  if (e.path1().empty()) return what;
  const std::size_t paths = what.find(" [" + e.path1().string() + "]");
  if (paths != std::string::npos) what.erase(paths);
  return e.path1().string() + ": " + what;
}

}  // namespace

ExitStatus ExitStatusFor(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const UsageError& e) {
    return {kExitUsage, std::string("usage error: ") + e.what()};
  } catch (const CLI::ParseError& e) {
    return {kExitUsage, std::string("usage error: ") + e.what()};
  } catch (const std::invalid_argument& e) {
    return {kExitUsage, std::string("usage error: ") + e.what()};
  } catch (const Error& e) {
    return {kExitFailure, std::string("error: ") + e.what()};
  } catch (const InternalError& e) {
    return {kExitFailure, std::string("internal error: ") + e.what() + " (please report)"};
  } catch (const std::filesystem::filesystem_error& e) {
    return {kExitFailure, "error: " + FilesystemErrorMessage(e)};
  } catch (const std::bad_alloc&) {
    return {kExitFailure, "error: out of memory"};
  } catch (const std::exception& e) {
    return {kExitFailure, std::string("error: ") + e.what()};
  } catch (...) {
    return {kExitFailure, "internal error: unknown exception (please report)"};
  }
}

}  // namespace mocap::apps
