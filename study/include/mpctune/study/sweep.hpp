// mpctune::study: a sweep, the whole chain (design, weights, closed loop, verdict: `tune`) at
// every point of a grid over config keys, on several threads, the rows handed back in grid
// order as they come, so that memory stays flat in the grid size.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mpctune/config/config.hpp"
#include "mpctune/study/study.hpp"

namespace mpctune {

/// Significant digits of a swept value between the ends (the ends are kept as given).
inline constexpr int kSweepDigits = 12;

/// One swept key: `count` values evenly spaced from `start` to `stop` (start alone for 1),
/// each rounded to kSweepDigits significant digits.
struct SweepAxis {
  std::string key;  ///< a config key path, as for Override
  double start = 0.0;
  double stop = 0.0;
  int count = 1;
  /// The i-th value as the text the config reads (the shortest that reads back exactly).
  std::string value_text(int i) const;
};

/// Most points one sweep may have: its rows are streamed in flat memory, and at about 0.5 ms a
/// point on 2 threads a million take some 8 minutes.
inline constexpr std::size_t kMaxSweepPoints = 1000000;

/// Most cells of a sweep's feasibility map (--plot): one dot and label each, all held in memory
/// and drawn; a map of 100 by 100 is already past reading.
inline constexpr std::size_t kMaxMapCells = 10000;

/// Reads "START:STOP:COUNT" (the value of a swept --set) for `key`; throws Error about `key`.
SweepAxis parse_sweep_axis(const std::string& key, const std::string& range);

/// What one point came to.
struct SweepRow {
  std::size_t index = 0;            ///< in grid order: the last axis varies fastest
  std::vector<std::string> values;  ///< one per axis, as the config read them
  /// The verdict, or unset when the point's config is invalid input (`error` says why) or the
  /// point met an internal error (neither set; `reason` says what).
  std::optional<Verdict> verdict;
  std::optional<Error> error;
  std::string reason;  ///< the failure or the error message; "" on a pass
  std::optional<int> prediction_horizon;
  std::optional<int> min_prediction_horizon;  ///< when the tuner found Np out of reach
  std::optional<double> overshoot;            ///< of the nominal scenario
  std::optional<double> settling_time_s;
  std::optional<double> peak_torque_Nm;
};

/// Runs `tune` at every point of the grid of `axes` on `jobs` threads (for_each_in_order,
/// mpctune/study/parallel.hpp), each point the config `text` of `file` with `fixed` and then the
/// point's values set. `on_row` is called on the calling thread, once per point, in grid order.
/// An invalid point is a row, never an error. Throws Error (kInvalidInput) before any point runs
/// when the axes are invalid (no axis, a count below 1, more than kMaxSweepPoints points), when
/// check_jobs refuses `jobs`, or when the config does not load with every axis at its start.
void run_sweep(const std::string& file, const std::string& text, const std::vector<Override>& fixed,
               const std::vector<SweepAxis>& axes, int jobs, const std::function<void(const SweepRow&)>& on_row);

}  // namespace mpctune
