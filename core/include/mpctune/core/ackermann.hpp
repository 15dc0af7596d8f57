// State-feedback gain by Ackermann's formula for the incremental model (docs/theory.md,
// "Ackermann"): K = e_(n+1)^T C^-1 phi(At), C = [Bt, At Bt, ..., At^n Bt].
#pragma once

#include <optional>

#include <Eigen/Dense>

#include "mpctune/core/plant.hpp"
#include "mpctune/core/poles.hpp"

namespace mpctune {

/// Relative singular-value threshold below which the controllability matrix counts as
/// rank-deficient: sigma_min <= kControllabilityRankTolerance * sigma_max.
inline constexpr double kControllabilityRankTolerance = 1e-10;

/// Largest allowed distance between a requested pole and the recomputed eigenvalue of
/// At - Bt K, relative to max(1, |pole|). Loose enough for the sqrt(eps) sensitivity of a
/// double pole, tight enough to catch a wrong gain.
inline constexpr double kPlacementTolerance = 1e-6;

struct AckermannResult {
  Eigen::RowVectorXd K;                    ///< 1 x (n+1) gain on [dx; y]
  double Ky = 0.0;                         ///< last entry of K, the reference gain (eq. 12)
  double controllability_condition = 0.0;  ///< sigma_max / sigma_min of C
  Poles closed_loop_poles;                 ///< eig(At - Bt K), sorted (poles.hpp)
  double placement_error = 0.0;            ///< max distance between closed_loop_poles and the request
};

/// Ackermann's formula split in two: the part that depends on the model only (the row
/// e_(n+1)^T C^-1 and the controllability check), made once, and the gain for a pole set, cheap
/// enough to evaluate for every candidate of a pole search (closed_loop_rule.hpp).
class PolePlacer {
 public:
  /// Throws Error(kInfeasible) when the model is not controllable (the rank test above).
  explicit PolePlacer(const IncrementalModel& model);
  /// K = e_(n+1)^T C^-1 phi(At) for model.size() poles closed under conjugation (unchecked).
  Eigen::RowVectorXd gain(const Poles& poles) const;
  double controllability_condition() const { return condition_; }

 private:
  Eigen::MatrixXd At_;
  Eigen::RowVectorXd row_;  ///< e_(n+1)^T C^-1
  double condition_ = 0.0;
};

/// Places the poles of At - Bt K at `poles` (model.size() of them, validated by
/// validate_poles). Throws Error(kInvalidInput) for a wrong count or invalid poles,
/// Error(kInfeasible) when the model is not controllable (rank test above, the message
/// gives the condition number) or when the recomputed eigenvalues miss the request by more
/// than kPlacementTolerance. With `known`: the gain that places them was found otherwise (the
/// weights' placement, closed_loop_rule.hpp), and is taken and checked the same way instead of
/// computed. It is the same gain in exact arithmetic (a single input's gain is unique), but
/// recomputing it from the eigenvalues would move it by about cond(C) eps, off the few gains
/// that weights reach at a short horizon.
AckermannResult ackermann(const IncrementalModel& model, const Poles& poles,
                          const std::optional<Eigen::RowVectorXd>& known = std::nullopt);

}  // namespace mpctune
