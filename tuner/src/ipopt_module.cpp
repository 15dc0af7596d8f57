// Ipopt backend: the Problem as a dense TNLP. Built as its own shared module and loaded on
// first use (ipopt_backend.cpp), because linking Ipopt with MUMPS and BLAS costs every mpctune
// process about 10 ms of start-up (docs/performance.md).
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <cmath>

#include "backend.hpp"

namespace mpctune::tuner_detail {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class DenseNlp : public Ipopt::TNLP {
 public:
  explicit DenseNlp(const Problem& p) : p_(p), n_(p.size()), m_(p.equalities + p.inequalities) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = n_ * m_;
    nnz_h_lag = n_ * (n_ + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = p_.lower(i);
      x_u[i] = p_.upper(i);
    }
    for (Index j = 0; j < m; ++j) {
      g_l[j] = j < p_.equalities ? 0.0 : -2e19;  // Ipopt reads <= -1e19 as no bound
      g_u[j] = 0.0;
    }
    return true;
  }

  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    for (Index i = 0; i < n; ++i) x[i] = p_.x0(i);
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    obj_value = p_.objective(map(x, n), nullptr);
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    Eigen::VectorXd g(n);
    p_.objective(map(x, n), &g);
    for (Index i = 0; i < n; ++i) grad_f[i] = g(i);
    return g.allFinite();
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    Eigen::VectorXd c(m);
    p_.constraints(map(x, n), &c, nullptr);
    for (Index j = 0; j < m; ++j) g[j] = c(j);
    return c.allFinite();
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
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
    Eigen::VectorXd c(m);
    Eigen::MatrixXd jac(m, n);
    p_.constraints(map(x, n), &c, &jac);
    Index k = 0;
    for (Index j = 0; j < m; ++j) {
      for (Index i = 0; i < n; ++i, ++k) values[k] = jac(j, i);
    }
    return jac.allFinite();
  }

  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number*, bool,
              Index, Index* iRow, Index* jCol, Number* values) override {
    if (!p_.objective_hessian) return false;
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
    const Eigen::MatrixXd h = p_.objective_hessian(map(x, n));
    Index k = 0;
    for (Index r = 0; r < n; ++r) {
      for (Index c = 0; c <= r; ++c, ++k) values[k] = obj_factor * h(r, c);
    }
    return h.allFinite();
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_ = map(x, n);
    objective_ = obj_value;
  }

  Eigen::VectorXd x_;
  double objective_ = 0.0;

 private:
  static Eigen::VectorXd map(const Number* x, Index n) {
    return Eigen::Map<const Eigen::VectorXd>(x, n);
  }
  const Problem& p_;
  Index n_, m_;
};

struct StatusName {
  Ipopt::ApplicationReturnStatus status;
  const char* name;
  Outcome outcome;
};

// Every ApplicationReturnStatus of Ipopt 3.11 (IpReturnCodes_inc.h).
constexpr StatusName kStatuses[] = {
    {Ipopt::Solve_Succeeded, "Solve_Succeeded", Outcome::kConverged},
    {Ipopt::Solved_To_Acceptable_Level, "Solved_To_Acceptable_Level", Outcome::kConverged},
    {Ipopt::Infeasible_Problem_Detected, "Infeasible_Problem_Detected", Outcome::kInfeasible},
    {Ipopt::Search_Direction_Becomes_Too_Small, "Search_Direction_Becomes_Too_Small", Outcome::kNumerical},
    {Ipopt::Diverging_Iterates, "Diverging_Iterates", Outcome::kFailed},
    {Ipopt::User_Requested_Stop, "User_Requested_Stop", Outcome::kFailed},
    {Ipopt::Feasible_Point_Found, "Feasible_Point_Found", Outcome::kConverged},
    {Ipopt::Maximum_Iterations_Exceeded, "Maximum_Iterations_Exceeded", Outcome::kIterationLimit},
    {Ipopt::Restoration_Failed, "Restoration_Failed", Outcome::kNumerical},
    {Ipopt::Error_In_Step_Computation, "Error_In_Step_Computation", Outcome::kNumerical},
    {Ipopt::Maximum_CpuTime_Exceeded, "Maximum_CpuTime_Exceeded", Outcome::kIterationLimit},
    {Ipopt::Not_Enough_Degrees_Of_Freedom, "Not_Enough_Degrees_Of_Freedom", Outcome::kFailed},
    {Ipopt::Invalid_Problem_Definition, "Invalid_Problem_Definition", Outcome::kFailed},
    {Ipopt::Invalid_Option, "Invalid_Option", Outcome::kFailed},
    {Ipopt::Invalid_Number_Detected, "Invalid_Number_Detected", Outcome::kNumerical},
    {Ipopt::Unrecoverable_Exception, "Unrecoverable_Exception", Outcome::kFailed},
    {Ipopt::NonIpopt_Exception_Thrown, "NonIpopt_Exception_Thrown", Outcome::kFailed},
    {Ipopt::Insufficient_Memory, "Insufficient_Memory", Outcome::kFailed},
    {Ipopt::Internal_Error, "Internal_Error", Outcome::kFailed},
};

}  // namespace

Solution solve_ipopt_now(const Problem& problem, const Settings& settings) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetStringValue("print_user_options", "no");
  o.SetIntegerValue("max_iter", settings.max_iterations);
  o.SetNumericValue("tol", settings.tolerance);
  o.SetNumericValue("constr_viol_tol", settings.tolerance);
  o.SetNumericValue("acceptable_tol", settings.tolerance * 100);
  o.SetStringValue("mu_strategy", "adaptive");
  o.SetNumericValue("bound_relax_factor", 0.0);
  if (!problem.objective_hessian) o.SetStringValue("hessian_approximation", "limited-memory");
  Solution s;
  if (app->Initialize(std::string()) != Ipopt::Solve_Succeeded) {
    s.status = "Ipopt initialization failed";
    return s;
  }
  Ipopt::SmartPtr<DenseNlp> nlp = new DenseNlp(problem);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(nlp));
  s.status = "Ipopt status " + std::to_string(static_cast<int>(status));
  for (const StatusName& entry : kStatuses) {
    if (entry.status == status) {
      s.status = entry.name;
      s.outcome = entry.outcome;
    }
  }
  if (Ipopt::IsValid(app->Statistics())) s.iterations = app->Statistics()->IterationCount();
  s.x = nlp->x_.size() == problem.size() ? nlp->x_ : problem.x0;
  s.objective = nlp->objective_;
  if (!s.x.allFinite() || !std::isfinite(s.objective)) s.outcome = Outcome::kNumerical;
  return s;
}

}  // namespace mpctune::tuner_detail

extern "C" __attribute__((visibility("default"))) void mpctune_ipopt_solve(
    const mpctune::tuner_detail::Problem& problem, const mpctune::tuner_detail::Settings& settings,
    mpctune::tuner_detail::Solution& solution) {
  solution = mpctune::tuner_detail::solve_ipopt_now(problem, settings);
}
