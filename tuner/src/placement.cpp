// The closed loops that diagonal weights realize at N_c = 1, as one linear program
// (docs/theory.md §9, "Extra poles placed by the weights").
#include <algorithm>
#include <cmath>
#include <vector>

#include "centre.hpp"
#include "mpctune/core/mpc.hpp"
#include "mpctune/tuner/tuner.hpp"

namespace mpctune {
namespace {

using Index = Eigen::Index;

/// The coefficients of a degree-N polynomial by power (c[0] + c[1] z + ... + c[N] z^N) divided
/// by z^2 + d1 z + d0: the quotient's coefficients, then the remainder's (r0, r1). Linear in c.
void divide(const Eigen::VectorXd& c, double d1, double d0, Eigen::VectorXd* quotient, double* r0, double* r1) {
  const Index N = c.size() - 1, m = N - 2;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m + 1);
  for (Index j = m; j >= 0; --j) {
    double v = c(j + 2);
    if (j + 1 <= m) v -= d1 * g(j + 1);
    if (j + 2 <= m) v -= d0 * g(j + 2);
    g(j) = v;
  }
  *r1 = c(1) - d1 * g(0) - (m >= 1 ? d0 * g(1) : 0.0);
  *r0 = c(0) - d0 * g(0);
  *quotient = g;
}

}  // namespace

std::optional<PlacedLoop> gain_with_dominant_pair(const IncrementalModel& model, const std::array<Pole, 2>& pair,
                                                  double radius, double least, int prediction_horizon) {
  const Index N = model.size(), m = N - 2;
  if (m < 1 || !(radius > least) || !(least >= 0.0)) return std::nullopt;
  const Prediction pr = make_prediction(model, prediction_horizon, 1);
  // Faddeev-LeVerrier: det(zI - At) = z^N + a_1 z^(N-1) + ... + a_N and
  // adj(zI - At) = sum_k M_k z^(N-1-k), so det(zI - At + Bt K) = det(zI - At) + sum_k z^(N-1-k) K M_k Bt.
  std::vector<Eigen::VectorXd> MkB;                  // M_k Bt, k = 0 .. N-1
  Eigen::VectorXd a = Eigen::VectorXd::Zero(N + 1);  // by power
  a(N) = 1.0;
  {
    Eigen::MatrixXd M = Eigen::MatrixXd::Identity(N, N);
    for (Index k = 1; k <= N; ++k) {
      MkB.push_back(tuner_detail::times(M, model.Bt));
      Eigen::MatrixXd AM(N, N);
      for (Index i = 0; i < N; ++i) {
        for (Index j = 0; j < N; ++j) {
          double s = 0.0;
          for (Index l = 0; l < N; ++l) s += model.At(i, l) * M(l, j);
          AM(i, j) = s;
        }
      }
      double trace = 0.0;
      for (Index i = 0; i < N; ++i) trace += AM(i, i);
      const double ak = -trace / static_cast<double>(k);
      a(N - k) = ak;
      M = AM;
      for (Index i = 0; i < N; ++i) M(i, i) += ak;
    }
  }
  // The gain is K = sum_i w_i Sx_i / s_i with w_i = q_i s_i^2 / H the share of H = sum q_i s_i^2 + r
  // (s_i = Su_i): linear in w, and so is the characteristic polynomial.
  std::vector<Index> used;
  const double s_scale = pr.Su.cwiseAbs().maxCoeff();
  for (Index i = 0; i < pr.Su.rows(); ++i) {
    if (std::abs(pr.Su(i, 0)) > 1e-14 * s_scale) used.push_back(i);
  }
  const Index p = static_cast<Index>(used.size());
  if (p == 0) return std::nullopt;
  const double d1 = -(pair[0] + pair[1]).real(), d0 = (pair[0] * pair[1]).real();
  Eigen::VectorXd ga;
  double ra0 = 0.0, ra1 = 0.0;
  divide(a, d1, d0, &ga, &ra0, &ra1);
  Eigen::MatrixXd G(m + 1, p), R(2, p);  // per w_i: the quotient's and the remainder's coefficients
  for (Index c = 0; c < p; ++c) {
    const Index i = used[static_cast<std::size_t>(c)];
    Eigen::VectorXd w = Eigen::VectorXd::Zero(N + 1);
    for (Index k = 0; k < N; ++k) {
      double v = 0.0;
      for (Index l = 0; l < N; ++l) v += pr.Sx(i, l) * MkB[static_cast<std::size_t>(k)](l);
      w(N - 1 - k) = v / pr.Su(i, 0);
    }
    Eigen::VectorXd g;
    double r0 = 0.0, r1 = 0.0;
    divide(w, d1, d0, &g, &r0, &r1);
    G.col(c) = g;
    R(0, c) = r0;
    R(1, c) = r1;
  }
  // The other poles go into the disc whose diameter is [bottom, top] on the real axis, with a
  // share of the bound kept so that the computed eigenvalues stay inside. In zeta, where
  // z = centre + half zeta, the quotient is h(zeta) = g(centre + half zeta) / half^m, monic and
  // linear in g (h = S g), and its roots must lie in the unit disc. For one or two roots that is
  // linear in h, exactly: |h_0| <= 1; or the Schur-Cohn triangle 1 - h_0 >= 0, 1 + h_0 +- h_1 >= 0.
  // For more, sum_j |h_j| <= 1 is a sufficient condition (for |zeta| > 1, |zeta^m| then exceeds the
  // rest), linear with t_j >= |h_j|.
  const double top = radius * (1.0 - 1e-6), bottom = least * (1.0 + 1e-6);
  const double centre = (top + bottom) / 2, half = (top - bottom) / 2;
  // Integer powers by products (no pow: see the top of centre.hpp).
  const auto power = [](double x, Index e) {
    double v = 1.0;
    for (Index k = 0; k < e; ++k) v *= x;
    return v;
  };
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(m + 1, m + 1);
  for (Index k = 0; k <= m; ++k) {
    double binomial = 1.0;  // binom(k, j)
    for (Index j = 0; j <= k; ++j) {
      S(j, k) = binomial * power(centre, k - j) / power(half, m - j);
      binomial = binomial * static_cast<double>(k - j) / static_cast<double>(j + 1);
    }
  }
  // The affine functions of x = [w, r, t] that must be >= 0, as constant + row . x.
  const Index t_count = m <= 2 ? 0 : m, x_count = p + 1 + t_count;
  std::vector<std::pair<double, Eigen::RowVectorXd>> nonnegative;
  const auto h = [&](Index j, double sign) {  // sign h_j as (constant, row)
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(x_count);
    double constant = 0.0;
    for (Index k = 0; k <= m; ++k) {
      constant += sign * S(j, k) * ga(k);
      for (Index c = 0; c < p; ++c) row(c) += sign * S(j, k) * G(k, c);
    }
    return std::make_pair(constant, row);
  };
  const auto plus = [](std::pair<double, Eigen::RowVectorXd> x, const std::pair<double, Eigen::RowVectorXd>& y) {
    x.first += y.first;
    x.second += y.second;
    return x;
  };
  const auto one = std::make_pair(1.0, Eigen::RowVectorXd::Zero(x_count).eval());
  if (m == 1) {
    nonnegative = {plus(one, h(0, -1.0)), plus(one, h(0, 1.0))};
  } else if (m == 2) {
    nonnegative = {plus(one, h(0, -1.0)), plus(plus(one, h(0, 1.0)), h(1, 1.0)),
                   plus(plus(one, h(0, 1.0)), h(1, -1.0))};
  } else {
    auto budget = one;  // 1 - sum t_j
    for (Index j = 0; j < m; ++j) {
      auto t = std::make_pair(0.0, Eigen::RowVectorXd::Zero(x_count).eval());
      t.second(p + 1 + j) = 1.0;
      nonnegative.push_back(plus(t, h(j, -1.0)));
      nonnegative.push_back(plus(t, h(j, 1.0)));
      budget.second(p + 1 + j) = -1.0;
    }
    nonnegative.push_back(budget);
  }
  // Columns: x, then a slack per inequality. Rows: sum w + r = 1, the remainder = 0, and
  // constant + row . x - slack = 0.
  const Index ineq = static_cast<Index>(nonnegative.size()), rows = 3 + ineq, cols = x_count + ineq;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, cols);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(rows);
  A.row(0).head(p).setOnes();
  A(0, p) = 1.0;
  b(0) = 1.0;
  A.row(1).head(p) = R.row(0);
  b(1) = -ra0;
  A.row(2).head(p) = R.row(1);
  b(2) = -ra1;
  for (Index k = 0; k < ineq; ++k) {
    A.row(3 + k).head(x_count) = nonnegative[static_cast<std::size_t>(k)].second;
    A(3 + k, x_count + k) = -1.0;
    b(3 + k) = -nonnegative[static_cast<std::size_t>(k)].first;
  }
  // The least aggressive of these loops by their first move: u_0 = Ky (w - y_0), and Ky is linear
  // in w. The simplex finds the least Ky; the loop taken is the analytic centre of those within
  // 1e-3 of it, so that every weight and slack is strictly inside, the gain an interior point of
  // what the weights reach, and the tuner's own centre for it exists.
  Eigen::VectorXd ky = Eigen::VectorXd::Zero(cols);
  for (Index c = 0; c < p; ++c) {
    const Index i = used[static_cast<std::size_t>(c)];
    ky(c) = pr.Sx(i, N - 1) / pr.Su(i, 0);
  }
  const int pivots = 50 * static_cast<int>(A.cols());
  const tuner_detail::LpMinimum least_ky = tuner_detail::minimize(A, b, ky, pivots);
  if (!least_ky.optimal) return std::nullopt;
  Eigen::MatrixXd A2 = Eigen::MatrixXd::Zero(rows + 1, cols + 1);
  A2.topLeftCorner(rows, cols) = A;
  A2.row(rows).head(cols) = ky.transpose();
  A2(rows, cols) = 1.0;
  Eigen::VectorXd b2(rows + 1);
  b2.head(rows) = b;
  // Within 1e-3 of the least, relative to the size of Ky (no band when the least is 0).
  double ky_size = 0.0;
  for (Index c = 0; c < p; ++c) ky_size = std::max(ky_size, std::abs(ky(c)));
  b2(rows) = least_ky.value + 1e-3 * std::max(std::abs(least_ky.value), 1e-6 * ky_size);
  // The point needs to be feasible and strictly inside, not certified as the centre: at long
  // horizons the centre's dual residual stalls near 1e-9 (N_p = 200 on the two-inertia drive).
  const tuner_detail::CentreSolve s = tuner_detail::newton_centre(A2, b2, Eigen::VectorXd::Ones(A2.cols()), 200);
  if (s.unbounded || !s.kkt.positive || !(s.kkt.primal <= tuner_detail::kCentreKktTolerance)) return std::nullopt;
  Eigen::RowVectorXd K = Eigen::RowVectorXd::Zero(N);
  for (Index c = 0; c < p; ++c) {
    const Index i = used[static_cast<std::size_t>(c)];
    const double share = s.q(c) / pr.Su(i, 0);
    for (Index l = 0; l < N; ++l) K(l) += share * pr.Sx(i, l);
  }
  // The loop as computed: the pair where asked, the rest within the bound.
  Poles poles = closed_loop_poles(model, K);
  for (const Pole& want : pair) {
    const auto near = std::min_element(poles.begin(), poles.end(), [&want](const Pole& x, const Pole& y) {
      return std::abs(x - want) < std::abs(y - want);
    });
    if (std::abs(*near - want) > 1e-6 * std::max(1.0, std::abs(want))) return std::nullopt;
    poles.erase(near);
  }
  for (const Pole& z : poles) {
    if (!(std::abs(z - (radius + least) / 2) <= (radius - least) / 2)) return std::nullopt;  // in the disc
  }
  return PlacedLoop{K, poles};
}

}  // namespace mpctune
