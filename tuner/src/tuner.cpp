#include "mpctune/tuner/tuner.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>

#include "backend.hpp"
#include "centre.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"

namespace mpctune {
namespace {

using tuner_detail::Outcome;
using tuner_detail::Problem;
using tuner_detail::Settings;
using tuner_detail::Solution;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The columns `which` of X, in that order.
Eigen::MatrixXd gather_columns(const Eigen::MatrixXd& X, const std::vector<int>& which) {
  Eigen::MatrixXd out(X.rows(), static_cast<Eigen::Index>(which.size()));
  for (std::size_t k = 0; k < which.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = X.col(which[k]);
  return out;
}

/// The matching equations F(q) = 0 over the Q diagonal, R = r I fixed (the gain is
/// homogeneous of degree 0 in (Q, R), so one scale is free; we fix all of R):
/// Nc = 1: F(q) = D (M q - r K), linear (D scales each row to unit size);
/// Nc > 1: F(q) = Kx(Q, r I) - K, nonlinear.
class MatchingMap {
 public:
  MatchingMap(const Design& d, int np, int nc, double r)
      : prediction_(make_prediction(d.model, np, nc)), K_(d.ackermann.K), r_(r) {
    if (nc == 1) {
      const Eigen::VectorXd s = prediction_.Su.col(0);
      M_.resize(K_.size(), np);
      for (int i = 0; i < np; ++i) {
        M_.col(i) = s(i) * (prediction_.Sx.row(i) - s(i) * K_).transpose();
      }
      b_ = r * K_.transpose();
      for (Eigen::Index j = 0; j < M_.rows(); ++j) {
        const double scale = std::max({M_.row(j).cwiseAbs().maxCoeff(), std::abs(b_(j)), 1e-300});
        M_.row(j) /= scale;
        b_(j) /= scale;
      }
    }
  }

  int size() const { return prediction_.prediction_horizon(); }
  int nc() const { return prediction_.control_horizon(); }
  int equations() const { return static_cast<int>(K_.size()); }
  bool linear() const { return nc() == 1; }
  Eigen::VectorXd r() const { return Eigen::VectorXd::Constant(nc(), r_); }

  void evaluate(const Eigen::VectorXd& q, Eigen::VectorXd* F, Eigen::MatrixXd* J) const {
    if (linear()) {
      if (F) *F = M_ * q - b_;
      if (J) *J = M_;
      return;
    }
    const Eigen::MatrixXd SuTQ = prediction_.Su.transpose() * q.asDiagonal();
    Eigen::MatrixXd H = SuTQ * prediction_.Su;
    H.diagonal().array() += r_;
    const Eigen::LLT<Eigen::MatrixXd> llt(H);
    const Eigen::MatrixXd X = llt.solve(SuTQ * prediction_.Sx);  // Nc x (n+1); row 0 is Kx
    if (F) *F = X.row(0).transpose() - K_.transpose();
    if (!J) return;
    // With h = H^-1 e_1 (H is symmetric): dKx/dq_i = (h . u_i) (Sx_i - u_i^T X), u_i = Su_i^T.
    const Eigen::VectorXd h = llt.solve(Eigen::VectorXd::Unit(nc(), 0));
    J->resize(equations(), size());
    for (int i = 0; i < size(); ++i) {
      const Eigen::VectorXd u = prediction_.Su.row(i).transpose();
      J->col(i) = h.dot(u) * (prediction_.Sx.row(i) - u.transpose() * X).transpose();
    }
  }

  /// Linear maps only: the scaled matching equations M q = b.
  const Eigen::MatrixXd& M() const { return M_; }
  const Eigen::VectorXd& b() const { return b_; }
  /// The columns `free` of M.
  Eigen::MatrixXd columns(const std::vector<int>& free) const { return gather_columns(M_, free); }
  /// The entries `free` of w, and back (zeros elsewhere).
  static Eigen::VectorXd restrict(const Eigen::VectorXd& w, const std::vector<int>& free) {
    Eigen::VectorXd x(static_cast<Eigen::Index>(free.size()));
    for (std::size_t k = 0; k < free.size(); ++k) x(static_cast<Eigen::Index>(k)) = w(free[k]);
    return x;
  }
  Eigen::VectorXd expand(const Eigen::VectorXd& x, const std::vector<int>& free) const {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(size());
    for (std::size_t k = 0; k < free.size(); ++k) w(free[k]) = x(static_cast<Eigen::Index>(k));
    return w;
  }
  std::vector<int> all_entries() const {
    std::vector<int> all(static_cast<std::size_t>(size()));
    for (int i = 0; i < size(); ++i) all[static_cast<std::size_t>(i)] = i;
    return all;
  }

  /// Linear maps only: the least-squares solution of M_P q_P = b over the entries P (others
  /// zero), the one point of a face with no more entries than equations; nullopt when M_P is
  /// rank deficient.
  std::optional<Eigen::VectorXd> solve_on(const std::vector<int>& free) const {
    Eigen::VectorXd qP;
    if (!tuner_detail::least_squares(columns(free), b_, &qP)) return std::nullopt;
    return expand(qP, free);
  }

  /// Linear maps only. True when every q >= 0 with M q = b has q_j = 0 for all j in `drop`,
  /// proved by a Farkas certificate y: y^T M_j = 0 for j in `keep`, y^T b = 0 and y^T M_j > 0
  /// for j in `drop` (then 0 = y^T b = sum_j (y^T M_j) q_j forces those q_j to zero).
  bool zero_in_every_match(const std::vector<int>& keep, const std::vector<int>& drop) const {
    const auto m = M_.rows();
    Eigen::MatrixXd A(static_cast<Eigen::Index>(keep.size()) + 1, m);
    for (std::size_t k = 0; k < keep.size(); ++k) A.row(static_cast<Eigen::Index>(k)) = M_.col(keep[k]).transpose();
    A.row(A.rows() - 1) = b_.transpose();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
    const Eigen::VectorXd& sv = svd.singularValues();
    Eigen::Index rank = 0;
    while (rank < sv.size() && sv(rank) > 1e-10 * std::max(1.0, sv(0))) ++rank;
    if (rank >= m) return false;
    const Eigen::MatrixXd null = svd.matrixV().rightCols(m - rank);
    const Eigen::MatrixXd MZ = columns(drop);
    std::vector<Eigen::VectorXd> candidates;
    for (Eigen::Index k = 0; k < null.cols(); ++k) {
      candidates.push_back(null.col(k));
      candidates.push_back(-null.col(k));
    }
    const Eigen::MatrixXd G = MZ.transpose() * null;  // y = null c with G c = 1, least squares
    candidates.push_back(null * G.colPivHouseholderQr().solve(Eigen::VectorXd::Ones(G.rows())));
    for (const Eigen::VectorXd& y : candidates) {
      const Eigen::VectorXd v = MZ.transpose() * y;
      if (v.minCoeff() > 1e-9 * std::max(1e-300, v.cwiseAbs().maxCoeff())) return true;
    }
    return false;
  }

  /// A positive starting point that keeps the gain modest: q_i = r / (Np s_i^2).
  Eigen::VectorXd start() const {
    Eigen::VectorXd q(size());
    for (int i = 0; i < size(); ++i) {
      const double s = prediction_.Su(i, 0);
      q(i) = s != 0.0 ? r_ / (size() * s * s) : r_;
    }
    return q;
  }

 private:
  Prediction prediction_;
  Eigen::RowVectorXd K_;
  double r_;
  Eigen::MatrixXd M_;
  Eigen::VectorXd b_;
};

Solution run(const Problem& p, const TunerOptions& o) {
  Settings s;
  s.max_iterations = o.max_iterations;
  return o.backend == TunerBackend::kIpopt ? tuner_detail::solve_ipopt(p, s) : tuner_detail::solve_nlopt(p, s);
}

/// Least squares 1/2 ||F(w)||^2 s.t. w >= 0 (bounds only).
Problem least_squares_problem(const MatchingMap& map, const Eigen::VectorXd& w0) {
  Problem p;
  p.x0 = w0;
  p.lower = Eigen::VectorXd::Zero(map.size());
  p.upper = Eigen::VectorXd::Constant(map.size(), kInf);
  p.objective = [&map](const Eigen::VectorXd& w, Eigen::VectorXd* g) {
    Eigen::VectorXd F;
    Eigen::MatrixXd J;
    map.evaluate(w, &F, g ? &J : nullptr);
    if (g) *g = J.transpose() * F;
    return 0.5 * F.squaredNorm();
  };
  p.constraints = [](const Eigen::VectorXd&, Eigen::VectorXd* c, Eigen::MatrixXd* jac) {
    c->resize(0);
    if (jac) jac->resize(0, 0);
  };
  return p;
}

/// The paper's relaxation (eq. 17): min sum alpha s.t. -alpha <= F(w) <= alpha, w >= 0.
Problem residual_problem(const MatchingMap& map, const Eigen::VectorXd& w0) {
  const int nw = map.size(), m = map.equations();
  Problem p;
  Eigen::VectorXd F0;
  map.evaluate(w0, &F0, nullptr);
  p.x0.resize(nw + m);
  p.x0 << w0, F0.cwiseAbs();
  p.lower = Eigen::VectorXd::Zero(nw + m);
  p.upper = Eigen::VectorXd::Constant(nw + m, kInf);
  p.inequalities = 2 * m;
  p.objective = [nw, m](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g) {
      g->setZero(nw + m);
      g->tail(m).setOnes();
    }
    return x.tail(m).sum();
  };
  p.constraints = [&map, nw, m](const Eigen::VectorXd& x, Eigen::VectorXd* c, Eigen::MatrixXd* jac) {
    Eigen::VectorXd F;
    Eigen::MatrixXd J;
    map.evaluate(x.head(nw), &F, jac ? &J : nullptr);
    c->resize(Eigen::Index{2} * m);
    c->head(m) = F - x.tail(m);
    c->tail(m) = -F - x.tail(m);
    if (jac) {
      jac->resize(Eigen::Index{2} * m, nw + m);
      jac->topLeftCorner(m, nw) = J;
      jac->bottomLeftCorner(m, nw) = -J;
      jac->topRightCorner(m, m) = -Eigen::MatrixXd::Identity(m, m);
      jac->bottomRightCorner(m, m) = -Eigen::MatrixXd::Identity(m, m);
    }
  };
  if (map.linear()) {
    p.objective_hessian = [nw, m](const Eigen::VectorXd&) { return Eigen::MatrixXd::Zero(nw + m, nw + m).eval(); };
  }
  return p;
}

/// The analytic centre: max sum log w_i over the free entries s.t. F(w) = 0, the other
/// entries fixed at zero.
Problem balanced_problem(const MatchingMap& map, const std::vector<int>& free, const Eigen::VectorXd& w0) {
  const int nf = static_cast<int>(free.size());
  const double floor = 1e-12 * std::max(1.0, w0.cwiseAbs().maxCoeff());
  Problem p;
  p.x0.resize(nf);
  for (int k = 0; k < nf; ++k) p.x0(k) = std::max(w0(free[static_cast<std::size_t>(k)]), 1e3 * floor);
  p.lower = Eigen::VectorXd::Constant(nf, floor);
  p.upper = Eigen::VectorXd::Constant(nf, kInf);
  p.equalities = map.equations();
  p.objective = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g) *g = -x.cwiseInverse();
    return -x.array().log().sum();
  };
  p.constraints = [&map, free](const Eigen::VectorXd& x, Eigen::VectorXd* c, Eigen::MatrixXd* jac) {
    Eigen::MatrixXd J;
    map.evaluate(map.expand(x, free), c, jac ? &J : nullptr);
    if (jac) *jac = gather_columns(J, free);
  };
  if (map.linear()) {
    p.objective_hessian = [](const Eigen::VectorXd& x) {
      return Eigen::MatrixXd(x.array().square().inverse().matrix().asDiagonal());
    };
  }
  return p;
}

TunerStatus failure_status(Outcome outcome) {
  switch (outcome) {
    case Outcome::kIterationLimit:
      return TunerStatus::kIterationLimit;
    case Outcome::kNumerical:
      return TunerStatus::kNumericalFailure;
    case Outcome::kConverged:
    case Outcome::kInfeasible:
      return TunerStatus::kUnreachable;
    case Outcome::kFailed:
      break;
  }
  return TunerStatus::kSolverFailure;
}

/// The relaxation each backend solves: the paper's LP (eq. 17) on Ipopt; on NLopt, whose
/// SLSQP stalls on that LP, the least-squares form. Both are zero exactly at the exact matches.
Problem relaxation_problem(const MatchingMap& map, TunerBackend backend) {
  return backend == TunerBackend::kIpopt ? residual_problem(map, map.start()) : least_squares_problem(map, map.start());
}

/// Rounds to 8 significant digits: solver points that differ in their last bits (another BLAS,
/// CPU or thread count) become the same number before the deterministic steps that follow.
/// Decimal conversion is correctly rounded, so this is the same everywhere (unlike pow/log10,
/// whose glibc variants are chosen by the CPU).
double round_to_8_digits(double v) {
  if (v == 0.0 || !std::isfinite(v)) return v;
  std::array<char, 40> text{};
  const auto end = std::to_chars(text.data(), text.data() + text.size(), v, std::chars_format::scientific, 7).ptr;
  double out = v;
  std::from_chars(text.data(), end, out);
  return out;
}

/// The indices 0..n-1 whose entry of `q` is below kWeightFloor times the largest, and the rest.
void split_at_floor(const Eigen::VectorXd& q, const std::vector<int>& free, std::vector<int>* keep,
                    std::vector<int>* small) {
  double top = 0.0;
  for (int i : free) top = std::max(top, q(i));
  for (int i : free) (q(i) < kWeightFloor * top ? small : keep)->push_back(i);
}

/// The analytic centre by mpctune's own Newton method (centre.hpp), face by face. Entries of
/// a point that passed the KKT check but lie below the floor are dropped and the centre is
/// solved again over the others: proven zero in every exact match by a Farkas certificate
/// (forced_zero, N_c = 1 only) or not (floor_zero). At N_c = 1, entries that a
/// non-converging iteration presses towards zero are dropped only with that certificate.
/// At N_c > 1 the point is a local centre, and kkt.primal is relative to max(1, ||K||_inf).
struct Centre {
  Eigen::VectorXd q;
  bool certified = false;
  tuner_detail::CentreKkt kkt;
  std::vector<int> forced_zero, floor_zero;
  int iterations = 0;
  std::string reason;  ///< when not certified
};

Centre newton_centre_on_faces(const MatchingMap& map, double gain_scale, int max_iterations) {
  Centre c;
  std::vector<int> free = map.all_entries();
  c.q = Eigen::VectorXd::Zero(map.size());
  const Eigen::VectorXd start = map.start();
  // Each round drops at least one entry, so this ends within Np rounds.
  while (!free.empty()) {
    if (map.linear() && static_cast<int>(free.size()) <= map.equations()) {
      // A face with no more free entries than equations holds one point at most; the
      // multiplier condition says nothing there: only A q = b, q > 0 count.
      const std::optional<Eigen::VectorXd> point = map.solve_on(free);
      if (point) {
        c.q = *point;
        c.kkt = tuner_detail::centre_kkt(map.columns(free), map.b(), map.restrict(c.q, free));
        c.kkt.dual = 0.0;
      }
      c.certified = point && c.kkt.passed();
      if (!c.certified) c.reason = "the face left by the forced zeros holds no exact match";
      break;
    }
    const int budget = max_iterations - c.iterations;
    tuner_detail::CentreSolve s;
    if (map.linear()) {
      s = tuner_detail::newton_centre(map.columns(free), map.b(), map.restrict(start, free), budget);
    } else {
      const auto equations = [&map, &free](const Eigen::VectorXd& x, Eigen::VectorXd* F, Eigen::MatrixXd* J) {
        Eigen::MatrixXd all;
        map.evaluate(map.expand(x, free), F, &all);
        *J = gather_columns(all, free);
      };
      s = tuner_detail::newton_centre(equations, map.restrict(start, free), budget);
      s.kkt.primal /= gain_scale;
    }
    c.iterations += s.iterations;
    c.q = map.expand(s.q, free);
    c.kkt = s.kkt;
    if (s.kkt.passed()) {
      std::vector<int> keep, small;
      split_at_floor(c.q, free, &keep, &small);
      if (small.empty()) {
        c.certified = true;
        break;
      }
      const bool proven = map.linear() && map.zero_in_every_match(keep, small);
      std::vector<int>& zeros = proven ? c.forced_zero : c.floor_zero;
      zeros.insert(zeros.end(), small.begin(), small.end());
      free = keep;
      continue;
    }
    if (s.unbounded) {
      c.reason =
          "the exact matches are unbounded (K is a convex combination of the v_i), so no "
          "centre exists";
      break;
    }
    if (c.iterations >= max_iterations) {
      c.reason = "Newton's method reached tuner.max_iterations";
      break;
    }
    // Entries the iteration pushes towards zero are candidates (the barrier approaches a face
    // slowly, so the cut is generous); they are dropped only with a Farkas certificate, which
    // needs the linear (N_c = 1) problem.
    const double top = c.q.maxCoeff();
    bool dropped = false;
    for (const double cut : {1e-3, 1e-5, 1e-7}) {
      if (!map.linear()) break;
      std::vector<int> keep, drop;
      for (int i : free) (c.q(i) > cut * top ? keep : drop).push_back(i);
      if (drop.empty() || keep.empty() || !map.zero_in_every_match(keep, drop)) continue;
      c.forced_zero.insert(c.forced_zero.end(), drop.begin(), drop.end());
      free = keep;
      dropped = true;
      break;
    }
    if (!dropped) {
      c.reason = "Newton's method did not converge (KKT residuals " + readable(s.kkt.primal) + ", " +
                 readable(s.kkt.dual) + ")";
      break;
    }
  }
  std::sort(c.forced_zero.begin(), c.forced_zero.end());
  std::sort(c.floor_zero.begin(), c.floor_zero.end());
  return c;
}

/// Makes a solver's exact match reproducible: rounded to 8 digits, entries below the floor set
/// to zero, then moved back onto the exact matches by minimum-norm Gauss-Newton steps over the
/// remaining entries (one step when N_c = 1), all in fixed-order arithmetic. Returns the
/// settled weights when they are still an exact match, otherwise nullopt.
std::optional<Eigen::VectorXd> settle(const MatchingMap& map, const Eigen::VectorXd& q_solver,
                                      const std::function<bool(const Eigen::VectorXd&)>& exact,
                                      std::vector<int>* floor_zero) {
  const std::vector<int> all = map.all_entries();
  std::vector<int> keep, small;
  Eigen::VectorXd q = q_solver.cwiseMax(0.0).unaryExpr(&round_to_8_digits);
  split_at_floor(q, all, &keep, &small);
  for (int i : small) q(i) = 0.0;
  if (keep.empty()) return std::nullopt;
  for (int step = 0; step < 8; ++step) {
    Eigen::VectorXd F;
    Eigen::MatrixXd J;
    map.evaluate(q, &F, &J);
    const Eigen::MatrixXd JK = gather_columns(J, keep);
    Eigen::VectorXd z;
    if (!tuner_detail::cholesky_solve(tuner_detail::weighted_gram(JK, Eigen::VectorXd::Ones(JK.cols())), F, &z)) break;
    const Eigen::VectorXd dq = tuner_detail::transpose_times(JK, z);
    for (std::size_t k = 0; k < keep.size(); ++k) q(keep[k]) -= dq(static_cast<Eigen::Index>(k));
    if (map.linear() || dq.lpNorm<Eigen::Infinity>() <= 1e-15 * q.maxCoeff()) break;
  }
  // The projection must not have pushed a kept entry below the floor (or below zero).
  const double top = q.maxCoeff();
  for (int i : keep) {
    if (!(q(i) >= kWeightFloor * top)) return std::nullopt;
  }
  if (!exact(q)) return std::nullopt;
  *floor_zero = small;
  return q;
}

/// One attempt at Np. N_c = 1: reachability by mpctune's simplex (a certificate when the gain
/// is out of reach), then, for `balanced`, the centre by its Newton method; the backend is
/// asked only where these give no answer, and for the paper's relaxation (`residual`) and
/// N_c > 1. `nearest`: when unreachable, also find the nearest match (for the report).
TunerResult solve_at(const Design& d, int np, int nc, const TunerOptions& o, bool nearest) {
  // K depends on Q and R only through their ratio, so the solvers always see r = 1 and the
  // weights are scaled by r afterwards: a tuner.r of 1e-150 or 1e150 is as easy as 1.
  const MatchingMap map(d, np, nc, 1.0);
  TunerResult t;
  t.backend = to_string(o.backend);
  t.objective_balanced = o.objective == TunerObjective::kBalanced;
  auto account = [&t](const Solution& s) {
    t.iterations += s.iterations;
    ++t.solves;
    t.solver_status = s.status;
  };
  auto forward = [&](const Eigen::VectorXd& q) { return check_mpc(d, np, nc, o.r * q.cwiseMax(0.0), o.r * map.r()); };
  auto exact = [&](const Eigen::VectorXd& q) { return forward(q).exact(); };
  bool try_newton = t.objective_balanced;
  tuner_detail::Feasibility f;
  if (map.linear()) {
    f = tuner_detail::find_feasible(map.M(), map.b(), 50 * map.size());
    if (!f.feasible && f.certified) {
      t.status = TunerStatus::kUnreachable;
      t.unreachable_weight_bound = f.weight_bound;
      t.method = "simplex";
      if (nearest) {
        const Solution relaxed = run(relaxation_problem(map, o.backend), o);
        account(relaxed);
        t.check = forward(relaxed.x.head(map.size()));
      }
      return t;
    }
    if (!f.feasible) try_newton = false;
  }
  if (try_newton) {
    const Centre c = newton_centre_on_faces(map, std::max(1.0, d.ackermann.K.lpNorm<Eigen::Infinity>()),
                                            std::min(o.max_iterations, 500));
    t.newton_iterations = c.iterations;
    t.forced_zero = c.forced_zero;
    t.floor_zero = c.floor_zero;
    const bool centre_exact = exact(c.q);
    if (c.certified && centre_exact) {
      t.status = TunerStatus::kExact;
      t.method = "newton";
      t.centred = map.linear();
      t.local_centre = !map.linear();
      t.kkt_primal = c.kkt.primal;
      t.kkt_dual = c.kkt.dual;
      t.check = forward(c.q);
      return t;
    }
    t.not_centred_reason = c.certified ? "the centre's gain missed the forward check" : c.reason;
    if (map.linear() && c.iterations < o.max_iterations && (centre_exact || exact(f.q))) {
      // An exact match all the same, found by mpctune's own code (so reproducible): the last
      // Newton iterate if it is exact, else the simplex's basic solution.
      t.status = TunerStatus::kExact;
      t.method = centre_exact ? "newton" : "simplex";
      t.check = forward(centre_exact ? c.q : f.q);
      if (!centre_exact) t.forced_zero.clear(), t.floor_zero.clear();
      return t;
    }
    t.forced_zero.clear();
    t.floor_zero.clear();
  }
  // The backend: the paper's relaxation, or N_c > 1 (the centre problem on the backend first).
  t.method = t.backend;
  if (t.objective_balanced && !map.linear()) {
    const Solution s = run(balanced_problem(map, map.all_entries(), map.start()), o);
    account(s);
    if (auto q = settle(map, s.x, exact, &t.floor_zero)) {
      t.status = TunerStatus::kExact;
      t.check = forward(*q);
      t.not_centred_reason =
          "at N_c > 1 the problem is not convex: the weights are a local "
          "centre found by " +
          t.backend + ", rounded and projected back onto the exact matches";
      return t;
    }
  }
  const Solution relaxed = run(relaxation_problem(map, o.backend), o);
  account(relaxed);
  t.check = forward(relaxed.x.head(map.size()));
  if (auto q = settle(map, relaxed.x.head(map.size()), exact, &t.floor_zero)) {
    t.status = TunerStatus::kExact;
    t.check = forward(*q);
    if (t.objective_balanced && t.not_centred_reason.empty()) {
      t.not_centred_reason = "the centre solve gave no exact match; these are the relaxation's weights";
    }
    return t;
  }
  t.floor_zero.clear();
  t.status = t.check.exact() ? TunerStatus::kSolverFailure : failure_status(relaxed.outcome);
  if (t.check.exact()) t.not_centred_reason = "the exact weights could not be made reproducible";
  return t;
}

/// At N_c = 1: whether some weighting reaches K at Np, by the simplex, with its certificate.
GainRealization realization_of(const Design& d, int np) {
  const MatchingMap map(d, np, 1, 1.0);
  const tuner_detail::Feasibility f = tuner_detail::find_feasible(map.M(), map.b(), 50 * map.size());
  GainRealization g;
  g.realized = f.feasible;
  if (!f.feasible) {
    g.refuted_below = f.weight_bound;
    g.certified = f.certified;
  }
  return g;
}

/// A probe of the horizon search: does some weighting reach K at Np? At N_c = 1 mpctune's
/// simplex decides; at N_c > 1 the tuner's own solve (the Newton iteration, then the backend)
/// with Ipopt as the backend whatever is configured: NLopt's SLSQP misses exact matches that
/// Ipopt finds there.
bool probe_reaches(const Design& d, int np, int nc, TunerOptions o, TunerResult& search) {
  ++search.search_probes;
  if (nc == 1) return realization_of(d, np).realized;
  o.backend = TunerBackend::kIpopt;
  o.objective = TunerObjective::kBalanced;
  o.max_iterations = std::min(o.max_iterations, kSearchIterations);
  const TunerResult probe = solve_at(d, np, nc, o, false);
  search.search_iterations += probe.iterations;
  return probe.status == TunerStatus::kExact;
}

std::string describe(const TunerResult& t, int np) {
  const std::string residual = "||Kx - K||_inf = " + readable(t.check.gain_residual);
  switch (t.status) {
    case TunerStatus::kExact: {
      std::string m = "the weights reproduce the Ackermann gain at Np = " + std::to_string(np) + " (" + residual +
                      ", checked by the forward map on the values as emitted)";
      if (t.centred) {
        m += "; they are the analytic centre, certified by mpctune's own KKT check (residuals " +
             format_number(t.kkt_primal, 2) + ", " + format_number(t.kkt_dual, 2) + ")";
      } else if (t.local_centre) {
        m += "; they are a local centre, its KKT conditions checked by mpctune (residuals " +
             format_number(t.kkt_primal, 2) + ", " + format_number(t.kkt_dual, 2) +
             "); at N_c > 1 the problem is not convex, so another local centre may exist";
      } else if (t.objective_balanced) {
        m += "; they are not a certified centre: " + t.not_centred_reason;
      }
      if (!t.solver_status.empty() && t.method == t.backend) {
        m += "; " + t.backend + " ended with " + t.solver_status +
             ", and the forward check, not that status, makes them exact";
      }
      return m;
    }
    case TunerStatus::kUnreachable: {
      std::string m = "no diagonal weights reproduce the Ackermann gain at Np = " + std::to_string(np);
      if (t.unreachable_weight_bound > 0.0) {
        m += " (a Farkas certificate rules out every match with weights up to " +
             (std::isinf(t.unreachable_weight_bound) ? std::string("any size")
                                                     : format_number(t.unreachable_weight_bound, 2) + " R") +
             ")";
      }
      m += "; the nearest match found leaves " + residual;
      if (t.horizon_searched) {
        m += t.min_prediction_horizon
                 ? "; the smallest prediction horizon that reaches it is " + std::to_string(*t.min_prediction_horizon)
                 : "; no prediction horizon up to " + std::to_string(kMaxHorizonSearch) + " reaches it";
      }
      return m;
    }
    default:
      return t.backend + " stopped with " + t.solver_status + " after " + std::to_string(t.iterations) +
             " iterations; " + residual +
             (t.check.exact() ? " is an exact match, but " + t.not_centred_reason : " is not an exact match") +
             ", so no weights are claimed";
  }
}

}  // namespace

const char* to_string(TunerBackend backend) { return backend == TunerBackend::kIpopt ? "ipopt" : "nlopt"; }

const char* to_string(TunerObjective objective) {
  return objective == TunerObjective::kBalanced ? "balanced" : "residual";
}

std::optional<TunerBackend> tuner_backend_from_string(const std::string& text) {
  if (text == "ipopt") return TunerBackend::kIpopt;
  if (text == "nlopt") return TunerBackend::kNlopt;
  return std::nullopt;
}

std::optional<TunerObjective> tuner_objective_from_string(const std::string& text) {
  if (text == "balanced") return TunerObjective::kBalanced;
  if (text == "residual") return TunerObjective::kResidual;
  return std::nullopt;
}

const char* to_string(TunerStatus status) {
  switch (status) {
    case TunerStatus::kExact:
      return "exact";
    case TunerStatus::kUnreachable:
      return "unreachable";
    case TunerStatus::kIterationLimit:
      return "iteration_limit";
    case TunerStatus::kNumericalFailure:
      return "numerical_failure";
    case TunerStatus::kSolverFailure:
      return "solver_failure";
  }
  return "solver_failure";
}

void validate(const TunerOptions& options) {
  if (!(options.r >= 1e-150 && options.r <= 1e150)) {  // also refuses NaN
    // Beyond this range R = r I or the weights r Q overflow or leave the normal doubles.
    throw_invalid("tuner.r", format_number(options.r), "a weight from 1e-150 to 1e150");
  }
  if (options.max_iterations < 1) {
    throw_invalid("tuner.max_iterations", std::to_string(options.max_iterations), "an integer >= 1");
  }
}

// Step up 1, 2, 4, ... past lo until `reaches` holds, then bisect the last step. A horizon that falls
/// just short costs a few small probes; "none up to 200" costs about eight, the largest of them
/// at 200. (Fuzzing found the older search, 200 first and every probe to max_iterations, taking
/// 14 s where this takes 0.9 s; docs/fuzzing.md.)
std::optional<int> smallest_horizon(int lo, const std::function<bool(int)>& reaches) {
  for (int step = 1; lo < kMaxHorizonSearch; step *= 2) {
    const int hi = std::min(lo + step, kMaxHorizonSearch);
    if (reaches(hi)) {
      int top = hi;
      while (top - lo > 1) {
        const int mid = lo + (top - lo) / 2;
        (reaches(mid) ? top : lo) = mid;
      }
      return top;
    }
    lo = hi;
  }
  return std::nullopt;
}

GainRealization gain_realization(const IncrementalModel& model, const Eigen::RowVectorXd& K, int prediction_horizon) {
  Design d;
  d.model = model;
  d.ackermann.K = K;
  return realization_of(d, prediction_horizon);
}

bool realizes_gain(const IncrementalModel& model, const Eigen::RowVectorXd& K, int prediction_horizon,
                   int control_horizon) {
  if (control_horizon == 1) return gain_realization(model, K, prediction_horizon).realized;
  Design d;
  d.model = model;
  d.ackermann.K = K;
  d.requested_poles = closed_loop_poles(model, K);  // the solve's check compares them
  TunerResult unused;
  return probe_reaches(d, prediction_horizon, control_horizon, TunerOptions(), unused);
}

TunerResult tune_weights(const Design& design, int prediction_horizon, int control_horizon, const TunerOptions& options,
                         const Progress& progress) {
  validate(options);
  make_prediction(design.model, prediction_horizon, control_horizon);  // validates the horizons
  report_progress(progress, "tuning the weights at Np = " + std::to_string(prediction_horizon));
  TunerResult t = solve_at(design, prediction_horizon, control_horizon, options, true);
  if (t.status == TunerStatus::kUnreachable && options.search_horizon) {
    t.horizon_searched = true;
    t.min_prediction_horizon = smallest_horizon(prediction_horizon, [&](int np) {
      report_progress(progress, "searching the smallest prediction horizon: trying Np = " + std::to_string(np));
      return probe_reaches(design, np, control_horizon, options, t);
    });
  }
  t.message = describe(t, prediction_horizon);
  return t;
}

}  // namespace mpctune
