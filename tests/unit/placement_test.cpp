// gain_with_dominant_pair: the loops diagonal weights realize at N_c = 1 with a given dominant
// pair and the other poles in a bounded disc (docs/theory.md §9). Properties checked on the
// result, and one comparison with a search of Ackermann gains written here.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "mpctune/core/ackermann.hpp"
#include "mpctune/core/closed_loop_rule.hpp"
#include "mpctune/core/mpc.hpp"
#include "mpctune/core/units.hpp"
#include "mpctune/tuner/tuner.hpp"

namespace mpctune {
namespace {

struct Case {
  const char* name;
  ContinuousPlant plant;
};

ContinuousPlant plant_of(const Eigen::MatrixXd& A, const Eigen::VectorXd& B, const Eigen::RowVectorXd& C) {
  ContinuousPlant p;
  p.A = A;
  p.B = B;
  p.C = C;
  p.E = B;
  return p;
}

/// The paper's shaft behind a 5 ms torque lag (order 2), the two-inertia drive (order 3), and
/// that drive behind the same lag (order 4: three poles beyond the pair).
std::vector<Case> cases() {
  Eigen::MatrixXd lag(2, 2), two(3, 3), four(4, 4);
  lag << -0.057291666666666664, 52.083333333333336, 0.0, -200.0;
  two << -2.6041666666666665, 2.6041666666666665, -2604.1666666666665, 1.0, -1.022, 1000.0, 1.0, -1.0, 0.0;
  four.setZero();
  four.topLeftCorner(3, 3) = two;
  four(0, 3) = 52.083333333333336;
  four(3, 3) = -200.0;
  Eigen::VectorXd b2(2), b3(3), b4(4);
  b2 << 0.0, 200.0;
  b3 << 52.083333333333336, 0.0, 0.0;
  b4 << 0.0, 0.0, 0.0, 200.0;
  Eigen::RowVectorXd c2(2), c3(3), c4(4);
  c2 << 1.0, 0.0;
  c3 << 1.0, 0.0, 0.0;
  c4 << 1.0, 0.0, 0.0, 0.0;
  return {{"torque_lag", plant_of(lag, b2, c2)},
          {"two_inertia", plant_of(two, b3, c3)},
          {"two_inertia_lag", plant_of(four, b4, c4)}};
}

constexpr double kT = 0.01, kLeast = 1e-3;

/// The other poles of K's loop, once the two nearest the pair are taken out (each within
/// 1e-6 max(1, |p|), or the test fails).
Poles others_of(const IncrementalModel& m, const Eigen::RowVectorXd& K, const std::array<Pole, 2>& pair) {
  Eigen::EigenSolver<Eigen::MatrixXd> eig(m.At - m.Bt * K);
  Poles poles(eig.eigenvalues().data(), eig.eigenvalues().data() + m.size());
  for (const Pole& want : pair) {
    auto near = poles.begin();
    for (auto it = poles.begin(); it != poles.end(); ++it) {
      if (std::abs(*it - want) < std::abs(*near - want)) near = it;
    }
    EXPECT_LE(std::abs(*near - want), 1e-6 * std::max(1.0, std::abs(want)));
    poles.erase(near);
  }
  return poles;
}

TEST(Placement, ThePairIsPlacedTheRestBoundedAndTheWeightsRealizeIt) {
  for (const Case& c : cases()) {
    const IncrementalModel m = make_incremental(discretize(c.plant, kT));
    int placed = 0, tried = 0;
    for (const double zeta : {0.3, 0.4, 0.5, 0.7, 1.0, 1.5}) {
      for (const double omega_n : {8.0, 15.0, 25.0, 40.0, 60.0}) {
        for (const int np : {5, 20, 60}) {
          const auto pair = pair_at(zeta, omega_n, kT);
          const double radius = std::pow(std::abs(pair[0]), 3.0);
          ++tried;
          const auto loop = gain_with_dominant_pair(m, pair, radius, kLeast, np);
          if (!loop) continue;
          const std::optional<Eigen::RowVectorXd> K = loop->K;
          EXPECT_EQ(loop->others.size(), static_cast<std::size_t>(m.size() - 2));
          ++placed;
          const std::string what = std::string(c.name) + " zeta " + std::to_string(zeta) + " omega_n " +
                                   std::to_string(omega_n) + " Np " + std::to_string(np);
          for (const Pole& z : others_of(m, *K, pair)) {
            // In the disc on [least, radius]: no tolerance, the placement keeps a share of it.
            EXPECT_LE(std::abs(z - (radius + kLeast) / 2), (radius - kLeast) / 2) << what;
          }
          EXPECT_TRUE(realizes_gain(m, *K, np)) << what;
          // The tuner's own centre for this gain exists: the gain is inside what weights reach.
          Design d;
          d.model = m;
          d.ackermann.K = *K;
          d.requested_poles = closed_loop_poles(m, *K);
          TunerOptions o;
          o.search_horizon = false;
          const TunerResult t = tune_weights(d, np, 1, o);
          EXPECT_EQ(t.status, TunerStatus::kExact) << what << ": " << t.message;
          EXPECT_TRUE(t.centred) << what << ": " << t.message;
          // What the weights place at Np they place at longer horizons.
          for (const int longer : {np + 1, 2 * np, 3 * np}) {
            EXPECT_TRUE(gain_with_dominant_pair(m, pair, radius, kLeast, longer)) << what << ", at Np = " << longer;
          }
        }
      }
    }
    EXPECT_GT(placed, 0) << c.name << ": none of " << tried;
    EXPECT_LT(placed, tried) << c.name << ": a test that places everything shows no bound";
  }
}

// One extra pole (order 2): the loops with the pair and the third pole z3 are one line of gains,
// K(z3) by Ackermann. A scan of z3 over the interval, each gain asked of the simplex alone
// (realizes_gain): wherever the scan realizes some z3, the placement places one; the placement's
// third pole is realized too; and its first move Ky is within 1e-3 of the least Ky the scan
// realizes, or below it.
TEST(Placement, OneExtraPoleAgreesWithAScanOfAckermannGains) {
  const Case c = cases().front();
  const IncrementalModel m = make_incremental(discretize(c.plant, kT));
  const PolePlacer placer(m);
  int agreed_placed = 0, agreed_not = 0;
  for (const double zeta : {0.4, 0.7, 1.0, 1.6}) {
    for (const double omega_n : {5.0, 10.0, 20.0, 40.0, 80.0}) {
      for (const int np : {2, 3, 6, 12}) {
        const auto pair = pair_at(zeta, omega_n, kT);
        const double radius = std::pow(std::abs(pair[0]), 3.0);
        bool some = false;
        double least_ky = HUGE_VAL;
        for (int k = 1; k < 400; ++k) {
          const double z3 = kLeast + (radius - kLeast) * k / 400.0;
          const Eigen::RowVectorXd G = placer.gain({pair[0], pair[1], Pole(z3, 0.0)});
          if (realizes_gain(m, G, np)) {
            some = true;
            least_ky = std::min(least_ky, G(G.size() - 1));
          }
        }
        const auto loop = gain_with_dominant_pair(m, pair, radius, kLeast, np);
        const std::optional<Eigen::RowVectorXd> K = loop ? std::optional<Eigen::RowVectorXd>(loop->K) : std::nullopt;
        const std::string what =
            "zeta " + std::to_string(zeta) + " omega_n " + std::to_string(omega_n) + " Np " + std::to_string(np);
        if (some) {
          EXPECT_TRUE(K) << what << ": the scan realizes a third pole, the placement none";
        }
        if (K) {
          const Poles rest = others_of(m, *K, pair);
          ASSERT_EQ(rest.size(), 1u);
          EXPECT_EQ(rest[0].imag(), 0.0) << what;
          EXPECT_TRUE(realizes_gain(m, placer.gain({pair[0], pair[1], rest[0]}), np)) << what;
          if (some) {
            EXPECT_LE((*K)(K->size() - 1), least_ky * (1.0 + 1e-3)) << what;
          }
        }
        (K ? agreed_placed : agreed_not) += (static_cast<bool>(K) == some) ? 1 : 0;
      }
    }
  }
  EXPECT_GT(agreed_placed, 0);
  EXPECT_GT(agreed_not, 0);
}

TEST(Placement, AModelWithNoPoleBeyondThePairHasNothingToPlace) {
  const IncrementalModel m = make_incremental(discretize(make_shaft(0.0192, 0.0011), kT));
  EXPECT_FALSE(gain_with_dominant_pair(m, pair_at(0.7, 15.0, kT), 0.5, kLeast, 10));
}

}  // namespace
}  // namespace mpctune
