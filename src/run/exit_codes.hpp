#pragma once
// The command line's exit codes, one place for every driver: 0 done, 1 an unexpected failure,
// 2 bad input (scene, run folder, resume, checkpoint, an output path or option), 3 interrupted
// (returned by the drivers themselves), 4 stopped by a health check, 5 the disk filled up while
// writing (the newest complete checkpoint is kept: `chutelab run --resume` continues once there
// is room). README "Exit codes".
#include <exception>
#include <stdexcept>

namespace chute {

// Bad input a command finds itself (an option's value, a file of the wrong kind): exit code 2.
constexpr int kExitDiskFull = 5;

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Prints "error: ..." for the exception on stderr and returns its exit code: 4 for a health
// check's stop, 5 for a full disk (DiskFullError), 2 for OutputError and for bad input (InputError, SceneError, RunFolderError, ResumeError,
// CheckpointError, LammpsDataError, RunTableError, RenderRequestError), 1 for anything else.
// Every command calls it from its one catch block:
// `catch (...) { return report_failure(std::current_exception()); }`.
int report_failure(std::exception_ptr e);

}  // namespace chute
