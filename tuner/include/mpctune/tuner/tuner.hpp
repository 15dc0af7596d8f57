// Weight recovery (eq. 15-17, docs/design.md §2.8, docs/theory.md §9): diagonal
// Q and R whose unconstrained MPC gain equals the Ackermann gain, for given horizons.
// The solvers (Ipopt, NLopt) stay behind this header.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mpctune/core/design.hpp"
#include "mpctune/core/progress.hpp"

namespace mpctune {

enum class TunerBackend { kIpopt, kNlopt };
enum class TunerObjective {
  kBalanced,  ///< analytic centre max sum log q_i of the exact matches (unique)
  kResidual,  ///< the paper's relaxation (eq. 17): any minimizer of sum |f_j|
};

const char* to_string(TunerBackend backend);
const char* to_string(TunerObjective objective);
std::optional<TunerBackend> tuner_backend_from_string(const std::string& text);
std::optional<TunerObjective> tuner_objective_from_string(const std::string& text);

/// Largest prediction horizon the search for the smallest feasible one tries.
inline constexpr int kMaxHorizonSearch = 200;
/// Ipopt iterations per probe of that search (at most max_iterations): a probe only has to
/// find an exact iterate, and the centre solve of a horizon out of reach at Nc > 1 does not
/// converge, so without the cap every such probe costs the full max_iterations.
inline constexpr int kSearchIterations = 200;
struct TunerOptions {
  /// The solver asked where mpctune's own simplex and Newton method give no answer
  /// (docs/theory.md §9). NLopt by default: Debian's Ipopt 3.11 spends about 1 ms per
  /// iteration in MUMPS's set-up (docs/performance.md).
  TunerBackend backend = TunerBackend::kNlopt;
  TunerObjective objective = TunerObjective::kBalanced;
  double r = 1.0;              ///< normalization: R = r I (the tuner searches Q only); > 0
  int max_iterations = 3000;   ///< per solve: Ipopt iterations / NLopt evaluations; >= 1
  bool search_horizon = true;  ///< when unreachable, search the smallest Np that reaches K
};

/// Throws Error(kInvalidInput) naming tuner.r (outside [1e-150, 1e150]) or
/// tuner.max_iterations (< 1).
void validate(const TunerOptions& options);

enum class TunerStatus {
  kExact,             ///< the forward check passed: ||Kx(Q,R) - K||_inf <= 1e-9 max(1, ||K||_inf)
  kUnreachable,       ///< the solver converged, but no weights give K at this Np (exit 3)
  kIterationLimit,    ///< the solver stopped at its iteration/evaluation limit (exit 4)
  kNumericalFailure,  ///< NaN/Inf or a numerical breakdown in the solver (exit 4)
  kSolverFailure,     ///< any other solver failure (exit 4)
};
const char* to_string(TunerStatus status);

/// Weights below this fraction of the largest are never emitted: each such weight is either
/// proven zero in every exact match, or set to zero and the problem solved again on that face.
inline constexpr double kWeightFloor = 1e-9;

struct TunerResult {
  TunerStatus status = TunerStatus::kSolverFailure;
  std::string message;  ///< one sentence on the outcome, with the numbers
  /// How the weights were found: "newton" (mpctune's own analytic-centre solve, N_c = 1),
  /// "simplex" (its phase-I simplex, a basic exact match), "ipopt" or "nlopt".
  std::string method;
  std::string backend;        ///< the configured backend, "ipopt" | "nlopt"
  std::string solver_status;  ///< the backend's own word on its last solve; "" when it was not used
  int iterations = 0;         ///< backend iterations (Ipopt) or evaluations (NLopt), summed
  int solves = 0;             ///< how many backend runs it took
  int newton_iterations = 0;  ///< steps of mpctune's Newton method, summed over its faces
  /// Weights and what they give, always filled (for kUnreachable: the nearest match found).
  /// These are the values emitted: no entry lies in (0, kWeightFloor max q).
  MpcCheck check;
  bool objective_balanced = false;  ///< the run asked for the analytic centre
  /// The weights are the analytic centre (on the face of forced and floor zeros), and
  /// mpctune's own KKT check on them passed (N_c = 1 only; never on a solver's word).
  bool centred = false;
  /// N_c > 1: the weights are a local centre, mpctune's KKT check on them passed (the problem
  /// is not convex there, so another local centre may exist).
  bool local_centre = false;
  double kkt_primal = 0.0;         ///< with centred or local_centre: the relative residual of the matching equations
  double kkt_dual = 0.0;           ///< with centred or local_centre: max |q_i (A^T y)_i - 1|
  std::string not_centred_reason;  ///< balanced but not centred: why, in words
  std::vector<int> forced_zero;    ///< 0-based indices of q that every exact match sets to 0 (proven)
  std::vector<int> floor_zero;     ///< 0-based indices set to 0 by the floor rule (not proven)
  /// kUnreachable at N_c = 1 with a Farkas certificate: no exact match with sum q below this
  /// (relative to R) exists; 0 when unreachability rests on a solver's relaxation.
  double unreachable_weight_bound = 0.0;
  /// When not exact: the smallest Np (same Nc) at which K is reachable, if one exists up to
  /// kMaxHorizonSearch. Searched only when search_horizon is set and the result is unreachable.
  std::optional<int> min_prediction_horizon;
  bool horizon_searched = false;
  int search_probes = 0;      ///< horizons the search tried
  int search_iterations = 0;  ///< backend iterations over all of them (0 at N_c = 1)
};

/// Weights (relative to R) beyond this are not a design: a Farkas certificate that rules out
/// every exact match below it is a proof that none exists.
inline constexpr double kCertifiedWeightBound = 1e12;

/// Whether diagonal weights (R = r I) reproduce the gain K on `model` at Np and Nc. At N_c = 1
/// mpctune's simplex decides (a Farkas certificate when they do not); at N_c > 1 it is the
/// horizon search's probe, the tuner's solve (Newton, then Ipopt for up to kSearchIterations),
/// which can miss weights that exist: no certificate.
bool realizes_gain(const IncrementalModel& model, const Eigen::RowVectorXd& K, int prediction_horizon,
                   int control_horizon = 1);

/// At N_c = 1: whether diagonal weights (R = r I) reproduce K at Np, by mpctune's simplex, and
/// when they do not, what its Farkas certificate proves.
struct GainRealization {
  bool realized = false;
  /// Not realized: every match has sum q / r at least this (the certificate's bound: infinite
  /// when A^T y >= 0 holds with room for the rounding of its evaluation, 0 when the simplex ended
  /// without a certificate).
  double refuted_below = 0.0;
  /// The certificate rules out every match with sum q / r below kCertifiedWeightBound, robustly
  /// against the slack of a gain that counts as exact: a proof that none is a design.
  bool certified = false;
};
GainRealization gain_realization(const IncrementalModel& model, const Eigen::RowVectorXd& K, int prediction_horizon);

/// At N_c = 1 and Np: a gain that diagonal weights realize and whose closed loop has the
/// dominant `pair` (real, or complex conjugates) among its poles and every other pole in the disc
/// with the diameter [least, radius] on the real axis. Of those loops (a polytope in the weights,
/// docs/theory.md §9, "Extra poles placed by the weights"), one near the least first move Ky:
/// a point strictly inside the loops whose Ky is within 1e-3 of the least, on the way to their
/// analytic centre. std::nullopt when there is none (the simplex's verdict) or when the model has
/// no pole beyond the pair. The returned loop (the gain and its poles beyond the pair) is checked: the pair within 1e-6
/// max(1, |p|), the other poles in the disc.
std::optional<PlacedLoop> gain_with_dominant_pair(const IncrementalModel& model, const std::array<Pole, 2>& pair,
                                                  double radius, double least, int prediction_horizon);

/// The smallest Np in (lo, kMaxHorizonSearch] for which `reaches(Np)` holds, where it does not
/// hold at lo; std::nullopt when none does. `reaches` must be monotone in Np, as reachable
/// gains are (a zero weight on a new step keeps every old gain): the answer's Np - 1 then rules
/// out every smaller one.
std::optional<int> smallest_horizon(int lo, const std::function<bool(int)>& reaches);

/// Finds Q (Np entries) and R (Nc entries) for the design's Ackermann gain.
/// Throws Error(kInvalidInput) for invalid horizons or options; solver outcomes are results.
/// `progress` hears of the solve and of every horizon the search tries.
TunerResult tune_weights(const Design& design, int prediction_horizon, int control_horizon, const TunerOptions& options,
                         const Progress& progress = {});

}  // namespace mpctune
