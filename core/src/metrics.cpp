#include "mpctune/core/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"

namespace mpctune {
namespace {

/// The time from which every later sample is within `tolerance` of w, when the run shows it
/// staying there: over at least the last kSettledShare of the run. A response that only happens
/// to be inside at the end (a ripple wider than the band, a late excursion) has none.
std::optional<double> time_to_stay_within(const Trace& tr, double tolerance) {
  std::optional<std::size_t> since;  // in samples, as every time is judged
  for (std::size_t k = tr.output.size(); k-- > 0;) {
    if (std::abs(tr.output[k] - tr.target[k]) > tolerance) break;
    since = k;
  }
  const std::size_t last = tr.output.size() - 1;
  if (!since || static_cast<double>(last - *since) < kSettledShare * static_cast<double>(last)) return std::nullopt;
  return tr.t_s[*since];
}

}  // namespace

long samples_within(double time_s, double T) {
  const double samples = std::floor(time_s / T * (1.0 + kSampleTimeSlack));
  // Beyond any run either way (and no cast out of range): the extremes.
  if (!(samples < 9.0e18)) return std::numeric_limits<long>::max();
  if (!(samples > -9.0e18)) return std::numeric_limits<long>::min();
  return static_cast<long>(samples);
}

bool within_samples(double measured_s, double allowed_s, double T) {
  return std::lround(measured_s / T) <= samples_within(allowed_s, T);
}

std::string settling_text(const std::optional<double>& settling_time_s, int digits) {
  return settling_time_s ? "settling " + readable(*settling_time_s, digits) + " s" : kNotSettledText;
}

StepMetrics step_metrics(const Trace& tr, double initial_output, double band, std::optional<double> sync_tolerance) {
  if (tr.output.empty()) throw_invalid("trace", "no samples", "a simulated trace");
  if (!(band > 0.0 && band < 1.0)) throw_invalid("spec.settling_band", format_number(band), "a fraction in (0, 1)");
  const double target = tr.target.back();
  const double step = target - initial_output;
  if (step == 0.0) throw_invalid("step", "initial = target = " + format_number(target), "a non-zero step");
  const double sign = step > 0.0 ? 1.0 : -1.0;
  StepMetrics m;
  double peak = 0.0;
  std::optional<double> t10, t90;
  const double T = tr.t_s.size() > 1 ? tr.t_s[1] - tr.t_s[0] : 0.0;
  for (std::size_t k = 0; k < tr.output.size(); ++k) {
    const double y = tr.output[k];
    peak = std::max(peak, sign * (y - target));
    m.peak_torque_Nm = std::max(m.peak_torque_Nm, std::abs(tr.torque_Nm[k]));
    if (T > 0.0) {
      const double before = k == 0 ? 0.0 : tr.torque_Nm[k - 1];
      m.peak_torque_rate_Nm_per_s = std::max(m.peak_torque_rate_Nm_per_s, std::abs(tr.torque_Nm[k] - before) / T);
    }
    m.iae += std::abs(tr.target[k] - y) * T;
    const double progress = (y - initial_output) / step;
    if (!t10 && progress >= 0.1) t10 = tr.t_s[k];
    if (!t90 && progress >= 0.9) t90 = tr.t_s[k];
  }
  m.overshoot = peak / std::abs(step);
  const double half = tr.t_s.back() / 2;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (std::size_t k = 0; k < tr.output.size(); ++k) {
    if (tr.t_s[k] < half) continue;
    lo = std::min(lo, tr.output[k]);
    hi = std::max(hi, tr.output[k]);
  }
  m.ripple = hi - lo;
  m.settling_time_s = time_to_stay_within(tr, band * std::abs(step));
  if (t10 && t90) m.rise_time_s = *t90 - *t10;
  if (sync_tolerance) m.sync_time_s = time_to_stay_within(tr, *sync_tolerance);
  return m;
}

}  // namespace mpctune
