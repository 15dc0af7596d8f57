// The YAML configuration of docs/design.md §5, read and checked (docs/config.md).
#pragma once

#include <optional>
#include <string>

#include <Eigen/Dense>

#include "mpctune/core/design.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/shift.hpp"
#include "mpctune/core/simulation.hpp"
#include "mpctune/tuner/tuner.hpp"
#include "yaml_reader.hpp"

namespace mpctune::cli {

struct Config {
  std::string name;            ///< C identifier, at most 31 characters
  DesignInputs design;         ///< plant, sample time and spec, ready for mpctune::design
  bool shaft = false;          ///< the plant was given as inertia and damping
  double inertia = 0.0;        ///< [kg m^2], when shaft
  double damping = 0.0;        ///< [N m s/rad], when shaft
  std::optional<double> settling_band_rpm;  ///< the band as given in rpm, if it was
  std::optional<GearShift> shift;
  std::optional<double> sync_tolerance_rpm;
  std::optional<int> prediction_horizon;
  int control_horizon = 1;
  std::optional<Eigen::VectorXd> weights_q;  ///< Np entries
  std::optional<Eigen::VectorXd> weights_r;  ///< Nc entries (a scalar R is r I)
  double pole_tolerance = 1.0e-3;
  TunerOptions tuner;  ///< the tuner: section (defaults: nlopt, balanced, r = 1)
  double overshoot_tolerance = 0.005;          ///< verify.overshoot_tolerance
  std::optional<double> settling_tolerance_s;  ///< verify.settling_tolerance_s (default: T)
  std::optional<Eigen::RowVectorXd> observer_gain;  ///< observer.gain (n entries)
  std::optional<double> observer_pole;              ///< observer.pole
  std::optional<double> step_initial, step_target;  ///< step: (models without a shift)
  double duration_s = 2.0;                          ///< simulation.duration_s
  int substeps = 20;                                ///< simulation.substeps
  std::vector<Scenario> scenarios;                  ///< simulation.scenarios (see defaults)
  bool header_float = true;                         ///< header.scalar: float (default) or double
};

/// The scenarios to run: the configured ones, or nominal, the paper's disturbance, and (with
/// an observer section) the paper's disturbance with the observer. A scenario named "nominal"
/// always comes first; it decides the verdict.
std::vector<Scenario> scenarios_to_run(const Config& config);

/// Reads `text` as the config in `file` (the name used in messages). Throws Error of kind
/// kInvalidInput with "file:line: key: got ...; expected ..." for any problem.
/// The reader keeps the line of every key so that errors found later (in core) can be placed.
Config parse_config(const std::string& text, YamlReader& reader);

/// Prefixes an Error raised by core for this config with "file:line: " (the line of the key
/// the message names) and returns it.
Error locate(const Error& error, const YamlReader& reader);

}  // namespace mpctune::cli
