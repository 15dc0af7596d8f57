/* A module of the wrong ABI (tests/unit/module_test.cpp): it exports what the Ipopt and plot
   modules export, compiled as C from their ABI headers, but one version past theirs. The
   loader must refuse it without calling its entry points. */
#include <stdlib.h>

#include "ipopt_abi.h"
#include "plot_abi.h"

__attribute__((visibility("default"))) unsigned mpctune_ipopt_abi_version(void) {
  return MPCTUNE_IPOPT_ABI_VERSION + 1u;
}

__attribute__((visibility("default"))) void mpctune_ipopt_solve(const mpctune_ipopt_problem* problem,
                                                                mpctune_ipopt_solution* solution) {
  (void)problem;
  (void)solution;
  abort();
}

__attribute__((visibility("default"))) unsigned mpctune_plot_abi_version(void) { return MPCTUNE_PLOT_ABI_VERSION + 1u; }

__attribute__((visibility("default"))) void mpctune_plot_draw(const char* file, const char* device,
                                                              const mpctune_plot_figure* figure) {
  (void)file;
  (void)device;
  (void)figure;
  abort();
}

__attribute__((visibility("default"))) void mpctune_plot_draw_map(const char* file, const char* device,
                                                                  const mpctune_plot_map* map) {
  (void)file;
  (void)device;
  (void)map;
  abort();
}

__attribute__((visibility("default"))) void mpctune_plot_draw_overlay(const char* file, const char* device,
                                                                      const mpctune_plot_overlay* overlay) {
  (void)file;
  (void)device;
  (void)overlay;
  abort();
}
