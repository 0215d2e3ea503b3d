#include "parallel.hpp"

#include <pthread.h>
#include <chrono>

namespace rugosa::detail {

namespace {
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

std::atomic<Helper*> running_helper{nullptr};  // set once the helper's thread runs
}  // namespace

void spin_then_wait(const std::atomic<std::uint32_t>& value, std::uint32_t target) {
  // The spin covers the gap between two steps, or two loops, of one computation; after it the thread sleeps,
  // so that an idle helper costs nothing.
  using Clock = std::chrono::steady_clock;
  constexpr auto kSpin = std::chrono::microseconds(200);
  Clock::time_point give_up{};
  for (unsigned i = 1;; ++i) {
    if (value.load(std::memory_order_acquire) == target) return;
    cpu_relax();
    if (i % 64 == 0) {  // the clock costs tens of nanoseconds: read it now and then
      const Clock::time_point now = Clock::now();
      if (i == 64)
        give_up = now + kSpin;
      else if (now > give_up)
        break;
    }
  }
  for (std::uint32_t seen; (seen = value.load(std::memory_order_acquire)) != target;)
    value.wait(seen, std::memory_order_acquire);
}

Helper& Helper::instance() {
  static Helper* const helper = new Helper;  // never destroyed, see the class comment
  return *helper;
}

Helper::Helper() {
  std::thread([this] { loop(); }).detach();  // on failure the exception leaves nothing behind
  running_helper.store(this);
  // A child of fork() has the memory of the helper but not its thread: it must never wait for it.
  ::pthread_atfork(nullptr, nullptr, [] {
    if (Helper* helper = running_helper.load()) helper->taken_.store(true);
  });
}

bool Helper::try_start(void (*task)(void*), void* argument) {
  if (taken_.exchange(true, std::memory_order_acquire)) return false;
  task_ = task;
  argument_ = argument;
  posted_.store(posted_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  posted_.notify_one();
  return true;
}

void Helper::wait() {
  spin_then_wait(done_, posted_.load(std::memory_order_relaxed));
  taken_.store(false, std::memory_order_release);
}

void Helper::loop() {
  for (std::uint32_t next = 1;; ++next) {
    spin_then_wait(posted_, next);
    task_(argument_);
    done_.store(next, std::memory_order_release);
    done_.notify_one();
  }
}

void TwoThreadBarrier::arrive_and_wait() {
  const std::uint32_t phase = phase_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) == 1) {  // the second: reset, then let the first go
    arrived_.store(0, std::memory_order_relaxed);
    phase_.store(phase + 1, std::memory_order_release);
    phase_.notify_one();
    return;
  }
  spin_then_wait(phase_, phase + 1);
}

}  // namespace rugosa::detail
