#include "mpctune/core/margins.hpp"

#include <cmath>
#include <vector>

#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"
#include "mpctune/core/units.hpp"

namespace mpctune {
namespace {

constexpr int kGridPoints = 4000;
constexpr double kGridLowest = 1e-6;  ///< the grid's first frequency, as a fraction of pi/T

/// The w in [lo, hi] where f changes sign, f(lo) and f(hi) of opposite signs, to the last bit.
template <typename F>
double bisect(F f, double lo, double hi) {
  const bool lo_negative = f(lo) < 0.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    ((f(mid) < 0.0) == lo_negative ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Crossings {
  std::vector<double> phase, gain;  ///< L real (Im L = 0), |L| = 1
};

}  // namespace

std::complex<double> loop_transfer(const IncrementalModel& m, const Eigen::RowVectorXd& Kx, double T, double w) {
  const auto n = static_cast<Eigen::Index>(m.size());
  const std::complex<double> z = std::polar(1.0, w * T);
  const Eigen::MatrixXcd zI_A = z * Eigen::MatrixXcd::Identity(n, n) - m.At.cast<std::complex<double>>();
  const Eigen::VectorXcd x = zI_A.fullPivLu().solve(m.Bt.cast<std::complex<double>>());
  return (Kx.cast<std::complex<double>>() * x)(0);
}

StabilityMargins stability_margins(const IncrementalModel& m, const Eigen::RowVectorXd& Kx, double T) {
  if (!(std::isfinite(T) && T > 0.0)) throw_invalid("plant.sample_time_s", format_number(T), "a value > 0");
  if (Kx.size() != m.size()) {
    throw_invalid("Kx", std::to_string(Kx.size()) + " entries", std::to_string(m.size()) + " (the incremental state)");
  }
  const double nyquist = kPi / T;
  const auto L = [&](double w) { return loop_transfer(m, Kx, T, w); };
  const auto im = [&](double w) { return L(w).imag(); };
  const auto log_mag = [&](double w) { return std::log(std::abs(L(w))); };

  // The grid stops one point short of pi/T for the phase: Im L is zero there by symmetry.
  Crossings c;
  double w_prev = kGridLowest * nyquist;
  std::complex<double> l_prev = L(w_prev);
  for (int i = 1; i < kGridPoints; ++i) {
    const double w =
        i + 1 == kGridPoints ? nyquist : nyquist * std::pow(kGridLowest, 1.0 - double(i) / (kGridPoints - 1));
    const std::complex<double> l = L(w);
    const bool finite = std::isfinite(std::abs(l)) && std::isfinite(std::abs(l_prev));
    if (finite && i + 1 < kGridPoints && (l.imag() < 0.0) != (l_prev.imag() < 0.0)) {
      const double root = bisect(im, w_prev, w);
      const std::complex<double> at = L(root);
      if (std::abs(at.imag()) <= 1e-8 * std::abs(at)) c.phase.push_back(root);  // not a pole passed
    }
    if (finite && (std::abs(l) < 1.0) != (std::abs(l_prev) < 1.0)) c.gain.push_back(bisect(log_mag, w_prev, w));
    w_prev = w;
    l_prev = l;
  }
  c.phase.push_back(nyquist);

  StabilityMargins out;
  // The gain margin: Octave's rule (margin.m), so that its numbers are comparable.
  std::optional<double> within, beyond;  // 1/|L| with -1 <= L < 0, and with L < -1
  std::optional<double> w_within, w_beyond;
  for (double w : c.phase) {
    const std::complex<double> l = L(w);
    if (!(l.real() < 0.0)) continue;
    const double factor = 1.0 / std::abs(l);
    if (l.real() >= -1.0) {
      if (!within || factor < *within) within = factor, w_within = w;
    } else if (!beyond || factor > *beyond) {
      beyond = factor, w_beyond = w;
    }
  }
  if (within || beyond) {
    out.gain_margin_db = 20.0 * std::log10(within ? *within : *beyond);
    out.phase_crossover_rad_s = within ? w_within : w_beyond;
  }
  for (double w : c.gain) {
    const double pm_rad = kPi + std::arg(L(w));  // arg in (-pi, pi]
    const double pm_deg = pm_rad * 180.0 / kPi;
    if (!out.phase_margin_deg || pm_deg < *out.phase_margin_deg) {
      out.phase_margin_deg = pm_deg;
      out.gain_crossover_rad_s = w;
    }
    const double delay = std::fmod(pm_rad + 2.0 * kPi, 2.0 * kPi) / w;
    if (!out.delay_margin_s || delay < *out.delay_margin_s) out.delay_margin_s = delay;
  }
  return out;
}

}  // namespace mpctune
