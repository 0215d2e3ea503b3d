#pragma once
// Two-way parallelism for the library's large loops: the project's machines have two cores, so the work is split
// in two parts, the second on its own thread. Small inputs stay on the calling thread, where a thread start
// (tens of microseconds) would cost more than it saves.

#include <array>
#include <barrier>
#include <cstdint>
#include <exception>
#include <memory>
#include <new>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace rugosa::detail {

/// Calls part(0) and part(1), concurrently when `parallel`. Rethrows the first exception after both ended.
template <typename Part>
void run_two_parts(bool parallel, Part&& part) {
  if (!parallel) {
    part(0);
    part(1);
    return;
  }
  std::exception_ptr second_error;
  std::thread second([&] {
    try {
      part(1);
    } catch (...) {
      second_error = std::current_exception();
    }
  });
  try {
    part(0);
  } catch (...) {
    second.join();
    throw;
  }
  second.join();
  if (second_error) std::rethrow_exception(second_error);
}

/// Calls step(0) and step(1) for each step in turn, every step after both parts of the one before. With
/// `parallel`, the two parts run on two threads that wait for each other between steps: one thread start for
/// all the steps. A step that throws skips that part's later steps; the first exception is rethrown after
/// both ended.
template <typename... Steps>
void run_two_parts_in_steps(bool parallel, Steps&&... steps) {
  if (!parallel) {
    ((steps(0), steps(1)), ...);
    return;
  }
  std::barrier sync(2);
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
