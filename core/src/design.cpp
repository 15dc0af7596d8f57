#include "mpctune/core/design.hpp"

#include <algorithm>

namespace mpctune {

Design design(const DesignInputs& inputs) {
  Design d;
  d.discrete = discretize(inputs.plant, inputs.sample_time_s);
  d.model = make_incremental(d.discrete);
  if (const auto* spec = std::get_if<TransientSpec>(&inputs.spec)) {
    d.second_order = second_order_from_spec(*spec);
    d.requested_poles = desired_poles(d.discrete, dominant_poles(*d.second_order, inputs.sample_time_s),
                                      inputs.extra_poles);
  } else {
    d.requested_poles = std::get<Poles>(inputs.spec);
  }
  d.ackermann = ackermann(d.model, d.requested_poles);
  return d;
}

bool MpcCheck::exact() const { return gain_residual <= kExactGainTolerance * ackermann_scale; }

MpcCheck check_mpc(const Design& d, int prediction_horizon, int control_horizon,
                   const Eigen::VectorXd& q, const Eigen::VectorXd& r) {
  MpcCheck c;
  c.prediction_horizon = prediction_horizon;
  c.control_horizon = control_horizon;
  c.q = q;
  c.r = r;
  c.gain = mpc_gain(make_prediction(d.model, prediction_horizon, control_horizon), q, r);
  c.closed_loop_poles = closed_loop_poles(d.model, c.gain.Kx);
  c.gain_residual = (c.gain.Kx - d.ackermann.K).lpNorm<Eigen::Infinity>();
  c.ackermann_scale = std::max(1.0, d.ackermann.K.lpNorm<Eigen::Infinity>());
  c.pole_distance = max_pole_distance(d.requested_poles, c.closed_loop_poles);
  return c;
}

}  // namespace mpctune
