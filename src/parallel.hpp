#pragma once
// Two-way parallelism for the library's large loops: the project's machines have two cores, so the work is
// split in two parts, the second on the helper thread. Small inputs stay on the calling thread, where handing
// work to the helper (microseconds when it is awake, tens of microseconds when it sleeps) would cost more
// than it saves.

#include <array>
#include <atomic>
#include <cstdint>
#include <exception>
#include <memory>
#include <new>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace rugosa::detail {

/// The library's second thread, kept from one parallel loop to the next. On virtual machines a thread start
/// and join cost 100 us or more (each wake-up is an interrupt to another processor), as much as the second
/// half of a large loop saves; the helper instead spins a while for its next task before it sleeps. One
/// process-wide helper, never destroyed (at exit it may be asleep, waiting for a task).
class Helper {
 public:
  static Helper& instance();
  /// Starts task(argument) on the helper and returns true, or returns false at once, starting nothing, when
  /// the helper is taken (by a task that is still running or waited for: a nested call, or another thread's;
  /// or for good, in a child process made by fork(), which has no helper). `task` must not throw.
  bool try_start(void (*task)(void*), void* argument);
  /// Waits for the task of the last try_start() that returned true, and frees the helper.
  void wait();

 private:
  Helper();
  [[noreturn]] void loop();
  std::atomic<bool> taken_{false};
  alignas(64) std::atomic<std::uint32_t> posted_{0};  // tasks posted so far
  alignas(64) std::atomic<std::uint32_t> done_{0};    // tasks ended so far
  void (*task_)(void*) = nullptr;
  void* argument_ = nullptr;
};

/// Returns when `value` equals `target`: spins for up to about 200 us, then sleeps on the atomic.
void spin_then_wait(const std::atomic<std::uint32_t>& value, std::uint32_t target);

/// Calls part(0) and part(1), concurrently when `parallel`: part(1) on the helper thread, or on a thread of
/// its own when the helper is taken. Rethrows the first exception after both ended.
template <typename Part>
void run_two_parts(bool parallel, Part&& part) {
  if (!parallel) {
    part(0);
    part(1);
    return;
  }
  std::exception_ptr second_error;
  auto second = [&] {
    try {
      part(1);
    } catch (...) {
      second_error = std::current_exception();
    }
  };
  using Second = decltype(second);
  Helper& helper = Helper::instance();
  const bool on_helper = helper.try_start([](void* s) { (*static_cast<Second*>(s))(); }, &second);
  std::thread spare;
  if (!on_helper) spare = std::thread(second);
  auto join = [&] { on_helper ? helper.wait() : spare.join(); };
  try {
    part(0);
  } catch (...) {
    join();
    throw;
  }
  join();
  if (second_error) std::rethrow_exception(second_error);
}

/// The meeting point of two threads between steps: the second to arrive lets the first go on. The first spins
/// a while before it sleeps, as the helper does (std::barrier, in libstdc++ 12, sleeps after 16 short spins,
/// and the wake-up is what costs).
class TwoThreadBarrier {
 public:
  void arrive_and_wait();

 private:
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<std::uint32_t> phase_{0};
};

/// Calls step(0) and step(1) for each step in turn, every step after both parts of the one before. With
/// `parallel`, the two parts run on two threads that wait for each other between steps: one hand-over to the
/// helper for all the steps. A step that throws skips that part's later steps; the first exception is
/// rethrown after both ended.
template <typename... Steps>
void run_two_parts_in_steps(bool parallel, Steps&&... steps) {
  if (!parallel) {
    ((steps(0), steps(1)), ...);
    return;
  }
  TwoThreadBarrier sync;
  std::array<std::exception_ptr, 2> errors;
  run_two_parts(true, [&](int part) {
    auto run = [&](auto& step) {
      if (!errors[part]) try {
          step(part);
        } catch (...) {
          errors[part] = std::current_exception();
        }
      sync.arrive_and_wait();  // also after a failure, so that the other part never waits forever
    };
    (run(steps), ...);
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

/// Part `part` (0 or 1) of [0, n) split in two halves: [0, n/2) or [n/2, n).
inline std::pair<std::size_t, std::size_t> half_of(std::size_t n, int part) {
  return {part == 0 ? 0 : n / 2, part == 0 ? n / 2 : n};
}

/// Calls body(first, last) on the two halves of [0, n), concurrently when n >= min_parallel.
template <typename Body>
void for_two_halves(std::size_t n, std::size_t min_parallel, Body&& body) {
  run_two_parts(n >= min_parallel, [&](int part) {
    const auto [first, last] = half_of(n, part);
    body(first, last);
  });
}

/// A stable counting sort of items 0 .. n-1 into `buckets` buckets: calls place(i, slot) with every item's slot in
/// bucket order (items of a bucket in their own order), two halves of the items on two threads when `parallel`.
/// key(i) < buckets. Both are called from both threads. Memory: two counts per bucket.
template <typename Key, typename Place>
void counting_sort(std::size_t n, std::size_t buckets, bool parallel, Key key, Place place) {
  std::vector<std::uint32_t> counts[2];
  run_two_parts(parallel, [&](int part) {
    counts[part].assign(buckets, 0);
    const auto [first, last] = half_of(n, part);
    for (std::size_t i = first; i < last; ++i) ++counts[part][key(i)];
  });
  std::uint32_t sum = 0;  // each bucket holds the first half's items, then the second's
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::uint32_t first = counts[0][b], second = counts[1][b];
    counts[0][b] = sum;
    counts[1][b] = sum + first;
    sum += first + second;
  }
  run_two_parts(parallel, [&](int part) {
    std::uint32_t* cursor = counts[part].data();
    const auto [first, last] = half_of(n, part);
    for (std::size_t i = first; i < last; ++i) place(i, cursor[key(i)]++);
  });
}

/// An allocator that leaves a trivial type uninitialised where a vector would value-initialise it (resize(n),
/// vector(n)), so that the threads that fill a large array touch its fresh pages first, in parallel, instead of
/// one thread's memset. Values must be written before they are read.
template <typename T>
struct UninitializedAllocator : std::allocator<T> {
  static_assert(std::is_trivially_default_constructible_v<T>);
  template <typename U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <typename U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

}  // namespace rugosa::detail
