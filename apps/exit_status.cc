#include "apps/exit_status.h"

#include <new>

#include <CLI/CLI.hpp>

#include "core/error.h"

namespace mocap::apps {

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
  } catch (const std::bad_alloc&) {
    return {kExitFailure, "error: out of memory"};
  } catch (const std::exception& e) {
    return {kExitFailure, std::string("error: ") + e.what()};
  } catch (...) {
    return {kExitFailure, "internal error: unknown exception (please report)"};
  }
}

}  // namespace mocap::apps
