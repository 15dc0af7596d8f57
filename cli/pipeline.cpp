// The pipeline behind design, tune, verify and sim (docs/design.md §1), on the text of a config.
#include "pipeline.hpp"

#include <filesystem>

#include "header.hpp"
#include "mpctune/core/error.hpp"

namespace mpctune::cli {

void run_pipeline(const std::string& file, const std::string& text, bool want_header, Report& report) {
  report.config_file = file;
  YamlReader reader(file);
  try {
    report.config = parse_config(text, reader);
    const Config& c = *report.config;
    if (want_header) check_header_name(c.name);
    report.sample_time_s = c.design.sample_time_s;
    if (const auto* spec = std::get_if<TransientSpec>(&c.design.spec)) report.spec = *spec;
    if (report.command == "verify" && !c.weights_q) {
      reader.fail_at("weights", "weights: got nothing (the key is missing); expected weights.Q "
                                "and weights.R (and mpc:) for verify to check");
    }
    if (report.command == "sim" && c.weights_q && !c.prediction_horizon) {
      reader.fail_at("weights", "weights: got weights without mpc:; expected mpc.prediction_horizon");
    }
    if (report.command == "tune" && !c.prediction_horizon) {
      reader.fail_at("mpc", "mpc: got nothing (the key is missing); expected "
                            "mpc.prediction_horizon (and control_horizon) for tune");
    }
    try {
      report.design = design(c.design);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::kInfeasible) throw;
      report.exit_code = kInfeasible;
      report.failure = e.what();
      return;
    }
    report.second_order = report.design->second_order;
    report.poles = report.design->requested_poles;
    validate_closed_loop(c, *report.design);
    if (c.prediction_horizon) {
      make_prediction(report.design->model, *c.prediction_horizon, c.control_horizon);
    }
    // The weights: section is checked by every command (sizes, values), also by tune, which
    // finds weights of its own.
    std::optional<MpcCheck> given;
    if (c.weights_q) {
      given = check_mpc(*report.design, *c.prediction_horizon, c.control_horizon, *c.weights_q, *c.weights_r);
    }
    if (report.command == "tune") {
      report.tuning = tune_weights(*report.design, *c.prediction_horizon, c.control_horizon, c.tuner);
      report.mpc = report.tuning->check;
    } else {
      report.mpc = given;
    }
  } catch (const Error& e) {
    throw locate(e, reader);
  }
  if (report.tuning && report.tuning->status != TunerStatus::kExact) {
    report.exit_code = report.tuning->status == TunerStatus::kUnreachable ? kInfeasible : kSolverFailure;
    report.failure = report.tuning->message;
    return;
  }
  if (report.command == "design") return;
  const bool judged = report.command != "sim";  // sim runs the scenarios alone, no verdict
  if (judged && report.mpc && !(report.mpc->pole_distance <= report.config->pole_tolerance)) {
    report.exit_code = kVerificationFailed;
    report.failure = "the MPC's closed-loop poles miss the requested poles by " +
                     fmt(report.mpc->pole_distance, 3) + " (verify.pole_tolerance " +
                     fmt(report.config->pole_tolerance, 3) + ")";
  }
  // The closed loop: the MPC's gain, or for sim without weights the Ackermann gain (which an
  // exact MPC reproduces).
  const MpcGain gain = report.mpc ? report.mpc->gain
                                  : MpcGain{report.design->ackermann.K, report.design->ackermann.Ky};
  try {
    report.closed_loop = run_closed_loop(*report.config, *report.design, gain);
  } catch (const Error& e) {
    throw locate(e, reader);
  }
  if (judged && report.failure.empty() && !report.closed_loop->failure.empty()) {
    report.exit_code = kVerificationFailed;
    report.failure = report.closed_loop->failure;
  }
  if (!want_header || !report.failure.empty()) return;  // a header only when all passed
  try {
    const Config& c = *report.config;
    if (c.header_float) {  // the ECU runs float gains: check them, not just the doubles
      const Eigen::RowVectorXd kx = report.mpc->gain.Kx.cast<float>().cast<double>();
      const MpcGain rounded{kx, static_cast<double>(static_cast<float>(report.mpc->gain.Ky))};
      Report::FloatCheck check;
      check.pole_distance = max_pole_distance(report.design->requested_poles,
                                              closed_loop_poles(report.design->model, kx));
      check.closed_loop = run_closed_loop(c, *report.design, rounded);
      report.float_check = check;
      if (!(check.pole_distance <= c.pole_tolerance) || !check.closed_loop.failure.empty()) {
        report.exit_code = kVerificationFailed;
        report.failure = "with the gains rounded to float: " +
                         (check.closed_loop.failure.empty()
                              ? "the poles move " + fmt(check.pole_distance, 3) + " from the request"
                              : check.closed_loop.failure);
        return;
      }
    }
    report.header_text = render_header({c, std::filesystem::path(file).filename().string(), text,
                                        *report.design, *report.mpc, *report.closed_loop});
  } catch (const Error& e) {
    throw locate(e, reader);
  }
}

}  // namespace mpctune::cli
