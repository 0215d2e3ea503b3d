#pragma once
/// \file platform.hpp
/// Process-level tuning for programs built on rugosa (the CLI and the benchmarks).

namespace rugosa {

/// Tunes glibc's allocator for programs that make and drop arrays of hundreds of MiB. Call first thing in main().
///
/// - Re-executes the program once with the `glibc.malloc.hugetlb=1` tunable (transparent huge pages for malloc),
///   unless GLIBC_TUNABLES or RUGOSA_NO_HUGE_PAGES is set. On virtual machines every 4 KiB first-touch fault is
///   expensive, and huge pages remove most of them.
/// - Serves large blocks from the heap instead of fresh mmap() regions, and keeps freed memory for reuse
///   (`M_MMAP_MAX` 0, `M_TRIM_THRESHOLD` 2 GiB), unless RUGOSA_DEFAULT_MALLOC is set. Otherwise every array
///   above glibc's 32 MiB mmap limit comes back from the kernel zeroed, page by page, each time it is made.
///
/// Both are measured in docs/benchmarks.md. Returns normally when either is not possible.
void tune_memory(char** argv);

}  // namespace rugosa
