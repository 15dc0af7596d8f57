// The stability margins of the nominal loop (core/margins.hpp) against GNU Octave's margin on the
// same loop, and against what a margin means: at the gain margin's factor a closed-loop pole of
// At - Bt k Kx lies on the unit circle. Source of the reference: tests/reference/
// generate_margin_reference.m, which writes tests/reference/margin_reference.inc.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mpctune/core/margins.hpp"

namespace mpctune {
namespace {

struct MarginCase {
  std::string name;
  int n;
  std::vector<double> A, B, C;
  double T;
  std::vector<double> Kx;
  double gain_margin_db, phase_crossover_rad_s, phase_margin_deg, gain_crossover_rad_s, delay_margin_s;
};

const double kNone = std::nan("");  // the reference's "no crossing"
#include "reference/margin_reference.inc"

IncrementalModel model_of(const MarginCase& c) {
  ContinuousPlant p;
  p.A = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(c.A.data(), c.n, c.n);
  p.B = Eigen::Map<const Eigen::VectorXd>(c.B.data(), c.n);
  p.E = p.B;
  p.C = Eigen::Map<const Eigen::RowVectorXd>(c.C.data(), c.n);
  return make_incremental(discretize(p, c.T));
}

Eigen::RowVectorXd gain_of(const MarginCase& c) {
  return Eigen::Map<const Eigen::RowVectorXd>(c.Kx.data(), static_cast<Eigen::Index>(c.Kx.size()));
}

/// Octave's margin finds each crossing as a root of a polynomial of degree 2(n + 1) built from
/// the loop's transfer function (ss2tf, then conv) near the unit circle, a root finder whose
/// error grows with the coefficients' conditioning; mpctune bisects to the last bit of w. On
/// these loops the two agree to 6e-11 relative at worst (the fourth-order loop's gain
/// crossover; the shaft's crossovers to 1e-12, the gain margins at the Nyquist frequency to
/// 1e-15). 1e-9 leaves room for that conditioning without hiding a wrong crossing (the next
/// grid point is 0.3 % away in w).
constexpr double kRelative = 1e-9;

void expect_near_relative(const std::optional<double>& got, double want, const char* what, const std::string& name) {
  if (std::isnan(want)) {
    EXPECT_FALSE(got.has_value()) << name << ": " << what;
    return;
  }
  ASSERT_TRUE(got.has_value()) << name << ": " << what;
  EXPECT_NEAR(*got, want, kRelative * std::abs(want)) << name << ": " << what;
}

class MarginReference : public ::testing::TestWithParam<MarginCase> {};

TEST_P(MarginReference, MarginsEqualOctavesMargin) {
  const MarginCase& c = GetParam();
  const StabilityMargins m = stability_margins(model_of(c), gain_of(c), c.T);
  expect_near_relative(m.gain_margin_db, c.gain_margin_db, "gain margin", c.name);
  expect_near_relative(m.phase_crossover_rad_s, c.phase_crossover_rad_s, "phase crossover", c.name);
  expect_near_relative(m.phase_margin_deg, c.phase_margin_deg, "phase margin", c.name);
  expect_near_relative(m.gain_crossover_rad_s, c.gain_crossover_rad_s, "gain crossover", c.name);
  expect_near_relative(m.delay_margin_s, c.delay_margin_s, "delay margin", c.name);
}

// What the numbers mean, without Octave: at the phase crossover L is real and negative and
// 1 / |L| is the gain margin's factor, and scaling Kx by that factor puts a closed-loop pole on
// the unit circle, at the crossover's angle; at the gain crossover |L| = 1.
TEST_P(MarginReference, TheMarginsPutAClosedLoopPoleOnTheUnitCircle) {
  const MarginCase& c = GetParam();
  const IncrementalModel model = model_of(c);
  const StabilityMargins m = stability_margins(model, gain_of(c), c.T);
  ASSERT_TRUE(m.gain_margin_db && m.phase_crossover_rad_s && m.gain_crossover_rad_s);
  const std::complex<double> at_phase = loop_transfer(model, gain_of(c), c.T, *m.phase_crossover_rad_s);
  EXPECT_LT(at_phase.real(), 0.0);
  EXPECT_LE(std::abs(at_phase.imag()), 1e-9 * std::abs(at_phase));
  EXPECT_NEAR(std::abs(loop_transfer(model, gain_of(c), c.T, *m.gain_crossover_rad_s)), 1.0, 1e-12);
  const double factor = std::pow(10.0, *m.gain_margin_db / 20.0);
  const Eigen::VectorXcd poles = (model.At - model.Bt * (factor * gain_of(c))).eigenvalues();
  double closest = HUGE_VAL;  // of the poles' distances from the crossover's point on the circle
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    closest = std::min(closest, std::abs(poles(i) - std::polar(1.0, *m.phase_crossover_rad_s * c.T)));
  }
  EXPECT_LT(closest, 1e-6) << c.name;
  // The delay margin is the phase margin spent at a crossover frequency, the smallest over the
  // crossovers, so at most that of the phase margin's own crossover (the two-inertia loop has a
  // second crossover at its torsional mode, where a smaller delay suffices).
  EXPECT_LE(*m.delay_margin_s,
            *m.phase_margin_deg * 3.14159265358979323846 / 180.0 / *m.gain_crossover_rad_s * (1 + 1e-15));
}

INSTANTIATE_TEST_SUITE_P(Octave, MarginReference, ::testing::ValuesIn(kMarginCases),
                         [](const ::testing::TestParamInfo<MarginCase>& p) { return p.param.name; });

// A loop whose |L| stays below 1 on (0, pi/T] has no gain crossover: no phase or delay margin.
TEST(Margins, NoCrossingIsNoMargin) {
  IncrementalModel m;
  m.At = Eigen::MatrixXd::Constant(1, 1, 0.5);  // L(z) = 0.1 / (z - 0.5): |L| <= 0.2
  m.Bt = Eigen::VectorXd::Constant(1, 1.0);
  m.Ct = Eigen::RowVectorXd::Constant(1, 1.0);
  const StabilityMargins s = stability_margins(m, Eigen::RowVectorXd::Constant(1, 0.1), 0.01);
  EXPECT_FALSE(s.phase_margin_deg.has_value());
  EXPECT_FALSE(s.delay_margin_s.has_value());
  ASSERT_TRUE(s.gain_margin_db.has_value());  // L(-1) = -0.1/1.5: the gain may grow 15 times
  EXPECT_NEAR(*s.gain_margin_db, 20.0 * std::log10(15.0), 1e-12);
}

}  // namespace
}  // namespace mpctune
