#include "mpctune/tuner/tuner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "backend.hpp"  // tuner/src: the backends, to force their failures
#include "centre.hpp"
#include "mpctune/core/error.hpp"
#include "test_util.hpp"

namespace mpctune {
namespace {

constexpr TunerBackend kBackends[] = {TunerBackend::kIpopt, TunerBackend::kNlopt};

Design design_for_poles(const ContinuousPlant& plant, double T, const Poles& poles) {
  DesignInputs in;
  in.plant = plant;
  in.sample_time_s = T;
  in.spec = poles;
  return design(in);
}

Design paper_design() {
  return design_for_poles(make_shaft(0.0192, 0.0011), 0.01, {{0.8971, 0.1434}, {0.8971, -0.1434}});
}

TunerOptions options(TunerBackend backend, TunerObjective objective = TunerObjective::kBalanced) {
  TunerOptions o;
  o.backend = backend;
  o.objective = objective;
  return o;
}

/// The forward check, recomputed here from the returned weights alone.
void expect_reproduces(const Design& d, const TunerResult& t, int np, int nc) {
  ASSERT_EQ(t.status, TunerStatus::kExact) << t.message;
  const MpcCheck again = check_mpc(d, np, nc, t.check.q, t.check.r);
  const double scale = std::max(1.0, d.ackermann.K.lpNorm<Eigen::Infinity>());
  EXPECT_LE((again.gain.Kx - d.ackermann.K).lpNorm<Eigen::Infinity>(), 1e-9 * scale) << t.message;
  EXPECT_LE(again.pole_distance, 1e-6);
  EXPECT_GE(t.check.q.minCoeff(), 0.0);
}

// The paper's poles at Np = 6, Nc = 1: both backends find exact weights, and the same
// analytic centre.
TEST(Tuner, PaperPolesAtNp6BothBackendsAgreeOnTheCentre) {
  const Design d = paper_design();
  const TunerResult ipopt = tune_weights(d, 6, 1, options(TunerBackend::kIpopt));
  const TunerResult nlopt = tune_weights(d, 6, 1, options(TunerBackend::kNlopt));
  expect_reproduces(d, ipopt, 6, 1);
  expect_reproduces(d, nlopt, 6, 1);
  EXPECT_TRUE(ipopt.centred) << ipopt.solver_status;
  EXPECT_TRUE(nlopt.centred) << nlopt.solver_status;
  EXPECT_TRUE(ipopt.forced_zero.empty());
  EXPECT_MATRIX_NEAR(nlopt.check.q, ipopt.check.q, 1e-6 * ipopt.check.q.maxCoeff());
  for (Eigen::Index i = 0; i < 6; ++i) {
    EXPECT_NEAR(nlopt.check.q(i) / ipopt.check.q(i), 1.0, 1e-6) << "q" << i + 1;
  }
}

// The same centre computed independently by GNU Octave (c2d, acker, sqp, then Newton on the
// dual): tests/reference/generate_centre_reference.m. Ipopt lands on it to 1e-12, NLopt's
// SLSQP to 1e-6 (it stops with a KKT residual near 3e-8).
#include "reference/octave_centre.inc"

TEST(Tuner, CentreAgreesWithOctave) {
  const Design d = paper_design();
  for (TunerBackend b : kBackends) {
    const TunerResult t = tune_weights(d, 6, 1, options(b));
    ASSERT_EQ(t.status, TunerStatus::kExact);
    for (Eigen::Index i = 0; i < 6; ++i) {
      EXPECT_NEAR(t.check.q(i) / kOctaveCentreQ[i], 1.0, b == TunerBackend::kIpopt ? 1e-12 : 1e-6)
          << to_string(b) << " q" << i + 1;
    }
  }
}

// Three shaft cases against an independent centre in 50-digit arithmetic
// (tests/reference/shaft_centre_reference.py, written separately from this code). Case A is
// the one where NLopt stopped with NLOPT_FAILURE and emitted weights of 9.1e-12: now both
// backends give the centre, bit for bit the same, with the project's KKT check passed.
#include "reference/shaft_centre.inc"

Design shaft_spec_design(double J, double b, double T, double overshoot, double ts, double band) {
  DesignInputs in;
  in.plant = make_shaft(J, b);
  in.sample_time_s = T;
  TransientSpec spec;
  spec.overshoot = overshoot;
  spec.settling_time_s = ts;
  spec.settling_band = band;
  in.spec = spec;
  return design(in);
}

void expect_reference_centre(const Design& d, int np, const double* K, const double* q) {
  EXPECT_NEAR(d.ackermann.K(0) / K[0], 1.0, 1e-13);
  EXPECT_NEAR(d.ackermann.K(1) / K[1], 1.0, 1e-13);
  const TunerResult ipopt = tune_weights(d, np, 1, options(TunerBackend::kIpopt));
  const TunerResult nlopt = tune_weights(d, np, 1, options(TunerBackend::kNlopt));
  for (const TunerResult* t : {&ipopt, &nlopt}) {
    expect_reproduces(d, *t, np, 1);
    EXPECT_TRUE(t->centred) << t->message;
    EXPECT_LE(t->kkt_primal, tuner_detail::kCentreKktTolerance);
    EXPECT_LE(t->kkt_dual, tuner_detail::kCentreKktTolerance);
    for (int i = 0; i < np; ++i) EXPECT_NEAR(t->check.q(i) / q[i], 1.0, 1e-12) << "q" << i + 1;
  }
  for (int i = 0; i < np; ++i) {
    EXPECT_EQ(ipopt.check.q(i), nlopt.check.q(i)) << "q" << i + 1 << ": the backends differ";
  }
}

TEST(Tuner, ShaftCentresEqualAnIndependentReference) {
  const double band_50rpm = 50.0 / (3058.0 - 3058.0 * 10.318 / 27.806);
  expect_reference_centre(shaft_spec_design(0.05, 0.004, 0.005, 0.08, 0.25, 0.02), 11, kShaftCentreA_K,
                          kShaftCentreA_Q);
  expect_reference_centre(paper_design(), 6, kShaftCentreB_K, kShaftCentreB_Q);
  expect_reference_centre(shaft_spec_design(0.0192, 0.0011, 0.01, 0.15, 0.4, band_50rpm), 6, kShaftCentreC_K,
                          kShaftCentreC_Q);
}

// No emitted weight lies in (0, floor x largest); at N_c > 1 the same rule (the case:
// the paper's shaft at Np = 20, Nc = 3 emitted 1.35e-28 and 7.9e-32).
TEST(Tuner, NoWeightBelowTheFloor) {
  const Design d = paper_design();
  for (int nc : {1, 2, 3}) {
    for (TunerBackend b : kBackends) {
      const TunerResult t = tune_weights(d, 20, nc, options(b));
      if (t.status != TunerStatus::kExact) continue;
      const double top = t.check.q.maxCoeff();
      for (Eigen::Index i = 0; i < t.check.q.size(); ++i) {
        const double q = t.check.q(i);
        EXPECT_TRUE(q == 0.0 || q >= kWeightFloor * top)
            << "Nc " << nc << " " << to_string(b) << " q" << i + 1 << " = " << q;
      }
      EXPECT_EQ(t.centred, nc == 1) << t.message;
    }
  }
}

// A Farkas certificate, checked by the project, proves a gain out of reach at N_c = 1.
TEST(Tuner, UnreachableAtNc1IsCertified) {
  const Design d = paper_design();
  TunerOptions o = options(TunerBackend::kNlopt);
  o.search_horizon = false;
  const TunerResult t = tune_weights(d, 5, 1, o);
  EXPECT_EQ(t.status, TunerStatus::kUnreachable);
  EXPECT_GE(t.unreachable_weight_bound, kCertifiedWeightBound) << t.message;
}

// Table 2 divided by its R is the centre but for q3, which is ten times larger: the printed
// 0.110 reads as a slip for 0.0110 (docs/theory.md §8). With q3 = 0.0110 the table's weights
// give poles within 2e-4 of the printed ones.
TEST(Tuner, CentreMatchesTable2ButForItsThirdWeight) {
  const Design d = paper_design();
  const TunerResult t = tune_weights(d, 6, 1, options(TunerBackend::kIpopt));
  ASSERT_EQ(t.status, TunerStatus::kExact);
  const Eigen::VectorXd table2 =
      (Eigen::VectorXd(6) << 0.0198, 0.0124, 0.110, 0.0123, 0.0192, 0.1672).finished() / 8.7829;
  // Measured: the other five ratios lie between 0.99 and 1.031 (Table 2 prints 3 digits).
  for (Eigen::Index i : {0, 1, 3, 4, 5}) EXPECT_NEAR(table2(i) / t.check.q(i), 1.0, 0.035) << "q" << i + 1;
  EXPECT_NEAR(table2(2) / t.check.q(2), 10.0, 0.3);
  Eigen::VectorXd fixed = table2 * 8.7829;
  fixed(2) = 0.0110;
  const MpcCheck m = check_mpc(d, 6, 1, fixed, Eigen::VectorXd::Constant(1, 8.7829));
  EXPECT_LT(m.pole_distance, 2e-4);
}

TEST(Tuner, ResidualObjectiveIsExactToo) {
  const Design d = paper_design();
  for (TunerBackend b : kBackends) {
    const TunerResult t = tune_weights(d, 6, 1, options(b, TunerObjective::kResidual));
    expect_reproduces(d, t, 6, 1);
    EXPECT_FALSE(t.centred);
  }
}

// Below the smallest feasible horizon: unreachable, the nearest match reported, and Np = 6
// named as the smallest horizon that works (the shaft needs a weighted mean of 1/i below
// K_2/K_1 = 0.179, impossible with i <= 5).
TEST(Tuner, PaperPolesBelowTheSmallestHorizon) {
  const Design d = paper_design();
  for (TunerBackend b : kBackends) {
    const TunerResult t = tune_weights(d, 5, 1, options(b));
    EXPECT_EQ(t.status, TunerStatus::kUnreachable) << t.message;
    EXPECT_TRUE(t.horizon_searched);
    ASSERT_TRUE(t.min_prediction_horizon.has_value()) << t.message;
    EXPECT_EQ(*t.min_prediction_horizon, 6);
    EXPECT_GT(t.check.gain_residual, 1e-3);
    EXPECT_EQ(t.check.closed_loop_poles.size(), 2u);
    EXPECT_NE(t.message.find("smallest prediction horizon that reaches it is 6"), std::string::npos) << t.message;
  }
}

// For the shaft every reachable gain is sum lambda_i v_i with v_i = [c, c' / i], lambda >= 0,
// so K_y <= (c'/c) K_1 = 1.0006 K_1 at any Np. A double pole at -0.5 asks for K_y = 3 K_1:
// unreachable at every horizon, and said so.
TEST(Tuner, PolesNoHorizonReaches) {
  const Design d = design_for_poles(make_shaft(0.0192, 0.0011), 0.01, {{-0.5, 0.0}, {-0.5, 0.0}});
  ASSERT_GT(d.ackermann.K(1), 2.0 * d.ackermann.K(0));
  const TunerResult t = tune_weights(d, 6, 1, options(TunerBackend::kIpopt));
  EXPECT_EQ(t.status, TunerStatus::kUnreachable);
  EXPECT_TRUE(t.horizon_searched);
  EXPECT_FALSE(t.min_prediction_horizon.has_value());
  EXPECT_NE(t.message.find("no prediction horizon up to 200"), std::string::npos) << t.message;
}

// Round trip: random weights -> MPC gain -> its poles -> Ackermann -> recovered weights whose
// forward gain is that gain, for plants of order 1 to 3.
// A fuzz finding (fuzz/regressions/horizon_search_nc2_slow_probes.yaml): a heavy shaft at
// Np = 2, Nc = 2. The search names 6, which is minimal (5 is out of reach, 6 exact on both
// backends), and each probe stops at kSearchIterations (the old search ran every probe to
// max_iterations = 3000, 14 s in all).
TEST(Tuner, HorizonSearchAtNc2IsMinimalAndBounded) {
  const Design d = design_for_poles(make_shaft(5.0192, 0.0011), 0.01, {{0.8971, 0.1434}, {0.8971, -0.1434}});
  const TunerResult t = tune_weights(d, 2, 2, options(TunerBackend::kNlopt));
  ASSERT_EQ(t.status, TunerStatus::kUnreachable) << t.message;
  ASSERT_TRUE(t.min_prediction_horizon.has_value()) << t.message;
  EXPECT_EQ(*t.min_prediction_horizon, 6) << t.message;
  EXPECT_GE(t.search_probes, 3);
  EXPECT_LE(t.search_iterations, t.search_probes * kSearchIterations);
  for (TunerBackend b : kBackends) {
    TunerOptions o = options(b);
    o.search_horizon = false;
    EXPECT_NE(tune_weights(d, 5, 2, o).status, TunerStatus::kExact) << to_string(b);
    expect_reproduces(d, tune_weights(d, 6, 2, o), 6, 2);
  }
}

TEST(Tuner, RoundTripFromRandomWeights) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> weight(0.2, 2.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  int exact = 0;
  for (int n = 1; n <= 3; ++n) {
    for (int trial = 0; trial < 3; ++trial) {
      ContinuousPlant p;
      p.A = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(rng); }) - 2.0 * Eigen::MatrixXd::Identity(n, n);
      p.B = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
      p.E = p.B;
      p.C = Eigen::RowVectorXd::NullaryExpr(n, [&] { return normal(rng); });
      const int np = 8;
      const IncrementalModel m = make_incremental(discretize(p, 0.1));
      const Eigen::VectorXd q = Eigen::VectorXd::NullaryExpr(np, [&] { return weight(rng); });
      const MpcGain g = mpc_gain(make_prediction(m, np, 1), q, Eigen::VectorXd::Constant(1, weight(rng)));
      const Poles poles = closed_loop_poles(m, g.Kx);
      if (std::abs(poles.front()) >= 0.99 || std::abs(poles.back()) >= 0.99) {
        --trial;  // an MPC with a short horizon can destabilize the plant; draw again
        continue;
      }
      const Design d = design_for_poles(p, 0.1, poles);
      ASSERT_LE((d.ackermann.K - g.Kx).lpNorm<Eigen::Infinity>(), 1e-8) << "the same poles give the same gain";
      for (TunerBackend b : kBackends) {
        const TunerResult t = tune_weights(d, np, 1, options(b));
        expect_reproduces(d, t, np, 1);
        exact += t.status == TunerStatus::kExact;
      }
    }
  }
  EXPECT_EQ(exact, 18);
}

// Nc = 2 and 3 (the nonlinear problem, R = r I): both backends find exact weights.
TEST(Tuner, LongerControlHorizonsBothBackends) {
  const Design d = paper_design();
  for (int nc : {2, 3}) {
    for (TunerBackend b : kBackends) {
      for (TunerObjective obj : {TunerObjective::kBalanced, TunerObjective::kResidual}) {
        const TunerResult t = tune_weights(d, 10, nc, options(b, obj));
        expect_reproduces(d, t, 10, nc);
        EXPECT_EQ(t.check.r.size(), nc);
      }
    }
  }
}

// A gain on a face of the reachable set: with Q = e_6 the gain is a multiple of v_6 alone,
// which no mix of the other steps can give, so q1..q5 are zero in every exact match.
TEST(Tuner, FaceRuleReportsForcedZeros) {
  const IncrementalModel m = make_incremental(discretize(make_shaft(0.0192, 0.0011), 0.01));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q(5) = 0.02;
  const MpcGain g = mpc_gain(make_prediction(m, 6, 1), q, Eigen::VectorXd::Ones(1));
  const Design d = design_for_poles(make_shaft(0.0192, 0.0011), 0.01, closed_loop_poles(m, g.Kx));
  for (TunerBackend b : kBackends) {
    const TunerResult t = tune_weights(d, 6, 1, options(b));
    expect_reproduces(d, t, 6, 1);
    EXPECT_EQ(t.forced_zero, (std::vector<int>{0, 1, 2, 3, 4})) << to_string(b);
    EXPECT_NEAR(t.check.q(5), 0.02, 1e-9);
  }
}

TEST(Tuner, IterationLimitIsAStatusNotAnError) {
  const Design d = paper_design();
  for (TunerBackend b : kBackends) {
    TunerOptions o = options(b);
    o.max_iterations = 1;
    const TunerResult t = tune_weights(d, 6, 1, o);
    EXPECT_EQ(t.status, TunerStatus::kIterationLimit) << to_string(b) << ": " << t.message;
    EXPECT_NE(t.message.find("no weights are claimed"), std::string::npos) << t.message;
  }
}

// K depends on Q and R only through their ratio: any r gives the same weights times r.
// (Before the tuner solved at r = 1 and scaled, r = 1e150 made Ipopt diverge and NLopt report
// unreachable; found by probing tuner.r for issue 6.)
TEST(Tuner, WeightScaleIsFree) {
  const Design d = paper_design();
  for (TunerBackend b : kBackends) {
    const TunerResult unit = tune_weights(d, 6, 1, options(b));
    for (double r : {1e-150, 1e-5, 1e5, 1e150}) {
      TunerOptions o = options(b);
      o.r = r;
      const TunerResult t = tune_weights(d, 6, 1, o);
      expect_reproduces(d, t, 6, 1);
      EXPECT_LE((t.check.q / r - unit.check.q).lpNorm<Eigen::Infinity>(),
                1e-12 * unit.check.q.lpNorm<Eigen::Infinity>())
          << to_string(b) << " r = " << r;
      EXPECT_EQ(t.check.r(0), r);
    }
  }
}

TEST(Tuner, InvalidOptionsNameTheField) {
  const Design d = paper_design();
  TunerOptions o;
  o.r = 0.0;
  EXPECT_THROW(tune_weights(d, 6, 1, o), Error);
  o.r = 1.0;
  o.max_iterations = 0;
  EXPECT_THROW(tune_weights(d, 6, 1, o), Error);
  EXPECT_THROW(tune_weights(d, 6, 7, TunerOptions{}), Error);
}

// The backends on problems built to fail: a NaN objective and an infeasible one.
tuner_detail::Problem quadratic(double (*value)(double)) {
  tuner_detail::Problem p;
  p.x0 = Eigen::VectorXd::Constant(2, 1.0);
  p.lower = Eigen::VectorXd::Constant(2, -10.0);
  p.upper = Eigen::VectorXd::Constant(2, 10.0);
  p.objective = [value](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g) *g = 2.0 * x;
    return value(x.squaredNorm());
  };
  p.constraints = [](const Eigen::VectorXd&, Eigen::VectorXd* c, Eigen::MatrixXd* jac) {
    c->resize(0);
    if (jac) jac->resize(0, 2);
  };
  return p;
}

// The simplex's phase II on small programs whose optimum is known by hand: a redundant row (its
// artificial stays basic at zero after phase I), a degenerate vertex, an unbounded direction,
// and an infeasible program.
TEST(Simplex, MinimizeFindsTheKnownOptimum) {
  using tuner_detail::minimize;
  // min -x1 - 2 x2  s.t.  x1 + x2 + s = 4,  x1 + 3 x2 + t = 6,  and the first row again (redundant):
  // the optimum is x = (3, 1), value -5.
  Eigen::MatrixXd A(3, 4);
  A << 1, 1, 1, 0, 1, 3, 0, 1, 1, 1, 1, 0;
  Eigen::VectorXd b(3), c(4);
  b << 4, 6, 4;
  c << -1, -2, 0, 0;
  const auto best = minimize(A, b, c, 100);
  ASSERT_TRUE(best.feasible && best.optimal);
  EXPECT_NEAR(best.value, -5.0, 1e-12);
  EXPECT_NEAR(best.x(0), 3.0, 1e-12);
  EXPECT_NEAR(best.x(1), 1.0, 1e-12);
  // With the second right-hand side 4: min -x1 - 2 x2 over x1 + x2 <= 4, x1 + 3 x2 <= 4, whose
  // vertices are (0, 0), (0, 4/3) at -8/3 and (4, 0) at -4, the last degenerate (both rows active).
  b << 4, 4, 4;
  const auto degenerate = minimize(A, b, c, 100);
  ASSERT_TRUE(degenerate.optimal);
  EXPECT_NEAR(degenerate.value, -4.0, 1e-12);
  // Unbounded: min -x1 over x1 - x2 = 1.
  Eigen::MatrixXd U(1, 2);
  U << 1, -1;
  Eigen::VectorXd ub(1), uc(2);
  ub << 1;
  uc << -1, 0;
  const auto unbounded = minimize(U, ub, uc, 100);
  EXPECT_TRUE(unbounded.feasible);
  EXPECT_FALSE(unbounded.bounded);
  EXPECT_FALSE(unbounded.optimal);
  // Out of pivots: no claim of an optimum (the first program needs more than one pivot).
  b << 4, 6, 4;
  EXPECT_FALSE(minimize(A, b, c, 1).optimal);
  // Infeasible: x1 + x2 = -1 with x >= 0.
  U << 1, 1;
  ub << -1;
  EXPECT_FALSE(minimize(U, ub, uc, 100).feasible);
}

TEST(Backends, NanObjectiveIsANumericalFailure) {
  const auto nan = [](double) { return std::numeric_limits<double>::quiet_NaN(); };
  const tuner_detail::Problem p = quadratic(nan);
  EXPECT_EQ(tuner_detail::solve_ipopt(p, {}).outcome, tuner_detail::Outcome::kNumerical);
  EXPECT_EQ(tuner_detail::solve_nlopt(p, {}).outcome, tuner_detail::Outcome::kNumerical);
}

// A kink at the optimum (|x0| + |x1| with a one-sided sign as the gradient): NLopt's SLSQP cannot
// get closer and stops with NLOPT_ROUNDOFF_LIMITED, a numerical failure, never a success.
TEST(Backends, RoundoffIsANumericalFailure) {
  tuner_detail::Problem p = quadratic([](double v) { return v; });
  p.objective = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g) *g = x.unaryExpr([](double v) { return v > 0.0 ? 1.0 : -1.0; });
    return x.lpNorm<1>();
  };
  const tuner_detail::Solution s = tuner_detail::solve_nlopt(p, {});
  EXPECT_EQ(s.status, "NLOPT_ROUNDOFF_LIMITED");
  EXPECT_EQ(s.outcome, tuner_detail::Outcome::kNumerical) << s.status;
}

TEST(Backends, WellPosedProblemConverges) {
  const auto same = [](double v) { return v; };
  const tuner_detail::Problem p = quadratic(same);
  for (const auto& s : {tuner_detail::solve_ipopt(p, {}), tuner_detail::solve_nlopt(p, {})}) {
    EXPECT_EQ(s.outcome, tuner_detail::Outcome::kConverged) << s.status;
    EXPECT_LT(s.x.norm(), 1e-6) << s.status;
  }
}

TEST(Backends, InfeasibleConstraintsAreReported) {
  tuner_detail::Problem p = quadratic([](double v) { return v; });
  p.equalities = 2;  // x0 + x1 = 1 and x0 + x1 = 3
  p.constraints = [](const Eigen::VectorXd& x, Eigen::VectorXd* c, Eigen::MatrixXd* jac) {
    *c = Eigen::Vector2d(x.sum() - 1.0, x.sum() - 3.0);
    if (jac) *jac = Eigen::MatrixXd::Ones(2, 2);
  };
  const tuner_detail::Solution ipopt = tuner_detail::solve_ipopt(p, {});
  EXPECT_EQ(ipopt.outcome, tuner_detail::Outcome::kInfeasible) << ipopt.status;
  EXPECT_EQ(ipopt.status, "Infeasible_Problem_Detected");
  const tuner_detail::Solution nlopt = tuner_detail::solve_nlopt(p, {});
  // SLSQP may claim success on an infeasible problem; the tuner never trusts that claim,
  // it checks the forward map. Here we only record that the point violates the constraints.
  EXPECT_GT(std::abs(nlopt.x.sum() - 1.0) + std::abs(nlopt.x.sum() - 3.0), 1.0) << nlopt.status;
}

}  // namespace
}  // namespace mpctune
