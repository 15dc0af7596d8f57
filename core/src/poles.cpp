#include "mpctune/core/poles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mpctune/core/error.hpp"
#include "mpctune/core/units.hpp"

namespace mpctune {
namespace {

/// "[re, im]": as given with digits = 0 (the shortest text that reads back), else rounded.
std::string format_pole(const Pole& p, int digits = 0) {
  return "[" + format_number(p.real(), digits) + ", " + format_number(p.imag(), digits) + "]";
}

bool descending(const Pole& a, const Pole& b) {
  if (a.real() != b.real()) return a.real() > b.real();
  return a.imag() > b.imag();
}

}  // namespace

const char* to_string(SettlingRule rule) {
  switch (rule) {
    case SettlingRule::kClosedLoop:
      return "closed_loop";
    case SettlingRule::kEnvelope:
      return "envelope";
    case SettlingRule::kDampedEnvelope:
      return "damped_envelope";
    case SettlingRule::kClassic:
      return "classic";
  }
  return "envelope";
}

std::optional<SettlingRule> settling_rule_from_string(const std::string& text) {
  for (SettlingRule rule :
       {SettlingRule::kClosedLoop, SettlingRule::kEnvelope, SettlingRule::kDampedEnvelope, SettlingRule::kClassic}) {
    if (text == to_string(rule)) return rule;
  }
  return std::nullopt;
}

const char* to_string(DesignObjective objective) {
  switch (objective) {
    case DesignObjective::kPeakTorqueRate:
      return "peak_torque_rate";
    case DesignObjective::kDelayMargin:
      return "delay_margin";
    case DesignObjective::kPeakTorque:
      break;
  }
  return "peak_torque";
}

std::optional<DesignObjective> design_objective_from_string(const std::string& text) {
  for (DesignObjective objective :
       {DesignObjective::kPeakTorque, DesignObjective::kPeakTorqueRate, DesignObjective::kDelayMargin}) {
    if (text == to_string(objective)) return objective;
  }
  return std::nullopt;
}

SecondOrder second_order_from_spec(const TransientSpec& spec) {
  if (!std::isfinite(spec.overshoot) || spec.overshoot < 0.0 || spec.overshoot >= 1.0) {
    throw_invalid("spec.overshoot", format_number(spec.overshoot), "a fraction in [0, 1)");
  }
  if (!std::isfinite(spec.settling_time_s) || spec.settling_time_s <= 0.0) {
    throw_invalid("spec.settling_time_s", format_number(spec.settling_time_s), "a finite time > 0 [s]");
  }
  if (!std::isfinite(spec.settling_band) || spec.settling_band <= 0.0 || spec.settling_band >= 1.0) {
    throw_invalid("spec.settling_band", format_number(spec.settling_band), "a fraction of the step in (0, 1)");
  }
  SecondOrder so;
  so.settling_time_s = spec.settling_time_s;
  if (spec.overshoot == 0.0) {
    so.zeta = 1.0;
  } else {
    const double l = std::log(spec.overshoot);
    so.zeta = -l / std::sqrt(kPi * kPi + l * l);
  }
  switch (spec.rule) {
    case SettlingRule::kClosedLoop:
    case SettlingRule::kEnvelope:
      so.sigma = -std::log(spec.settling_band) / spec.settling_time_s;
      break;
    case SettlingRule::kDampedEnvelope:
      if (so.zeta >= 1.0) {
        throw_invalid("spec.settling_rule", "damped_envelope with overshoot 0",
                      "an overshoot > 0 for damped_envelope (it divides by sqrt(1 - zeta^2)); "
                      "use envelope or classic for a non-oscillating response");
      }
      so.sigma = -std::log(spec.settling_band * std::sqrt(1.0 - so.zeta * so.zeta)) / spec.settling_time_s;
      break;
    case SettlingRule::kClassic:
      so.sigma = 4.0 / spec.settling_time_s;
      break;
  }
  so.omega_n = so.sigma / so.zeta;
  so.omega_d = so.omega_n * std::sqrt(std::max(0.0, 1.0 - so.zeta * so.zeta));
  return so;
}

double settling_band_from_rpm(double band_rpm, double step_rpm) {
  const double step = std::abs(step_rpm);
  if (!std::isfinite(step) || step == 0.0) {
    throw_invalid("spec.settling_band_rpm", "a shift whose step is " + format_number(step_rpm, kMessageDigits) + " rpm",
                  "a shift with a non-zero speed step");
  }
  if (!std::isfinite(band_rpm) || band_rpm <= 0.0 || band_rpm >= step) {
    throw_invalid("spec.settling_band_rpm", format_number(band_rpm),
                  "a band in (0, " + format_number(step, kMessageDigits) + ") rpm (the shift's step)");
  }
  return band_rpm / step;
}

std::array<Pole, 2> dominant_poles(const SecondOrder& so, double sample_time_s) {
  if (!std::isfinite(sample_time_s) || sample_time_s <= 0.0) {
    throw_invalid("plant.sample_time_s", format_number(sample_time_s), "a finite time > 0 [s]");
  }
  // The metrics see the response at the samples only, and the first sample after the step's
  // start cannot already be settled: a settling time under one sample cannot be shown.
  if (so.settling_time_s < sample_time_s) {
    throw_infeasible("spec.settling_time_s", "a settling time of " + format_number(so.settling_time_s) + " s is " +
                                                 format_number(so.settling_time_s / sample_time_s, kMessageDigits) +
                                                 " samples at T = " + format_number(sample_time_s) +
                                                 " s, and a sampled loop settles in no fewer than 1 sample; "
                                                 "expected a settling time of at least one sample");
  }
  const double angle = so.omega_d * sample_time_s;
  if (!(angle < kPi)) {
    throw_infeasible("spec.settling_time_s", "the spec needs omega_d = " + format_number(so.omega_d, kMessageDigits) +
                                                 " rad/s, and omega_d T = " + format_number(angle, kMessageDigits) +
                                                 " is not below pi at T = " + format_number(sample_time_s) +
                                                 " s, so its poles would alias; expected a "
                                                 "longer settling time or a shorter sample time");
  }
  // Re z <= 0: the poles ring at a quarter of the sample rate or faster (on the negative real
  // axis in the limit). A formula never means that; poles there come from an explicit list.
  if (!(angle < kPi / 2)) {
    throw_infeasible("spec.settling_time_s",
                     "the spec needs omega_d T = " + format_number(angle, kMessageDigits) +
                         " at T = " + format_number(sample_time_s) +
                         " s, at least pi/2: its poles would lie in the left "
                         "half of the z-plane and ring at a quarter of the sample rate or faster; expected a longer "
                         "settling time or a shorter sample time (or the poles given as spec.poles)");
  }
  const Pole s(-so.sigma, so.omega_d);
  const Pole z = std::exp(s * sample_time_s);
  if (!(std::abs(z) < 1.0)) {
    throw_invalid("spec.settling_time_s",
                  "a decay sigma T = " + format_number(so.sigma * sample_time_s, kMessageDigits) + " per sample",
                  "a settling time short enough that the poles lie inside the unit "
                  "circle at T = " +
                      format_number(sample_time_s) + " s (they round to |z| = 1)");
  }
  return {z, std::conj(z)};
}

void validate_poles(const Poles& poles, const std::string& field, bool computed) {
  const int digits = computed ? kMessageDigits : 0;
  std::vector<bool> paired(poles.size(), false);
  for (std::size_t i = 0; i < poles.size(); ++i) {
    const Pole& p = poles[i];
    const std::string name = field + "[" + std::to_string(i) + "]";
    if (!std::isfinite(p.real()) || !std::isfinite(p.imag())) {
      throw_invalid(name, format_pole(p, digits), "finite numbers");
    }
    if (std::abs(p) >= 1.0) {
      throw_invalid(name, format_pole(p, digits) + " (|z| = " + format_number(std::abs(p), kMessageDigits) + ")",
                    "a pole strictly inside the unit circle (|z| < 1) for a stable loop");
    }
  }
  for (std::size_t i = 0; i < poles.size(); ++i) {
    if (poles[i].imag() == 0.0 || paired[i]) continue;
    bool found = false;
    for (std::size_t j = i + 1; j < poles.size() && !found; ++j) {
      if (paired[j]) continue;
      if (std::abs(poles[j] - std::conj(poles[i])) <= 1e-9 * std::max(1.0, std::abs(poles[i]))) {
        paired[i] = paired[j] = true;
        found = true;
      }
    }
    if (!found) {
      throw_invalid(field + "[" + std::to_string(i) + "]", format_pole(poles[i], digits),
                    "its complex conjugate in the same list (a real controller has real "
                    "coefficients)");
    }
  }
}

Poles desired_poles(const DiscretePlant& plant, const std::array<Pole, 2>& dominant,
                    const std::optional<Poles>& extra_poles) {
  const int n = plant.order();
  Poles result{dominant[0], dominant[1]};
  if (extra_poles) {
    if (static_cast<int>(extra_poles->size()) != n - 1) {
      throw_invalid("spec.extra_poles",
                    std::to_string(extra_poles->size()) + (extra_poles->size() == 1 ? " pole" : " poles"),
                    std::to_string(n - 1) + " poles (plant order " + std::to_string(n) +
                        " minus 1; the dominant pair takes the other two)");
    }
    validate_poles(*extra_poles, "spec.extra_poles");
    result.insert(result.end(), extra_poles->begin(), extra_poles->end());
    return result;
  }
  if (n == 1) return result;
  Poles open = eigenvalues(plant.Ad);
  // A repeated real eigenvalue comes back as a pair split by about sqrt(eps): call it real.
  for (Pole& p : open) {
    if (std::abs(p.imag()) <= 1e-6 * std::max(1.0, std::abs(p))) p = Pole(p.real(), 0.0);
  }
  const auto slowest = std::max_element(open.begin(), open.end(),
                                        [](const Pole& a, const Pole& b) { return std::abs(a) < std::abs(b); });
  if (slowest->imag() != 0.0) {
    throw_invalid("spec.extra_poles",
                  "plant (the slowest poles of Ad are the complex pair " + format_pole(*slowest, kMessageDigits) + ")",
                  "an explicit list of " + std::to_string(n - 1) +
                      " extra poles: the dominant pair can replace only a real slowest pole");
  }
  open.erase(slowest);
  validate_poles(open, "spec.extra_poles (the open-loop poles of Ad)", true);
  result.insert(result.end(), open.begin(), open.end());
  return result;
}

Eigen::VectorXd characteristic_polynomial(const Poles& poles) {
  std::vector<Pole> c{Pole(1.0, 0.0)};
  for (const Pole& p : poles) {
    c.push_back(Pole(0.0, 0.0));
    for (std::size_t k = c.size() - 1; k > 0; --k) c[k] -= p * c[k - 1];
  }
  Eigen::VectorXd real(static_cast<Eigen::Index>(c.size()));
  for (std::size_t k = 0; k < c.size(); ++k) real(static_cast<Eigen::Index>(k)) = c[k].real();
  return real;
}

Poles eigenvalues(const Eigen::MatrixXd& m) {
  Eigen::EigenSolver<Eigen::MatrixXd> solver(m, /*computeEigenvectors=*/false);
  Poles result;
  for (Eigen::Index i = 0; i < solver.eigenvalues().size(); ++i) {
    result.push_back(solver.eigenvalues()(i));
  }
  return sorted(std::move(result));
}

Poles sorted(Poles poles) {
  std::sort(poles.begin(), poles.end(), descending);
  return poles;
}

double max_pole_distance(const Poles& a, const Poles& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  std::vector<bool> used(b.size(), false);
  double worst = 0.0;
  for (const Pole& p : a) {
    std::size_t best = b.size();
    double best_distance = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (!used[j] && std::abs(p - b[j]) < best_distance) {
        best = j;
        best_distance = std::abs(p - b[j]);
      }
    }
    if (best == b.size()) return std::numeric_limits<double>::infinity();  // NaN poles
    used[best] = true;
    worst = std::max(worst, best_distance);
  }
  return worst;
}

}  // namespace mpctune
