#include "mpctune/study/parallel.hpp"

#include <climits>

#include "mpctune/config/config.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"

namespace mpctune {
namespace {

constexpr const char* kJobsExpected = "a whole number of threads from 1 to 1024 (default: every core)";
static_assert(kMaxJobs == 1024, "kJobsExpected names kMaxJobs");

/// Throws the --jobs error naming `text` (the value as given) unless 1 <= jobs <= kMaxJobs.
void require_jobs(bool parsed, int jobs, const std::string& text) {
  if (!parsed || jobs < 1 || jobs > kMaxJobs)
    throw Error(ErrorKind::kInvalidInput, "--jobs", quoted(text), kJobsExpected);
}

}  // namespace

void check_jobs(int jobs) { require_jobs(true, jobs, std::to_string(jobs)); }

int parse_jobs(const std::optional<std::string>& text) {
  if (!text)
    return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, static_cast<unsigned>(kMaxJobs)));
  std::string why;
  const std::optional<long long> jobs = parse_whole(*text, 1, kMaxJobs, &why);  // the config's whole numbers
  require_jobs(jobs.has_value(), static_cast<int>(jobs.value_or(0)), *text);
  return static_cast<int>(*jobs);
}

}  // namespace mpctune
