#pragma once
// The command line's exit codes, one place for every driver: 0 done, 1 an unexpected failure,
// 2 bad input (scene, run folder, resume, checkpoint), 3 interrupted (returned by the drivers
// themselves), 4 stopped by a health check.
#include <exception>

namespace chute {

// Prints "error: ..." for the exception on stderr and returns its exit code. Call from a catch
// block: `catch (...) { return report_failure(std::current_exception()); }`.
int report_failure(std::exception_ptr e);

}  // namespace chute
