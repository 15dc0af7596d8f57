// From a transient specification (overshoot, settling time) to discrete closed-loop poles,
// and small helpers on pole sets. Formulas: docs/design.md §2.4, §2.5, docs/theory.md §4.
#pragma once

#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mpctune/core/plant.hpp"

namespace mpctune {

using Pole = std::complex<double>;
using Poles = std::vector<Pole>;

/// How the settling time t_s and the band beta give the decay rate sigma = zeta omega_n.
enum class SettlingRule {
  /// The poles whose predicted nominal step meets the spec with no tolerance
  /// (closed_loop_rule.hpp; the default of a config). Here, for a seed: sigma as kEnvelope.
  kClosedLoop,
  kEnvelope,        ///< sigma = -ln(beta) / t_s
  kDampedEnvelope,  ///< sigma = -ln(beta sqrt(1 - zeta^2)) / t_s (needs zeta < 1)
  kClassic,         ///< sigma = 4 / t_s (textbook 2 % rule; beta unused)
};

/// "closed_loop", "envelope", "damped_envelope", "classic".
const char* to_string(SettlingRule rule);
/// Inverse of to_string; std::nullopt for any other text.
std::optional<SettlingRule> settling_rule_from_string(const std::string& text);

/// A step-response requirement on the dominant second-order closed loop (eq. 14).
/// What the closed_loop rule minimizes among the designs that meet the spec (spec.objective).
enum class DesignObjective {
  kPeakTorque,      ///< max |u_k| of the predicted nominal step
  kPeakTorqueRate,  ///< max |u_k - u_(k-1)| / T, the first from the start torque
  kDelayMargin,     ///< the largest delay margin of the loop (stability_margins), not the least
};
const char* to_string(DesignObjective objective);
std::optional<DesignObjective> design_objective_from_string(const std::string& text);

/// The settling band of a spec that names none, and of a run judged without a spec: 2 % of the
/// step (the paper's).
inline constexpr double kDefaultSettlingBand = 0.02;

struct TransientSpec {
  double overshoot = 0.0;                                    ///< delta, a fraction in [0, 1); 0 means zeta = 1
  double settling_time_s = 0.0;                              ///< t_s > 0 [s]
  double settling_band = kDefaultSettlingBand;               ///< beta, a fraction of the step in (0, 1)
  SettlingRule rule = SettlingRule::kEnvelope;               ///< a config's default is kClosedLoop
  DesignObjective objective = DesignObjective::kPeakTorque;  ///< the closed_loop rule's
};

/// The continuous second-order system that meets a TransientSpec.
struct SecondOrder {
  double zeta = 0.0;             ///< damping ratio in (0, 1]
  double sigma = 0.0;            ///< decay rate zeta omega_n [1/s]
  double omega_n = 0.0;          ///< natural frequency [rad/s]
  double omega_d = 0.0;          ///< damped frequency omega_n sqrt(1 - zeta^2) [rad/s]
  double settling_time_s = 0.0;  ///< the spec's settling time [s]
};

/// zeta = -ln(delta) / sqrt(pi^2 + ln^2 delta) (zeta = 1 at delta = 0), sigma by the rule,
/// omega_n = sigma / zeta. Throws Error(kInvalidInput) naming "spec.*" for values out of range.
SecondOrder second_order_from_spec(const TransientSpec& spec);

/// The band as a fraction of the step: band_rpm / |step_rpm|. Both must be finite and
/// 0 < band_rpm < |step_rpm|; throws Error(kInvalidInput) naming spec.settling_band_rpm.
double settling_band_from_rpm(double band_rpm, double step_rpm);

/// z = exp((-sigma +- j omega_d) T), the positive imaginary part first (a double real pole
/// when zeta = 1). Throws Error(kInfeasible) naming spec.settling_time_s when the spec's
/// settling time is under one sample (no sampled response can show it), when omega_d T >= pi
/// (the sampled poles would alias) and when omega_d T >= pi/2 (the poles would lie in the left
/// half of the z-plane: only an explicit poles list puts them there); and Error(kInvalidInput)
/// when the poles round to the unit circle (a spec far too slow for T).
std::array<Pole, 2> dominant_poles(const SecondOrder& so, double sample_time_s);

/// All n + 1 closed-loop poles for the incremental model of `plant`: the dominant pair, then
/// the n - 1 extra poles. Without `extra_poles` (policy "plant"), the extra poles are the
/// open-loop poles of Ad less the slowest one (largest modulus), which must be real.
/// Throws Error(kInvalidInput) naming spec.extra_poles when the list has the wrong length,
/// is not closed under conjugation or has a pole outside the open unit disc.
Poles desired_poles(const DiscretePlant& plant, const std::array<Pole, 2>& dominant,
                    const std::optional<Poles>& extra_poles);

/// Checks that every pole is finite, strictly inside the unit circle and that complex poles
/// come in conjugate pairs (to 1e-9 relative). Throws Error(kInvalidInput) naming `field`,
/// with a pole as the user wrote it, or rounded to kMessageDigits when mpctune `computed` it.
void validate_poles(const Poles& poles, const std::string& field, bool computed = false);

/// Real monic coefficients [1, a_1, ..., a_m] (highest power first) of prod (z - p_i).
/// `poles` must be closed under conjugation (validate_poles).
Eigen::VectorXd characteristic_polynomial(const Poles& poles);

/// Eigenvalues of a square matrix, sorted by real part then imaginary part, both descending.
Poles eigenvalues(const Eigen::MatrixXd& m);

/// Sorted copy: by real part then imaginary part, both descending (the order used in reports).
Poles sorted(Poles poles);

/// Largest distance between the poles of `a` and `b` paired greedily (each pole of `a` with
/// the nearest unused pole of `b`). a and b must have the same length.
double max_pole_distance(const Poles& a, const Poles& b);

}  // namespace mpctune
