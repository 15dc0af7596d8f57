// Figures of closed-loop traces, drawn in-process with PLplot (svg, or png through cairo).
#pragma once

#include <string>
#include <vector>

#include "mpctune/study/closed_loop.hpp"

namespace mpctune::cli {

/// Draws speed and target (with the settling band), torque, and disturbance with its estimate,
/// one line per scenario, into `path` (.svg or .png) by write_output's rules (output.hpp):
/// atomically, or through a device or FIFO. Throws WriteError.
void write_plot(const std::string& path, const ClosedLoopReport& report);

/// A sweep's feasibility map over its first two keys: one cell per pair of their values.
struct FeasibilityMap {
  std::string title, x_label, y_label;
  std::vector<double> x, y;
  std::vector<int> exit_code;  ///< 0 pass, else the worst (largest) exit code of the cell's points
  std::vector<int> horizon;    ///< the largest Np (or smallest reaching Np when unreachable); 0 none
};

/// Draws the map into `path` (.svg or .png) by the same rules as write_plot.
void write_map(const std::string& path, const FeasibilityMap& map);

}  // namespace mpctune::cli
