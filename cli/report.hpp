// What a command found, as a readable report or as the JSON object of docs/design.md §4.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "closed_loop.hpp"
#include "config.hpp"
#include "format.hpp"
#include "mpctune/core/design.hpp"
#include "mpctune/tuner/tuner.hpp"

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

struct Report {
  std::string command;                 ///< design | tune | verify | sim | poles
  std::string config_file;             ///< as given on the command line ("" for poles)
  std::optional<Config> config;
  std::optional<TransientSpec> spec;   ///< the transient spec used (poles command, or config)
  std::optional<SecondOrder> second_order;
  Poles poles;                         ///< requested closed-loop poles (all n + 1 with a plant)
  std::optional<double> sample_time_s;
  std::optional<Design> design;
  std::optional<MpcCheck> mpc;         ///< verify: the config's weights; tune: the tuner's
  std::optional<TunerResult> tuning;   ///< tune only
  std::optional<ClosedLoopReport> closed_loop;  ///< tune, verify and sim
  /// tune --header with header.scalar: float: the closed loop again with the gains rounded.
  struct FloatCheck {
    double pole_distance = 0.0;  ///< of eig(At - Bt float(Kx)) from the requested poles
    ClosedLoopReport closed_loop;
  };
  std::optional<FloatCheck> float_check;
  std::string header_text;  ///< tune --header: what is written when the verdict is pass
  int exit_code = 0;
  std::string failure;                 ///< why the verdict is "fail" (empty on pass)
};

nlohmann::ordered_json to_json(const Report& report);
std::string to_text(const Report& report);

}  // namespace mpctune::cli
