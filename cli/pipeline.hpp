// The pipeline behind design, tune, verify and sim (docs/design.md §1): config text -> design ->
// weights or MPC check -> closed loop -> verdict -> header text. It reads and writes no file,
// so the CLI and the fuzz harness (fuzz/) run the same code.
#pragma once

#include <string>

#include "report.hpp"

namespace mpctune::cli {

/// Runs report.command ("design", "tune", "verify" or "sim") on `text`, the config read from
/// `file` (the name used in messages and in the header banner). Outcomes (infeasible, solver
/// stopped, verification failed) go to report.exit_code and report.failure; with `want_header`
/// and a pass, report.header_text holds the header. Throws Error for invalid input, its message
/// placed as "file:line: key: ...".
void run_pipeline(const std::string& file, const std::string& text, bool want_header, Report& report);

}  // namespace mpctune::cli
