// solve_ipopt: loads the Ipopt module (ipopt_module.cpp) on first use and hands it the Problem
// through the C ABI of ipopt_abi.h, whose callbacks call back into the Problem's functions.
#include "backend.hpp"
#include "module.hpp"

namespace mpctune::tuner_detail {
namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Runs `evaluate` for a callback of the ABI: 1 when it succeeds, 0 when it fails or throws
/// (no exception crosses into the module).
template <typename F>
int evaluated(F evaluate) noexcept {
  try {
    return evaluate() ? 1 : 0;
  } catch (...) {
    return 0;
  }
}

const Problem& problem_of(void* user) { return *static_cast<const Problem*>(user); }

Eigen::VectorXd vector_of(const Problem& p, const double* x) { return Eigen::Map<const Eigen::VectorXd>(x, p.size()); }

int objective(void* user, const double* x, double* f, double* gradient) {
  return evaluated([&] {
    const Problem& p = problem_of(user);
    Eigen::VectorXd g(p.size());
    *f = p.objective(vector_of(p, x), gradient ? &g : nullptr);
    if (gradient == nullptr) return true;
    if (g.size() != p.size()) return false;
    Eigen::Map<Eigen::VectorXd>(gradient, p.size()) = g;
    return true;
  });
}

int constraints(void* user, const double* x, double* c, double* jacobian) {
  return evaluated([&] {
    const Problem& p = problem_of(user);
    const int m = p.equalities + p.inequalities;
    Eigen::VectorXd values(m);
    if (jacobian == nullptr) {
      p.constraints(vector_of(p, x), &values, nullptr);
    } else {
      Eigen::MatrixXd jac(m, p.size());
      p.constraints(vector_of(p, x), &values, &jac);
      if (jac.rows() != m || jac.cols() != p.size()) return false;
      Eigen::Map<RowMajorMatrix>(jacobian, m, p.size()) = jac;
    }
    if (values.size() != m) return false;
    Eigen::Map<Eigen::VectorXd>(c, m) = values;
    return true;
  });
}

int objective_hessian(void* user, const double* x, double* hessian) {
  return evaluated([&] {
    const Problem& p = problem_of(user);
    const Eigen::MatrixXd h = p.objective_hessian(vector_of(p, x));
    if (h.rows() != p.size() || h.cols() != p.size()) return false;
    Eigen::Map<RowMajorMatrix>(hessian, p.size(), p.size()) = h;
    return true;
  });
}

struct Module {
  decltype(&mpctune_ipopt_solve) solve = nullptr;
  std::string error;
};

Module load() {
  Module m;
  m.solve = reinterpret_cast<decltype(&mpctune_ipopt_solve)>(
      load_module_symbol(MPCTUNE_IPOPT_MODULE_NAME, module_folders(reinterpret_cast<const void*>(&solve_ipopt)),
                         {"mpctune_ipopt_abi_version", MPCTUNE_IPOPT_ABI_VERSION}, "mpctune_ipopt_solve", &m.error));
  return m;
}

}  // namespace

Solution solve_ipopt(const Problem& problem, const Settings& settings) {
  static const Module module = load();  // once per process, thread-safe
  Solution s;
  s.x = problem.x0;
  if (module.solve == nullptr) {
    s.status = "the Ipopt backend could not be loaded: " + module.error;
    return s;
  }
  // The callbacks only read the Problem; the ABI's user pointer is not const.
  const mpctune_ipopt_problem p{problem.size(),
                                problem.equalities,
                                problem.inequalities,
                                problem.x0.data(),
                                problem.lower.data(),
                                problem.upper.data(),
                                const_cast<Problem*>(&problem),
                                &objective,
                                &constraints,
                                problem.objective_hessian ? &objective_hessian : nullptr,
                                settings.max_iterations,
                                settings.tolerance};
  mpctune_ipopt_solution out{};
  out.outcome = static_cast<int>(Outcome::kFailed);
  out.x = s.x.data();
  module.solve(&p, &out);
  out.status[sizeof out.status - 1] = '\0';
  s.outcome = static_cast<Outcome>(out.outcome);
  s.status = out.status;
  s.iterations = out.iterations;
  s.objective = out.objective;
  return s;
}

}  // namespace mpctune::tuner_detail
