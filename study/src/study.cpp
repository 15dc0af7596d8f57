// The chain behind design, tune, verify and sim (docs/design.md §1), on a typed config.
#include "mpctune/study/study.hpp"

#include <algorithm>

#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"
#include "mpctune/study/closed_loop.hpp"

namespace mpctune {
namespace {

/// What the header holds: the config's values and the study's results, typed, once.
GainArtifact make_artifact(const Config& c, const Design& design, const MpcCheck& mpc,
                           const ClosedLoopReport& closed_loop) {
  GainArtifact a;
  a.name = c.name;
  a.prefix = c.header_prefix;
  if (c.shaft) {
    a.inertia_kgm2 = c.inertia;
    a.damping_Nms = c.damping;
  }
  a.discrete = design.discrete;
  if (const auto* spec = std::get_if<TransientSpec>(&c.design.spec)) a.spec = *spec;
  a.settling_band_rpm = c.settling_band_rpm;
  a.poles = design.requested_poles;
  a.prediction_horizon = mpc.prediction_horizon;
  a.control_horizon = mpc.control_horizon;
  a.q = mpc.q;
  a.r = mpc.r;
  a.gain_residual = mpc.gain_residual;
  a.gain = mpc.gain;
  a.observer_gain = closed_loop.observer_gain;
  a.observer_contraction = closed_loop.observer_contraction;
  for (const ScenarioResult& s : closed_loop.scenarios) {
    SimulatedSummary m;
    m.scenario = s.scenario.name;
    if (s.metrics) {
      m.overshoot = s.metrics->overshoot;
      m.settling_time_s = s.metrics->settling_time_s;
      m.peak_torque_Nm = s.metrics->peak_torque_Nm;
    } else {
      m.diverged_at_s = s.trace.diverged_at_s;  // a diverged run measured nothing
    }
    a.simulated.push_back(m);
  }
  a.float_scalar = c.header_float;
  a.calibration = c.header_calibration;
  a.section = c.header_section;
  a.big_endian = c.header_big_endian;
  a.limits = drive_limits(c);
  return a;
}

/// What design_of found beyond the design.
struct HorizonChoice {
  std::optional<int> auto_np;                   ///< mpc.prediction_horizon: auto
  std::optional<HorizonBelow> below;            ///< what rules the design out at auto_np - 1
  std::optional<Study::GentlerDesign> gentler;  ///< a fixed Np: the gentler design a longer one admits
};

/// The smallest Np that realizes the design's gain (the search found it realized at `bound`),
/// and what rules it out at the horizon below. The realizable gains grow with Np, so the
/// doubling search of smallest_horizon finds it with a few linear programs.
std::pair<int, std::optional<HorizonBelow>> smallest_realizing(const Design& d, int bound) {
  const Eigen::RowVectorXd& K = d.closed_loop->chosen.K;  // the gain the search asked about
  const std::optional<int> np =
      smallest_horizon(0, [&](int h) { return h >= bound || gain_realization(d.model, K, h).realized; });
  std::optional<HorizonBelow> below;
  if (*np > 1) {
    const GainRealization g = gain_realization(d.model, K, *np - 1);
    below = HorizonBelow{*np - 1, g.refuted_below, g.certified};
  }
  return {*np, below};
}

/// With the actuator's limits refused: the same search at `bound` without the limits. When its
/// design keeps them after all (the search with the limits follows other windows of each line,
/// and the least cost jumps between lines), that design; else the refusal, with what the spec
/// needs of the drive: the least peak torque and the least peak torque rate of the search
/// without the limits.
Design design_within_actuator(const Config& c, std::optional<int> horizon, const Error& refused) {
  Config free = c;
  free.actuator.reset();
  const auto gentlest = [&](DesignObjective objective) {
    std::get<TransientSpec>(free.design.spec).objective = objective;
    return design_outcome(design_inputs(free, horizon));
  };
  // Where the search without the limits looked, in words.
  const std::string where = !horizon                 ? "with no horizon"
                            : c.control_horizon == 1 ? "at some Np up to " + std::to_string(*horizon)
                                                     : "at Np = " + std::to_string(*horizon);
  const DesignObjective objective = std::get<TransientSpec>(c.design.spec).objective;
  DesignOutcome own = gentlest(objective);
  if (!own.design) throw *own.refused;  // the spec alone is refused: in its own words
  ClosedLoopChoice& choice = *own.design->closed_loop;
  if (keeps_actuator(c.design.plant, own.design->discrete, nominal_step(c), choice.chosen)) {
    choice.why += "; it keeps the actuator's limits (the search without them found it)";
    return std::move(*own.design);
  }
  const DesignOutcome torque =
      objective == DesignObjective::kPeakTorque ? std::move(own) : gentlest(DesignObjective::kPeakTorque);
  if (!torque.design) throw *torque.refused;
  const DesignOutcome rate = gentlest(DesignObjective::kPeakTorqueRate);
  const ClosedLoopCandidate& t = torque.design->closed_loop->chosen;
  std::string needs = "; without them, the design of least peak torque that meets the spec (" + where + ") needs " +
                      readable(t.torque_low_Nm) + " to " + readable(t.torque_high_Nm) + " N m";
  if (rate.design) {
    needs += ", and the design of least torque rate " +
             readable(rate.design->closed_loop->chosen.predicted.peak_torque_rate_Nm_per_s) + " N m/s";
  }
  throw_infeasible("actuator",
                   refused.message() + needs + "; expected limits that admit such a design, or a looser spec");
}

/// What the spec's objective measures of the design's predicted nominal step.
double objective_of(const Design& d, DesignObjective objective) {
  return objective_cost(d.closed_loop->chosen, objective);
}

/// The design at `horizon`, or the search's refusal; a refusal by the actuator's limits is
/// settled by design_within_actuator (its design, or its own refusal thrown).
DesignOutcome outcome_at(const Config& c, std::optional<int> horizon) {
  DesignOutcome o = design_outcome(design_inputs(c, horizon));
  if (!o.design && o.refusal == ClosedLoopRefusal::kActuator) o.design = design_within_actuator(c, horizon, *o.refused);
  return o;
}

/// The design. With the closed_loop rule at N_c = 1 (auto or a given Np): the gentlest design
/// that diagonal weights realize at some Np up to mpc.horizon_bound, one search whose realizable
/// test is the linear program at the bound (the realizable gains grow with Np); auto then takes
/// the smallest Np that realizes that design. A given Np gets the gentlest design there, and the
/// choice says so when a longer horizon admits a gentler one. Search outcomes are values: the
/// refusal's kind, not its words, decides what comes next.
Design design_of(const Config& c, HorizonChoice& out) {
  const auto* spec = std::get_if<TransientSpec>(&c.design.spec);
  if (!(spec && spec->rule == SettlingRule::kClosedLoop && c.control_horizon == 1 &&
        (c.auto_prediction_horizon || c.prediction_horizon))) {
    DesignOutcome o = outcome_at(c, c.prediction_horizon);
    if (!o.design) throw *o.refused;
    return std::move(*o.design);
  }
  const int bound = std::max(c.horizon_bound, c.prediction_horizon.value_or(0));
  DesignOutcome widest = outcome_at(c, bound);
  if (!widest.design && widest.refusal == ClosedLoopRefusal::kNotRealized) {
    // A spec no design meets is refused in its own words: the search without a horizon says so.
    DesignOutcome any = design_outcome(design_inputs(c, std::nullopt));
    if (!any.design) throw *any.refused;
    throw_infeasible("mpc.prediction_horizon", std::to_string(any.design->closed_loop->meeting) +
                                                   " designs meet the spec, and diagonal "
                                                   "weights realize none of them at any prediction horizon up to " +
                                                   std::to_string(bound) + " (mpc.horizon_bound)");
  }
  if (!widest.design) throw *widest.refused;
  if (c.auto_prediction_horizon) {
    auto [np, below] = smallest_realizing(*widest.design, bound);
    out.auto_np = np;
    out.below = below;
    return std::move(*widest.design);
  }
  const int np = *c.prediction_horizon;
  const DesignObjective objective = spec->objective;
  const int widest_np = smallest_realizing(*widest.design, bound).first;
  DesignOutcome here = design_outcome(design_inputs(c, np));
  if (widest_np <= np) {
    // The realizable gains are nested: the gentlest design is realized at the given Np too. With
    // extra poles placed by the weights the placement at the given Np may pick a loop for the
    // same pair that needs a little less: then that one.
    if (here.design && objective_of(*here.design, objective) < objective_of(*widest.design, objective)) {
      return std::move(*here.design);
    }
    return std::move(*widest.design);
  }
  if (!here.design) {
    throw_infeasible(here.refused->field(), here.refused->message() + " (Np = " + std::to_string(np) +
                                                ", N_c = 1); the gentlest design "
                                                "over every Np up to " +
                                                std::to_string(bound) + " (mpc.horizon_bound) is realized from Np = " +
                                                std::to_string(widest_np) + " (mpc.prediction_horizon: auto takes it)");
  }
  if (objective_of(*widest.design, objective) < objective_of(*here.design, objective)) {
    out.gentler =
        Study::GentlerDesign{widest_np, objective, objective_value(widest.design->closed_loop->chosen, objective),
                             objective_value(here.design->closed_loop->chosen, objective)};
  }
  return std::move(*here.design);
}

}  // namespace

const char* to_string(StudyCommand command) {
  switch (command) {
    case StudyCommand::kDesign:
      return "design";
    case StudyCommand::kTune:
      return "tune";
    case StudyCommand::kVerify:
      return "verify";
    case StudyCommand::kSim:
      return "sim";
  }
  return "?";
}

Study run_study(StudyCommand command, const Config& c, bool want_header, const Progress& progress, int jobs) {
  Study study;
  study.config = c;
  study.sample_time_s = c.design.sample_time_s;
  if (const auto* spec = std::get_if<TransientSpec>(&c.design.spec)) study.spec = *spec;
  // Every check of the file comes first and is the same for every command: the design's, the
  // scenarios' and observer's (which need the discrete plant), the horizons' and the weights'.
  // What a command needs of the file comes after, and an infeasible design last.
  std::optional<Error> infeasible;
  try {
    HorizonChoice horizons;
    study.design = design_of(c, horizons);
    study.auto_prediction_horizon = horizons.auto_np;
    study.horizon_below = horizons.below;
    study.gentler = horizons.gentler;
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::kInfeasible) throw;
    infeasible = e;
  }
  std::optional<MpcCheck> given;
  if (study.design) {
    validate_closed_loop(c, *study.design);
    if (c.prediction_horizon) make_prediction(study.design->model, *c.prediction_horizon, c.control_horizon);
    if (c.weights_q) {  // checked by every command (sizes, values), also by tune, which finds its own
      given = check_mpc(*study.design, *c.prediction_horizon, c.control_horizon, *c.weights_q, *c.weights_r);
    }
  }
  if (command == StudyCommand::kVerify && !c.weights_q) {
    throw_invalid("weights", "nothing (the key is missing)", "weights.Q and weights.R (and mpc:) for verify to check");
  }
  if (command == StudyCommand::kSim && c.weights_q && !c.prediction_horizon) {
    throw_invalid("weights", "weights without mpc:", "mpc.prediction_horizon");
  }
  if (command == StudyCommand::kTune && !c.prediction_horizon && !c.auto_prediction_horizon) {
    throw_invalid("mpc", "nothing (the key is missing)", "mpc.prediction_horizon (and control_horizon) for tune");
  }
  if (command == StudyCommand::kTune && !is_symbol_prefix(c.header_prefix)) {  // a given prefix is checked on load
    throw_invalid("name",
                  quoted(c.name) + " (" + std::to_string(c.name.size()) + " characters) without a header.prefix",
                  "at most " + std::to_string(kMaxPrefixLength) + " characters, or a header.prefix that is " +
                      prefix_expected(c.header_prefix));
  }
  if (infeasible) {
    study.verdict = Verdict::kInfeasible;
    study.failure = infeasible->what();
    return study;
  }
  study.second_order = study.design->second_order;
  study.poles = study.design->requested_poles;
  if (command == StudyCommand::kTune) {
    // auto: from Np = Nc; where that is out of reach the tuner's search names the smallest Np
    // that reaches the gain (at Nc = 1 each smaller one ruled out by a Farkas certificate).
    // With the closed_loop rule at N_c = 1 the design already found the smallest such Np.
    const int np = c.prediction_horizon.value_or(study.auto_prediction_horizon.value_or(c.control_horizon));
    study.tuning = tune_weights(*study.design, np, c.control_horizon, c.tuner, progress);
    if (c.auto_prediction_horizon && study.tuning->status == TunerStatus::kUnreachable &&
        study.tuning->min_prediction_horizon) {
      const TunerResult below = *study.tuning;
      study.tuning = tune_weights(*study.design, *below.min_prediction_horizon, c.control_horizon, c.tuner, progress);
    }
    study.mpc = study.tuning->check;
  } else {
    study.mpc = given;
  }
  if (study.tuning && study.tuning->status != TunerStatus::kExact) {
    study.verdict = study.tuning->status == TunerStatus::kUnreachable ? Verdict::kInfeasible : Verdict::kSolverFailure;
    study.failure = study.tuning->message;
    return study;
  }
  if (command == StudyCommand::kDesign) return study;
  const bool judged = command != StudyCommand::kSim;  // sim runs the scenarios alone, no verdict
  if (judged && study.mpc && !(study.mpc->pole_distance <= c.pole_tolerance)) {
    study.verdict = Verdict::kVerificationFailed;
    study.failure = "the MPC's closed-loop poles miss the requested poles by " + readable(study.mpc->pole_distance) +
                    " (verify.pole_tolerance " + readable(c.pole_tolerance) + ")";
  }
  // The closed loop: the MPC's gain, or for sim without weights the Ackermann gain (which an
  // exact MPC reproduces).
  const MpcGain gain = study.mpc ? study.mpc->gain : MpcGain{study.design->ackermann.K, study.design->ackermann.Ky};
  study.closed_loop = run_closed_loop(c, *study.design, gain, progress);
  if (judged && study.failure.empty() && !study.closed_loop->failure.empty()) {
    study.verdict = Verdict::kVerificationFailed;
    study.failure = study.closed_loop->failure;
  }
  // The closed loop above ran the float controller already; what the float check adds is the
  // poles of the gains as the header emits them.
  if (judged && c.header_float && study.mpc) {
    const Eigen::RowVectorXd kx = study.mpc->gain.Kx.unaryExpr([](double v) { return emitted_value(v, true); });
    Study::FloatCheck check;
    check.pole_distance = max_pole_distance(study.design->requested_poles, closed_loop_poles(study.design->model, kx));
    check.pass = check.pole_distance <= c.pole_tolerance;
    study.float_check = check;
    if (!check.pass && study.failure.empty()) {
      study.verdict = Verdict::kVerificationFailed;
      study.failure =
          "with the gains rounded to float: the poles move " + readable(check.pole_distance) + " from the request";
    }
  }
  if (c.robustness) {
    study.robustness = run_robustness(c, *study.design, gain, *study.closed_loop, progress, jobs);
    if (judged && c.robustness->require && study.failure.empty() && !study.robustness->failure.empty()) {
      study.verdict = Verdict::kVerificationFailed;
      study.failure = "robustness.require: " + study.robustness->failure;
    }
  }
  if (!want_header || !study.failure.empty()) return study;  // a header only when all passed
  study.artifact = make_artifact(c, *study.design, *study.mpc, *study.closed_loop);
  return study;
}

std::vector<PointStudy> run_schedule(StudyCommand command, const Config& config, bool want_header,
                                     const Progress& progress, int jobs) {
  std::vector<PointStudy> points;
  for (const SchedulePoint& point : config.schedule) {
    const Progress stage = [&](const std::string& what) { report_progress(progress, point.name + ": " + what); };
    try {
      points.push_back({point.name, run_study(command, point.config, want_header, stage, jobs)});
    } catch (const Error& e) {
      throw locate(e, point);
    }
  }
  return points;
}

}  // namespace mpctune
