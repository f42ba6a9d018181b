#include "bench/core_handover.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace chute {

namespace {

bool pin(int cpu) {
  cpu_set_t s;
  CPU_ZERO(&s);
  CPU_SET(cpu, &s);
  return pthread_setaffinity_np(pthread_self(), sizeof s, &s) == 0;
}

// The flag on a line of its own; `stop` on another, so that giving up touches nothing timed.
struct alignas(64) Line {
  std::atomic<long> v{0};
};

// One round: the caller's thread writes odd values, the partner answers with the next even one.
// Seconds per one-way hand-over, or a negative value if the deadline passed.
double one_round(int a, int b, int n, double deadline_s) {
  Line flag, stop;
  std::thread partner([&] {
    pin(b);
    for (long i = 0; i < n && !stop.v.load(std::memory_order_relaxed); ++i) {
      while (flag.v.load(std::memory_order_acquire) != 2 * i + 1)
        if (stop.v.load(std::memory_order_relaxed)) return;
      flag.v.store(2 * i + 2, std::memory_order_release);
    }
  });
  cpu_set_t old;
  pthread_getaffinity_np(pthread_self(), sizeof old, &old);
  pin(a);
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const auto until = t0 + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(deadline_s));
  bool late = false;
  for (long i = 0; i < n && !late; ++i) {
    flag.v.store(2 * i + 1, std::memory_order_release);
    for (long spins = 0; flag.v.load(std::memory_order_acquire) != 2 * i + 2;)
      if (++spins % 4096 == 0 && clock::now() > until) {
        late = true;
        break;
      }
  }
  const double s = std::chrono::duration<double>(clock::now() - t0).count();
  stop.v.store(1, std::memory_order_relaxed);
  partner.join();
  pthread_setaffinity_np(pthread_self(), sizeof old, &old);  // the caller's threads as they were
  return late ? -1.0 : s / (2.0 * n);
}

}  // namespace

CoreHandover measure_core_handover(int handovers, int rounds, double deadline_s) {
  CoreHandover h;
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return h;
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE && cpus.size() < 2; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  if (cpus.size() < 2) return h;
  h.cpu_a = cpus[0];
  h.cpu_b = cpus[1];
  std::vector<double> ns;
  for (int r = 0; r < rounds; ++r) {
    const double s = one_round(h.cpu_a, h.cpu_b, handovers, deadline_s);
    if (s < 0) h.timed_out = true;
    else ns.push_back(1e9 * s);
  }
  if (ns.empty()) return h;
  std::sort(ns.begin(), ns.end());
  h.ns = ns[ns.size() / 2];
  h.min_ns = ns.front();
  h.max_ns = ns.back();
  return h;
}

}  // namespace chute
