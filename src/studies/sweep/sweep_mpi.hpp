#pragma once
// Sweeps over MPI ranks (`mpirun -n K chutelab sweep ...`): rank 0 hands out the points one at
// a time to whichever rank is free (itself included), collects each result (the run's
// summary.json travels with it, so run folders need not be on a shared disk) and writes the
// table. MPI is initialised only for the sweep command and only under an MPI launcher.
#include <functional>
#include <vector>

#include "studies/sweep/sweep_exec.hpp"

namespace chute {

// True when this process was started by mpirun / mpiexec (and MPI support is built in).
bool launched_by_mpi();
bool mpi_built();

// RAII over MPI_Init / MPI_Finalize. rank 0 and size 1 when MPI is not in use.
class MpiSession {
 public:
  MpiSession();  // initialises MPI when launched_by_mpi()
  ~MpiSession();
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool active() const { return active_; }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

 private:
  int rank_ = 0, size_ = 1;
  bool active_ = false;
};

using PointDone = std::function<void(std::size_t point)>;

// Rank 0: distributes the points to run, fills results, calls done(i) as each finishes.
void mpi_coordinate(const SweepSpec& s, const std::vector<PointPlan>& plans, const ExecOptions& o,
                    std::vector<PointResult>& results, const PointDone& done, int world_size);
// Rank 0 giving up before it coordinates (nothing to run, folder refused): tells each waiting
// rank there is no work, so that none waits for ever.
void mpi_release_workers(int world_size);
// Other ranks: run what rank 0 hands out until it says stop.
void mpi_work(const SweepSpec& s, const ExecOptions& o);

// Cores this process may use (its CPU affinity), and ranks that share this host.
int usable_cores();
int ranks_on_this_host();

}  // namespace chute
