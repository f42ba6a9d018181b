#pragma once
// A step counter one thread publishes and others wait for: lighter than a barrier when only
// a neighbour's progress matters (the step loop's halo hand-over).
#include <atomic>
#include <cstdint>
#include <thread>

namespace chute {

struct alignas(64) StepFlag {  // one cache line each, so flags of different threads never share one
  std::atomic<std::int64_t> step{0};
  void publish(std::int64_t s) { step.store(s, std::memory_order_release); }
  // Spins briefly (the partner is usually microseconds away), then yields the core: on a
  // loaded machine the partner may be waiting for it.
  void wait_for(std::int64_t s) const {
    for (int k = 0; step.load(std::memory_order_acquire) < s; ++k) {
      if (k < 2000) {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
      } else {
        std::this_thread::yield();
      }
    }
  }
};

}  // namespace chute
