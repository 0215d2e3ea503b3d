// Scratch outputs removed on SIGINT, SIGTERM and SIGHUP. The handler may run at any point of any thread, so it uses
// only async-signal-safe calls (open, getdents64, unlinkat, close) on paths copied into fixed slots beforehand.

#include "io/scratch_registry.hpp"

#include <rugosa/io.hpp>

#include <atomic>
#include <csignal>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace rugosa {
namespace {

constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;

// state: 0 free, 1 being written, 2 holds a live path.
struct Slot {
  std::atomic<int> state{0};
  char path[kPathMax];
};
Slot slots[kSlots];

// Removes everything inside the open folder `dir` (depth-limited: rugosa's folders are two deep).
void remove_inside(int dir, int depth) {
  alignas(8) char buffer[4096];
  for (;;) {
    const long n = ::syscall(SYS_getdents64, dir, buffer, sizeof buffer);
    if (n <= 0) return;
    bool removed_any = false;
    for (long at = 0; at < n;) {
      struct Entry {
        ino64_t ino;
        off64_t off;
        unsigned short reclen;
        unsigned char type;
        char name[1];
      };
      const Entry* e = reinterpret_cast<const Entry*>(buffer + at);
      at += e->reclen;
      if (std::strcmp(e->name, ".") == 0 || std::strcmp(e->name, "..") == 0) continue;
      if (::unlinkat(dir, e->name, 0) == 0) {
        removed_any = true;
        continue;
      }
      if (depth > 0) {
        const int sub = ::openat(dir, e->name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (sub >= 0) {
          remove_inside(sub, depth - 1);
          ::close(sub);
        }
      }
      if (::unlinkat(dir, e->name, AT_REMOVEDIR) == 0) removed_any = true;
    }
    // Entries were removed under the listing: start it again from the top.
    if (removed_any) ::lseek(dir, 0, SEEK_SET);
  }
}

void remove_path(const char* path) {
  if (::unlink(path) == 0) return;
  const int dir = ::open(path, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (dir < 0) return;
  remove_inside(dir, 8);
  ::close(dir);
  ::rmdir(path);
}

extern "C" void on_interrupt(int signal) {
  for (Slot& s : slots)
    if (s.state.load(std::memory_order_acquire) == 2) remove_path(s.path);
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

}  // namespace

void io_detail::remember_scratch(const std::string& path) {
  if (path.size() >= kPathMax) return;
  for (Slot& s : slots) {
    int free = 0;
    if (!s.state.compare_exchange_strong(free, 1, std::memory_order_acq_rel)) continue;
    std::memcpy(s.path, path.c_str(), path.size() + 1);
    s.state.store(2, std::memory_order_release);
    return;
  }
}

void io_detail::forget_scratch(const std::string& path) {
  for (Slot& s : slots) {
    if (s.state.load(std::memory_order_acquire) != 2 || path != s.path) continue;
    s.state.store(0, std::memory_order_release);
    return;
  }
}

void remove_scratch_on_interrupt() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(signal, &action, nullptr);
}

}  // namespace rugosa
