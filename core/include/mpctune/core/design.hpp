// The design chain of docs/design.md §1 as two pure functions: inputs -> Ackermann gain, and
// (design, horizons, weights) -> MPC gain with its closed loop. docs/theory.md.
#pragma once

#include <optional>
#include <variant>

#include <Eigen/Dense>

#include "mpctune/core/ackermann.hpp"
#include "mpctune/core/closed_loop_rule.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/mpc.hpp"
#include "mpctune/core/plant.hpp"
#include "mpctune/core/poles.hpp"

namespace mpctune {

struct DesignInputs {
  ContinuousPlant plant;
  double sample_time_s = 0.0;
  /// A transient requirement, or all n + 1 closed-loop poles given directly (z-plane).
  std::variant<TransientSpec, Poles> spec;
  /// With a TransientSpec: the n - 1 extra poles, or std::nullopt for the "plant" policy.
  std::optional<Poles> extra_poles;
  /// The closed_loop rule's inputs (a TransientSpec with that rule needs `nominal`):
  std::optional<NominalStep> nominal;  ///< the step it predicts
  double margin = 0.0;                 ///< spec.margin
  GainTest realizable;                 ///< which gains the controller realizes (empty: all)
  std::string realized_where;          ///< where `realizable` asks, in words ("at Np = 6")
  /// A costlier test, asked only of the designs found, least aggressive first (N_c > 1).
  GainTest realizable_choice;
  /// Without extra_poles: where the weights put the extra poles (spec.extra_poles: weights;
  /// empty: the plant's own), each at least extra_pole_factor times as fast as the pair.
  PairPlacement by_weights;
  double extra_pole_factor = 3.0;
  int placement_horizon = 0;       ///< the N_p by_weights places at (for words)
  bool placement_longest = false;  ///< that N_p is the longest searched (a refusal is then the spec's)
};

struct Design {
  DiscretePlant discrete;
  IncrementalModel model;
  std::optional<SecondOrder> second_order;      ///< set when the spec was a TransientSpec
  Poles requested_poles;                        ///< the n + 1 poles asked of At - Bt K
  std::optional<ClosedLoopChoice> closed_loop;  ///< set by the closed_loop rule
  AckermannResult ackermann;
};

/// A design, or why the closed_loop rule's search found none (a value: the study loops on it).
struct DesignOutcome {
  std::optional<Design> design;
  ClosedLoopRefusal refusal = ClosedLoopRefusal::kNone;
  std::optional<Error> refused;  ///< with a refusal: the Error(kInfeasible) that design() throws
};

/// Discretizes, builds the incremental model, derives the poles and places them; a search that
/// finds no design is the outcome's refusal. Throws Error(kInvalidInput) for bad inputs,
/// Error(kInfeasible) for an uncontrollable model.
DesignOutcome design_outcome(const DesignInputs& inputs);

/// design_outcome's design; throws its refusal.
Design design(const DesignInputs& inputs);

/// A relative gain residual ||Kx - K||_inf / max(1, ||K||_inf) at or below this is an exact
/// match (docs/design.md §2.7).
inline constexpr double kExactGainTolerance = 1e-9;

/// The MPC of given horizons and weights, compared with a design.
struct MpcCheck {
  int prediction_horizon = 0;
  int control_horizon = 0;
  Eigen::VectorXd q;  ///< Np diagonal entries of Q
  Eigen::VectorXd r;  ///< Nc diagonal entries of R
  MpcGain gain;
  Poles closed_loop_poles;   ///< eig(At - Bt Kx), sorted
  double gain_residual = 0;  ///< ||Kx - K_ackermann||_inf
  double pole_distance = 0;  ///< max distance of closed_loop_poles from the requested poles
  /// gain_residual <= kExactGainTolerance * max(1, ||K||_inf)
  bool exact() const;
  double ackermann_scale = 1;  ///< max(1, ||K_ackermann||_inf)
};

MpcCheck check_mpc(const Design& d, int prediction_horizon, int control_horizon, const Eigen::VectorXd& q,
                   const Eigen::VectorXd& r);

}  // namespace mpctune
