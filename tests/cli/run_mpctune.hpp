// Running the built mpctune executable from a test, as a user runs it (MPCTUNE_EXE and
// MPCTUNE_SOURCE_DIR come from tests/CMakeLists.txt).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace mpctune_test {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs mpctune with `args` (shell words) from the source folder, with `env` (e.g.
/// "LC_ALL=de_DE.UTF-8") added to its environment; its output goes to files in `dir`.
inline RunResult run_mpctune(const std::filesystem::path& dir, const std::string& args, const std::string& env = "") {
  const std::filesystem::path out = dir / "stdout", err = dir / "stderr";
  std::filesystem::create_directories(dir);
  const std::string command = "cd '" MPCTUNE_SOURCE_DIR "' && env " + env + " '" MPCTUNE_EXE "' " + args + " >'" +
                              out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace mpctune_test
