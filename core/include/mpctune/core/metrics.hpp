// Step-response metrics exactly as docs/design.md §2.11 defines them.
#pragma once

#include <optional>

#include "mpctune/core/simulation.hpp"

namespace mpctune {

struct StepMetrics {
  double overshoot = 0.0;                 ///< max(0, max sign(D)(y - w)) / |D|, D = w - y_0
  std::optional<double> settling_time_s;  ///< T * first k after which |y - w| <= band |D|
  std::optional<double> rise_time_s;      ///< from 10 % to 90 % of the step
  double peak_torque_Nm = 0.0;            ///< max |u|
  double iae = 0.0;                       ///< sum |w - y_k| T
  std::optional<double> sync_time_s;      ///< first k after which |y - w| <= sync tolerance
  double ripple = 0.0;                    ///< max y - min y over the second half of the run
};

/// band: a fraction of the step in (0, 1); sync_tolerance in output units (> 0) or nullopt.
/// settling and sync times are nullopt when the last sample is still outside.
StepMetrics step_metrics(const Trace& trace, double initial_output, double band,
                         std::optional<double> sync_tolerance);

}  // namespace mpctune
