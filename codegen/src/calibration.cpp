#include "mpctune/codegen/calibration.hpp"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <iterator>
#include <utility>

#include <fmt/format.h>

#include "mpctune/core/version.hpp"

namespace mpctune {

namespace {

/// Byte offsets of mpctune_params' fields (runtime/mpctune_runtime.h), in order: format, n, kx,
/// ky, ad, bd, ed, observer_gain, use_observer, sample_time_s, torque_min_Nm, torque_max_Nm,
/// torque_rate_max_Nm_per_s, measured, cm, estimator_gain, estimator_start; and the size last.
std::vector<std::size_t> params_offsets(bool float_scalar) {
  const std::size_t real = float_scalar ? 4 : 8, max_n = kMaxPlantOrder;
  const std::vector<std::pair<std::size_t, std::size_t>> fields = {// size, alignment
                                                                   {4, 4},
                                                                   {4, 4},
                                                                   {real * (max_n + 1), real},
                                                                   {real, real},
                                                                   {real * max_n * max_n, real},
                                                                   {real * max_n, real},
                                                                   {real * max_n, real},
                                                                   {real * max_n, real},
                                                                   {4, 4},
                                                                   {real, real},
                                                                   {real, real},
                                                                   {real, real},
                                                                   {real, real},
                                                                   {4, 4},
                                                                   {real * max_n * max_n, real},
                                                                   {real * (max_n + 1) * max_n, real},
                                                                   {real * max_n * (max_n + 1), real}};
  std::vector<std::size_t> out;
  std::size_t at = 0;
  for (const auto& [size, align] : fields) {
    at = (at + align - 1) / align * align;
    out.push_back(at);
    at += size;
  }
  out.push_back((at + real - 1) / real * real);  // the struct's size: a multiple of its alignment
  return out;
}

}  // namespace

std::size_t params_size(bool float_scalar) { return params_offsets(float_scalar).back(); }

std::vector<CalibrationParameter> calibration_parameters(const GainArtifact& a) {
  const bool shaft = a.inertia_kgm2.has_value();
  const auto emitted = [&](double v) { return emitted_value(v, a.float_scalar); };
  // In calibration storage the values are fields of P_CALIBRATION, else the macros.
  const auto name = [&](const char* macro, const char* field) {
    return a.calibration ? a.prefix + "_CALIBRATION." + field : a.prefix + "_" + macro;
  };
  const std::string per = shaft ? "Nm s/rad" : "Nm/unit";  // N m per rad/s, or per model unit
  const std::vector<std::size_t> at = params_offsets(a.float_scalar);
  const double most = a.float_scalar ? static_cast<double>(FLT_MAX) : DBL_MAX;
  std::vector<CalibrationParameter> out;
  const auto add = [&](const char* macro, const char* field, const char* description, const std::string& unit,
                       const Eigen::RowVectorXd& values, bool array, std::size_t offset) {
    out.push_back({name(macro, field), description, unit, values.unaryExpr(emitted), array, offset, -most, most});
  };
  add("KY", "ky", "reference gain KY of eq. 12", per, Eigen::RowVectorXd::Constant(1, a.gain.Ky), false, at[3]);
  add("KX", "kx", "state gain KX of eq. 12 on [x_k - x_(k-1); y_k]", per, a.gain.Kx, true, at[2]);
  if (a.observer_gain) {
    add("OBSERVER_GAIN", "observer_gain", "disturbance observer gain L of eq. 18", per, *a.observer_gain, true, at[7]);
    // eq. 21: |1 - L Ed| < 1, for a first-order plant 0 < L < 2 / Ed, an open interval: the
    // limits are the scalar's values strictly inside it, its smallest normal value and the
    // largest below 2 / Ed (both ends would leave the estimate without contraction).
    if (a.discrete.order() == 1 && a.discrete.Ed(0) > 0.0) {
      const double bound = 2.0 / emitted(a.discrete.Ed(0));
      double upper = emitted(bound);
      while (upper >= bound) {
        upper = a.float_scalar ? static_cast<double>(std::nextafter(static_cast<float>(upper), 0.0f))
                               : std::nextafter(upper, 0.0);
      }
      out.back().lower = a.float_scalar ? static_cast<double>(FLT_MIN) : DBL_MIN;
      out.back().upper = upper;
    }
  }
  if (a.calibration) {  // the drive's limits; none is the scalar's largest value (MPCTUNE_RT_NO_LIMIT)
    const auto value = [&](double limit) { return std::clamp(limit, -most, most); };
    add("", "torque_min_Nm", "least applied torque", "Nm", Eigen::RowVectorXd::Constant(1, value(a.limits.low_Nm)),
        false, at[10]);
    add("", "torque_max_Nm", "largest applied torque", "Nm", Eigen::RowVectorXd::Constant(1, value(a.limits.high_Nm)),
        false, at[11]);
    add("", "torque_rate_max_Nm_per_s", "largest change of the applied torque per second", "Nm/s",
        Eigen::RowVectorXd::Constant(1, value(a.limits.rate_Nm_per_s)), false, at[12]);
    out.back().lower = a.float_scalar ? static_cast<double>(FLT_MIN) : DBL_MIN;  // above 0, as mpctune_start asks
  }
  return out;
}

std::string value_text(double value, bool float_scalar) {
  std::string text = c_literal(value, float_scalar);
  if (float_scalar) text.pop_back();  // the f
  return text;
}

std::string render_dcm(const GainArtifact& a, const HeaderSource& source) {
  std::string out = fmt::format(
      "* DCM calibration data of {}, generated by mpctune {} from {} (FNV-1a 64 fingerprint {}).\n"
      "* The values read back to the header's literals in {}.{}\n"
      "\nKONSERVIERUNG_FORMAT 2.0\n",
      a.prefix, MPCTUNE_VERSION, source_command(source), source_fingerprint(source),
      a.float_scalar ? "float" : "double",
      a.calibration ? " Run id " + calibration_run_id(a) + ", as in the header and its source file." : "");
  for (const CalibrationParameter& p : calibration_parameters(a)) {
    std::vector<std::string> values;
    for (const double v : p.values) values.push_back(value_text(v, a.float_scalar));
    const std::string head =
        p.array ? fmt::format("FESTWERTEBLOCK {} {}", p.name, values.size()) : "FESTWERT " + p.name;
    fmt::format_to(std::back_inserter(out), "\n{}\n   LANGNAME \"{}\"\n   EINHEIT_W \"{}\"\n", head, p.description,
                   p.unit);
    // A block's values on WERT lines of at most kDcmValuesPerLine, as calibration tools export them.
    for (std::size_t at = 0; at < values.size(); at += kDcmValuesPerLine) {
      const auto first = values.begin() + static_cast<std::ptrdiff_t>(at);
      const auto last = values.begin() + static_cast<std::ptrdiff_t>(std::min(values.size(), at + kDcmValuesPerLine));
      fmt::format_to(std::back_inserter(out), "   WERT {}\n", fmt::join(first, last, " "));
    }
    out += "END\n";
  }
  return out;
}

std::string render_a2l(const GainArtifact& a, const HeaderSource& source) {
  const char* type = a.float_scalar ? "FLOAT32_IEEE" : "FLOAT64_IEEE";
  const std::string layout = a.float_scalar ? "RL_FLOAT32" : "RL_FLOAT64";
  const std::vector<CalibrationParameter> parameters = calibration_parameters(a);
  std::string out = fmt::format(
      "/* ASAP2 description of the calibration parameters of {0}, generated by mpctune {1} from {2}\n"
      "   (FNV-1a 64 fingerprint {3}). Addresses are 0 until `mpctune a2l --elf ECU.elf --a2l FILE`\n"
      "   fills them in; each SYMBOL_LINK names {0}_CALIBRATION and the field's offset. Run id {8}, as in\n"
      "   the header and its source file. */\n"
      "ASAP2_VERSION 1 71\n"
      "/begin PROJECT {0} \"mpctune calibration of {4}\"\n"
      "  /begin MODULE {0} \"the const volatile {0}_CALIBRATION in section {5}\"\n"
      "    /begin MOD_COMMON \"\"\n"
      "      BYTE_ORDER {9}\n"
      "      ALIGNMENT_FLOAT32_IEEE 4\n"
      "      ALIGNMENT_FLOAT64_IEEE 8\n"
      "    /end MOD_COMMON\n"
      "    /begin RECORD_LAYOUT {6}\n"
      "      FNC_VALUES 1 {7} COLUMN_DIR DIRECT\n"
      "    /end RECORD_LAYOUT\n",
      a.prefix, MPCTUNE_VERSION, source_command(source), source_fingerprint(source), a.name, a.section, layout, type,
      calibration_run_id(a), a.big_endian ? "MSB_FIRST" : "MSB_LAST");
  // One COMPU_METHOD per unit, named after it: IDENTICAL, the value is the physical value.
  std::vector<std::string> units;
  for (const CalibrationParameter& p : parameters) {
    if (std::find(units.begin(), units.end(), p.unit) == units.end()) units.push_back(p.unit);
  }
  const auto method = [&](const std::string& unit) {
    std::string name = "CM_";
    for (const char ch : unit) name += std::isalnum(static_cast<unsigned char>(ch)) != 0 ? ch : '_';
    return name;
  };
  const char* format = a.float_scalar ? "%11.9" : "%19.17";
  for (const std::string& unit : units) {
    fmt::format_to(std::back_inserter(out),
                   "    /begin COMPU_METHOD {} \"{}\"\n      IDENTICAL \"{}\" \"{}\"\n    /end COMPU_METHOD\n",
                   method(unit), unit, format, unit);
  }
  for (const CalibrationParameter& p : parameters) {
    const std::string kind = p.array ? "VAL_BLK" : "VALUE";
    fmt::format_to(std::back_inserter(out), "    /begin CHARACTERISTIC {} \"{}\"\n      {} 0x00000000 {} 0 {} {} {}\n",
                   p.name, p.description, kind, layout, method(p.unit), value_text(p.lower, false),
                   value_text(p.upper, false));
    if (p.array) fmt::format_to(std::back_inserter(out), "      MATRIX_DIM {} 1 1\n", p.values.size());
    fmt::format_to(std::back_inserter(out), "      SYMBOL_LINK \"{}_CALIBRATION\" {}\n    /end CHARACTERISTIC\n",
                   a.prefix, p.offset);
  }
  return out + "  /end MODULE\n/end PROJECT\n";
}

}  // namespace mpctune
