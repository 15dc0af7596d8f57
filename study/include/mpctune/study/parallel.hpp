// mpctune::study: work over indices on several threads with the results handed on in index
// order, so that what comes out does not depend on the number of threads (the sweep's points,
// the robustness study's runs), and the one rule for a number of threads (--jobs).
#pragma once

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace mpctune {

/// Most threads one run may ask for.
inline constexpr int kMaxJobs = 1024;

/// Throws Error (kInvalidInput, field --jobs) unless 1 <= jobs <= kMaxJobs.
void check_jobs(int jobs);

/// A --jobs value: none (the option not given) is every core (std::thread::hardware_concurrency,
/// at least 1, at most kMaxJobs), else a whole number from 1 to kMaxJobs. Throws Error
/// (kInvalidInput, field --jobs) naming `text` otherwise (an empty text too).
int parse_jobs(const std::optional<std::string>& text);

/// Calls work(i) for every i in [0, count) on min(jobs, count) threads and on_result(i, result)
/// on the calling thread, once per index, in index order, as the results come; a thread waits
/// while it is more than 4 jobs indices ahead of the results handed on, so at most that many
/// are held. When work(i) throws, the exception reaches the caller as it was thrown (the same
/// Error), once every index before i has been handed on, and no later index is handed on; an
/// exception from on_result likewise. Either way every thread has stopped by then. Throws
/// check_jobs' Error before any work.
template <class Work, class OnResult>
void for_each_in_order(std::size_t count, int jobs, const Work& work, const OnResult& on_result) {
  check_jobs(jobs);
  using Result = std::decay_t<std::invoke_result_t<const Work&, std::size_t>>;
  struct Done {
    std::optional<Result> result;
    std::exception_ptr error;
  };
  const std::size_t window = 4 * static_cast<std::size_t>(jobs);
  std::mutex mutex;
  std::condition_variable changed;
  std::map<std::size_t, Done> done;
  std::size_t next_index = 0, next_out = 0;
  bool stop = false;
  auto worker = [&] {
    for (;;) {
      std::size_t index;
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return stop || next_index >= count || next_index < next_out + window; });
        if (stop || next_index >= count) return;
        index = next_index++;
      }
      Done d;
      try {
        d.result.emplace(work(index));
      } catch (...) {
        d.error = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        done.emplace(index, std::move(d));
      }
      changed.notify_all();
    }
  };
  std::vector<std::thread> threads;
  const auto finish = [&] {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    changed.notify_all();
    for (std::thread& t : threads) t.join();
  };
  try {
    const std::size_t n = std::min(static_cast<std::size_t>(jobs), count);
    for (std::size_t j = 0; j < n; ++j) threads.emplace_back(worker);
    while (next_out < count) {  // next_out changes on this thread only
      std::unique_lock<std::mutex> lock(mutex);
      changed.wait(lock, [&] { return done.count(next_out) > 0; });
      Done d = std::move(done.at(next_out));
      done.erase(next_out);
      lock.unlock();
      if (d.error) std::rethrow_exception(d.error);
      on_result(next_out, std::move(*d.result));
      lock.lock();
      ++next_out;
      lock.unlock();
      changed.notify_all();
    }
  } catch (...) {
    finish();
    throw;
  }
  finish();
}

/// work(i) for every i in [0, count) on `jobs` threads (for_each_in_order), the results in
/// index order.
template <class Work>
auto map_in_order(std::size_t count, int jobs, const Work& work)
    -> std::vector<std::decay_t<std::invoke_result_t<const Work&, std::size_t>>> {
  std::vector<std::decay_t<std::invoke_result_t<const Work&, std::size_t>>> out;
  out.reserve(count);
  for_each_in_order(count, jobs, work,
                    [&](std::size_t, auto&& result) { out.push_back(std::forward<decltype(result)>(result)); });
  return out;
}

}  // namespace mpctune
