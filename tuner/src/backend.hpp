// Private to mpctune_tuner (and its tests): one smooth problem description that both solver
// backends take, and what a backend reports. No Ipopt or NLopt type appears here.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Dense>

#include "ipopt_abi.h"

namespace mpctune::tuner_detail {

/// min f(x)  s.t.  c(x) = 0 (equalities),  c(x) <= 0 (inequalities),  lower <= x <= upper.
/// The constraints are one vector function; the first `equalities` entries are equalities.
struct Problem {
  Eigen::VectorXd x0, lower, upper;
  int equalities = 0;
  int inequalities = 0;
  /// f(x); writes the gradient when `gradient` is not null.
  std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* gradient)> objective;
  /// c(x) (size equalities + inequalities); writes the Jacobian when `jacobian` is not null.
  std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd* c, Eigen::MatrixXd* jacobian)> constraints;
  /// Hessian of f only (the constraints' second derivatives are zero when this is set, i.e. the
  /// constraints are linear). Empty: the backend approximates (quasi-Newton).
  std::function<Eigen::MatrixXd(const Eigen::VectorXd& x)> objective_hessian;
  int size() const { return static_cast<int>(x0.size()); }
};

struct Settings {
  int max_iterations = 3000;
  double tolerance = 1e-12;
};

/// The values are those of the Ipopt module's C ABI (ipopt_abi.h), which returns them.
enum class Outcome {
  kConverged = MPCTUNE_IPOPT_CONVERGED,             ///< the solver reports a (local) optimum
  kIterationLimit = MPCTUNE_IPOPT_ITERATION_LIMIT,  ///< iteration or evaluation limit reached
  kInfeasible = MPCTUNE_IPOPT_INFEASIBLE,           ///< the solver reports the constraints infeasible
  kNumerical = MPCTUNE_IPOPT_NUMERICAL,             ///< NaN/Inf met, or a numerical breakdown
                                                    ///< (round-off, restoration failure)
  kFailed = MPCTUNE_IPOPT_FAILED,                   ///< anything else
};

struct Solution {
  Outcome outcome = Outcome::kFailed;
  std::string status;  ///< the solver's own name for its result, e.g. "Solve_Succeeded"
  int iterations = 0;  ///< Ipopt iterations, or NLopt evaluations
  Eigen::VectorXd x;
  double objective = 0.0;
};

Solution solve_ipopt(const Problem& problem, const Settings& settings);
Solution solve_nlopt(const Problem& problem, const Settings& settings);

}  // namespace mpctune::tuner_detail
