#include "mpctune/core/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "mpctune/core/design.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/metrics.hpp"
#include "mpctune/core/units.hpp"
#include "mpctune/study/closed_loop.hpp"
#include "test_util.hpp"

namespace mpctune {
namespace {

constexpr double kJ = 0.0192, kB = 0.0011, kT = 0.01;
const double kOmega0 = 3058.0 * kRadPerSecPerRpm;
const double kOmegaT = kOmega0 * 10.318 / 27.806;

/// One run with the scenario's controller: the MPC is the C runtime in double (make_controller),
/// so that these checks of the law, the observer and the limit hold to double's precision.
Trace run(const ClosedLoopSetup& s, const Scenario& sc) { return simulate(s, sc, *make_controller(s, sc, false)); }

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
  const Trace tr = run(s, named("nominal"));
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

// With the paper's disturbance (a constant and two sines) the run is the continuous plant
// integrated exactly over each sample. The shaft J w' = -b w + u + d(t) has the closed form
// w(t0 + T) = e^(-aT) w(t0) + (1/J) integral_0^T e^(-a(T-s)) (u + d(t0 + s)) ds, a = b/J, and
// for d = A sin(omega t + phi) the integral is [e^(-a(T-s)) (a sin - omega cos)(omega (t0 + s)
// + phi)] / (a^2 + omega^2) between 0 and T. Written here from that formula, with std::sin at
// every sample, apart from the simulator's matrix exponentials and oscillator recurrence.
TEST(Simulation, DisturbedRunIsTheContinuousPlantExactlyOverEachSample) {
  ClosedLoopSetup s = paper_setup(2.0);
  s.duration_s = 2.0;
  Scenario sc = named("compensated");
  sc.disturbance = Disturbance::paper();
  sc.observer = true;
  const Trace tr = run(s, sc);
  const double a = kB / kJ, decay = std::exp(-a * kT);
  ASSERT_EQ(tr.output.size(), 201u);
  double w = tr.output[0];
  double worst = 0.0;
  for (std::size_t k = 0; k + 1 < tr.output.size(); ++k) {
    const double t0 = static_cast<double>(k) * kT;
    EXPECT_NEAR(tr.disturbance_Nm[k], sc.disturbance.at(t0), 1e-12) << "k = " << k;
    double forced = (tr.torque_Nm[k] + sc.disturbance.constant) * (1.0 - decay) / a;
    for (const Sine& sine : sc.disturbance.sines) {
      const double omega = 2.0 * kPi * sine.frequency_hz;
      auto part = [&](double t) {
        return a * std::sin(omega * t + sine.phase_rad) - omega * std::cos(omega * t + sine.phase_rad);
      };
      forced += sine.amplitude * (part(t0 + kT) - decay * part(t0)) / (a * a + omega * omega);
    }
    w = decay * w + forced / kJ;
    worst = std::max(worst, std::abs(tr.output[k + 1] - w) / std::abs(w));
  }
  EXPECT_LT(worst, 1e-13);
}

// The oscillator that carries a sine turns by exactly omega T per sample (its rotation comes
// from cos and sin of omega T), so even a fast sine over a long run stays the sine: 10^5
// samples of a 120 kHz sine (7540 rad per sample) against sin(k omega T + phi) in long double.
TEST(Simulation, AFastSineStaysOnItsPhaseOverALongRun) {
  ClosedLoopSetup s = paper_setup();
  s.duration_s = 1000.0;
  Scenario sc = named("fast");
  sc.disturbance.sines = {{1.0, 1.2e5, 0.3}};
  const Trace tr = run(s, sc);
  ASSERT_EQ(tr.disturbance_Nm.size(), 100001u);
  const double step = 2.0 * kPi * 1.2e5 * kT;  // omega T as the simulator forms it
  double worst = 0.0;
  for (std::size_t k = 0; k < tr.disturbance_Nm.size(); ++k) {
    const long double angle = static_cast<long double>(k) * static_cast<long double>(step) + 0.3L;
    worst = std::max(worst, std::abs(tr.disturbance_Nm[k] - static_cast<double>(std::sin(angle))));
  }
  EXPECT_LT(worst, 2e-10);  // 3.8e-11 measured; with expm's R it was 1.2e-9
}

// The nominal shift of docs/validation.md (spec 15 %, 0.4 s, 50 rpm, envelope rule): the step
// error does not stay below the envelope e^(-sigma t). It reaches 1.117 e^(-sigma t) at
// 0.03 s and is above it again for a few samples after each extremum (0.21 to 0.26 s, ...);
// the extrema themselves lie just under it. It settles at 0.32 s, early, because the
// extremum after the overshoot (0.0226 of the step at 0.41 s, the continuous delta^2 =
// 0.0225) is already inside the band beta = 0.026. The paper's printed poles settle at 0.30 s.
// The run starts with u_(-1) = 0, not at equilibrium (b w_0 = 0.35 N m); from equilibrium the
// overshoot would be 15.04 % instead of 15.05 %.
TEST(Simulation, StepErrorLeavesTheEnvelopeButSettlesEarly) {
  TransientSpec spec;
  spec.overshoot = 0.15;
  spec.settling_time_s = 0.4;
  spec.settling_band = 50.0 / (3058.0 * (1.0 - 10.318 / 27.806));
  DesignInputs in;
  in.plant = make_shaft(kJ, kB);
  in.sample_time_s = kT;
  in.spec = spec;
  const Design d = design(in);
  ClosedLoopSetup s = paper_setup();
  s.gain = {d.ackermann.K, d.ackermann.Ky};
  const Trace tr = run(s, named("nominal"));
  const double sigma = d.second_order->sigma, beta = spec.settling_band;
  std::vector<double> e, ratio;
  for (std::size_t k = 0; k < tr.output.size(); ++k) {
    e.push_back((tr.output[k] - kOmegaT) / (kOmega0 - kOmegaT));
    ratio.push_back(std::abs(e[k]) / std::exp(-sigma * tr.t_s[k]));
  }
  EXPECT_NEAR(beta, 0.026, 1e-4);
  EXPECT_NEAR(ratio[3], 1.1167, 1e-4);
  EXPECT_EQ(std::max_element(ratio.begin(), ratio.begin() + 15) - ratio.begin(), 3);
  for (int k = 21; k <= 26; ++k) EXPECT_GT(ratio[k], 1.0) << "k = " << k;
  for (int k : {20, 41, 62}) {  // the extrema of the error: local maxima of |e|, under the envelope
    EXPECT_GT(std::abs(e[k]), std::max(std::abs(e[k - 1]), std::abs(e[k + 1]))) << "k = " << k;
    EXPECT_LT(ratio[k], 1.0) << "k = " << k;
    EXPECT_GT(ratio[k], 0.9) << "k = " << k;
  }
  EXPECT_NEAR(-e[20], 0.1505, 1e-4);
  EXPECT_NEAR(e[41], 0.0226, 1e-4);
  EXPECT_LT(e[41], beta);
  const StepMetrics m = step_metrics(tr, kOmega0, beta, std::nullopt);
  ASSERT_TRUE(m.settling_time_s.has_value());
  EXPECT_NEAR(*m.settling_time_s, 0.32, 1e-9);
  EXPECT_NEAR(m.overshoot, 0.15052, 1e-5);

  const StepMetrics paper = step_metrics(run(paper_setup(), named("paper")), kOmega0, beta, std::nullopt);
  ASSERT_TRUE(paper.settling_time_s.has_value());
  EXPECT_NEAR(*paper.settling_time_s, 0.30, 1e-9);

  // From equilibrium: the exact discrete recursion with u_(-1) = b w_0.
  EXPECT_NEAR(kB * kOmega0, 0.352, 5e-4);
  EXPECT_NEAR(kB * kOmega0 / kJ, 18.35, 5e-3);
  const double Ad = s.discrete.Ad(0, 0), Bd = s.discrete.Bd(0);
  double x = kOmega0, x_prev = kOmega0, u = kB * kOmega0, peak = 0.0;
  for (int k = 0; k <= 100; ++k) {
    u += s.gain.Ky * kOmegaT - (s.gain.Kx(0) * (x - x_prev) + s.gain.Kx(1) * x);
    peak = std::max(peak, (kOmegaT - x) / (kOmega0 - kOmegaT));
    x_prev = x;
    x = Ad * x + Bd * u;
  }
  EXPECT_NEAR(peak, 0.15039, 1e-5);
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
  const Trace tr = run(s, sc);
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
    const Trace tr = run(s, sc);
    const std::size_t k = 80;  // transients gone, sine still nearly linear
    const double eps = tr.disturbance_Nm[k] - tr.disturbance_Nm[k - 1];
    const double bound = eps / (L * s.discrete.Ed(0));
    const double e = tr.disturbance_Nm[k] - tr.estimate_Nm[k];
    EXPECT_NEAR(e, bound - eps / 2, 0.01 * bound) << "L = " << L;
  }
}

// The disturbance-error bound eps / (1 - |1 - L Ed|) on the error recursion of eq. 19,
// e_(k+1) = (1 - L Ed) e_k + Delta d_k with |Delta d_k| <= eps, driven here directly. It is
// never exceeded (by a ramp, an alternating Delta d or random ones), and it is reached: by the
// ramp when L Ed < 1, by the alternating Delta d when L Ed > 1. Eq. 20's eps / (L Ed) is the
// ramp's error; for L Ed > 1 the alternating disturbance exceeds it.
TEST(Observer, ErrorBoundIsSharpForRampAndAlternatingDisturbances) {
  const DiscretePlant plant = paper_setup().discrete;
  const double Ed = plant.Ed(0), eps = 1.0;
  auto settle = [](double a, auto delta, int steps, double* peak) {  // e_0 = 0
    double e = 0.0;
    *peak = 0.0;
    for (int k = 0; k < steps; ++k) {
      e = a * e + delta(k);
      *peak = std::max(*peak, std::abs(e));
    }
    return std::abs(e);
  };
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> change(-eps, eps);
  for (const double LEd : {0.26034208, 0.5, 0.9, 1.04136833, 1.5, 1.9}) {  // 0.26, 1.04: L = 0.5, 2
    const Eigen::RowVectorXd L = Eigen::RowVectorXd::Constant(1, LEd / Ed);
    const double a = 1.0 - LEd, bound = observer_error_bound(plant, L, eps);
    EXPECT_NEAR(bound, eps / (1.0 - std::abs(a)), 1e-12 * bound);
    double ramp_peak = 0.0, alt_peak = 0.0, random_peak = 0.0;
    const double ramp = settle(
        a, [&](int) { return eps; }, 2000, &ramp_peak);
    const double alternating = settle(
        a, [&](int k) { return k % 2 ? -eps : eps; }, 2000, &alt_peak);
    EXPECT_LE(ramp_peak, bound * (1 + 1e-12)) << "L Ed = " << LEd;
    EXPECT_LE(alt_peak, bound * (1 + 1e-12)) << "L Ed = " << LEd;
    for (int run = 0; run < 20; ++run) {
      double peak = 0.0;
      settle(
          a, [&](int) { return change(rng); }, 500, &peak);
      random_peak = std::max(random_peak, peak);
    }
    EXPECT_LE(random_peak, bound) << "L Ed = " << LEd;
    EXPECT_NEAR(ramp, eps / LEd, 1e-9 * bound) << "L Ed = " << LEd;  // eq. 20: the ramp's error
    EXPECT_NEAR(alternating, eps / (2.0 - LEd), 1e-9 * bound) << "L Ed = " << LEd;
    if (LEd < 1.0) {
      EXPECT_NEAR(ramp, bound, 1e-9 * bound) << "L Ed = " << LEd;
      EXPECT_LT(alternating, 0.9 * bound) << "L Ed = " << LEd;
    } else {
      EXPECT_NEAR(alternating, bound, 1e-9 * bound) << "L Ed = " << LEd;
      EXPECT_LT(ramp, bound) << "L Ed = " << LEd;
    }
  }
  // The paper's shaft at L = 2: the bound is 1.043 eps, eq. 20 gives 0.960 eps.
  EXPECT_NEAR(observer_error_bound(plant, Eigen::RowVectorXd::Constant(1, 2.0), eps), 1.0432, 5e-5);
  EXPECT_NEAR(eps / (2.0 * Ed), 0.9603, 5e-5);
  EXPECT_TRUE(std::isinf(observer_error_bound(plant, Eigen::RowVectorXd::Constant(1, 2.0 / Ed), eps)));
}

/// The disturbance the ZOH model sees over sample k, d averaged over [kT, (k+1)T] with the
/// weights of E_d = int_0^T e^(A (T - tau)) E dtau (shaft: scalars), by Simpson's rule.
std::vector<double> seen_disturbance(const ClosedLoopSetup& s, const Disturbance& d, std::size_t samples) {
  const double A = s.plant.A(0, 0), E = s.plant.E(0), Ed = s.discrete.Ed(0), T = s.discrete.sample_time_s;
  const int n = 400;
  const double h = T / n;
  std::vector<double> seen;
  for (std::size_t k = 0; k < samples; ++k) {
    double sum = 0.0;
    for (int j = 0; j <= n; ++j) {
      const double tau = j * h, w = (j == 0 || j == n) ? 1.0 : (j % 2 ? 4.0 : 2.0);
      sum += w * std::exp(A * (T - tau)) * E * d.at(static_cast<double>(k) * T + tau);
    }
    seen.push_back(sum * h / 3.0 / Ed);
  }
  return seen;
}

// The observer of the simulation (eq. 18, plant integrated in continuous time) against the
// bound. Its error against the disturbance the plant sees over each sample, e_k = dbar_k -
// d_hat_k, follows eq. 19 with Delta dbar_k; it stays within |1 - L Ed|^k |e_0| plus the
// bound's share for eps = max |Delta dbar|, and reaches the bound: a 50 Hz sine (half the
// sample rate) makes dbar alternate, the worst case for L Ed > 1, and a slow sine is a ramp,
// the worst case for L Ed < 1. Eq. 22's disturbance stays within the bound the report gives,
// with eps measured on the samples d(kT).
TEST(Observer, SimulatedErrorStaysWithinTheBoundAndReachesIt) {
  Disturbance alternating, ramp;
  alternating.sines = {{1.0, 0.5 / kT, 0.0}};
  ramp.sines = {{10.0, 0.01, 0.0}};  // slope 0.63 N m/s, within 0.2 % of it over the run
  enum Expect { kReachesTheBound, kStaysWellBelow, kReportBound };
  struct Case {
    const char* name;
    double LEd;
    const Disturbance* d;
    Expect expect;
  };
  const Disturbance paper = Disturbance::paper();
  for (const Case& c :
       {Case{"alternating", 1.5, &alternating, kReachesTheBound},
        Case{"alternating", 0.5, &alternating, kStaysWellBelow}, Case{"ramp", 0.5, &ramp, kReachesTheBound},
        Case{"ramp", 1.5, &ramp, kStaysWellBelow}, Case{"eq. 22", 2.0 * 0.52068416, &paper, kReportBound},  // L = 2
        Case{"eq. 22", 0.5 * 0.52068416, &paper, kReportBound}}) {                                          // L = 0.5
    SCOPED_TRACE(std::string(c.name) + ", L Ed = " + std::to_string(c.LEd));
    ClosedLoopSetup s = paper_setup();
    const Eigen::RowVectorXd L = Eigen::RowVectorXd::Constant(1, c.LEd / s.discrete.Ed(0));
    s.observer_gain = L;
    Scenario sc = named(c.name);
    sc.disturbance = *c.d;
    sc.observer = true;
    const Trace tr = run(s, sc);
    const std::vector<double> seen = seen_disturbance(s, *c.d, tr.t_s.size());
    const double a = 1.0 - L.dot(s.discrete.Ed), scale = std::abs(seen[0]) + 1.0;
    double eps = 0.0, eps_samples = 0.0;
    for (std::size_t k = 1; k < seen.size(); ++k) {
      eps = std::max(eps, std::abs(seen[k] - seen[k - 1]));
      eps_samples = std::max(eps_samples, std::abs(tr.disturbance_Nm[k] - tr.disturbance_Nm[k - 1]));
    }
    const double bound = observer_error_bound(s.discrete, L, eps);
    const double e0 = seen[0] - tr.estimate_Nm[0];
    double late_min = bound, late_max = 0.0;
    for (std::size_t k = 0; k < seen.size(); ++k) {
      const double e = seen[k] - tr.estimate_Nm[k];
      if (k + 1 < seen.size()) {
        const double next = seen[k + 1] - tr.estimate_Nm[k + 1];
        EXPECT_NEAR(next, a * e + seen[k + 1] - seen[k], 1e-6 * scale) << "k = " << k;  // eq. 19
      }
      const double decay = std::pow(std::abs(a), static_cast<double>(k));
      EXPECT_LE(std::abs(e), decay * std::abs(e0) + bound * (1.0 - decay) + 1e-6 * scale) << "k = " << k;
      if (k >= 60) {
        late_min = std::min(late_min, std::abs(e));
        late_max = std::max(late_max, std::abs(e));
      }
    }
    if (c.expect == kReachesTheBound) {
      EXPECT_GE(late_min, 0.99 * bound);
    } else if (c.expect == kStaysWellBelow) {
      EXPECT_LT(late_max, 0.5 * bound);  // these settle at eps / (1 + |1 - L Ed|)
    } else {                             // the report's bound, eps from the samples d(kT), holds too
      EXPECT_LT(eps, eps_samples);
      EXPECT_LE(late_max, observer_error_bound(s.discrete, L, eps_samples));
    }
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
  const Trace tr = run(s, limited);
  for (double u : tr.torque_Nm) EXPECT_LE(std::abs(u), 10.0 + 1e-12);
  const StepMetrics free_run = step_metrics(run(s, named("free")), kOmega0, 0.02, std::nullopt);
  const StepMetrics clipped = step_metrics(tr, kOmega0, 0.02, std::nullopt);
  EXPECT_EQ(clipped.peak_torque_Nm, 10.0);
  EXPECT_LE(clipped.overshoot, free_run.overshoot + 1e-9);
}

TEST(Simulation, InvalidScenariosNameTheField) {
  const ClosedLoopSetup s = paper_setup();
  Scenario obs = named("obs");
  obs.observer = true;
  EXPECT_THROW(run(s, obs), Error);  // no observer gain
  Scenario lim = named("lim");
  lim.torque_limit_Nm = 0.0;
  EXPECT_THROW(run(s, lim), Error);
  ClosedLoopSetup model = s;
  model.inertia_kgm2.reset();
  Scenario mismatch = named("mismatch");
  mismatch.inertia_scale = 1.2;
  try {
    run(model, mismatch);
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
  const Trace t1 = run(s, a), t2 = run(s, a);
  EXPECT_EQ(t1.output, t2.output);
  a.noise_seed = 8;
  EXPECT_NE(run(s, a).output, t1.output);
}

/// A trace of output y(t) sampled every T up to `duration`, towards the target 1, with no
/// torque and no disturbance.
template <typename Output>
Trace sampled(double T, double duration, Output y) {
  Trace tr;
  for (int k = 0; k * T <= duration + 1e-12; ++k) {
    const double t = k * T;
    tr.t_s.push_back(t);
    tr.output.push_back(y(t));
    tr.target.push_back(1.0);
    tr.torque_Nm.push_back(0.0);
    tr.disturbance_Nm.push_back(0.0);
    tr.estimate_Nm.push_back(0.0);
  }
  return tr;
}

// Metrics on sampled analytic second-order step responses (eq. 14), unit step from 0.
Trace analytic(double zeta, double omega_n, double T, double duration) {
  const double sigma = zeta * omega_n, wd = omega_n * std::sqrt(1 - zeta * zeta);
  return sampled(T, duration, [&](double t) {
    return 1 - std::exp(-sigma * t) * (std::cos(wd * t) + sigma / wd * std::sin(wd * t));
  });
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

/// A unit step that reaches the target at t_in and stays there, over [0, 1] s at 1 ms, with a
/// ripple of `amplitude` (peak) before t_in.
Trace enters_band_at(double t_in, double amplitude) {
  return sampled(1e-3, 1.0, [&](double t) { return t < t_in ? 1.0 + amplitude * std::sin(2 * kPi * 20 * t) : 1.0; });
}

TEST(Metrics, SettledOnlyWhenTheRunShowsItStaying) {
  // Inside the band from 0.7 s of a 1 s run: settled (the last 30 % stay in the band).
  const StepMetrics early = step_metrics(enters_band_at(0.7, 0.1), 0.0, 0.02, 0.05);
  ASSERT_TRUE(early.settling_time_s.has_value());
  EXPECT_NEAR(*early.settling_time_s, 0.7, 1.5e-3);
  ASSERT_TRUE(early.sync_time_s.has_value());
  // Inside only over the last 20 %: the run does not show it settled.
  const StepMetrics late = step_metrics(enters_band_at(0.8, 0.1), 0.0, 0.02, 0.05);
  EXPECT_FALSE(late.settling_time_s.has_value());
  EXPECT_FALSE(late.sync_time_s.has_value());
  // A ripple wider than the band to the end, whose last samples happen to be inside.
  Trace ripple = enters_band_at(2.0, 0.1);
  ripple.output.back() = 1.0;
  ripple.output[ripple.output.size() - 2] = 1.0;
  const StepMetrics rippling = step_metrics(ripple, 0.0, 0.02, std::nullopt);
  EXPECT_GT(rippling.ripple, 2 * 0.02);
  EXPECT_FALSE(rippling.settling_time_s.has_value());
}

TEST(Metrics, NotSettledIsReportedAsSuch) {
  const StepMetrics m = step_metrics(analytic(0.05, 10.0, 1e-3, 1.0), 0.0, 0.02, std::nullopt);
  EXPECT_FALSE(m.settling_time_s.has_value());
  EXPECT_FALSE(m.sync_time_s.has_value());
}

}  // namespace
}  // namespace mpctune
