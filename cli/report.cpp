#include "report.hpp"

#include <algorithm>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "mpctune/core/metrics.hpp"
#include "mpctune/core/shift.hpp"
#include "mpctune/core/text.hpp"
#include "mpctune/core/version.hpp"

namespace mpctune::cli {
namespace {

using Json = nlohmann::ordered_json;

Json vector_json(const Eigen::MatrixXd& v) {  // a row or column vector as a list
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v.data()[i]);
  return out;
}

Json matrix_json(const Eigen::MatrixXd& m) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(vector_json(m.row(i)));
  return out;
}

Json poles_json(const Poles& poles) {
  Json out = Json::array();
  for (const Pole& p : poles) out.push_back(Json::array({p.real(), p.imag()}));
  return out;
}

template <typename T>
Json optional_json(const std::optional<T>& v) {
  return v ? Json(*v) : Json(nullptr);
}

std::string vector_text(const Eigen::MatrixXd& v, int digits = 6) { return fmt::format("[{}]", list_text(v, digits)); }

std::string matrix_text(const Eigen::MatrixXd& m) {
  std::vector<std::string> rows;
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(vector_text(m.row(i)));
  return fmt::format("[{}]", fmt::join(rows, ", "));
}

/// "q1, q3" for 0-based indices of q.
std::string weight_names(const std::vector<int>& indices) {
  std::vector<std::string> names;
  for (int i : indices) names.push_back(fmt::format("q{}", i + 1));
  return fmt::to_string(fmt::join(names, ", "));
}

/// "1.25 s", or "never" for a time that never came.
std::string time_text(const std::optional<double>& t_s, int digits) {
  return t_s ? fmt::format("{} s", readable(*t_s, digits)) : "never";
}

/// What rules out the chosen design at the horizon below auto's.
std::string horizon_below_text(const HorizonBelow& b) {
  const std::string at = "at Np = " + std::to_string(b.prediction_horizon) +
                         " the simplex finds no diagonal weights "
                         "for this design's gain";
  if (b.certified) {
    return at + ", and a Farkas certificate rules out any weights summing below " + readable(kCertifiedWeightBound, 2) +
           " R";
  }
  return at + (b.refuted_below > 0.0 ? ", with a Farkas certificate ruling out any weights summing below " +
                                           readable(b.refuted_below, 2) + " R"
                                     : std::string(", ending without a certificate"));
}

/// How the weights were found: mpctune's own Newton method or simplex, and the backend's
/// solves where it was asked.
std::string tuner_summary(const TunerResult& t) {
  std::string s = fmt::format("{}: {}", t.objective_balanced ? "balanced" : "residual", to_string(t.status));
  if (t.method == "newton") {
    s += fmt::format(", {} by mpctune's Newton method in {} {}",
                     t.centred        ? "the analytic centre"
                     : t.local_centre ? "a local centre"
                                      : "an exact match",
                     t.newton_iterations, t.newton_iterations == 1 ? "step" : "steps");
  } else if (t.method == "simplex") {
    s += t.status == TunerStatus::kExact ? ", a basic exact match by mpctune's simplex"
                                         : ", proven by mpctune's simplex (a Farkas certificate)";
  }
  if (t.solves > 0) {
    s += fmt::format("; {} {} iterations in {} {} ({})", t.backend, t.iterations, t.solves,
                     t.solves == 1 ? "solve" : "solves", t.solver_status);
  }
  return s;
}

/// A line of the readable report as text: the label padded to 13 columns, then the text.
std::string labelled(const ReportLine& l) { return fmt::format("{:<13}{}\n", l.label, l.text); }

/// One line of the readable report: its label and the formatted text.
template <typename... Args>
void line(std::vector<ReportLine>& out, std::string_view label, fmt::format_string<Args...> text, Args&&... args) {
  out.push_back({std::string(label), fmt::format(text, std::forward<Args>(args)...)});
}

/// The robustness: section's results as the JSON report's `robustness` object (docs/design.md
/// §4): the options, the counts, the order statistics, the inertia search and the margins; an
/// infinite margin (no crossing) is null.
Json robustness_json(const RobustnessReport& r) {
  const RobustnessOptions& o = r.options;
  const auto stats = [](const std::optional<RobustStatistics>& st) {
    if (!st) return Json(nullptr);
    return Json{{"worst_overshoot", optional_json(st->worst_overshoot)},
                {"p95_overshoot", optional_json(st->p95_overshoot)},
                {"worst_settling_time_s", optional_json(st->worst_settling_time_s)},
                {"p95_settling_time_s", optional_json(st->p95_settling_time_s)},
                {"unsettled", st->unsettled},
                {"diverged", st->diverged}};
  };
  const StabilityMargins& m = r.margins;
  return {{"samples", o.samples},
          {"seed", o.seed},
          {"inertia", o.inertia},
          {"damping", o.damping},
          {"delay_samples", o.delay_samples},
          {"noise_std", o.noise_std},
          {"scalar", r.float_scalar ? "float" : "double"},
          {"require", o.require},
          {"samples_passed", r.samples_passed},
          {"pass_fraction", o.samples > 0 ? Json(double(r.samples_passed) / o.samples) : Json(nullptr)},
          {"corners_run", r.corners.size()},
          {"corners_passed", r.corners_passed},
          {"sample_statistics", stats(r.sample_statistics)},
          {"all_statistics", stats(r.all_statistics)},
          {"inertia_error_below", optional_json(r.inertia_error_below)},
          {"inertia_error_above", optional_json(r.inertia_error_above)},
          {"gain_margin_db", optional_json(m.gain_margin_db)},
          {"phase_crossover_rad_s", optional_json(m.phase_crossover_rad_s)},
          {"phase_margin_deg", optional_json(m.phase_margin_deg)},
          {"gain_crossover_rad_s", optional_json(m.gain_crossover_rad_s)},
          {"delay_margin_s", optional_json(m.delay_margin_s)},
          {"pass", r.failure.empty()},
          {"failure", r.failure.empty() ? Json(nullptr) : Json(r.failure)}};
}

/// "20.9 dB (at 314 rad/s)", or "infinite (no crossing)".
std::string margin_text(const std::optional<double>& margin, const std::string& unit, const std::optional<double>& w) {
  if (!margin) return "infinite (no crossing)";
  return fmt::format("{}{} (at {} rad/s)", readable(*margin, 4), unit, readable(*w, 4));
}

/// The readable report's robustness block.
void robustness_lines(std::vector<ReportLine>& out, const RobustnessReport& r) {
  const RobustnessOptions& o = r.options;
  std::string what = fmt::format("{} samples (seed {}) of J ±{} %, b ±{} %", o.samples, o.seed,
                                 readable(100 * o.inertia, 4), readable(100 * o.damping, 4));
  if (o.delay_samples) what += ", the torque one sample late";
  if (o.noise_std > 0) what += fmt::format(", noise {}", readable(o.noise_std, 4));
  what += fmt::format(", in {}", r.float_scalar ? "float" : "double");
  if (o.samples > 0) {
    what += fmt::format(": {} of {} ({} %) meet the spec", r.samples_passed, o.samples,
                        readable(100.0 * r.samples_passed / o.samples, 4));
  }
  line(out, "robustness", "{}", what);
  if (!r.corners.empty())
    line(out, "", "corners of the box: {} of {} meet the spec", r.corners_passed, r.corners.size());
  const auto stats = [&](const char* of, const std::optional<RobustStatistics>& st) {
    if (!st) return;
    const auto overshoot = [](const std::optional<double>& v) { return v ? readable(*v, 4) : "diverged"; };
    line(out, "", "{}: overshoot worst {}, 95th percentile {}; settling worst {}, 95th percentile {}{}", of,
         overshoot(st->worst_overshoot), overshoot(st->p95_overshoot), time_text(st->worst_settling_time_s, 4),
         time_text(st->p95_settling_time_s, 4), st->diverged > 0 ? fmt::format("; {} diverged", st->diverged) : "");
  };
  stats("samples", r.sample_statistics);
  stats("samples and corners", r.all_statistics);
  if (r.inertia_error_below && *r.inertia_error_below == 0.0 && *r.inertia_error_above == 0.0) {
    line(out, "", "inertia: the nominal J itself misses the spec in these runs' conditions (delay, scalar)");
  } else if (r.inertia_error_below) {
    line(out, "", "inertia meeting the spec from -{} % to +{} % of J (searched up to 90 %, without noise)",
         readable(100 * *r.inertia_error_below, 4), readable(100 * *r.inertia_error_above, 4));
  }
  const StabilityMargins& m = r.margins;
  line(out, "margins", "gain {}, phase {}, delay {} (the loop broken at the plant input, observer off)",
       margin_text(m.gain_margin_db, " dB", m.phase_crossover_rad_s),
       margin_text(m.phase_margin_deg, " deg", m.gain_crossover_rad_s),
       m.delay_margin_s ? fmt::format("{} s", readable(*m.delay_margin_s, 4)) : std::string("infinite (no crossing)"));
}

}  // namespace

int exit_code(Verdict verdict) {
  switch (verdict) {
    case Verdict::kPass:
      return kSuccess;
    case Verdict::kInfeasible:
      return kInfeasible;
    case Verdict::kSolverFailure:
      return kSolverFailure;
    case Verdict::kVerificationFailed:
      return kVerificationFailed;
  }
  return kInternal;
}

int exit_code(const Error& error) { return error.kind() == ErrorKind::kInfeasible ? kInfeasible : kInvalidInput; }

Json sweep_row_json(const std::vector<std::string>& keys, const SweepRow& row, int exit_code) {
  Json j;
  for (std::size_t a = 0; a < keys.size(); ++a) j[keys[a]] = std::stod(row.values[a]);
  j["verdict"] = exit_code == kSuccess ? "pass" : "fail";
  j["exit_code"] = exit_code;
  j["prediction_horizon"] = optional_json(row.prediction_horizon);
  j["min_prediction_horizon"] = optional_json(row.min_prediction_horizon);
  j["overshoot"] = optional_json(row.overshoot);
  j["settling_time_s"] = optional_json(row.settling_time_s);
  j["peak_torque_Nm"] = optional_json(row.peak_torque_Nm);
  j["reason"] = row.reason.empty() ? Json(nullptr) : Json(row.reason);
  return j;
}

Json to_json(const Report& r) {
  Json j;
  j["tool"] = {{"name", "mpctune"}, {"version", MPCTUNE_VERSION}};
  j["command"] = r.command;
  j["config"] = r.config_file.empty() ? Json(nullptr) : Json(r.config_file);
  j["set"] = r.overrides;  // the --set arguments, in order, that the run applied to the config
  j["name"] = r.config ? Json(r.config->name) : Json(nullptr);
  j["exit_code"] = r.exit_code;
  j["verdict"] = r.failure.empty() ? "pass" : "fail";
  j["failure"] = r.failure.empty() ? Json(nullptr) : Json(r.failure);

  j["plant"] = nullptr;
  if (r.config) {
    const ContinuousPlant& p = r.config->design.plant;
    Json plant;
    plant["kind"] = r.config->shaft ? "shaft" : "model";
    if (r.config->shaft) {
      plant["inertia"] = r.config->inertia;
      plant["damping"] = r.config->damping;
    }
    plant["order"] = p.order();
    plant["A"] = matrix_json(p.A);
    plant["B"] = vector_json(p.B);
    plant["C"] = vector_json(p.C);
    plant["E"] = vector_json(p.E);
    plant["sample_time_s"] = r.config->design.sample_time_s;
    if (r.design) {
      plant["Ad"] = matrix_json(r.design->discrete.Ad);
      plant["Bd"] = vector_json(r.design->discrete.Bd);
      plant["Ed"] = vector_json(r.design->discrete.Ed);
      plant["Cd"] = vector_json(r.design->discrete.Cd);
    }
    j["plant"] = plant;
  }
  j["shift"] = nullptr;
  if (r.config && r.config->shift) {
    const GearShift& s = *r.config->shift;
    j["shift"] = {{"motor_speed_rpm", s.motor_speed_rpm},
                  {"from_ratio", s.from_ratio},
                  {"to_ratio", s.to_ratio},
                  {"target_speed_rpm", target_speed_rpm(s)},
                  {"step_rpm", step_rpm(s)},
                  {"sync_tolerance_rpm", optional_json(r.config->sync_tolerance_rpm)}};
  }

  Json spec;
  spec["overshoot"] = r.spec ? Json(r.spec->overshoot) : Json(nullptr);
  spec["settling_time_s"] = r.spec ? Json(r.spec->settling_time_s) : Json(nullptr);
  spec["settling_band"] = r.spec ? Json(r.spec->settling_band) : Json(nullptr);
  spec["settling_band_rpm"] = r.config ? optional_json(r.config->settling_band_rpm) : Json(nullptr);
  spec["settling_rule"] = r.spec ? Json(to_string(r.spec->rule)) : Json(nullptr);
  spec["zeta"] = r.second_order ? Json(r.second_order->zeta) : Json(nullptr);
  spec["sigma"] = r.second_order ? Json(r.second_order->sigma) : Json(nullptr);
  spec["omega_n"] = r.second_order ? Json(r.second_order->omega_n) : Json(nullptr);
  spec["omega_d"] = r.second_order ? Json(r.second_order->omega_d) : Json(nullptr);
  spec["poles"] = poles_json(r.poles);
  spec["closed_loop"] = nullptr;
  if (r.design && r.design->closed_loop) {
    const ClosedLoopChoice& c = *r.design->closed_loop;
    spec["closed_loop"] = {{"margin", c.margin},
                           {"designs_meeting", c.meeting},
                           {"predicted_steps", c.evaluations},
                           {"predicted_overshoot", c.chosen.predicted.overshoot},
                           {"predicted_settling_time_s", optional_json(c.chosen.predicted.settling_time_s)},
                           {"predicted_peak_torque_Nm", c.chosen.predicted.peak_torque_Nm},
                           {"why", c.why},
                           {"extra_poles_by_weights", c.placed_by_weights},
                           {"extra_pole_factor", c.placed_by_weights ? Json(c.extra_pole_factor) : Json(nullptr)},
                           {"extra_pole_bound", c.placed_by_weights ? Json(c.chosen.extra_pole_radius) : Json(nullptr)},
                           {"placement_horizon", c.placed_by_weights ? Json(c.placement_horizon) : Json(nullptr)},
                           {"horizon_bound", r.config ? Json(r.config->horizon_bound) : Json(nullptr)},
                           {"objective", r.spec ? Json(to_string(r.spec->objective)) : Json(nullptr)},
                           {"predicted_peak_torque_rate_Nm_per_s", c.chosen.predicted.peak_torque_rate_Nm_per_s},
                           {"torque_low_Nm", c.chosen.torque_low_Nm},
                           {"torque_high_Nm", c.chosen.torque_high_Nm},
                           {"disturbance_torque_Nm", c.chosen.disturbance_torque_Nm},
                           {"gentler", nullptr}};
    if (const auto& g = r.gentler) {
      spec["closed_loop"]["gentler"] = {{"prediction_horizon", g->prediction_horizon},
                                        {"objective", to_string(g->objective)},
                                        {"value", g->value},
                                        {"here_value", g->here_value}};
    }
  }
  j["spec"] = spec;
  j["actuator"] = nullptr;  // the limits as configured (null: none given)
  if (r.config && r.config->actuator) {
    const ActuatorLimits& a = *r.config->actuator;
    const auto bound = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
    j["actuator"] = {
        {"torque_min_Nm", bound(a.torque_min_Nm)},
        {"torque_max_Nm", bound(a.torque_max_Nm)},
        {"torque_rate_max_Nm_per_s", a.torque_rate_max_Nm_per_s ? Json(*a.torque_rate_max_Nm_per_s) : Json(nullptr)},
        {"power_max_W", a.power_max_W ? Json(*a.power_max_W) : Json(nullptr)},
        {"disturbance_max_Nm", a.disturbance_max_Nm}};
  }

  j["ackermann"] = nullptr;
  if (r.design) {
    const AckermannResult& a = r.design->ackermann;
    j["ackermann"] = {{"Kx", vector_json(a.K)},
                      {"Ky", a.Ky},
                      {"controllability_condition", a.controllability_condition},
                      {"closed_loop_poles", poles_json(a.closed_loop_poles)},
                      {"placement_error", a.placement_error}};
  }
  j["weights"] = nullptr;
  j["mpc"] = nullptr;
  if (r.mpc) {
    const MpcCheck& m = *r.mpc;
    j["weights"] = {{"status", "given"},           {"Q", vector_json(m.q)}, {"R", vector_json(m.r)},
                    {"residual", m.gain_residual}, {"exact", m.exact()},    {"min_prediction_horizon", nullptr}};
    if (r.tuning) {
      const TunerResult& t = *r.tuning;
      Json forced = Json::array();
      for (int i : t.forced_zero) forced.push_back(i + 1);
      j["weights"]["status"] = to_string(t.status);
      j["weights"]["min_prediction_horizon"] =
          t.min_prediction_horizon ? Json(*t.min_prediction_horizon) : Json(nullptr);
      j["weights"]["horizon_searched"] = t.horizon_searched;
      j["weights"]["backend"] = t.backend;
      j["weights"]["objective"] = t.objective_balanced ? "balanced" : "residual";
      j["weights"]["method"] = t.method;
      j["weights"]["centred"] = t.centred;
      j["weights"]["local_centre"] = t.local_centre;
      j["weights"]["kkt"] =
          t.centred || t.local_centre ? Json{{"primal", t.kkt_primal}, {"dual", t.kkt_dual}} : Json(nullptr);
      j["weights"]["not_centred_reason"] = t.not_centred_reason.empty() ? Json(nullptr) : Json(t.not_centred_reason);
      Json floor = Json::array();
      for (int i : t.floor_zero) floor.push_back(i + 1);
      j["weights"]["floor_zero"] = floor;
      j["weights"]["newton_iterations"] = t.newton_iterations;
      j["weights"]["forced_zero"] = forced;
      j["weights"]["solver_status"] = t.solver_status.empty() ? Json(nullptr) : Json(t.solver_status);
      j["weights"]["iterations"] = t.iterations;
      j["weights"]["solves"] = t.solves;
      j["weights"]["message"] = t.message;
    }
    Json below = nullptr;
    if (const auto& b = r.horizon_below) {
      below = {{"prediction_horizon", b->prediction_horizon},
               {"certified", b->certified},
               {"refuted_below", std::isfinite(b->refuted_below) ? Json(b->refuted_below) : Json(nullptr)}};
    }
    j["mpc"] = {{"prediction_horizon", m.prediction_horizon},
                {"prediction_horizon_auto", r.config && r.config->auto_prediction_horizon},
                {"horizon_below", below},
                {"control_horizon", m.control_horizon},
                {"Kx", vector_json(m.gain.Kx)},
                {"Ky", m.gain.Ky},
                {"closed_loop_poles", poles_json(m.closed_loop_poles)},
                {"pole_distance", m.pole_distance},
                {"pole_tolerance", r.config ? Json(r.config->pole_tolerance) : Json(nullptr)}};
  }
  j["header"] = nullptr;
  if (!r.header_text.empty() || r.float_check) {
    Json h;
    h["scalar"] = r.config && r.config->header_float ? "float" : "double";
    h["written"] = !r.header_text.empty();
    h["float_check"] = nullptr;
    if (r.float_check) {
      h["float_check"] = {{"pole_distance", r.float_check->pole_distance}, {"pass", r.float_check->pass}};
    }
    j["header"] = h;
  }
  j["simulation"] = nullptr;
  if (r.closed_loop) {
    const ClosedLoopReport& cl = *r.closed_loop;
    Json scenarios = Json::array();
    for (const ScenarioResult& s : cl.scenarios) {
      // A run that diverged measured nothing: its metrics are null, diverged_at_s says when.
      const auto metric = [&](double StepMetrics::*field) {
        return s.metrics ? Json((*s.metrics).*field) : Json(nullptr);
      };
      const auto time = [&](std::optional<double> StepMetrics::*field) {
        return s.metrics ? optional_json((*s.metrics).*field) : Json(nullptr);
      };
      scenarios.push_back({{"name", s.scenario.name},
                           {"overshoot", metric(&StepMetrics::overshoot)},
                           {"settling_time_s", time(&StepMetrics::settling_time_s)},
                           {"rise_time_s", time(&StepMetrics::rise_time_s)},
                           {"peak_torque_Nm", metric(&StepMetrics::peak_torque_Nm)},
                           {"iae", metric(&StepMetrics::iae)},
                           {"sync_time_s", time(&StepMetrics::sync_time_s)},
                           {"ripple", metric(&StepMetrics::ripple)},
                           {"max_disturbance_change_Nm", optional_json(s.max_disturbance_change_Nm)},
                           {"disturbance_error_bound_Nm", optional_json(s.disturbance_error_bound_Nm)},
                           {"diverged_at_s", optional_json(s.trace.diverged_at_s)},
                           {"pass", optional_json(s.meets_spec)}});
    }
    j["simulation"] = {
        {"units", cl.units},
        {"observer_gain", cl.observer_gain ? vector_json(*cl.observer_gain) : Json(nullptr)},
        {"observer_contraction", optional_json(cl.observer_contraction)},
        {"overshoot_allowed",
         cl.allowed ? Json(cl.allowed->overshoot + cl.allowed->overshoot_tolerance) : Json(nullptr)},
        {"settling_time_allowed_s",
         cl.allowed ? Json(cl.allowed->settling_time_s + cl.allowed->settling_tolerance_s) : Json(nullptr)},
        {"overshoot_resolution", cl.allowed ? Json(cl.allowed->overshoot_resolution) : Json(nullptr)},
        {"scenarios", scenarios}};
  }
  j["robustness"] = r.robustness ? robustness_json(*r.robustness) : Json(nullptr);
  if (!r.schedule.empty()) {
    // Each point as a single design's report, its name first, without what the whole run shares.
    Json points = Json::array();
    for (const Report& point : r.schedule) {
      Json entry;
      entry["name"] = point.point;
      const Json single = to_json(point);
      for (const auto& [key, value] : single.items()) {
        if (key != "tool" && key != "command" && key != "config" && key != "name") entry[key] = value;
      }
      points.push_back(entry);
    }
    j["schedule"] = points;
  }
  return j;
}

Json error_json(const Report& r, const Error& e, int exit_code) {
  Json j;
  j["tool"] = {{"name", "mpctune"}, {"version", MPCTUNE_VERSION}};
  j["command"] = r.command;
  j["config"] = r.config_file.empty() ? Json(nullptr) : Json(r.config_file);
  j["set"] = r.overrides;
  j["exit_code"] = exit_code;
  j["verdict"] = "error";
  j["error"] = {{"kind", e.kind() == ErrorKind::kInfeasible ? "infeasible" : "invalid_input"},
                {"field", e.field().empty() ? Json(nullptr) : Json(e.field())},
                {"value", e.value().empty() ? Json(nullptr) : Json(e.value())},
                {"expected", e.expected().empty() ? Json(nullptr) : Json(e.expected())},
                {"file", e.file().empty() ? Json(nullptr) : Json(e.file())},
                {"line", e.line() > 0 ? Json(e.line()) : Json(nullptr)},
                {"message", e.what()}};
  return j;
}

std::string report_title(const Report& r) {
  std::string out = fmt::format("mpctune {} {}", MPCTUNE_VERSION, r.command);
  if (r.config) out += fmt::format(": {} ({})", r.config->name, r.config_file);
  return out;
}

namespace {
std::string schedule_text(const Report& r);
}  // namespace

std::vector<ReportLine> report_lines(const Report& r) {
  std::vector<ReportLine> out;
  if (r.config) {
    const Config& c = *r.config;
    const ContinuousPlant& p = c.design.plant;
    if (c.shaft) {
      line(out, "plant", "shaft, J = {} kg m^2, b = {} N m s/rad", readable(c.inertia), readable(c.damping));
    } else {
      line(out, "plant", "model of order {}, A = {}", p.order(), matrix_text(p.A));
      line(out, "", "B = {}, C = {}, E = {}", vector_text(p.B), vector_text(p.C), vector_text(p.E));
    }
    if (c.shift) {
      const GearShift& s = *c.shift;
      line(out, "shift", "{} rpm -> {} rpm (ratio {} -> {}), step {} rpm", readable(s.motor_speed_rpm),
           readable(target_speed_rpm(s)), readable(s.from_ratio), readable(s.to_ratio), readable(step_rpm(s)));
    }
  }
  if (r.sample_time_s) line(out, "sample time", "{} s", readable(*r.sample_time_s));
  if (r.design) {
    const DiscretePlant& d = r.design->discrete;
    line(out, "discrete", "Ad = {}, Bd = {}, Ed = {}, Cd = {}", matrix_text(d.Ad), vector_text(d.Bd), vector_text(d.Ed),
         vector_text(d.Cd));
  }
  if (r.spec) {
    std::string band = r.spec->rule == SettlingRule::kClassic
                           ? "band not used by the classic rule"
                           : fmt::format("band {} of the step", readable(r.spec->settling_band));
    if (r.config && r.config->settling_band_rpm) {
      band = fmt::format("{} rpm = {}", readable(*r.config->settling_band_rpm), band);
    }
    line(out, "spec", "overshoot {}, settling time {} s, {}, rule {}", readable(r.spec->overshoot),
         readable(r.spec->settling_time_s), band, to_string(r.spec->rule));
  }
  if (r.second_order) {
    const SecondOrder& s = *r.second_order;
    line(out, "", "zeta {}, sigma {} 1/s, omega_n {} rad/s, omega_d {} rad/s", readable(s.zeta), readable(s.sigma),
         readable(s.omega_n), readable(s.omega_d));
  }
  if (r.design && r.design->closed_loop) {
    const ClosedLoopChoice& c = *r.design->closed_loop;
    line(out, "chosen", "{}", c.why);
    line(out, "", "predicted nominal step: overshoot {}, {}, peak {} N m ({} predicted steps{})",
         readable(c.chosen.predicted.overshoot), settling_text(c.chosen.predicted.settling_time_s, 4),
         readable(c.chosen.predicted.peak_torque_Nm), c.evaluations,
         c.margin > 0.0 ? fmt::format(", spec.margin {} kept as slack", readable(c.margin)) : std::string());
    if (r.config) {
      const ClosedLoopCandidate& k = c.chosen;
      if (const auto& a = r.config->actuator) {
        std::vector<std::string> parts;
        if (std::isfinite(a->torque_min_Nm)) parts.push_back("torque from " + readable(a->torque_min_Nm) + " N m");
        if (std::isfinite(a->torque_max_Nm)) parts.push_back("torque up to " + readable(a->torque_max_Nm) + " N m");
        if (a->torque_rate_max_Nm_per_s)
          parts.push_back("rate up to " + readable(*a->torque_rate_max_Nm_per_s) + " N m/s");
        if (a->power_max_W)
          parts.push_back("power up to " + readable(*a->power_max_W) + " W (checked at the two ends only)");
        const std::string limits = fmt::to_string(fmt::join(parts, ", "));
        const std::string disturbance =
            a->disturbance_max_Nm > 0.0
                ? fmt::format(
                      " and every disturbance up to {} N m (the MPC alone, without the observer's compensation: "
                      "a further ±{} N m, from the l1 norm of its impulse response to the torque with a bound "
                      "on its tail)",
                      readable(a->disturbance_max_Nm), readable(k.disturbance_torque_Nm))
                : std::string(" with no disturbance (actuator.disturbance_max_Nm 0, and no scenario runs one)");
        line(out, "actuator",
             "{}: the torque stays within [{}, {}] N m, rate up to {} N m/s, for every step from 0 to "
             "the nominal one{} (the torque is affine in the step; both ends predicted), so the runtime's clamp never "
             "engages; noise is not covered",
             limits, readable(k.torque_low_Nm - k.disturbance_torque_Nm),
             readable(k.torque_high_Nm + k.disturbance_torque_Nm), readable(k.predicted.peak_torque_rate_Nm_per_s),
             disturbance);
      } else {
        line(out, "actuator",
             "no limits given (actuator:): the design is bounded by the spec alone; its nominal step "
             "needs {} to {} N m and up to {} N m/s",
             readable(k.torque_low_Nm), readable(k.torque_high_Nm), readable(k.predicted.peak_torque_rate_Nm_per_s));
      }
    }
    if (const auto& g = r.gentler) {
      const char* unit = objective_unit(g->objective);
      if (g->objective == DesignObjective::kDelayMargin) {
        line(out, "gentler",
             "a longer horizon admits a design with a larger delay margin: from Np = {} one has {} {}, against "
             "this horizon's {} {} (mpc.prediction_horizon: auto takes it)",
             g->prediction_horizon, readable(g->value), unit, readable(g->here_value), unit);
      } else {
        line(out, "gentler",
             "a longer horizon admits a gentler design: from Np = {} one needs a {} of {} {}, {} % less "
             "than this horizon's {} {} (mpc.prediction_horizon: auto takes it)",
             g->prediction_horizon, g->objective == DesignObjective::kPeakTorqueRate ? "peak torque rate" : "peak",
             readable(g->value), unit, readable(100.0 * (1.0 - g->value / g->here_value), 3), readable(g->here_value),
             unit);
      }
    }
    if (c.placed_by_weights) {
      const Poles extra(c.chosen.poles.begin() + 2, c.chosen.poles.end());
      line(out, "",
           "extra poles {} where the weights put them at Np = {}: of the loops they realize with this pair "
           "and every other pole within |z| <= {} (the pair's |z| = {} to the power {}), one within 1e-3 of the least "
           "first move",
           poles_text(extra), c.placement_horizon, readable(c.chosen.extra_pole_radius),
           readable(std::max(std::abs(c.chosen.dominant[0]), std::abs(c.chosen.dominant[1]))),
           readable(c.extra_pole_factor));
    }
  }
  if (!r.poles.empty()) line(out, "poles", "{}", poles_text(r.poles));
  if (r.design) {
    const AckermannResult& a = r.design->ackermann;
    line(out, "ackermann", "K = {}, Ky = {}", vector_text(a.K, 9), readable(a.Ky, 9));
    line(out, "", "controllability condition {}, eig(At - Bt K) within {} of the request",
         readable(a.controllability_condition, 3), readable(a.placement_error, 2));
  }
  if (r.tuning) {
    const TunerResult& t = *r.tuning;
    line(out, "tuner", "{}", tuner_summary(t));
    if (!t.forced_zero.empty()) line(out, "", "zero in every exact match: {}", weight_names(t.forced_zero));
    if (!t.floor_zero.empty()) {
      line(out, "", "below the floor of {} times the largest weight, set to zero and solved again: {}",
           readable(kWeightFloor, 2), weight_names(t.floor_zero));
    }
    line(out, "", "{}", t.message);
  }
  if (r.mpc) {
    const MpcCheck& m = *r.mpc;
    if (r.config && r.config->auto_prediction_horizon && r.command == "tune" && r.design && r.design->closed_loop &&
        m.control_horizon == 1) {
      line(out, "horizon",
           "Np = {} by mpc.prediction_horizon: auto, the smallest at which diagonal weights realize the "
           "chosen design, the gentlest that they realize at some Np up to {} (mpc.horizon_bound){}",
           m.prediction_horizon, r.config->horizon_bound,
           r.horizon_below ? " (" + horizon_below_text(*r.horizon_below) + ")" : "");
    } else if (r.config && r.config->auto_prediction_horizon && r.command == "tune") {
      line(
          out, "horizon",
          "Np = {} by mpc.prediction_horizon: auto, the smallest from Nc = {} at which the weights "
          "reproduce the gain ({})",
          m.prediction_horizon, m.control_horizon,
          m.prediction_horizon == m.control_horizon
              ? "the first horizon tried"
              : fmt::format("Np = {} is out of reach, and so is every smaller one: reachable gains only grow with Np{}",
                            m.prediction_horizon - 1,
                            m.control_horizon == 1 ? "; at Nc = 1 each probe is an exact LP feasibility check" : ""));
    }
    line(out, "mpc", "Np = {}, Nc = {}, Q = diag{}, R = diag{}", m.prediction_horizon, m.control_horizon,
         vector_text(m.q), vector_text(m.r));
    line(out, "", "Kx = {}, Ky = {}", vector_text(m.gain.Kx, 9), readable(m.gain.Ky, 9));
    line(out, "", "closed-loop poles {}", poles_text(m.closed_loop_poles));
    line(out, "check", "poles within {} of the request (tolerance {})", readable(m.pole_distance, 3),
         readable(r.config ? r.config->pole_tolerance : 0.0, 3));
    line(out, "", "gain residual ||Kx - K||_inf = {} ({})", readable(m.gain_residual, 3),
         m.exact() ? "an exact match" : "not an exact match");
  }
  if (r.closed_loop) {
    const ClosedLoopReport& cl = *r.closed_loop;
    if (cl.observer_gain) {
      line(out, "observer", "L = {}, |1 - L Ed| = {} (stable below 1, eq. 21)", vector_text(*cl.observer_gain),
           readable(*cl.observer_contraction, 4));
    }
    // The speed's unit: rpm with a shift, else the output's own (the shaft's is rad/s).
    const std::string unit = cl.units == "rpm" ? "rpm" : r.config && r.config->shaft ? "rad/s" : "output units";
    const char* label = "simulation";
    for (const ScenarioResult& s : cl.scenarios) {
      const char* judged = !s.meets_spec ? "" : *s.meets_spec ? "pass, " : "fail, ";
      if (!s.metrics) {  // diverged: the partial run measures nothing
        line(out, label, "{}: {}DIVERGED at {} s, so no metrics", s.scenario.name, judged,
             readable(*s.trace.diverged_at_s, 4));
        label = "";
        continue;
      }
      const StepMetrics& m = *s.metrics;
      std::string text =
          fmt::format("{}: {}overshoot {} of the step, {}, rise {}, peak {} N m, IAE {} {} s", s.scenario.name, judged,
                      readable(m.overshoot, 4), settling_text(m.settling_time_s, 4), time_text(m.rise_time_s, 3),
                      readable(m.peak_torque_Nm, 4), readable(m.iae, 4), unit);
      if (m.sync_time_s) text += fmt::format(", in sync from {} s", readable(*m.sync_time_s, 4));
      text += fmt::format(", ripple {} {}", readable(m.ripple, 3), unit);
      // Within the float rounding of the limit the runtime clamps to: the clamp engaged.
      if (const auto& limit = s.scenario.torque_limit_Nm; limit && m.peak_torque_Nm >= *limit * (1.0 - 1e-6)) {
        text += fmt::format(", saturates at its torque_limit_Nm of {} N m", readable(*limit));
      }
      if (s.disturbance_error_bound_Nm) {
        text += fmt::format(", disturbance-error bound {} N m", readable(*s.disturbance_error_bound_Nm, 3));
      }
      line(out, label, "{}", text);
      label = "";
    }
    if (cl.allowed && r.command != "sim") {
      const ClosedLoopReport::Allowed& a = *cl.allowed;
      line(out, "judged",
           "on the nominal run: overshoot <= {} (spec {} + verify.overshoot_tolerance {}), settled by "
           "{} s (spec {} s + verify.settling_tolerance_s {} s), settled meaning inside the band from then on "
           "and for at least the last {} % of the run",
           readable(a.overshoot + a.overshoot_tolerance), readable(a.overshoot), readable(a.overshoot_tolerance),
           readable(a.settling_time_s + a.settling_tolerance_s), readable(a.settling_time_s),
           readable(a.settling_tolerance_s), readable(100 * kSettledShare));
      line(out, "",
           "a measured overshoot within {} of the step reads as 0: {} units in the last place of the runtime's "
           "{} at the run's largest speed, how finely it resolves the speed",
           readable(a.overshoot_resolution, 3), readable(kResolutionUlps),
           r.config && !r.config->header_float ? "double" : "float");
      const std::optional<StepMetrics>& nominal = cl.scenarios.front().metrics;
      if (nominal && nominal->settling_time_s) {
        const StepMetrics& m = *nominal;
        // In samples, as the run is judged: the spec's whole samples less the run's.
        const double T = r.sample_time_s.value_or(0.0);
        const double overshoot = a.overshoot - a.read(m.overshoot);
        const double settling =
            T > 0.0
                ? static_cast<double>(samples_within(a.settling_time_s, T) - std::lround(*m.settling_time_s / T)) * T
                : a.settling_time_s - *m.settling_time_s;
        line(out, "slack", "on the nominal run, the spec less the measured: overshoot {}, settling time {} s{}",
             readable(overshoot), readable(settling),
             overshoot < 0.0 || settling < 0.0 ? " (negative: beyond the spec, inside the tolerance above)" : "");
      }
    }
  }
  if (r.robustness) robustness_lines(out, *r.robustness);
  if (r.float_check) {
    line(out, "float gains", "poles within {} of the request; the simulation ran them in float, as the ECU will",
         readable(r.float_check->pole_distance, 3));
  }
  line(out, "verdict", "{}", r.failure.empty() ? "pass" : fmt::format("fail (exit {}): {}", r.exit_code, r.failure));
  return out;
}

std::string to_text(const Report& r) {
  if (!r.schedule.empty()) return schedule_text(r);
  std::string out = report_title(r) + "\n\n";
  const std::vector<ReportLine> lines = report_lines(r);
  for (const ReportLine& l : lines) {
    if (&l == &lines.back()) out += "\n";  // the verdict stands apart
    out += labelled(l);
  }
  return out;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return out + "\"";
}

std::string csv_optional(const std::optional<int>& v) { return v ? std::to_string(*v) : ""; }

std::string csv_optional(const std::optional<double>& v) { return v ? format_number(*v) : ""; }

namespace {

/// What a compare row shows of a report: each part unset where it did not run.
struct CompareRow {
  std::optional<int> prediction_horizon, control_horizon, min_prediction_horizon;
  std::optional<Eigen::VectorXd> q, r;
  bool simulated = false;  ///< the nominal metrics below are set (but a settling time that never came)
  std::optional<double> overshoot, settling_time_s, peak_torque_Nm;
};

CompareRow compare_row(const Report& report) {
  CompareRow row;
  if (report.mpc) {
    row.prediction_horizon = report.mpc->prediction_horizon;
    row.control_horizon = report.mpc->control_horizon;
    row.q = report.mpc->q;
    row.r = report.mpc->r;
  }
  if (report.tuning) row.min_prediction_horizon = report.tuning->min_prediction_horizon;
  if (report.closed_loop && report.closed_loop->scenarios.front().metrics) {
    const StepMetrics& m = *report.closed_loop->scenarios.front().metrics;
    row.simulated = true;
    row.overshoot = m.overshoot;
    row.settling_time_s = m.settling_time_s;
    row.peak_torque_Nm = m.peak_torque_Nm;
  }
  return row;
}

/// "a b c": numbers in the shortest form that reads back exactly, for one CSV field.
std::string spaced(const std::optional<Eigen::VectorXd>& v) {
  std::vector<std::string> items;
  for (Eigen::Index i = 0; v && i < v->size(); ++i) items.push_back(format_number((*v)[i]));
  return fmt::to_string(fmt::join(items, " "));
}

}  // namespace

Json compare_json(const std::vector<Report>& reports, int exit_code) {
  Json rows = Json::array();
  for (const Report& r : reports) {
    const CompareRow row = compare_row(r);
    Json j;
    j["config"] = r.config_file;
    j["name"] = r.config ? Json(r.config->name) : Json(nullptr);
    j["verdict"] = r.failure.empty() ? "pass" : "fail";
    j["exit_code"] = r.exit_code;
    j["poles"] = poles_json(r.poles);
    j["prediction_horizon"] = optional_json(row.prediction_horizon);
    j["min_prediction_horizon"] = optional_json(row.min_prediction_horizon);
    j["control_horizon"] = optional_json(row.control_horizon);
    j["Q"] = row.q ? vector_json(*row.q) : Json(nullptr);
    j["R"] = row.r ? vector_json(*row.r) : Json(nullptr);
    j["overshoot"] = optional_json(row.overshoot);
    j["settling_time_s"] = optional_json(row.settling_time_s);
    j["peak_torque_Nm"] = optional_json(row.peak_torque_Nm);
    j["reason"] = r.failure.empty() ? Json(nullptr) : Json(r.failure);
    rows.push_back(j);
  }
  Json j;
  j["tool"] = {{"name", "mpctune"}, {"version", MPCTUNE_VERSION}};
  j["command"] = "compare";
  j["exit_code"] = exit_code;
  j["rows"] = rows;
  return j;
}

std::string compare_csv(const std::vector<Report>& reports) {
  std::string out =
      "config,name,verdict,exit_code,poles,prediction_horizon,min_prediction_horizon,control_horizon,Q,R,overshoot,"
      "settling_time_s,peak_torque_Nm,reason\n";
  for (const Report& r : reports) {
    const CompareRow row = compare_row(r);
    std::vector<std::string> poles;
    for (const Pole& p : r.poles) {
      poles.push_back(format_number(p.real()) + (p.imag() < 0.0 ? "" : "+") + format_number(p.imag()) + "i");
    }
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_field(r.config_file),
                       csv_field(r.config ? r.config->name : ""), r.failure.empty() ? "pass" : "fail", r.exit_code,
                       fmt::join(poles, " "), csv_optional(row.prediction_horizon),
                       csv_optional(row.min_prediction_horizon), csv_optional(row.control_horizon), spaced(row.q),
                       spaced(row.r), csv_optional(row.overshoot), csv_optional(row.settling_time_s),
                       csv_optional(row.peak_torque_Nm), csv_field(r.failure));
  }
  return out;
}

namespace {

/// The design columns of a table row (compare, a schedule's points).
const std::vector<std::string> kDesignColumns = {"poles", "Np/Nc", "overshoot", "settling", "peak torque", "verdict"};

/// A report's cells under kDesignColumns: the requested poles, the horizons, the nominal run's
/// metrics and the verdict, "-" for what did not run.
std::vector<std::string> design_cells(const Report& r, const CompareRow& row) {
  std::string horizons = "-";
  if (row.prediction_horizon) {
    horizons = fmt::format("{}/{}", *row.prediction_horizon, *row.control_horizon);
    if (r.verdict == Verdict::kInfeasible && row.min_prediction_horizon) {
      horizons += fmt::format(", needs Np {}", *row.min_prediction_horizon);
    }
  }
  return {r.poles.empty() ? "-" : poles_text(r.poles, "+-"),
          horizons,
          row.simulated ? readable(*row.overshoot, 4) : "-",
          row.simulated ? (row.settling_time_s ? time_text(row.settling_time_s, 4) : kNotSettledText) : "-",
          row.simulated ? fmt::format("{} N m", readable(*row.peak_torque_Nm, 4)) : "-",
          r.failure.empty() ? "pass" : fmt::format("fail (exit {})", r.exit_code)};
}

/// The rows of `table` (its first the column names) as columns two spaces apart, the last unpadded.
std::string table_text(const std::vector<std::vector<std::string>>& table) {
  std::vector<std::size_t> widths(table.front().size(), 0);
  for (const auto& cells : table) {
    for (std::size_t c = 0; c < cells.size(); ++c) widths[c] = std::max(widths[c], cells[c].size());
  }
  std::string out;
  for (const auto& cells : table) {
    for (std::size_t c = 0; c + 1 < cells.size(); ++c) out += fmt::format("{:<{}}  ", cells[c], widths[c]);
    out += cells.back() + "\n";
  }
  return out;
}

/// A schedule's readable report: the title, a row per point, each failure, the verdict.
std::string schedule_text(const Report& r) {
  std::vector<std::vector<std::string>> table{{"point"}};
  table.front().insert(table.front().end(), kDesignColumns.begin(), kDesignColumns.end());
  for (const Report& point : r.schedule) {
    table.push_back({point.point});
    const std::vector<std::string> cells = design_cells(point, compare_row(point));
    table.back().insert(table.back().end(), cells.begin(), cells.end());
  }
  std::string out = report_title(r) + "\n\n" +
                    fmt::format("schedule: {} points, the nominal scenario of each\n\n", r.schedule.size()) +
                    table_text(table) + "\n";
  std::vector<ReportLine> lines;
  for (const Report& point : r.schedule) {
    if (!point.failure.empty()) line(lines, "fail", "{}: {}", point.point, point.failure);
  }
  line(lines, "verdict", "{}",
       r.failure.empty() ? "pass" : fmt::format("fail (exit {}, the worst point's)", r.exit_code));
  for (const ReportLine& l : lines) out += labelled(l);
  return out;
}

}  // namespace

std::string compare_text(const std::vector<Report>& reports, int exit_code) {
  std::vector<std::vector<std::string>> table{{"config", "name"}};
  table.front().insert(table.front().end(), kDesignColumns.begin(), kDesignColumns.end());
  table.front().insert(table.front().end(), {"R", "Q"});
  for (const Report& r : reports) {
    const CompareRow row = compare_row(r);
    table.push_back({r.config_file, r.config ? r.config->name : ""});
    const std::vector<std::string> cells = design_cells(r, row);
    table.back().insert(table.back().end(), cells.begin(), cells.end());
    table.back().insert(table.back().end(),
                        {row.r ? vector_text(*row.r, 4) : "-", row.q ? vector_text(*row.q, 4) : "-"});
  }
  std::string out =
      fmt::format("mpctune {} compare: {} configs, the nominal scenario of each\n\n", MPCTUNE_VERSION, reports.size()) +
      table_text(table) + "\n";
  std::vector<ReportLine> lines;
  for (const Report& r : reports) {
    if (!r.failure.empty()) line(lines, "fail", "{}: {}", r.config_file, r.failure);
  }
  line(lines, "verdict", "{}",
       exit_code == kSuccess ? "pass" : fmt::format("fail (exit {}, the worst config's)", exit_code));
  for (const ReportLine& l : lines) out += labelled(l);
  return out;
}

std::string to_csv(const ClosedLoopReport& report) {
  // One header for every plant; without a shift, speed and target are in the output's units.
  std::string out = "scenario,t_s,speed_rpm,target_rpm,torque_Nm,disturbance_Nm,estimate_Nm\n";
  for (const ScenarioResult& r : report.scenarios) {
    const Trace& t = r.trace;
    for (std::size_t k = 0; k < t.t_s.size(); ++k) {
      out += fmt::format("{},{},{},{},{},{},{}\n", r.scenario.name, format_number(t.t_s[k]), format_number(t.output[k]),
                         format_number(t.target[k]), format_number(t.torque_Nm[k]), format_number(t.disturbance_Nm[k]),
                         format_number(t.estimate_Nm[k]));
    }
  }
  return out;
}

}  // namespace mpctune::cli
