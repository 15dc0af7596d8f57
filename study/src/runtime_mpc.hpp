// The MPC as the ECU runs it: runtime/mpctune_runtime.c, the source the ECU compiles, built into
// mpctune::study twice, in float and in double (study/CMakeLists.txt renames its functions for
// each), behind core's Controller interface. Private to the study layer.
#pragma once

#include <memory>
#include <optional>

#include <Eigen/Dense>

#include "mpctune/core/simulation.hpp"

namespace mpctune {

/// What goes into the runtime's mpctune_params, as doubles that its scalar holds exactly: the
/// values the gain header emits (emitted_value), so that converting them loses nothing.
struct RuntimeMpcValues {
  Eigen::RowVectorXd kx;  ///< n + 1
  double ky = 0.0;
  Eigen::MatrixXd ad;                               ///< n x n
  Eigen::VectorXd bd, ed;                           ///< n
  std::optional<Eigen::RowVectorXd> observer_gain;  ///< L; unset: the observer is off
  double sample_time_s = 0.0;
  TorqueLimits limits;  ///< an infinite limit is none (the runtime's MPCTUNE_RT_NO_LIMIT)
  /// header.storage: calibration: the values are read by mpctune_load at every start, as the
  /// ECU reads its P_CALIBRATION.
  bool calibration = false;
};

namespace runtime_float {
/// The runtime compiled with float as its scalar.
std::unique_ptr<Controller> make_runtime_mpc(const RuntimeMpcValues& values);
}  // namespace runtime_float

namespace runtime_double {
/// The runtime compiled with MPCTUNE_RT_DOUBLE.
std::unique_ptr<Controller> make_runtime_mpc(const RuntimeMpcValues& values);
}  // namespace runtime_double

}  // namespace mpctune
