#include "mpctune/core/mpc.hpp"

#include <cmath>
#include <string>

#include "mpctune/core/error.hpp"

namespace mpctune {
namespace {

void check_weights(const Eigen::VectorXd& w, Eigen::Index size, bool allow_zero, const std::string& field,
                   const std::string& horizon) {
  if (w.size() != size) {
    throw_invalid(field, std::to_string(w.size()) + " entries", std::to_string(size) + " entries (" + horizon + ")");
  }
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    const bool ok = std::isfinite(w(i)) && (allow_zero ? w(i) >= 0.0 : w(i) > 0.0);
    if (!ok) {
      throw_invalid(field + "[" + std::to_string(i) + "]", format_number(w(i)),
                    allow_zero ? "a finite weight >= 0" : "a finite weight > 0");
    }
  }
}

}  // namespace

Prediction make_prediction(const IncrementalModel& model, int prediction_horizon, int control_horizon) {
  if (prediction_horizon < 1 || prediction_horizon > kMaxPredictionHorizon) {
    throw_invalid("mpc.prediction_horizon", std::to_string(prediction_horizon),
                  "an integer in [1, " + std::to_string(kMaxPredictionHorizon) + "]");
  }
  if (control_horizon < 1 || control_horizon > prediction_horizon) {
    throw_invalid("mpc.control_horizon", std::to_string(control_horizon),
                  "an integer in [1, " + std::to_string(prediction_horizon) + "] (at most the prediction horizon)");
  }
  const Eigen::Index np = prediction_horizon;
  const Eigen::Index nc = control_horizon;
  Prediction p;
  p.Sx.resize(np, model.size());
  p.Su = Eigen::MatrixXd::Zero(np, nc);
  // markov(k) = Ct At^k Bt; row(i) = Ct At^i.
  Eigen::VectorXd markov(np);
  Eigen::RowVectorXd row = model.Ct;
  for (Eigen::Index i = 0; i < np; ++i) {
    markov(i) = row.dot(model.Bt);
    row = row * model.At;
    p.Sx.row(i) = row;
  }
  for (Eigen::Index i = 0; i < np; ++i) {
    for (Eigen::Index j = 0; j <= i && j < nc; ++j) p.Su(i, j) = markov(i - j);
  }
  return p;
}

MpcGain mpc_gain(const Prediction& prediction, const Eigen::VectorXd& q, const Eigen::VectorXd& r) {
  const Eigen::Index np = prediction.Sx.rows();
  const Eigen::Index nc = prediction.Su.cols();
  check_weights(q, np, /*allow_zero=*/true, "weights.Q", "the prediction horizon");
  check_weights(r, nc, /*allow_zero=*/false, "weights.R", "the control horizon");
  const Eigen::MatrixXd SuTQ = prediction.Su.transpose() * q.asDiagonal();
  Eigen::MatrixXd H = SuTQ * prediction.Su;
  H.diagonal() += r;
  // H is symmetric positive definite because R > 0.
  const Eigen::LLT<Eigen::MatrixXd> llt(H);
  const Eigen::MatrixXd first = llt.solve(Eigen::MatrixXd::Identity(nc, nc).col(0)).transpose();
  MpcGain g;
  g.Kx = first * SuTQ * prediction.Sx;
  g.Ky = (first * SuTQ * Eigen::VectorXd::Ones(np))(0);
  if (llt.info() != Eigen::Success || !g.Kx.allFinite() || !std::isfinite(g.Ky)) {
    throw_invalid("weights",
                  "Q and R whose gain is not finite (H = Su^T Q Su + R is not "
                  "numerically positive definite)",
                  "weights within a few orders of magnitude of each other");
  }
  return g;
}

Poles closed_loop_poles(const IncrementalModel& model, const Eigen::RowVectorXd& Kx) {
  return eigenvalues(model.At - model.Bt * Kx);
}

}  // namespace mpctune
