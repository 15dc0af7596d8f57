#include "mpctune/core/ackermann.hpp"

#include <gtest/gtest.h>

#include "mpctune/core/design.hpp"
#include "mpctune/core/error.hpp"
#include "test_util.hpp"

namespace mpctune {
namespace {

double controllability_condition(const IncrementalModel& m) {
  Eigen::MatrixXd c(m.size(), m.size());
  c.col(0) = m.Bt;
  for (int k = 1; k < m.size(); ++k) c.col(k) = m.At * c.col(k - 1);
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(c).singularValues();
  return sv(0) / sv(sv.size() - 1);
}

// Property: for random plants of order 1..6 (A, B, C with N(0, 1) entries, T = 0.5 s), the
// closed loop of the incremental model has exactly the requested poles whenever the
// controllability matrix is reasonably conditioned (below 1e5); a draw beyond that is either
// placed exactly too or refused as infeasible, never returned with wrong poles.
TEST(Ackermann, PlacesRandomPolesForRandomPlantsUpToOrderSix) {
  std::mt19937 rng(20261212);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int n = 1; n <= 6; ++n) {
    int placed = 0;
    const int trials = 40;
    for (int trial = 0; trial < trials; ++trial) {
      ContinuousPlant p;
      p.A = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(rng); });
      p.B = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
      p.E = p.B;
      p.C = Eigen::RowVectorXd::NullaryExpr(n, [&] { return normal(rng); });
      const IncrementalModel m = make_incremental(discretize(p, 0.5));
      const Poles request = test::random_stable_poles(rng, n + 1);
      const double condition = controllability_condition(m);
      try {
        const AckermannResult r = ackermann(m, request);
        const Poles achieved = eigenvalues(m.At - m.Bt * r.K);
        EXPECT_LE(max_pole_distance(request, achieved), 1e-6) << "order " << n << " trial " << trial;
        EXPECT_EQ(r.Ky, r.K(n));
        EXPECT_NEAR(r.controllability_condition / condition, 1.0, 1e-6);
        ++placed;
      } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::kInfeasible) << e.what();
        EXPECT_NE(std::string(e.what()).find("condition number"), std::string::npos) << e.what();
        EXPECT_GT(condition, 1e5) << "order " << n << " trial " << trial << ": " << e.what();
      }
    }
    EXPECT_GE(placed, trials / 2) << "order " << n;  // most draws are well enough conditioned
  }
}

TEST(Ackermann, UncontrollableModelIsInfeasibleWithConditionNumber) {
  IncrementalModel m;
  m.At = Eigen::Matrix3d::Identity() * 0.5;
  m.At(2, 2) = 1.0;
  m.Bt = Eigen::Vector3d(1.0, 0.0, 1.0);  // the second state is unreachable
  m.Ct = Eigen::RowVector3d(0, 0, 1);
  try {
    ackermann(m, {{0.5, 0.0}, {0.4, 0.0}, {0.3, 0.0}});
    ADD_FAILURE() << "accepted an uncontrollable model";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInfeasible);
    EXPECT_NE(std::string(e.what()).find("condition number"), std::string::npos) << e.what();
  }
}

TEST(Ackermann, WrongPoleCountIsInvalid) {
  const IncrementalModel m = make_incremental(discretize(make_shaft(0.0192, 0.0011), 0.01));
  EXPECT_THROW(ackermann(m, {{0.5, 0.0}}), Error);
}

// A third-order plant given as A, B, C, E (a two-inertia drive): all four poles placed.
TEST(Design, ThirdOrderPlantGetsAllPolesPlaced) {
  DesignInputs in;
  const double J1 = 0.0192, J2 = 0.05, k = 50.0, c = 0.05, b = 0.0011;
  in.plant.A.resize(3, 3);
  in.plant.A << -c / J1, c / J1, -k / J1, c / J2, -(c + b) / J2, k / J2, 1.0, -1.0, 0.0;
  in.plant.B = Eigen::Vector3d(1.0 / J1, 0.0, 0.0);
  in.plant.E = Eigen::Vector3d(0.0, 1.0 / J2, 0.0);
  in.plant.C = Eigen::RowVector3d(1.0, 0.0, 0.0);
  in.sample_time_s = 0.01;
  TransientSpec s;
  s.overshoot = 0.1;
  s.settling_time_s = 0.3;
  in.spec = s;
  in.extra_poles = Poles{{0.6, 0.0}, {0.4, 0.0}};
  const Design d = design(in);
  ASSERT_EQ(d.requested_poles.size(), 4u);
  const Poles achieved = eigenvalues(d.model.At - d.model.Bt * d.ackermann.K);
  EXPECT_LE(max_pole_distance(d.requested_poles, achieved), 1e-9);
  EXPECT_LE(d.ackermann.placement_error, 1e-9);
}

}  // namespace
}  // namespace mpctune
