#pragma once
// Where the step loop's time goes, per thread. Measured only when the environment sets
// CHUTELAB_STEP_PROFILE=1 (clock reads, nothing else: the trajectory is the same either way);
// `chutelab bench-worker` writes it into its JSON (docs/performance.md).
#include <cstdint>
#include <vector>

namespace chute {

struct StepProfile {
  struct Thread {
    double force = 0;       // wall s in the kernel (touch test and contact law)
    double update = 0;      // kicks and drift of its grains (those only it reaches, then its halo share)
    double halo_wait = 0;   // waiting for a lower thread's halo forces
    double barrier = 0;     // waiting for the others at a step's end and at the rebuild test
    double rebuild = 0;     // neighbour rebuilds and the new split inside the team, waits included
    double cpu_force = 0;   // thread CPU s of the kernel: the work, whatever the preemption
    double cpu_update = 0;  // thread CPU s of the update of the grains only it reaches
    double cpu_halo = 0;    // thread CPU s of the update of its grains in a lower thread's halo
    double cpu_rebuild = 0; // thread CPU s of the rebuilds inside the team, waits included
    std::int64_t steps = 0;
    std::int64_t halo_grains = 0;    // summed over steps: grains in its halo (its pairs reach, a higher thread owns)
    std::int64_t shared_grains = 0;  // summed over steps: its grains in a lower thread's halo
  };
  std::vector<Thread> threads;
  double outside_s = 0;          // wall s of the step loop outside its parallel team
  std::int64_t teams = 0;        // parallel regions of the step loop (one per call, plus any restart)
  std::int64_t team_builds = 0;  // rebuilds done inside the team
  std::int64_t builds = 0;       // all rebuilds of the step loop
};

}  // namespace chute
