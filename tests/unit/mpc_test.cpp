#include "mpctune/core/mpc.hpp"

#include <gtest/gtest.h>

#include "mpctune/core/error.hpp"
#include "test_util.hpp"

namespace mpctune {
namespace {

IncrementalModel random_model(std::mt19937& rng, int n) {
  std::normal_distribution<double> normal(0.0, 1.0);
  ContinuousPlant p;
  p.A = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(rng); }) - 2.0 * Eigen::MatrixXd::Identity(n, n);
  p.B = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
  p.E = p.B;
  p.C = Eigen::RowVectorXd::NullaryExpr(n, [&] { return normal(rng); });
  return make_incremental(discretize(p, 0.05));
}

TEST(Prediction, MatchesEquation8) {
  std::mt19937 rng(7);
  const IncrementalModel m = random_model(rng, 3);
  const Prediction p = make_prediction(m, 7, 3);
  ASSERT_EQ(p.Sx.rows(), 7);
  ASSERT_EQ(p.Su.cols(), 3);
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(4, 4);
  for (int i = 1; i <= 7; ++i) {
    power = power * m.At;
    EXPECT_MATRIX_NEAR(p.Sx.row(i - 1), m.Ct * power, 1e-13);
    EXPECT_NEAR(p.Sx(i - 1, 3), 1.0, 1e-13);  // the output integrates: last column is ones
    for (int j = 1; j <= 3; ++j) {
      Eigen::MatrixXd Aij = Eigen::MatrixXd::Identity(4, 4);
      for (int k = 0; k < i - j; ++k) Aij = Aij * m.At;
      const double expected = i >= j ? (m.Ct * Aij * m.Bt)(0) : 0.0;
      EXPECT_NEAR(p.Su(i - 1, j - 1), expected, 1e-13) << i << "," << j;
    }
  }
}

// The gain is the first move of the minimizer of eq. 9, computed here by an independent
// route: least squares on the stacked system [sqrt(Q) Su; sqrt(R)] dU = [sqrt(Q) (W - Sx x); 0].
TEST(MpcGain, FirstMoveOfTheLeastSquaresMinimizer) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> weight(0.1, 3.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int n = 1; n <= 4; ++n) {
    for (int nc = 1; nc <= 3; ++nc) {
      const int np = 8;
      const IncrementalModel m = random_model(rng, n);
      const Prediction p = make_prediction(m, np, nc);
      const Eigen::VectorXd q = Eigen::VectorXd::NullaryExpr(np, [&] { return weight(rng); });
      const Eigen::VectorXd r = Eigen::VectorXd::NullaryExpr(nc, [&] { return weight(rng); });
      const MpcGain g = mpc_gain(p, q, r);
      const Eigen::VectorXd x = Eigen::VectorXd::NullaryExpr(n + 1, [&] { return normal(rng); });
      const double w = normal(rng);
      Eigen::MatrixXd M(np + nc, nc);
      M << q.cwiseSqrt().asDiagonal() * p.Su, Eigen::MatrixXd(r.cwiseSqrt().asDiagonal());
      Eigen::VectorXd rhs(np + nc);
      rhs << q.cwiseSqrt().asDiagonal() * (Eigen::VectorXd::Constant(np, w) - p.Sx * x), Eigen::VectorXd::Zero(nc);
      const Eigen::VectorXd dU = M.colPivHouseholderQr().solve(rhs);
      EXPECT_NEAR(g.Ky * w - g.Kx.dot(x), dU(0), 1e-10 * std::max(1.0, std::abs(dU(0)))) << "n=" << n << " nc=" << nc;
    }
  }
}

// Because the last column of Sx is all ones, Ky equals the last entry of Kx (Section 3.2).
TEST(MpcGain, KyIsTheLastEntryOfKx) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> weight(0.0, 2.0);
  for (int n = 1; n <= 5; ++n) {
    const IncrementalModel m = random_model(rng, n);
    const Prediction p = make_prediction(m, 12, 2);
    const Eigen::VectorXd q = Eigen::VectorXd::NullaryExpr(12, [&] { return weight(rng); });
    const MpcGain g = mpc_gain(p, q, Eigen::Vector2d(0.7, 1.3));
    EXPECT_NEAR(g.Ky, g.Kx(n), 1e-12 * std::max(1.0, std::abs(g.Ky)));
  }
}

TEST(MpcGain, InvalidHorizonsAndWeights) {
  const IncrementalModel m = make_incremental(discretize(make_shaft(0.0192, 0.0011), 0.01));
  EXPECT_THROW(make_prediction(m, 0, 1), Error);
  EXPECT_THROW(make_prediction(m, 3, 4), Error);
  EXPECT_THROW(make_prediction(m, 1001, 1), Error);
  const Prediction p = make_prediction(m, 3, 1);
  EXPECT_THROW(mpc_gain(p, Eigen::Vector2d(1, 1), Eigen::VectorXd::Ones(1)), Error);
  EXPECT_THROW(mpc_gain(p, Eigen::Vector3d(1, -1, 1), Eigen::VectorXd::Ones(1)), Error);
  EXPECT_THROW(mpc_gain(p, Eigen::Vector3d(1, 1, 1), Eigen::VectorXd::Zero(1)), Error);
}

}  // namespace
}  // namespace mpctune
