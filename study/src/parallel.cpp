#include "mpctune/study/parallel.hpp"

#include <charconv>

#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"

namespace mpctune {
namespace {

constexpr const char* kJobsExpected = "a whole number of threads from 1 to 1024 (default: every core)";
static_assert(kMaxJobs == 1024, "kJobsExpected names kMaxJobs");

}  // namespace

void check_jobs(int jobs) {
  if (jobs < 1 || jobs > kMaxJobs) throw Error(ErrorKind::kInvalidInput, "--jobs", quoted(std::to_string(jobs)), kJobsExpected);
}

int parse_jobs(const std::optional<std::string>& text) {
  if (!text) return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, static_cast<unsigned>(kMaxJobs)));
  int jobs = 0;
  const char* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, jobs);
  if (text->empty() || ec != std::errc() || ptr != end || jobs < 1 || jobs > kMaxJobs) {
    throw Error(ErrorKind::kInvalidInput, "--jobs", quoted(*text), kJobsExpected);
  }
  return jobs;
}

}  // namespace mpctune
