// mpctune::config: the YAML configuration of docs/design.md §5, read and checked into a typed
// Config (docs/config.md), with the line of every key kept for messages. yaml-cpp stays behind
// this header.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mpctune/core/design.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/shift.hpp"
#include "mpctune/core/simulation.hpp"
#include "mpctune/tuner/tuner.hpp"

namespace mpctune {

/// The robustness: section (docs/config.md, docs/design.md §2.12): what tune, verify and sim
/// check beyond the nominal plant.
/// Most Monte Carlo samples of one robustness study: each is a closed-loop run kept in memory
/// for the statistics (about 40 us and 150 bytes each, so 4 s and 15 MB at the limit).
inline constexpr int kMaxRobustnessSamples = 100000;

struct RobustnessOptions {
  int samples = 100;       ///< Monte Carlo samples (0: the corners and the margins only; at most kMaxRobustnessSamples)
  std::uint32_t seed = 1;  ///< the samples' random numbers follow from (seed, sample index)
  double inertia = 0.0;    ///< J varies uniformly in [1 - inertia, 1 + inertia] J, in [0, 1)
  double damping = 0.0;    ///< b likewise, in [0, 1)
  int delay_samples = 0;   ///< 0 or 1: the torque applied one sample late
  double noise_std = 0.0;  ///< measurement noise on y (output units, rad/s for the shaft)
  bool float32 = false;    ///< run the samples' controller in float whatever header.scalar
  bool corners = true;     ///< also run the 2^k corners of the inertia/damping box
  bool require = false;    ///< tune and verify fail (exit 5) unless every run meets the spec
};

struct SchedulePoint;

/// spec.extra_poles: what places the poles beyond the dominant pair (plants of order above 1).
enum class ExtraPolePolicy { kDefault, kPlant, kWeights, kGiven };

/// The shortest default run (simulation.duration_s) [s]; a spec's run is at least twice its
/// settling time.
inline constexpr double kDefaultDuration = 2.0;
/// The longest settling time a spec may ask, in samples (a longer one is a typing error, such as
/// milliseconds written for seconds, or a run no simulation should take).
inline constexpr int kMaxSettlingSamples = 1000;

/// The default of mpc.horizon_bound (docs/config.md).
inline constexpr int kDefaultHorizonBound = 60;

struct Config {
  std::string name;                         ///< C identifier, at most 31 characters
  DesignInputs design;                      ///< plant, sample time and spec, ready for mpctune::design
  bool shaft = false;                       ///< the plant was given as inertia and damping
  double inertia = 0.0;                     ///< [kg m^2], when shaft
  double damping = 0.0;                     ///< [N m s/rad], when shaft
  std::optional<double> settling_band_rpm;  ///< the band as given in rpm, if it was
  ExtraPolePolicy extra_pole_policy = ExtraPolePolicy::kDefault;  ///< as written (kGiven: design.extra_poles)
  /// The closed_loop rule at N_c = 1 searches the dominant pair and the weights place the other
  /// poles (spec.extra_poles: weights, or its default there; the plant has order above 1).
  bool extra_poles_by_weights = false;
  std::optional<GearShift> shift;
  std::optional<double> sync_tolerance_rpm;
  std::optional<int> prediction_horizon;  ///< unset with auto (or without an mpc: section)
  /// mpc.prediction_horizon: auto: tune takes the smallest Np (from Nc up to kMaxHorizonSearch)
  /// at which the weights reproduce the gain.
  bool auto_prediction_horizon = false;
  int control_horizon = 1;
  /// mpc.horizon_bound: the closed_loop rule at N_c = 1 chooses among the designs that diagonal
  /// weights realize at some Np up to this (the gentlest of them; auto then takes the smallest Np
  /// that realizes it).
  int horizon_bound = kDefaultHorizonBound;
  std::optional<Eigen::VectorXd> weights_q;  ///< Np entries
  std::optional<Eigen::VectorXd> weights_r;  ///< Nc entries (a scalar R is r I)
  double pole_tolerance = 1.0e-3;
  TunerOptions tuner;                               ///< the tuner: section (defaults: nlopt, balanced, r = 1)
  double overshoot_tolerance = 0.005;               ///< verify.overshoot_tolerance
  std::optional<double> settling_tolerance_s;       ///< verify.settling_tolerance_s (default: T)
  std::optional<Eigen::RowVectorXd> observer_gain;  ///< observer.gain (n entries)
  std::optional<double> observer_pole;              ///< observer.pole
  std::optional<ActuatorLimits> actuator;           ///< actuator: the drive's limits
  std::optional<double> step_initial, step_target;  ///< step: (models without a shift)
  double duration_s =
      kDefaultDuration;             ///< simulation.duration_s (default: the longer of 2 s and twice the settling time)
  std::vector<Scenario> scenarios;  ///< simulation.scenarios (see defaults)
  bool header_float = true;         ///< header.scalar: float (default) or double
  /// header.prefix, or the name in upper case: the prefix of every emitted C symbol. A given
  /// prefix is checked when the config is read (is_symbol_prefix); the default one by the
  /// commands that emit symbols (tune), since a name may be longer than a prefix.
  std::string header_prefix;
  bool header_prefix_given = false;
  bool header_calibration = false;              ///< header.storage: calibration (else define, the default)
  std::string header_section;                   ///< header.section (calibration only; kDefaultCalibrationSection)
  bool header_big_endian = false;               ///< header.byte_order: big (the A2L's BYTE_ORDER), else little
  std::optional<RobustnessOptions> robustness;  ///< the robustness: section, when present
  /// The schedule: section (docs/config.md), its points in the file's order; empty without one.
  /// A point's own config has no schedule.
  std::vector<SchedulePoint> schedule;
};

/// The scenarios to run: the configured ones, or nominal, the paper's disturbance, and (with
/// an observer section) the paper's disturbance with the observer. A scenario named "nominal"
/// always comes first; it decides the verdict.
std::vector<Scenario> scenarios_to_run(const Config& config);

/// A value given on the command line for a key of the config, `--set KEY=VALUE`: the key path
/// ("spec.overshoot", "plant.A[0][1]", "tuner.backend") and the value as YAML text ("0.2",
/// "[0.5, 0.1]", "ipopt"). It replaces the file's value, or adds the key (and the sections above
/// it) where the file has none; the result is read and checked as if the file held it.
struct Override {
  std::string key;
  std::string value;
};

/// Where each key of a config file is: the file's name and the 1-based line of every key path
/// read ("plant.A[1]", "simulation.scenarios.nominal.noise_std", ...), and which keys came
/// from the command line instead (Override).
class SourceMap {
 public:
  explicit SourceMap(std::string file = "") : file_(std::move(file)) {}
  /// True when `path` is an overridden key or lies below one.
  bool overridden(const std::string& path) const;
  void record_override(const std::string& key) { overrides_.push_back(key); }
  /// The line of `path`, or of its nearest recorded parent; the first key's line if none.
  int line_of(std::string path) const;
  const std::string& file() const { return file_; }
  /// The overridden key paths, in order.
  const std::vector<std::string>& overrides() const { return overrides_; }
  /// Every recorded key path with its line.
  const std::map<std::string, int>& lines() const { return lines_; }
  void record(const std::string& path, int line) { lines_.emplace(path, line); }
  /// The line of `path` itself, if it was recorded.
  std::optional<int> recorded(const std::string& path) const;

 private:
  std::string file_;
  std::map<std::string, int> lines_;
  std::vector<std::string> overrides_;
};

/// True when the key path `path` is `key` or lies below it ("spec.poles[1]" within "spec.poles").
bool key_path_within(const std::string& path, const std::string& key);

/// Where an error about an overridden key is placed instead of a file and line.
inline constexpr const char* kOverrideSource = "--set";

/// One operating point of a schedule: the top-level config with the point's shift, plant
/// (a shaft's inertia and damping), spec and mpc keys in place of the top level's, read by the
/// same readers as a file holding those values at its top level would be.
struct SchedulePoint {
  std::string name;  ///< a C identifier, unique in the schedule (also in upper case)
  std::string path;  ///< "schedule[i]": what the point's errors are about
  Config config;     ///< the design of this point alone (its name and header are the top level's)
  SourceMap source;  ///< the line of each of its keys: the point's own, or the inherited one's
};

/// Places an error about a field of a schedule point's config (one that the study raised) as
/// locate() does with the point's SourceMap, about the field under the point ("schedule[1].spec.overshoot").
Error locate(const Error& error, const SchedulePoint& point);

struct LoadedConfig {
  Config config;
  SourceMap source;
};

/// Reads `text` as the config in `file` (the name used in messages), the whole file, every
/// section. Throws Error of kind kInvalidInput with "file:line: key: got ...; expected ..." for
/// any problem.
LoadedConfig load_config(const std::string& file, const std::string& text, const std::vector<Override>& overrides = {});

/// Reads "KEY=VALUE" (the text of a --set option) as an Override; throws Error about `--set`
/// when there is no '=' or the key is empty.
Override parse_override(const std::string& text);

/// Places an error about a field of this config (one that core or the study raised) at the
/// line of that field, or of its nearest recorded parent, or at "--set" for an overridden key;
/// an error already placed stays.
Error locate(const Error& error, const SourceMap& source);

/// Refuses a config with a schedule: section for `command`, a command that runs one design per
/// config (sweep, compare): an Error about `schedule`, placed at its line.
void expect_no_schedule(const LoadedConfig& loaded, const std::string& command);

/// Largest config file read, in bytes (docs/config.md).
inline constexpr std::size_t kMaxConfigBytes = 1 << 20;

/// What a number field expects, in messages.
inline constexpr const char* kDecimalExpected = "a finite decimal number such as 0.5 or 1e-3";

/// Strict decimal: [-+]digits[.digits][e[-+]digits] without leading zeros, finite. The rule for
/// every number mpctune reads, in a config or on the command line. On failure returns nullopt
/// and sets *why to a parenthesized reason (or "").
std::optional<double> parse_decimal(const std::string& text, std::string* why);

/// Strict whole number: [-+]digits without leading zeros, within [lowest, highest]. The rule for
/// every whole number mpctune reads: config values, sweep counts, --set indexes, --jobs. On
/// failure returns nullopt and sets *why to a parenthesized reason (or "").
std::optional<long long> parse_whole(const std::string& text, long long lowest, long long highest, std::string* why);

}  // namespace mpctune
