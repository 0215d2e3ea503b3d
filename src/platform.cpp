#include <rugosa/platform.hpp>

#include <cstdlib>
#include <unistd.h>

namespace rugosa {

void prefer_huge_pages(char** argv) {
#if defined(__linux__) && defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  if (std::getenv("GLIBC_TUNABLES") != nullptr || std::getenv("RUGOSA_NO_HUGE_PAGES") != nullptr) return;
  if (::setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 0) != 0) return;
  ::execv("/proc/self/exe", argv);
  ::unsetenv("GLIBC_TUNABLES");  // exec failed: carry on as we are
#else
  (void)argv;
#endif
}

}  // namespace rugosa
