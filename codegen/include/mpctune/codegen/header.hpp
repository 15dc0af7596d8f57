// mpctune::codegen: the C gain header of docs/design.md §6 (docs/header.md), rendered from a
// typed artifact (what the study decided, not the config's YAML) by a {fmt} template that reads
// like its output, with literals that read back exactly and no timestamp or absolute path.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mpctune/codegen/identifier.hpp"
#include "mpctune/core/design.hpp"
#include "mpctune/core/plant.hpp"
#include "mpctune/core/poles.hpp"
#include "mpctune/core/simulation.hpp"

namespace mpctune {

/// One simulated scenario as the header's banner states it.
struct SimulatedSummary {
  std::string scenario;
  double overshoot = 0.0;
  std::optional<double> settling_time_s;
  double peak_torque_Nm = 0.0;
  std::optional<double> diverged_at_s;  ///< a run that diverged: no metrics above
};

/// Everything a gain header holds, typed.
struct GainArtifact {
  std::string name;    ///< the design's name
  std::string prefix;  ///< the symbols' prefix (header.prefix; is_symbol_prefix holds)
  /// The plant: a shaft's inertia [kg m^2] and damping [N m s/rad], or a model (both unset).
  std::optional<double> inertia_kgm2, damping_Nms;
  DiscretePlant discrete;
  std::optional<TransientSpec> spec;        ///< unset when the poles were given directly
  std::optional<double> settling_band_rpm;  ///< the band as given in rpm, if it was
  Poles poles;                              ///< the requested closed-loop poles
  int prediction_horizon = 0;
  int control_horizon = 0;
  Eigen::VectorXd q, r;        ///< the weights' diagonals
  double gain_residual = 0.0;  ///< ||Kx - K_ackermann||_inf
  MpcGain gain;
  std::optional<Eigen::RowVectorXd> observer_gain;  ///< L, with its contraction |1 - L Ed|
  std::optional<double> observer_contraction;
  std::vector<SimulatedSummary> simulated;
  bool float_scalar = true;  ///< header.scalar: float, else double
  bool calibration = false;  ///< header.storage: calibration: the parameters in a struct, not macros
  std::string section;       ///< header.section: the calibration struct's linker section
  bool big_endian = false;   ///< header.byte_order: big, the ECU's byte order the A2L states
  /// The drive's limits (actuator:) the design keeps: P_TORQUE_MIN, P_TORQUE_MAX and
  /// P_TORQUE_RATE, and the calibration struct's; infinite: MPCTUNE_RT_NO_LIMIT.
  TorqueLimits limits;
};

/// The config the header came from, for its banner: the file's base name, its bytes and the
/// --set arguments the run applied to it (for the fingerprint and the regenerate line).
struct HeaderSource {
  std::string file_name;
  std::string text;
  /// The header's own base name: with storage: calibration the header names the source file
  /// (calibration_source_name) and the source file includes the header by it.
  std::string header_file;
  std::vector<std::string> overrides;  ///< --set KEY=VALUE, in order
};

/// The fingerprint of the effective config: FNV-1a 64 of the file's bytes followed, for each
/// --set argument in order, by a NUL byte and the argument (a config holds no NUL byte, so two
/// sources with other bytes or other arguments differ).
std::string source_fingerprint(const HeaderSource& source);

/// What the artifacts' comments name as their source: "c.yaml", or "c.yaml --set 'K=V' ..."
/// with each argument single-quoted for a shell ('"'"' for a quote inside), every character
/// outside printable ASCII as _ and */ as * / (a comment may hold neither).
std::string source_command(const HeaderSource& source);

/// The header's format version, P_FORMAT: 3 since mpctune_params holds the torque and rate
/// limits and the estimator (2 had one symmetric torque limit; 1, before P_FORMAT and
/// P_PARAMS, had neither). The runtime reads one format (MPCTUNE_RT_FORMAT_VERSION); the
/// study's build of the runtime checks at compile time that the two are equal.
inline constexpr int kHeaderFormat = 3;

/// A file name as a comment may hold it: `*`, `\` and every character outside printable ASCII
/// become `_`.
std::string comment_safe(std::string name);

/// FNV-1a 64 of `text` as 16 lower-case hex digits.
std::string fingerprint(const std::string& text);

/// The value the header emits for `value`, as its literal reads back in the header's scalar:
/// `value` rounded to the nearest float, or `value` itself for double. Throws
/// Error(kInvalidInput) naming header.scalar for NaN, Inf, or a value a float cannot hold
/// (beyond FLT_MAX, or nonzero below FLT_MIN).
double emitted_value(double value, bool float_scalar);

/// A C literal of emitted_value(value): 9 significant digits and an f suffix for float, 17
/// digits for double (both read back exactly), always with a decimal point or an exponent.
std::string c_literal(double value, bool float_scalar);

/// The whole header text.
std::string render_header(const GainArtifact& artifact, const HeaderSource& source);

/// One point of a gain schedule: its name (a C identifier) and what its header would hold.
struct PointArtifact {
  std::string name;
  GainArtifact artifact;
};

/// The header of a gain schedule (docs/header.md, "Schedules"): the sizes, P_POINTS and an
/// index macro P_POINT_<NAME> per point, and per-point tables (P_KY_TABLE, P_KX_TABLE,
/// P_AD_TABLE, P_BD_TABLE, P_ED_TABLE, and P_L_TABLE with an observer) in the points' order.
/// The points share the prefix, the scalar, the sample time and the plant's order.
std::string render_schedule_header(const std::vector<PointArtifact>& points, const HeaderSource& source);

/// With storage: calibration, the run id that the header, its source file, the A2L and the DCM
/// carry: the low 32 bits of the FNV-1a 64 fingerprint of the prefix, the section, the version
/// and the values, as the C literal 0x........UL. The source file does not compile beside a
/// header of another id. Deterministic: the same values give the same id.
std::string calibration_run_id(const GainArtifact& artifact);

/// The source file that goes with a header of storage: calibration: FILE.h gives FILE.c (any
/// other name gets .c appended).
std::string calibration_source_name(const std::string& header_file);

/// With storage: calibration, the source file that defines P_CALIBRATION, the runtime's whole
/// mpctune_params with the header's values, in the linker section header.section.
std::string render_calibration_source(const GainArtifact& artifact, const HeaderSource& source);

}  // namespace mpctune
