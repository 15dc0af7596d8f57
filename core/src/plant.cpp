#include "mpctune/core/plant.hpp"

#include <cmath>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "mpctune/core/error.hpp"

namespace mpctune {
namespace {

void require_finite(const Eigen::MatrixXd& m, const std::string& field) {
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (!std::isfinite(m(i, j))) {
        throw_invalid(field, format_number(m(i, j)), "finite numbers");
      }
    }
  }
}

}  // namespace

ContinuousPlant make_shaft(double inertia_kgm2, double damping_Nms) {
  if (!std::isfinite(inertia_kgm2) || inertia_kgm2 <= 0.0) {
    throw_invalid("plant.inertia", format_number(inertia_kgm2), "a finite inertia > 0 [kg m^2]");
  }
  if (!std::isfinite(damping_Nms) || damping_Nms < 0.0) {
    throw_invalid("plant.damping", format_number(damping_Nms), "a finite damping >= 0 [N m s/rad]");
  }
  if (!std::isfinite(1.0 / inertia_kgm2)) {
    throw_invalid("plant.inertia", format_number(inertia_kgm2), "an inertia whose inverse 1/J is finite");
  }
  if (!std::isfinite(damping_Nms / inertia_kgm2)) {
    throw_invalid("plant.damping", format_number(damping_Nms), "a damping whose ratio b/J to the inertia is finite");
  }
  ContinuousPlant plant;
  plant.A = Eigen::MatrixXd::Constant(1, 1, -damping_Nms / inertia_kgm2);
  plant.B = Eigen::VectorXd::Constant(1, 1.0 / inertia_kgm2);
  plant.E = plant.B;
  plant.C = Eigen::RowVectorXd::Ones(1);
  return plant;
}

void validate(const ContinuousPlant& plant) {
  const Eigen::Index n = plant.A.rows();
  if (n < 1 || n > kMaxPlantOrder || plant.A.cols() != n) {
    throw_invalid("plant.A", std::to_string(plant.A.rows()) + "x" + std::to_string(plant.A.cols()),
                  "a square matrix of order 1 to " + std::to_string(kMaxPlantOrder));
  }
  const std::string order = "length " + std::to_string(n) + " (the order of A)";
  if (plant.B.size() != n) throw_invalid("plant.B", "length " + std::to_string(plant.B.size()), order);
  if (plant.E.size() != n) throw_invalid("plant.E", "length " + std::to_string(plant.E.size()), order);
  if (plant.C.size() != n) throw_invalid("plant.C", "length " + std::to_string(plant.C.size()), order);
  require_finite(plant.A, "plant.A");
  require_finite(plant.B, "plant.B");
  require_finite(plant.E, "plant.E");
  require_finite(plant.C, "plant.C");
}

DiscretePlant discretize(const ContinuousPlant& plant, double sample_time_s) {
  validate(plant);
  if (!std::isfinite(sample_time_s) || sample_time_s <= 0.0) {
    throw_invalid("plant.sample_time_s", format_number(sample_time_s), "a finite time > 0 [s]");
  }
  const Eigen::Index n = plant.A.rows();
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(n + 2, n + 2);
  block.topLeftCorner(n, n) = plant.A;
  block.col(n).head(n) = plant.B;
  block.col(n + 1).head(n) = plant.E;
  const Eigen::MatrixXd phi = (block * sample_time_s).exp();
  require_finite(phi, "plant (the matrix exponential of A T)");
  DiscretePlant d;
  d.Ad = phi.topLeftCorner(n, n);
  d.Bd = phi.col(n).head(n);
  d.Ed = phi.col(n + 1).head(n);
  d.Cd = plant.C;
  d.sample_time_s = sample_time_s;
  return d;
}

IncrementalModel make_incremental(const DiscretePlant& plant) {
  const Eigen::Index n = plant.Ad.rows();
  IncrementalModel m;
  m.At = Eigen::MatrixXd::Zero(n + 1, n + 1);
  m.At.topLeftCorner(n, n) = plant.Ad;
  m.At.block(n, 0, 1, n) = plant.Cd * plant.Ad;
  m.At(n, n) = 1.0;
  m.Bt.resize(n + 1);
  m.Bt.head(n) = plant.Bd;
  m.Bt(n) = plant.Cd.dot(plant.Bd);
  m.Ct = Eigen::RowVectorXd::Zero(n + 1);
  m.Ct(n) = 1.0;
  return m;
}

}  // namespace mpctune
