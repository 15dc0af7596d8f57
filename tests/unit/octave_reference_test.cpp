// Reference values from GNU Octave's control package (c2d, acker) and the MPC formulas of
// eq. 11-12 written out in Octave. Source: tests/reference/generate_octave_reference.m, which
// writes tests/reference/octave_reference.inc (see tests/reference/README.md).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mpctune/core/design.hpp"
#include "test_util.hpp"

namespace mpctune {
namespace {

struct OctaveCase {
  std::string name;
  int n;
  double T;
  std::vector<double> A, B, C, E, poles_re, poles_im, Ad, Bd, Ed, K;
  int Np, Nc;
  std::vector<double> Q, R, Kx;
  double Ky;
  std::vector<double> cl_re, cl_im;
};

#include "reference/octave_reference.inc"

Eigen::MatrixXd matrix(const std::vector<double>& v, int rows, int cols) {
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(v.data(), rows, cols);
}

Eigen::VectorXd vec(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

class OctaveReference : public ::testing::TestWithParam<OctaveCase> {};

TEST_P(OctaveReference, DiscretizationAckermannAndMpcAgreeTo1e12) {
  const OctaveCase& c = GetParam();
  DesignInputs in;
  in.plant.A = matrix(c.A, c.n, c.n);
  in.plant.B = vec(c.B);
  in.plant.C = vec(c.C).transpose();
  in.plant.E = vec(c.E);
  in.sample_time_s = c.T;
  Poles poles;
  for (std::size_t i = 0; i < c.poles_re.size(); ++i) poles.emplace_back(c.poles_re[i], c.poles_im[i]);
  in.spec = poles;
  const Design d = design(in);
  constexpr double kRel = 1e-12;
  EXPECT_MATRIX_NEAR(d.discrete.Ad, matrix(c.Ad, c.n, c.n), kRel);
  EXPECT_MATRIX_NEAR(d.discrete.Bd, vec(c.Bd), kRel);
  EXPECT_MATRIX_NEAR(d.discrete.Ed, vec(c.Ed), kRel);
  EXPECT_MATRIX_NEAR(d.ackermann.K.transpose(), vec(c.K), kRel);

  const MpcCheck m = check_mpc(d, c.Np, c.Nc, vec(c.Q), vec(c.R));
  EXPECT_MATRIX_NEAR(m.gain.Kx.transpose(), vec(c.Kx), kRel);
  EXPECT_NEAR(m.gain.Ky, c.Ky, kRel * std::max(1.0, std::abs(c.Ky)));
  Poles octave_cl;
  for (std::size_t i = 0; i < c.cl_re.size(); ++i) octave_cl.emplace_back(c.cl_re[i], c.cl_im[i]);
  EXPECT_LE(max_pole_distance(octave_cl, m.closed_loop_poles), 1e-10);
}

INSTANTIATE_TEST_SUITE_P(Octave, OctaveReference, ::testing::ValuesIn(kOctaveCases),
                         [](const auto& test_info) { return test_info.param.name; });

}  // namespace
}  // namespace mpctune
