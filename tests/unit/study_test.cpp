// The library layers as a program uses them: errors are data (kind, field, value, expected,
// file and line), the config layer places them by field, and every command meets the same
// error of a file first.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "mpctune/config/config.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/simulation.hpp"
#include "mpctune/core/text.hpp"
#include "mpctune/study/study.hpp"

namespace mpctune {
namespace {

const char* kShaft = R"(name: layer_test
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50
)";

Error error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return Error(ErrorKind::kInvalidInput, "none");
}

TEST(Error, CarriesItsFieldValueAndExpectationAsData) {
  const Error e(ErrorKind::kInvalidInput, "plant.inertia", "-1", "a finite inertia > 0 [kg m^2]");
  EXPECT_EQ(e.field(), "plant.inertia");
  EXPECT_EQ(e.value(), "-1");
  EXPECT_EQ(e.expected(), "a finite inertia > 0 [kg m^2]");
  EXPECT_STREQ(e.what(), "plant.inertia: got -1; expected a finite inertia > 0 [kg m^2]");
  const Error placed = e.at("shift.yaml", 4);
  EXPECT_EQ(placed.file(), "shift.yaml");
  EXPECT_EQ(placed.line(), 4);
  EXPECT_EQ(placed.field(), "plant.inertia");
  EXPECT_STREQ(placed.what(), "shift.yaml:4: plant.inertia: got -1; expected a finite inertia > 0 [kg m^2]");
  EXPECT_STREQ(e.renamed("--inertia").what(), "--inertia: got -1; expected a finite inertia > 0 [kg m^2]");
  const Error whole = Error(ErrorKind::kInvalidInput, "cannot open the config file").at("x.yaml", 0);
  EXPECT_STREQ(whole.what(), "x.yaml: cannot open the config file");
  EXPECT_EQ(whole.field(), "");
}

TEST(Config, AnErrorOfCorePlacedAtItsKeyCarriesFileLineAndValue) {
  std::string text = kShaft;
  text.replace(text.find("inertia: 0.0192"), 15, "inertia: -0.0192");
  const Error e = error_of([&] { load_config("shaft.yaml", text); });
  EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
  EXPECT_EQ(e.field(), "plant.inertia");
  EXPECT_EQ(e.value(), "-0.0192");
  EXPECT_EQ(e.file(), "shaft.yaml");
  EXPECT_EQ(e.line(), 3);
}

TEST(Config, AReaderErrorCarriesItsKeyAndLine) {
  const Error e = error_of(
      [&] { load_config("shaft.yaml", std::string(kShaft) + "mpc: {prediction_horizon: 6, control_horizon: x}\n"); });
  EXPECT_EQ(e.field(), "mpc.control_horizon");
  EXPECT_EQ(e.value(), "'x'");
  EXPECT_EQ(e.line(), 11);
}

// The observer's range needs the discrete plant, so the study finds it; locate() places it by
// the error's field, never by its text: here the text names another key first.
TEST(Study, AStudyErrorIsPlacedByItsField) {
  const LoadedConfig loaded = load_config("shaft.yaml", std::string(kShaft) + "observer: {gain: 4}\n");
  const Error e = error_of([&] { run_study(StudyCommand::kDesign, loaded.config, false); });
  EXPECT_EQ(e.field(), "observer.gain");
  EXPECT_EQ(e.file(), "");
  const Error placed = locate(e, loaded.source);
  EXPECT_EQ(placed.line(), 11);
  const Error misleading =
      locate(Error::about(ErrorKind::kInvalidInput, "observer.gain", "plant.inertia: text"), loaded.source);
  EXPECT_EQ(misleading.line(), 11);
}

// A file error comes before what a command needs of the file, so every command reports it.
TEST(Study, EveryCommandReportsTheSameFileErrorFirst) {
  const LoadedConfig loaded = load_config("shaft.yaml", std::string(kShaft) + "observer: {gain: 4}\n");
  for (StudyCommand command : {StudyCommand::kDesign, StudyCommand::kTune, StudyCommand::kVerify, StudyCommand::kSim}) {
    const Error e = error_of([&] { run_study(command, loaded.config, true); });
    EXPECT_EQ(e.field(), "observer.gain") << to_string(command);
  }
  // Without the file error, each command's own need shows.
  const LoadedConfig plain = load_config("shaft.yaml", kShaft);
  EXPECT_EQ(error_of([&] { run_study(StudyCommand::kTune, plain.config, false); }).field(), "mpc");
  EXPECT_EQ(error_of([&] { run_study(StudyCommand::kVerify, plain.config, false); }).field(), "weights");
}

// At N_c > 1 the closed-loop rule offers its designs to the tuner's probe, least aggressive
// first: on the demo shaft at N_p = 12, N_c = 2 the least aggressive is out of the weights'
// reach and a later one is taken, and tune passes with it. With the config's own weights the
// design is not a choice: no design is offered, and it is the least aggressive one.
TEST(Study, AtALongerControlHorizonTheRuleTakesADesignTheTunerReaches) {
  const std::string text = std::string(kShaft) + "mpc: {prediction_horizon: 12, control_horizon: 2}\n";
  const Study s = run_study(StudyCommand::kTune, load_config("shaft.yaml", text).config, false);
  ASSERT_TRUE(s.design && s.design->closed_loop);
  const ClosedLoopChoice& c = *s.design->closed_loop;
  EXPECT_TRUE(c.choice_passed);
  EXPECT_GT(c.choice_tests, 1) << c.why;
  EXPECT_EQ(s.verdict, Verdict::kPass) << s.failure;
  ASSERT_TRUE(s.tuning);
  EXPECT_EQ(s.tuning->status, TunerStatus::kExact);
  // The same spec with weights given: the design offers nothing to the probe.
  const std::string weights = text + "weights: {Q: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1], R: 1}\n";
  const Study v = run_study(StudyCommand::kVerify, load_config("shaft.yaml", weights).config, false);
  ASSERT_TRUE(v.design && v.design->closed_loop);
  EXPECT_EQ(v.design->closed_loop->choice_tests, 0);
}

// mpc.prediction_horizon: auto takes the gentlest design over every Np up to mpc.horizon_bound,
// then the smallest Np that realizes it. The study carries what shows Np - 1 short (the simplex's
// Farkas certificate for that design's gain), the tuner's own test agrees at Np - 1 and Np, and
// no given Np up to the bound gets a design of less peak torque from the same search; the given
// Nps whose design needs more are told of the gentler one.
TEST(Study, AutoTakesTheGentlestDesignOverHorizonsAndTheSmallestNpThatRealizesIt) {
  std::string zero = kShaft;
  zero.replace(zero.find("overshoot: 0.15"), 15, "overshoot: 0");
  zero.replace(zero.find("settling_time_s: 0.4"), 20, "settling_time_s: 1.0");
  for (const std::string& base : {std::string(kShaft), zero}) {
    const std::string text = base + "mpc: {prediction_horizon: auto, control_horizon: 1}\n";
    const Study s = run_study(StudyCommand::kTune, load_config("shaft.yaml", text).config, false);
    ASSERT_EQ(s.verdict, Verdict::kPass) << s.failure;
    ASSERT_TRUE(s.auto_prediction_horizon && s.design && s.design->closed_loop);
    const int np = *s.auto_prediction_horizon;
    const Eigen::RowVectorXd& K = s.design->closed_loop->chosen.K;
    if (np > 1) {
      ASSERT_TRUE(s.horizon_below);
      EXPECT_EQ(s.horizon_below->prediction_horizon, np - 1);
      EXPECT_TRUE(s.horizon_below->certified);
      EXPECT_GE(s.horizon_below->refuted_below, kCertifiedWeightBound);
      const GainRealization short_by_one = gain_realization(s.design->model, K, np - 1);
      EXPECT_FALSE(short_by_one.realized);
      EXPECT_TRUE(short_by_one.certified);
    }
    EXPECT_TRUE(gain_realization(s.design->model, K, np).realized);
    const double peak = s.design->closed_loop->chosen.predicted.peak_torque_Nm;
    for (const int given : {1, 2, 4, 6, 10, 20, 40, 60}) {
      const std::string fixed = base + "mpc: {prediction_horizon: " + std::to_string(given) + ", control_horizon: 1}\n";
      const Study f = run_study(StudyCommand::kDesign, load_config("shaft.yaml", fixed).config, false);
      if (f.verdict != Verdict::kPass) continue;  // no design at that horizon
      ASSERT_TRUE(f.design && f.design->closed_loop) << given;
      const double here = f.design->closed_loop->chosen.predicted.peak_torque_Nm;
      EXPECT_LE(peak, here) << "Np = " << given;
      EXPECT_EQ(f.gentler.has_value(), peak < here) << "Np = " << given;
      if (f.gentler) {
        EXPECT_EQ(f.gentler->value, peak);
        EXPECT_EQ(f.gentler->prediction_horizon, np);
      }
    }
  }
}

// actuator: a design is admissible only when its predicted nominal step, and the run with no
// step from the same start, keep the limits (the torque is affine in the step, so every step
// between keeps them: checked here at three steps between, and in the judged run of the float
// runtime). Limits the gentlest design keeps change nothing; a limit that cuts it gives another
// design that keeps it and needs no less peak torque; limits no design keeps are refused with
// what the gentlest design needs.
TEST(Study, ActuatorLimitsAreKeptOrRefusedWithWhatTheSpecNeeds) {
  const std::string base = std::string(kShaft) + "mpc: {prediction_horizon: auto, control_horizon: 1}\n";
  const auto study = [&](const std::string& actuator) {
    return run_study(StudyCommand::kTune, load_config("shaft.yaml", base + actuator).config, false);
  };
  const Study free = study("");
  ASSERT_EQ(free.verdict, Verdict::kPass) << free.failure;
  const ClosedLoopCandidate& f = free.design->closed_loop->chosen;
  ASSERT_LT(f.torque_low_Nm, 0.0);
  ASSERT_GT(f.torque_high_Nm, 0.0);

  const Study loose = study("actuator: {torque_min_Nm: " + format_number(f.torque_low_Nm - 1.0) +
                            ", torque_max_Nm: " + format_number(f.torque_high_Nm + 1.0) + "}\n");
  ASSERT_EQ(loose.verdict, Verdict::kPass) << loose.failure;
  EXPECT_EQ(loose.design->closed_loop->chosen.K, f.K);

  // Limits just outside what the gentlest design needs keep it (its damping lies between the
  // fixed lines of the search, which only the refinement around the best line reaches).
  const Study tight =
      study("actuator: {torque_min_Nm: " + format_number(1.001 * f.torque_low_Nm) +
            ", torque_rate_max_Nm_per_s: " + format_number(1.001 * f.predicted.peak_torque_rate_Nm_per_s) + "}\n");
  ASSERT_EQ(tight.verdict, Verdict::kPass) << tight.failure;
  EXPECT_EQ(tight.design->closed_loop->chosen.K, f.K);

  // A given Np whose designs all need more than the limits allow: refused, naming the horizon
  // from which the gentlest design, which keeps them, is realized.
  const std::string short_np = std::string(kShaft) + "mpc: {prediction_horizon: 4, control_horizon: 1}\n";
  const Study at_four = run_study(
      StudyCommand::kTune,
      load_config("shaft.yaml", short_np + "actuator: {torque_min_Nm: " + format_number(f.torque_low_Nm - 1.0) + "}\n")
          .config,
      false);
  EXPECT_EQ(at_four.verdict, Verdict::kInfeasible);
  EXPECT_NE(at_four.failure.find("(Np = 4, N_c = 1); the gentlest design over every Np up to 60 (mpc.horizon_bound) is "
                                 "realized from Np = " +
                                 std::to_string(*free.auto_prediction_horizon)),
            std::string::npos)
      << at_four.failure;

  const double top = 0.9 * f.torque_high_Nm;  // cuts the gentlest design's positive torque
  const Study cut = study("actuator: {torque_max_Nm: " + format_number(top) + "}\n");
  ASSERT_EQ(cut.verdict, Verdict::kPass) << cut.failure;
  const ClosedLoopCandidate& c = cut.design->closed_loop->chosen;
  EXPECT_NE(c.K, f.K);
  EXPECT_LE(c.torque_high_Nm, top);
  EXPECT_GE(c.predicted.peak_torque_Nm, f.predicted.peak_torque_Nm);
  for (const double u : cut.closed_loop->scenarios.front().trace.torque_Nm) EXPECT_LE(u, top);
  const DiscretePlant& d = cut.design->discrete;
  const NominalStep nominal = nominal_step(*cut.config);
  for (const double share : {0.25, 0.5, 0.75}) {
    NominalStep between = nominal;
    between.target_output = nominal.initial_output + share * (nominal.target_output - nominal.initial_output);
    const Trace tr = predict_step(d, initial_state(cut.config->design.plant, nominal.initial_output), c.K, between);
    for (const double u : tr.torque_Nm) EXPECT_LE(u, top) << share;
  }

  const Study none = study("actuator: {torque_min_Nm: " + format_number(0.9 * f.torque_low_Nm) + "}\n");
  EXPECT_EQ(none.verdict, Verdict::kInfeasible);
  EXPECT_NE(none.failure.find("actuator: "), std::string::npos) << none.failure;
  EXPECT_NE(none.failure.find("needs " + readable(f.torque_low_Nm) + " to " + readable(f.torque_high_Nm) + " N m"),
            std::string::npos)
      << none.failure;
}

// The disturbance gain bounds what any disturbance of at most 1 N m does to the torque: the
// loop (plant and the runtime's law, from rest) is simulated here with the disturbance that
// drives the torque furthest at one sample (the signs of the impulse response, reversed), which
// reaches the l1 norm's sum up to that sample; the bound holds it and its tail is small. The same
// for the torque's change per sample. A loop that does not contract has no bound.
TEST(Study, DisturbanceGainBoundsTheWorstDisturbance) {
  const std::string text = std::string(kShaft) + "mpc: {prediction_horizon: auto, control_horizon: 1}\n";
  const Study s = run_study(StudyCommand::kDesign, load_config("shaft.yaml", text).config, false);
  ASSERT_TRUE(s.design && s.design->closed_loop);
  const DiscretePlant& d = s.design->discrete;
  const Eigen::RowVectorXd& K = s.design->closed_loop->chosen.K;
  const DisturbanceGain g = disturbance_gain(d, K);
  ASSERT_TRUE(std::isfinite(g.torque) && std::isfinite(g.change));
  EXPECT_GE(g.torque, 1.0);  // a constant disturbance is compensated in full (E_d = B_d here)
  const int L = 600;
  // u_k from rest under the disturbance sequence dist (order 1: x, the previous x, u).
  const auto torques = [&](const std::vector<double>& dist) {
    double x = 0.0, x_before = 0.0, u = 0.0;
    std::vector<double> out;
    for (int k = 0; k < L; ++k) {
      u += K(1) * (0.0 - x) - K(0) * (x - x_before);
      out.push_back(u);
      x_before = x;
      x = d.Ad(0, 0) * x + d.Bd(0) * u + d.Ed(0) * dist[static_cast<std::size_t>(k)];
    }
    return out;
  };
  std::vector<double> impulse(L, 0.0);
  impulse[0] = 1.0;
  const std::vector<double> h = torques(impulse);
  std::vector<double> worst(L), worst_change(L);
  for (int k = 0; k < L; ++k) {
    worst[static_cast<std::size_t>(k)] = h[static_cast<std::size_t>(L - 1 - k)] >= 0.0 ? 1.0 : -1.0;
    const double change =
        h[static_cast<std::size_t>(L - 1 - k)] - (L - 2 - k >= 0 ? h[static_cast<std::size_t>(L - 2 - k)] : 0.0);
    worst_change[static_cast<std::size_t>(k)] = change >= 0.0 ? 1.0 : -1.0;
  }
  const double reached = torques(worst).back();
  EXPECT_LE(reached, g.torque);
  EXPECT_GE(reached, g.torque * (1.0 - 1e-9));
  const std::vector<double> u = torques(worst_change);
  const double change = u[L - 1] - u[L - 2];
  EXPECT_LE(change, g.change);
  EXPECT_GE(change, g.change * (1.0 - 1e-9));
  Eigen::RowVectorXd unstable = K;
  unstable(1) = -K(1);
  EXPECT_FALSE(std::isfinite(disturbance_gain(d, unstable).torque));
}

// Overshoot 0 behind a nominal torque limit: a design whose step the clamp engages is not
// linear and shows nothing, and a faster one needs more torque, so the search looks among the
// slower ones, as it does below the actuator's limits; the design it finds stays off the clamp.
TEST(Study, OvershootZeroBehindATorqueLimitFindsADesignOffTheClamp) {
  std::string text = kShaft;
  text.replace(text.find("overshoot: 0.15"), 15, "overshoot: 0");
  text.replace(text.find("settling_time_s: 0.4"), 20, "settling_time_s: 0.8");
  text +=
      "mpc: {prediction_horizon: auto, control_horizon: 1}\n"
      "simulation: {scenarios: [{name: nominal, torque_limit_Nm: 10}]}\n"
      "verify: {overshoot_tolerance: 0, settling_tolerance_s: 0}\n";
  const Study s = run_study(StudyCommand::kTune, load_config("shaft.yaml", text).config, false);
  ASSERT_EQ(s.verdict, Verdict::kPass) << s.failure;  // with no tolerance
  EXPECT_LT(s.design->closed_loop->chosen.predicted.peak_torque_Nm, 10.0);
}

TEST(Study, RunsWithoutFilesAndGivesAVerdict) {
  const LoadedConfig loaded = load_config("shaft.yaml", std::string(kShaft) + "mpc: {prediction_horizon: 6}\n");
  const Study study = run_study(StudyCommand::kTune, loaded.config, true);
  ASSERT_EQ(study.verdict, Verdict::kPass) << study.failure;
  ASSERT_TRUE(study.artifact.has_value());
  EXPECT_EQ(study.artifact->name, "layer_test");
  EXPECT_EQ(study.artifact->gain.Kx, study.mpc->gain.Kx);
}

}  // namespace
}  // namespace mpctune

namespace mpctune {
namespace {

// The top level of a schedule, and each point's values written at a top level of its own.
const char* kScheduleTop = R"(name: sched_test
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318, sync_tolerance_rpm: 50}
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50
  settling_rule: envelope
mpc: {prediction_horizon: 6, control_horizon: 1}
observer: {gain: 2.0}
simulation:
  scenarios:
    - {name: nominal}
    - {name: compensated, disturbance: paper, observer: true}
)";

std::string alone(const std::string& plant, const std::string& shift, const std::string& spec, const std::string& mpc) {
  return "name: sched_test\nplant:\n" + plant + "  sample_time_s: 0.01\nshift: " + shift + "\nspec:\n" + spec +
         "mpc: " + mpc +
         "\nobserver: {gain: 2.0}\nsimulation:\n  scenarios:\n    - {name: nominal}\n"
         "    - {name: compensated, disturbance: paper, observer: true}\n";
}

void expect_same_bits(const Study& a, const Study& b, const std::string& name) {
  SCOPED_TRACE(name);
  EXPECT_EQ(a.verdict, b.verdict);
  EXPECT_EQ(a.failure, b.failure);
  ASSERT_EQ(a.poles.size(), b.poles.size());
  for (std::size_t i = 0; i < a.poles.size(); ++i) EXPECT_EQ(a.poles[i], b.poles[i]);
  ASSERT_EQ(a.mpc.has_value(), b.mpc.has_value());
  if (a.mpc) {
    EXPECT_EQ(a.mpc->prediction_horizon, b.mpc->prediction_horizon);
    EXPECT_EQ(a.mpc->control_horizon, b.mpc->control_horizon);
    EXPECT_TRUE(a.mpc->gain.Kx == b.mpc->gain.Kx) << a.mpc->gain.Kx << " vs " << b.mpc->gain.Kx;
    EXPECT_EQ(a.mpc->gain.Ky, b.mpc->gain.Ky);
    EXPECT_TRUE(a.mpc->q == b.mpc->q);
    EXPECT_TRUE(a.mpc->r == b.mpc->r);
    EXPECT_EQ(a.mpc->gain_residual, b.mpc->gain_residual);
    EXPECT_EQ(a.mpc->pole_distance, b.mpc->pole_distance);
  }
  ASSERT_EQ(a.closed_loop.has_value(), b.closed_loop.has_value());
  if (!a.closed_loop) return;
  EXPECT_TRUE(a.closed_loop->observer_gain == b.closed_loop->observer_gain);
  ASSERT_EQ(a.closed_loop->scenarios.size(), b.closed_loop->scenarios.size());
  for (std::size_t i = 0; i < a.closed_loop->scenarios.size(); ++i) {
    const ScenarioResult &x = a.closed_loop->scenarios[i], &y = b.closed_loop->scenarios[i];
    EXPECT_EQ(x.scenario.name, y.scenario.name);
    EXPECT_EQ(x.metrics.value().overshoot, y.metrics.value().overshoot);
    EXPECT_EQ(x.metrics.value().settling_time_s, y.metrics.value().settling_time_s);
    EXPECT_EQ(x.metrics.value().peak_torque_Nm, y.metrics.value().peak_torque_Nm);
    EXPECT_EQ(x.metrics.value().iae, y.metrics.value().iae);
    EXPECT_EQ(x.metrics.value().sync_time_s, y.metrics.value().sync_time_s);
    EXPECT_EQ(x.meets_spec, y.meets_spec);
    EXPECT_EQ(x.trace.output, y.trace.output);
    EXPECT_EQ(x.trace.torque_Nm, y.trace.torque_Nm);
    EXPECT_EQ(x.trace.estimate_Nm, y.trace.estimate_Nm);
  }
  ASSERT_EQ(a.artifact.has_value(), b.artifact.has_value());
}

// issue 13, item 5: each schedule point equals the same design run alone, bit for bit (the
// gains, the weights, the simulated metrics and traces, the verdict), for tune and verify.
TEST(Schedule, EachPointEqualsTheSameDesignRunAlone) {
  const std::string text = std::string(kScheduleTop) + R"(schedule:
  - {name: up_1_3}
  - name: up_3_5
    shift: {motor_speed_rpm: 4000, from_ratio: 10.318, to_ratio: 6.5}
    plant: {inertia: 0.025}
  - name: down_3_1
    shift: {motor_speed_rpm: 1500, from_ratio: 10.318, to_ratio: 27.806}
    spec: {settling_band: 0.02, overshoot: 0.1}
    mpc: {prediction_horizon: 8}
  - name: too_fast
    spec: {settling_time_s: 0.05}
)";
  const std::vector<std::string> standalone = {
      alone("  inertia: 0.0192\n  damping: 0.0011\n",
            "{motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318, sync_tolerance_rpm: 50}",
            "  overshoot: 0.15\n  settling_time_s: 0.4\n  settling_band_rpm: 50\n  settling_rule: envelope\n",
            "{prediction_horizon: 6, control_horizon: 1}"),
      alone("  inertia: 0.025\n  damping: 0.0011\n",
            "{motor_speed_rpm: 4000, from_ratio: 10.318, to_ratio: 6.5, sync_tolerance_rpm: 50}",
            "  overshoot: 0.15\n  settling_time_s: 0.4\n  settling_band_rpm: 50\n  settling_rule: envelope\n",
            "{prediction_horizon: 6, control_horizon: 1}"),
      alone("  inertia: 0.0192\n  damping: 0.0011\n",
            "{motor_speed_rpm: 1500, from_ratio: 10.318, to_ratio: 27.806, sync_tolerance_rpm: 50}",
            "  overshoot: 0.1\n  settling_time_s: 0.4\n  settling_band: 0.02\n  settling_rule: envelope\n",
            "{prediction_horizon: 8, control_horizon: 1}"),
      alone("  inertia: 0.0192\n  damping: 0.0011\n",
            "{motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318, sync_tolerance_rpm: 50}",
            "  overshoot: 0.15\n  settling_time_s: 0.05\n  settling_band_rpm: 50\n  settling_rule: envelope\n",
            "{prediction_horizon: 6, control_horizon: 1}")};
  const LoadedConfig loaded = load_config("schedule.yaml", text);
  ASSERT_EQ(loaded.config.schedule.size(), standalone.size());
  const std::vector<PointStudy> tuned = run_schedule(StudyCommand::kTune, loaded.config, true);
  ASSERT_EQ(tuned.size(), standalone.size());
  bool failed = false;
  for (std::size_t i = 0; i < standalone.size(); ++i) {
    const Config single = load_config("alone.yaml", standalone[i]).config;
    EXPECT_EQ(tuned[i].name, loaded.config.schedule[i].name);
    expect_same_bits(tuned[i].study, run_study(StudyCommand::kTune, single, true), tuned[i].name);
    failed = failed || tuned[i].study.verdict != Verdict::kPass;
    // verify with the weights tune found, given at the point and at the top level alike
    if (!tuned[i].study.mpc || tuned[i].study.verdict != Verdict::kPass) continue;
    std::string q;
    for (Eigen::Index k = 0; k < tuned[i].study.mpc->q.size(); ++k)
      q += (k ? ", " : "") + format_number(tuned[i].study.mpc->q[k]);
    const std::string weights = "weights: {Q: [" + q + "], R: " + format_number(tuned[i].study.mpc->r[0]) + "}\n";
    const Config point_verify = load_config("schedule.yaml", text + weights).config.schedule[i].config;
    expect_same_bits(run_study(StudyCommand::kVerify, point_verify, false),
                     run_study(StudyCommand::kVerify, load_config("alone.yaml", standalone[i] + weights).config, false),
                     tuned[i].name + " verify");
  }
  EXPECT_TRUE(failed) << "the schedule should hold a failing point too";
}

// A point's spec in the other form replaces the top level's whole: poles over a transient spec
// and a transient spec over poles; a band in one unit replaces the other.
TEST(Schedule, ASpecInTheOtherFormReplacesTheTopLevels) {
  const std::string text = std::string(kScheduleTop) + R"(schedule:
  - {name: given, spec: {poles: [[0.8971, 0.1434], [0.8971, -0.1434]]}}
  - {name: band, spec: {settling_band: 0.03}}
)";
  const LoadedConfig loaded = load_config("schedule.yaml", text);
  const Config& given = loaded.config.schedule[0].config;
  ASSERT_TRUE(std::holds_alternative<Poles>(given.design.spec));
  EXPECT_EQ(std::get<Poles>(given.design.spec).size(), 2u);
  EXPECT_EQ(loaded.config.schedule[0].source.line_of("spec.poles"), 19);
  const Config& band = loaded.config.schedule[1].config;
  EXPECT_EQ(std::get<TransientSpec>(band.design.spec).settling_band, 0.03);
  EXPECT_FALSE(band.settling_band_rpm.has_value());
  EXPECT_EQ(std::get<TransientSpec>(band.design.spec).overshoot, 0.15);  // inherited
  const std::string back = std::string(kScheduleTop) + "schedule:\n  - {name: transient, spec: {overshoot: 0.1}}\n";
  std::string poles_top = back;
  poles_top.replace(
      poles_top.find("  overshoot: 0.15\n  settling_time_s: 0.4\n  settling_band_rpm: 50\n  settling_rule: envelope\n"),
      91, "  poles: [[0.8971, 0.1434], [0.8971, -0.1434]]\n");
  const Error e =
      error_of([&] { load_config("schedule.yaml", poles_top); });  // a transient spec needs its settling time
  EXPECT_EQ(e.field(), "schedule[0].spec.settling_time_s") << e.what();
}

// An error the study finds at a point is placed at the key's line (here the inherited
// observer gain's, which the point's lighter shaft makes unstable) and named under the point.
TEST(Schedule, AStudyErrorOfAPointNamesThePointAndItsLine) {
  const std::string text =
      std::string(kScheduleTop) + "schedule:\n  - {name: a}\n  - name: b\n    plant: {inertia: 0.005}\n";
  const LoadedConfig loaded = load_config("schedule.yaml", text);
  const Error e = error_of([&] { run_schedule(StudyCommand::kTune, loaded.config, false); });
  EXPECT_EQ(e.file(), "schedule.yaml");
  EXPECT_EQ(e.field(), "schedule[1].observer.gain") << e.what();
  EXPECT_EQ(e.line(), 13) << e.what();
}

}  // namespace
}  // namespace mpctune
