// The bench's core hand-over probe: on two CPUs it times a cache line changing core (a finite,
// plausible time, its range around it) and leaves the caller's affinity as it was; with one CPU
// it says so instead of timing a thread against itself.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <thread>

#include "bench/core_handover.hpp"

namespace chute {
namespace {

int cpus_of_this_thread(cpu_set_t& s) {
  CPU_ZERO(&s);
  pthread_getaffinity_np(pthread_self(), sizeof s, &s);
  return CPU_COUNT(&s);
}

TEST(CoreHandover, TimesTwoCpusAndRestoresTheAffinity) {
  cpu_set_t before, after;
  if (cpus_of_this_thread(before) < 2) GTEST_SKIP() << "one CPU in the affinity set";
  const CoreHandover h = measure_core_handover(20000, 3, 2.0);
  EXPECT_NE(h.cpu_a, h.cpu_b);
  EXPECT_GE(h.cpu_a, 0);
  if (!h.timed_out) {  // a busy machine may not schedule the partner in time; then NaN is right
    ASSERT_TRUE(std::isfinite(h.ns));
    EXPECT_GT(h.ns, 1.0);    // a line that changes core takes at least a few ns
    EXPECT_LT(h.ns, 1e6);    // and well under a millisecond
    EXPECT_LE(h.min_ns, h.ns);
    EXPECT_GE(h.max_ns, h.ns);
  }
  cpus_of_this_thread(after);
  EXPECT_TRUE(CPU_EQUAL(&before, &after));
}

TEST(CoreHandover, OneCpuIsReportedNotTimed) {
  cpu_set_t all;
  cpus_of_this_thread(all);
  int first = 0;
  while (first < CPU_SETSIZE && !CPU_ISSET(first, &all)) ++first;
  CoreHandover h;
  std::thread([&] {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(first, &one);
    ASSERT_EQ(pthread_setaffinity_np(pthread_self(), sizeof one, &one), 0);
    h = measure_core_handover(1000, 1, 1.0);
  }).join();
  EXPECT_EQ(h.cpu_a, -1);
  EXPECT_TRUE(std::isnan(h.ns));
}

}  // namespace
}  // namespace chute
