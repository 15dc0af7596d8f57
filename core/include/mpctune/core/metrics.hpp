// Step-response metrics exactly as docs/design.md §2.11 defines them.
#pragma once

#include <optional>
#include <string>

#include "mpctune/core/simulation.hpp"

namespace mpctune {

/// A settling (or sync) time counts only when the response stays within its band from then to
/// the end of the run, and that stretch is at least this share of the run: the run must show
/// the response settled, not merely inside the band at its last samples.
constexpr double kSettledShare = 0.25;
/// Times are judged in samples. A time counts as the number of whole samples k with k T at most
/// the time, where a time within this share of k T counts as k samples: 0.7 s at T = 0.01 s is
/// 70 samples, although 70 * 0.01 reads 0.7000000000000001 in binary.
constexpr double kSampleTimeSlack = 1e-9;

/// The whole samples of T within `time_s` (time_s / T rounded down, within kSampleTimeSlack).
long samples_within(double time_s, double T);

/// Whether a time a run measured (a sample k T) is within `allowed_s`, in samples.
bool within_samples(double measured_s, double allowed_s, double T);

/// What the reports say in place of a settling time when there is none.
constexpr const char* kNotSettledText = "not settled within the run";

/// "settling 0.32 s" with `digits` significant digits, or kNotSettledText when there is none.
std::string settling_text(const std::optional<double>& settling_time_s, int digits);

struct StepMetrics {
  double overshoot = 0.0;                 ///< max(0, max sign(D)(y - w)) / |D|, D = w - y_0
  std::optional<double> settling_time_s;  ///< T * first k after which |y - w| <= band |D| (kSettledShare)
  std::optional<double> rise_time_s;      ///< from 10 % to 90 % of the step
  double peak_torque_Nm = 0.0;            ///< max |u|
  /// max |u_k - u_(k-1)| / T over the run, the first from the start torque u_(-1) = 0 the
  /// runtime starts from
  double peak_torque_rate_Nm_per_s = 0.0;
  double iae = 0.0;                   ///< sum |w - y_k| T
  std::optional<double> sync_time_s;  ///< first k after which |y - w| <= sync tolerance
  double ripple = 0.0;                ///< max y - min y over the second half of the run
};

/// band: a fraction of the step in (0, 1); sync_tolerance in output units (> 0) or nullopt.
/// settling and sync times are nullopt when the last sample is still outside.
StepMetrics step_metrics(const Trace& trace, double initial_output, double band, std::optional<double> sync_tolerance);

}  // namespace mpctune
