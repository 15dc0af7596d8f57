#include "mpctune/core/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mpctune/core/design.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/metrics.hpp"
#include "test_util.hpp"

namespace mpctune {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kJ = 0.0192, kB = 0.0011, kT = 0.01;
const double kOmega0 = 3058.0 * 2.0 * kPi / 60.0;
const double kOmegaT = kOmega0 * 10.318 / 27.806;

Scenario named(const char* name) {
  Scenario s;
  s.name = name;
  return s;
}

ClosedLoopSetup paper_setup(std::optional<double> observer_gain = std::nullopt) {
  DesignInputs in;
  in.plant = make_shaft(kJ, kB);
  in.sample_time_s = kT;
  in.spec = Poles{{0.8971, 0.1434}, {0.8971, -0.1434}};
  const Design d = design(in);
  ClosedLoopSetup s;
  s.plant = in.plant;
  s.inertia_kgm2 = kJ;
  s.damping_Nms = kB;
  s.discrete = d.discrete;
  s.gain = {d.ackermann.K, d.ackermann.Ky};
  if (observer_gain) s.observer_gain = Eigen::RowVectorXd::Constant(1, *observer_gain);
  s.initial_output = kOmega0;
  s.target_output = kOmegaT;
  s.duration_s = 1.0;
  return s;
}

// Without disturbance the continuous plant under a held torque is exactly the ZOH model:
// the simulation equals the discrete recursion x_(k+1) = Ad x_k + Bd u_k with the same law.
TEST(Simulation, NominalEqualsTheExactDiscreteRecursion) {
  const ClosedLoopSetup s = paper_setup();
  const Trace tr = simulate(s, named("nominal"));
  const double Ad = s.discrete.Ad(0, 0), Bd = s.discrete.Bd(0);
  double x = kOmega0, x_prev = kOmega0, u = 0.0;
  ASSERT_EQ(tr.output.size(), 101u);
  for (std::size_t k = 0; k < tr.output.size(); ++k) {
    u += s.gain.Ky * kOmegaT - (s.gain.Kx(0) * (x - x_prev) + s.gain.Kx(1) * x);
    EXPECT_NEAR(tr.output[k], x, 1e-9 * std::abs(x)) << "k = " << k;
    EXPECT_NEAR(tr.torque_Nm[k], u, 1e-9 * std::max(1.0, std::abs(u))) << "k = " << k;
    x_prev = x;
    x = Ad * x + Bd * u;
  }
}

TEST(Simulation, PaperDisturbanceIsEquation22) {
  const Disturbance d = Disturbance::paper();
  for (double t : {0.0, 0.013, 0.25, 1.7}) {
    EXPECT_NEAR(d.at(t), 2 * std::sin(20 * kPi * t + 1) + 1.5 * std::cos(4 * kPi * t) + 2.1866, 1e-12);
  }
}

// eq. 19 with a constant disturbance: e_k = (1 - L Ed)^k e_0 and e_0 = d (d_hat_0 = 0).
TEST(Observer, ErrorRecursionOnAConstantDisturbance) {
  const double L = 0.5;
  const ClosedLoopSetup s = paper_setup(L);
  Scenario sc = named("constant");
  sc.disturbance.constant = 1.5;
  sc.observer = true;
  const Trace tr = simulate(s, sc);
  const double a = 1.0 - L * s.discrete.Ed(0);
  for (std::size_t k = 0; k < 60; ++k) {
    const double e = 1.5 - tr.estimate_Nm[k];
    EXPECT_NEAR(e, 1.5 * std::pow(a, static_cast<double>(k)), 1e-9) << "k = " << k;
  }
}

// A slowly varying disturbance (a ramp, Delta d = eps per sample). Eq. 20 gives the error of
// the discrete model, eps / (L Ed). Measured against the continuous d(kT) the error is half a
// sample smaller, eps / (L Ed) - eps / 2: over a sample the plant integrates the ramp's mean,
// d(kT + T/2), and that is what the observer sees (docs/theory.md §10).
TEST(Observer, ErrorOnASlowRampApproachesEquation20) {
  for (const double L : {0.5, 2.0}) {
    const ClosedLoopSetup s = paper_setup(L);
    Scenario sc = named("ramp");
    sc.disturbance.sines = {{0.5, 0.05, 0.0}};  // 0.5 sin(0.1 pi t): near t = 0 a ramp
    sc.observer = true;
    const Trace tr = simulate(s, sc);
    const std::size_t k = 80;  // transients gone, sine still nearly linear
    const double eps = tr.disturbance_Nm[k] - tr.disturbance_Nm[k - 1];
    const double bound = eps / (L * s.discrete.Ed(0));
    const double e = tr.disturbance_Nm[k] - tr.estimate_Nm[k];
    EXPECT_NEAR(e, bound - eps / 2, 0.01 * bound) << "L = " << L;
  }
}

TEST(Observer, GainFromPoleAndStabilityMeasure) {
  const ClosedLoopSetup s = paper_setup();
  const Eigen::RowVectorXd L = observer_gain_from_pole(s.discrete, 0.3);
  EXPECT_NEAR(observer_contraction(s.discrete, L), 0.3, 1e-12);
  EXPECT_NEAR(L(0), 0.7 / s.discrete.Ed(0), 1e-12);
  EXPECT_GT(observer_contraction(s.discrete, Eigen::RowVectorXd::Constant(1, 2.5 / s.discrete.Ed(0))), 1.0);
}

// With a torque limit the applied torque never exceeds it, and the integrator follows the
// clip: once the limit lets go, the speed does not overshoot more than without a limit
// (a wound-up integrator would add a large overshoot).
TEST(Simulation, SaturationDoesNotWindUp) {
  const ClosedLoopSetup s = paper_setup();
  Scenario limited = named("limited");
  limited.torque_limit_Nm = 10.0;
  const Trace tr = simulate(s, limited);
  for (double u : tr.torque_Nm) EXPECT_LE(std::abs(u), 10.0 + 1e-12);
  const StepMetrics free_run = step_metrics(simulate(s, named("free")), kOmega0, 0.02, std::nullopt);
  const StepMetrics clipped = step_metrics(tr, kOmega0, 0.02, std::nullopt);
  EXPECT_EQ(clipped.peak_torque_Nm, 10.0);
  EXPECT_LE(clipped.overshoot, free_run.overshoot + 1e-9);
}

TEST(Simulation, InvalidScenariosNameTheField) {
  const ClosedLoopSetup s = paper_setup();
  Scenario obs = named("obs");
  obs.observer = true;
  EXPECT_THROW(simulate(s, obs), Error);  // no observer gain
  Scenario lim = named("lim");
  lim.torque_limit_Nm = 0.0;
  EXPECT_THROW(simulate(s, lim), Error);
  ClosedLoopSetup model = s;
  model.inertia_kgm2.reset();
  Scenario mismatch = named("mismatch");
  mismatch.inertia_scale = 1.2;
  try {
    simulate(model, mismatch);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.scenarios.mismatch.inertia_scale"), std::string::npos) << e.what();
  }
}

TEST(Simulation, NoiseIsReproducibleBySeed) {
  const ClosedLoopSetup s = paper_setup();
  Scenario a = named("a");
  a.noise_std = 1.0;
  a.noise_seed = 7;
  const Trace t1 = simulate(s, a), t2 = simulate(s, a);
  EXPECT_EQ(t1.output, t2.output);
  a.noise_seed = 8;
  EXPECT_NE(simulate(s, a).output, t1.output);
}

// Metrics on sampled analytic second-order step responses (eq. 14), unit step from 0.
Trace analytic(double zeta, double omega_n, double T, double duration) {
  Trace tr;
  const double sigma = zeta * omega_n, wd = omega_n * std::sqrt(1 - zeta * zeta);
  for (int k = 0; k * T <= duration + 1e-12; ++k) {
    const double t = k * T;
    tr.t_s.push_back(t);
    tr.output.push_back(1 - std::exp(-sigma * t) * (std::cos(wd * t) + sigma / wd * std::sin(wd * t)));
    tr.target.push_back(1.0);
    tr.torque_Nm.push_back(0.0);
    tr.disturbance_Nm.push_back(0.0);
    tr.estimate_Nm.push_back(0.0);
  }
  return tr;
}

TEST(Metrics, SecondOrderOvershootSettlingAndRise) {
  const double zeta = 0.5, omega_n = 10.0, T = 1e-4;
  const StepMetrics m = step_metrics(analytic(zeta, omega_n, T, 3.0), 0.0, 0.02, 0.05);
  EXPECT_NEAR(m.overshoot, std::exp(-kPi * zeta / std::sqrt(1 - zeta * zeta)), 1e-6);
  // The settling time lies between the envelope's exact time for the band and one ripple
  // earlier: the response is inside the band where the envelope still is not.
  const double envelope_time = -std::log(0.02 * std::sqrt(1 - zeta * zeta)) / (zeta * omega_n);
  ASSERT_TRUE(m.settling_time_s.has_value());
  EXPECT_LE(*m.settling_time_s, envelope_time + T);
  EXPECT_GE(*m.settling_time_s, envelope_time - kPi / (omega_n * std::sqrt(1 - zeta * zeta)));
  ASSERT_TRUE(m.rise_time_s.has_value());
  // 10-90 % rise time of zeta = 0.5, omega_n = 10: 0.1638 s (root-found on the formula).
  EXPECT_NEAR(*m.rise_time_s, 0.1638, 2e-4);
  ASSERT_TRUE(m.sync_time_s.has_value());
  EXPECT_LT(*m.sync_time_s, *m.settling_time_s);
  EXPECT_NEAR(m.iae, 0.0, 1.0);
}

TEST(Metrics, NotSettledIsReportedAsSuch) {
  const StepMetrics m = step_metrics(analytic(0.05, 10.0, 1e-3, 1.0), 0.0, 0.02, std::nullopt);
  EXPECT_FALSE(m.settling_time_s.has_value());
  EXPECT_FALSE(m.sync_time_s.has_value());
}

}  // namespace
}  // namespace mpctune
