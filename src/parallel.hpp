#pragma once
// Two-way parallelism for the library's large loops: the project's machines have two cores, so the work is split
// in two parts, the second on its own thread. Small inputs stay on the calling thread, where a thread start
// (tens of microseconds) would cost more than it saves.

#include <exception>
#include <thread>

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

/// Calls body(first, last) on the two halves of [0, n), concurrently when n >= min_parallel.
template <typename Body>
void for_two_halves(std::size_t n, std::size_t min_parallel, Body&& body) {
  run_two_parts(n >= min_parallel, [&](int part) { part == 0 ? body(std::size_t{0}, n / 2) : body(n / 2, n); });
}

}  // namespace rugosa::detail
