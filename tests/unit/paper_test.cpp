// What the paper's printed numbers (Section 4.1) reproduce and what they do not.
// docs/theory.md, "The paper's numbers", tells the same story in words.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>

#include "mpctune/core/design.hpp"
#include "mpctune/core/shift.hpp"
#include "mpctune/core/units.hpp"
#include "test_util.hpp"

namespace mpctune {
namespace {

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

// The printed pole has four digits: anywhere in 0.8971 +- 0.00005, 0.1434 +- 0.00005 it gives
// zeta between 0.5176 and 0.5183, 14.90 to 14.95 % overshoot. The zeta of exactly 15 %
// (0.5169) is outside: the printed pole is close to the spec, not computed from it.
TEST(Paper, PrintedPoleDigitsExcludeTheZetaOfFifteenPercent) {
  double lo = 1.0, hi = 0.0;
  for (int i = -5; i <= 5; ++i) {
    for (int j = -5; j <= 5; ++j) {
      const Pole z(0.8971 + i * 1e-5, 0.1434 + j * 1e-5);
      const double sigma_T = -std::log(std::abs(z));
      const double zeta = sigma_T / std::hypot(sigma_T, std::arg(z));
      lo = std::min(lo, zeta);
      hi = std::max(hi, zeta);
    }
  }
  auto overshoot = [](double zeta) { return std::exp(-kPi * zeta / std::sqrt(1 - zeta * zeta)); };
  EXPECT_NEAR(lo, 0.51758, 2e-5);
  EXPECT_NEAR(hi, 0.51829, 2e-5);
  EXPECT_NEAR(overshoot(hi), 0.14898, 2e-5);
  EXPECT_NEAR(overshoot(lo), 0.14951, 2e-5);
  const double spec_zeta = second_order_from_spec(paper_spec(SettlingRule::kEnvelope)).zeta;
  EXPECT_NEAR(spec_zeta, 0.51693, 1e-5);
  EXPECT_LT(spec_zeta, lo - 5e-4);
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

// The ranking above holds at T = 10 ms only, and T was inferred from the same pole. With T
// free every rule comes within 2e-4 of the printed pole (the 2e-4 left is the zeta
// difference above): envelope at T = 10.50 ms, damped_envelope at 10.07 ms, classic at
// 9.58 ms. One pole cannot tell the rules apart without an independent T.
TEST(Paper, WithTFreeEveryRuleComesWithin2e4) {
  const std::pair<SettlingRule, double> rules[] = {{SettlingRule::kEnvelope, 10.498e-3},
                                                   {SettlingRule::kDampedEnvelope, 10.069e-3},
                                                   {SettlingRule::kClassic, 9.579e-3}};
  for (const auto& [rule, expected_T] : rules) {
    const SecondOrder so = second_order_from_spec(paper_spec(rule));
    double best = 1.0, best_T = 0.0;
    for (int i = 0; i <= 20000; ++i) {  // T from 9 to 11 ms in steps of 0.1 us
      const double T = 9e-3 + i * 1e-7;
      const double distance = std::abs(dominant_poles(so, T)[0] - kPaperPole);
      if (distance < best) {
        best = distance;
        best_T = T;
      }
    }
    EXPECT_LT(best, 2e-4) << to_string(rule);
    EXPECT_GT(best, 1.9e-4) << to_string(rule);
    EXPECT_NEAR(best_T, expected_T, 2e-6) << to_string(rule);
  }
}

// Table 2 claims its weights produce the poles "at alpha <= 1e-4". They do not: the closed
// loop of eq. 13 with those weights has poles 0.8844 +- 0.1567i (also GNU Octave, see
// octave_reference_test), 0.018 away, and the residual of eq. 15 sums to 0.0486.
TEST(Paper, Table2WeightsDoNotProduceThePrintedPoles) {
  const Design d = paper_design(Poles{kPaperPole, std::conj(kPaperPole)});
  const MpcCheck m = check_mpc(d, 6, 1, kTable2Q, kTable2R);
  EXPECT_GT(m.pole_distance, 0.01);
  EXPECT_NEAR(m.closed_loop_poles[0].real(), 0.8844, 1e-4);
  EXPECT_NEAR(m.closed_loop_poles[0].imag(), 0.1567, 1e-4);
  const double alpha_sum = (m.gain.Kx - d.ackermann.K).lpNorm<1>();
  EXPECT_GT(alpha_sum, 1e-4);
  EXPECT_NEAR(alpha_sum, 0.0486, 0.00005);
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

// Nor do the simple misreadings: Q in reverse order, R inverted, or every weight squared,
// with the printed q3 or with 0.0110, leave the poles at least 0.04 away.
TEST(Paper, NoSimpleMisreadingOfTable2Reproduces) {
  const Design d = paper_design(Poles{kPaperPole, std::conj(kPaperPole)});
  for (const double q3 : {0.110, 0.0110}) {
    Eigen::VectorXd q = kTable2Q;
    q(2) = q3;
    const Eigen::VectorXd reversed = q.reverse();
    const Eigen::VectorXd inverted_R = kTable2R.cwiseInverse();
    const Eigen::VectorXd q2 = q.cwiseProduct(q), r2 = kTable2R.cwiseProduct(kTable2R);
    EXPECT_GT(check_mpc(d, 6, 1, reversed, kTable2R).pole_distance, 0.04) << "reversed, q3 = " << q3;
    EXPECT_GT(check_mpc(d, 6, 1, q, inverted_R).pole_distance, 0.04) << "1/R, q3 = " << q3;
    EXPECT_GT(check_mpc(d, 6, 1, reversed, inverted_R).pole_distance, 0.04) << "both, q3 = " << q3;
    EXPECT_GT(check_mpc(d, 6, 1, q2, r2).pole_distance, 0.04) << "squared, q3 = " << q3;
  }
}

/// The analytic centre of the exact N_c = 1 weights, max sum log q s.t. M q = r K (r = 1), by
/// Newton's method on the dual (1/q = M^T y), as in tests/reference/generate_centre_reference.m:
/// independent of the tuner.
Eigen::VectorXd centre(const Design& d, int np) {
  const Prediction p = make_prediction(d.model, np, 1);
  const Eigen::VectorXd s = p.Su.col(0);
  const Eigen::RowVectorXd& K = d.ackermann.K;
  Eigen::MatrixXd M(K.size(), np);
  for (int i = 0; i < np; ++i) M.col(i) = s(i) * (p.Sx.row(i) - s(i) * K).transpose();
  const Eigen::VectorXd q0 = (np * s.array().square()).inverse().matrix();
  Eigen::VectorXd y = M.transpose().colPivHouseholderQr().solve(q0.cwiseInverse());
  for (int it = 0; it < 60; ++it) {
    const Eigen::VectorXd q = (M.transpose() * y).cwiseInverse();
    y -= (M * q.cwiseProduct(q).asDiagonal() * M.transpose()).ldlt().solve(K.transpose() - M * q);
  }
  return (M.transpose() * y).cwiseInverse();
}

const Eigen::VectorXd kTable2Fixed = (Eigen::VectorXd(6) << 0.0198, 0.0124, 0.0110, 0.0123, 0.0192, 0.1672).finished();

double residual_sum(const MpcCheck& m, const Design& d) { return (m.gain.Kx - d.ackermann.K).lpNorm<1>(); }

#include "reference/octave_centre.inc"

// Table 2 with q3 = 0.0110 is near the analytic centre but is not the centre rounded to its
// digits, and no choice within its digits meets the caption's alpha <= 1e-4:
// - the centre times R, rounded to Table 2's digits, puts the poles 3.9e-5 from the printed
//   ones (the corrected table: 1.7e-4, |f_1| + |f_2| = 6.2e-4);
// - with all seven printed weights within half a unit of their last digit, the poles come no
//   closer than 1.03e-4 and |f_1| + |f_2| stays above 3.9e-4 (the best point is a corner:
//   every Q entry low, R high; tests/reference/theory_checks.py minimizes over the box exactly);
// - five entries differ from the centre by 0.03 to 3.1 %, where rounding moves one by at most
//   0.45 %.
// The caption is met with J = 0.01922 (J's own rounding allows 0.01915 to 0.01925) or
// T = 9.99 ms, but there too the entries are 0.2 to 2.8 % from that plant's centre.
TEST(Paper, Table2DigitsDoNotExplainTheGap) {
  const Poles paper{kPaperPole, std::conj(kPaperPole)};
  const Design d = paper_design(paper);
  const Eigen::VectorXd c = centre(d, 6);
  for (Eigen::Index i = 0; i < 6; ++i) EXPECT_NEAR(c(i) / kOctaveCentreQ[i], 1.0, 1e-12) << "q" << i + 1;
  const Eigen::VectorXd rounded = (c * kTable2R(0) * 1e4).array().round().matrix() * 1e-4;
  EXPECT_MATRIX_NEAR(rounded, (Eigen::VectorXd(6) << 0.0201, 0.0125, 0.0110, 0.0122, 0.0186, 0.1672).finished(), 1e-12);
  EXPECT_NEAR(check_mpc(d, 6, 1, rounded, kTable2R).pole_distance, 3.92e-5, 1e-7);
  const MpcCheck fixed = check_mpc(d, 6, 1, kTable2Fixed, kTable2R);
  EXPECT_NEAR(fixed.pole_distance, 1.709e-4, 1e-7);
  EXPECT_NEAR(residual_sum(fixed, d), 6.20e-4, 1e-6);

  // The box of the printed digits: its 128 corners, then random points inside.
  double best_pole = 1.0, best_residual = 1.0;
  auto visit = [&](const Eigen::VectorXd& w) {
    const MpcCheck m = check_mpc(d, 6, 1, w.head(6), w.tail(1));
    best_pole = std::min(best_pole, m.pole_distance);
    best_residual = std::min(best_residual, residual_sum(m, d));
  };
  Eigen::VectorXd printed(7);
  printed << kTable2Fixed, kTable2R;
  for (int corner = 0; corner < 128; ++corner) {
    Eigen::VectorXd w = printed;
    for (int i = 0; i < 7; ++i) w(i) += (corner >> i & 1) ? 5e-5 : -5e-5;
    visit(w);
  }
  EXPECT_NEAR(best_pole, 1.0316e-4, 1e-8);
  EXPECT_NEAR(best_residual, 3.9006e-4, 1e-8);
  const double corner_pole = best_pole, corner_residual = best_residual;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-5e-5, 5e-5);
  for (int k = 0; k < 3000; ++k) {
    Eigen::VectorXd w = printed;
    for (int i = 0; i < 7; ++i) w(i) += unit(rng);
    visit(w);
  }
  EXPECT_EQ(best_pole, corner_pole);
  EXPECT_EQ(best_residual, corner_residual);

  // How far the entries are from the centre, and how far rounding could move them.
  double lo = 1.0, hi = 0.0, rounding = 0.0;
  for (Eigen::Index i = 0; i < 6; ++i) {
    const double off = std::abs(kTable2Fixed(i) / kTable2R(0) / c(i) - 1.0);
    if (i != 2) {
      lo = std::min(lo, off);
      hi = std::max(hi, off);
    }
    rounding = std::max(rounding, 5e-5 / kTable2Fixed(i));
  }
  EXPECT_NEAR(lo, 0.00026, 1e-5);
  EXPECT_NEAR(hi, 0.0301, 1e-4);
  EXPECT_NEAR(rounding, 0.0045, 1e-4);

  // A plant within J's printed digits, or T = 9.99 ms, meets alpha <= 1e-4; the entries are
  // still 0.2 to 2.8 % from that plant's centre.
  DesignInputs in;
  in.plant = make_shaft(0.01922, 0.0011);
  in.sample_time_s = 0.01;
  in.spec = paper;
  const Design heavier = design(in);
  const Design faster = paper_design(paper, 0.00999);
  EXPECT_GT(residual_sum(fixed, d), 1e-4);
  for (const Design* other : {&heavier, &faster}) {
    const MpcCheck m = check_mpc(*other, 6, 1, kTable2Fixed, kTable2R);
    EXPECT_LT(residual_sum(m, *other), 1e-4);
    EXPECT_LT(m.pole_distance, 2e-5);
    const Eigen::VectorXd there = centre(*other, 6);
    double far = 0.0;
    for (Eigen::Index i = 0; i < 6; ++i) far = std::max(far, std::abs(kTable2Fixed(i) / kTable2R(0) / there(i) - 1.0));
    EXPECT_GT(far, 0.027);
  }
}

// The smallest horizon for the paper's poles is 6, shown without the tuner. For the shaft
// every row of the N_c = 1 MPC is v_i = S_x[i] / s_i = [A_d / B_d, 1 / s_i], and
// K_x = sum lambda_i v_i with lambda_i = q_i s_i^2 / (sum q s^2 + r): the ratio K_2 / K_1 is a
// weighted mean of c_i = (B_d / A_d) / s_i and sum lambda = K_1 B_d / A_d. The paper's poles
// need K_2 / K_1 = 0.179, below c_1 ... c_5 (c_5 = 0.2003) but above c_6 = 0.1670, and
// sum lambda = 0.174 < 1. Positive lambdas with that mean give weights q_i = lambda_i r /
// ((1 - sum lambda) s_i^2), all positive, whose MPC gain is the Ackermann gain.
TEST(Paper, Np6IsSufficientForThePaperPoles) {
  const Design d = paper_design(Poles{kPaperPole, std::conj(kPaperPole)});
  const double Ad = d.discrete.Ad(0, 0), Bd = d.discrete.Bd(0);
  const Eigen::RowVectorXd& K = d.ackermann.K;
  const Prediction p = make_prediction(d.model, 6, 1);
  const Eigen::VectorXd s = p.Su.col(0);
  Eigen::VectorXd c(6);
  for (int i = 0; i < 6; ++i) {
    ASSERT_GT(s(i), 0.0);
    EXPECT_NEAR(p.Sx(i, 0) / s(i), Ad / Bd, 1e-12 * Ad / Bd);
    EXPECT_NEAR(p.Sx(i, 1) / s(i), 1.0 / s(i), 1e-15);
    c(i) = (Bd / Ad) / s(i);
  }
  const double ratio = K(1) / K(0), sum = K(0) * Bd / Ad;
  EXPECT_NEAR(ratio, 0.1790, 5e-5);
  EXPECT_NEAR(sum, 0.1742, 5e-5);
  EXPECT_NEAR(c(4), 0.2003, 5e-5);
  EXPECT_NEAR(c(5), 0.1670, 5e-5);
  EXPECT_GT(c.head(5).minCoeff(), ratio);  // N_p = 5: no mean of c_1 .. c_5 is that low
  EXPECT_LT(c(5), ratio);
  // Weights mu (sum 1): t on each of steps 1..5, the rest on step 6, with mean `ratio`.
  const double t = (ratio - c(5)) / (c.head(5).sum() - 5 * c(5));
  ASSERT_GT(t, 0.0);
  ASSERT_LT(5 * t, 1.0);
  Eigen::VectorXd q(6);
  for (int i = 0; i < 6; ++i) {
    const double lambda = sum * (i < 5 ? t : 1.0 - 5 * t);
    q(i) = lambda / ((1.0 - sum) * s(i) * s(i));
  }
  const MpcCheck m = check_mpc(d, 6, 1, q, Eigen::VectorXd::Ones(1));
  EXPECT_GT(q.minCoeff(), 0.0);
  EXPECT_TRUE(m.exact()) << m.gain_residual;
  EXPECT_LT(m.pole_distance, 1e-9);
}

}  // namespace
}  // namespace mpctune
