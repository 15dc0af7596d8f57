// solve_ipopt: loads the Ipopt module (ipopt_module.cpp) on first use. It is looked up next
// to the binary that holds this code, then in the build tree and in the install tree.
#include "backend.hpp"
#include "mpctune/tuner/module.hpp"

namespace mpctune::tuner_detail {
namespace {

using SolveFn = void (*)(const Problem&, const Settings&, Solution&);

struct Module {
  SolveFn solve = nullptr;
  std::string error;
};

Module load() {
  Module m;
  m.solve = reinterpret_cast<SolveFn>(load_module_symbol(
      MPCTUNE_IPOPT_MODULE_NAME,
      {folder_of(reinterpret_cast<const void*>(&solve_ipopt)),
       folder_of(reinterpret_cast<const void*>(&solve_ipopt)) + "/../lib/mpctune",  // installed
       MPCTUNE_MODULE_BUILD_DIR, MPCTUNE_MODULE_INSTALL_DIR},
      "mpctune_ipopt_solve", &m.error));
  return m;
}

}  // namespace

Solution solve_ipopt(const Problem& problem, const Settings& settings) {
  static const Module module = load();  // once per process, thread-safe
  Solution s;
  if (module.solve == nullptr) {
    s.status = "the Ipopt backend could not be loaded: " + module.error;
    s.x = problem.x0;
    return s;
  }
  module.solve(problem, settings, s);
  return s;
}

}  // namespace mpctune::tuner_detail
