// Test helpers: matrix comparison that prints both sides and their difference, and seeded
// random systems.
#pragma once

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include <Eigen/Dense>

#include "mpctune/core/poles.hpp"

namespace mpctune::test {

/// |a - b| <= tol * max(1, |b|) entrywise; on failure prints a, b and a - b.
inline ::testing::AssertionResult MatrixNear(const char* a_expr, const char* b_expr, const char*,
                                             const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << a_expr << " is " << a.rows() << "x" << a.cols() << " but " << b_expr
                                         << " is " << b.rows() << "x" << b.cols();
  }
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      if (!(std::abs(a(i, j) - b(i, j)) <= tol * std::max(1.0, std::abs(b(i, j))))) {
        std::ostringstream s;
        s.precision(17);
        s << a_expr << " and " << b_expr << " differ at (" << i << ", " << j << ") beyond " << tol << " relative\n"
          << a_expr << " =\n"
          << a << "\n"
          << b_expr << " =\n"
          << b << "\ndifference =\n"
          << (a - b);
        return ::testing::AssertionFailure() << s.str();
      }
    }
  }
  return ::testing::AssertionSuccess();
}

#define EXPECT_MATRIX_NEAR(a, b, tol) \
  EXPECT_PRED_FORMAT3(::mpctune::test::MatrixNear, Eigen::MatrixXd(a), Eigen::MatrixXd(b), tol)

/// n poles strictly inside the disc of radius 0.95, in conjugate pairs (one real if n odd),
/// at least `separation` apart: clustered poles make any closed loop's eigenvalues
/// ill-conditioned, which tests the conditioning rather than the placement.
inline Poles random_stable_poles(std::mt19937& rng, int n, double separation = 0.15) {
  std::uniform_real_distribution<double> radius(0.05, 0.95), angle(0.1, 3.0), real(-0.9, 0.95);
  for (;;) {
    Poles p;
    while (static_cast<int>(p.size()) + 2 <= n) {
      const Pole z = std::polar(radius(rng), angle(rng));
      p.push_back(z);
      p.push_back(std::conj(z));
    }
    if (static_cast<int>(p.size()) < n) p.emplace_back(real(rng), 0.0);
    bool apart = true;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t j = i + 1; j < p.size(); ++j) apart = apart && std::abs(p[i] - p[j]) >= separation;
    }
    if (apart) return p;
  }
}

}  // namespace mpctune::test
