// The closed-loop settling rule (docs/theory.md §4, "The closed-loop rule"): the dominant pole pair chosen so that the
// nominal step, predicted exactly as the judged run goes, meets the spec with no tolerance;
// among the pairs that do, the least aggressive one.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mpctune/core/metrics.hpp"
#include "mpctune/core/plant.hpp"
#include "mpctune/core/poles.hpp"

namespace mpctune {

/// The drive's limits (actuator:). A design is admissible only when its predicted nominal step,
/// and the run from the same start with no step, stay inside them: the torque is affine in the
/// step, so every step between 0 and the nominal one stays inside too, and the runtime's clamp
/// never engages (the paper's premise: the constraints are inactive, so the unconstrained MPC is
/// the MPC).
struct ActuatorLimits {
  double torque_min_Nm = -HUGE_VAL, torque_max_Nm = HUGE_VAL;  ///< [N m]
  std::optional<double> torque_rate_max_Nm_per_s;              ///< max |u_k - u_(k-1)| / T [N m/s]
  /// |u y| <= this, y the speed [rad/s] (a shaft): a motor limited by its power above its base
  /// speed [W]
  std::optional<double> power_max_W;
  /// A disturbance torque of at most this size at every sample, which the design must ride
  /// through within the limits too (the MPC alone, without the observer's compensation) [N m].
  double disturbance_max_Nm = 0.0;
};

/// How much a disturbance moves the torque of the loop with gain K (the MPC alone, the
/// disturbance entering through E_d): the l1 norms of the impulse responses from d to u and to
/// u_k - u_(k-1), each with a bound on its tail beyond the samples summed, so that a disturbance
/// of at most D moves the torque by at most D `torque` and its change per sample by at most
/// D `change`. Infinite when the loop does not contract (|A_cl^N|_inf <= 1/2 for no N up to 2^12).
struct DisturbanceGain {
  double torque = HUGE_VAL;  ///< [N m per N m]
  double change = HUGE_VAL;  ///< [N m per sample, per N m]
};
DisturbanceGain disturbance_gain(const DiscretePlant& discrete, const Eigen::RowVectorXd& K);

/// What the nominal scenario runs: the rule predicts this step.
struct NominalStep {
  double initial_output = 0.0;             ///< y at t = 0 [output units]
  double target_output = 1.0;              ///< w
  double duration_s = 2.0;                 ///< the run's length (a settled response stays to its end)
  std::optional<double> torque_limit_Nm;   ///< the nominal run's limit, with anti-windup
  std::optional<ActuatorLimits> actuator;  ///< the drive's limits, which a design must keep
};

/// The prediction covers what separates it from the judged run (the gains and the runtime's
/// arithmetic in float, the weights' K_x in place of K; both integrate the same exact hold):
/// the rule asks of the prediction an overshoot this much
/// below the spec's and a band this much narrower, both as fractions of the step.
inline constexpr double kPredictionGuard = 1e-5;

/// With an overshoot of 0, each of the numbers that show the step does not overshoot (the
/// differences of its first samples, docs/theory.md §4) must be at least this share of the step:
/// far above the prediction's rounding (about 1e-14 of the step), so that the answer is that of
/// the loop with the design's poles in exact arithmetic.
inline constexpr double kShownMargin = 1e-10;

/// The nominal step with the gain K (Kx = K, Ky = its last entry) on the exact discrete plant,
/// as the runtime runs it: the state starts at x0 (the run's initial_state(plant, y0)) with
/// x_(-1) = x_0 and u_(-1) = 0, and u_k = u_(k-1) + Ky w - K [x_k - x_(k-1); y_k], limited as the runtime
/// limits it. At the samples this is the judged run without its rounding and integration error.
/// With `stop_above`, the run ends at the first sample whose signed excursion beyond w exceeds
/// that share of the step, and with `stop_unsettled` at the first sample after its time that lies
/// outside its band (Trace::stopped_early): the search needs no more of a run that failed.
struct UnsettledStop {
  double after_s = 0.0;  ///< the latest settling time that passes
  double band = 0.0;     ///< the band, as a share of the step
};
Trace predict_step(const DiscretePlant& discrete, const Eigen::VectorXd& x0, const Eigen::RowVectorXd& K,
                   const NominalStep& run, std::optional<double> stop_above = std::nullopt,
                   std::optional<UnsettledStop> stop_unsettled = std::nullopt);

/// The z-plane pair of the continuous pair with damping zeta and natural frequency omega_n,
/// sampled at T: complex conjugates below zeta = 1, two real poles from it on (the rule's lines).
std::array<Pole, 2> pair_at(double zeta, double omega_n, double T);

/// One design that meets the spec in prediction.
struct ClosedLoopCandidate {
  double zeta = 0.0;     ///< of the continuous pair the dominant poles map from (> 1: two real poles)
  double omega_n = 0.0;  ///< [rad/s]
  std::array<Pole, 2> dominant;
  Poles poles;            ///< all n + 1: the dominant pair, then the extra poles
  Eigen::RowVectorXd K;   ///< the gain that places them
  StepMetrics predicted;  ///< of predict_step
  /// The least and the largest torque of the predicted nominal step and of the run from the same
  /// start with no step (with actuator limits: every step between stays within them) [N m].
  double torque_low_Nm = 0.0, torque_high_Nm = 0.0;
  /// With actuator.disturbance_max_Nm D > 0: D times the disturbance gain, by which the torque
  /// may leave [torque_low_Nm, torque_high_Nm] and which the limits keep room for [N m].
  double disturbance_torque_Nm = 0.0;
  double extra_pole_radius = 0.0;  ///< placed by the weights: the bound on the other poles, |z| <= this
  /// With spec.objective: delay_margin, the loop's delay margin (stability_margins; HUGE_VAL when
  /// no delay destabilizes it) [s]; else NaN, not computed.
  double delay_margin_s = std::nan("");
};

/// Whether the controller realizes the gain K on `model` (the MPC's weights reach only some
/// gains: docs/theory.md §9).
using GainTest = std::function<bool(const IncrementalModel& model, const Eigen::RowVectorXd& K)>;

/// The gain, realized by the controller, whose closed loop has the dominant pair and every other
/// pole in the disc with the diameter [least, radius] on the real axis; std::nullopt when the
/// controller realizes none (docs/theory.md §4, "Order above 1").
struct PlacedLoop {
  Eigen::RowVectorXd K;  ///< the gain
  Poles others;          ///< the loop's poles beyond the pair, as computed from K
};
using PairPlacement = std::function<std::optional<PlacedLoop>(
    const IncrementalModel& model, const std::array<Pole, 2>& pair, double radius, double least)>;

/// How the rule treats the poles beyond the dominant pair (plants of order above 1).
struct ExtraPoleRule {
  std::optional<Poles> poles;  ///< given (spec.extra_poles: [...]), else:
  /// Where the weights put them (spec.extra_poles: weights): each at least `factor` times as fast
  /// as the dominant pair, |z| <= |z_d|^factor with z_d the slower dominant pole, and on no
  /// smaller a magnitude than kSmallestSearchedPole. Empty: the plant's own (desired_poles).
  PairPlacement by_weights;
  double factor = 3.0;   ///< spec.extra_pole_factor
  int horizon = 0;       ///< the N_p by_weights places at, for the words of a refusal and the report
  bool longest = false;  ///< no longer N_p is searched: a refusal names the spec, not the horizon
};

/// No pole the rule searches lies closer to the origin than this (a real pole there is dead
/// beat, which only an explicit poles list asks for).
inline constexpr double kSmallestSearchedPole = 1e-3;

struct ClosedLoopChoice {
  ClosedLoopCandidate chosen;
  int meeting = 0;                 ///< how many of the searched lines of damping had a design that meets the spec
  int evaluations = 0;             ///< predicted steps
  int choice_tests = 0;            ///< designs asked of choice_test
  bool choice_passed = false;      ///< with choice_test: the chosen design passed it
  bool placed_by_weights = false;  ///< the extra poles are where the weights put them
  double extra_pole_factor = 0.0;  ///< then: spec.extra_pole_factor
  int placement_horizon = 0;       ///< then: the N_p the weights placed at
  double margin = 0.0;             ///< spec.margin: the share of each requirement kept as slack
  std::string why;                 ///< the choice in words
};

/// What spec.objective measures of a design: its predicted step's peak torque [N m] or peak
/// torque rate [N m/s], or its delay margin [s].
double objective_value(const ClosedLoopCandidate& c, DesignObjective objective);

/// What the search minimizes: objective_value, or minus it for the delay margin (the largest
/// margin is the best).
double objective_cost(const ClosedLoopCandidate& c, DesignObjective objective);

/// How a report names the objective's best design: "smallest peak torque", "smallest peak
/// torque rate", "largest delay margin".
const char* objective_words(DesignObjective objective);

/// The unit of objective_value: "N m", "N m/s" or "s".
const char* objective_unit(DesignObjective objective);

/// Whether the design c keeps `run.actuator` (true without limits), as the search asks of every
/// design: its nominal step and the run with no step from the same start, and room for the
/// disturbance bound. Sets c's torque range and disturbance torque.
bool keeps_actuator(const ContinuousPlant& plant, const DiscretePlant& discrete, const NominalStep& run,
                    ClosedLoopCandidate& c);

/// Why the search found no design. A value: the study loops on it, and no message or field is
/// read back to decide what it means.
enum class ClosedLoopRefusal {
  kNone,
  kNotRealized,        ///< designs meet the spec, and the controller realizes none of them at this horizon
  kUnplaced,           ///< the weights place no loop that meets the spec at this horizon (a longer one may)
  kUnplacedAtLongest,  ///< nor at the longest horizon searched: the spec, the factor or the policy must give
  kBelowGuard,         ///< an overshoot below the guard: no loop found stays below the target to the end of the run
  kOvershoot,          ///< no pair keeps the overshoot and settles within the run
  kSettling,           ///< no pair with the overshoot settles in time
  kActuator,           ///< designs meet the spec, and none of them stays within the actuator's limits
};

/// The search's outcome: a design, or a refusal with its words.
struct ClosedLoopSearch {
  std::optional<ClosedLoopChoice> choice;
  ClosedLoopRefusal refusal = ClosedLoopRefusal::kNone;
  std::string field;    ///< with a refusal: the config key it is about
  std::string message;  ///< with a refusal: why, in words, with the best the search found
  int lines = 0;        ///< damping ratios searched
  /// Lines with designs that meet the spec, realized or not (with `realizable`: the number of
  /// them it refused is `unrealized`).
  int meeting = 0, unrealized = 0;
  int evaluations = 0;  ///< predicted steps
};

/// The search: for each damping ratio on a fixed list (and the spec's own), the smallest
/// natural frequency whose predicted step has a signed peak max sign (y - w) / |step| <=
/// delta (1 - margin) - guard (so with delta = 0 it stays the guard below the target) and
/// settles by t_s (1 - margin) in the band beta - guard (with an overshoot at or below the guard,
/// one shown not to overshoot in exact arithmetic), that keeps `run.actuator`'s limits; then, of
/// those designs, the one of least spec.objective (peak torque, or peak torque rate). With `realizable`, only designs
/// the controller realizes count (on each line the smallest frequency that meets the spec and is realized);
/// `realized_where` says where in words ("at Np = 6"). The extra poles follow `extra` (with by_weights, `realizable` is
/// not asked: the placement is realized). With `choice_test` (a test too costly for every candidate: N_c > 1), the
/// designs found, one per line of damping, are tried least aggressive first, and the first that passes is chosen; when
/// none passes, the least aggressive is, and the tuner has the last word. A search that finds no design returns its
/// refusal; invalid input throws Error(kInvalidInput).
ClosedLoopSearch closed_loop_search(const ContinuousPlant& plant, const DiscretePlant& discrete,
                                    const TransientSpec& spec, double margin, const NominalStep& run,
                                    const ExtraPoleRule& extra, const GainTest& realizable,
                                    const GainTest& choice_test = GainTest(), const std::string& realized_where = "");

}  // namespace mpctune
