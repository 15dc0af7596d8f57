// Ipopt backend: the problem of ipopt_abi.h as a dense TNLP. Built as its own shared module
// and loaded on first use (ipopt_backend.cpp), because linking Ipopt with MUMPS and BLAS costs
// every mpctune process about 10 ms of start-up (docs/performance.md). Only the C types of
// ipopt_abi.h cross its boundary.
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "ipopt_abi.h"

namespace {

using Ipopt::Index;
using Ipopt::Number;

bool all_finite(const Number* v, Index size) {
  return std::all_of(v, v + size, [](Number e) { return std::isfinite(e); });
}

class DenseNlp : public Ipopt::TNLP {
 public:
  explicit DenseNlp(const mpctune_ipopt_problem& p) : p_(p), n_(p.n), m_(p.equalities + p.inequalities) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = n_ * m_;
    nnz_h_lag = n_ * (n_ + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    std::copy(p_.lower, p_.lower + n, x_l);
    std::copy(p_.upper, p_.upper + n, x_u);
    for (Index j = 0; j < m; ++j) {
      g_l[j] = j < p_.equalities ? 0.0 : -2e19;  // Ipopt reads <= -1e19 as no bound
      g_u[j] = 0.0;
    }
    return true;
  }

  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    std::copy(p_.x0, p_.x0 + n, x);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    return p_.objective(p_.user, x, &obj_value, nullptr) && std::isfinite(obj_value);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    Number f = 0.0;
    return p_.objective(p_.user, x, &f, grad_f) && all_finite(grad_f, n);
  }

  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    return p_.constraints(p_.user, x, g, nullptr) && all_finite(g, m);
  }

  // The Jacobian is dense, row after row: the order in which the ABI hands it over.
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      Index k = 0;
      for (Index j = 0; j < m; ++j) {
        for (Index i = 0; i < n; ++i, ++k) {
          iRow[k] = j;
          jCol[k] = i;
        }
      }
      return true;
    }
    scratch_.resize(static_cast<std::size_t>(m));
    return p_.constraints(p_.user, x, scratch_.data(), values) && all_finite(values, n * m);
  }

  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number*, bool, Index, Index* iRow,
              Index* jCol, Number* values) override {
    if (p_.objective_hessian == nullptr) return false;
    if (values == nullptr) {
      Index k = 0;
      for (Index r = 0; r < n; ++r) {
        for (Index c = 0; c <= r; ++c, ++k) {
          iRow[k] = r;
          jCol[k] = c;
        }
      }
      return true;
    }
    scratch_.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
    if (!p_.objective_hessian(p_.user, x, scratch_.data()) || !all_finite(scratch_.data(), n * n)) return false;
    Index k = 0;
    for (Index r = 0; r < n; ++r) {
      for (Index c = 0; c <= r; ++c, ++k)
        values[k] = obj_factor *
                    scratch_[static_cast<std::size_t>(r) * static_cast<std::size_t>(n) + static_cast<std::size_t>(c)];
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
    objective_ = obj_value;
  }

  std::vector<Number> x_;
  double objective_ = 0.0;

 private:
  const mpctune_ipopt_problem& p_;
  Index n_, m_;
  std::vector<Number> scratch_;
};

struct StatusName {
  Ipopt::ApplicationReturnStatus status;
  const char* name;
  int outcome;
};

// Every ApplicationReturnStatus of Ipopt 3.11 (IpReturnCodes_inc.h).
constexpr StatusName kStatuses[] = {
    {Ipopt::Solve_Succeeded, "Solve_Succeeded", MPCTUNE_IPOPT_CONVERGED},
    {Ipopt::Solved_To_Acceptable_Level, "Solved_To_Acceptable_Level", MPCTUNE_IPOPT_CONVERGED},
    {Ipopt::Infeasible_Problem_Detected, "Infeasible_Problem_Detected", MPCTUNE_IPOPT_INFEASIBLE},
    {Ipopt::Search_Direction_Becomes_Too_Small, "Search_Direction_Becomes_Too_Small", MPCTUNE_IPOPT_NUMERICAL},
    {Ipopt::Diverging_Iterates, "Diverging_Iterates", MPCTUNE_IPOPT_FAILED},
    {Ipopt::User_Requested_Stop, "User_Requested_Stop", MPCTUNE_IPOPT_FAILED},
    {Ipopt::Feasible_Point_Found, "Feasible_Point_Found", MPCTUNE_IPOPT_CONVERGED},
    {Ipopt::Maximum_Iterations_Exceeded, "Maximum_Iterations_Exceeded", MPCTUNE_IPOPT_ITERATION_LIMIT},
    {Ipopt::Restoration_Failed, "Restoration_Failed", MPCTUNE_IPOPT_NUMERICAL},
    {Ipopt::Error_In_Step_Computation, "Error_In_Step_Computation", MPCTUNE_IPOPT_NUMERICAL},
    {Ipopt::Maximum_CpuTime_Exceeded, "Maximum_CpuTime_Exceeded", MPCTUNE_IPOPT_ITERATION_LIMIT},
    {Ipopt::Not_Enough_Degrees_Of_Freedom, "Not_Enough_Degrees_Of_Freedom", MPCTUNE_IPOPT_FAILED},
    {Ipopt::Invalid_Problem_Definition, "Invalid_Problem_Definition", MPCTUNE_IPOPT_FAILED},
    {Ipopt::Invalid_Option, "Invalid_Option", MPCTUNE_IPOPT_FAILED},
    {Ipopt::Invalid_Number_Detected, "Invalid_Number_Detected", MPCTUNE_IPOPT_NUMERICAL},
    {Ipopt::Unrecoverable_Exception, "Unrecoverable_Exception", MPCTUNE_IPOPT_FAILED},
    {Ipopt::NonIpopt_Exception_Thrown, "NonIpopt_Exception_Thrown", MPCTUNE_IPOPT_FAILED},
    {Ipopt::Insufficient_Memory, "Insufficient_Memory", MPCTUNE_IPOPT_FAILED},
    {Ipopt::Internal_Error, "Internal_Error", MPCTUNE_IPOPT_FAILED},
};

void solve(const mpctune_ipopt_problem& problem, mpctune_ipopt_solution& s) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetStringValue("print_user_options", "no");
  o.SetIntegerValue("max_iter", problem.max_iterations);
  o.SetNumericValue("tol", problem.tolerance);
  o.SetNumericValue("constr_viol_tol", problem.tolerance);
  o.SetNumericValue("acceptable_tol", problem.tolerance * 100);
  o.SetStringValue("mu_strategy", "adaptive");
  o.SetNumericValue("bound_relax_factor", 0.0);
  if (problem.objective_hessian == nullptr) o.SetStringValue("hessian_approximation", "limited-memory");
  if (app->Initialize(std::string()) != Ipopt::Solve_Succeeded) {
    std::snprintf(s.status, sizeof s.status, "Ipopt initialization failed");
    return;
  }
  Ipopt::SmartPtr<DenseNlp> nlp = new DenseNlp(problem);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(nlp));
  std::snprintf(s.status, sizeof s.status, "Ipopt status %d", static_cast<int>(status));
  for (const StatusName& entry : kStatuses) {
    if (entry.status == status) {
      std::snprintf(s.status, sizeof s.status, "%s", entry.name);
      s.outcome = entry.outcome;
    }
  }
  if (Ipopt::IsValid(app->Statistics())) s.iterations = app->Statistics()->IterationCount();
  if (nlp->x_.size() == static_cast<std::size_t>(problem.n)) std::copy(nlp->x_.begin(), nlp->x_.end(), s.x);
  s.objective = nlp->objective_;
  if (!all_finite(s.x, problem.n) || !std::isfinite(s.objective)) s.outcome = MPCTUNE_IPOPT_NUMERICAL;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) unsigned mpctune_ipopt_abi_version(void) {
  return MPCTUNE_IPOPT_ABI_VERSION;
}

// No exception leaves the module: one ends the solve as a failure.
extern "C" __attribute__((visibility("default"))) void mpctune_ipopt_solve(const mpctune_ipopt_problem* problem,
                                                                           mpctune_ipopt_solution* solution) {
  try {
    solve(*problem, *solution);
  } catch (...) {
    solution->outcome = MPCTUNE_IPOPT_FAILED;
    std::snprintf(solution->status, sizeof solution->status, "an exception in the Ipopt module");
  }
}
