// mpctune::codegen: the calibratable parameters of a gain header (docs/header.md,
// "Calibration data"), once, and the DAMOS DCM file of their values that calibration tools
// import.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mpctune/codegen/header.hpp"

namespace mpctune {

/// One parameter a calibration engineer may change, named as the C symbol that holds it.
struct CalibrationParameter {
  std::string name;           ///< P_KY (macros) or P_CALIBRATION.ky (calibration storage)
  std::string description;    ///< what it is, in a few words
  std::string unit;           ///< its physical unit
  Eigen::RowVectorXd values;  ///< as the header emits them (emitted_value)
  bool array = false;         ///< a block of values (else one value)
  /// Calibration storage: the field's byte offset in P_CALIBRATION, with the natural alignment
  /// of gcc and clang on 32- and 64-bit targets (int and the enum 4 bytes, each scalar aligned
  /// to its size).
  std::size_t offset = 0;
  /// The range a calibration tool keeps the value in: the stability range where one is known
  /// (the observer gain of a first-order plant, eq. 21), else the scalar's range.
  double lower = 0.0, upper = 0.0;
};

/// The size of the runtime's mpctune_params in bytes, by the layout rule of `offset`.
std::size_t params_size(bool float_scalar);

/// The calibratable parameters of `artifact`, in the header's order: KY, KX, the observer gain
/// (with an observer) and, in calibration storage, the torque limits and the rate limit.
std::vector<CalibrationParameter> calibration_parameters(const GainArtifact& artifact);

/// The text of a value as the header writes it, without the f suffix of a float header: it
/// reads back to the header's literal exactly in the header's scalar.
std::string value_text(double value, bool float_scalar);

/// The most values on one WERT line of a DCM block.
inline constexpr std::size_t kDcmValuesPerLine = 6;

/// The DAMOS DCM file (KONSERVIERUNG_FORMAT 2.0) of the calibratable parameters: FESTWERT for
/// one value, FESTWERTEBLOCK for a block (its values on WERT lines of at most
/// kDcmValuesPerLine), each with its unit (EINHEIT_W). No timestamp.
std::string render_dcm(const GainArtifact& artifact, const HeaderSource& source);

/// The ASAP2 1.71 description of the calibratable parameters (calibration storage only): one
/// CHARACTERISTIC each (VALUE, or VAL_BLK with MATRIX_DIM), named as its C symbol, at address 0
/// until `mpctune a2l` fills it in, with a SYMBOL_LINK to P_CALIBRATION and the field's
/// offset; a RECORD_LAYOUT for the header's scalar; a COMPU_METHOD per unit.
std::string render_a2l(const GainArtifact& artifact, const HeaderSource& source);

}  // namespace mpctune
