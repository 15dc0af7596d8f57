// NLopt backend: SLSQP (sequential quadratic programming with BFGS), through the C API so
// that every nlopt_result is seen, including the "successes" that are not.
#include <nlopt.h>

#include <cmath>
#include <vector>

#include "backend.hpp"

namespace mpctune::tuner_detail {
namespace {

struct Context {
  const Problem* problem;
  int evaluations = 0;
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto* ctx = static_cast<Context*>(data);
  ++ctx->evaluations;
  const Eigen::Map<const Eigen::VectorXd> xv(x, n);
  Eigen::VectorXd g(n);
  const double f = ctx->problem->objective(xv, grad ? &g : nullptr);
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = g;
  return f;
}

/// Constraint rows [first, first + m) of the Problem's vector function.
struct Block {
  Context* ctx;
  int first;
};

void constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* block = static_cast<Block*>(data);
  const Problem& p = *block->ctx->problem;
  const Eigen::Map<const Eigen::VectorXd> xv(x, n);
  Eigen::VectorXd c(p.equalities + p.inequalities);
  Eigen::MatrixXd jac(c.size(), n);
  p.constraints(xv, &c, grad ? &jac : nullptr);
  for (unsigned j = 0; j < m; ++j) {
    result[j] = c(block->first + static_cast<int>(j));
    if (grad) {
      for (unsigned i = 0; i < n; ++i) grad[j * n + i] = jac(block->first + static_cast<int>(j), i);
    }
  }
}

struct ResultName {
  nlopt_result result;
  const char* name;
  Outcome outcome;
};

// Every nlopt_result of NLopt 2.7 (nlopt.h). MAXEVAL_REACHED and MAXTIME_REACHED are
// "successes" to NLopt and limits to us.
constexpr ResultName kResults[] = {
    {NLOPT_SUCCESS, "NLOPT_SUCCESS", Outcome::kConverged},
    {NLOPT_STOPVAL_REACHED, "NLOPT_STOPVAL_REACHED", Outcome::kConverged},
    {NLOPT_FTOL_REACHED, "NLOPT_FTOL_REACHED", Outcome::kConverged},
    {NLOPT_XTOL_REACHED, "NLOPT_XTOL_REACHED", Outcome::kConverged},
    {NLOPT_MAXEVAL_REACHED, "NLOPT_MAXEVAL_REACHED", Outcome::kIterationLimit},
    {NLOPT_MAXTIME_REACHED, "NLOPT_MAXTIME_REACHED", Outcome::kIterationLimit},
    {NLOPT_FAILURE, "NLOPT_FAILURE", Outcome::kFailed},
    {NLOPT_INVALID_ARGS, "NLOPT_INVALID_ARGS", Outcome::kFailed},
    {NLOPT_OUT_OF_MEMORY, "NLOPT_OUT_OF_MEMORY", Outcome::kFailed},
    {NLOPT_ROUNDOFF_LIMITED, "NLOPT_ROUNDOFF_LIMITED", Outcome::kNumerical},
    {NLOPT_FORCED_STOP, "NLOPT_FORCED_STOP", Outcome::kFailed},
};

}  // namespace

Solution solve_nlopt(const Problem& problem, const Settings& settings) {
  const auto n = static_cast<unsigned>(problem.size());
  Context ctx{&problem};
  Block equalities{&ctx, 0};
  Block inequalities{&ctx, problem.equalities};
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
  Solution s;
  if (opt == nullptr) {
    s.status = "nlopt_create failed";
    return s;
  }
  nlopt_set_min_objective(opt, objective, &ctx);
  nlopt_set_lower_bounds(opt, problem.lower.data());
  nlopt_set_upper_bounds(opt, problem.upper.data());
  const std::vector<double> tol_eq(static_cast<std::size_t>(problem.equalities), settings.tolerance);
  const std::vector<double> tol_in(static_cast<std::size_t>(problem.inequalities), 0.0);
  if (problem.equalities > 0) {
    nlopt_add_equality_mconstraint(opt, static_cast<unsigned>(problem.equalities), constraints, &equalities,
                                   tol_eq.data());
  }
  if (problem.inequalities > 0) {
    nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(problem.inequalities), constraints, &inequalities,
                                     tol_in.data());
  }
  nlopt_set_maxeval(opt, settings.max_iterations);
  nlopt_set_xtol_rel(opt, settings.tolerance);
  nlopt_set_ftol_rel(opt, settings.tolerance * 1e-1);
  std::vector<double> x(problem.x0.data(), problem.x0.data() + n);
  double f = 0.0;
  const nlopt_result result = nlopt_optimize(opt, x.data(), &f);
  nlopt_destroy(opt);
  s.status = "nlopt_result " + std::to_string(static_cast<int>(result));
  for (const ResultName& entry : kResults) {
    if (entry.result == result) {
      s.status = entry.name;
      s.outcome = entry.outcome;
    }
  }
  s.iterations = ctx.evaluations;
  s.x = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  s.objective = f;
  if (!std::isfinite(f) || !s.x.allFinite()) s.outcome = Outcome::kNumerical;
  return s;
}

}  // namespace mpctune::tuner_detail
