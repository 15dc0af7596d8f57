// mpctune sweep: the study's sweep with its rows streamed to CSV and JSON, a progress line on a
// terminal, and a summary.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace mpctune::cli {

struct SweepOptions {
  std::string config;
  std::vector<std::string> set;     ///< KEY=START:STOP:COUNT (swept) or KEY=VALUE (fixed), in order
  std::optional<std::string> jobs;  ///< as given; none: every core (parse_jobs)
  std::string csv, json;            ///< "" none, "-" standard output
  std::string plot;                 ///< "" none, else FILE.svg or FILE.png: the feasibility map
  bool quiet = false;
};

/// Runs the sweep; returns the exit code (0 when it ran, whatever its points' verdicts).
/// Throws Error for invalid input and WriteError for an output that cannot be written.
int run_sweep_command(const SweepOptions& options);

}  // namespace mpctune::cli
