#pragma once
// How long a cache line takes to change core on this machine, now. Two threads pinned to two of
// the process's CPUs hand one flag back and forth. The step loop's threads pay such a hand-over
// for every halo line each step (docs/performance.md, "Where the second thread's time goes"), so
// on a virtual machine whose two vCPUs the host places sometimes on one core complex and
// sometimes on two, ChuteLab's 1 -> 2 thread speed-up moves with it from repeat to repeat; the
// bench records it beside each repeat's figures.
#include <cmath>

namespace chute {

struct CoreHandover {
  double ns = NAN;          // median over the rounds of the time per one-way hand-over
  double min_ns = NAN, max_ns = NAN;
  int cpu_a = -1, cpu_b = -1;  // the two CPUs (-1: fewer than two in the affinity set)
  bool timed_out = false;      // a round did not finish within its deadline (a busy machine)
};

// `rounds` rounds of `handovers` hand-overs each; a round that takes longer than `deadline_s`
// (the partner thread not scheduled) ends early and counts as timed out.
CoreHandover measure_core_handover(int handovers = 50000, int rounds = 5, double deadline_s = 0.5);

}  // namespace chute
