// The shared parallel-for (study/parallel.hpp): results in index order whatever the number of
// threads and however long each index takes, a worker's exception reaching the caller as it was
// thrown, and the one rule for a --jobs value.
#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "mpctune/core/error.hpp"
#include "mpctune/study/parallel.hpp"

namespace mpctune {
namespace {

// The early indices take longest, so on several threads the later ones finish first: the
// results must still come in index order, on the calling thread.
TEST(Parallel, ResultsComeInIndexOrderOnAnyNumberOfJobs) {
  const std::thread::id caller = std::this_thread::get_id();
  for (int jobs : {1, 2, 3, 8}) {
    for (std::size_t count : {std::size_t{0}, std::size_t{5}, std::size_t{40}}) {
      std::vector<std::size_t> indices;
      std::vector<int> values;
      for_each_in_order(
          count, jobs,
          [&](std::size_t i) {
            std::this_thread::sleep_for(std::chrono::microseconds(i < 4 ? 3000 : 10));
            return static_cast<int>(i * i);
          },
          [&](std::size_t i, int v) {
            EXPECT_EQ(std::this_thread::get_id(), caller);
            indices.push_back(i);
            values.push_back(v);
          });
      ASSERT_EQ(indices.size(), count) << jobs;
      for (std::size_t i = 0; i < count; ++i) {
        EXPECT_EQ(indices[i], i) << jobs;
        EXPECT_EQ(values[i], static_cast<int>(i * i)) << jobs;
      }
      EXPECT_EQ(map_in_order(count, jobs, [](std::size_t i) { return std::to_string(i); }).size(), count);
    }
  }
  const std::vector<std::string> mapped = map_in_order(6, 3, [](std::size_t i) { return std::string(i, 'x'); });
  for (std::size_t i = 0; i < mapped.size(); ++i) EXPECT_EQ(mapped[i], std::string(i, 'x'));
}

// The first index whose work throws is the one the caller hears of, as it was thrown (the same
// Error: kind, field, value, text), after every index before it and none after.
TEST(Parallel, AWorkersErrorReachesTheCallerAsItWasThrown) {
  for (int jobs : {1, 2, 3}) {
    std::vector<std::size_t> handed;
    try {
      for_each_in_order(
          30, jobs,
          [](std::size_t i) {
            if (i == 12 || i == 7)
              throw Error(ErrorKind::kInfeasible, "robustness.inertia", std::to_string(i), "a run");
            std::this_thread::sleep_for(std::chrono::microseconds(i < 7 ? 2000 : 10));
            return i;
          },
          [&](std::size_t i, std::size_t) { handed.push_back(i); });
      ADD_FAILURE() << "no error on " << jobs << " jobs";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInfeasible);
      EXPECT_EQ(e.field(), "robustness.inertia");
      EXPECT_EQ(e.value(), "7");
      EXPECT_STREQ(e.what(), Error(ErrorKind::kInfeasible, "robustness.inertia", "7", "a run").what());
    }
    EXPECT_EQ(handed, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6})) << jobs;
    // Any other exception keeps its type too; and one from on_result stops the workers.
    EXPECT_THROW(
        for_each_in_order(
            9, jobs, [](std::size_t i) -> int { throw std::out_of_range(std::to_string(i)); }, [](std::size_t, int) {}),
        std::out_of_range);
    EXPECT_THROW(for_each_in_order(
                     50, jobs, [](std::size_t i) { return i; },
                     [](std::size_t i, std::size_t) {
                       if (i == 3) throw std::runtime_error("on_result");
                     }),
                 std::runtime_error);
  }
}

TEST(Parallel, TheJobCountRule) {
  for (int bad : {0, -1, kMaxJobs + 1}) {
    try {
      check_jobs(bad);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
      EXPECT_EQ(e.field(), "--jobs");
      EXPECT_EQ(e.value(), "'" + std::to_string(bad) + "'");
    }
    EXPECT_THROW(for_each_in_order(
                     3, bad, [](std::size_t i) { return i; }, [](std::size_t, std::size_t) {}),
                 Error);
  }
  for (const char* bad : {"", "0", "00", "-1", "abc", "1.5", "2x", " 2", "1025", "99999999999999"}) {
    try {
      parse_jobs(bad);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "--jobs") << bad;
      EXPECT_EQ(e.value(), "'" + std::string(bad) + "'") << bad;
    }
  }
  EXPECT_EQ(parse_jobs("3"), 3);
  EXPECT_EQ(parse_jobs("1024"), 1024);
  EXPECT_GE(parse_jobs(std::nullopt), 1);  // no --jobs: every core
  EXPECT_LE(parse_jobs(std::nullopt), kMaxJobs);
}

}  // namespace
}  // namespace mpctune
