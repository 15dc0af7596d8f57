#include "centre.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

namespace mpctune::tuner_detail {

using Index = Eigen::Index;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A x, one row at a time, in index order.
Eigen::VectorXd times(const Eigen::MatrixXd& A, const Eigen::VectorXd& x) {
  Eigen::VectorXd out(A.rows());
  for (Index i = 0; i < A.rows(); ++i) {
    double sum = 0.0;
    for (Index k = 0; k < A.cols(); ++k) sum += A(i, k) * x(k);
    out(i) = sum;
  }
  return out;
}

/// A^T y, one column at a time, in index order.
Eigen::VectorXd transpose_times(const Eigen::MatrixXd& A, const Eigen::VectorXd& y) {
  Eigen::VectorXd out(A.cols());
  for (Index k = 0; k < A.cols(); ++k) {
    double sum = 0.0;
    for (Index i = 0; i < A.rows(); ++i) sum += A(i, k) * y(i);
    out(k) = sum;
  }
  return out;
}

/// A diag(w) A^T.
Eigen::MatrixXd weighted_gram(const Eigen::MatrixXd& A, const Eigen::VectorXd& w) {
  const Index m = A.rows();
  Eigen::MatrixXd S(m, m);
  for (Index i = 0; i < m; ++i) {
    for (Index j = 0; j <= i; ++j) {
      double sum = 0.0;
      for (Index k = 0; k < A.cols(); ++k) sum += A(i, k) * w(k) * A(j, k);
      S(i, j) = sum;
      S(j, i) = sum;
    }
  }
  return S;
}

/// Solves S x = rhs for a symmetric positive definite S (Cholesky); false when S is not
/// numerically positive definite.
bool cholesky_solve(Eigen::MatrixXd S, Eigen::VectorXd rhs, Eigen::VectorXd* x) {
  const Index m = S.rows();
  for (Index j = 0; j < m; ++j) {
    double d = S(j, j);
    for (Index k = 0; k < j; ++k) d -= S(j, k) * S(j, k);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double l = std::sqrt(d);
    S(j, j) = l;
    for (Index i = j + 1; i < m; ++i) {
      double v = S(i, j);
      for (Index k = 0; k < j; ++k) v -= S(i, k) * S(j, k);
      S(i, j) = v / l;
    }
  }
  for (Index i = 0; i < m; ++i) {  // L z = rhs
    double v = rhs(i);
    for (Index k = 0; k < i; ++k) v -= S(i, k) * rhs(k);
    rhs(i) = v / S(i, i);
  }
  for (Index i = m - 1; i >= 0; --i) {  // L^T x = z
    double v = rhs(i);
    for (Index k = i + 1; k < m; ++k) v -= S(k, i) * rhs(k);
    rhs(i) = v / S(i, i);
  }
  *x = rhs;
  return true;
}

/// min ||B x - rhs|| for a p x m matrix B of full column rank (p >= m), by Householder QR in
/// plain loops; false when B is numerically rank deficient.
bool least_squares(Eigen::MatrixXd B, Eigen::VectorXd rhs, Eigen::VectorXd* x) {
  const Index p = B.rows(), m = B.cols();
  double largest = 0.0;
  for (Index j = 0; j < m; ++j) {
    double norm = 0.0;  // the Householder vector v = B(j:, j) + sign * ||B(j:, j)|| e_1
    for (Index i = j; i < p; ++i) norm += B(i, j) * B(i, j);
    norm = std::sqrt(norm);
    largest = std::max(largest, norm);
    if (!(norm > 1e-14 * largest)) return false;
    const double alpha = B(j, j) > 0.0 ? -norm : norm;
    B(j, j) -= alpha;
    double vv = 0.0;
    for (Index i = j; i < p; ++i) vv += B(i, j) * B(i, j);
    for (Index k = j + 1; k <= m; ++k) {  // k == m: the right-hand side
      double dot = 0.0;
      for (Index i = j; i < p; ++i) dot += B(i, j) * (k < m ? B(i, k) : rhs(i));
      const double f = 2.0 * dot / vv;
      for (Index i = j; i < p; ++i) (k < m ? B(i, k) : rhs(i)) -= f * B(i, j);
    }
    B(j, j) = alpha;  // R's diagonal; R's upper part is in place above it
  }
  for (Index j = m - 1; j >= 0; --j) {
    double v = rhs(j);
    for (Index k = j + 1; k < m; ++k) v -= B(j, k) * rhs(k);
    rhs(j) = v / B(j, j);
  }
  *x = rhs.head(m);
  return true;
}

namespace {

/// max_j |(A q - b)_j| / (|b_j| + sum_k |A_jk q_k|): the primal residual relative to the size
/// of the terms that make up each row, so that it is 1e-16-small at an exact solution
/// whatever the scale of q.
double relative_primal(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& q) {
  double worst = 0.0;
  for (Index j = 0; j < A.rows(); ++j) {
    double sum = -b(j), size = std::abs(b(j));
    for (Index k = 0; k < A.cols(); ++k) {
      sum += A(j, k) * q(k);
      size += std::abs(A(j, k) * q(k));
    }
    worst = std::max(worst, size > 0.0 ? std::abs(sum) / size : 0.0);
  }
  return worst;
}

}  // namespace

double dual_residual(const Eigen::MatrixXd& J, const Eigen::VectorXd& q) {
  // The multiplier that best fits q_i (J^T y)_i = 1: least squares on B = Q J^T by Householder
  // QR (not the normal equations, which square B's condition number).
  Eigen::MatrixXd B(q.size(), J.rows());
  for (Index i = 0; i < q.size(); ++i) {
    for (Index j = 0; j < J.rows(); ++j) B(i, j) = q(i) * J(j, i);
  }
  Eigen::VectorXd y;
  if (!least_squares(B, Eigen::VectorXd::Ones(q.size()), &y)) return kInf;
  const Eigen::VectorXd Jty = transpose_times(J, y);
  double worst = 0.0;
  for (Index i = 0; i < q.size(); ++i) worst = std::max(worst, std::abs(q(i) * Jty(i) - 1.0));
  return worst;
}

bool CentreKkt::passed() const { return positive && primal <= kCentreKktTolerance && dual <= kCentreKktTolerance; }

CentreKkt centre_kkt(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& q) {
  CentreKkt k;
  k.positive = q.size() > 0;
  for (Index i = 0; i < q.size(); ++i) k.positive = k.positive && q(i) > 0.0 && std::isfinite(q(i));
  if (!k.positive) {
    k.primal = k.dual = kInf;
    return k;
  }
  k.primal = relative_primal(A, b, q);
  k.dual = dual_residual(A, q);
  return k;
}

CentreSolve newton_centre(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& q0,
                          int max_iterations) {
  CentreSolve s = newton_centre(
      [&A, &b](const Eigen::VectorXd& q, Eigen::VectorXd* F, Eigen::MatrixXd* J) {
        *F = times(A, q) - b;
        *J = A;
      },
      q0, max_iterations);
  if (s.kkt.positive) s.kkt.primal = relative_primal(A, b, s.q);  // row-relative, as centre_kkt
  return s;
}

CentreSolve newton_centre(const MatchingEquations& equations, const Eigen::VectorXd& q0, int max_iterations) {
  // Primal-dual Newton on the centre's optimality conditions
  //   F(q) = 0,  J(q)^T y - s = 0,  q_i s_i = 1,  q, s > 0
  // from q = q0, s = 1/q0, y = 0, with F linearized at each step (for F = A q - b this is
  // Newton's method itself; for a nonlinear F the curvature of F is left out of the step,
  // which changes how fast it converges, not where). Each step eliminates to
  // (J D J^T) dy = ..., D = diag(q/s), and goes at most 0.99 of the way to the boundary.
  const Index p = q0.size();
  CentreSolve s;
  s.q = q0;
  Eigen::VectorXd z = q0.cwiseInverse();  // the slack s = J^T y at the centre
  Eigen::VectorXd y;                      // the multiplier
  const double start_scale = q0.maxCoeff();
  Eigen::VectorXd F1;
  Eigen::MatrixXd A;  // J(q)
  for (s.iterations = 0; s.iterations < max_iterations;) {
    equations(s.q, &F1, &A);
    if (y.size() != A.rows()) y = Eigen::VectorXd::Zero(A.rows());
    if (!F1.allFinite() || !A.allFinite()) break;
    const Eigen::VectorXd F2 = transpose_times(A, y) - z;
    Eigen::VectorXd D(p), u(p);  // u = -S^-1 F3 - D F2
    double centrality = 0.0;
    for (Index i = 0; i < p; ++i) {
      const double F3 = s.q(i) * z(i) - 1.0;
      centrality = std::max(centrality, std::abs(F3));
      D(i) = s.q(i) / z(i);
      u(i) = -F3 / z(i) - D(i) * F2(i);
    }
    // A D A^T dy = F1 - A S^-1 F3 - A D F2 = F1 + A u.
    Eigen::VectorXd dy;
    if (!cholesky_solve(weighted_gram(A, D), F1 + times(A, u), &dy)) break;
    const Eigen::VectorXd Atdy = transpose_times(A, dy);
    Eigen::VectorXd dq(p), dz(p);
    double step = 1.0;
    for (Index i = 0; i < p; ++i) {
      dz(i) = Atdy(i) + F2(i);
      dq(i) = u(i) - D(i) * Atdy(i);
      if (dq(i) < 0.0) step = std::min(step, -0.99 * s.q(i) / dq(i));
      if (dz(i) < 0.0) step = std::min(step, -0.99 * z(i) / dz(i));
    }
    ++s.iterations;
    if (!std::isfinite(step) || !dy.allFinite()) break;
    double change = 0.0;
    for (Index i = 0; i < p; ++i) {
      change = std::max(change, std::abs(step * dq(i)) / s.q(i));
      s.q(i) += step * dq(i);
      z(i) += step * dz(i);
    }
    for (Index k = 0; k < y.size(); ++k) y(k) += step * dy(k);
    if (s.q.maxCoeff() > 1e15 * start_scale) {
      s.unbounded = true;
      break;
    }
    // Quadratic convergence ends at round-off: stop once q_i s_i = 1 holds to round-off and a
    // full step no longer moves q beyond the round-off of the step's linear solve.
    if (step == 1.0 && change <= 1e-10 && centrality <= 1e-14) break;
  }
  equations(s.q, &F1, &A);
  s.kkt.positive = s.q.minCoeff() > 0.0 && s.q.allFinite();
  s.kkt.primal = F1.allFinite() ? F1.lpNorm<Eigen::Infinity>() : kInf;
  s.kkt.dual = s.kkt.positive ? dual_residual(A, s.q) : kInf;
  return s;
}

namespace {

constexpr double kPivot = 1e-11;  // smallest pivot and reduced cost taken as nonzero

/// A simplex tableau [D A | I | D b] for A x = b, x >= 0, D = diag(sign b), the artificials
/// (columns p .. p+m-1) basic at the start.
struct Tableau {
  Eigen::MatrixXd T;
  std::vector<double> sign;
  std::vector<Index> basis;
  Index p = 0, m = 0;
  Index rhs() const { return p + m; }
};

Tableau start_tableau(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  Tableau t;
  t.m = A.rows();
  t.p = A.cols();
  t.T = Eigen::MatrixXd::Zero(t.m, t.p + t.m + 1);
  t.sign.resize(static_cast<std::size_t>(t.m));
  t.basis.resize(static_cast<std::size_t>(t.m));
  for (Index i = 0; i < t.m; ++i) {
    const double s = b(i) < 0.0 ? -1.0 : 1.0;
    t.sign[static_cast<std::size_t>(i)] = s;
    for (Index k = 0; k < t.p; ++k) t.T(i, k) = s * A(i, k);
    t.T(i, t.p + i) = 1.0;
    t.T(i, t.rhs()) = s * b(i);
    t.basis[static_cast<std::size_t>(i)] = t.p + i;
  }
  return t;
}

void pivot(Tableau& t, Index leave, Index enter) {
  const double pv = t.T(leave, enter);
  for (Index k = 0; k <= t.rhs(); ++k) t.T(leave, k) /= pv;
  for (Index i = 0; i < t.m; ++i) {
    if (i == leave || t.T(i, enter) == 0.0) continue;
    const double f = t.T(i, enter);
    for (Index k = 0; k <= t.rhs(); ++k) t.T(i, k) -= f * t.T(leave, k);
  }
  t.basis[static_cast<std::size_t>(leave)] = enter;
}

enum class Outcome { kOptimal, kUnbounded, kStalled };

/// Bland's rule: minimizes sum_j cost(j) x_j, the columns below `enterable` allowed to enter.
/// kUnbounded when a column with a negative reduced cost has no row to leave; kStalled when
/// max_pivots ran out first.
Outcome optimize(Tableau& t, const std::function<double(Index)>& cost, Index enterable, int max_pivots) {
  for (int n = 0; n < max_pivots; ++n) {
    // The first column with a negative reduced cost enters ...
    Index enter = -1;
    for (Index j = 0; j < enterable && enter < 0; ++j) {
      double reduced = cost(j);
      for (Index i = 0; i < t.m; ++i) reduced -= cost(t.basis[static_cast<std::size_t>(i)]) * t.T(i, j);
      if (reduced < -kPivot) enter = j;
    }
    if (enter < 0) return Outcome::kOptimal;
    // ... and of the rows with the least ratio, the one whose basic column comes first leaves.
    Index leave = -1;
    double best = kInf;
    for (Index i = 0; i < t.m; ++i) {
      if (t.T(i, enter) <= kPivot) continue;
      const double ratio = t.T(i, t.rhs()) / t.T(i, enter);
      if (leave < 0 || ratio < best ||
          (ratio == best && t.basis[static_cast<std::size_t>(i)] < t.basis[static_cast<std::size_t>(leave)])) {
        leave = i;
        best = ratio;
      }
    }
    if (leave < 0) return Outcome::kUnbounded;
    pivot(t, leave, enter);
  }
  return Outcome::kStalled;
}

/// Phase I: the artificials' sum minimized. Returns that sum and the basic solution's x.
double phase_one(Tableau& t, int max_pivots, Eigen::VectorXd* x) {
  const Index p = t.p;
  optimize(
      t, [p](Index j) { return j >= p ? 1.0 : 0.0; }, t.p + t.m, max_pivots);  // bounded below by 0
  *x = Eigen::VectorXd::Zero(t.p);
  double infeasibility = 0.0;
  for (Index i = 0; i < t.m; ++i) {
    const Index j = t.basis[static_cast<std::size_t>(i)];
    if (j < t.p)
      (*x)(j) = std::max(0.0, t.T(i, t.rhs()));
    else
      infeasibility += t.T(i, t.rhs());
  }
  return infeasibility;
}

}  // namespace

LpMinimum minimize(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& c, int max_pivots) {
  Tableau t = start_tableau(A, b);
  LpMinimum out;
  Eigen::VectorXd x;
  if (!(phase_one(t, max_pivots, &x) <= 1e-12 && relative_primal(A, b, x) <= kCentreKktTolerance)) return out;
  out.feasible = true;
  // Artificials still basic are at zero (to round-off): each leaves for the column of its row
  // with the largest entry, which keeps the other basic values as they are; a row with no such
  // column is redundant, and its artificial stays at zero.
  for (Index i = 0; i < t.m; ++i) {
    if (t.basis[static_cast<std::size_t>(i)] < t.p) continue;
    t.T(i, t.rhs()) = 0.0;
    Index best = -1;
    for (Index j = 0; j < t.p; ++j) {
      if (std::abs(t.T(i, j)) > kPivot && (best < 0 || std::abs(t.T(i, j)) > std::abs(t.T(i, best)))) best = j;
    }
    if (best >= 0) pivot(t, i, best);
  }
  // Phase II on the columns of A alone.
  const Index p = t.p;
  const Outcome o = optimize(
      t, [&c, p](Index j) { return j < p ? c(j) : 0.0; }, t.p, max_pivots);
  out.bounded = o != Outcome::kUnbounded;
  out.optimal = o == Outcome::kOptimal;
  out.x = Eigen::VectorXd::Zero(t.p);
  for (Index i = 0; i < t.m; ++i) {
    const Index j = t.basis[static_cast<std::size_t>(i)];
    if (j < t.p) out.x(j) = std::max(0.0, t.T(i, t.rhs()));
  }
  for (Index j = 0; j < t.p; ++j) out.value += c(j) * out.x(j);
  // The vertex as a solution of A x = b, checked like phase I's.
  out.optimal = out.optimal && relative_primal(A, b, out.x) <= kCentreKktTolerance;
  return out;
}

/// The phase-I multipliers of the tableau's final basis as the certificate y = -D pi, with pi
/// solving B^T pi = c_B (B: the basic columns of [D A, I], c_B: 1 on the artificials), by
/// Gaussian elimination with partial pivoting in long double. Empty when B is singular there.
std::vector<long double> extended_multipliers(const Eigen::MatrixXd& A, const Tableau& t) {
  const auto m = static_cast<std::size_t>(t.m);
  // Row r of B^T is basic column r: D A_j, or the unit vector of an artificial.
  std::vector<std::vector<long double>> M(m, std::vector<long double>(m + 1, 0.0L));
  for (std::size_t r = 0; r < m; ++r) {
    const Index j = t.basis[r];
    if (j < t.p) {
      for (std::size_t i = 0; i < m; ++i) {
        M[r][i] = static_cast<long double>(t.sign[i]) * static_cast<long double>(A(static_cast<Index>(i), j));
      }
    } else {
      M[r][static_cast<std::size_t>(j - t.p)] = 1.0L;
      M[r][m] = 1.0L;
    }
  }
  for (std::size_t c = 0; c < m; ++c) {
    std::size_t best = c;
    for (std::size_t r = c + 1; r < m; ++r) {
      if (std::fabs(M[r][c]) > std::fabs(M[best][c])) best = r;
    }
    if (M[best][c] == 0.0L) return {};
    std::swap(M[c], M[best]);
    for (std::size_t r = c + 1; r < m; ++r) {
      const long double f = M[r][c] / M[c][c];
      for (std::size_t k = c; k <= m; ++k) M[r][k] -= f * M[c][k];
    }
  }
  std::vector<long double> y(m);
  for (std::size_t c = m; c-- > 0;) {
    long double v = M[c][m];
    for (std::size_t k = c + 1; k < m; ++k) v -= M[c][k] * y[k];
    y[c] = v / M[c][c];
  }
  for (std::size_t i = 0; i < m; ++i) y[i] *= -static_cast<long double>(t.sign[i]);  // y = -D pi
  return y;
}

Feasibility find_feasible(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int max_pivots) {
  Tableau t = start_tableau(A, b);
  const Index m = t.m, p = t.p;
  Eigen::VectorXd x;
  const double infeasibility = phase_one(t, max_pivots, &x);
  Feasibility f;
  f.q = x;
  if (infeasibility <= 1e-12 && relative_primal(A, b, f.q) <= kCentreKktTolerance) {
    f.feasible = true;
    return f;
  }
  // The phase-I multipliers pi = c_B B^-1 give the certificate y = -D pi: A^T y >= 0 and
  // b^T y = -infeasibility < 0 at the optimum. They are solved from the final basis in long
  // double: on the basic columns A^T y is then zero to that rounding rather than to the
  // tableau's, which is what bounds eps below. A basis singular there gives no certificate.
  f.y = Eigen::VectorXd::Zero(m);
  const std::vector<long double> y = extended_multipliers(A, t);
  if (y.empty()) return f;  // weight_bound 0
  // A^T y and b^T y in long double, each with an allowance for its own rounding: the bound holds
  // for the exact values.
  const long double u = std::numeric_limits<long double>::epsilon() * static_cast<long double>(m + 1);
  long double eps = 0.0L, bty = 0.0L, b_size = 0.0L, y1 = 0.0L;
  for (Index j = 0; j < p; ++j) {
    long double aty = 0.0L, size = 0.0L;
    for (Index k = 0; k < m; ++k) {
      aty += static_cast<long double>(A(k, j)) * y[static_cast<std::size_t>(k)];
      size += std::fabs(static_cast<long double>(A(k, j)) * y[static_cast<std::size_t>(k)]);
    }
    if (!std::isfinite(aty)) return f;  // no certificate: weight_bound 0
    eps = std::max(eps, u * size - aty);
  }
  for (Index k = 0; k < m; ++k) {
    bty += static_cast<long double>(b(k)) * y[static_cast<std::size_t>(k)];
    b_size += std::fabs(static_cast<long double>(b(k)) * y[static_cast<std::size_t>(k)]);
    y1 += std::fabs(y[static_cast<std::size_t>(k)]);
    f.y(k) = static_cast<double>(y[static_cast<std::size_t>(k)]);
  }
  bty += u * b_size;  // at most this
  f.weight_bound = bty < 0.0L ? (eps > 0.0L ? static_cast<double>(-bty / eps) : kInf) : 0.0;
  // Robust too against the 1e-8 row-relative slack of a gain that counts as exact.
  f.certified = f.weight_bound >= kCertifiedWeightBound && -bty >= 1e-8L * y1;
  return f;
}

}  // namespace mpctune::tuner_detail
