// solve_ipopt: loads the Ipopt module (ipopt_module.cpp) on first use. It is looked up next
// to the binary that holds this code, then in the build tree and in the install tree.
#include <dlfcn.h>

#include <string>
#include <vector>

#include "backend.hpp"

namespace mpctune::tuner_detail {
namespace {

using SolveFn = void (*)(const Problem&, const Settings&, Solution&);

struct Module {
  SolveFn solve = nullptr;
  std::string error;
};

std::string folder_of_this_code() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&solve_ipopt), &info) == 0 || info.dli_fname == nullptr) return "";
  const std::string path = info.dli_fname;
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

Module load() {
  const std::string name = MPCTUNE_IPOPT_MODULE_NAME;
  const std::vector<std::string> candidates = {
      folder_of_this_code() + "/" + name, std::string(MPCTUNE_IPOPT_MODULE_BUILD_DIR) + "/" + name,
      std::string(MPCTUNE_IPOPT_MODULE_INSTALL_DIR) + "/" + name};
  Module m;
  for (const std::string& path : candidates) {
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      m.error += (m.error.empty() ? "" : "; ") + (why ? std::string(why) : path);
      continue;
    }
    m.solve = reinterpret_cast<SolveFn>(dlsym(handle, "mpctune_ipopt_solve"));
    if (m.solve != nullptr) return m;
    m.error += "; " + path + " has no mpctune_ipopt_solve";
  }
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
