// The closed-loop part of tune, verify and sim: the configured scenarios simulated with a
// gain, their step metrics and the verdict on the nominal one (docs/design.md §1, §2.10, §2.11).
// The MPC in these runs is the controller the ECU runs: the shipped C runtime, in the header's
// scalar, with the values the header emits.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mpctune/config/config.hpp"
#include "mpctune/core/design.hpp"
#include "mpctune/core/metrics.hpp"
#include "mpctune/core/progress.hpp"
#include "mpctune/core/simulation.hpp"

namespace mpctune {

struct ScenarioResult {
  Scenario scenario;
  Trace trace;  ///< speeds in rpm with a shift, else in the output's own units
  /// On `trace`: IAE in rpm s with a shift. None for a run that diverged: a partial trace
  /// measures nothing (trace.diverged_at_s says when it ended).
  std::optional<StepMetrics> metrics;
  /// Overshoot and settling within the spec's tolerances; false for a diverged run; unset when
  /// the spec is given as poles (nothing to judge against).
  std::optional<bool> meets_spec;
  /// Observer runs: eps, the largest change of d between two samples of the run [N m].
  std::optional<double> max_disturbance_change_Nm;
  /// Observer runs: eps / (1 - |1 - L E_d|), what the estimate error settles below for any
  /// disturbance changing by at most eps per sample (observer_error_bound) [N m].
  std::optional<double> disturbance_error_bound_Nm;
};

struct ClosedLoopReport {
  std::vector<ScenarioResult> scenarios;  ///< the nominal one first
  std::optional<Eigen::RowVectorXd> observer_gain;
  std::optional<double> observer_contraction;  ///< |1 - L E_d|
  std::string units;                           ///< "rpm" with a shift, else "output"
  double band = 0.0;                           ///< the settling band, in those units
  std::string failure;                         ///< why the nominal run misses the spec ("" when it meets it)
  /// With a transient spec: what a run must meet, the spec's numbers and the verify: section's
  /// tolerances on them (a run meets the spec when overshoot <= overshoot + its tolerance and it
  /// settles by settling_time_s + its tolerance).
  struct Allowed {
    double overshoot = 0.0, overshoot_tolerance = 0.0, settling_time_s = 0.0, settling_tolerance_s = 0.0;
    /// A measured overshoot at or below this share of the step reads as 0: kResolutionUlps
    /// units in the last place of the header's scalar at the run's largest speed, what the
    /// runtime resolves of the speed (speed_resolution).
    double overshoot_resolution = 0.0;
    /// The overshoot a run is judged by: the measured one, or 0 within the resolution.
    double read(double measured_overshoot) const {
      return measured_overshoot <= overshoot_resolution ? 0.0 : measured_overshoot;
    }
  };
  std::optional<Allowed> allowed;
};

/// How many units in the last place of the header's scalar make the runtime's resolution of the
/// speed: it rounds its reading of y and of w, the change x_k - x_(k-1) and the sum of the torque
/// once each per sample.
inline constexpr double kResolutionUlps = 4.0;

/// The runtime's resolution of the speed, in the output's units: kResolutionUlps units in the
/// last place of the scalar (float or double) at the larger of |y_0| and |w|.
double speed_resolution(const ClosedLoopSetup& setup, bool float_scalar);

/// The step the nominal scenario runs (its start, target, length and torque limit): what the
/// closed_loop rule predicts.
NominalStep nominal_step(const Config& config);

/// The drive's limits of the config's actuator: section (none without one), which the runtime
/// is given.
TorqueLimits drive_limits(const Config& config);

/// What rules out the chosen design at the horizon below the one auto takes (closed_loop rule,
/// N_c = 1): mpctune's simplex finds no diagonal weights for its gain there.
struct HorizonBelow {
  int prediction_horizon = 0;
  /// Every exact match has sum q / r at least this (the Farkas certificate's bound: infinite when
  /// the certificate rules out weights of any size, 0 when the simplex ended without one).
  double refuted_below = 0.0;
  /// The certificate rules out every match with sum q / r below kCertifiedWeightBound: a proof
  /// that no weights there are a design.
  bool certified = false;
};

/// The design inputs of the config with what the closed_loop rule needs: the nominal step and,
/// at N_c = 1 with a `prediction_horizon`, the test of which gains the MPC realizes there (at
/// N_c = 1 the realizable gains grow with Np, so at mpc.horizon_bound it is "at some Np up to
/// the bound").
DesignInputs design_inputs(const Config& config, std::optional<int> prediction_horizon);

/// What every scenario of the config shares, with `gain` as the MPC's gain and the observer
/// section's L.
ClosedLoopSetup closed_loop_setup(const Config& config, const Design& design, const MpcGain& gain);

/// The controller of one scenario: its PI baseline (PiController, in double), or else the MPC
/// as the ECU runs it: runtime/mpctune_runtime.c compiled in float (`float_scalar`) or double,
/// given the gain, A_d, B_d, E_d and L (the scenario's own, or the setup's, when the scenario
/// runs the observer) as the header emits them (emitted_value), and the scenario's torque
/// limit; with `calibration` (header.storage: calibration) the runtime reads them at each start
/// with mpctune_load, as the ECU reads its P_CALIBRATION. Throws Error (header.scalar) for a
/// value the scalar cannot hold.
std::unique_ptr<Controller> make_controller(const ClosedLoopSetup& setup, const Scenario& scenario, bool float_scalar,
                                            bool calibration = false);

/// One run of `scenario` driven by `controller`: the trace in the report's units (rpm with a
/// shift), its step metrics (the spec's band, or 0.02 with poles given), and whether it meets
/// `allowed` (false for a diverged run; unset without `allowed` when it did not diverge).
ScenarioResult run_scenario(const Config& config, const ClosedLoopSetup& setup, const Scenario& scenario,
                            Controller& controller, const std::optional<ClosedLoopReport::Allowed>& allowed);

/// The checks of the observer and every scenario, without simulating (for every command).
void validate_closed_loop(const Config& config, const Design& design);

/// Simulates every scenario of the config with `gain`, the MPC in the config's header.scalar
/// (make_controller), and judges the nominal one against the transient spec (when the spec is
/// one). Throws Error for invalid scenario or observer input.
ClosedLoopReport run_closed_loop(const Config& config, const Design& design, const MpcGain& gain,
                                 const Progress& progress = {});

}  // namespace mpctune
