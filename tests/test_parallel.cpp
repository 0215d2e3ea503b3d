#include "parallel.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <atomic>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using rugosa::detail::run_two_parts;
using rugosa::detail::run_two_parts_in_steps;

TEST(Parallel, TheSecondPartRunsOnOneKeptThread) {
  // A thread-local count goes on rising from call to call only on a thread that is kept between them; a
  // thread started per call would count 1 each time.
  thread_local int calls_here = 0;
  int most = 0;
  std::thread::id caller = std::this_thread::get_id(), second;
  for (int i = 0; i < 100; ++i)
    run_two_parts(true, [&](int part) {
      if (part == 0) return;
      most = ++calls_here;
      second = std::this_thread::get_id();
    });
  EXPECT_EQ(most, 100);
  EXPECT_NE(second, caller);
}

TEST(Parallel, NestedAndConcurrentCallsRunEveryPartOnce) {
  // The helper is taken by the outer call (nested) or by another caller (concurrent): those calls run their
  // second part on a thread of their own instead of waiting for the helper.
  std::atomic<int> parts{0};
  auto nested = [&] { run_two_parts(true, [&](int) { run_two_parts(true, [&](int) { ++parts; }); }); };
  nested();
  EXPECT_EQ(parts.load(), 4);
  parts = 0;
  std::vector<std::thread> callers;
  for (int t = 0; t < 4; ++t)
    callers.emplace_back([&] {
      for (int i = 0; i < 200; ++i) nested();
    });
  for (std::thread& t : callers) t.join();
  EXPECT_EQ(parts.load(), 4 * 200 * 4);
}

TEST(Parallel, ErrorsOfEitherPartComeOutAfterBothEnded) {
  std::atomic<bool> other_ended{false};
  EXPECT_THROW(run_two_parts(true,
                             [&](int part) {
                               if (part == 1) throw std::runtime_error("second");
                               other_ended = true;
                             }),
               std::runtime_error);
  EXPECT_TRUE(other_ended.load());
  other_ended = false;
  EXPECT_THROW(run_two_parts(true,
                             [&](int part) {
                               if (part == 0) throw std::logic_error("first");
                               std::this_thread::sleep_for(std::chrono::milliseconds(20));
                               other_ended = true;
                             }),
               std::logic_error);
  EXPECT_TRUE(other_ended.load());
  // The helper is free again.
  int ran = 0;
  run_two_parts(true, [&](int part) { ran += part + 1; });
  EXPECT_EQ(ran, 3);
}

TEST(Parallel, AChildOfForkDoesNotWaitForTheHelper) {
  // The child has the parent's memory but none of its other threads: a parallel call there must not hand its
  // second part to the helper, which does not exist in the child.
  run_two_parts(true, [](int) {});  // the helper exists
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::atomic<int> parts{0};
    run_two_parts(true, [&](int) { ++parts; });
    _exit(parts.load() == 2 ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(Parallel, StepsRunInOrderOnBothParts) {
  // Every step's two parts end before either part of the next step starts, with and without the second
  // thread.
  for (bool parallel : {false, true}) {
    std::mutex m;
    std::vector<std::string> log;
    auto step = [&](char name) {
      return [&, name](int part) {
        std::lock_guard lock(m);
        log.push_back(std::string(1, name) + std::to_string(part));
      };
    };
    auto a = step('a'), b = step('b'), c = step('c');
    run_two_parts_in_steps(parallel, a, b, c);
    ASSERT_EQ(log.size(), 6u) << parallel;
    for (std::size_t i = 0; i < log.size(); ++i) EXPECT_EQ(log[i][0], "abc"[i / 2]) << parallel << " " << i;
    EXPECT_NE(log[0], log[1]);
  }
}

TEST(Parallel, AFailingStepSkipsTheRestAndIsRethrown) {
  // Part 1 fails in the first step: its later steps are skipped, part 0 runs on through all its steps without
  // waiting forever, and the error comes out of the call.
  std::atomic<int> later_steps_of_part_1{0}, steps_of_part_0{0};
  auto first = [&](int part) {
    if (part == 1) throw std::runtime_error("part 1 failed");
    ++steps_of_part_0;
  };
  auto then = [&](int part) { part == 1 ? ++later_steps_of_part_1 : ++steps_of_part_0; };
  EXPECT_THROW(run_two_parts_in_steps(true, first, then, then), std::runtime_error);
  EXPECT_EQ(later_steps_of_part_1.load(), 0);
  EXPECT_EQ(steps_of_part_0.load(), 3);
  // Without the second thread the first error ends the call at once: count(0), count(1), first(0), then
  // first(1) throws and the last step never runs.
  int calls = 0;
  auto count = [&](int) { ++calls; };
  EXPECT_THROW(run_two_parts_in_steps(false, count, first, count), std::runtime_error);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(steps_of_part_0.load(), 4);
}

}  // namespace
