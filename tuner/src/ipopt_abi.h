/* The C ABI between mpctune_tuner (ipopt_backend.cpp) and the Ipopt module (ipopt_module.cpp,
   loaded with dlopen): plain C types only, so that no C++ type crosses the boundary. Change
   anything here and raise MPCTUNE_IPOPT_ABI_VERSION: the loader refuses a module whose
   mpctune_ipopt_abi_version() returns another number. */
#ifndef MPCTUNE_IPOPT_ABI_H
#define MPCTUNE_IPOPT_ABI_H

#ifdef __cplusplus
extern "C" {
#endif

#define MPCTUNE_IPOPT_ABI_VERSION 1u

/* What a solve ended in (backend.hpp's Outcome takes these values). */
enum {
  MPCTUNE_IPOPT_CONVERGED = 0,
  MPCTUNE_IPOPT_ITERATION_LIMIT = 1,
  MPCTUNE_IPOPT_INFEASIBLE = 2,
  MPCTUNE_IPOPT_NUMERICAL = 3,
  MPCTUNE_IPOPT_FAILED = 4
};

/* min f(x) s.t. c(x) = 0 (the first `equalities` entries of c), c(x) <= 0 (the next
   `inequalities`), lower <= x <= upper. Every callback gets `user`, returns 1 when it could
   evaluate and 0 when not, and never throws. Arrays belong to the caller. */
typedef struct mpctune_ipopt_problem {
  int n, equalities, inequalities;
  const double* x0; /* n values each */
  const double* lower;
  const double* upper;
  void* user;
  /* *f = f(x), and the gradient (n values) when `gradient` is not NULL */
  int (*objective)(void* user, const double* x, double* f, double* gradient);
  /* c(x) (m = equalities + inequalities values), and its Jacobian (m x n, row after row)
     when `jacobian` is not NULL */
  int (*constraints)(void* user, const double* x, double* c, double* jacobian);
  /* the Hessian of f (n x n, row after row), the constraints being linear; NULL: Ipopt
     approximates the Hessian of the Lagrangian (limited-memory quasi-Newton) */
  int (*objective_hessian)(void* user, const double* x, double* hessian);
  int max_iterations;
  double tolerance;
} mpctune_ipopt_problem;

typedef struct mpctune_ipopt_solution {
  int outcome;     /* MPCTUNE_IPOPT_* */
  char status[64]; /* Ipopt's name for its result, e.g. "Solve_Succeeded" */
  int iterations;
  double objective;
  double* x; /* n values: x0 on entry, the solution on return */
} mpctune_ipopt_solution;

/* The module's exports, looked up by these names. */
unsigned mpctune_ipopt_abi_version(void);
void mpctune_ipopt_solve(const mpctune_ipopt_problem* problem, mpctune_ipopt_solution* solution);

#ifdef __cplusplus
}
#endif

#endif /* MPCTUNE_IPOPT_ABI_H */
