#include "mpctune/study/sweep.hpp"

#include "mpctune/config/config.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"
#include "mpctune/study/parallel.hpp"

namespace mpctune {
namespace {

/// The axes' values at grid index `index` (the last axis fastest).
std::vector<std::string> values_at(const std::vector<SweepAxis>& axes, std::size_t index) {
  std::vector<std::string> values(axes.size());
  for (std::size_t a = axes.size(); a-- > 0;) {
    const auto count = static_cast<std::size_t>(axes[a].count);
    values[a] = axes[a].value_text(static_cast<int>(index % count));
    index /= count;
  }
  return values;
}

std::vector<Override> overrides_at(const std::vector<Override>& fixed, const std::vector<SweepAxis>& axes,
                                   const std::vector<std::string>& values) {
  std::vector<Override> all = fixed;
  for (std::size_t a = 0; a < axes.size(); ++a) all.push_back({axes[a].key, values[a]});
  return all;
}

SweepRow run_point(const std::string& file, const std::string& text, const std::vector<Override>& fixed,
                   const std::vector<SweepAxis>& axes, std::size_t index) {
  SweepRow row;
  row.index = index;
  row.values = values_at(axes, index);
  std::optional<LoadedConfig> loaded;
  try {
    loaded = load_config(file, text, overrides_at(fixed, axes, row.values));
    const Study study = run_study(StudyCommand::kTune, loaded->config, false);
    row.verdict = study.verdict;
    row.reason = study.failure;
    if (study.mpc) row.prediction_horizon = study.mpc->prediction_horizon;
    if (study.tuning) row.min_prediction_horizon = study.tuning->min_prediction_horizon;
    if (study.closed_loop && study.closed_loop->scenarios.front().metrics) {  // none when it diverged
      const StepMetrics& m = *study.closed_loop->scenarios.front().metrics;
      row.overshoot = m.overshoot;
      row.settling_time_s = m.settling_time_s;
      row.peak_torque_Nm = m.peak_torque_Nm;
    }
  } catch (const Error& e) {
    row.error = loaded ? locate(e, loaded->source) : e;
    row.reason = row.error->what();
  } catch (const std::exception& e) {  // a bug: the row says so, the other points go on
    row.reason = std::string("internal error: ") + e.what();
  }
  return row;
}

}  // namespace

std::string SweepAxis::value_text(int i) const {
  if (count == 1) return format_number(start);
  const double t = static_cast<double>(i) / static_cast<double>(count - 1);
  // 12 significant digits: 0.6, not the 0.6000000000000001 that start + t (stop - start) gives.
  return format_number(i == count - 1 ? stop : start + t * (stop - start), kSweepDigits);
}

SweepAxis parse_sweep_axis(const std::string& key, const std::string& range) {
  const char* expected = "START:STOP:COUNT, two decimal numbers and a whole number >= 1 (e.g. 0.05:0.3:6)";
  const std::size_t a = range.find(':'), b = a == std::string::npos ? a : range.find(':', a + 1);
  if (b == std::string::npos || range.find(':', b + 1) != std::string::npos) {
    throw Error(ErrorKind::kInvalidInput, key, quoted(range), expected).at(kOverrideSource, 0);
  }
  std::string why;
  const auto start = parse_decimal(range.substr(0, a), &why);
  const auto stop = parse_decimal(range.substr(a + 1, b - a - 1), &why);
  const auto count = parse_whole(range.substr(b + 1), 1, static_cast<long long>(kMaxSweepPoints), &why);
  if (!start || !stop || !count) {
    throw Error(ErrorKind::kInvalidInput, key, quoted(range), expected).at(kOverrideSource, 0);
  }
  return {key, *start, *stop, static_cast<int>(*count)};
}

void run_sweep(const std::string& file, const std::string& text, const std::vector<Override>& fixed,
               const std::vector<SweepAxis>& axes, int jobs, const std::function<void(const SweepRow&)>& on_row) {
  if (axes.empty()) throw Error(ErrorKind::kInvalidInput, "--set", "no KEY=START:STOP:COUNT", "at least one swept key");
  // A key swept twice would give two columns of one name; a key both swept and set would lose
  // one of its values. Keys overlap when one is the other or holds it (plant.A and plant.A[0][1]).
  const auto overlap = [](const std::string& a, const std::string& b) {
    return key_path_within(a, b) || key_path_within(b, a);
  };
  for (std::size_t i = 0; i < axes.size(); ++i) {
    for (std::size_t j = i + 1; j < axes.size(); ++j) {
      if (overlap(axes[i].key, axes[j].key)) {
        throw Error(ErrorKind::kInvalidInput, axes[j].key,
                    "swept again" + (axes[i].key == axes[j].key ? std::string() : " (within " + axes[i].key + ")"),
                    "each key swept once")
            .at(kOverrideSource, 0);
      }
    }
    for (const Override& f : fixed) {
      if (overlap(axes[i].key, f.key)) {
        throw Error(ErrorKind::kInvalidInput, f.key,
                    "a value " + quoted(f.value) + " for a key that is swept" +
                        (axes[i].key == f.key ? std::string() : " (" + axes[i].key + ")"),
                    "a key either swept (KEY=START:STOP:COUNT) or set (KEY=VALUE), not both")
            .at(kOverrideSource, 0);
      }
    }
  }
  check_jobs(jobs);
  std::size_t points = 1;
  for (const SweepAxis& axis : axes) {
    points *= static_cast<std::size_t>(axis.count);
    if (points > kMaxSweepPoints) {
      throw Error(ErrorKind::kInvalidInput, "--set",
                  "a grid of more than " + std::to_string(kMaxSweepPoints) + " points",
                  "at most " + std::to_string(kMaxSweepPoints));
    }
  }
  // The config with every axis at its start must load: a key that does not exist, or a file
  // that is wrong whatever the swept values, stops the sweep before it starts.
  expect_no_schedule(load_config(file, text, overrides_at(fixed, axes, values_at(axes, 0))), "sweep");

  // The points on `jobs` threads, the rows handed on in grid order with at most 4 jobs held.
  for_each_in_order(
      points, jobs, [&](std::size_t index) { return run_point(file, text, fixed, axes, index); },
      [&](std::size_t, const SweepRow& row) { on_row(row); });
}

}  // namespace mpctune
