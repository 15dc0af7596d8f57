// Figures of closed-loop traces, drawn in-process with PLplot (svg, or png through cairo).
#pragma once

#include <string>

#include "mpctune/study/closed_loop.hpp"

namespace mpctune::cli {

/// Draws speed and target (with the settling band), torque, and disturbance with its estimate,
/// one line per scenario, into `path` (.svg or .png) by write_output's rules (output.hpp):
/// atomically, or through a device or FIFO. Throws WriteError.
void write_plot(const std::string& path, const ClosedLoopReport& report);

}  // namespace mpctune::cli
