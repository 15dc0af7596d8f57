#include "mpctune/core/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mpctune/core/error.hpp"
#include "test_util.hpp"

namespace mpctune {
namespace {

// The shaft's ZOH in closed form (docs/design.md §2.2): Ad = exp(-bT/J), Bd = Ed = (1 - Ad)/b.
TEST(Discretize, ShaftEqualsClosedForm) {
  for (const double J : {0.0192, 0.5, 3.0}) {
    for (const double b : {0.0011, 0.1, 2.0}) {
      for (const double T : {1e-3, 0.01, 0.1}) {
        const DiscretePlant d = discretize(make_shaft(J, b), T);
        const double Ad = std::exp(-b * T / J);
        EXPECT_NEAR(d.Ad(0, 0), Ad, 1e-15) << "J=" << J << " b=" << b << " T=" << T;
        // (1 - Ad) / b written with expm1: 1 - Ad itself cancels when bT/J is small.
        const double Bd = -std::expm1(-b * T / J) / b;
        EXPECT_NEAR(d.Bd(0) / Bd, 1.0, 1e-12) << "J=" << J << " b=" << b << " T=" << T;
        EXPECT_EQ(d.Bd(0), d.Ed(0));
        EXPECT_EQ(d.Cd(0), 1.0);
        EXPECT_EQ(d.sample_time_s, T);
      }
    }
  }
}

TEST(Discretize, UndampedShaftIsAnIntegrator) {
  const DiscretePlant d = discretize(make_shaft(0.02, 0.0), 0.01);
  EXPECT_EQ(d.Ad(0, 0), 1.0);
  EXPECT_NEAR(d.Bd(0), 0.01 / 0.02, 1e-15);
}

// A diagonal A discretizes channel by channel; E different from B is kept apart.
TEST(Discretize, DiagonalModelPerChannel) {
  ContinuousPlant p;
  p.A = Eigen::Vector3d(-1.0, -20.0, 0.5).asDiagonal();
  p.B = Eigen::Vector3d(1.0, 2.0, 3.0);
  p.E = Eigen::Vector3d(0.0, 1.0, -1.0);
  p.C = Eigen::RowVector3d(1.0, 1.0, 0.0);
  const double T = 0.05;
  const DiscretePlant d = discretize(p, T);
  for (int i = 0; i < 3; ++i) {
    const double a = p.A(i, i);
    const double integral = (std::exp(a * T) - 1.0) / a;  // int_0^T e^(a s) ds
    EXPECT_NEAR(d.Ad(i, i), std::exp(a * T), 1e-14);
    EXPECT_NEAR(d.Bd(i), integral * p.B(i), 1e-14);
    EXPECT_NEAR(d.Ed(i), integral * p.E(i), 1e-14);
  }
  EXPECT_MATRIX_NEAR(d.Ad - Eigen::MatrixXd(d.Ad.diagonal().asDiagonal()), Eigen::MatrixXd::Zero(3, 3), 0.0);
}

TEST(Incremental, StructureOfEquation7) {
  ContinuousPlant p;
  p.A.resize(2, 2);
  p.A << -1.0, 2.0, 0.0, -3.0;
  p.B = Eigen::Vector2d(0.0, 1.0);
  p.E = p.B;
  p.C = Eigen::RowVector2d(1.0, 0.5);
  const DiscretePlant d = discretize(p, 0.1);
  const IncrementalModel m = make_incremental(d);
  ASSERT_EQ(m.size(), 3);
  EXPECT_MATRIX_NEAR(m.At.topLeftCorner(2, 2), d.Ad, 0.0);
  EXPECT_MATRIX_NEAR(m.At.topRightCorner(2, 1), Eigen::Vector2d::Zero(), 0.0);
  EXPECT_MATRIX_NEAR(m.At.bottomLeftCorner(1, 2), d.Cd * d.Ad, 0.0);
  EXPECT_EQ(m.At(2, 2), 1.0);
  EXPECT_MATRIX_NEAR(m.Bt.head(2), d.Bd, 0.0);
  EXPECT_DOUBLE_EQ(m.Bt(2), d.Cd.dot(d.Bd));
  EXPECT_MATRIX_NEAR(m.Ct, Eigen::RowVector3d(0.0, 0.0, 1.0), 0.0);
}

void expect_invalid(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one naming " << fragment;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Plant, InvalidInputsNameTheField) {
  expect_invalid([] { make_shaft(0.0, 0.1); }, "plant.inertia: got 0");
  expect_invalid([] { make_shaft(1.0, -0.1); }, "plant.damping: got -0.1");
  expect_invalid([] { make_shaft(NAN, 0.1); }, "plant.inertia: got nan");
  expect_invalid([] { discretize(make_shaft(1.0, 0.1), 0.0); }, "plant.sample_time_s: got 0");
  ContinuousPlant p = make_shaft(1.0, 0.1);
  p.B = Eigen::Vector2d(1.0, 2.0);
  expect_invalid([&] { validate(p); }, "plant.B: got length 2");
  p = make_shaft(1.0, 0.1);
  p.A(0, 0) = INFINITY;
  expect_invalid([&] { validate(p); }, "plant.A: got inf");
  p.A = Eigen::MatrixXd::Zero(13, 13);
  expect_invalid([&] { validate(p); }, "order 1 to 12");
}

}  // namespace
}  // namespace mpctune
