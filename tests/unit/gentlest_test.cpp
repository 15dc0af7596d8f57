// Self-checks of the independent reference tests/reference/gentlest_search.hpp (the gentlest
// design of an order-1 plant), suite GentlestReference. This part includes no mpctune header on
// purpose: it checks the reference against hand calculations, Eigen, the MPC formula and a
// closed form derived separately below. Comparisons of mpctune with the reference go at the end
// of the file (see the marked place).
//
// Measured on a 2-core machine, this file alone: about 2.6 s with g++ 12 -O2 (the two
// gentlest() runs on the paper's shift take 1.4 s and 1.1 s; the rest ~30 ms), 1.5 s with
// clang 14 -O2, about 7 s with -O1 -fsanitize=address,undefined. No test asserts on time.

#include <gtest/gtest.h>

// GCC 12 at -O2 reports a false -Wmaybe-uninitialized inside Eigen's eigenvalue solvers when
// Eigen is included with -I rather than as a system header (the project's CMake build uses
// -isystem, where it is silent); this keeps a plain -I build clean too.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Dense>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "reference/gentlest_search.hpp"

namespace {

using gentlest_ref::Best;
using gentlest_ref::Gain;
using gentlest_ref::Plant1;
using gentlest_ref::Response;
using gentlest_ref::Spec;
using gentlest_ref::Step;
using Pole = std::complex<double>;

constexpr double kRadPerRpm = 2.0 * gentlest_ref::kPi / 60.0;

/// The paper's upshift: the shaft J = 0.0192 kg m^2, d = 0.0011 N m s/rad at T = 0.01 s, from
/// 3058 rpm to 3058 * 10.318 / 27.806 rpm in 2 s, overshoot 15 %, settled within 50 rpm by 0.4 s.
struct PaperShift {
  Plant1 plant = gentlest_ref::shaft(0.0192, 0.0011, 0.01);
  double initial_rpm = 3058.0;
  double target_rpm = 3058.0 * 10.318 / 27.806;
  Step step{initial_rpm * kRadPerRpm, target_rpm* kRadPerRpm, 2.0};
  Spec spec{0.15, 0.4, 50.0 / std::abs(target_rpm - initial_rpm)};
  int np_bound = 60;
};

/// The 2 x 2 incremental model and the eigenvalues of At - Bt K, by Eigen.
std::vector<Pole> closed_loop_poles(const Plant1& p, const Gain& K) {
  Eigen::Matrix2d At;
  At << p.a, 0.0, p.a, 1.0;
  const Eigen::Vector2d Bt(p.b, p.b);
  const Eigen::RowVector2d Kr(K.k1, K.ky);
  const Eigen::MatrixXd closed = At - Bt * Kr;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(closed, /*computeEigenvectors=*/false);
  std::vector<Pole> poles{solver.eigenvalues()(0), solver.eigenvalues()(1)};
  std::sort(poles.begin(), poles.end(), [](const Pole& x, const Pole& y) {
    return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag();
  });
  return poles;
}

/// The same realizability, derived by hand instead of by cone angles. With
/// At^i = [[a^i, 0], [a + ... + a^i, 1]], F_i = Ct At^i = [a phi_i / b, 1] where
/// phi_i = b (1 + a + ... + a^(i-1)). Hence K(q) = sum q phi F / (sum q phi^2 + 1) has
///   k1 = (a / b) sum q phi^2 / D,   ky = sum q phi / D,   D = sum q phi^2 + 1,
/// so k1 / (a ky) = (sum q phi^2 / sum q phi) / b is a weighted mean of phi_i / b, anywhere in
/// [1, 1 + a + ... + a^(Np-1)]; and for that mean m, ky = S / (m S + 1) with S = sum q phi >= 0
/// reaches every value in [0, 1/m), i.e. b k1 / a < 1. So K != 0 is realized iff k1 > 0, ky > 0,
/// b k1 < a and 1 <= k1 / (a ky) <= sum_{j < Np} a^j. Returns the distance to the nearest of
/// these boundaries too (relative), so that the comparison can leave out the undecidable ones.
bool closed_form_realizable(const Plant1& p, const Gain& K, int np, double* boundary_distance) {
  double sum = 0.0;
  for (int j = 0; j < np; ++j) sum += std::pow(p.a, j);
  const double ratio = K.k1 / (p.a * K.ky);
  *boundary_distance = std::min({std::abs(ratio - 1.0), std::abs(ratio - sum) / sum, std::abs(p.b * K.k1 / p.a - 1.0)});
  return K.k1 > 0.0 && K.ky > 0.0 && p.b * K.k1 < p.a && ratio >= 1.0 && ratio <= sum;
}

/// Nonnegative weights of widely spread sizes, some exactly zero.
std::vector<double> random_weights(std::mt19937& rng, int np) {
  std::uniform_real_distribution<double> exponent(-4.0, 4.0), unit(0.0, 1.0);
  std::vector<double> q(static_cast<std::size_t>(np));
  for (double& qi : q) qi = unit(rng) < 0.3 ? 0.0 : std::pow(10.0, exponent(rng));
  return q;
}

std::string text(double x, int digits = 12) {
  std::ostringstream out;
  out << std::setprecision(digits) << x;
  return out.str();
}

std::string pole_text(const Pole& z) {
  return text(z.real(), 10) + (z.imag() < 0.0 ? " - " : " + ") + text(std::abs(z.imag()), 10) + "i";
}

TEST(GentlestReference, ShaftMatchesTheIntegratedOde) {
  // J dw/dt = u - d w with u held: integrate by RK4 in small steps, against (a, b).
  const double J = 0.0192, d = 0.0011, T = 0.01, x0 = 300.0, u = 7.5;
  const Plant1 p = gentlest_ref::shaft(J, d, T);
  double x = x0;
  const int steps = 1000;
  const double h = T / steps;
  const auto f = [&](double w) { return (u - d * w) / J; };
  for (int i = 0; i < steps; ++i) {
    const double k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2), k4 = f(x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_NEAR(p.a * x0 + p.b * u, x, 1e-9 * std::abs(x));
  EXPECT_DOUBLE_EQ(p.T, T);
  EXPECT_NEAR(p.a, std::exp(-d * T / J), 1e-15);
  EXPECT_NEAR(p.b, (1.0 - p.a) / d, 1e-9 * p.b);
  // No damping: a pure integrator.
  const Plant1 free = gentlest_ref::shaft(J, 0.0, T);
  EXPECT_EQ(free.a, 1.0);
  EXPECT_DOUBLE_EQ(free.b, T / J);
  EXPECT_THROW(gentlest_ref::shaft(0.0, d, T), std::invalid_argument);
  EXPECT_THROW(gentlest_ref::shaft(J, -1.0, T), std::invalid_argument);
}

TEST(GentlestReference, PlaceGivesTheRequestedPoles) {
  const std::vector<Plant1> plants = {PaperShift().plant, {0.8, 0.3, 0.1}, {1.0, 2.0, 0.5}, {0.2, -1.5, 1.0}};
  const std::vector<std::pair<Pole, Pole>> pairs = {{std::polar(0.9, 0.2), std::polar(0.9, -0.2)},
                                                    {std::polar(0.5, 1.4), std::polar(0.5, -1.4)},
                                                    {std::polar(0.9999, 1e-3), std::polar(0.9999, -1e-3)},
                                                    {Pole(0.95, 0.0), Pole(0.3, 0.0)},
                                                    {Pole(0.7, 0.0), Pole(0.7, 0.0)},
                                                    {Pole(0.01, 0.0), Pole(0.999, 0.0)},
                                                    {Pole(0.875208, 0.141673), Pole(0.875208, -0.141673)}};
  for (const Plant1& p : plants) {
    for (const auto& [z1, z2] : pairs) {
      const Gain K = gentlest_ref::place(p, z1, z2);
      const std::vector<Pole> got = closed_loop_poles(p, K);
      std::vector<Pole> want{z1, z2};
      std::sort(want.begin(), want.end(), [](const Pole& x, const Pole& y) {
        return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag();
      });
      for (std::size_t i = 0; i < 2; ++i) {
        // A double pole moves by sqrt(rounding) under perturbation: compare its pair's sum and product.
        if (std::abs(z1 - z2) < 1e-6) {
          EXPECT_NEAR(std::abs(got[0] + got[1] - (z1 + z2)), 0.0, 1e-9);
          EXPECT_NEAR(std::abs(got[0] * got[1] - z1 * z2), 0.0, 1e-9);
        } else {
          EXPECT_NEAR(std::abs(got[i] - want[i]), 0.0, 1e-9)
              << "a = " << p.a << ", b = " << p.b << ", pole " << want[i];
        }
      }
    }
  }
  // The closed form on the paper's plant: k1 = (a - P) / b, ky = (1 - S + P) / b.
  const Plant1 p = PaperShift().plant;
  const Gain K = gentlest_ref::place(p, Pole(0.9, 0.1), Pole(0.9, -0.1));
  EXPECT_NEAR(K.k1, (p.a - 0.82) / p.b, 1e-12);
  EXPECT_NEAR(K.ky, (1.0 - 1.8 + 0.82) / p.b, 1e-12);
  EXPECT_THROW(gentlest_ref::place(p, Pole(0.9, 0.1), Pole(0.8, 0.0)), std::invalid_argument);
}

TEST(GentlestReference, PredictAgreesWithAHandCalculation) {
  // a = 0.5, b = 2, K = [0.1, 0.2], from y0 = 1 to w = 3, three samples (N = 0.3 / 0.1 = 3):
  //  k = 0: y = 1,    du = 0.2 (3 - 1) - 0.1 (1 - 1) = 0.4,            u = 0.4,   x1 = 0.5 + 0.8 = 1.3
  //  k = 1: y = 1.3,  du = 0.2 (1.7) - 0.1 (1.3 - 1) = 0.31,           u = 0.71,  x2 = 0.65 + 1.42 = 2.07
  //  k = 2: y = 2.07, du = 0.2 (0.93) - 0.1 (2.07 - 1.3) = 0.109,      u = 0.819, x3 = 1.035 + 1.638 = 2.673
  //  k = 3: y = 2.673, du = 0.2 (0.327) - 0.1 (2.673 - 2.07) = 0.0051, u = 0.8241
  const Plant1 p{0.5, 2.0, 0.1};
  const Response run = gentlest_ref::predict(p, {0.1, 0.2}, {1.0, 3.0, 0.3});
  ASSERT_EQ(run.y.size(), 4u);
  ASSERT_EQ(run.u.size(), 4u);
  const double y[] = {1.0, 1.3, 2.07, 2.673}, u[] = {0.4, 0.71, 0.819, 0.8241};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(run.y[k], y[k], 1e-12) << "k = " << k;
    EXPECT_NEAR(run.u[k], u[k], 1e-12) << "k = " << k;
  }
  EXPECT_NEAR(gentlest_ref::peak_torque(run), 0.8241, 1e-12);

  // The paper's shift: N + 1 = 201 samples, u_0 = ky (w - y0), and the whole run against the
  // closed loop written as one linear map of the state (x_k, x_(k-1), u_(k-1)) with Eigen.
  const PaperShift paper;
  const Plant1& q = paper.plant;
  const Gain K = gentlest_ref::place(q, std::polar(0.93, 0.06), std::polar(0.93, -0.06));
  const Response r = gentlest_ref::predict(q, K, paper.step);
  ASSERT_EQ(r.y.size(), 201u);
  const double w = paper.step.w, y0 = paper.step.y0;
  EXPECT_DOUBLE_EQ(r.u[0], K.ky * (w - y0));
  EXPECT_NEAR(r.y[1], q.a * y0 + q.b * r.u[0], 1e-12 * y0);
  Eigen::Matrix3d M;  // (x_(k+1), x_k, u_k) from (x_k, x_(k-1), u_(k-1)) and w
  // u_k = u_(k-1) - (ky + k1) x_k + k1 x_(k-1) + ky w and x_(k+1) = a x_k + b u_k.
  M << q.a + q.b * (-(K.ky + K.k1)), q.b * K.k1, q.b, 1.0, 0.0, 0.0, -(K.ky + K.k1), K.k1, 1.0;
  const Eigen::Vector3d N(q.b * K.ky, 0.0, K.ky);
  Eigen::Vector3d z(y0, y0, 0.0);
  for (std::size_t k = 0; k < r.y.size(); ++k) {
    EXPECT_NEAR(r.y[k], z(0), 1e-9 * y0) << "k = " << k;
    z = M * z + N * w;
    EXPECT_NEAR(r.u[k], z(2), 1e-9 * std::abs(r.u[0])) << "k = " << k;
  }
  // With integral action the loop ends at the target.
  EXPECT_NEAR(r.y.back(), w, 1e-6 * std::abs(w - y0));
}

TEST(GentlestReference, MeetsReadsTheSpec) {
  const double T = 0.1;
  const Step up{0.0, 1.0, 1.2};  // 13 samples
  const auto run_of = [](std::vector<double> y) {
    Response r;
    r.u.assign(y.size(), 0.0);
    r.y = std::move(y);
    return r;
  };
  //                  k: 0    1    2    3    4    5    6    7    8    9    10   11   12
  const Response overshoots = run_of({0.0, 0.5, 0.8, 1.1, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0});
  EXPECT_EQ(gentlest_ref::signed_peak(overshoots, up), 1.1 - 1.0);
  EXPECT_TRUE(gentlest_ref::meets(overshoots, up, {0.11, 0.4, 0.02}, T));
  EXPECT_FALSE(gentlest_ref::meets(overshoots, up, {0.1, 0.4, 0.02}, T));           // 0.1 > 0.1 - guard
  EXPECT_TRUE(gentlest_ref::meets(overshoots, up, {0.1 + 2e-5, 0.4, 0.02}, T));     // 0.1 <= 0.1 + 1e-5
  EXPECT_EQ(gentlest_ref::settling_sample(overshoots, up, 0.15, T), 3);             // 1.1 inside a 0.15 band
  EXPECT_TRUE(gentlest_ref::meets(overshoots, up, {0.11, 0.3, 0.15 + 2e-5}, T));    // settled at sample 3
  EXPECT_FALSE(gentlest_ref::meets(overshoots, up, {0.11, 0.29, 0.15 + 2e-5}, T));  // 3 > 2.9 samples
  EXPECT_FALSE(gentlest_ref::meets(overshoots, up, {0.11, 0.399, 0.02}, T));        // settles at 4

  // Overshoot 0: a run that ends exactly at the target fails, one that stays 2e-5 below passes.
  const Response at_target = run_of({0.0, 0.6, 0.9, 0.99, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0});
  EXPECT_FALSE(gentlest_ref::meets(at_target, up, {0.0, 1.0, 0.05}, T));
  Response below = at_target;
  for (double& y : below.y) y = std::min(y, 1.0 - 2e-5);
  EXPECT_TRUE(gentlest_ref::meets(below, up, {0.0, 1.0, 0.05}, T));

  // The settled stretch must cover the last quarter of the run: inside only from sample 10 of
  // 12 (2 of 12 sample times) does not count, however long the settling time allowed.
  const Response late = run_of({0.0, 0.2, 0.4, 0.6, 0.7, 0.8, 0.85, 0.9, 0.92, 0.94, 0.99, 0.995, 1.0});
  EXPECT_EQ(gentlest_ref::settling_sample(late, up, 0.02, T), -1);
  EXPECT_FALSE(gentlest_ref::meets(late, up, {0.5, 10.0, 0.02 + 2e-5}, T));
  EXPECT_EQ(gentlest_ref::settling_sample(late, up, 0.1 + 1e-9, T), 7);  // from 0.9: 5 of 12
  // A run that leaves the band again is settled only from its last entry.
  const Response leaves = run_of({0.0, 0.9, 1.0, 1.0, 1.0, 1.0, 1.04, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0});
  EXPECT_EQ(gentlest_ref::settling_sample(leaves, up, 0.03, T), 7);
  EXPECT_EQ(gentlest_ref::settling_sample(leaves, up, 0.05, T), 2);

  // A step down: the signed peak is measured downwards.
  const Step down{1.0, 0.0, 1.2};
  Response mirrored = overshoots;
  for (double& y : mirrored.y) y = 1.0 - y;
  EXPECT_NEAR(gentlest_ref::signed_peak(mirrored, down), 0.1, 1e-15);
  EXPECT_TRUE(gentlest_ref::meets(mirrored, down, {0.11, 0.4, 0.02}, T));
  EXPECT_FALSE(gentlest_ref::meets(mirrored, down, {0.09, 0.4, 0.02}, T));

  // Not finite, or no step: no.
  Response broken = overshoots;
  broken.u[5] = std::nan("");
  EXPECT_FALSE(gentlest_ref::meets(broken, up, {0.11, 0.4, 0.02}, T));
  EXPECT_FALSE(gentlest_ref::meets(overshoots, {1.0, 1.0, 1.2}, {0.11, 0.4, 0.02}, T));
}

TEST(GentlestReference, ConeTestByAngles) {
  using V = Eigen::Vector2d;
  using gentlest_ref::in_cone;
  const std::vector<V> quadrant = {V(1.0, 0.0), V(0.0, 2.0)};
  EXPECT_TRUE(in_cone(V(0.0, 0.0), quadrant));
  EXPECT_TRUE(in_cone(V(0.0, 0.0), std::vector<V>{}));
  EXPECT_TRUE(in_cone(V(3.0, 1.0), quadrant));     // strictly between
  EXPECT_TRUE(in_cone(V(5.0, 0.0), quadrant));     // along a generator
  EXPECT_TRUE(in_cone(V(5.0, -4e-9), quadrant));   // along it within 1e-9 rad
  EXPECT_FALSE(in_cone(V(5.0, -1e-7), quadrant));  // 2e-8 rad outside
  EXPECT_FALSE(in_cone(V(-1.0, 0.0), quadrant));   // opposite to a generator
  EXPECT_FALSE(in_cone(V(-1.0, -1.0), quadrant));
  EXPECT_FALSE(in_cone(V(1.0, 1.0), std::vector<V>{}));
  EXPECT_FALSE(in_cone(V(1.0, 1.0), std::vector<V>{V(0.0, 0.0)}));  // zero generators add nothing
  // A line: anti-parallel generators hold their own directions only.
  const std::vector<V> line = {V(1.0, 1.0), V(-2.0, -2.0)};
  EXPECT_TRUE(in_cone(V(-1.0, -1.0), line));
  EXPECT_FALSE(in_cone(V(1.0, -1.0), line));
  EXPECT_FALSE(in_cone(V(-1.0, 1.0), line));
  // A half plane and more: the upper half plane with both rays of its edge.
  const std::vector<V> half = {V(1.0, 0.0), V(-1.0, 0.0), V(0.0, 1.0)};
  EXPECT_TRUE(in_cone(V(0.3, 1.0), half));
  EXPECT_TRUE(in_cone(V(-7.0, 1e-3), half));
  EXPECT_TRUE(in_cone(V(-7.0, 0.0), half));
  EXPECT_FALSE(in_cone(V(0.0, -1.0), half));
  EXPECT_FALSE(in_cone(V(1.0, -1e-3), half));
  // Three generators spanning the plane hold everything.
  const std::vector<V> plane = {V(1.0, 0.0), V(-0.5, 0.9), V(-0.5, -0.9)};
  for (int i = 0; i < 36; ++i) {
    const double angle = i * gentlest_ref::kPi / 18 + 0.01;
    EXPECT_TRUE(in_cone(V(std::cos(angle), std::sin(angle)), plane)) << angle;
  }
  // Many generators in a narrow fan: b inside between non-adjacent ones, and outside on both sides.
  std::vector<V> fan;
  for (int i = 0; i < 20; ++i) fan.emplace_back(std::cos(0.5 + 0.01 * i), std::sin(0.5 + 0.01 * i));
  EXPECT_TRUE(in_cone(V(std::cos(0.6), std::sin(0.6)), fan));
  EXPECT_FALSE(in_cone(V(std::cos(0.49), std::sin(0.49)), fan));
  EXPECT_FALSE(in_cone(V(std::cos(0.70), std::sin(0.70)), fan));
  EXPECT_FALSE(in_cone(V(-std::cos(0.6), -std::sin(0.6)), fan));
}

TEST(GentlestReference, GainsOfTheMpcFormulaAreRealizable) {
  const std::vector<Plant1> plants = {PaperShift().plant, {0.8, 0.3, 0.1}, {0.95, 1.7, 0.05}};
  std::size_t checked = 0;
  for (const Plant1& p : plants) {
    for (const int np : {1, 2, 3, 5, 8, 13, 21, 40, 60}) {
      for (const unsigned seed : {1u, 2u, 3u}) {
        std::mt19937 rng(seed * 1000u + static_cast<unsigned>(np));
        for (int trial = 0; trial < 20; ++trial) {
          const std::vector<double> q = random_weights(rng, np);
          const Gain K = gentlest_ref::mpc_gain(p, q);
          EXPECT_TRUE(gentlest_ref::realizable(p, K, np)) << "np = " << np << ", seed " << seed << ", trial " << trial;
          EXPECT_TRUE(gentlest_ref::realizable(p, K, np + 1)) << "np + 1 = " << np + 1;
          ++checked;
        }
        // On the cone's boundary: one nonzero weight, the first, the last or one between, of
        // sizes 1e-8 to 1e8 (a large one makes F_i - phi_i K cancel: the tolerance allows for it).
        const auto last = static_cast<std::size_t>(np - 1), middle = static_cast<std::size_t>(np / 2);
        for (const std::size_t only : {std::size_t{0}, last, middle}) {
          for (const double exponent : {-8.0, -2.0, 0.0, 3.0, 8.0}) {
            std::vector<double> q(static_cast<std::size_t>(np), 0.0);
            q[only] = std::pow(10.0, exponent + 0.1 * seed);
            const Gain K = gentlest_ref::mpc_gain(p, q);
            EXPECT_TRUE(gentlest_ref::realizable(p, K, np))
                << "np = " << np << ", only q[" << only << "] = " << q[only];
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 3u * 9u * 3u * 20u);
  // All weights zero: K = 0, realized at every horizon.
  EXPECT_TRUE(gentlest_ref::realizable(PaperShift().plant, {0.0, 0.0}, 1));
}

TEST(GentlestReference, GainsOutsideTheConeAreNot) {
  const Plant1 p = PaperShift().plant;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const int np = 1 + trial % 30;
    const std::vector<double> q = random_weights(rng, np);
    if (std::all_of(q.begin(), q.end(), [](double x) { return x == 0.0; })) continue;
    const Gain K = gentlest_ref::mpc_gain(p, q);
    // Every MPC gain has ky = sum q phi / (sum q phi^2 + r) > 0 (all phi_i > 0): -ky is reached
    // by no weights.
    EXPECT_FALSE(gentlest_ref::realizable(p, {K.k1, -K.ky}, np)) << trial;
    EXPECT_FALSE(gentlest_ref::realizable(p, {-K.k1, K.ky}, np)) << trial;
    // Along the ray of K the weights t q reach K(t q) = t N / (t M + r) (N = sum q phi F,
    // M = sum q phi^2): every point below the limit N / M, none beyond it. Half of K is
    // realized; K scaled past the limit is not.
    double M = 0.0, phi = p.b;
    for (const double qi : q) {
      M += qi * phi * phi;
      phi = p.a * phi + p.b;  // phi_(i+1) = b (1 + a + ... + a^i)
    }
    const double limit = (M + 1.0) / M;  // N / M as a multiple of K = N / (M + r)
    EXPECT_TRUE(gentlest_ref::realizable(p, {0.5 * K.k1, 0.5 * K.ky}, np)) << trial;
    EXPECT_TRUE(gentlest_ref::realizable(p, {0.999 * limit * K.k1, 0.999 * limit * K.ky}, np)) << trial;
    EXPECT_FALSE(gentlest_ref::realizable(p, {1.001 * limit * K.k1, 1.001 * limit * K.ky}, np)) << trial;
  }
  // A pair that needs a longer horizon: 0.9 +- 0.09i has k1 / (a ky) = 10.0238, beyond
  // 1 + a + ... + a^9 = 9.9743 (Np = 10) and within 1 + a + ... + a^10 = 10.9686 (Np = 11).
  const Gain K = gentlest_ref::place(p, Pole(0.9, 0.09), Pole(0.9, -0.09));
  EXPECT_NEAR(K.k1 / (p.a * K.ky), 10.0238, 1e-4);
  EXPECT_FALSE(gentlest_ref::realizable(p, K, 10));
  EXPECT_TRUE(gentlest_ref::realizable(p, K, 11));
  EXPECT_EQ(gentlest_ref::smallest_np(p, K, 60), 11);
  EXPECT_EQ(gentlest_ref::smallest_np(p, K, 10), 0);
  // A pair that no horizon realizes: k1 / (a ky) < 1, i.e. 2 cos(theta) / r < (1 + a) / a (here
  // lightly damped, r = 0.99 at theta = 0.3): every MPC gain has the mean of phi_i at least phi_1.
  const Gain light = gentlest_ref::place(p, std::polar(0.99, 0.3), std::polar(0.99, -0.3));
  EXPECT_LT(light.k1 / (p.a * light.ky), 1.0);
  EXPECT_EQ(gentlest_ref::smallest_np(p, light, 200), 0);
  EXPECT_FALSE(gentlest_ref::realizable(p, K, 0));
}

TEST(GentlestReference, ConeTestAgreesWithTheClosedForm) {
  const std::vector<Plant1> plants = {PaperShift().plant, {0.8, 0.3, 0.1}, {0.95, 1.7, 0.05}};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int compared = 0, in = 0;
  for (const Plant1& p : plants) {
    for (const int np : {1, 2, 4, 9, 19, 60}) {
      double sum = 0.0;
      for (int j = 0; j < np; ++j) sum += std::pow(p.a, j);
      for (int trial = 0; trial < 400; ++trial) {
        // k1 around (0, a / b), the ratio k1 / (a ky) around [1, sum], some signs flipped.
        const double k1 = p.a / p.b * (-0.2 + 1.4 * unit(rng));
        const double ratio = std::exp(std::log(0.3) + unit(rng) * std::log(3.0 * sum / 0.3));
        double ky = k1 / (p.a * ratio);
        if (unit(rng) < 0.1) ky = -ky;
        const Gain K{k1, ky};
        double distance = 0.0;
        const bool want = closed_form_realizable(p, K, np, &distance);
        if (distance < 1e-6) continue;  // too near a boundary for two methods to agree on
        ++compared;
        in += want ? 1 : 0;
        EXPECT_EQ(gentlest_ref::realizable(p, K, np), want)
            << "a = " << p.a << ", np = " << np << ", k1 = " << k1 << ", ky = " << ky;
      }
    }
  }
  EXPECT_GT(compared, 6000);
  EXPECT_GT(in, 1000);  // both answers occur often
  EXPECT_GT(compared - in, 1000);
}

TEST(GentlestReference, RealizabilityIsNestedInTheHorizon) {
  const Plant1 p = PaperShift().plant;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> radius(0.5, 0.999), angle(0.0, 0.5);
  int realized_somewhere = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const Pole z = std::polar(radius(rng), angle(rng));
    const Gain K = gentlest_ref::place(p, z, std::conj(z));
    const int smallest = gentlest_ref::smallest_np(p, K, 60);
    bool before = false;
    for (int np = 1; np <= 60; ++np) {
      const bool now = gentlest_ref::realizable(p, K, np);
      EXPECT_TRUE(!before || now) << "z = " << z << ": realized at " << np - 1 << ", not at " << np;
      EXPECT_EQ(now, smallest != 0 && np >= smallest) << "z = " << z << ", np = " << np;
      before = now;
    }
    realized_somewhere += smallest != 0 ? 1 : 0;
  }
  EXPECT_GT(realized_somewhere, 20);
}

/// The gentlest design on the paper's shift at np_bound, computed once per bound and shared by
/// the tests (with the seconds it took).
const Best& paper_gentlest(int np_bound, double* seconds = nullptr) {
  static std::map<int, std::pair<Best, double>> done;
  auto found = done.find(np_bound);
  if (found == done.end()) {
    const PaperShift paper;
    const auto start = std::chrono::steady_clock::now();
    const Best best = gentlest_ref::gentlest(paper.plant, paper.step, paper.spec, np_bound);
    const double time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    found = done.emplace(np_bound, std::make_pair(best, time)).first;
  }
  if (seconds) *seconds = found->second.second;
  return found->second.first;
}

void report(const Best& b, int np_bound, double seconds) {
  std::cout << "[ GENTLEST ] paper shift, np_bound " << np_bound << ": peak torque " << text(b.peak_torque_Nm, 10)
            << " N m, poles " << pole_text(b.z1) << ", " << pole_text(b.z2) << ", K = [" << text(b.K.k1) << ", "
            << text(b.K.ky) << "], smallest Np " << b.np << "; " << b.meeting << " grid designs meet the spec, "
            << b.realized << " of them realized; " << text(seconds, 3) << " s" << std::endl;
  const std::string tag = "np" + std::to_string(np_bound) + "_";
  ::testing::Test::RecordProperty(tag + "peak_torque_Nm", text(b.peak_torque_Nm, 10));
  ::testing::Test::RecordProperty(tag + "z1", pole_text(b.z1));
  ::testing::Test::RecordProperty(tag + "np", b.np);
  ::testing::Test::RecordProperty(tag + "seconds", text(seconds, 3));
}

/// What every answer of gentlest() must satisfy.
void check_answer(const Best& b, int np_bound) {
  const PaperShift paper;
  const Plant1& p = paper.plant;
  ASSERT_TRUE(b.found);
  EXPECT_GT(b.meeting, 1000);
  EXPECT_GT(b.realized, 0);
  EXPECT_LE(b.realized, b.meeting);
  EXPECT_EQ(b.z2, std::conj(b.z1));  // a complex pair here
  EXPECT_GT(b.z1.imag(), 0.0);
  const Gain K = gentlest_ref::place(p, b.z1, b.z2);
  EXPECT_DOUBLE_EQ(b.K.k1, K.k1);
  EXPECT_DOUBLE_EQ(b.K.ky, K.ky);
  const Response run = gentlest_ref::predict(p, b.K, paper.step);
  EXPECT_TRUE(gentlest_ref::meets(run, paper.step, paper.spec, p.T));
  EXPECT_DOUBLE_EQ(gentlest_ref::peak_torque(run), b.peak_torque_Nm);
  ASSERT_GE(b.np, 1);
  EXPECT_LE(b.np, np_bound);
  EXPECT_TRUE(gentlest_ref::realizable(p, b.K, b.np));
  EXPECT_FALSE(gentlest_ref::realizable(p, b.K, b.np - 1));

  // No design of a random sample beats it: 3000 over the grid's whole range and 3000 within
  // +-5 % of it (in the log coordinates of the search), complex and real pairs.
  std::mt19937 rng(static_cast<unsigned>(np_bound));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double rho = -std::log(std::abs(b.z1)), theta = std::arg(b.z1);
  int feasible = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    Pole z1, z2;
    if (trial < 3000) {
      const double r1 = 1e-5 * std::pow(7e5, unit(rng)), r2 = 1e-5 * std::pow(7e5, unit(rng));
      const double t = 1e-5 * std::pow(gentlest_ref::kPi / 2 / 1e-5, unit(rng));
      if (trial % 3 == 0) {
        z1 = std::exp(-std::min(r1, r2));
        z2 = std::exp(-std::max(r1, r2));
      } else {
        z1 = std::polar(std::exp(-r1), t);
        z2 = std::conj(z1);
      }
    } else {
      z1 = std::polar(std::exp(-rho * std::exp(0.1 * (unit(rng) - 0.5))), theta * std::exp(0.1 * (unit(rng) - 0.5)));
      z2 = std::conj(z1);
    }
    const Gain G = gentlest_ref::place(p, z1, z2);
    const Response r = gentlest_ref::predict(p, G, paper.step);
    if (!gentlest_ref::meets(r, paper.step, paper.spec, p.T) || !gentlest_ref::realizable(p, G, np_bound)) continue;
    ++feasible;
    EXPECT_GE(gentlest_ref::peak_torque(r), b.peak_torque_Nm * (1.0 - 1e-9)) << "z = " << z1;
  }
  EXPECT_GT(feasible, 300);
}

TEST(GentlestReference, PaperShiftAtTheBoundOf60) {
  double seconds = 0.0;
  const Best& b = paper_gentlest(60, &seconds);
  report(b, 60, seconds);
  check_answer(b, 60);
  // What the search found when this test was written (to ~1e-8 relative; see the header).
  EXPECT_NEAR(b.peak_torque_Nm, 13.8441499, 1e-6);
  EXPECT_EQ(b.np, 19);
  // There the bound of 60 is not what binds: the gentlest design is realized from Np = 19, and
  // the constraints that hold it are the band (the overshoot stays inside it: signed peak =
  // band - guard) and the settling time (inside the band from sample 40 exactly).
  const PaperShift paper;
  const Response run = gentlest_ref::predict(paper.plant, b.K, paper.step);
  EXPECT_NEAR(gentlest_ref::signed_peak(run, paper.step), paper.spec.band - gentlest_ref::kGuard, 1e-7);
  const double inside = (paper.spec.band - gentlest_ref::kGuard) * std::abs(paper.step.w - paper.step.y0);
  EXPECT_EQ(gentlest_ref::settling_sample(run, paper.step, inside, paper.plant.T), 40);
}

TEST(GentlestReference, PaperShiftAtTheBoundOf6) {
  double seconds = 0.0;
  const Best& b = paper_gentlest(6, &seconds);
  report(b, 6, seconds);
  check_answer(b, 6);
  // The sets grow with the horizon: a shorter bound costs at least as much torque.
  EXPECT_GE(b.peak_torque_Nm, paper_gentlest(60).peak_torque_Nm);
  EXPECT_NEAR(b.peak_torque_Nm, 35.7367002, 1e-6);
  // Here the bound binds: the design sits on the boundary of the cone at Np = 6 (k1 / (a ky) at
  // 1 + a + ... + a^5 within the cone test's tolerance), with the overshoot at its limit too.
  EXPECT_EQ(b.np, 6);
  const PaperShift paper;
  const Plant1& p = paper.plant;
  double sum = 0.0;
  for (int j = 0; j < 6; ++j) sum += std::pow(p.a, j);
  EXPECT_NEAR(b.K.k1 / (p.a * b.K.ky) / sum, 1.0, 1e-7);
  const Response run = gentlest_ref::predict(p, b.K, paper.step);
  EXPECT_NEAR(gentlest_ref::signed_peak(run, paper.step), paper.spec.overshoot - gentlest_ref::kGuard, 1e-7);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Comparisons of mpctune with the reference: to be appended below this line, by the engineer
// who edits the library (the tests above include no mpctune header; Eigen is already included
// at the top, inside the pragma). The helpers above are in this file's anonymous namespace and
// usable here: PaperShift (the case in the reference's types), paper_gentlest(np_bound) (the
// reference's answer, computed once per bound per run; 60 and 6 are already used above, another
// bound costs about 1 s), closed_loop_poles, closed_form_realizable.
// ---------------------------------------------------------------------------------------------

#include "mpctune/config/config.hpp"
#include "mpctune/study/study.hpp"

namespace {

/// A shift for the comparison: the shaft, its step, the spec (closed_loop rule, auto at N_c = 1,
/// mpc.horizon_bound's default of 60, the default run of 2 s).
struct ShiftCase {
  const char* name;
  double inertia, damping, sample_time_s, motor_rpm, from_ratio, to_ratio, overshoot, settling_time_s, band_rpm;
};

constexpr ShiftCase kShiftCases[] = {
    {"paper 15 % / 0.4 s", 0.0192, 0.0011, 0.01, 3058.0, 27.806, 10.318, 0.15, 0.4, 50.0},
    {"paper 5 % / 0.4 s", 0.0192, 0.0011, 0.01, 3058.0, 27.806, 10.318, 0.05, 0.4, 50.0},
    {"paper 30 % / 0.2 s", 0.0192, 0.0011, 0.01, 3058.0, 27.806, 10.318, 0.30, 0.2, 50.0},
    {"EV 2-speed 10 % / 0.3 s", 0.065, 0.002, 0.005, 6000.0, 11.0, 7.0, 0.10, 0.3, 30.0},
};

std::string config_of(const ShiftCase& c) {
  return "name: gentlest\nplant: {inertia: " + text(c.inertia, 17) + ", damping: " + text(c.damping, 17) +
         ", sample_time_s: " + text(c.sample_time_s, 17) + "}\nshift: {motor_speed_rpm: " + text(c.motor_rpm, 17) +
         ", from_ratio: " + text(c.from_ratio, 17) + ", to_ratio: " + text(c.to_ratio, 17) +
         "}\nspec: {overshoot: " + text(c.overshoot, 17) + ", settling_time_s: " + text(c.settling_time_s, 17) +
         ", settling_band_rpm: " + text(c.band_rpm, 17) +
         ", settling_rule: closed_loop}\nmpc: {prediction_horizon: auto, control_horizon: 1}\n";
}

// The design mpctune's auto takes is, by the reference's own reading, one that meets the spec and
// that diagonal weights realize at the horizon auto names and not one step shorter; and its peak
// torque is within 1 % of the least that any realizable design of the reference's dense search
// needs (and no less than that, by more than the reference's own precision: a design that beat
// the reference would show the reference wrong).
TEST(GentlestReference, MpctuneTakesTheGentlestRealizableDesign) {
  for (const ShiftCase& c : kShiftCases) {
    const mpctune::Config config = mpctune::load_config("gentlest.yaml", config_of(c)).config;
    const mpctune::Study s = mpctune::run_study(mpctune::StudyCommand::kDesign, config, false);
    ASSERT_EQ(s.verdict, mpctune::Verdict::kPass) << c.name << ": " << s.failure;
    ASSERT_TRUE(s.design && s.design->closed_loop && s.auto_prediction_horizon) << c.name;
    const int np = *s.auto_prediction_horizon;
    const Eigen::RowVectorXd& k = s.design->closed_loop->chosen.K;
    const Gain K{k(0), k(1)};

    const Plant1 plant = gentlest_ref::shaft(c.inertia, c.damping, c.sample_time_s);
    const double target_rpm = c.motor_rpm * c.to_ratio / c.from_ratio;
    const Step step{c.motor_rpm * kRadPerRpm, target_rpm * kRadPerRpm, 2.0};
    const Spec spec{c.overshoot, c.settling_time_s, c.band_rpm / std::abs(target_rpm - c.motor_rpm)};
    const Response run = gentlest_ref::predict(plant, K, step);
    EXPECT_TRUE(gentlest_ref::meets(run, step, spec, plant.T)) << c.name;
    double distance = 0.0;
    EXPECT_TRUE(closed_form_realizable(plant, K, np, &distance)) << c.name << ": Np = " << np;
    if (np > 1 && closed_form_realizable(plant, K, np - 1, &distance) && distance > 1e-7) {
      ADD_FAILURE() << c.name << ": the reference realizes mpctune's design at Np = " << np - 1 << ", below auto's "
                    << np;
    }
    const double peak = gentlest_ref::peak_torque(run);
    EXPECT_NEAR(peak, s.design->closed_loop->chosen.predicted.peak_torque_Nm, 1e-9 * peak) << c.name;

    const Best best = gentlest_ref::gentlest(plant, step, spec, 60);
    ASSERT_TRUE(best.found) << c.name;
    std::cout << "[ reference ] " << c.name << ": mpctune " << text(peak, 8) << " N m at Np = " << np
              << ", the reference " << text(best.peak_torque_Nm, 8) << " N m at Np = " << best.np << " ("
              << text(100.0 * (peak / best.peak_torque_Nm - 1.0), 3) << " % more)\n";
    RecordProperty(std::string(c.name) + ": excess percent", text(100.0 * (peak / best.peak_torque_Nm - 1.0), 4));
    EXPECT_GE(peak, best.peak_torque_Nm * (1.0 - 1e-6)) << c.name;
    EXPECT_LE(peak, best.peak_torque_Nm * 1.01) << c.name;
  }
}

// spec.objective: delay_margin: the design mpctune takes meets the spec, is realized at the
// horizon auto names, and has a delay margin (by the reference's own computation, which agrees
// with mpctune's to 1e-6) no less than the largest of any realizable design on a 120 x 120 grid
// of pole pairs, within 1 % (mpctune searches lines of damping to 1e-4 in frequency, the grid is
// coarser: either may be a little below the true optimum).
TEST(GentlestReference, MpctuneTakesTheRealizableDesignOfLargestDelayMargin) {
  for (const ShiftCase& c : {kShiftCases[0], kShiftCases[2]}) {
    std::string yaml = config_of(c);
    yaml.replace(yaml.find("settling_rule: closed_loop"), 26, "settling_rule: closed_loop, objective: delay_margin");
    const mpctune::Config config = mpctune::load_config("gentlest.yaml", yaml).config;
    const mpctune::Study s = mpctune::run_study(mpctune::StudyCommand::kDesign, config, false);
    ASSERT_EQ(s.verdict, mpctune::Verdict::kPass) << c.name << ": " << s.failure;
    ASSERT_TRUE(s.design && s.design->closed_loop && s.auto_prediction_horizon) << c.name;
    const mpctune::ClosedLoopCandidate& chosen = s.design->closed_loop->chosen;
    const Gain K{chosen.K(0), chosen.K(1)};
    const Plant1 plant = gentlest_ref::shaft(c.inertia, c.damping, c.sample_time_s);
    const double target_rpm = c.motor_rpm * c.to_ratio / c.from_ratio;
    const Step step{c.motor_rpm * kRadPerRpm, target_rpm * kRadPerRpm, 2.0};
    const Spec spec{c.overshoot, c.settling_time_s, c.band_rpm / std::abs(target_rpm - c.motor_rpm)};
    EXPECT_TRUE(gentlest_ref::meets(gentlest_ref::predict(plant, K, step), step, spec, plant.T)) << c.name;
    double distance = 0.0;
    EXPECT_TRUE(closed_form_realizable(plant, K, *s.auto_prediction_horizon, &distance)) << c.name;
    const double margin = gentlest_ref::delay_margin(plant, K);
    EXPECT_NEAR(chosen.delay_margin_s, margin, 1e-6 * margin) << c.name;
    const double grid = gentlest_ref::largest_delay_margin(plant, step, spec, 60, 120);
    std::cout << "[ reference ] " << c.name << ": mpctune's delay margin " << text(margin, 8) << " s, the grid's best "
              << text(grid, 8) << " s\n";
    EXPECT_GT(grid, 0.0) << c.name;
    EXPECT_GE(margin, grid * 0.99) << c.name;
    // And the default objective's design has no larger margin than this one.
    const mpctune::Study torque = mpctune::run_study(mpctune::StudyCommand::kDesign,
                                                     mpctune::load_config("gentlest.yaml", config_of(c)).config, false);
    ASSERT_TRUE(torque.design && torque.design->closed_loop) << c.name;
    const Eigen::RowVectorXd& k = torque.design->closed_loop->chosen.K;
    EXPECT_LE(gentlest_ref::delay_margin(plant, Gain{k(0), k(1)}), margin * (1.0 + 1e-9)) << c.name;
  }
}

}  // namespace
