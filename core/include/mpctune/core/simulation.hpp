// Closed-loop simulation (docs/design.md §2.9, §2.10, docs/theory.md §10): the
// continuous plant integrated exactly over each sample (the torque held, the disturbance's
// constant and sines in continuous time, by matrix exponentials), and the
// controller at the sample rate behind the Controller interface: the incremental MPC of eq. 12
// with the disturbance observer of eq. 18 as the ECU runs it (the C runtime, provided by
// mpctune::study), or the discrete PI baseline (PiController, here).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mpctune/core/mpc.hpp"
#include "mpctune/core/plant.hpp"

namespace mpctune {

struct Sine {
  double amplitude = 0.0;     ///< [N m]
  double frequency_hz = 0.0;  ///< [Hz]
  double phase_rad = 0.0;     ///< [rad]
};

/// d(t) = constant + sum a sin(2 pi f t + phase) [N m], evaluated in continuous time.
struct Disturbance {
  double constant = 0.0;
  std::vector<Sine> sines;
  double at(double t_s) const;
  /// |d(t)| <= |constant| + sum |a| for every t [N m].
  double bound() const;
  /// eq. 22: d(t) = 2 sin(20 pi t + 1) + 1.5 cos(4 pi t) + 2.1866.
  static Disturbance paper();
};

/// A discrete PI on the output error e = w - y: u_k = kp e_k + ki T sum_(j <= k) e_j.
struct PiGains {
  double kp = 0.0;  ///< [N m per output unit]
  double ki = 0.0;  ///< [N m per output unit and second]
};

/// One closed-loop run.
struct Scenario {
  std::string name;
  Disturbance disturbance;
  bool observer = false;                            ///< add the disturbance observer (MPC only)
  std::optional<Eigen::RowVectorXd> observer_gain;  ///< this run's L instead of the setup's
  std::optional<double> torque_limit_Nm;            ///< |applied torque| <= limit, with anti-windup
  double inertia_scale = 1.0;                       ///< true J = scale * J (shaft plants only)
  double damping_scale = 1.0;                       ///< true b = scale * b (shaft plants only)
  double noise_std = 0.0;                           ///< measurement noise on y, standard deviation
  std::uint32_t noise_seed = 1;                     ///< the noise is the same for the same seed
  std::optional<PiGains> pi;                        ///< the PI baseline instead of the MPC
};

/// The limits the controller holds the applied torque to (the runtime's clamp, with
/// anti-windup): the drive's (actuator:), which a scenario's torque_limit_Nm may lower. The torque
/// limits win over the rate.
struct TorqueLimits {
  double low_Nm = -HUGE_VAL, high_Nm = HUGE_VAL;  ///< [N m]
  double rate_Nm_per_s = HUGE_VAL;                ///< max |u_k - u_(k-1)| / T, the first from the start torque [N m/s]
};

/// What all scenarios of one design share. simulate() uses the plant and the run's numbers;
/// the gain and L are for the MPC controller that drives it.
struct ClosedLoopSetup {
  ContinuousPlant plant;                            ///< the design model
  std::optional<double> inertia_kgm2, damping_Nms;  ///< set for a shaft (enables mismatch)
  DiscretePlant discrete;                           ///< discretize(plant, T): the nominal runs integrate with it
  MpcGain gain;                                     ///< the MPC's gain
  std::optional<Eigen::RowVectorXd> observer_gain;  ///< L (1 x n), required by observer runs
  TorqueLimits drive;                               ///< the drive's limits (actuator:), none by default
  double initial_output = 0.0;                      ///< y at t = 0 (omega_0 for a shift) [output units]
  double target_output = 1.0;                       ///< w (omega_T for a shift)
  double duration_s = 2.0;
};

/// Samples k = 0 .. round(duration / T) at t = kT.
struct Trace {
  std::vector<double> t_s;
  std::vector<double> output;          ///< true plant output y (before measurement noise)
  std::vector<double> target;          ///< w
  std::vector<double> torque_Nm;       ///< applied torque over [kT, (k+1)T)
  std::vector<double> disturbance_Nm;  ///< d(kT)
  std::vector<double> estimate_Nm;     ///< observer estimate d_hat_k (0 without an observer)
  /// Set when the state stopped being finite; the trace ends at the last finite sample.
  std::optional<double> diverged_at_s;
  /// A prediction that stopped once it had failed (predict_step's stop_above).
  bool stopped_early = false;
};

/// What drives the plant in a run, at the sample rate. simulate() calls start() once, then
/// step() at every sample k = 0, 1, ... with what the sensors measure.
class Controller {
 public:
  virtual ~Controller() = default;
  /// Before sample 0: the measured state x_0 and the torque the motor applies then.
  virtual void start(const Eigen::VectorXd& x, double torque_Nm) = 0;
  /// Sample k: the target w, the measured state x_k and output y_k. Returns the torque applied
  /// over [kT, (k+1)T), after the controller's own torque limit.
  virtual double step(double w, const Eigen::VectorXd& x, double y) = 0;
  /// The disturbance estimate d_hat_k of the last step [N m]; 0 without an observer.
  virtual double estimate() const { return 0.0; }
};

/// The limits of `scenario`'s run: the setup's drive limits, lowered by its torque_limit_Nm.
TorqueLimits run_limits(const ClosedLoopSetup& setup, const Scenario& scenario);

/// The PI baseline u_k = kp e_k + ki T sum_(j <= k) e_j on e = w - y, in double. Within limits
/// the torque is clipped and the sum holds while it is (conditional integration).
class PiController final : public Controller {
 public:
  PiController(const PiGains& gains, double sample_time_s, const TorqueLimits& limits);
  void start(const Eigen::VectorXd& x, double torque_Nm) override;
  double step(double w, const Eigen::VectorXd& x, double y) override;

 private:
  PiGains gains_;
  double sample_time_s_;
  TorqueLimits limits_;
  double integral_ = 0.0;  ///< T sum e_j
  double applied_ = 0.0;   ///< the last torque applied
};

/// Most samples one run may have (duration_s / T).
inline constexpr int kMaxSimulationSamples = 1000000;

/// Throws Error(kInvalidInput) naming simulation.duration_s unless a run of duration_s at the
/// sample time T has from 1 to kMaxSimulationSamples samples.
void validate_duration(double duration_s, double T);

/// The checks simulate() makes before running, on their own: every command validates the
/// scenarios of a config this way, whether or not it simulates.
void validate(const ClosedLoopSetup& setup, const Scenario& scenario);

/// The state every run starts from: the steady state of `plant` at the output y0, from
/// [A B; C 0] [x; u] = [0; y0]. The controller starts de-energized (u_(-1) = 0), so this is not
/// an equilibrium of the run unless A x = 0 (docs/theory.md §10).
Eigen::VectorXd initial_state(const ContinuousPlant& plant, double initial_output);

/// Runs one scenario with `controller` (the scenario's: its PI, or the MPC with or without the
/// observer and with the scenario's torque limit, as the caller built it). The run starts at
/// the steady state of the initial output with the motor de-energized, start(x_0, 0) (docs/design.md §2.10);
/// the measured output carries the scenario's noise. A run whose state leaves the finite
/// numbers ends there and says when (Trace::diverged_at_s): a result, not an error. Throws
/// Error(kInvalidInput) naming the scenario's field for a mismatch on a non-shaft plant, an
/// observer run without a gain, observer with PI, a non-positive torque limit, scale or
/// duration.
Trace simulate(const ClosedLoopSetup& setup, const Scenario& scenario, Controller& controller);

/// The observer gain for a pole p of the error recursion (eq. 19): L = (1 - p) E_d^+.
Eigen::RowVectorXd observer_gain_from_pole(const DiscretePlant& plant, double pole);

/// |1 - L E_d| (eq. 21): the observer error contracts when it is below 1.
double observer_contraction(const DiscretePlant& plant, const Eigen::RowVectorXd& L);

/// The disturbance-error bound eps / (1 - |1 - L E_d|). For a disturbance that changes by at
/// most eps per sample, the estimate error of eq. 19, e_(k+1) = (1 - L E_d) e_k + Delta d_k,
/// obeys |e_k| <= |1 - L E_d|^k |e_0| + eps (1 - |1 - L E_d|^k) / (1 - |1 - L E_d|), so it
/// settles below this bound. The bound is sharp: when L E_d <= 1 a ramp reaches it, and it
/// equals eq. 20's eps / (L E_d); when L E_d > 1 a Delta d of alternating sign reaches it, and
/// eq. 20's value (the ramp's error) is smaller. Infinite when |1 - L E_d| >= 1.
double observer_error_bound(const DiscretePlant& plant, const Eigen::RowVectorXd& L, double eps);

/// Throws Error(kInvalidInput) naming `field` unless L has n finite entries and
/// |1 - L E_d| < 1 (eq. 21; for the shaft 0 < L < 2 / E_d).
void validate_observer_gain(const DiscretePlant& plant, const Eigen::RowVectorXd& L, const std::string& field);

}  // namespace mpctune
