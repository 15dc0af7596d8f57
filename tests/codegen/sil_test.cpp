// Software in the loop: the reference C runtime (examples/ecu) drives the plant sample by
// sample and gives the same speeds and torques as the C++ closed-loop simulation: to 1e-12
// (relative to the step and the peak torque) with a double header, 1e-5 with a float one.
// Built twice, with MPCTUNE_RT_DOUBLE and without.
#include <gtest/gtest.h>

#include <cmath>

extern "C" {
#include "mpctune_runtime.h"
}
#include "mpctune/core/design.hpp"
#include "mpctune/core/simulation.hpp"
#include "mpctune/core/units.hpp"

#ifdef MPCTUNE_RT_DOUBLE
#include "golden/paper_fig5.h"
#define G(x) PAPER_FIG5_##x
constexpr double kTolerance = 1e-12;
#else
#include "golden/hdct_1to3_upshift.h"
#define G(x) HDCT_SYNC_##x
constexpr double kTolerance = 1e-5;
#endif


namespace mpctune {
namespace {


mpctune_params params(bool observer, mpctune_real torque_limit) {
  mpctune_params p = {G(N), G(KX), G(KY), G(AD), G(BD), G(ED), G(OBSERVER_GAIN), observer ? 1 : 0, torque_limit};
  return p;
}

/// The C++ simulation with the header's own numbers (as the ECU sees them).
Trace reference(const Scenario& scenario) {
  const mpctune_real kx[] = G(KX), l[] = G(OBSERVER_GAIN);
  ClosedLoopSetup s;
  s.plant = make_shaft(0.0192, 0.0011);
  s.inertia_kgm2 = 0.0192;
  s.damping_Nms = 0.0011;
  // The observer's model is the header's A_d, B_d, E_d, rounded as the ECU has them.
  const mpctune_real ad[] = G(AD), bd[] = G(BD), ed[] = G(ED);
  s.discrete = discretize(s.plant, 0.01);
  s.discrete.Ad(0, 0) = static_cast<double>(ad[0]);
  s.discrete.Bd(0) = static_cast<double>(bd[0]);
  s.discrete.Ed(0) = static_cast<double>(ed[0]);
  s.gain.Kx = Eigen::RowVector2d(static_cast<double>(kx[0]), static_cast<double>(kx[1]));
  s.gain.Ky = static_cast<double>(G(KY));
  s.observer_gain = Eigen::RowVectorXd::Constant(1, static_cast<double>(l[0]));
  s.initial_output = 3058.0 * kRadPerSecPerRpm;
  s.target_output = s.initial_output * 10.318 / 27.806;
  s.duration_s = 2.0;
  return simulate(s, scenario);
}

/// The runtime in the loop: it drives the shaft (J w' = u - b w + d, RK4 with 20 steps per
/// sample, the torque held), sample by sample, as the C++ simulation does with its own law.
void expect_same_closed_loop(const Scenario& scenario, mpctune_real torque_limit) {
  const Trace tr = reference(scenario);
  const mpctune_params p = params(scenario.observer, torque_limit);
  const double J = 0.0192, b = 0.0011, T = 0.01, h = T / 20;
  double w_speed = tr.output[0];
  mpctune_state state;
  const mpctune_real x0[] = {static_cast<mpctune_real>(w_speed)};
  mpctune_start(&p, &state, x0, 0);  // the motor is de-energized at the start (docs/design.md §2.10)
  double peak = 0.0;
  for (double u : tr.torque_Nm) peak = std::max(peak, std::abs(u));
  const double step = std::abs(tr.target[0] - tr.output[0]);
  for (std::size_t k = 0; k < tr.output.size(); ++k) {
    const mpctune_real y = static_cast<mpctune_real>(w_speed);
    const mpctune_real x[] = {y};
    const double u = static_cast<double>(mpctune_step(&p, &state, static_cast<mpctune_real>(tr.target[k]), x, y));
    ASSERT_NEAR(w_speed, tr.output[k], kTolerance * step) << scenario.name << " speed, k = " << k;
    ASSERT_NEAR(u, tr.torque_Nm[k], kTolerance * peak) << scenario.name << " torque, k = " << k;
    const double t = static_cast<double>(k) * T;
    auto f = [&](double tau, double speed) { return (u - b * speed + scenario.disturbance.at(tau)) / J; };
    for (int j = 0; j < 20; ++j) {
      const double tau = t + j * h;
      const double k1 = f(tau, w_speed), k2 = f(tau + h / 2, w_speed + h / 2 * k1),
                   k3 = f(tau + h / 2, w_speed + h / 2 * k2), k4 = f(tau + h, w_speed + h * k3);
      w_speed += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
}

Scenario named(const char* name) {
  Scenario s;
  s.name = name;
  return s;
}

TEST(SoftwareInTheLoop, Nominal) { expect_same_closed_loop(named("nominal"), 0); }

TEST(SoftwareInTheLoop, DisturbanceWithObserver) {
  Scenario s = named("compensated");
  s.disturbance = Disturbance::paper();
  s.observer = true;
  expect_same_closed_loop(s, 0);
}

TEST(SoftwareInTheLoop, TorqueLimitWithAntiWindup) {
  Scenario s = named("limited");
  s.disturbance = Disturbance::paper();
  s.observer = true;
  s.torque_limit_Nm = 15.0;
  expect_same_closed_loop(s, static_cast<mpctune_real>(15.0));
}

// A plant order the state cannot hold is refused, and a refused state never drives a torque.
TEST(SoftwareInTheLoop, RefusesAnOrderBeyondTheState) {
  mpctune_params p = params(true, 0);
  p.n = MPCTUNE_RT_MAX_N + 1;
  mpctune_state state;
  const mpctune_real x[1] = {100};
  EXPECT_EQ(mpctune_start(&p, &state, x, 0), -1);
  EXPECT_EQ(static_cast<double>(mpctune_step(&p, &state, 100, x, 100)), 0.0);
}

// Bumpless start: started from a running motor, the first torque continues from it.
TEST(SoftwareInTheLoop, BumplessStart) {
  const mpctune_params p = params(true, 0);
  mpctune_state state;
  const mpctune_real speed = 100;
  const mpctune_real x[] = {speed};
  mpctune_start(&p, &state, x, 5);
  const double u = static_cast<double>(mpctune_step(&p, &state, speed, x, speed));
  EXPECT_NEAR(u, 5.0, 1e-5);  // at the target, at rest: no kick
}

}  // namespace
}  // namespace mpctune
