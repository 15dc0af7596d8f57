// What the paper's printed numbers (Section 4.1) reproduce and what they do not.
// docs/theory.md, "The paper's numbers", tells the same story in words.
#include <gtest/gtest.h>

#include <cmath>

#include "mpctune/core/design.hpp"
#include "mpctune/core/shift.hpp"
#include "test_util.hpp"

namespace mpctune {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Pole kPaperPole(0.8971, 0.1434);  // P_desired, Section 4.1
const Eigen::VectorXd kTable2Q = (Eigen::VectorXd(6) << 0.0198, 0.0124, 0.110, 0.0123, 0.0192, 0.1672).finished();
const Eigen::VectorXd kTable2R = Eigen::VectorXd::Constant(1, 8.7829);

GearShift paper_shift() { return {3058.0, 27.806, 10.318}; }

TransientSpec paper_spec(SettlingRule rule) {
  TransientSpec s;
  s.overshoot = 0.15;
  s.settling_time_s = 0.4;
  s.settling_band = settling_band_from_rpm(50.0, step_rpm(paper_shift()));
  s.rule = rule;
  return s;
}

Design paper_design(const std::variant<TransientSpec, Poles>& spec, double T = 0.01) {
  DesignInputs in;
  in.plant = make_shaft(0.0192, 0.0011);
  in.sample_time_s = T;
  in.spec = spec;
  return design(in);
}

// The angle-to-modulus ratio of a z-plane pole does not depend on T: it fixes zeta alone.
// The printed pole gives zeta = 0.518, i.e. 14.9 % overshoot: consistent with the 15 % spec.
TEST(Paper, PolesAreConsistentWithFifteenPercentOvershoot) {
  const double sigma_T = -std::log(std::abs(kPaperPole));
  const double omega_d_T = std::arg(kPaperPole);
  const double zeta = sigma_T / std::hypot(sigma_T, omega_d_T);
  const double overshoot = std::exp(-kPi * zeta / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(overshoot, 0.15, 0.002);
}

// T is not printed. Each settling rule's sigma (from 0.4 s and the 50 rpm band) and the
// printed modulus give a sample time; all three lie between 9.5 and 10.6 ms, so T = 10 ms.
TEST(Paper, SampleTimeInferredAsTenMilliseconds) {
  const double sigma_T = -std::log(std::abs(kPaperPole));
  for (SettlingRule rule : {SettlingRule::kEnvelope, SettlingRule::kDampedEnvelope, SettlingRule::kClassic}) {
    const double T = sigma_T / second_order_from_spec(paper_spec(rule)).sigma;
    EXPECT_GT(T, 0.0095) << to_string(rule);
    EXPECT_LT(T, 0.0106) << to_string(rule);
  }
}

// At T = 10 ms no rule reproduces the printed poles to their four digits (that would be a
// distance below 1e-4); damped_envelope comes closest. Distances measured: envelope 0.0080,
// damped_envelope 0.0012, classic (2 % rule) 0.0074.
TEST(Paper, NoSettlingRuleReproducesThePrintedPolesExactly) {
  double distance[3];
  int i = 0;
  for (SettlingRule rule : {SettlingRule::kEnvelope, SettlingRule::kDampedEnvelope, SettlingRule::kClassic}) {
    const Design d = paper_design(paper_spec(rule));
    distance[i++] = max_pole_distance({kPaperPole, std::conj(kPaperPole)}, d.requested_poles);
  }
  for (double dist : distance) EXPECT_GT(dist, 1e-4);
  EXPECT_LT(distance[1], distance[0]);
  EXPECT_LT(distance[1], distance[2]);
  EXPECT_LT(distance[1], 0.002);
}

// Table 2 claims its weights produce the poles "at alpha <= 1e-4". They do not: the closed
// loop of eq. 13 with those weights has poles 0.8844 +- 0.1567i (also GNU Octave, see
// octave_reference_test), 0.018 away, and the residual of eq. 15 sums to about 0.048.
TEST(Paper, Table2WeightsDoNotProduceThePrintedPoles) {
  const Design d = paper_design(Poles{kPaperPole, std::conj(kPaperPole)});
  const MpcCheck m = check_mpc(d, 6, 1, kTable2Q, kTable2R);
  EXPECT_GT(m.pole_distance, 0.01);
  EXPECT_NEAR(m.closed_loop_poles[0].real(), 0.8844, 1e-4);
  EXPECT_NEAR(m.closed_loop_poles[0].imag(), 0.1567, 1e-4);
  const double alpha_sum = (m.gain.Kx - d.ackermann.K).lpNorm<1>();
  EXPECT_GT(alpha_sum, 1e-4);
  EXPECT_NEAR(alpha_sum, 0.048, 0.001);
  EXPECT_FALSE(m.exact());
}

// Nor does another sample time rescue Table 2: between 5 and 15 ms the closest the weights
// come to the printed poles is about 0.008 (near T = 9.1 ms).
TEST(Paper, NoNearbySampleTimeMakesTable2Reproduce) {
  double best = 1.0;
  for (int tenth_ms = 50; tenth_ms <= 150; ++tenth_ms) {
    const Design d = paper_design(Poles{kPaperPole, std::conj(kPaperPole)}, tenth_ms * 1e-4);
    best = std::min(best, check_mpc(d, 6, 1, kTable2Q, kTable2R).pole_distance);
  }
  EXPECT_GT(best, 0.005);
}

}  // namespace
}  // namespace mpctune
