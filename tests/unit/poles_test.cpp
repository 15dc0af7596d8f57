#include "mpctune/core/poles.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mpctune/core/error.hpp"
#include "mpctune/core/units.hpp"
#include "test_util.hpp"

namespace mpctune {
namespace {

double overshoot_of(double zeta) { return std::exp(-kPi * zeta / std::sqrt(1.0 - zeta * zeta)); }

TransientSpec spec(double overshoot, double ts, double band, SettlingRule rule) {
  TransientSpec s;
  s.overshoot = overshoot;
  s.settling_time_s = ts;
  s.settling_band = band;
  s.rule = rule;
  return s;
}

// zeta inverts the overshoot formula of the second-order step response (eq. 14).
TEST(SecondOrder, ZetaReproducesOvershoot) {
  for (const double d : {1e-6, 0.01, 0.05, 0.15, 0.3, 0.6, 0.95}) {
    const SecondOrder so = second_order_from_spec(spec(d, 0.4, 0.02, SettlingRule::kEnvelope));
    EXPECT_NEAR(overshoot_of(so.zeta), d, 1e-12 * std::max(1.0, d)) << d;
    EXPECT_NEAR(so.omega_n * so.zeta, so.sigma, 1e-12 * so.sigma);
    EXPECT_NEAR(so.omega_d, so.omega_n * std::sqrt(1 - so.zeta * so.zeta), 1e-12 * so.omega_n);
  }
}

// Each rule by what it promises, not by its formula: the decay envelope at t_s.
TEST(SecondOrder, RulesMeetTheirEnvelopeAtTheSettlingTime) {
  for (const double d : {0.02, 0.15, 0.4}) {
    for (const double band : {0.01, 0.02, 0.026}) {
      const double ts = 0.4;
      const SecondOrder env = second_order_from_spec(spec(d, ts, band, SettlingRule::kEnvelope));
      EXPECT_NEAR(std::exp(-env.sigma * ts), band, 1e-14);
      const SecondOrder damped = second_order_from_spec(spec(d, ts, band, SettlingRule::kDampedEnvelope));
      // The step response's envelope is exp(-sigma t) / sqrt(1 - zeta^2).
      EXPECT_NEAR(std::exp(-damped.sigma * ts) / std::sqrt(1 - damped.zeta * damped.zeta), band, 1e-14);
      const SecondOrder classic = second_order_from_spec(spec(d, ts, band, SettlingRule::kClassic));
      EXPECT_DOUBLE_EQ(classic.sigma * ts, 4.0);
      EXPECT_DOUBLE_EQ(env.zeta, classic.zeta);
    }
  }
}

TEST(SecondOrder, ZeroOvershootIsCriticallyDamped) {
  const SecondOrder so = second_order_from_spec(spec(0.0, 0.5, 0.02, SettlingRule::kEnvelope));
  EXPECT_EQ(so.zeta, 1.0);
  EXPECT_EQ(so.omega_d, 0.0);
  EXPECT_DOUBLE_EQ(so.omega_n, so.sigma);
  const auto z = dominant_poles(so, 0.01);
  EXPECT_EQ(z[0], z[1]);
  EXPECT_EQ(z[0].imag(), 0.0);
  EXPECT_NEAR(z[0].real(), std::exp(-so.sigma * 0.01), 1e-15);
}

TEST(SecondOrder, InvalidSpecsNameTheField) {
  auto expect_error = [](const TransientSpec& s, const std::string& fragment) {
    try {
      second_order_from_spec(s);
      ADD_FAILURE() << "accepted; expected an error naming " << fragment;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error(spec(1.0, 0.4, 0.02, SettlingRule::kEnvelope), "spec.overshoot: got 1");
  expect_error(spec(-0.1, 0.4, 0.02, SettlingRule::kEnvelope), "spec.overshoot: got -0.1");
  expect_error(spec(0.1, 0.0, 0.02, SettlingRule::kEnvelope), "spec.settling_time_s: got 0");
  expect_error(spec(0.1, 0.4, 1.0, SettlingRule::kEnvelope), "spec.settling_band: got 1");
  expect_error(spec(0.0, 0.4, 0.02, SettlingRule::kDampedEnvelope), "spec.settling_rule");
}

TEST(DominantPoles, ModulusAndAngle) {
  const SecondOrder so = second_order_from_spec(spec(0.15, 0.4, 0.02, SettlingRule::kEnvelope));
  const double T = 0.01;
  const auto z = dominant_poles(so, T);
  EXPECT_NEAR(std::abs(z[0]), std::exp(-so.sigma * T), 1e-15);
  EXPECT_NEAR(std::arg(z[0]), so.omega_d * T, 1e-15);
  EXPECT_GT(z[0].imag(), 0.0);
  EXPECT_EQ(z[1], std::conj(z[0]));
}

TEST(Band, FromRpm) {
  EXPECT_DOUBLE_EQ(settling_band_from_rpm(50.0, -2000.0), 0.025);
  EXPECT_THROW(settling_band_from_rpm(2500.0, -2000.0), Error);
  EXPECT_THROW(settling_band_from_rpm(0.0, -2000.0), Error);
  EXPECT_THROW(settling_band_from_rpm(50.0, 0.0), Error);
}

TEST(Polynomial, FromPoles) {
  // (z - 0.5)(z^2 - 2 a z + a^2 + b^2) with a = 0.8, b = 0.1
  const Poles p{{0.8, 0.1}, {0.8, -0.1}, {0.5, 0.0}};
  const Eigen::VectorXd c = characteristic_polynomial(p);
  const Eigen::Vector4d expected(1.0, -1.6 - 0.5, 0.65 + 0.8, -0.5 * 0.65);
  EXPECT_MATRIX_NEAR(c, expected, 1e-15);
}

TEST(ValidatePoles, RejectsUnstableAndUnpaired) {
  EXPECT_NO_THROW(validate_poles({{0.9, 0.1}, {0.9, -0.1}, {-0.5, 0.0}}, "p"));
  EXPECT_THROW(validate_poles({{1.0, 0.0}}, "p"), Error);
  EXPECT_THROW(validate_poles({{0.9, 0.5}, {0.9, -0.5}}, "p"), Error);
  EXPECT_THROW(validate_poles({{0.5, 0.1}, {0.5, 0.1}}, "p"), Error);
  try {
    validate_poles({{0.5, 0.0}, {0.2, 0.3}}, "spec.poles");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("spec.poles[1]"), std::string::npos) << e.what();
  }
}

// Policy "plant": the dominant pair replaces the integrator and the slowest plant pole;
// the faster plant poles stay where they are.
TEST(DesiredPoles, PlantPolicyKeepsFasterPlantPoles) {
  DiscretePlant d;
  d.Ad = Eigen::Vector3d(0.99, 0.2, 0.5).asDiagonal();
  d.Bd = Eigen::Vector3d::Ones();
  d.Ed = d.Bd;
  d.Cd = Eigen::RowVector3d::Ones();
  d.sample_time_s = 0.01;
  const std::array<Pole, 2> dom{Pole(0.9, 0.1), Pole(0.9, -0.1)};
  const Poles p = desired_poles(d, dom, std::nullopt);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0], dom[0]);
  EXPECT_EQ(p[1], dom[1]);
  EXPECT_DOUBLE_EQ(p[2].real(), 0.5);
  EXPECT_DOUBLE_EQ(p[3].real(), 0.2);
  const Poles explicit_extra = desired_poles(d, dom, Poles{{0.3, 0.0}, {0.1, 0.0}});
  EXPECT_EQ(explicit_extra[2], Pole(0.3, 0.0));
  EXPECT_THROW(desired_poles(d, dom, Poles{{0.3, 0.0}}), Error);
}

TEST(DesiredPoles, ComplexSlowestPoleNeedsExplicitExtraPoles) {
  DiscretePlant d;
  d.Ad.resize(2, 2);
  d.Ad << 0.9, 0.3, -0.3, 0.9;  // poles 0.9 +- 0.3i
  d.Bd = Eigen::Vector2d(0.0, 1.0);
  d.Ed = d.Bd;
  d.Cd = Eigen::RowVector2d(1.0, 0.0);
  const std::array<Pole, 2> dom{Pole(0.8, 0.1), Pole(0.8, -0.1)};
  try {
    desired_poles(d, dom, std::nullopt);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("spec.extra_poles"), std::string::npos) << e.what();
  }
  EXPECT_EQ(desired_poles(d, dom, Poles{{0.4, 0.0}}).size(), 3u);
}

TEST(PoleDistance, PairsGreedily) {
  EXPECT_DOUBLE_EQ(max_pole_distance({{0.5, 0.0}, {0.1, 0.0}}, {{0.1, 0.0}, {0.5, 0.001}}), 0.001);
}

namespace mpctune {
namespace {

// A plant with a repeated real eigenvalue: the eigen-solver splits it by about sqrt(eps) into
// a "complex" pair; the plant policy must still read it as real.
TEST(DesiredPoles, RepeatedRealPlantPoleIsReal) {
  ContinuousPlant p;
  p.A.resize(2, 2);
  p.A << -3.0, 2.0, -2.0, -7.0;  // (s + 5)^2
  p.B = Eigen::Vector2d(0.0, 1.0);
  p.E = p.B;
  p.C = Eigen::RowVector2d(1.0, 0.0);
  const DiscretePlant d = discretize(p, 0.01);
  const std::array<Pole, 2> dom{Pole(0.9, 0.1), Pole(0.9, -0.1)};
  const Poles poles = desired_poles(d, dom, std::nullopt);
  ASSERT_EQ(poles.size(), 3u);
  EXPECT_EQ(poles[2].imag(), 0.0);
  EXPECT_NEAR(poles[2].real(), std::exp(-5.0 * 0.01), 1e-6);
}

}  // namespace
}  // namespace mpctune

// A spec faster than the sampling is refused as infeasible with the reason, never turned into
// poles at the origin or in the left half of the z-plane; just inside both limits it gives
// poles in the right half-plane.
TEST(DominantPoles, SpecsFasterThanTheSamplingAreRefused) {
  auto refusal = [](double overshoot, double ts, double T) -> std::string {
    try {
      dominant_poles(second_order_from_spec(spec(overshoot, ts, 0.02, SettlingRule::kEnvelope)), T);
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInfeasible) << e.what();
      EXPECT_EQ(e.field(), "spec.settling_time_s") << e.what();
      return e.what();
    }
    return "";
  };
  // 0.001 s at T = 0.01 s: the formula's poles would be exp(-3912) = 0 (the origin).
  const std::string origin = refusal(0.0, 0.001, 0.01);
  EXPECT_NE(origin.find("a settling time of 0.001 s is 0.1 samples"), std::string::npos) << origin;
  // omega_d T between pi/2 and pi: the left half-plane.
  for (double ts : {0.03, 0.025}) {
    const SecondOrder so = second_order_from_spec(spec(0.15, ts, 0.02, SettlingRule::kEnvelope));
    ASSERT_GE(so.omega_d * 0.01, kPi / 2) << ts;
    ASSERT_LT(so.omega_d * 0.01, kPi) << ts;
    const std::string left = refusal(0.15, ts, 0.01);
    EXPECT_NE(left.find("at least pi/2"), std::string::npos) << left;
  }
  // Just inside: one sample of settling time at zero overshoot, and omega_d T just below pi/2.
  const auto real = dominant_poles(second_order_from_spec(spec(0.0, 0.01, 0.02, SettlingRule::kEnvelope)), 0.01);
  EXPECT_GT(real[0].real(), 0.0);
  const SecondOrder inside = second_order_from_spec(spec(0.15, 0.05, 0.02, SettlingRule::kEnvelope));
  ASSERT_LT(inside.omega_d * 0.01, kPi / 2);
  const auto z = dominant_poles(inside, 0.01);
  EXPECT_GT(z[0].real(), 0.0);
}

}  // namespace
}  // namespace mpctune
