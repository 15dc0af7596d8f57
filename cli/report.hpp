// What a command found, as a readable report or as the JSON object of docs/design.md §4.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpctune/study/study.hpp"
#include "mpctune/study/sweep.hpp"

namespace mpctune::cli {

/// Exit codes of docs/design.md §4.
enum ExitCode : int {
  kSuccess = 0,
  kInternal = 1,
  kInvalidInput = 2,
  kInfeasible = 3,
  kSolverFailure = 4,
  kVerificationFailed = 5,
  kOutputFailed = 6,
};

/// What a command found: the study (empty for poles), with what the program adds.
struct Report : Study {
  std::string command;                 ///< design | tune | verify | sim | poles
  std::string config_file;             ///< as given on the command line ("" for poles)
  std::string header_text;             ///< tune --header: what is written when the verdict is pass
  std::string config_text;             ///< the config file's text, as read
  std::vector<std::string> overrides;  ///< --set KEY=VALUE, in order
  std::string calibration_text;        ///< with header.storage: calibration, the FILE.c beside it
  std::string dcm_text;                ///< tune --dcm: the calibratable values, on a pass
  std::string a2l_text;                ///< tune --a2l: their ASAP2 description, on a pass
  int exit_code = 0;
  std::string point;  ///< a schedule point's report: the point's name
  /// A config with a schedule: a report per point (each a single design's), in its order. The
  /// report itself then holds the config, the worst point's verdict, reason and exit code.
  std::vector<Report> schedule;
};

/// The exit code of a verdict.
int exit_code(Verdict verdict);
/// The exit code of an error: 3 for an infeasible request, 2 for invalid input.
int exit_code(const Error& error);

nlohmann::ordered_json to_json(const Report& report);
/// The JSON of a command that stopped on invalid input (or an infeasible request raised as an
/// error): what the command was, and the error's kind, field, value, expected, file, line and
/// message.
nlohmann::ordered_json error_json(const Report& report, const Error& error, int exit_code);
/// The readable report's first line: the version, the command, the config's name and file.
std::string report_title(const Report& report);
/// One line of the readable report: a label ("" continues the label above) and its text.
struct ReportLine {
  std::string label, text;
};
/// The readable report's lines in order; the verdict is the last.
std::vector<ReportLine> report_lines(const Report& report);
/// The title, a blank line, the lines with their labels in a column, the verdict set apart.
std::string to_text(const Report& report);
/// tune, verify and sim --report: one self-contained HTML page (inline CSS and SVG, nothing
/// fetched) with the verdict and its reason, the design chain (the readable report's lines), the
/// figure `figure_svg` (an SVG document, as the plot module draws it), a table of the scenarios,
/// and the config's text with its --set overrides.
std::string to_html(const Report& report, const std::string& figure_svg);
/// One row of a sweep as JSON: the swept keys' values (`keys`, in order), then the verdict, the
/// exit code, the horizons, the nominal metrics and the reason.
nlohmann::ordered_json sweep_row_json(const std::vector<std::string>& keys, const SweepRow& row, int exit_code);
/// The traces as the long-format CSV of docs/design.md §4.
std::string to_csv(const ClosedLoopReport& report);

/// `text` as one CSV field: quoted when it holds a comma, a quote or a line break (which
/// becomes a space).
std::string csv_field(const std::string& text);
/// A number in the shortest form that reads back exactly, or "" when unset.
std::string csv_optional(const std::optional<int>& v);
std::string csv_optional(const std::optional<double>& v);

/// mpctune compare: one row per config, each a `tune` report (command "tune"): the config,
/// its name, verdict, exit code, requested poles, horizons, weights and the nominal scenario's
/// metrics, and the reason of a failure. The text is a table with a line per config; the CSV
/// has the same columns as the JSON rows.
std::string compare_text(const std::vector<Report>& reports, int exit_code);
std::string compare_csv(const std::vector<Report>& reports);
nlohmann::ordered_json compare_json(const std::vector<Report>& reports, int exit_code);

}  // namespace mpctune::cli
