#pragma once
// Heap accounting for the benchmarks: global operator new/delete are replaced in alloc_counter.cpp, so that a
// benchmark can read the peak of live heap bytes over a region of code.

#include <cstddef>

namespace rugosa::bench {

std::size_t live_heap_bytes();
// Starts a new peak measurement at the current live size; peak_heap_bytes() is then the highest live size since.
void reset_heap_peak();
std::size_t peak_heap_bytes();

}  // namespace rugosa::bench
