#pragma once
/// \file platform.hpp
/// Process-level tuning for programs built on rugosa (the CLI and the benchmarks).

namespace rugosa {

/// Re-executes the program once with glibc's `glibc.malloc.hugetlb=1` tunable (transparent huge pages for
/// malloc), unless GLIBC_TUNABLES is already set. Large meshes touch hundreds of MiB of fresh memory; on
/// virtual machines every 4 KiB first-touch fault is expensive, and huge pages remove most of them (measured in
/// docs/benchmarks.md). Returns normally when re-executing is not possible. Call first thing in main().
void prefer_huge_pages(char** argv);

}  // namespace rugosa
