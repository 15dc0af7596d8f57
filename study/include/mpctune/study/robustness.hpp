// The robustness study of tune, verify and sim (docs/design.md §2.12): the nominal step run on
// plants and controllers other than the design's (Monte Carlo over inertia and damping, the
// corners of that box, a computation delay, measurement noise, float gains), the largest
// inertia error that still meets the spec, and the stability margins of the nominal loop.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mpctune/config/config.hpp"
#include "mpctune/core/design.hpp"
#include "mpctune/core/margins.hpp"
#include "mpctune/study/closed_loop.hpp"

namespace mpctune {

/// One run of the robustness study: the nominal scenario on a perturbed plant.
struct RobustRun {
  double inertia_scale = 1.0, damping_scale = 1.0;  ///< the true J and b over the design's
  std::uint32_t noise_seed = 0;                     ///< the run's measurement noise
  std::optional<StepMetrics> metrics;               ///< none when the run diverged
  bool diverged = false;
  bool meets_spec = false;  ///< within the nominal run's allowance; without one, not diverged
};

/// Order statistics of the runs: the worst (largest) and the 95th percentile by nearest rank
/// (the ceil(0.95 n)-th smallest of n). A settling time is unset when that run did not settle.
struct RobustStatistics {
  /// A diverged run's overshoot and settling time count as infinite: a statistic that falls on
  /// one is unset.
  std::optional<double> worst_overshoot, p95_overshoot;
  std::optional<double> worst_settling_time_s, p95_settling_time_s;
  int unsettled = 0;  ///< runs without a settling time, the diverged ones too (then the worst is unset)
  int diverged = 0;   ///< runs that diverged
};

struct RobustnessReport {
  RobustnessOptions options;
  bool float_scalar = false;       ///< the runs' controller computes in float
  std::vector<RobustRun> samples;  ///< Monte Carlo, in sample order
  std::vector<RobustRun> corners;  ///< (J-, b-), (J+, b-), (J-, b+), (J+, b+) of the box's varied axes
  int samples_passed = 0, corners_passed = 0;
  std::optional<RobustStatistics> sample_statistics;  ///< over the samples (none without)
  std::optional<RobustStatistics> all_statistics;     ///< over the samples and the corners
  /// Shaft plants: the largest fractions d such that J (1 - d) and J (1 + d) still meet the spec
  /// (the boundary bisection finds between the nominal and 90 %, 0.9 when 90 % does, 0 when
  /// the nominal plant itself fails), in the runs' conditions without noise.
  std::optional<double> inertia_error_below, inertia_error_above;
  StabilityMargins margins;
  std::string failure;  ///< why not every run meets the spec ("" when all do)
};

/// The k-th run's perturbation (k counts the samples first, then the corners): J and b scale
/// factors uniform in [1 - inertia, 1 + inertia] and [1 - damping, 1 + damping], and a noise
/// seed, from mt19937 seeded by std::seed_seq{seed, k} (both fully specified by the standard)
/// and mapped to [0, 1) by hand from 53 bits, so the same bytes come out on every library.
RobustRun perturbation(const RobustnessOptions& options, std::uint32_t run_index);

/// Runs the robustness: section of `config` on `gain` (nominal: the config's nominal run, for
/// its allowance), the runs on `jobs` threads (for_each_in_order, mpctune/study/parallel.hpp):
/// the report is the same for any number of jobs. Throws Error for invalid input (a run's
/// Error as the run threw it, and check_jobs' for `jobs`).
RobustnessReport run_robustness(const Config& config, const Design& design, const MpcGain& gain,
                                const ClosedLoopReport& nominal, const Progress& progress = {}, int jobs = 1);

}  // namespace mpctune
