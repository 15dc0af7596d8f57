#include "mpctune/core/design.hpp"

#include <algorithm>
#include <cmath>

#include "mpctune/core/error.hpp"

namespace mpctune {

DesignOutcome design_outcome(const DesignInputs& inputs) {
  DesignOutcome out;
  Design d;
  d.discrete = discretize(inputs.plant, inputs.sample_time_s);
  d.model = make_incremental(d.discrete);
  if (const auto* spec = std::get_if<TransientSpec>(&inputs.spec)) {
    d.second_order = second_order_from_spec(*spec);
    if (spec->rule == SettlingRule::kClosedLoop) {
      if (!inputs.nominal)
        throw_invalid("spec.settling_rule", "closed_loop without a nominal step", "a shift or a step: section");
      ClosedLoopSearch search =
          closed_loop_search(inputs.plant, d.discrete, *spec, inputs.margin, *inputs.nominal,
                             ExtraPoleRule{inputs.extra_poles, inputs.by_weights, inputs.extra_pole_factor,
                                           inputs.placement_horizon, inputs.placement_longest},
                             inputs.realizable, inputs.realizable_choice, inputs.realized_where);
      if (!search.choice) {
        out.refusal = search.refusal;
        out.refused = Error::about(ErrorKind::kInfeasible, search.field, search.message);
        return out;
      }
      d.closed_loop = std::move(search.choice);
      const ClosedLoopCandidate& c = d.closed_loop->chosen;
      SecondOrder& so = *d.second_order;
      so.zeta = c.zeta;
      so.omega_n = c.omega_n;
      so.sigma = c.zeta * c.omega_n;
      so.omega_d = c.omega_n * std::sqrt(std::max(0.0, 1.0 - c.zeta * c.zeta));
      d.requested_poles = c.poles;
    } else {
      d.requested_poles =
          desired_poles(d.discrete, dominant_poles(*d.second_order, inputs.sample_time_s), inputs.extra_poles);
    }
  } else {
    d.requested_poles = std::get<Poles>(inputs.spec);
  }
  std::optional<Eigen::RowVectorXd> placed;  // by the weights: their gain, not recomputed
  if (d.closed_loop && d.closed_loop->placed_by_weights) placed = d.closed_loop->chosen.K;
  d.ackermann = ackermann(d.model, d.requested_poles, placed);
  out.design = std::move(d);
  return out;
}

Design design(const DesignInputs& inputs) {
  DesignOutcome out = design_outcome(inputs);
  if (!out.design) throw *out.refused;
  return std::move(*out.design);
}

bool MpcCheck::exact() const { return gain_residual <= kExactGainTolerance * ackermann_scale; }

MpcCheck check_mpc(const Design& d, int prediction_horizon, int control_horizon, const Eigen::VectorXd& q,
                   const Eigen::VectorXd& r) {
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
