#include <rugosa/platform.hpp>

#include <cstdlib>
#include <unistd.h>

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#endif

namespace rugosa {

void tune_memory(char** argv) {
#if defined(__linux__) && defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  if (std::getenv("RUGOSA_DEFAULT_MALLOC") == nullptr) {
    ::mallopt(M_MMAP_MAX, 0);
    ::mallopt(M_TRIM_THRESHOLD, static_cast<int>(~0u >> 1));  // about 2 GiB: the largest value mallopt takes
  }
  if (std::getenv("GLIBC_TUNABLES") != nullptr || std::getenv("RUGOSA_NO_HUGE_PAGES") != nullptr) return;
  if (::setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 0) != 0) return;
  ::execv("/proc/self/exe", argv);
  ::unsetenv("GLIBC_TUNABLES");  // exec failed: carry on as we are
#else
  (void)argv;
#endif
}

}  // namespace rugosa
