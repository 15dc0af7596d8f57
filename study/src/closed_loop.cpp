#include "mpctune/study/closed_loop.hpp"

#include <cmath>

#include "mpctune/codegen/header.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/shift.hpp"
#include "mpctune/core/text.hpp"
#include "mpctune/core/units.hpp"
#include "mpctune/tuner/tuner.hpp"
#include "runtime_mpc.hpp"

namespace mpctune {
namespace {

std::optional<Eigen::RowVectorXd> observer_gain(const Config& c, const DiscretePlant& plant) {
  if (c.observer_pole) {
    if (!(std::abs(*c.observer_pole) < 1.0)) {
      throw_invalid("observer.pole", format_number(*c.observer_pole), "a pole in (-1, 1) (eq. 19 contracts)");
    }
    const Eigen::RowVectorXd L = observer_gain_from_pole(plant, *c.observer_pole);
    validate_observer_gain(plant, L, "observer.pole");
    return L;
  }
  if (c.observer_gain) {
    validate_observer_gain(plant, *c.observer_gain, "observer.gain");
    return *c.observer_gain;
  }
  return std::nullopt;
}

}  // namespace

double speed_resolution(const ClosedLoopSetup& s, bool float_scalar) {
  const double top = std::max(std::abs(s.initial_output), std::abs(s.target_output));
  const double ulp =
      float_scalar ? static_cast<double>(std::nextafter(static_cast<float>(top), HUGE_VALF) - static_cast<float>(top))
                   : std::nextafter(top, HUGE_VAL) - top;
  return kResolutionUlps * ulp;
}

NominalStep nominal_step(const Config& c) {
  NominalStep step;
  step.duration_s = c.duration_s;
  if (c.shift) {
    step.initial_output = c.shift->motor_speed_rpm * kRadPerSecPerRpm;
    step.target_output = target_speed_rpm(*c.shift) * kRadPerSecPerRpm;
  } else {
    step.initial_output = c.step_initial.value_or(0.0);
    step.target_output = c.step_target.value_or(1.0);
  }
  step.torque_limit_Nm = scenarios_to_run(c).front().torque_limit_Nm;
  step.actuator = c.actuator;
  return step;
}

DesignInputs design_inputs(const Config& c, std::optional<int> prediction_horizon) {
  DesignInputs inputs = c.design;
  const auto* spec = std::get_if<TransientSpec>(&c.design.spec);
  if (!spec || spec->rule != SettlingRule::kClosedLoop) return inputs;
  inputs.nominal = nominal_step(c);
  // At N_c = 1 mpctune's simplex decides which gains diagonal weights reach; at N_c > 1 the
  // tuner's solve tries the designs found, and when none is reached it has the last word.
  if (c.extra_poles_by_weights) {
    // Without a horizon, the most the weights can do: what they realize grows with Np.
    const int np = prediction_horizon.value_or(kMaxHorizonSearch);
    inputs.placement_horizon = np;
    inputs.placement_longest = !prediction_horizon || np >= c.horizon_bound;
    inputs.by_weights = [np](const IncrementalModel& model, const std::array<Pole, 2>& pair, double radius,
                             double least) { return gain_with_dominant_pair(model, pair, radius, least, np); };
  }
  if (c.control_horizon > 1 && prediction_horizon && !c.weights_q) {
    // No cheap test here: the tuner's own solve, asked of the designs found only, and only when
    // the weights are to be found (with a weights: section the design is what they are checked
    // against, not a choice).
    const int np = *prediction_horizon, nc = c.control_horizon;
    inputs.realizable_choice = [np, nc](const IncrementalModel& model, const Eigen::RowVectorXd& K) {
      return realizes_gain(model, K, np, nc);
    };
  }
  if (c.control_horizon == 1 && prediction_horizon) {
    const int np = *prediction_horizon;
    inputs.realizable = [np](const IncrementalModel& model, const Eigen::RowVectorXd& K) {
      return gain_realization(model, K, np).realized;
    };
    inputs.realized_where = np == c.horizon_bound ? "at some Np up to " + std::to_string(np) + " (mpc.horizon_bound)"
                                                  : "at Np = " + std::to_string(np);
  }
  return inputs;
}

TorqueLimits drive_limits(const Config& c) {
  TorqueLimits limits;
  if (c.actuator) {
    limits.low_Nm = c.actuator->torque_min_Nm;
    limits.high_Nm = c.actuator->torque_max_Nm;
    limits.rate_Nm_per_s = c.actuator->torque_rate_max_Nm_per_s.value_or(HUGE_VAL);
  }
  return limits;
}

ClosedLoopSetup closed_loop_setup(const Config& c, const Design& d, const MpcGain& gain) {
  ClosedLoopSetup setup;
  setup.plant = c.design.plant;
  if (c.shaft) {
    setup.inertia_kgm2 = c.inertia;
    setup.damping_Nms = c.damping;
  }
  setup.discrete = d.discrete;
  setup.gain = gain;
  setup.observer_gain = observer_gain(c, d.discrete);
  setup.drive = drive_limits(c);
  const NominalStep step = nominal_step(c);
  setup.duration_s = step.duration_s;
  setup.initial_output = step.initial_output;
  setup.target_output = step.target_output;
  return setup;
}

std::unique_ptr<Controller> make_controller(const ClosedLoopSetup& s, const Scenario& sc, bool float_scalar,
                                            bool calibration) {
  validate(s, sc);  // an observer run has its L, a PI run no observer
  const TorqueLimits limits = run_limits(s, sc);
  if (sc.pi) return std::make_unique<PiController>(*sc.pi, s.discrete.sample_time_s, limits);
  const auto emitted = [float_scalar](double v) { return emitted_value(v, float_scalar); };
  RuntimeMpcValues v;
  v.kx = s.gain.Kx.unaryExpr(emitted);
  v.ky = emitted(s.gain.Ky);
  v.ad = s.discrete.Ad.unaryExpr(emitted);
  v.bd = s.discrete.Bd.unaryExpr(emitted);
  v.ed = s.discrete.Ed.unaryExpr(emitted);
  if (sc.observer) v.observer_gain = (sc.observer_gain ? *sc.observer_gain : *s.observer_gain).unaryExpr(emitted);
  v.sample_time_s = emitted(s.discrete.sample_time_s);
  // A limit as the header writes it; none is the runtime's MPCTUNE_RT_NO_LIMIT
  const auto emitted_limit = [&](double limit) { return std::isfinite(limit) ? emitted(limit) : limit; };
  v.limits = {emitted_limit(limits.low_Nm), emitted_limit(limits.high_Nm), emitted_limit(limits.rate_Nm_per_s)};
  v.calibration = calibration;
  return float_scalar ? runtime_float::make_runtime_mpc(v) : runtime_double::make_runtime_mpc(v);
}

ScenarioResult run_scenario(const Config& c, const ClosedLoopSetup& setup, const Scenario& scenario,
                            Controller& controller, const std::optional<ClosedLoopReport::Allowed>& allowed) {
  const double scale = c.shift ? 1.0 / kRadPerSecPerRpm : 1.0;  // display units per output unit
  const auto* spec = std::get_if<TransientSpec>(&c.design.spec);
  ScenarioResult r;
  r.scenario = scenario;
  r.trace = simulate(setup, scenario, controller);
  for (double& y : r.trace.output) y *= scale;
  for (double& w : r.trace.target) w *= scale;
  if (r.trace.diverged_at_s) {
    r.meets_spec = false;
    return r;
  }
  const StepMetrics m = step_metrics(r.trace, setup.initial_output * scale,
                                     spec ? spec->settling_band : kDefaultSettlingBand, c.sync_tolerance_rpm);
  r.metrics = m;
  if (allowed) {
    r.meets_spec = allowed->read(m.overshoot) <= allowed->overshoot + allowed->overshoot_tolerance &&
                   m.settling_time_s.has_value() &&
                   within_samples(*m.settling_time_s, allowed->settling_time_s + allowed->settling_tolerance_s,
                                  setup.discrete.sample_time_s);
  }
  return r;
}

void validate_closed_loop(const Config& c, const Design& d) {
  const ClosedLoopSetup setup = closed_loop_setup(c, d, {d.ackermann.K, d.ackermann.Ky});
  for (const Scenario& scenario : scenarios_to_run(c)) validate(setup, scenario);
}

ClosedLoopReport run_closed_loop(const Config& c, const Design& d, const MpcGain& gain, const Progress& progress) {
  ClosedLoopReport report;
  const ClosedLoopSetup setup = closed_loop_setup(c, d, gain);
  report.observer_gain = setup.observer_gain;
  if (setup.observer_gain) report.observer_contraction = observer_contraction(d.discrete, *setup.observer_gain);
  const double scale = c.shift ? 1.0 / kRadPerSecPerRpm : 1.0;  // display units per output unit
  report.units = c.shift ? "rpm" : "output";
  const auto* spec = std::get_if<TransientSpec>(&c.design.spec);
  const double band = spec ? spec->settling_band : kDefaultSettlingBand;
  const double T = d.discrete.sample_time_s;
  if (spec) {
    report.allowed = ClosedLoopReport::Allowed{
        spec->overshoot, c.overshoot_tolerance, spec->settling_time_s, c.settling_tolerance_s.value_or(T),
        speed_resolution(setup, c.header_float) / std::abs(setup.target_output - setup.initial_output)};
  }
  report.band = band * std::abs(setup.target_output - setup.initial_output) * scale;

  for (const Scenario& scenario : scenarios_to_run(c)) {
    report_progress(progress, "simulating the scenario " + scenario.name);
    ScenarioResult r = run_scenario(
        c, setup, scenario, *make_controller(setup, scenario, c.header_float, c.header_calibration), report.allowed);
    if (scenario.observer) {
      double eps = 0.0;
      for (std::size_t k = 1; k < r.trace.disturbance_Nm.size(); ++k) {
        eps = std::max(eps, std::abs(r.trace.disturbance_Nm[k] - r.trace.disturbance_Nm[k - 1]));
      }
      const Eigen::RowVectorXd& L = scenario.observer_gain ? *scenario.observer_gain : *setup.observer_gain;
      r.max_disturbance_change_Nm = eps;
      r.disturbance_error_bound_Nm = observer_error_bound(d.discrete, L, eps);
    }
    report.scenarios.push_back(r);
  }
  const ScenarioResult& nominal = report.scenarios.front();
  if (nominal.trace.diverged_at_s) {
    report.failure = "the nominal closed loop diverged at t = " + readable(*nominal.trace.diverged_at_s) + " s";
  } else if (const auto& a = report.allowed; a && !*nominal.meets_spec) {
    const StepMetrics& m = *nominal.metrics;  // a run that did not diverge has its metrics
    report.failure =
        "the nominal closed loop misses the spec: overshoot " + readable(m.overshoot) + " (allowed " +
        readable(a->overshoot + a->overshoot_tolerance) + "), " +
        (m.settling_time_s ? "settling time " + readable(*m.settling_time_s) + " s" : std::string(kNotSettledText)) +
        " (allowed " + readable(a->settling_time_s + a->settling_tolerance_s) + " s)";
  }
  return report;
}

}  // namespace mpctune
