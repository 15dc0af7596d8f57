#include "compare.hpp"

#include <algorithm>
#include <iostream>
#include <optional>

#include "input.hpp"
#include "mpctune/config/config.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/study/study.hpp"
#include "output.hpp"
#include "plot.hpp"
#include "report.hpp"

namespace mpctune::cli {

void check_compare_configs(const std::vector<std::string>& configs) {
  if (configs.size() < 2) {
    throw Error(ErrorKind::kInvalidInput, "CONFIG", std::to_string(configs.size()) + " config",
                "at least two configs to compare");
  }
  const auto from_stdin = std::count(configs.begin(), configs.end(), "-");
  if (from_stdin > 1) {
    throw Error(ErrorKind::kInvalidInput, "CONFIG", "- (standard input) " + std::to_string(from_stdin) + " times",
                "at most one config from standard input");
  }
}

int run_compare_command(const CompareOptions& o) {
  // Every config is loaded first, so that a broken one stops the command before any tuning.
  std::vector<LoadedConfig> loaded;
  std::vector<Report> reports(o.configs.size());
  for (std::size_t i = 0; i < o.configs.size(); ++i) {
    reports[i].command = "tune";
    reports[i].config_file = config_name(o.configs[i]);
    loaded.push_back(load_config(reports[i].config_file, read_config_file(o.configs[i]), {}));
    expect_no_schedule(loaded.back(), "compare");
  }
  if (!o.plot.empty()) {
    for (const LoadedConfig& c : loaded) {
      if (c.config.shift.has_value() != loaded.front().config.shift.has_value()) {
        throw Error(ErrorKind::kInvalidInput, "--plot",
                    "configs with a shift (speeds in rpm) and without (outputs in their own units)",
                    "configs whose outputs share a unit: all with a shift section or all without one");
      }
    }
  }
  int worst = kSuccess;
  for (std::size_t i = 0; i < reports.size(); ++i) {
    try {
      static_cast<Study&>(reports[i]) = run_study(StudyCommand::kTune, loaded[i].config, false);
    } catch (const Error& e) {
      throw locate(e, loaded[i].source);
    }
    reports[i].exit_code = exit_code(reports[i].verdict);
    worst = std::max(worst, reports[i].exit_code);
  }

  if (!o.quiet && o.json != "-" && o.csv != "-") std::cout << compare_text(reports, worst) << std::flush;
  if (!o.plot.empty()) {
    // The configs that reached the closed loop, each named by its config's name, with its place
    // in the list where two share a name.
    std::vector<OverlayDesign> designs;
    std::string failed, missing;
    for (std::size_t i = 0; i < reports.size(); ++i) {
      const Report& r = reports[i];
      const std::string& name = r.config->name;
      const bool shared = std::count_if(reports.begin(), reports.end(),
                                        [&](const Report& other) { return other.config->name == name; }) > 1;
      const std::string label = shared ? name + " (" + std::to_string(i + 1) + ")" : name;
      if (!r.closed_loop) {
        missing += (missing.empty() ? "; not simulated: " : ", ") + label;
        continue;
      }
      designs.push_back({&r, label});
      if (!r.failure.empty()) failed += (failed.empty() ? "; failed: " : ", ") + label;
    }
    const auto passed =
        std::count_if(reports.begin(), reports.end(), [](const Report& r) { return r.failure.empty(); });
    const std::string title = "compare: the nominal runs of " + std::to_string(reports.size()) + " configs, " +
                              std::to_string(passed) + " pass" + failed + missing;
    if (!designs.empty()) write_overlay(o.plot, designs, title);
  }
  if (!o.csv.empty()) write_output(o.csv, compare_csv(reports));
  if (!o.json.empty()) write_output(o.json, compare_json(reports, worst).dump(2) + "\n");
  for (const Report& r : reports) {
    if (!r.failure.empty()) std::cerr << "mpctune: fail: " << r.config_file << ": " << r.failure << "\n";
  }
  return worst;
}

}  // namespace mpctune::cli
