// Stability margins of the nominal loop broken at the plant input (docs/design.md §2.12): the
// state-feedback loop transfer of the incremental model, observer off,
//
//     L(z) = Kx (zI - At)^-1 Bt,   z = e^(j w T),   w in (0, pi/T],
//
// whose closed loop 1 + L has the poles of At - Bt Kx (eq. 13).
#pragma once

#include <complex>
#include <optional>

#include <Eigen/Dense>

#include "mpctune/core/plant.hpp"

namespace mpctune {

/// The margins and where they are measured. An unset margin means its crossing does not exist
/// in (0, pi/T]: no phase crossover (L never real and negative) means no gain factor k > 0
/// moves a closed-loop pole onto the unit circle, an infinite gain margin; no gain crossover
/// (|L| never 1) means no phase lag or delay does, infinite phase and delay margins.
struct StabilityMargins {
  /// 20 log10(1 / |L|) at the phase crossover: the crossover with -1 <= L < 0 that has the
  /// smallest 1/|L| (how far the gain may grow), or when there is none, the one with L < -1
  /// that has the largest (negative dB: how far it may shrink). The rule of Octave's margin.
  std::optional<double> gain_margin_db;
  std::optional<double> phase_crossover_rad_s;  ///< w of the gain margin
  /// 180 + arg L(e^(j w T)) in degrees, arg in (-180, 180], the smallest over the gain
  /// crossovers (|L| = 1).
  std::optional<double> phase_margin_deg;
  std::optional<double> gain_crossover_rad_s;  ///< w of the phase margin
  /// The smallest, over the gain crossovers, of the phase margin there (in rad, taken in
  /// [0, 2 pi)) over its frequency: the input delay, in continuous time, at which a closed-loop
  /// pole first reaches the unit circle [s].
  std::optional<double> delay_margin_s;
};

/// L(e^(j w T)) = Kx (e^(j w T) I - At)^-1 Bt.
std::complex<double> loop_transfer(const IncrementalModel& model, const Eigen::RowVectorXd& Kx, double sample_time_s,
                                   double w_rad_s);

/// The margins of the loop above. The crossings are bracketed on a grid of 4000 frequencies,
/// logarithmic from 1e-6 pi/T to pi/T, with the Nyquist frequency pi/T itself a phase-crossover
/// candidate (L is real there), and each bracket is bisected to the last bit of w. A crossing
/// between two grid points that cancels (two within one grid step) is not seen. Throws
/// Error(kInvalidInput) when Kx does not have n + 1 entries or T is not finite and > 0.
StabilityMargins stability_margins(const IncrementalModel& model, const Eigen::RowVectorXd& Kx, double sample_time_s);

}  // namespace mpctune
