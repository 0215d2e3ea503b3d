#include "parallel.hpp"

#include <gtest/gtest.h>
#include <atomic>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using rugosa::detail::run_two_parts_in_steps;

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
