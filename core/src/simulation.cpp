#include "mpctune/core/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"
#include "mpctune/core/units.hpp"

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

void require(bool ok, const std::string& field, const std::string& value, const std::string& expected) {
  if (!ok) throw_invalid(field, value, expected);
}

/// The plant the scenario runs: the design model, or the shaft with scaled J and b.
ContinuousPlant true_plant(const ClosedLoopSetup& s, const Scenario& sc, const std::string& where) {
  require(std::isfinite(sc.inertia_scale) && sc.inertia_scale > 0.0, where + ".inertia_scale",
          format_number(sc.inertia_scale), "a factor > 0");
  require(std::isfinite(sc.damping_scale) && sc.damping_scale >= 0.0, where + ".damping_scale",
          format_number(sc.damping_scale), "a factor >= 0");
  if (sc.inertia_scale == 1.0 && sc.damping_scale == 1.0) return s.plant;
  require(s.inertia_kgm2.has_value(), where + (sc.inertia_scale != 1.0 ? ".inertia_scale" : ".damping_scale"),
          "a mismatch on a model given as A, B, C, E", "a shaft plant (inertia, damping)");
  return make_shaft(*s.inertia_kgm2 * sc.inertia_scale, *s.damping_Nms * sc.damping_scale);
}

}  // namespace

double Disturbance::at(double t_s) const {
  double d = constant;
  for (const Sine& s : sines) d += s.amplitude * std::sin(2.0 * kPi * s.frequency_hz * t_s + s.phase_rad);
  return d;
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

void validate_observer_gain(const DiscretePlant& plant, const Eigen::RowVectorXd& L,
                            const std::string& field) {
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
  require(std::isfinite(duration_s) && duration_s >= T && duration_s / T <= kMaxSimulationSamples,
          "simulation.duration_s", format_number(duration_s),
          "a duration from one sample time to " + std::to_string(kMaxSimulationSamples) + " samples [s]");
}

void validate(const ClosedLoopSetup& s, const Scenario& sc) {
  const std::string where = "simulation.scenarios." + sc.name;
  const double T = s.discrete.sample_time_s;
  validate_duration(s.duration_s, T);
  require(s.substeps >= 1 && s.substeps <= kMaxSubsteps, "simulation.substeps", std::to_string(s.substeps),
          "an integer in [1, " + std::to_string(kMaxSubsteps) + "]");
  if (sc.torque_limit_Nm) {
    require(std::isfinite(*sc.torque_limit_Nm) && *sc.torque_limit_Nm > 0.0, where + ".torque_limit_Nm",
            format_number(*sc.torque_limit_Nm), "a limit > 0 [N m]");
  }
  require(std::isfinite(sc.noise_std) && sc.noise_std >= 0.0, where + ".noise_std",
          format_number(sc.noise_std), "a standard deviation >= 0");
  require(!(sc.observer && sc.pi), where + ".observer", "true with a PI controller",
          "the observer with the MPC only");
  require(!sc.observer || sc.observer_gain || s.observer_gain, where + ".observer", "true",
          "an observer: section (gain or pole) or the scenario's observer_gain");
  if (sc.observer) validate_observer_gain(s.discrete, sc.observer_gain ? *sc.observer_gain : *s.observer_gain, where + ".observer_gain");
  if (sc.pi) {
    require(std::isfinite(sc.pi->kp) && std::isfinite(sc.pi->ki), where + ".controller.pi",
            "kp " + format_number(sc.pi->kp) + ", ki " + format_number(sc.pi->ki), "finite gains");
  }
  true_plant(s, sc, where);
}

PiController::PiController(const PiGains& gains, double sample_time_s, std::optional<double> torque_limit_Nm)
    : gains_(gains), sample_time_s_(sample_time_s), torque_limit_Nm_(torque_limit_Nm) {}

void PiController::start(const Eigen::VectorXd&, double) { integral_ = 0.0; }

double PiController::step(double w, const Eigen::VectorXd&, double y) {
  const double e = w - y;
  const double candidate = integral_ + e * sample_time_s_;
  const double u = gains_.kp * e + gains_.ki * candidate;
  if (torque_limit_Nm_ && std::abs(u) > *torque_limit_Nm_) {
    return std::clamp(u, -*torque_limit_Nm_, *torque_limit_Nm_);  // hold the integral
  }
  integral_ = candidate;
  return u;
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
  const std::string where = "simulation.scenarios." + sc.name;
  const double T = s.discrete.sample_time_s;
  const ContinuousPlant plant = true_plant(s, sc, where);
  const Eigen::Index n = plant.A.rows();

  Eigen::VectorXd x = initial_state(plant, s.initial_output);

  const Eigen::VectorXd C_pinv = s.plant.C.transpose() / s.plant.C.squaredNorm();
  const int samples = static_cast<int>(std::lround(s.duration_s / T));
  const double w = s.target_output;
  const double h = T / s.substeps;
  Gaussian noise(sc.noise_seed);

  Trace tr;
  const auto reserve = static_cast<std::size_t>(samples) + 1;
  for (auto* v : {&tr.t_s, &tr.output, &tr.target, &tr.torque_Nm, &tr.disturbance_Nm, &tr.estimate_Nm}) {
    v->reserve(reserve);
  }
  Eigen::VectorXd k1(n), k2(n), k3(n), k4(n), stage(n);
  for (int k = 0; k <= samples; ++k) {
    const double t = k * T;
    const double y = plant.C.dot(x);
    const double y_meas = y + (sc.noise_std > 0.0 ? sc.noise_std * noise.next() : 0.0);
    const Eigen::VectorXd x_meas = x + C_pinv * (y_meas - y);
    if (k == 0) controller.start(x_meas, 0.0);  // x_(-1) = x_0, u_(-1) = 0: de-energized
    const double applied = controller.step(w, x_meas, y_meas);
    tr.t_s.push_back(t);
    tr.output.push_back(y);
    tr.target.push_back(w);
    tr.torque_Nm.push_back(applied);
    tr.disturbance_Nm.push_back(sc.disturbance.at(t));
    tr.estimate_Nm.push_back(controller.estimate());
    if (k == samples) break;
    // RK4 over [t, t + T] with the torque held and d(t) in continuous time, in buffers
    // allocated once (this loop is most of a tune run's time).
    auto f = [&](double d, const Eigen::VectorXd& state, Eigen::VectorXd& out) {
      out.noalias() = plant.A * state;
      out += plant.B * applied + plant.E * d;
    };
    double d_start = sc.disturbance.at(t);  // each substep's end is the next one's start
    for (int j = 0; j < s.substeps; ++j) {
      const double tau = t + j * h;
      const double d_mid = sc.disturbance.at(tau + h / 2);
      const double d_end = sc.disturbance.at(tau + h);
      f(d_start, x, k1);
      stage = x + (h / 2) * k1;
      f(d_mid, stage, k2);
      stage = x + (h / 2) * k2;
      f(d_mid, stage, k3);
      stage = x + h * k3;
      f(d_end, stage, k4);
      x += (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
      d_start = d_end;
    }
    if (!x.allFinite()) {
      tr.diverged_at_s = t + T;
      break;
    }
  }
  return tr;
}

}  // namespace mpctune
