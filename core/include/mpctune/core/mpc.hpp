// Unconstrained incremental MPC (eq. 8-13): prediction matrices, the gains of the first move
// and the closed loop they give. docs/theory.md, "MPC gain".
#pragma once

#include <Eigen/Dense>

#include "mpctune/core/plant.hpp"
#include "mpctune/core/poles.hpp"

namespace mpctune {

/// Y = Sx x_k + Su dU over the prediction horizon (eq. 8).
struct Prediction {
  Eigen::MatrixXd Sx;  ///< Np x (n+1), row i = Ct At^i, i = 1..Np
  Eigen::MatrixXd Su;  ///< Np x Nc, Su(i, j) = Ct At^(i-j) Bt for i >= j (1-based), else 0
  int prediction_horizon() const { return static_cast<int>(Sx.rows()); }
  int control_horizon() const { return static_cast<int>(Su.cols()); }
};

/// Largest prediction horizon accepted (Sx and Su grow linearly with it).
inline constexpr int kMaxPredictionHorizon = 1000;

/// Requires 1 <= control_horizon <= prediction_horizon <= kMaxPredictionHorizon; throws Error(kInvalidInput) naming
/// mpc.prediction_horizon / mpc.control_horizon otherwise.
Prediction make_prediction(const IncrementalModel& model, int prediction_horizon, int control_horizon);

/// Gains of the law du_k = Ky w_k - Kx x_k (eq. 12).
struct MpcGain {
  Eigen::RowVectorXd Kx;  ///< 1 x (n+1)
  double Ky = 0.0;
};

/// Kx = e_1^T H^-1 Su^T Q Sx, Ky = e_1^T H^-1 Su^T Q 1 with H = Su^T Q Su + R,
/// Q = diag(q) (Np entries >= 0), R = diag(r) (Nc entries > 0). Throws Error(kInvalidInput)
/// naming weights.Q / weights.R for wrong sizes or values.
MpcGain mpc_gain(const Prediction& prediction, const Eigen::VectorXd& q, const Eigen::VectorXd& r);

/// eig(At - Bt Kx) (eq. 13), sorted as in poles.hpp.
Poles closed_loop_poles(const IncrementalModel& model, const Eigen::RowVectorXd& Kx);

}  // namespace mpctune
