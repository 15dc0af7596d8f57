// Plant models: the paper's motor shaft (eq. 1, 4), any continuous SISO model, its exact
// zero-order-hold discretization (eq. 5) and the incremental model (eq. 6-7).
// Derivations: docs/theory.md, "Plant" and "Discretization".
#pragma once

#include <Eigen/Dense>

namespace mpctune {

/// Continuous SISO plant x' = A x + B u + E d, y = C x of order n = A.rows().
struct ContinuousPlant {
  Eigen::MatrixXd A;     ///< n x n
  Eigen::VectorXd B;     ///< n, input (torque) column
  Eigen::VectorXd E;     ///< n, disturbance column
  Eigen::RowVectorXd C;  ///< 1 x n, output row
  int order() const { return static_cast<int>(A.rows()); }
};

/// The paper's shaft J w' = T_m - b w + d (eq. 1): A = -b/J, B = E = 1/J, C = 1.
/// inertia_kgm2 > 0, damping_Nms >= 0; throws Error(kInvalidInput) otherwise.
ContinuousPlant make_shaft(double inertia_kgm2, double damping_Nms);

/// Largest plant order accepted. Ackermann's formula loses accuracy fast with the order;
/// beyond this the pole check would fail anyway.
inline constexpr int kMaxPlantOrder = 12;

/// Checks sizes (A square, B, E, C of length n, 1 <= n <= kMaxPlantOrder) and finiteness; throws
/// Error(kInvalidInput) naming "plant.A" etc. otherwise.
void validate(const ContinuousPlant& plant);

/// Discrete plant x_(k+1) = Ad x_k + Bd u_k + Ed d_k, y_k = Cd x_k (eq. 5).
struct DiscretePlant {
  Eigen::MatrixXd Ad;     ///< n x n
  Eigen::VectorXd Bd;     ///< n
  Eigen::VectorXd Ed;     ///< n
  Eigen::RowVectorXd Cd;  ///< 1 x n
  double sample_time_s = 0.0;
  int order() const { return static_cast<int>(Ad.rows()); }
};

/// Exact zero-order hold: expm(T [[A, B, E], [0, 0, 0]]) = [[Ad, Bd, Ed], [0, I, 0]].
/// sample_time_s must be finite and > 0.
DiscretePlant discretize(const ContinuousPlant& plant, double sample_time_s);

/// Incremental model (eq. 7) with state [dx; y] of size n + 1:
/// At = [[Ad, 0], [Cd Ad, 1]], Bt = [Bd; Cd Bd], Ct = [0 ... 0 1].
struct IncrementalModel {
  Eigen::MatrixXd At;     ///< (n+1) x (n+1)
  Eigen::VectorXd Bt;     ///< n+1
  Eigen::RowVectorXd Ct;  ///< 1 x (n+1)
  int size() const { return static_cast<int>(At.rows()); }
};

IncrementalModel make_incremental(const DiscretePlant& plant);

}  // namespace mpctune
