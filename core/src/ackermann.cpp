#include "mpctune/core/ackermann.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"

namespace mpctune {

PolePlacer::PolePlacer(const IncrementalModel& model) : At_(model.At) {
  const Eigen::Index m = model.At.rows();
  Eigen::MatrixXd ctrb(m, m);
  ctrb.col(0) = model.Bt;
  for (Eigen::Index k = 1; k < m; ++k) ctrb.col(k) = model.At * ctrb.col(k - 1);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(ctrb);
  const Eigen::VectorXd& sv = svd.singularValues();
  const double smax = sv(0);
  const double smin = sv(m - 1);
  condition_ = smin > 0.0 ? smax / smin : HUGE_VAL;
  if (!(smax > 0.0) || !(smin > kControllabilityRankTolerance * smax)) {
    throw_infeasible("",
                     "the incremental model is not controllable: its controllability matrix "
                     "has condition number " +
                         readable(condition_) + " (rank test: sigma_min <= " + readable(kControllabilityRankTolerance) +
                         " sigma_max), so no gain can place its poles");
  }
  // e_m^T C^-1 as the solution v of C^T v = e_m.
  row_ = ctrb.transpose().fullPivLu().solve(Eigen::VectorXd::Unit(m, m - 1)).transpose();
}

Eigen::RowVectorXd PolePlacer::gain(const Poles& poles) const {
  // phi(At) by Horner's rule on the real monic polynomial of the requested poles.
  const Eigen::Index m = At_.rows();
  const Eigen::VectorXd c = characteristic_polynomial(poles);
  Eigen::MatrixXd phi = Eigen::MatrixXd::Identity(m, m);
  for (Eigen::Index k = 1; k < c.size(); ++k) {
    phi = phi * At_ + c(k) * Eigen::MatrixXd::Identity(m, m);
  }
  return row_ * phi;
}

AckermannResult ackermann(const IncrementalModel& model, const Poles& poles,
                          const std::optional<Eigen::RowVectorXd>& known) {
  const Eigen::Index m = model.At.rows();
  if (static_cast<Eigen::Index>(poles.size()) != m) {
    throw_invalid("spec.poles", std::to_string(poles.size()) + (poles.size() == 1 ? " pole" : " poles"),
                  std::to_string(m) + " poles (plant order + 1, the size of the incremental model)");
  }
  validate_poles(poles, "spec.poles");
  const PolePlacer placer(model);
  AckermannResult r;
  r.controllability_condition = placer.controllability_condition();
  r.K = known ? *known : placer.gain(poles);
  r.Ky = r.K(m - 1);

  r.closed_loop_poles = eigenvalues(model.At - model.Bt * r.K);
  r.placement_error = max_pole_distance(poles, r.closed_loop_poles);
  double scale = 1.0;
  for (const Pole& p : poles) scale = std::max(scale, std::abs(p));
  if (!(r.placement_error <= kPlacementTolerance * scale)) {
    throw_infeasible("", "Ackermann's gain misses the requested poles by " + readable(r.placement_error) +
                             " (allowed " + readable(kPlacementTolerance * scale) +
                             "); the controllability matrix is too ill-conditioned (condition number " +
                             readable(r.controllability_condition) + ")");
  }
  return r;
}

}  // namespace mpctune
