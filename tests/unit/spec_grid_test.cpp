// Specs that hold by construction (settling_rule: closed_loop, the default): over a grid of
// specs on four plants, tune either passes with no tolerance at all (verify tolerances 0), or
// refuses the spec as infeasible, and then a search written here, apart from the rule, finds no
// design that meets it either.
// - Order 1: a grid of dominant pole pairs of its own (complex pairs by radius and angle, and
//   real pairs), each given to tune as spec.poles with the horizon on auto, and judged by the
//   same tune run with no tolerance.
// - Order above 1, where the weights place the other poles: diagonal weights of its own (Q of
//   several profiles and sizes, R = 1, N_c = 1, Np up to 60), their gain, closed loop and nominal
//   step computed here from the model, and a design counted when its step meets the spec and
//   its other poles keep the documented bound (docs/config.md, spec.extra_pole_factor).
// An overshoot of 0 is read as mpctune reads it (docs/theory.md §4, overshoot_holds below), and
// the searches are also asked of the passes, to show that they find designs where there are some.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "mpctune/config/config.hpp"
#include "mpctune/core/closed_loop_rule.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/simulation.hpp"
#include "mpctune/core/units.hpp"
#include "mpctune/study/study.hpp"

namespace mpctune {
namespace {

struct PlantCase {
  const char* name;
  const char* plant;  // the plant: section
  int order;
  double sample_time_s;
};

const PlantCase kPlants[] = {
    {"paper_shaft", "plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}\n", 1, 0.01},
    {"heavy_shaft", "plant: {inertia: 0.1, damping: 0.01, sample_time_s: 0.02}\n", 1, 0.02},
    {"torque_lag",
     "plant:\n  A: [[-0.057291666666666664, 52.083333333333336], [0.0, -200.0]]\n  B: [0.0, 200.0]\n"
     "  C: [1.0, 0.0]\n  E: [52.083333333333336, 0.0]\n  sample_time_s: 0.01\n",
     2, 0.01},
    {"two_inertia",
     "plant:\n  A: [[-2.6041666666666665, 2.6041666666666665, -2604.1666666666665], [1.0, -1.022, 1000.0], [1.0, -1.0, "
     "0.0]]\n"
     "  B: [52.083333333333336, 0.0, 0.0]\n  C: [1.0, 0.0, 0.0]\n  E: [0.0, 20.0, 0.0]\n  sample_time_s: 0.01\n",
     3, 0.01},
};

std::string config_text(const PlantCase& p, const std::string& spec) {
  return std::string("name: grid\n") + p.plant +
         "shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}\n"
         "spec:\n" +
         spec +
         "mpc: {prediction_horizon: auto, control_horizon: 1}\n"
         "verify: {overshoot_tolerance: 0, settling_tolerance_s: 0}\nheader: {scalar: double}\n";
}

Study tune(const std::string& text) {
  return run_study(StudyCommand::kTune, load_config("grid.yaml", text).config, false);
}

std::string number(double v) { return format_number(v); }

/// A pass, checked against the spec itself with no tolerance: the nominal run's overshoot and
/// settling time.
void expect_meets(const Study& s, double overshoot, double settling_s, const std::string& what) {
  ASSERT_TRUE(s.closed_loop) << what;
  const StepMetrics& m = s.closed_loop->scenarios.front().metrics.value();
  EXPECT_LE(m.overshoot, overshoot) << what;
  ASSERT_TRUE(m.settling_time_s) << what;
  EXPECT_LE(*m.settling_time_s, settling_s) << what;
}

/// The signed peak max_k sign(w - y_0) (y_k - w) / |w - y_0| of a run: negative when the run
/// stays below the target throughout.
double signed_peak(const std::vector<double>& y, double y0, double w) {
  const double step = w - y0, sign = step > 0 ? 1.0 : -1.0;
  double peak = -HUGE_VAL;
  for (const double v : y) peak = std::max(peak, sign * (v - w) / std::abs(step));
  return peak;
}

/// The spec's overshoot as mpctune reads it (docs/theory.md §4): at most the spec's. Below the
/// guard, and so for an overshoot of 0, a run that settles would end within rounding of the
/// target, above or below by chance; such a spec asks the run to stay below the target, by the
/// guard less the spec, to its end.
bool overshoot_holds(double peak, double overshoot) {
  return overshoot < kPredictionGuard ? peak <= overshoot - kPredictionGuard : std::max(0.0, peak) <= overshoot;
}

/// The drive's limits a design must keep, for the independent search: its nominal run's torque
/// strictly inside [low, high] (a sample on a limit may be the clamp's) and its change per
/// sample, the first from the start torque 0, strictly below rate T.
struct DriveLimits {
  double low = -HUGE_VAL, high = HUGE_VAL, rate = HUGE_VAL;
};

bool keeps(const std::vector<double>& torque_Nm, const DriveLimits& limits, double T) {
  double before = 0.0;
  for (const double u : torque_Nm) {
    if (!(u > limits.low && u < limits.high && std::abs(u - before) < limits.rate * T)) return false;
    before = u;
  }
  return true;
}

/// The torques of the run with no step from the shift's start (the target is the start speed),
/// under the gain K on the exact discrete plant: u_k = u_(k-1) + Ky (w - y_k) - Kx' [x_k -
/// x_(k-1)] from x_(-1) = x_0, u_(-1) = 0. The torque is affine in the step, so a design keeps
/// limits for every step between 0 and the shift's when this run and the shift's both do.
std::vector<double> no_step_torques(const Config& c, const Eigen::RowVectorXd& K) {
  const DiscretePlant d = discretize(c.design.plant, c.design.sample_time_s);
  const double y0 = c.shift->motor_speed_rpm * kRadPerSecPerRpm;
  const Eigen::Index n = d.Ad.rows();
  Eigen::VectorXd x = initial_state(c.design.plant, y0), previous = x;
  double u = 0.0;
  std::vector<double> torques;
  for (int k = 0; k <= static_cast<int>(std::lround(c.duration_s / d.sample_time_s)); ++k) {
    u += K(n) * (y0 - d.Cd.dot(x)) - K.head(n).dot(x - previous);
    torques.push_back(u);
    previous = x;
    x = d.Ad * x + d.Bd * u;
  }
  return torques;
}

/// The independent search: some pole pair of this grid whose tune passes with no tolerance (and
/// whose nominal run keeps `limits`).
bool some_pair_meets(const PlantCase& p, double overshoot, double settling_s, double band,
                     const DriveLimits& limits = {}) {
  std::vector<std::pair<std::complex<double>, std::complex<double>>> pairs;
  for (int i = 1; i <= 24; ++i) {
    const double radius = 0.05 + 0.94 * i / 24.0;
    for (int j = 0; j <= 12; ++j) {
      const double angle = (kPi / 2) * j / 13.0;
      const std::complex<double> z = std::polar(radius, angle);
      pairs.push_back({z, std::conj(z)});
    }
    for (int j = 1; j < i; j += 3) pairs.push_back({radius, 0.05 + 0.94 * j / 24.0});
  }
  for (const auto& [a, b] : pairs) {
    std::string poles =
        "[[" + number(a.real()) + ", " + number(a.imag()) + "], [" + number(b.real()) + ", " + number(b.imag()) + "]";
    poles += "]";  // spec.poles lists all n + 1 = 2
    const std::string text = config_text(p, "  poles: " + poles + "\n");
    Config c = load_config("grid.yaml", text).config;
    const Study s = run_study(StudyCommand::kTune, c, false);
    if (s.verdict != Verdict::kPass || !s.closed_loop) continue;
    const StepMetrics& m = s.closed_loop->scenarios.front().metrics.value();
    // spec.poles carries no transient spec, so judge here against the one asked, as verify does.
    const ScenarioResult& r = s.closed_loop->scenarios.front();
    if (overshoot_holds(signed_peak(r.trace.output, r.trace.output.front(), r.trace.target.back()), overshoot) &&
        m.settling_time_s && *m.settling_time_s <= settling_s && keeps(r.trace.torque_Nm, limits, p.sample_time_s) &&
        keeps(no_step_torques(c, s.mpc->gain.Kx), limits, p.sample_time_s)) {
      // The band: recompute the settling time with the spec's band from the trace.
      const StepMetrics banded = step_metrics(r.trace, r.trace.output.front(), band, std::nullopt);
      if (banded.settling_time_s && *banded.settling_time_s <= settling_s) return true;
    }
  }
  return false;
}

/// The nominal step of the MPC with gain K on the discrete plant, u_k = u_(k-1) + Ky (w - y_k) -
/// Kx' [x_k - x_(k-1)] from x_(-1) = x_0, u_(-1) = 0, judged against the spec: overshoot of the
/// signed peak, and settled when every sample from some time on, over at least the last quarter
/// of the run, lies within the band.
bool step_meets(const DiscretePlant& d, const Eigen::VectorXd& x0, const Eigen::RowVectorXd& K, double y0, double w,
                double duration_s, double overshoot, double settling_s, double band) {
  const Eigen::Index n = d.Ad.rows();
  const int samples = static_cast<int>(std::lround(duration_s / d.sample_time_s));
  Eigen::VectorXd x = x0, previous = x0;
  double u = 0.0;
  std::vector<double> ys;
  int last_outside = -1;
  for (int k = 0; k <= samples; ++k) {
    const double y = d.Cd.dot(x);
    if (!std::isfinite(y)) return false;
    ys.push_back(y);
    if (std::abs(y - w) > band * std::abs(w - y0)) last_outside = k;
    u += K(n) * (w - y) - K.head(n).dot(x - previous);
    previous = x;
    x = d.Ad * x + d.Bd * u;
  }
  const int settled = last_outside + 1;
  if (settled > samples || samples - settled < 0.25 * samples) return false;
  return overshoot_holds(signed_peak(ys, y0, w), overshoot) && settled * d.sample_time_s <= settling_s;
}

/// The independent search for plants of order above 1 (see the top of the file).
bool some_weights_meet(const PlantCase& p, double overshoot, double settling_s, double band) {
  const Config c = load_config("grid.yaml", config_text(p, "  overshoot: 0.1\n  settling_time_s: 1\n")).config;
  const DiscretePlant d = discretize(c.design.plant, p.sample_time_s);
  const IncrementalModel m = make_incremental(d);
  const double y0 = c.shift->motor_speed_rpm * kRadPerSecPerRpm, w = target_speed_rpm(*c.shift) * kRadPerSecPerRpm;
  const Eigen::VectorXd x0 = initial_state(c.design.plant, y0);
  const Eigen::Index N = m.size();
  for (const int np : {1, 2, 3, 4, 6, 9, 13, 20, 30, 45, 60}) {
    std::vector<double> s(static_cast<std::size_t>(np));
    std::vector<Eigen::RowVectorXd> rows;
    Eigen::RowVectorXd c_row = m.Ct;  // Ct At^i
    for (int i = 0; i < np; ++i) {
      s[static_cast<std::size_t>(i)] = (c_row * m.Bt)(0);
      c_row = c_row * m.At;
      rows.push_back(c_row);
    }
    for (int shape = 0; shape < 6; ++shape) {
      for (int e = -12; e <= 12; ++e) {
        const double size = std::pow(10.0, e / 3.0);
        Eigen::RowVectorXd num = Eigen::RowVectorXd::Zero(N);
        double den = 1.0;  // r
        for (int i = 0; i < np; ++i) {
          const double t = static_cast<double>(i + 1) / np;
          const double q = size * (shape == 0   ? 1.0
                                   : shape == 1 ? t
                                   : shape == 2 ? std::pow(0.05, t)
                                   : shape == 3 ? std::pow(20.0, t)
                                   : shape == 4 ? (i == np - 1 ? 1.0 : 1e-3)
                                                : (i == 0 ? 1.0 : 1e-3));
          num += q * s[static_cast<std::size_t>(i)] * rows[static_cast<std::size_t>(i)];
          den += q * s[static_cast<std::size_t>(i)] * s[static_cast<std::size_t>(i)];
        }
        const Eigen::RowVectorXd K = num / den;
        Eigen::EigenSolver<Eigen::MatrixXd> eig(m.At - m.Bt * K);
        std::vector<std::complex<double>> poles(eig.eigenvalues().data(), eig.eigenvalues().data() + N);
        std::sort(poles.begin(), poles.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
        // The two slowest are the dominant pair, of a damping ratio the rule searches (0.2 to 2),
        // and the rest lie in the disc on [1e-3, |z_d|^3].
        const std::complex<double> s1 = std::log(poles[0]), s2 = std::log(poles[1]);
        const double zeta = -(s1 + s2).real() / (2 * std::sqrt(std::abs(s1 * s2)));
        const double top = std::pow(std::abs(poles[0]), 3.0), bottom = 1e-3;
        bool bounded = std::abs(poles[0]) < 1.0 && zeta >= 0.2 && zeta <= 2.0 && std::abs(poles[1]) >= bottom &&
                       std::abs(std::arg(poles[0])) < kPi / 2;
        for (std::size_t k = 2; k < poles.size(); ++k) {
          bounded = bounded && std::abs(poles[k] - (top + bottom) / 2) <= (top - bottom) / 2;
        }
        if (bounded && step_meets(d, x0, K, y0, w, c.duration_s, overshoot, settling_s, band)) return true;
      }
    }
  }
  return false;
}

TEST(SpecGrid, EverySpecPassesWithNoToleranceOrNoDesignMeetsIt) {
  int passed = 0, refused = 0, confirmed = 0;  // confirmed: passes the independent search also finds
  double placed_excess = 0.0;                  // order above 1: the most auto's peak torque exceeds a shorter horizon's
  for (const PlantCase& p : kPlants) {
    const double T = p.sample_time_s;
    for (const double overshoot : {0.0, 0.05, 0.15, 0.3}) {
      for (const int samples : {5, 20, 100}) {
        for (const double band : {0.01, 0.05}) {
          const double ts = samples * T;
          const std::string spec = "  overshoot: " + number(overshoot) + "\n  settling_time_s: " + number(ts) +
                                   "\n  settling_band: " + number(band) + "\n";
          const std::string what = std::string(p.name) + " overshoot " + number(overshoot) + ", " +
                                   std::to_string(samples) + " samples, band " + number(band);
          const Study s = tune(config_text(p, spec));
          if (s.verdict == Verdict::kPass) {
            expect_meets(s, overshoot, ts, what);
            ++passed;
            if (p.order == 1 ? some_pair_meets(p, overshoot, ts, band) : some_weights_meet(p, overshoot, ts, band)) {
              ++confirmed;
            }
            // auto's design is the gentlest over horizons: at every shorter horizon the same
            // search finds none of less peak torque, and the simplex realizes its gain at auto's
            // Np and not at the one below. With the extra poles placed by the weights (order
            // above 1) the placement picks one loop per pair and horizon by its first move, not
            // its peak torque, so a shorter horizon's loop may need a little less: that excess
            // is recorded, not bounded.
            ASSERT_TRUE(s.mpc && s.design && s.design->closed_loop) << what;
            const double peak = s.design->closed_loop->chosen.predicted.peak_torque_Nm;
            for (int np = 1; np < s.mpc->prediction_horizon; ++np) {
              Config shorter = load_config("grid.yaml", config_text(p, spec)).config;
              shorter.auto_prediction_horizon = false;
              shorter.prediction_horizon = np;
              const Study f = run_study(StudyCommand::kDesign, shorter, false);
              if (f.verdict != Verdict::kPass) continue;
              const double here = f.design->closed_loop->chosen.predicted.peak_torque_Nm;
              if (p.order > 1) {
                placed_excess = std::max(placed_excess, peak / here - 1.0);
                continue;
              }
              EXPECT_LE(peak, here) << what << ": auto took Np = " << s.mpc->prediction_horizon << ", but Np = " << np
                                    << " gives a gentler design";
            }
            const Eigen::RowVectorXd& K = s.design->closed_loop->chosen.K;
            EXPECT_TRUE(gain_realization(s.design->model, K, s.mpc->prediction_horizon).realized) << what;
            if (s.mpc->prediction_horizon > 1) {
              EXPECT_FALSE(gain_realization(s.design->model, K, s.mpc->prediction_horizon - 1).realized) << what;
            }
            continue;
          }
          EXPECT_EQ(s.verdict, Verdict::kInfeasible) << what << ": " << s.failure;
          EXPECT_FALSE(s.failure.empty()) << what;
          if (p.order == 1) {
            EXPECT_FALSE(some_pair_meets(p, overshoot, ts, band))
                << what << " was refused (" << s.failure << "), but a pole pair of the test's own grid meets it";
          } else {
            EXPECT_FALSE(some_weights_meet(p, overshoot, ts, band))
                << what << " was refused (" << s.failure << "), but weights of the test's own search meet it";
          }
          ++refused;
        }
      }
    }
  }
  RecordProperty("passed", passed);
  RecordProperty("refused", refused);
  RecordProperty("confirmed", confirmed);
  RecordProperty("placed_excess_percent", std::to_string(100.0 * placed_excess));
  EXPECT_GT(passed, 0);
  EXPECT_GT(confirmed, 0) << "the independent search finds none of the designs the rule finds: it would prove nothing";
}

// Actuator limits that bind (issue 25): on the shafts, each spec is tuned once without limits,
// then with the torque limited to 0.7 of what that design needs on either side, with the rate
// limited to 0.7 of its rate, and with the upper torque limit halfway between the torque that
// holds the start speed against the damping and the design's rebound above it. A torque below the gentlest
// design's needs leaves no design (it is the least peak torque there is), so tune refuses it (exit 3), and the
// independent pair search finds no pair that meets the spec inside the limits either. A rate limit may leave another
// design: then tune passes with no tolerance, and the run keeps the limits; else the pair search confirms the refusal.
TEST(SpecGrid, BindingActuatorLimitsAreKeptOrNoDesignKeepsThem) {
  int refused = 0, kept = 0, searchable = 0, confirmed = 0;
  for (const PlantCase& p : {kPlants[0], kPlants[1]}) {
    for (const double overshoot : {0.0, 0.15}) {
      const double ts = 40 * p.sample_time_s, band = 0.02;
      const std::string spec = "  overshoot: " + number(overshoot) + "\n  settling_time_s: " + number(ts) +
                               "\n  settling_band: " + number(band) + "\n";
      const Study free = tune(config_text(p, spec));
      ASSERT_EQ(free.verdict, Verdict::kPass) << p.name << " " << free.failure;
      const ClosedLoopCandidate& gentlest = free.design->closed_loop->chosen;
      // The pair search can find a design of this spec at all (else its "none" would prove nothing).
      const bool search_finds = some_pair_meets(p, overshoot, ts, band);
      if (search_finds) ++searchable;
      for (const int kind : {0, 1, 2}) {  // the torque on both sides, the rate, the torque's rebound side
        const bool rate_only = kind == 1;
        DriveLimits limits;
        std::string actuator = "actuator:\n";
        if (kind == 2) {  // the upshift's torque is negative; its rebound above what holds the start speed is halved
          const std::vector<double> hold =
              no_step_torques(load_config("grid.yaml", config_text(p, spec)).config, gentlest.K);
          const double holding = *std::max_element(hold.begin(), hold.end());
          limits.high = holding + 0.5 * (gentlest.torque_high_Nm - holding);
          actuator += "  torque_max_Nm: " + number(limits.high) + "\n";
        } else if (rate_only) {
          limits.rate = 0.7 * gentlest.predicted.peak_torque_rate_Nm_per_s;
          actuator += "  torque_rate_max_Nm_per_s: " + number(limits.rate) + "\n";
        } else {
          limits.low = 0.7 * std::min(gentlest.torque_low_Nm, -1e-3);
          limits.high = 0.7 * std::max(gentlest.torque_high_Nm, 1e-3);
          actuator += "  torque_min_Nm: " + number(limits.low) + "\n  torque_max_Nm: " + number(limits.high) + "\n";
        }
        const std::string what = std::string(p.name) + " overshoot " + number(overshoot) +
                                 (kind == 0   ? ", torque limited"
                                  : kind == 1 ? ", rate limited"
                                              : ", rebound limited");
        const Study s = tune(config_text(p, spec) + actuator);
        if (s.verdict == Verdict::kPass) {
          EXPECT_NE(kind, 0) << what << ": a torque below the gentlest design's needs was met";
          EXPECT_GE(s.design->closed_loop->chosen.predicted.peak_torque_Nm, gentlest.predicted.peak_torque_Nm)
              << what << ": a design within limits needs less than the gentlest without them";
          expect_meets(s, overshoot, ts, what);
          const Trace& nominal = s.closed_loop->scenarios.front().trace;
          EXPECT_TRUE(keeps(nominal.torque_Nm, limits, p.sample_time_s)) << what << ": the run leaves the limits";
          ++kept;
          continue;
        }
        EXPECT_EQ(s.verdict, Verdict::kInfeasible) << what << ": " << s.failure;
        EXPECT_NE(s.failure.find("actuator"), std::string::npos) << what << ": " << s.failure;
        EXPECT_FALSE(some_pair_meets(p, overshoot, ts, band, limits))
            << what << " was refused (" << s.failure << "), but a pole pair of the test's own grid keeps the limits";
        ++refused;
        if (search_finds) ++confirmed;  // a refusal the search could have contradicted
      }
    }
  }
  RecordProperty("refused", refused);
  RecordProperty("kept", kept);
  std::cout << refused << " refused (" << confirmed << " of them where the pair search finds designs without limits), "
            << kept << " kept; the pair search finds a design without limits for " << searchable << " of the 4 specs\n";
  EXPECT_GE(confirmed, 4) << "too few refusals the independent search could have contradicted";
  EXPECT_GE(refused, 4) << "every torque limit below the gentlest design's needs is refused";
  EXPECT_GE(searchable, 2);
  EXPECT_GE(kept, 1) << "no binding limit left a design: the test would show refusals only";
}

// Why overshoot 0 is read with the guard: loops with a double real pole at 0.8, 0.85 and 0.9 on
// the paper's shift approach the target from one side (each double run stays below it by more
// than 1e-6 of the step over its first quarter), yet the float runtime, the default header,
// ends some of them a float rounding or so above the target (on this build all three), so
// that a verdict on "overshoot <= 0" would be the rounding's. Which side a run ends on is
// chance; that some end above is what the reading answers.
TEST(SpecGrid, RoundingDecidesTheSignOfASettledLoopsLastSamples) {
  int above = 0;
  for (const char* pole : {"0.8", "0.85", "0.9"}) {
    const std::string text = config_text(kPlants[0], std::string("  poles: [[") + pole + ", 0], [" + pole + ", 0]]\n");
    Config c = load_config("grid.yaml", text).config;
    const Study in_double = run_study(StudyCommand::kTune, c, false);
    c.header_float = true;
    const Study in_float = run_study(StudyCommand::kTune, c, false);
    ASSERT_TRUE(in_double.closed_loop && in_float.closed_loop) << pole;
    const Trace& tr = in_double.closed_loop->scenarios.front().trace;
    const std::vector<double> first_quarter(tr.output.begin(),
                                            tr.output.begin() + static_cast<long>(tr.output.size() / 4));
    EXPECT_LT(signed_peak(first_quarter, tr.output.front(), tr.target.back()), -1e-6) << pole;
    const double measured = in_float.closed_loop->scenarios.front().metrics.value().overshoot;
    EXPECT_LT(measured, 1e-6) << pole;  // rounding, not a loop that overshoots
    above += measured > 0.0 ? 1 : 0;
  }
  EXPECT_GT(above, 0);
}

// A random order-3 plant at N_p = 2 (where auto took it before auto took the gentlest design
// over horizons): two weights for four gain entries, so the placed gain is the single exact
// match there is. Recomputed from its poles by Ackermann's formula (cond(C) = 3.5e3) it moved off
// that match by 3e-12, and tune ended in a solver failure (exit 4); the design now keeps the
// placed gain.
TEST(SpecGrid, AShortHorizonsSingleExactMatchIsKept) {
  const Study s = tune(
      "name: single\nplant:\n"
      "  A: [[-108.77381341705966, -0.031338662903938115, 17.991328349520142], [-4.733266441229103, "
      "-78.60442473291495, "
      "4.630221281170753], [14.003035023013009, 13.273151420348132, -26.567849176652274]]\n"
      "  B: [-29.62050498764663, -6.2989594993321365, -3.6249272809906024]\n"
      "  C: [0.10873738347811868, -0.03002781322943489, 0.1739659388962034]\n"
      "  E: [-1.6708500606151127, 0.8296289560400428, -0.5747392689210323]\n  sample_time_s: 0.01\n"
      "step: {initial: 0, target: 1}\nspec: {overshoot: 0.05, settling_time_s: 0.2, settling_band: 0.05}\n"
      "mpc: {prediction_horizon: 2, control_horizon: 1}\nverify: {overshoot_tolerance: 0, settling_tolerance_s: 0}\n"
      "header: {scalar: double}\n");
  EXPECT_EQ(s.verdict, Verdict::kPass) << s.failure;
  ASSERT_TRUE(s.mpc);
  EXPECT_EQ(s.mpc->prediction_horizon, 2);
}

// Random plants of order 2 to 4 (a stable A, any B, C and E, from a fixed seed and a generator
// written here, so the draws are the same everywhere), each with a spec drawn from the grid's
// values, tuned on the defaults with verify tolerances 0: either the nominal run meets the spec
// with no tolerance, or the spec is refused as infeasible (exit 3), never another outcome (180
// draws of the same kind through the CLI, tried apart, found the one case of the test above).
TEST(SpecGrid, RandomPlantsPassWithNoToleranceOrAreRefused) {
  std::uint64_t state = 20261215;
  const auto uniform = [&state]() {  // in [0, 1), splitmix64
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  const auto normal = [&uniform]() {
    return std::sqrt(-2.0 * std::log(1.0 - uniform())) * std::cos(2.0 * kPi * uniform());
  };
  int passed = 0, refused = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + static_cast<int>(uniform() * 3.0);
    Eigen::MatrixXd A(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) A(i, j) = 20.0 * normal();
    }
    // Shifted left until every eigenvalue is at least 0.1 1/s into the left half-plane.
    const double top = Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues().real().maxCoeff();
    A -= (top + 0.1 + 30.0 * uniform()) * Eigen::MatrixXd::Identity(n, n);
    std::string rows[4];
    for (int k = 0; k < 4; ++k) {
      for (int i = 0; i < n; ++i) {
        const double v = k == 0 ? 0.0 : (k == 1 ? 50.0 : 1.0) * normal();
        rows[k] += (i ? ", " : "") + number(v);
      }
    }
    std::string a;
    for (int i = 0; i < n; ++i) {
      a += i ? ", [" : "[";
      for (int j = 0; j < n; ++j) a += (j ? ", " : "") + number(A(i, j));
      a += "]";
    }
    const double overshoot = std::array<double, 4>{0.02, 0.05, 0.15, 0.3}[static_cast<std::size_t>(uniform() * 4.0)];
    const double ts = std::array<double, 5>{0.05, 0.1, 0.2, 0.4, 1.0}[static_cast<std::size_t>(uniform() * 5.0)];
    const double band = std::array<double, 3>{0.01, 0.02, 0.05}[static_cast<std::size_t>(uniform() * 3.0)];
    const std::string text =
        "name: random\nplant:\n  A: [" + a + "]\n  B: [" + rows[1] + "]\n  C: [" + rows[2] + "]\n  E: [" + rows[3] +
        "]\n  sample_time_s: 0.01\nstep: {initial: 0, target: 1}\n"
        "spec: {overshoot: " +
        number(overshoot) + ", settling_time_s: " + number(ts) + ", settling_band: " + number(band) +
        "}\nmpc: {prediction_horizon: auto, control_horizon: 1}\n"
        "verify: {overshoot_tolerance: 0, settling_tolerance_s: 0}\nheader: {scalar: double}\n";
    const Study s = tune(text);
    const std::string what = "trial " + std::to_string(trial) + ":\n" + text;
    if (s.verdict == Verdict::kPass) {
      expect_meets(s, overshoot, ts, what);
      ++passed;
    } else {
      EXPECT_EQ(s.verdict, Verdict::kInfeasible) << what << s.failure;
      EXPECT_FALSE(s.design) << what << "refused after the design, not by it: " << s.failure;
      ++refused;
    }
  }
  RecordProperty("passed", passed);
  RecordProperty("refused", refused);
  EXPECT_GT(passed, 0);
}

}  // namespace
}  // namespace mpctune
