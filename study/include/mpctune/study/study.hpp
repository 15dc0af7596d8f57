// mpctune::study: the chain behind design, tune, verify and sim (docs/design.md §1) on a typed
// Config: design -> weights or MPC check -> closed loop -> verdict -> the gain artifact. It reads
// and writes no file, prints nothing and knows no exit code, so that the program, the fuzz
// harness (fuzz/) and any other program (examples/study) run the same code.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mpctune/codegen/header.hpp"
#include "mpctune/config/config.hpp"
#include "mpctune/core/design.hpp"
#include "mpctune/study/closed_loop.hpp"
#include "mpctune/study/robustness.hpp"
#include "mpctune/tuner/tuner.hpp"

namespace mpctune {

enum class StudyCommand {
  kDesign,  ///< plant, discrete plant, poles and Ackermann gain
  kTune,    ///< design, weights Q and R that reproduce the gain, closed loop, verdict
  kVerify,  ///< design, the config's weights, closed loop, verdict
  kSim,     ///< design, the config's weights (or the Ackermann gain), closed loop, no verdict
};

/// "design", "tune", "verify", "sim".
const char* to_string(StudyCommand command);

/// What a study came to. Invalid input is not an outcome: it is an Error.
enum class Verdict {
  kPass,
  kInfeasible,          ///< no controller of this form can meet the request
  kSolverFailure,       ///< the weights' solver stopped without an answer
  kVerificationFailed,  ///< the closed loop, the poles or the float check missed
};

struct Study {
  std::optional<Config> config;
  std::optional<TransientSpec> spec;  ///< the transient spec used
  std::optional<SecondOrder> second_order;
  Poles poles;  ///< requested closed-loop poles (all n + 1 with a plant)
  std::optional<double> sample_time_s;
  /// closed_loop rule with mpc.prediction_horizon: auto at N_c = 1: the smallest Np at which
  /// diagonal weights realize the design, the gentlest over every Np up to mpc.horizon_bound
  /// (the tuner uses it).
  std::optional<int> auto_prediction_horizon;
  /// With auto_prediction_horizon above 1: what rules the design out at the horizon below it.
  std::optional<HorizonBelow> horizon_below;
  /// closed_loop rule with a given Np at N_c = 1: the gentlest design over every Np up to
  /// mpc.horizon_bound, when its objective (spec.objective) is less than the given Np's design's.
  struct GentlerDesign {
    int prediction_horizon = 0;  ///< the smallest Np that realizes it
    DesignObjective objective = DesignObjective::kPeakTorque;
    double value = 0.0;       ///< its objective_value: peak torque [N m], peak torque rate [N m/s] or delay margin [s]
    double here_value = 0.0;  ///< that of the design at the given Np
  };
  std::optional<GentlerDesign> gentler;
  std::optional<Design> design;
  std::optional<MpcCheck> mpc;        ///< verify: the config's weights; tune: the tuner's
  std::optional<TunerResult> tuning;  ///< tune only
  /// tune, verify and sim: the scenarios, the MPC in header.scalar as the ECU runs it
  std::optional<ClosedLoopReport> closed_loop;
  /// tune and verify with header.scalar: float: the poles of the gains as the header emits
  /// them. (The closed loop itself runs the float controller: closed_loop.)
  struct FloatCheck {
    double pole_distance = 0.0;  ///< of eig(At - Bt float(Kx)) from the requested poles
    bool pass = false;           ///< within verify.pole_tolerance
  };
  std::optional<FloatCheck> float_check;
  /// tune, verify and sim with a robustness: section: after the closed loop (a failure there
  /// fails tune and verify only with robustness.require).
  std::optional<RobustnessReport> robustness;
  /// With `want_header` and a pass: what the gain header holds (codegen renders it).
  std::optional<GainArtifact> artifact;
  Verdict verdict = Verdict::kPass;
  std::string failure;  ///< why the verdict is not a pass (empty on pass)
};

/// Runs `command` on `config`. Outcomes (infeasible, solver stopped, verification failed) are
/// the verdict with its reason; `tune` checks the symbol prefix (header.prefix, or the name),
/// `want_header` the float gains, and fills the artifact on a pass. Throws Error for invalid input, naming the config
/// field (locate() in the config layer places it in the file).
/// `progress` hears of each stage (the weights, the horizon search, each scenario). The
/// robustness: section's runs go on `jobs` threads (run_robustness); the study is the same for
/// any number of jobs.
Study run_study(StudyCommand command, const Config& config, bool want_header, const Progress& progress = {},
                int jobs = 1);

/// One operating point of a schedule and what `command` came to on it.
struct PointStudy {
  std::string name;
  Study study;
};

/// Runs `command` on every point of `config.schedule`, in its order: run_study on each point's
/// own config, so each point's study is the one of the same design run alone. The schedule's
/// verdict is the worst point's (the CLI's exit codes order the verdicts). An error about a
/// point is placed at its key (locate with the point), named under it ("schedule[1].spec...").
/// `progress` hears of each point's stages, after the point's name; `jobs` is run_study's.
std::vector<PointStudy> run_schedule(StudyCommand command, const Config& config, bool want_header,
                                     const Progress& progress = {}, int jobs = 1);

}  // namespace mpctune
