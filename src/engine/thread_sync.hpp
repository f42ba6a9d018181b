#pragma once
// Synchronisation of the step loop's threads. Both wait by spinning briefly (the partner is
// usually microseconds away), then by yielding the core, whatever OMP_WAIT_POLICY says: a
// passive OpenMP barrier sleeps in the kernel and costs tens of microseconds per step to wake,
// an active one starves a partner that has no core of its own on a loaded machine.
#include <atomic>
#include <cstdint>
#include <thread>

namespace chute {

namespace detail {
template <class Done>
void spin_then_yield(Done&& done) {
  for (int k = 0; !done(); ++k) {
    if (k < 2000) {
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    } else {
      std::this_thread::yield();
    }
  }
}
}  // namespace detail

// A step counter one thread publishes and others wait for: lighter than a barrier when only
// a neighbour's progress matters (the halo hand-over).
struct alignas(64) StepFlag {  // one cache line each, so flags of different threads never share one
  std::atomic<std::int64_t> step{0};
  void publish(std::int64_t s) { step.store(s, std::memory_order_release); }
  void wait_for(std::int64_t s) const {
    detail::spin_then_yield([&] { return step.load(std::memory_order_acquire) >= s; });
  }
};

// A reusable barrier for `n` threads (generation counting). The last to arrive opens it; its
// acquire-release increment and the release of the generation make every thread's writes
// before the barrier visible to every thread after it.
class StepBarrier {
 public:
  void reset(int n) {
    n_ = n;
    count_.store(0, std::memory_order_relaxed);
  }
  void wait() {
    if (n_ == 1) return;
    const int g = gen_.load(std::memory_order_acquire);
    if (count_.fetch_add(1, std::memory_order_acq_rel) == n_ - 1) {
      count_.store(0, std::memory_order_relaxed);
      gen_.store(g + 1, std::memory_order_release);
    } else {
      detail::spin_then_yield([&] { return gen_.load(std::memory_order_acquire) != g; });
    }
  }

 private:
  alignas(64) std::atomic<int> count_{0};
  alignas(64) std::atomic<int> gen_{0};
  int n_ = 1;
};

}  // namespace chute
