// The step loop's own synchronisation (engine/thread_sync.hpp): a barrier that must order every
// thread's writes before it against every read after it, round after round, and a step flag
// that must not let a waiter pass before the step it waits for is published.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <vector>

#include "engine/thread_sync.hpp"
#include "test_util.hpp"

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

// A team smaller than the engine's thread count would leave its hand-made waits hanging: the
// engine refuses, with the reason, instead.
TEST(EngineThreads, RefusesATeamSmallerThanAskedFor) {
  const Box box{6.0, 6.0};
  ModelParams m = tu::model(2e4, 0.7, 0.5);
  m.dt = 1e-3;
  Grains g = tu::random_gas(60, 6.0, 6.0, 3.0, 0.1, 3);
  Engine e(std::move(g), box, m, tu::options(2, 0.2));
  std::string what;
  omp_set_max_active_levels(1);
#pragma omp parallel num_threads(2)
#pragma omp single
  {
    try {
      e.advance(5);
    } catch (const std::exception& ex) {
      what = ex.what();
    }
  }
  EXPECT_NE(what.find("inside a parallel region"), std::string::npos) << what;
  e.advance(5);  // outside any region it runs
  EXPECT_EQ(e.step(), 5);
}
