#pragma once
// The sweep study as the `sweep` command runs it: every point of a sweep file (locally,
// `jobs` at a time, or one per MPI rank under mpirun), resumable, gathered into DIR/table.csv
// and the figure's data.
#include <string>

namespace chute {

struct SweepArgs {  // the command line of `chutelab sweep`
  std::string file, out, fidelity;
  int jobs = 1;
  int threads = 0;  // per run; 0 = the cores this process may use / runs at once
  bool dry_run = false, force = false, quiet = false;
  bool collect = false;  // write the table and figures of the finished points only; run nothing
};

// Returns the exit code: 0 all points ok, 1 some failed, 2 bad input (the file, no valid
// point, a locked folder), 3 interrupted.
int run_sweep(const SweepArgs& a);

}  // namespace chute
