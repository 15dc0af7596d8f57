#include "mpctune/core/simulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"
#include "mpctune/core/units.hpp"

#include <unsupported/Eigen/MatrixFunctions>

namespace mpctune {
namespace {

/// Standard normal numbers from mt19937 by Box-Muller: mt19937 is fully specified, so the
/// noise is the same on every standard library (std::normal_distribution is not).
class Gaussian {
 public:
  explicit Gaussian(std::uint32_t seed) : state_(seed) {}
  double next() {
    const double u1 = (static_cast<double>(state_()) + 1.0) / 4294967297.0;  // (0, 1)
    const double u2 = static_cast<double>(state_()) / 4294967296.0;          // [0, 1)
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937 state_;
};

/// "simulation.scenarios.NAME" and then `key`: the field an error in the scenario names.
std::string field_of(const Scenario& sc, const char* key) { return "simulation.scenarios." + sc.name + key; }

bool mismatched(const Scenario& sc) { return sc.inertia_scale != 1.0 || sc.damping_scale != 1.0; }

/// The shaft with scaled J and b that a mismatched scenario runs (validate() checked it).
ContinuousPlant scaled_plant(const ClosedLoopSetup& s, const Scenario& sc) {
  return make_shaft(*s.inertia_kgm2 * sc.inertia_scale, *s.damping_Nms * sc.damping_scale);
}

/// The plant over one sample, exactly: the torque held, and d(t) = c + sum a sin(omega t + phase)
/// in continuous time. Each sine is the output of a harmonic oscillator g = a (sin, cos) of its
/// phase, dg/dt = omega [[0, 1], [-1, 0]] g, so the plant and one oscillator form the linear
/// system [x; g]' = [[A, E e_1'], [0, Omega]] [x; g], and expm(T [[A, E, 0], [0, 0, omega],
/// [0, -omega, 0]]) = [[A_d, S], [0, R]] gives the sine's part of x over a sample (S g_k); the
/// oscillator's next state is R g_k, R the rotation by omega T (taken from cos and sin of omega
/// T: expm's R is one only to its rounding, which a long run would compound). With the
/// zero-order hold of discretize() for u and c: x_(k+1) = A_d x_k + B_d u_k + E_d c +
/// sum_i S_i g_i,k, g_i,k+1 = R_i g_i,k.
class ExactHold {
 public:
  /// `held` is discretize(plant, T); `field` names the disturbance in an error.
  ExactHold(const ContinuousPlant& plant, const DiscretePlant& held, const Disturbance& d, const std::string& field)
      : n_(static_cast<std::size_t>(plant.A.rows())), constant_(d.constant) {
    const Eigen::Index n = plant.A.rows();
    const double T = held.sample_time_s;
    for (const Sine& sine : d.sines) {
      const double omega = 2.0 * kPi * sine.frequency_hz;
      Eigen::MatrixXd block = Eigen::MatrixXd::Zero(n + 2, n + 2);
      block.topLeftCorner(n, n) = plant.A;
      block.col(n).head(n) = plant.E;
      block(n, n + 1) = omega;
      block(n + 1, n) = -omega;
      const Eigen::MatrixXd phi = (block * T).exp();
      if (!phi.allFinite()) {
        throw_invalid(field, "a sine of " + format_number(sine.frequency_hz) + " Hz",
                      "a frequency whose transition over one sample is finite");
      }
      Oscillator o;
      o.s.resize(2 * n_);
      for (std::size_t i = 0; i < n_; ++i) {
        o.s[2 * i] = phi(static_cast<Eigen::Index>(i), n);
        o.s[2 * i + 1] = phi(static_cast<Eigen::Index>(i), n + 1);
      }
      o.cos = std::cos(omega * T);
      o.sin = std::sin(omega * T);
      o.start = {sine.amplitude * std::sin(sine.phase_rad), sine.amplitude * std::cos(sine.phase_rad)};
      oscillators_.push_back(std::move(o));
    }
    ad_.resize(n_ * n_);
    forced_.resize(n_);
    for (std::size_t r = 0; r < n_; ++r) {
      const auto i = static_cast<Eigen::Index>(r);
      for (std::size_t c = 0; c < n_; ++c) ad_[r * n_ + c] = held.Ad(i, static_cast<Eigen::Index>(c));
      bd_.push_back(held.Bd(i));
      forced_[r] = held.Ed(i) * constant_;
    }
  }

  /// g at t = 0: (a sin phase, a cos phase) of each sine, in order.
  std::vector<double> generator_start() const {
    std::vector<double> g;
    for (const Oscillator& o : oscillators_) g.insert(g.end(), o.start.begin(), o.start.end());
    return g;
  }

  /// d(kT) from the oscillators' state at kT.
  double disturbance(const std::vector<double>& g) const {
    double d = constant_;
    for (std::size_t i = 0; i < oscillators_.size(); ++i) d += g[2 * i];
    return d;
  }

  /// next = x_(k+1) from x = x_k, the torque held over the sample and g = g_k; g becomes g_(k+1).
  void step(const double* x, double u, std::vector<double>& g, double* next) const {
    for (std::size_t r = 0; r < n_; ++r) {
      double v = bd_[r] * u + forced_[r];
      for (std::size_t c = 0; c < n_; ++c) v += ad_[r * n_ + c] * x[c];
      for (std::size_t j = 0; j < oscillators_.size(); ++j) {
        v += oscillators_[j].s[2 * r] * g[2 * j] + oscillators_[j].s[2 * r + 1] * g[2 * j + 1];
      }
      next[r] = v;
    }
    for (std::size_t j = 0; j < oscillators_.size(); ++j) {  // g = a (sin, cos) turns by omega T
      const Oscillator& o = oscillators_[j];
      const double g1 = g[2 * j], g2 = g[2 * j + 1];
      g[2 * j] = o.cos * g1 + o.sin * g2;
      g[2 * j + 1] = o.cos * g2 - o.sin * g1;
    }
  }

 private:
  struct Oscillator {
    std::vector<double> s;          ///< S, n x 2, row-major
    double cos = 1.0, sin = 0.0;    ///< of omega T: R = [[cos, sin], [-sin, cos]]
    std::array<double, 2> start{};  ///< g at t = 0
  };
  std::size_t n_;
  std::vector<double> ad_;      ///< A_d, row-major
  std::vector<double> bd_;      ///< B_d
  std::vector<double> forced_;  ///< E_d c
  double constant_;
  std::vector<Oscillator> oscillators_;
};

}  // namespace

double Disturbance::at(double t_s) const {
  double d = constant;
  for (const Sine& s : sines) d += s.amplitude * std::sin(2.0 * kPi * s.frequency_hz * t_s + s.phase_rad);
  return d;
}

double Disturbance::bound() const {
  double b = std::abs(constant);
  for (const Sine& s : sines) b += std::abs(s.amplitude);
  return b;
}

Disturbance Disturbance::paper() {
  Disturbance d;
  d.constant = 2.1866;
  d.sines = {{2.0, 10.0, 1.0}, {1.5, 2.0, kPi / 2.0}};  // 1.5 cos(4 pi t) = 1.5 sin(4 pi t + pi/2)
  return d;
}

Eigen::RowVectorXd observer_gain_from_pole(const DiscretePlant& plant, double pole) {
  const double e2 = plant.Ed.squaredNorm();
  if (!(e2 > 0.0)) throw_invalid("observer.pole", format_number(pole), "a plant whose E_d is not zero");
  return (1.0 - pole) * plant.Ed.transpose() / e2;
}

double observer_contraction(const DiscretePlant& plant, const Eigen::RowVectorXd& L) {
  return std::abs(1.0 - L.dot(plant.Ed));
}

double observer_error_bound(const DiscretePlant& plant, const Eigen::RowVectorXd& L, double eps) {
  const double c = observer_contraction(plant, L);
  return c < 1.0 ? eps / (1.0 - c) : std::numeric_limits<double>::infinity();
}

void validate_observer_gain(const DiscretePlant& plant, const Eigen::RowVectorXd& L, const std::string& field) {
  if (L.size() != plant.order() || !L.allFinite()) {
    throw_invalid(field, std::to_string(L.size()) + " finite entries",
                  std::to_string(plant.order()) + " finite entries (the plant order)");
  }
  const double c = observer_contraction(plant, L);
  if (!(c < 1.0)) {
    std::string range;
    if (plant.order() == 1) {
      range = " (for this plant 0 < L < 2 / E_d = " + readable(2.0 / plant.Ed(0)) + ")";
    }
    throw_invalid(field, "L E_d = " + readable(L.dot(plant.Ed)) + ", so |1 - L E_d| = " + readable(c),
                  "|1 - L E_d| < 1, the stable range of eq. 21" + range);
  }
}

void validate_duration(double duration_s, double T) {
  if (!(std::isfinite(duration_s) && duration_s >= T && duration_s / T <= kMaxSimulationSamples)) {
    throw_invalid("simulation.duration_s", format_number(duration_s),
                  "a duration from one sample time to " + std::to_string(kMaxSimulationSamples) + " samples [s]");
  }
}

void validate(const ClosedLoopSetup& s, const Scenario& sc) {
  const double T = s.discrete.sample_time_s;
  validate_duration(s.duration_s, T);
  if (sc.torque_limit_Nm) {
    if (!(std::isfinite(*sc.torque_limit_Nm) && *sc.torque_limit_Nm > 0.0)) {
      throw_invalid(field_of(sc, ".torque_limit_Nm"), format_number(*sc.torque_limit_Nm), "a limit > 0 [N m]");
    }
  }
  if (!(std::isfinite(sc.noise_std) && sc.noise_std >= 0.0)) {
    throw_invalid(field_of(sc, ".noise_std"), format_number(sc.noise_std), "a standard deviation >= 0");
  }
  if (sc.observer && sc.pi) {
    throw_invalid(field_of(sc, ".observer"), "true with a PI controller", "the observer with the MPC only");
  }
  if (sc.observer && !sc.observer_gain && !s.observer_gain) {
    throw_invalid(field_of(sc, ".observer"), "true",
                  "an observer: section (gain or pole) or the scenario's observer_gain");
  }
  if (sc.observer) {
    validate_observer_gain(s.discrete, sc.observer_gain ? *sc.observer_gain : *s.observer_gain,
                           field_of(sc, ".observer_gain"));
  }
  if (sc.pi) {
    if (!(std::isfinite(sc.pi->kp) && std::isfinite(sc.pi->ki))) {
      throw_invalid(field_of(sc, ".controller.pi"),
                    "kp " + format_number(sc.pi->kp) + ", ki " + format_number(sc.pi->ki), "finite gains");
    }
  }
  if (!(std::isfinite(sc.inertia_scale) && sc.inertia_scale > 0.0)) {
    throw_invalid(field_of(sc, ".inertia_scale"), format_number(sc.inertia_scale), "a factor > 0");
  }
  if (!(std::isfinite(sc.damping_scale) && sc.damping_scale >= 0.0)) {
    throw_invalid(field_of(sc, ".damping_scale"), format_number(sc.damping_scale), "a factor >= 0");
  }
  if (mismatched(sc)) {
    if (!s.inertia_kgm2) {
      throw_invalid(field_of(sc, sc.inertia_scale != 1.0 ? ".inertia_scale" : ".damping_scale"),
                    "a mismatch on a model given as A, B, C, E", "a shaft plant (inertia, damping)");
    }
    try {
      scaled_plant(s, sc);  // make_shaft's own checks of the scaled J and b
    } catch (const Error& e) {
      const bool inertia = sc.inertia_scale != 1.0;
      throw_invalid(field_of(sc, inertia ? ".inertia_scale" : ".damping_scale"),
                    format_number(inertia ? sc.inertia_scale : sc.damping_scale),
                    "a factor that leaves the shaft a valid plant (scaled, " + e.field() + " is " + e.value() +
                        "; expected " + e.expected() + ")");
    }
  }
}

TorqueLimits run_limits(const ClosedLoopSetup& setup, const Scenario& scenario) {
  TorqueLimits limits = setup.drive;
  if (scenario.torque_limit_Nm) {
    limits.low_Nm = std::max(limits.low_Nm, -*scenario.torque_limit_Nm);
    limits.high_Nm = std::min(limits.high_Nm, *scenario.torque_limit_Nm);
  }
  return limits;
}

PiController::PiController(const PiGains& gains, double sample_time_s, const TorqueLimits& limits)
    : gains_(gains), sample_time_s_(sample_time_s), limits_(limits) {}

void PiController::start(const Eigen::VectorXd&, double torque_Nm) {
  integral_ = 0.0;
  applied_ = torque_Nm;
}

double PiController::step(double w, const Eigen::VectorXd&, double y) {
  const double e = w - y;
  const double candidate = integral_ + e * sample_time_s_;
  const double u = gains_.kp * e + gains_.ki * candidate;
  const double step_max = limits_.rate_Nm_per_s * sample_time_s_;
  const double applied =
      std::clamp(std::clamp(u, applied_ - step_max, applied_ + step_max), limits_.low_Nm, limits_.high_Nm);
  if (applied == u) integral_ = candidate;  // else the sum holds
  applied_ = applied;
  return applied;
}

Eigen::VectorXd initial_state(const ContinuousPlant& plant, double initial_output) {
  const Eigen::Index n = plant.A.rows();
  Eigen::MatrixXd steady = Eigen::MatrixXd::Zero(n + 1, n + 1);
  steady.topLeftCorner(n, n) = plant.A;
  steady.topRightCorner(n, 1) = plant.B;
  steady.bottomLeftCorner(1, n) = plant.C;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
  rhs(n) = initial_output;
  return steady.colPivHouseholderQr().solve(rhs).head(n);
}

Trace simulate(const ClosedLoopSetup& s, const Scenario& sc, Controller& controller) {
  validate(s, sc);
  const double T = s.discrete.sample_time_s;
  // The plant the scenario runs: the design model, or the shaft with scaled J and b.
  std::optional<ContinuousPlant> scaled;
  std::optional<DiscretePlant> scaled_held;
  if (mismatched(sc)) {
    scaled = scaled_plant(s, sc);
    scaled_held = discretize(*scaled, T);
  }
  const ContinuousPlant& plant = scaled ? *scaled : s.plant;
  const auto n = static_cast<std::size_t>(plant.A.rows());
  const ExactHold hold(plant, scaled ? *scaled_held : s.discrete, sc.disturbance, field_of(sc, ".disturbance"));

  Eigen::VectorXd x = initial_state(plant, s.initial_output);
  Eigen::VectorXd x_meas(x.size());  // x as the sensors see it, with noise
  std::vector<double> next(n);
  std::vector<double> g = hold.generator_start();

  const Eigen::VectorXd C_pinv = s.plant.C.transpose() / s.plant.C.squaredNorm();
  const int samples = static_cast<int>(std::lround(s.duration_s / T));
  const double w = s.target_output;
  std::optional<Gaussian> noise;
  if (sc.noise_std > 0.0) noise.emplace(sc.noise_seed);

  Trace tr;
  const auto length = static_cast<std::size_t>(samples) + 1;  // less if the run diverges
  const std::initializer_list<std::vector<double>*> columns = {&tr.t_s,       &tr.output,         &tr.target,
                                                               &tr.torque_Nm, &tr.disturbance_Nm, &tr.estimate_Nm};
  for (std::vector<double>* v : columns) v->resize(length);
  const double* C = plant.C.data();
  for (int k = 0; k <= samples; ++k) {
    double y = 0.0;
    for (std::size_t i = 0; i < n; ++i) y += C[i] * x(static_cast<Eigen::Index>(i));
    double y_meas = y;
    if (noise) {
      y_meas += sc.noise_std * noise->next();
      x_meas = x + C_pinv * (y_meas - y);
    }
    const Eigen::VectorXd& sensed = noise ? x_meas : x;
    if (k == 0) controller.start(sensed, 0.0);  // x_(-1) = x_0, u_(-1) = 0: de-energized
    const double applied = controller.step(w, sensed, y_meas);
    const auto at = static_cast<std::size_t>(k);
    tr.t_s[at] = k * T;
    tr.output[at] = y;
    tr.target[at] = w;
    tr.torque_Nm[at] = applied;
    tr.disturbance_Nm[at] = hold.disturbance(g);
    tr.estimate_Nm[at] = controller.estimate();
    if (k == samples) break;
    hold.step(x.data(), applied, g, next.data());
    bool finite = true;
    for (std::size_t i = 0; i < n; ++i) {
      x(static_cast<Eigen::Index>(i)) = next[i];
      finite = finite && std::isfinite(next[i]);
    }
    if (!finite) {
      tr.diverged_at_s = (k + 1) * T;
      for (std::vector<double>* v : columns) v->resize(at + 1);
      break;
    }
  }
  return tr;
}

}  // namespace mpctune
