// The step loop's own synchronisation (engine/thread_sync.hpp): a barrier that must order every
// thread's writes before it against every read after it, round after round, and a step flag
// that must not let a waiter pass before the step it waits for is published.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <vector>

#include "engine/thread_sync.hpp"

using namespace chute;

TEST(StepBarrier, EveryThreadSeesEveryWriteOfTheRoundBefore) {
  for (int threads : {2, 3}) {
    constexpr int rounds = 5000;
    int team = 0;
#pragma omp parallel num_threads(threads)
#pragma omp single
    team = omp_get_num_threads();
    ASSERT_EQ(team, threads);
    StepBarrier barrier;
    barrier.reset(threads);
    std::vector<long> cell(threads * 16, 0);  // plain writes: only the barrier orders them
    std::atomic<int> wrong{0};
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num();
      for (int r = 1; r <= rounds; ++r) {
        cell[t * 16] = r;
        barrier.wait();
        for (int u = 0; u < threads; ++u)
          if (cell[u * 16] != r) wrong.fetch_add(1);
        barrier.wait();  // nobody writes round r + 1 before all have read round r
      }
    }
    EXPECT_EQ(wrong.load(), 0) << threads << " threads";
  }
}

TEST(StepFlag, WaiterSeesWhatWasWrittenBeforeThePublishedStep) {
  constexpr int steps = 20000;
  StepFlag flag;
  std::vector<long> data(steps + 1, 0);
  long wrong = 0;
#pragma omp parallel num_threads(2)
  {
    if (omp_get_thread_num() == 0) {
      for (int s = 1; s <= steps; ++s) {
        data[s] = 3L * s;
        flag.publish(s);
      }
    } else {
      for (int s = 1; s <= steps; s += 7) {
        flag.wait_for(s);
        wrong += data[s] != 3L * s;
      }
    }
  }
  EXPECT_EQ(wrong, 0);
}
