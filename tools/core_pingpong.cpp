// Measures how far apart the machine's first two cores are: two threads, pinned to CPUs 0 and 1, pass one cache
// line back and forth; prints the mean round trip. On this project's VMs it was 100-110 ns at times and 400-460 ns
// at others (the host moves the vCPUs), which is why benchmarks that hand data between two threads vary so much
// (docs/benchmarks.md, roughness measures, session 16). Not built by CMake:
//   g++ -O2 -std=c++20 tools/core_pingpong.cpp -pthread -o /tmp/core_pingpong && /tmp/core_pingpong

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

namespace {

void pin_to(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

}  // namespace

int main() {
  constexpr int kRounds = 200000;
  std::atomic<int> turn{0};  // odd: the second thread's move, even: the first's
  std::thread second([&] {
    pin_to(1);
    for (int i = 0; i < kRounds; ++i) {
      while (turn.load(std::memory_order_acquire) != 2 * i + 1) {
      }
      turn.store(2 * i + 2, std::memory_order_release);
    }
  });
  pin_to(0);
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kRounds; ++i) {
    turn.store(2 * i + 1, std::memory_order_release);
    while (turn.load(std::memory_order_acquire) != 2 * i + 2) {
    }
  }
  const auto end = std::chrono::steady_clock::now();
  second.join();
  std::printf("round trip between CPUs 0 and 1: %.1f ns\n",
              std::chrono::duration<double, std::nano>(end - start).count() / kRounds);
}
