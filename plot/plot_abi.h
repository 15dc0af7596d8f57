/* The C ABI between the program (cli/plot.cpp) and the plotter module (plot_module.cpp, loaded
   with dlopen): plain C types only, so that no C++ type crosses the boundary. Change anything
   here and raise MPCTUNE_PLOT_ABI_VERSION: the loader refuses a module whose
   mpctune_plot_abi_version() returns another number. */
#ifndef MPCTUNE_PLOT_ABI_H
#define MPCTUNE_PLOT_ABI_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MPCTUNE_PLOT_ABI_VERSION 1u

/* One simulated run: `samples` values in each array. */
typedef struct mpctune_plot_run {
  const char* name;
  int observer; /* nonzero: the run has an observer, whose estimate is drawn too */
  size_t samples;
  const double* t_s;
  const double* output; /* speed [rpm] with a shift, else the output */
  const double* torque_Nm;
  const double* disturbance_Nm;
  const double* estimate_Nm;
} mpctune_plot_run;

typedef struct mpctune_plot_figure {
  const mpctune_plot_run* runs; /* the nominal one first: its time axis is the figure's */
  size_t run_count;
  int rpm;       /* nonzero: the output is a speed in rpm */
  double target; /* the output's target, drawn with the settling band around it */
  double band;
} mpctune_plot_figure;

/* The module's exports, looked up by these names. mpctune_plot_draw draws `figure` into the
   file `file` with the PLplot device `device` ("svg" or "pngcairo"). */
unsigned mpctune_plot_abi_version(void);
void mpctune_plot_draw(const char* file, const char* device, const mpctune_plot_figure* figure);

#ifdef __cplusplus
}
#endif

#endif /* MPCTUNE_PLOT_ABI_H */
