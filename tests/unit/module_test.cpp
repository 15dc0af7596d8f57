// The module loader (tuner/private/module.hpp) and the ABI versions of the two modules: the
// built modules load, a module of another ABI version or without one is refused with a message
// that says why, and the search goes on past a refused module.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "ipopt_abi.h"
#include "module.hpp"
#include "plot_abi.h"

namespace mpctune {
namespace {

const ModuleAbi kIpopt{"mpctune_ipopt_abi_version", MPCTUNE_IPOPT_ABI_VERSION};
const ModuleAbi kPlot{"mpctune_plot_abi_version", MPCTUNE_PLOT_ABI_VERSION};
const std::string kWrong = MPCTUNE_WRONG_ABI_DIR "/" MPCTUNE_WRONG_ABI_NAME;

TEST(Modules, TheBuiltModulesLoad) {
  std::string error;
  EXPECT_NE(
      load_module_symbol(MPCTUNE_IPOPT_MODULE_NAME, {MPCTUNE_MODULE_BUILD_DIR}, kIpopt, "mpctune_ipopt_solve", &error),
      nullptr)
      << error;
  for (const char* draw : {"mpctune_plot_draw", "mpctune_plot_draw_overlay", "mpctune_plot_draw_map"}) {
    EXPECT_NE(load_module_symbol(MPCTUNE_PLOT_MODULE_NAME, {MPCTUNE_MODULE_BUILD_DIR}, kPlot, draw, &error), nullptr)
        << draw << ": " << error;
  }
  EXPECT_EQ(error, "");
}

TEST(Modules, AnotherAbiVersionIsRefused) {
  std::string error;
  EXPECT_EQ(load_module_symbol(MPCTUNE_WRONG_ABI_NAME, {MPCTUNE_WRONG_ABI_DIR}, kIpopt, "mpctune_ipopt_solve", &error),
            nullptr);
  EXPECT_EQ(error, kWrong + " speaks ABI version " + std::to_string(MPCTUNE_IPOPT_ABI_VERSION + 1) +
                       "; this mpctune needs version " + std::to_string(MPCTUNE_IPOPT_ABI_VERSION));
  for (const char* draw : {"mpctune_plot_draw", "mpctune_plot_draw_overlay"}) {
    error.clear();
    EXPECT_EQ(load_module_symbol(MPCTUNE_WRONG_ABI_NAME, {MPCTUNE_WRONG_ABI_DIR}, kPlot, draw, &error), nullptr);
    EXPECT_EQ(error, kWrong + " speaks ABI version " + std::to_string(MPCTUNE_PLOT_ABI_VERSION + 1) +
                         "; this mpctune needs version " + std::to_string(MPCTUNE_PLOT_ABI_VERSION));
  }
}

TEST(Modules, AModuleWithoutTheVersionSymbolIsRefused) {
  std::string error;  // the plotter asked for the Ipopt module's ABI
  EXPECT_EQ(
      load_module_symbol(MPCTUNE_PLOT_MODULE_NAME, {MPCTUNE_MODULE_BUILD_DIR}, kIpopt, "mpctune_ipopt_solve", &error),
      nullptr);
  EXPECT_EQ(error,
            std::string(MPCTUNE_MODULE_BUILD_DIR "/" MPCTUNE_PLOT_MODULE_NAME) + " has no mpctune_ipopt_abi_version");
}

TEST(Modules, TheSearchGoesOnPastARefusedModule) {
  // The wrong module under the Ipopt module's name, then the real one.
  namespace fs = std::filesystem;
  const std::string dir = ::testing::TempDir() + "mpctune_module_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(kWrong, dir + "/" MPCTUNE_IPOPT_MODULE_NAME);
  std::string error;
  EXPECT_NE(load_module_symbol(MPCTUNE_IPOPT_MODULE_NAME, {dir, MPCTUNE_MODULE_BUILD_DIR}, kIpopt,
                               "mpctune_ipopt_solve", &error),
            nullptr)
      << error;
  EXPECT_EQ(error, dir + "/" MPCTUNE_IPOPT_MODULE_NAME " speaks ABI version " +
                       std::to_string(MPCTUNE_IPOPT_ABI_VERSION + 1) + "; this mpctune needs version " +
                       std::to_string(MPCTUNE_IPOPT_ABI_VERSION));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mpctune
