#include "mpctune/tuner/tuner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "backend.hpp"
#include "mpctune/core/error.hpp"

namespace mpctune {
namespace {

using tuner_detail::Outcome;
using tuner_detail::Problem;
using tuner_detail::Settings;
using tuner_detail::Solution;

constexpr double kInf = std::numeric_limits<double>::infinity();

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

  /// Linear maps only: the least-squares solution of M_P q_P = b over the entries P (others
  /// zero), the one point of a face with no more entries than equations.
  Eigen::VectorXd solve_on(const std::vector<int>& free) const {
    Eigen::MatrixXd MP(M_.rows(), static_cast<Eigen::Index>(free.size()));
    for (std::size_t k = 0; k < free.size(); ++k) MP.col(static_cast<Eigen::Index>(k)) = M_.col(free[k]);
    const Eigen::VectorXd qP = MP.colPivHouseholderQr().solve(b_);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(size());
    for (std::size_t k = 0; k < free.size(); ++k) q(free[k]) = qP(static_cast<Eigen::Index>(k));
    return q;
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
    Eigen::MatrixXd MZ(m, static_cast<Eigen::Index>(drop.size()));
    for (std::size_t k = 0; k < drop.size(); ++k) MZ.col(static_cast<Eigen::Index>(k)) = M_.col(drop[k]);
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
  return o.backend == TunerBackend::kIpopt ? tuner_detail::solve_ipopt(p, s)
                                           : tuner_detail::solve_nlopt(p, s);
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
    c->resize(2 * m);
    c->head(m) = F - x.tail(m);
    c->tail(m) = -F - x.tail(m);
    if (jac) {
      jac->resize(2 * m, nw + m);
      jac->topLeftCorner(m, nw) = J;
      jac->bottomLeftCorner(m, nw) = -J;
      jac->topRightCorner(m, m) = -Eigen::MatrixXd::Identity(m, m);
      jac->bottomRightCorner(m, m) = -Eigen::MatrixXd::Identity(m, m);
    }
  };
  if (map.linear()) {
    p.objective_hessian = [nw, m](const Eigen::VectorXd&) {
      return Eigen::MatrixXd::Zero(nw + m, nw + m).eval();
    };
  }
  return p;
}

/// The analytic centre: max sum log w_i over the free entries s.t. F(w) = 0, the other
/// entries fixed at zero.
Problem balanced_problem(const MatchingMap& map, const std::vector<int>& free,
                         const Eigen::VectorXd& w0) {
  const int nf = static_cast<int>(free.size()), nw = map.size();
  const double floor = 1e-12 * std::max(1.0, w0.cwiseAbs().maxCoeff());
  Problem p;
  p.x0.resize(nf);
  for (int k = 0; k < nf; ++k) p.x0(k) = std::max(w0(free[static_cast<std::size_t>(k)]), 1e3 * floor);
  p.lower = Eigen::VectorXd::Constant(nf, floor);
  p.upper = Eigen::VectorXd::Constant(nf, kInf);
  p.equalities = map.equations();
  auto expand = [free, nw](const Eigen::VectorXd& x) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(nw);
    for (std::size_t k = 0; k < free.size(); ++k) w(free[k]) = x(static_cast<Eigen::Index>(k));
    return w;
  };
  p.objective = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g) *g = -x.cwiseInverse();
    return -x.array().log().sum();
  };
  p.constraints = [&map, free, expand](const Eigen::VectorXd& x, Eigen::VectorXd* c, Eigen::MatrixXd* jac) {
    Eigen::MatrixXd J;
    map.evaluate(expand(x), c, jac ? &J : nullptr);
    if (jac) {
      jac->resize(J.rows(), static_cast<Eigen::Index>(free.size()));
      for (std::size_t k = 0; k < free.size(); ++k) jac->col(static_cast<Eigen::Index>(k)) = J.col(free[k]);
    }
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
    case Outcome::kIterationLimit: return TunerStatus::kIterationLimit;
    case Outcome::kNumerical: return TunerStatus::kNumericalFailure;
    case Outcome::kConverged:
    case Outcome::kInfeasible: return TunerStatus::kUnreachable;
    case Outcome::kFailed: break;
  }
  return TunerStatus::kSolverFailure;
}

/// The relaxation each backend solves: the paper's LP (eq. 17) on Ipopt; on NLopt, whose
/// SLSQP stalls on that LP, the least-squares form. Both are zero exactly at the exact matches.
Problem relaxation_problem(const MatchingMap& map, TunerBackend backend) {
  return backend == TunerBackend::kIpopt ? residual_problem(map, map.start())
                                         : least_squares_problem(map, map.start());
}

struct Centre {
  Eigen::VectorXd q;
  Outcome outcome = Outcome::kFailed;
  std::vector<int> forced_zero;
};

/// The analytic centre with the face rule (N_c = 1): entries that the solve presses against
/// the floor and that a Farkas certificate proves zero in every exact match are fixed at zero,
/// and the centre is solved again over the others.
template <typename Account>
Centre analytic_centre(const MatchingMap& map, const TunerOptions& o, Account account) {
  Centre c;
  std::vector<int> free(static_cast<std::size_t>(map.size()));
  for (int i = 0; i < map.size(); ++i) free[static_cast<std::size_t>(i)] = i;
  c.q = map.start();
  // Each round fixes at least one more entry at zero, so this ends within Np rounds.
  while (!free.empty()) {
    if (map.linear() && static_cast<int>(free.size()) <= map.equations()) {
      // A face with no more free entries than equations is a single point: no centre to seek.
      c.q = map.solve_on(free);
      c.outcome = c.q.minCoeff() >= 0.0 ? Outcome::kConverged : Outcome::kFailed;
      break;
    }
    const Solution s = run(balanced_problem(map, free, c.q), o);
    account(s);
    c.outcome = s.outcome;
    c.q.setZero();
    for (std::size_t k = 0; k < free.size(); ++k) c.q(free[k]) = s.x(static_cast<Eigen::Index>(k));
    if (!map.linear()) break;  // the face rule needs the convex N_c = 1 problem
    // Entries the solve pushes towards the floor are candidates (a log barrier approaches a
    // face slowly, so the cut is generous); they are dropped only when a Farkas certificate
    // proves them zero in every exact match, whatever the solver's status.
    const double top = c.q.maxCoeff();
    bool dropped = false;
    for (const double cut : {1e-3, 1e-5, 1e-7}) {
      std::vector<int> keep, drop;
      for (int i : free) (c.q(i) > cut * top ? keep : drop).push_back(i);
      if (drop.empty() || keep.empty() || !map.zero_in_every_match(keep, drop)) continue;
      c.forced_zero.insert(c.forced_zero.end(), drop.begin(), drop.end());
      free = keep;
      dropped = true;
      break;
    }
    if (!dropped) break;
  }
  std::sort(c.forced_zero.begin(), c.forced_zero.end());
  return c;
}

/// One attempt at Np. Balanced: the centre, checked by the forward map. Otherwise, or when the
/// centre is not an exact match, the relaxation decides (and gives the nearest match).
TunerResult solve_at(const Design& d, int np, int nc, const TunerOptions& o) {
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
  auto forward = [&](const Eigen::VectorXd& q) {
    return check_mpc(d, np, nc, o.r * q.cwiseMax(0.0), o.r * map.r());
  };
  if (t.objective_balanced) {
    const Centre c = analytic_centre(map, o, account);
    t.check = forward(c.q);
    if (t.check.exact()) {
      t.status = TunerStatus::kExact;
      t.centred = c.outcome == Outcome::kConverged;
      t.forced_zero = c.forced_zero;
      return t;
    }
  }
  const Solution relaxed = run(relaxation_problem(map, o.backend), o);
  account(relaxed);
  t.check = forward(relaxed.x.head(map.size()));
  t.status = t.check.exact() ? TunerStatus::kExact : failure_status(relaxed.outcome);
  return t;
}

/// A probe of the horizon search: does some weighting reach K at Np? The centre problem on
/// Ipopt, with the relaxation after it, whatever the configured backend: NLopt's SLSQP takes
/// seconds per solve at long horizons and, at Nc > 1, misses exact matches Ipopt finds.
bool probe_reaches(const Design& d, int np, int nc, TunerOptions o, TunerResult& search) {
  o.backend = TunerBackend::kIpopt;
  o.objective = TunerObjective::kBalanced;
  o.max_iterations = std::min(o.max_iterations, kSearchIterations);
  const TunerResult probe = solve_at(d, np, nc, o);
  ++search.search_probes;
  search.search_iterations += probe.iterations;
  return probe.status == TunerStatus::kExact;
}

std::string describe(const TunerResult& t, int np) {
  const std::string residual = "||Kx - K||_inf = " + format_number(t.check.gain_residual);
  switch (t.status) {
    case TunerStatus::kExact:
      return "the weights reproduce the Ackermann gain at Np = " + std::to_string(np) + " (" +
             residual + ", checked by the forward map)" +
             (t.objective_balanced && !t.centred
                  ? "; the analytic-centre solve ended with " + t.solver_status +
                        ", so these exact weights may not be the centre"
                  : "");
    case TunerStatus::kUnreachable: {
      std::string m = "no diagonal weights reproduce the Ackermann gain at Np = " +
                      std::to_string(np) + "; the nearest match found leaves " + residual;
      if (t.horizon_searched) {
        m += t.min_prediction_horizon
                 ? "; the smallest prediction horizon that reaches it is " +
                       std::to_string(*t.min_prediction_horizon)
                 : "; no prediction horizon up to " + std::to_string(kMaxHorizonSearch) +
                       " reaches it";
      }
      return m;
    }
    default:
      return t.backend + " stopped with " + t.solver_status + " after " +
             std::to_string(t.iterations) + " iterations; " + residual +
             " is not an exact match, so no weights are claimed";
  }
}

}  // namespace

const char* to_string(TunerBackend backend) {
  return backend == TunerBackend::kIpopt ? "ipopt" : "nlopt";
}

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
    case TunerStatus::kExact: return "exact";
    case TunerStatus::kUnreachable: return "unreachable";
    case TunerStatus::kIterationLimit: return "iteration_limit";
    case TunerStatus::kNumericalFailure: return "numerical_failure";
    case TunerStatus::kSolverFailure: return "solver_failure";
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

TunerResult tune_weights(const Design& design, int prediction_horizon, int control_horizon,
                         const TunerOptions& options) {
  validate(options);
  make_prediction(design.model, prediction_horizon, control_horizon);  // validates the horizons
  TunerResult t = solve_at(design, prediction_horizon, control_horizon, options);
  if (t.status == TunerStatus::kUnreachable && options.search_horizon) {
    t.horizon_searched = true;
    // Reachable sets grow with Np (a zero weight on the new step keeps every old gain), so
    // step up 1, 2, 4, ... past Np until the gain is reached, then bisect the last step. A
    // horizon that falls just short costs a few small probes; "none up to 200" costs about
    // eight, the largest of them at 200. (Fuzzing found the older search, 200 first and every
    // probe to max_iterations, taking 14 s where this takes 0.9 s; docs/fuzzing.md.)
    auto reaches = [&](int np) { return probe_reaches(design, np, control_horizon, options, t); };
    int lo = prediction_horizon;  // unreachable
    for (int step = 1; lo < kMaxHorizonSearch; step *= 2) {
      const int hi = std::min(lo + step, kMaxHorizonSearch);
      if (reaches(hi)) {
        int top = hi;
        while (top - lo > 1) {
          const int mid = lo + (top - lo) / 2;
          (reaches(mid) ? top : lo) = mid;
        }
        t.min_prediction_horizon = top;
        break;
      }
      lo = hi;
    }
  }
  t.message = describe(t, prediction_horizon);
  return t;
}

}  // namespace mpctune
