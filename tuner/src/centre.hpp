// Private to mpctune_tuner: the analytic centre of the exact matches at N_c = 1 and the
// linear-programming facts around it, computed by mpctune itself (docs/theory.md §9).
//
// Everything here is plain loops over Eigen storage: no BLAS, no Eigen product kernels (whose
// blocking follows the CPU's cache sizes), a fixed order of operations. The same inputs give
// the same bits on every machine, whatever BLAS, CPU or thread count the process has.
#pragma once

#include <functional>

#include <Eigen/Dense>

#include "mpctune/tuner/tuner.hpp"  // kCertifiedWeightBound

namespace mpctune::tuner_detail {

// Fixed-order linear algebra (the loops run in index order).
Eigen::VectorXd times(const Eigen::MatrixXd& A, const Eigen::VectorXd& x);            ///< A x
Eigen::VectorXd transpose_times(const Eigen::MatrixXd& A, const Eigen::VectorXd& y);  ///< A^T y
Eigen::MatrixXd weighted_gram(const Eigen::MatrixXd& A, const Eigen::VectorXd& w);    ///< A diag(w) A^T
/// Solves S x = rhs for a symmetric positive definite S by Cholesky; false when S is not
/// numerically positive definite.
bool cholesky_solve(Eigen::MatrixXd S, Eigen::VectorXd rhs, Eigen::VectorXd* x);

/// The project's own check of the first-order (KKT) conditions of
///   max sum_i log q_i  s.t.  A q = b,  q > 0,
/// which are: A q = b, q > 0, and 1/q_i = (A^T y)_i for some multiplier y.
struct CentreKkt {
  double primal = 0.0;  ///< max_j |(A q - b)_j| (the rows of A and b are scaled to unit size)
  double dual = 0.0;    ///< max_i |q_i (A^T y)_i - 1|, y the least-squares multiplier
  bool positive = false;
  /// Both residuals at or below kCentreKktTolerance and every q_i > 0.
  bool passed() const;
};

/// The KKT residuals that certify a centre (both are relative: see CentreKkt).
inline constexpr double kCentreKktTolerance = 1e-10;

struct CentreSolve {
  bool unbounded = false;  ///< the weights grew without bound: no centre exists
  Eigen::VectorXd q;       ///< the last iterate (size of the columns of A), > 0
  CentreKkt kkt;           ///< checked on q after the iteration: what decides whether it is the centre
  int iterations = 0;
};

/// The matching equations F(q) = 0 and their Jacobian J (m x p) at q.
using MatchingEquations = std::function<void(const Eigen::VectorXd& q, Eigen::VectorXd* F, Eigen::MatrixXd* J)>;

/// The same iteration for nonlinear equations (N_c > 1): a point where the KKT conditions hold
/// (a local centre). kkt.primal is then max |F|, unscaled.
CentreSolve newton_centre(const MatchingEquations& equations, const Eigen::VectorXd& q0, int max_iterations);

/// max_i |q_i (J^T y)_i - 1| for the best multiplier y (least squares).
double dual_residual(const Eigen::MatrixXd& J, const Eigen::VectorXd& q);

/// The analytic centre of {q > 0 : A q = b} by a primal-dual Newton method from q0 > 0 (which
/// need not satisfy A q = b). A is m x p with m <= p. Each step solves an m x m system
/// A D A^T by Cholesky: O(p m^2) per step.
CentreSolve newton_centre(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& q0,
                          int max_iterations);

/// min ||B x - rhs|| for a p x m matrix B of full column rank (p >= m), by Householder QR;
/// false when B is numerically rank deficient.
bool least_squares(Eigen::MatrixXd B, Eigen::VectorXd rhs, Eigen::VectorXd* x);

/// The KKT residuals of q for the centre problem (the multiplier is solved for).
CentreKkt centre_kkt(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& q);

/// A point of {q >= 0 : A q = b}, or a proof that there is none, by the simplex method
/// (phase I, Bland's rule) in plain loops.
struct Feasibility {
  bool feasible = false;
  Eigen::VectorXd q;  ///< feasible: a basic solution (at most m entries nonzero)
  /// Infeasible: a Farkas certificate y with b^T y < 0 and A^T y >= -eps (componentwise),
  /// checked after the solve (y solved again from the final basis, A^T y and b^T y evaluated,
  /// in long double with an allowance for that rounding). Then every q >= 0 with A q = b has
  /// sum q >= -b^T y / eps: `weight_bound` (infinite when A^T y >= 0 holds with the allowance).
  /// The bound is that of the long-double y; `y` holds it rounded to double, for reading only.
  Eigen::VectorXd y;
  double weight_bound = 0.0;
  /// Infeasible, and the certificate rules out every match with sum q < kCertifiedWeightBound.
  bool certified = false;
};
Feasibility find_feasible(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int max_pivots);

/// min c^T x over {x >= 0 : A x = b} by the same simplex (phase I, then phase II, Bland's rule).
struct LpMinimum {
  bool feasible = false;
  bool bounded = true;   ///< false: c^T x falls without bound (x is then the last vertex)
  bool optimal = false;  ///< x is an optimal vertex, and solves A x = b to kCentreKktTolerance
  Eigen::VectorXd x;     ///< feasible: the last vertex (optimal when `optimal`)
  double value = 0.0;    ///< c^T x
};
LpMinimum minimize(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& c, int max_pivots);

}  // namespace mpctune::tuner_detail
