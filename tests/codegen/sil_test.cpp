// Software in the loop. The shipped C runtime (runtime/mpctune_runtime.c), initialized by a
// golden header's P_PARAMS, drives the simulated plant (core's simulate()), and
//  * gives the speeds, torques and estimates of an independent reference implementation of the
//    control law (ZFormReference below: eq. 12 and the observer of eq. 18 in its z-form, as
//    docs/design.md §2.9 writes them, in double with the header's values): to 1e-12 with a
//    double header, to kTolerance with a float one (why that bound: see kTolerance);
//  * gives bit for bit the closed loop mpctune's own study simulates for the golden header's
//    example, so the verdict judges the header's values in the header's arithmetic.
// Built twice, with MPCTUNE_RT_DOUBLE and paper_fig5.h, and in float with hdct_1to3_upshift.h;
// each also with that example's header.storage: calibration struct (tests/golden/calibration).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <type_traits>

extern "C" {
#include "mpctune_runtime.h"
}
#include "mpctune/config/config.hpp"
#include "mpctune/core/simulation.hpp"
#include "mpctune/core/units.hpp"
#include "mpctune/study/closed_loop.hpp"
#include "mpctune/study/study.hpp"

#ifdef MPCTUNE_RT_DOUBLE
#include "golden/paper_fig5.h"
#define G(x) PAPER_FIG5_##x
constexpr const char* kExample = "examples/paper_fig5.yaml";
/// Both sides compute in double, in a different order (the z-form subtracts L x and z, each
/// about 640 N m at 3000 rpm with L = 2, where the runtime adds small changes): what remains is
/// rounding, a few units of 1e-16 per step relative to those terms.
constexpr double kTolerance = 1e-12;
#else
#include "golden/hdct_1to3_upshift.h"
#define G(x) HDCT_SYNC_##x
constexpr const char* kExample = "examples/hdct_1to3_upshift.yaml";
/// The runtime computes in float, the reference in double, both with the header's float values:
/// the difference is float's arithmetic alone, and mostly its reading of the speed. At 320
/// rad/s floats are 2^-15 = 3.1e-5 rad/s apart, so the measured change x_k - x_(k-1) is off by
/// up to 3.1e-5 rad/s. The observer multiplies that by L = 2 and the compensation passes it to
/// the torque: up to 6e-5 N m in a sample, 1.7e-6 of the 36 N m peak torque, 4e-6 of the 15 N m
/// of the limited run (K_x's share, 0.32 times as much, and the rounding of the law's terms,
/// about 1e-6 N m, are smaller). The errors do not add up from sample to sample: the
/// observer's error contracts by |1 - L E_d| = 0.04 per sample and the closed loop is stable.
/// The bound is 2.5 times the largest (measured: at most 3.2e-6, the limited run's estimate).
constexpr double kTolerance = 1e-5;
#endif

/// The same example's header with header.storage: calibration: its struct, defined in
/// tests/golden/calibration/<example>.c, built into this test (tests/CMakeLists.txt).
extern "C" const volatile mpctune_params G(CALIBRATION);

namespace mpctune {
namespace {

constexpr bool kFloatRuntime = std::is_same_v<mpctune_real, float>;

/// The golden header's parameters, as an ECU initializes them, with the limits the header
/// states (none: the example has no actuator: section).
const mpctune_params kGolden = G(PARAMS)(G(TORQUE_MIN), G(TORQUE_MAX), G(TORQUE_RATE));

/// A limit in the runtime's scalar, an infinite one MPCTUNE_RT_NO_LIMIT.
mpctune_real runtime_limit(double limit) {
  if (std::isfinite(limit)) return static_cast<mpctune_real>(limit);
  return limit < 0.0 ? -MPCTUNE_RT_NO_LIMIT : MPCTUNE_RT_NO_LIMIT;
}

/// A row of the header's values (a {...} macro) as doubles.
template <std::size_t N>
Eigen::RowVectorXd row(const mpctune_real (&values)[N]) {
  return Eigen::Map<const Eigen::Matrix<mpctune_real, 1, Eigen::Dynamic>>(values, static_cast<Eigen::Index>(N))
      .template cast<double>();
}

/// The runtime with the golden header's P_PARAMS, as the scenario runs it: the observer on or
/// off, the scenario's own L if it has one, the limits of its run.
class GoldenRuntime final : public Controller {
 public:
  GoldenRuntime(const ClosedLoopSetup& setup, const Scenario& sc, const mpctune_params& params = kGolden) : p_(params) {
    p_.use_observer = sc.observer ? 1 : 0;
    if (sc.observer_gain) {
      for (Eigen::Index i = 0; i < sc.observer_gain->size(); ++i)
        p_.observer_gain[i] = static_cast<mpctune_real>((*sc.observer_gain)(i));
    }
    const TorqueLimits limits = run_limits(setup, sc);
    p_.torque_min_Nm = runtime_limit(limits.low_Nm);
    p_.torque_max_Nm = runtime_limit(limits.high_Nm);
    p_.torque_rate_max_Nm_per_s = runtime_limit(limits.rate_Nm_per_s);
  }
  void start(const Eigen::VectorXd& x, double torque_Nm) override {
    ASSERT_EQ(mpctune_start(&p_, &s_, measured(x), static_cast<mpctune_real>(torque_Nm)), 0);
  }
  double step(double w, const Eigen::VectorXd& x, double y) override {
    return static_cast<double>(
        mpctune_step(&p_, &s_, static_cast<mpctune_real>(w), measured(x), static_cast<mpctune_real>(y)));
  }
  double estimate() const override { return static_cast<double>(s_.estimate); }

 private:
  const mpctune_real* measured(const Eigen::VectorXd& x) {
    for (Eigen::Index i = 0; i < x.size(); ++i) x_[i] = static_cast<mpctune_real>(x(i));
    return x_;
  }
  mpctune_params p_;
  mpctune_state s_{};
  mpctune_real x_[MPCTUNE_RT_MAX_N] = {};
};

/// The reference: eq. 12 and the observer of eq. 18 in its z-form, in double, on the header's
/// values, written from docs/design.md §2.9 and §2.10 and not from the runtime:
///   du_k = Ky w - Kx [x_k - x_(k-1); y_k],  u_k = u_(k-1) + du_k,
///   d_hat_k = L x_k - z_k,  z_(k+1) = z_k + L (Ad x_k + Bd u_k + Ed d_hat_k) - L x_k,  z_0 = L x_0,
/// the applied torque u_k - Bd^+ Ed d_hat_k, clipped first to within T times the rate limit of
/// the last applied torque (the start torque before the first step) and then to the torque
/// limits, with u_k set to the clip plus the compensation (anti-windup), and the applied torque
/// as the u_k of eq. 18.
class ZFormReference final : public Controller {
 public:
  ZFormReference(const ClosedLoopSetup& setup, const Scenario& sc) : limits_(run_limits(setup, sc)) {
    const mpctune_real kx[] = G(KX), ad[] = G(AD), bd[] = G(BD), ed[] = G(ED), l[] = G(OBSERVER_GAIN);
    kx_ = row(kx);
    ky_ = static_cast<double>(G(KY));
    const Eigen::Index n = G(N);
    ad_ = Eigen::Map<const Eigen::MatrixXd>(row(ad).data(), n, n).transpose();  // row-major
    bd_ = row(bd).transpose();
    ed_ = row(ed).transpose();
    if (sc.observer)
      L_ = sc.observer_gain ? *sc.observer_gain : row(l);
    else
      L_ = Eigen::RowVectorXd::Zero(n);
    observer_ = sc.observer;
    step_max_ = limits_.rate_Nm_per_s * static_cast<double>(G(SAMPLE_TIME_S));
    compensation_ = bd_.dot(ed_) / bd_.squaredNorm();
  }
  void start(const Eigen::VectorXd& x, double torque_Nm) override {
    x_prev_ = x;
    u_ = torque_Nm;
    applied_ = torque_Nm;
    z_ = L_.dot(x);
  }
  double step(double w, const Eigen::VectorXd& x, double y) override {
    Eigen::VectorXd xt(x.size() + 1);
    xt << x - x_prev_, y;
    u_ += ky_ * w - kx_.dot(xt);
    d_hat_ = observer_ ? L_.dot(x) - z_ : 0.0;
    const double command = u_ - compensation_ * d_hat_;
    double applied = std::min(std::max(command, applied_ - step_max_), applied_ + step_max_);
    applied = std::min(std::max(applied, limits_.low_Nm), limits_.high_Nm);
    if (applied != command) u_ = applied + compensation_ * d_hat_;
    applied_ = applied;
    if (observer_) z_ += L_.dot(ad_ * x + bd_ * applied + ed_ * d_hat_) - L_.dot(x);
    x_prev_ = x;
    return applied;
  }
  double estimate() const override { return d_hat_; }

 private:
  Eigen::RowVectorXd kx_, L_;
  double ky_ = 0.0, compensation_ = 0.0, u_ = 0.0, z_ = 0.0, d_hat_ = 0.0, applied_ = 0.0, step_max_ = 0.0;
  Eigen::MatrixXd ad_;
  Eigen::VectorXd bd_, ed_, x_prev_;
  bool observer_ = false;
  TorqueLimits limits_;
};

Config example_config() {
  std::ifstream in(std::string(MPCTUNE_SOURCE_DIR) + "/" + kExample, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return load_config(kExample, text.str()).config;
}

Scenario named(const char* name) {
  Scenario s;
  s.name = name;
  return s;
}

/// The example's scenarios and two more: the paper's disturbance with the observer and a 15 N m
/// torque limit, and the nominal run with measurement noise.
std::vector<Scenario> scenarios(const Config& c) {
  std::vector<Scenario> all = scenarios_to_run(c);
  Scenario limited = named("limited");
  limited.disturbance = Disturbance::paper();
  limited.observer = true;
  limited.torque_limit_Nm = 15.0;
  Scenario noisy = named("noisy");
  noisy.noise_std = 0.5;
  noisy.noise_seed = 3;
  all.push_back(limited);
  all.push_back(noisy);
  return all;
}

/// The example's closed loop as the study sets it up (tune's gain; the plant, start and target).
ClosedLoopSetup example_setup(const Config& c) {
  const Study study = run_study(StudyCommand::kTune, c, false);
  EXPECT_EQ(study.verdict, Verdict::kPass) << study.failure;
  return closed_loop_setup(c, *study.design, study.mpc->gain);
}

TEST(SoftwareInTheLoop, RuntimeMatchesTheReferenceLaw) {
  const Config c = example_config();
  const ClosedLoopSetup setup = example_setup(c);
  // The same loop on a drive with asymmetric torque limits and a rate limit that bind.
  ClosedLoopSetup drive = setup;
  drive.drive = {-25.0, 2.0, 600.0};  // the nominal run spans -36.5 to 5.6 N m, 8.8 N m in a sample
  int limited_samples = 0, low_samples = 0, high_samples = 0, rate_samples = 0;
  for (const ClosedLoopSetup* loop : std::vector<const ClosedLoopSetup*>{&setup, &drive}) {
    for (const Scenario& sc : scenarios(c)) {
      GoldenRuntime runtime(*loop, sc);
      ZFormReference reference(*loop, sc);
      const Trace a = simulate(*loop, sc, runtime), b = simulate(*loop, sc, reference);
      ASSERT_EQ(a.t_s.size(), b.t_s.size()) << sc.name;
      const double step = std::abs(loop->target_output - loop->initial_output);
      double peak = 0.0, speed_error = 0.0, torque_error = 0.0, estimate_error = 0.0;
      for (double u : b.torque_Nm) peak = std::max(peak, std::abs(u));
      const double step_max =
          loop->drive.rate_Nm_per_s * static_cast<double>(G(SAMPLE_TIME_S));  // as the header holds T
      for (std::size_t k = 0; k < a.t_s.size(); ++k) {
        speed_error = std::max(speed_error, std::abs(a.output[k] - b.output[k]) / step);
        torque_error = std::max(torque_error, std::abs(a.torque_Nm[k] - b.torque_Nm[k]) / peak);
        estimate_error = std::max(estimate_error, std::abs(a.estimate_Nm[k] - b.estimate_Nm[k]) / peak);
        if (sc.torque_limit_Nm && std::abs(b.torque_Nm[k]) == *sc.torque_limit_Nm) ++limited_samples;
        if (b.torque_Nm[k] == loop->drive.low_Nm) ++low_samples;
        if (b.torque_Nm[k] == loop->drive.high_Nm) ++high_samples;
        // Runtime and reference keep the rate limit (up to the float's rounding of the window).
        const double previous = k == 0 ? 0.0 : b.torque_Nm[k - 1];
        if (k > 0 && std::abs(b.torque_Nm[k] - previous) >= step_max * (1.0 - 1e-9)) ++rate_samples;
        if (k > 0) {
          EXPECT_LE(std::abs(a.torque_Nm[k] - a.torque_Nm[k - 1]), step_max * (1.0 + 1e-6) + 1e-6)
              << sc.name << " " << k;
        }
      }
      EXPECT_LE(speed_error, kTolerance) << sc.name;
      EXPECT_LE(torque_error, kTolerance) << sc.name;
      EXPECT_LE(estimate_error, kTolerance) << sc.name;
      std::cout << sc.name << (loop == &drive ? " on the limited drive" : "") << ": largest difference of speed "
                << speed_error << " (of the step), torque " << torque_error << ", estimate " << estimate_error
                << " (of the peak torque)\n";
    }
  }
  EXPECT_GT(limited_samples, 5) << "the torque limit should act for a while";
  EXPECT_GT(low_samples, 5) << "the drive's lower limit should act for a while";
  EXPECT_GT(high_samples, 5) << "the drive's upper limit should act for a while";
  EXPECT_GT(rate_samples, 5) << "the rate limit should act for a while";
}

// The study's closed loop for the example (what tune judges and the header's banner reports)
// is this runtime with this header's P_PARAMS, bit for bit.
TEST(SoftwareInTheLoop, StudySimulatesTheHeaderAsWritten) {
  Config c = example_config();
  const std::vector<Scenario> all = scenarios(c);
  c.scenarios = all;
  const Study study = run_study(StudyCommand::kTune, c, true);
  ASSERT_EQ(study.verdict, Verdict::kPass) << study.failure;
  ASSERT_TRUE(study.artifact.has_value());
  EXPECT_EQ(study.artifact->float_scalar, kFloatRuntime);
  const ClosedLoopSetup setup = closed_loop_setup(c, *study.design, study.mpc->gain);
  ASSERT_EQ(study.closed_loop->scenarios.size(), all.size());
  for (const ScenarioResult& r : study.closed_loop->scenarios) {
    GoldenRuntime runtime(setup, r.scenario);
    Trace golden = simulate(setup, r.scenario, runtime);
    for (double& y : golden.output) y *= 1.0 / kRadPerSecPerRpm;  // as the study reports it
    EXPECT_EQ(golden.torque_Nm, r.trace.torque_Nm) << r.scenario.name;
    EXPECT_EQ(golden.estimate_Nm, r.trace.estimate_Nm) << r.scenario.name;
    EXPECT_EQ(golden.output, r.trace.output) << r.scenario.name;
  }
  // And not the other scalar: the runtime in the other precision gives other torques.
  const Scenario& nominal = study.closed_loop->scenarios.front().scenario;
  EXPECT_NE(simulate(setup, nominal, *make_controller(setup, nominal, !kFloatRuntime)).torque_Nm,
            study.closed_loop->scenarios.front().trace.torque_Nm);
}

// P_PARAMS holds the header's own values, then zeros to the runtime's sizes.
TEST(SoftwareInTheLoop, ParamsHoldTheHeaderValues) {
  const mpctune_real kx[] = G(KX), ad[] = G(AD), bd[] = G(BD), ed[] = G(ED), l[] = G(OBSERVER_GAIN);
  const int n = G(N);
  EXPECT_EQ(kGolden.format, MPCTUNE_RT_FORMAT);
  EXPECT_EQ(G(FORMAT), MPCTUNE_RT_FORMAT_VERSION);
  EXPECT_EQ(kGolden.n, n);
  EXPECT_EQ(kGolden.ky, G(KY));
  EXPECT_EQ(kGolden.use_observer, 1);
  EXPECT_EQ(kGolden.sample_time_s, G(SAMPLE_TIME_S));
  EXPECT_EQ(kGolden.torque_min_Nm, -MPCTUNE_RT_NO_LIMIT);
  EXPECT_EQ(kGolden.torque_max_Nm, MPCTUNE_RT_NO_LIMIT);
  EXPECT_EQ(kGolden.torque_rate_max_Nm_per_s, MPCTUNE_RT_NO_LIMIT);
  EXPECT_EQ(kGolden.measured, 0);
  for (const mpctune_real v : kGolden.cm) EXPECT_EQ(v, MPCTUNE_RT_ZERO);
  for (const mpctune_real v : kGolden.estimator_gain) EXPECT_EQ(v, MPCTUNE_RT_ZERO);
  for (const mpctune_real v : kGolden.estimator_start) EXPECT_EQ(v, MPCTUNE_RT_ZERO);
  for (int i = 0; i <= MPCTUNE_RT_MAX_N; ++i) EXPECT_EQ(kGolden.kx[i], i <= n ? kx[i] : MPCTUNE_RT_ZERO) << i;
  for (int i = 0; i < MPCTUNE_RT_MAX_N * MPCTUNE_RT_MAX_N; ++i) {
    EXPECT_EQ(kGolden.ad[i], i < n * n ? ad[i] : MPCTUNE_RT_ZERO) << i;
  }
  for (int i = 0; i < MPCTUNE_RT_MAX_N; ++i) {
    EXPECT_EQ(kGolden.bd[i], i < n ? bd[i] : MPCTUNE_RT_ZERO) << i;
    EXPECT_EQ(kGolden.ed[i], i < n ? ed[i] : MPCTUNE_RT_ZERO) << i;
    EXPECT_EQ(kGolden.observer_gain[i], i < n ? l[i] : MPCTUNE_RT_ZERO) << i;
  }
}

/// Every field of a and b equal.
bool same_params(const mpctune_params& a, const mpctune_params& b) {
  const auto same = [](const auto& x, const auto& y) { return std::equal(std::begin(x), std::end(x), std::begin(y)); };
  return a.format == b.format && a.n == b.n && a.ky == b.ky && a.use_observer == b.use_observer &&
         a.sample_time_s == b.sample_time_s && a.torque_min_Nm == b.torque_min_Nm &&
         a.torque_max_Nm == b.torque_max_Nm && a.torque_rate_max_Nm_per_s == b.torque_rate_max_Nm_per_s &&
         a.measured == b.measured && same(a.kx, b.kx) && same(a.ad, b.ad) && same(a.bd, b.bd) && same(a.ed, b.ed) &&
         same(a.observer_gain, b.observer_gain) && same(a.cm, b.cm) && same(a.estimator_gain, b.estimator_gain) &&
         same(a.estimator_start, b.estimator_start);
}

/// The calibration struct as the ECU reads it, by the runtime's mpctune_load.
mpctune_params loaded_calibration() {
  mpctune_params p{};
  mpctune_load(&p, &G(CALIBRATION));
  return p;
}

// header.storage: calibration: the struct holds what P_PARAMS of the define header holds with
// the header's limits (none: the example has no actuator), field by field, read through volatile.
TEST(SoftwareInTheLoop, CalibrationHoldsTheParams) {
  const mpctune_params p = loaded_calibration();
  EXPECT_EQ(p.format, kGolden.format);
  EXPECT_EQ(p.n, kGolden.n);
  EXPECT_EQ(p.ky, kGolden.ky);
  EXPECT_EQ(p.use_observer, kGolden.use_observer);
  EXPECT_TRUE(same_params(p, kGolden));
  EXPECT_TRUE(std::equal(std::begin(p.kx), std::end(p.kx), std::begin(kGolden.kx)));
  EXPECT_TRUE(std::equal(std::begin(p.ad), std::end(p.ad), std::begin(kGolden.ad)));
  EXPECT_TRUE(std::equal(std::begin(p.bd), std::end(p.bd), std::begin(kGolden.bd)));
  EXPECT_TRUE(std::equal(std::begin(p.ed), std::end(p.ed), std::begin(kGolden.ed)));
  EXPECT_TRUE(std::equal(std::begin(p.observer_gain), std::end(p.observer_gain), std::begin(kGolden.observer_gain)));
  EXPECT_EQ(G(CALIBRATION).kx[0], kGolden.kx[0]) << "the struct itself, not only its copy";
}

// With header.storage: calibration the study's closed loop reads its values with mpctune_load,
// as the ECU does, and is bit for bit the runtime run from the golden calibration struct.
TEST(SoftwareInTheLoop, StudySimulatesTheCalibrationAsWritten) {
  Config c = example_config();
  c.header_calibration = true;
  c.scenarios = scenarios(c);
  const Study study = run_study(StudyCommand::kTune, c, true);
  ASSERT_EQ(study.verdict, Verdict::kPass) << study.failure;
  ASSERT_TRUE(study.artifact && study.artifact->calibration);
  const ClosedLoopSetup setup = closed_loop_setup(c, *study.design, study.mpc->gain);
  for (const ScenarioResult& r : study.closed_loop->scenarios) {
    GoldenRuntime runtime(setup, r.scenario, loaded_calibration());
    Trace golden = simulate(setup, r.scenario, runtime);
    for (double& y : golden.output) y *= 1.0 / kRadPerSecPerRpm;  // as the study reports it
    EXPECT_EQ(golden.torque_Nm, r.trace.torque_Nm) << r.scenario.name;
    EXPECT_EQ(golden.estimate_Nm, r.trace.estimate_Nm) << r.scenario.name;
    EXPECT_EQ(golden.output, r.trace.output) << r.scenario.name;
  }
}

// A plant order the state cannot hold, or parameters of another header format, are refused,
// and a refused state never drives a torque.
TEST(SoftwareInTheLoop, RefusesAnOrderBeyondTheStateAndAnotherFormat) {
  const mpctune_real x[1] = {100};
  mpctune_state state;
  mpctune_params p = kGolden;
  ASSERT_EQ(mpctune_start(&p, &state, x, 0), 0);
  p.n = MPCTUNE_RT_MAX_N + 1;
  EXPECT_EQ(mpctune_start(&p, &state, x, 0), -1);
  EXPECT_EQ(static_cast<double>(mpctune_step(&p, &state, 100, x, 100)), 0.0);
  p = kGolden;
  p.format = static_cast<mpctune_format>(MPCTUNE_RT_FORMAT_VERSION - 1);
  EXPECT_EQ(mpctune_start(&p, &state, x, 0), -1);
  EXPECT_EQ(static_cast<double>(mpctune_step(&p, &state, 100, x, 100)), 0.0);
}

// Bumpless start: started from a running motor, the first torque continues from it.
TEST(SoftwareInTheLoop, BumplessStart) {
  mpctune_state state;
  const mpctune_real speed = 100;
  const mpctune_real x[] = {speed};
  mpctune_start(&kGolden, &state, x, 5);
  const double u = static_cast<double>(mpctune_step(&kGolden, &state, speed, x, speed));
  EXPECT_NEAR(u, 5.0, 1e-5);  // at the target, at rest: no kick
}

// mpctune_start refuses limits and sizes the runtime cannot run with (a NaN among them, which
// passes no comparison); a NaN among a step's inputs holds the torque applied last, and the next
// step with numbers goes on from it.
TEST(SoftwareInTheLoop, StartRefusesWhatTheRuntimeCannotRun) {
  const mpctune_real x[1] = {static_cast<mpctune_real>(300)};
  const mpctune_real nan = std::numeric_limits<mpctune_real>::quiet_NaN();
  mpctune_state s{};
  const auto start = [&](const std::function<void(mpctune_params&)>& change) {
    mpctune_params p = kGolden;
    change(p);
    return mpctune_start(&p, &s, x, MPCTUNE_RT_ZERO);
  };
  EXPECT_EQ(start([](mpctune_params&) {}), 0);
  EXPECT_EQ(start([](mpctune_params& p) {
              p.torque_min_Nm = 5;
              p.torque_max_Nm = 4;
            }),
            -1);
  EXPECT_EQ(start([&](mpctune_params& p) { p.torque_min_Nm = nan; }), -1);
  EXPECT_EQ(start([&](mpctune_params& p) { p.torque_max_Nm = nan; }), -1);
  EXPECT_EQ(start([](mpctune_params& p) { p.sample_time_s = 0; }), -1);
  EXPECT_EQ(start([&](mpctune_params& p) { p.sample_time_s = nan; }), -1);
  EXPECT_EQ(start([](mpctune_params& p) { p.torque_rate_max_Nm_per_s = 0; }), -1);
  EXPECT_EQ(start([&](mpctune_params& p) { p.torque_rate_max_Nm_per_s = nan; }), -1);
  EXPECT_EQ(start([](mpctune_params& p) { p.measured = -1; }), -1);
  EXPECT_EQ(start([](mpctune_params& p) { p.measured = p.n + 1; }), -1);
  EXPECT_EQ(start([](mpctune_params& p) { p.n = MPCTUNE_RT_MAX_N + 1; }), -1);
  EXPECT_EQ(s.n, 0) << "a refused start leaves a state that gives no torque";
  // A NaN speed: the torque applied last is held, then the law goes on from it.
  mpctune_params p = kGolden;
  p.torque_min_Nm = -50;
  p.torque_max_Nm = 50;
  ASSERT_EQ(mpctune_start(&p, &s, x, MPCTUNE_RT_ZERO), 0);
  const mpctune_real w = static_cast<mpctune_real>(118.8);
  const mpctune_real first = mpctune_step(&p, &s, w, x, x[0]);
  const mpctune_real bad[1] = {nan};
  EXPECT_EQ(mpctune_step(&p, &s, w, bad, nan), first);
  const mpctune_real next = mpctune_step(&p, &s, w, x, x[0]);
  EXPECT_TRUE(std::isfinite(static_cast<double>(next)));
  EXPECT_GE(next, p.torque_min_Nm);
  EXPECT_LE(next, p.torque_max_Nm);
}

/// The estimator of docs/header.md ("Format 3") as the document writes it, in double: the prior
/// [x-; d-] = [Ad x + Bd u + Ed d; d], the estimate [x; d] = [x-; d-] + M (z - Cm x-), the law of
/// eq. 12 on the estimate, the compensation Bd^+ Ed d, the start estimate S [z; torque].
struct EstimatorReference {
  Eigen::MatrixXd ad, cm, M, S;
  Eigen::VectorXd bd, ed;
  Eigen::RowVectorXd kx;
  double ky = 0.0;
  Eigen::VectorXd x_prev, prior;
  double d = 0.0, u = 0.0;
  void start(const Eigen::VectorXd& z, double torque) {
    Eigen::VectorXd zu(z.size() + 1);
    zu << z, torque;
    x_prev = prior = S * zu;
    d = 0.0;
    u = torque;
  }
  double step(double w, const Eigen::VectorXd& z, double y) {
    const Eigen::Index n = ad.rows();
    const Eigen::VectorXd innovation = z - cm * prior;
    const Eigen::VectorXd correction = M * innovation;
    const Eigen::VectorXd x = prior + correction.head(n);
    d += correction(n);
    Eigen::VectorXd xt(n + 1);
    xt << x - x_prev, y;
    u += ky * w - kx.dot(xt);
    const double applied = u - bd.dot(ed) / bd.squaredNorm() * d;
    prior = ad * x + bd * applied + ed * d;
    x_prev = x;
    return applied;
  }
};

// With measured outputs the runtime estimates the state and the disturbance as docs/header.md
// writes it: the torque-lag shaft (states speed and air-gap torque) measured by its speed alone,
// under a constant 3 N m load, with a steady-state Kalman gain of the augmented plant. The
// runtime, replaying the speeds of the reference's closed loop, gives its torques (to 1e-10 of
// the peak in double, 1e-4 in float), and the reference's estimate of the load converges to it.
TEST(SoftwareInTheLoop, EstimatorMatchesAnIndependentFilter) {
  const std::string file = "examples/torque_lag_upshift.yaml";
  std::ifstream in(std::string(MPCTUNE_SOURCE_DIR) + "/" + file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const Config c = load_config(file, text.str()).config;
  const Study study = run_study(StudyCommand::kTune, c, false);
  ASSERT_EQ(study.verdict, Verdict::kPass) << study.failure;
  const DiscretePlant& plant = study.design->discrete;
  const Eigen::Index n = plant.order();
  ASSERT_EQ(n, 2);
  // The augmented plant [x; d] and its steady-state Kalman gain (current form), by the Riccati
  // recursion: process noise on the torque and the load, measurement noise on the speed.
  Eigen::MatrixXd Aa = Eigen::MatrixXd::Identity(n + 1, n + 1);
  Aa.topLeftCorner(n, n) = plant.Ad;
  Aa.topRightCorner(n, 1) = plant.Ed;
  Eigen::MatrixXd Ca = Eigen::MatrixXd::Zero(1, n + 1);
  Ca(0, 0) = 1.0;
  const Eigen::MatrixXd Qn = Eigen::Vector3d(1e-4, 1e-2, 1e-2).asDiagonal(), Rn = Eigen::MatrixXd::Constant(1, 1, 1e-4);
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n + 1, n + 1), M;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::MatrixXd prior = Aa * P * Aa.transpose() + Qn;
    M = prior * Ca.transpose() * (Ca * prior * Ca.transpose() + Rn).inverse();
    P = (Eigen::MatrixXd::Identity(n + 1, n + 1) - M * Ca) * prior;
  }
  EstimatorReference ref;
  ref.ad = plant.Ad;
  ref.bd = plant.Bd;
  ref.ed = plant.Ed;
  ref.cm = Ca.leftCols(n);
  ref.M = M;
  ref.S = Eigen::MatrixXd::Identity(n, 2);  // the speed measured, the lag's torque at the start torque
  ref.kx = study.mpc->gain.Kx;
  ref.ky = study.mpc->gain.Ky;
  // The runtime's parameters, the same values in its scalar (the reference takes them back).
  mpctune_params p{};
  p.format = MPCTUNE_RT_FORMAT;
  p.n = static_cast<int>(n);
  p.measured = 1;
  p.use_observer = 1;
  p.sample_time_s = static_cast<mpctune_real>(plant.sample_time_s);
  p.torque_min_Nm = -MPCTUNE_RT_NO_LIMIT;
  p.torque_max_Nm = MPCTUNE_RT_NO_LIMIT;
  p.torque_rate_max_Nm_per_s = MPCTUNE_RT_NO_LIMIT;
  const auto runtime_value = [](double v) { return static_cast<double>(static_cast<mpctune_real>(v)); };
  const auto set = [&](mpctune_real* to, Eigen::MatrixXd& m) {  // row-major, and m made the runtime's
    m = m.unaryExpr(runtime_value).eval();
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      for (Eigen::Index k = 0; k < m.cols(); ++k) to[r * m.cols() + k] = static_cast<mpctune_real>(m(r, k));
  };
  Eigen::MatrixXd kx = ref.kx, ky = Eigen::MatrixXd::Constant(1, 1, ref.ky), bd = ref.bd.transpose(),
                  ed = ref.ed.transpose();
  set(p.kx, kx);
  set(&p.ky, ky);
  set(p.ad, ref.ad);
  set(p.bd, bd);
  set(p.ed, ed);
  set(p.cm, ref.cm);
  set(p.estimator_gain, ref.M);
  set(p.estimator_start, ref.S);
  ref.kx = kx;
  ref.ky = ky(0, 0);
  ref.bd = bd.transpose();
  ref.ed = ed.transpose();
  // The reference's closed loop on the exact discrete plant, from rest at the shift's start.
  const double w = closed_loop_setup(c, *study.design, study.mpc->gain).target_output;
  Eigen::VectorXd x =
      initial_state(c.design.plant, closed_loop_setup(c, *study.design, study.mpc->gain).initial_output);
  const double load = 3.0;
  mpctune_state s{};
  Eigen::VectorXd z(1);
  z(0) = x(0);
  ref.start(z, 0.0);
  const mpctune_real z0[1] = {static_cast<mpctune_real>(z(0))};
  ASSERT_EQ(mpctune_start(&p, &s, z0, MPCTUNE_RT_ZERO), 0);
  double peak = 0.0, error = 0.0;
  std::vector<double> a, b;
  for (int k = 0; k < 300; ++k) {
    z(0) = x(0);
    const mpctune_real zk[1] = {static_cast<mpctune_real>(z(0))};
    const double u = ref.step(w, z, z(0));
    const double v =
        static_cast<double>(mpctune_step(&p, &s, static_cast<mpctune_real>(w), zk, static_cast<mpctune_real>(z(0))));
    peak = std::max(peak, std::abs(u));
    a.push_back(u);
    b.push_back(v);
    x = plant.Ad * x + plant.Bd * u + plant.Ed * (k >= 100 ? load : 0.0);  // the load from 1 s on
  }
  for (std::size_t k = 0; k < a.size(); ++k) error = std::max(error, std::abs(a[k] - b[k]) / peak);
  EXPECT_LE(error, kFloatRuntime ? 1e-4 : 1e-10);
  // With float values the filter's model is the plant rounded to float: A_d off by up to 6e-8,
  // at 300 rad/s 1.8e-5 rad/s a sample that the load estimate absorbs through E_d = 0.52,
  // 3.5e-5 N m. So the bound is 1e-4 N m there, 1e-6 with the exact double values.
  const double bound = kFloatRuntime ? 1e-4 : 1e-6;
  EXPECT_NEAR(ref.d, load, bound) << "the estimate of the load converges to it";
  EXPECT_NEAR(static_cast<double>(s.estimate), load, bound);
  EXPECT_NEAR(x(0), w, 1e-3 * std::abs(w)) << "the loop reaches the target under the load";
  std::cout << "estimator: largest difference of the torque " << error << " of the peak " << peak << " N m\n";
  // More measured outputs than states is refused.
  p.measured = 3;
  EXPECT_EQ(mpctune_start(&p, &s, z0, MPCTUNE_RT_ZERO), -1);
}

#ifndef MPCTUNE_RT_DOUBLE
// A gain schedule (examples/four_shift_schedule.yaml, its golden header): the runtime selects a
// point at the start of each shift with mpctune_select, which copies that point's rows of the
// tables into its mpctune_params (docs/header.md, "Schedules"), and mpctune_start continues
// from the torque the motor applies.
}  // namespace
}  // namespace mpctune
#include "golden/four_shift_schedule.h"
namespace mpctune {
namespace {

const mpctune_real kScheduleKx[FOUR_SHIFT_POINTS][FOUR_SHIFT_NX] = FOUR_SHIFT_KX_TABLE;
const mpctune_real kScheduleKy[FOUR_SHIFT_POINTS] = FOUR_SHIFT_KY_TABLE;
const mpctune_real kScheduleAd[FOUR_SHIFT_POINTS][FOUR_SHIFT_N * FOUR_SHIFT_N] = FOUR_SHIFT_AD_TABLE;
const mpctune_real kScheduleBd[FOUR_SHIFT_POINTS][FOUR_SHIFT_N] = FOUR_SHIFT_BD_TABLE;
const mpctune_real kScheduleEd[FOUR_SHIFT_POINTS][FOUR_SHIFT_N] = FOUR_SHIFT_ED_TABLE;
const mpctune_real kScheduleL[FOUR_SHIFT_POINTS][FOUR_SHIFT_N] = FOUR_SHIFT_L_TABLE;

/// The runtime's selection of `point` into *p, with the golden schedule's tables.
int select_point(mpctune_params* p, int point) {
  return mpctune_select(p, point, FOUR_SHIFT_POINTS, FOUR_SHIFT_N, &kScheduleKx[0][0], kScheduleKy, &kScheduleAd[0][0],
                        &kScheduleBd[0][0], &kScheduleEd[0][0], &kScheduleL[0][0]);
}

/// Point i's parameters as the runtime selects them (the observer as `observer`).
mpctune_params point_params(int i, bool observer) {
  mpctune_params p{};
  p.use_observer = observer ? 1 : 0;
  p.sample_time_s = FOUR_SHIFT_SAMPLE_TIME_S;
  EXPECT_EQ(select_point(&p, i), 0) << i;
  return p;
}

/// Parameters with every field set to something a selection must overwrite or keep.
mpctune_params stale_params() {
  mpctune_params p;
  p.format = static_cast<mpctune_format>(MPCTUNE_RT_FORMAT_VERSION - 1);
  p.n = 7;
  std::fill(std::begin(p.kx), std::end(p.kx), mpctune_real{7});
  p.ky = 7;
  std::fill(std::begin(p.ad), std::end(p.ad), mpctune_real{7});
  std::fill(std::begin(p.bd), std::end(p.bd), mpctune_real{7});
  std::fill(std::begin(p.ed), std::end(p.ed), mpctune_real{7});
  std::fill(std::begin(p.observer_gain), std::end(p.observer_gain), mpctune_real{7});
  std::fill(std::begin(p.cm), std::end(p.cm), mpctune_real{7});
  std::fill(std::begin(p.estimator_gain), std::end(p.estimator_gain), mpctune_real{7});
  std::fill(std::begin(p.estimator_start), std::end(p.estimator_start), mpctune_real{7});
  p.use_observer = 1;
  p.sample_time_s = 7;
  p.torque_min_Nm = -30;
  p.torque_max_Nm = 30;
  p.torque_rate_max_Nm_per_s = 300;
  p.measured = 0;
  return p;
}

// mpctune_select writes the point's rows, zeros after them to the runtime's sizes (as P_PARAMS
// would), the format and the order; the application's observer switch, sample time and limits stay.
// Without L (a schedule without an observer) the gain is all zero.
TEST(SoftwareInTheLoop, ScheduleSelectCopiesThePointsRows) {
  const int n = FOUR_SHIFT_N;
  for (int i = 0; i < FOUR_SHIFT_POINTS; ++i) {
    mpctune_params p = stale_params();
    ASSERT_EQ(select_point(&p, i), 0) << i;
    EXPECT_EQ(p.format, MPCTUNE_RT_FORMAT);
    EXPECT_EQ(p.n, n);
    EXPECT_EQ(p.ky, kScheduleKy[i]);
    EXPECT_EQ(p.use_observer, 1);
    EXPECT_EQ(p.sample_time_s, mpctune_real{7});
    EXPECT_EQ(p.torque_min_Nm, mpctune_real{-30});
    EXPECT_EQ(p.torque_max_Nm, mpctune_real{30});
    EXPECT_EQ(p.torque_rate_max_Nm_per_s, mpctune_real{300});
    for (int k = 0; k <= MPCTUNE_RT_MAX_N; ++k)
      EXPECT_EQ(p.kx[k], k <= n ? kScheduleKx[i][k] : MPCTUNE_RT_ZERO) << i << " " << k;
    for (int k = 0; k < MPCTUNE_RT_MAX_N * MPCTUNE_RT_MAX_N; ++k) {
      EXPECT_EQ(p.ad[k], k < n * n ? kScheduleAd[i][k] : MPCTUNE_RT_ZERO) << i << " " << k;
    }
    for (int k = 0; k < MPCTUNE_RT_MAX_N; ++k) {
      EXPECT_EQ(p.bd[k], k < n ? kScheduleBd[i][k] : MPCTUNE_RT_ZERO) << i << " " << k;
      EXPECT_EQ(p.ed[k], k < n ? kScheduleEd[i][k] : MPCTUNE_RT_ZERO) << i << " " << k;
      EXPECT_EQ(p.observer_gain[k], k < n ? kScheduleL[i][k] : MPCTUNE_RT_ZERO) << i << " " << k;
    }
    ASSERT_EQ(mpctune_select(&p, i, FOUR_SHIFT_POINTS, n, &kScheduleKx[0][0], kScheduleKy, &kScheduleAd[0][0],
                             &kScheduleBd[0][0], &kScheduleEd[0][0], nullptr),
              0)
        << i;
    EXPECT_TRUE(std::all_of(std::begin(p.observer_gain), std::end(p.observer_gain), [](mpctune_real v) {
      return v == MPCTUNE_RT_ZERO;
    })) << i;
    EXPECT_EQ(p.use_observer, 1) << i;
  }
}

// A point outside the tables, an order the runtime cannot hold, or a missing table (any but L)
// is refused with -1, and the parameters stay as they were, field by field.
TEST(SoftwareInTheLoop, ScheduleSelectRefusesABadIndexAndAMissingTable) {
  const mpctune_real* kx = &kScheduleKx[0][0];
  const mpctune_real* ad = &kScheduleAd[0][0];
  const mpctune_real* bd = &kScheduleBd[0][0];
  const mpctune_real* ed = &kScheduleEd[0][0];
  const mpctune_real* l = &kScheduleL[0][0];
  const int points = FOUR_SHIFT_POINTS, n = FOUR_SHIFT_N;
  for (const mpctune_params& before : {stale_params(), point_params(FOUR_SHIFT_POINT_UP_3_5, true)}) {
    mpctune_params p = before;
    EXPECT_EQ(mpctune_select(&p, points, points, n, kx, kScheduleKy, ad, bd, ed, l), -1);
    EXPECT_EQ(mpctune_select(&p, points + 1, points, n, kx, kScheduleKy, ad, bd, ed, l), -1);
    EXPECT_EQ(mpctune_select(&p, -1, points, n, kx, kScheduleKy, ad, bd, ed, l), -1);
    EXPECT_EQ(mpctune_select(&p, 0, 0, n, kx, kScheduleKy, ad, bd, ed, l), -1);
    EXPECT_EQ(mpctune_select(&p, 0, points, 0, kx, kScheduleKy, ad, bd, ed, l), -1);
    EXPECT_EQ(mpctune_select(&p, 0, points, MPCTUNE_RT_MAX_N + 1, kx, kScheduleKy, ad, bd, ed, l), -1);
    EXPECT_EQ(mpctune_select(&p, 0, points, n, nullptr, kScheduleKy, ad, bd, ed, l), -1);
    EXPECT_EQ(mpctune_select(&p, 0, points, n, kx, nullptr, ad, bd, ed, l), -1);
    EXPECT_EQ(mpctune_select(&p, 0, points, n, kx, kScheduleKy, nullptr, bd, ed, l), -1);
    EXPECT_EQ(mpctune_select(&p, 0, points, n, kx, kScheduleKy, ad, nullptr, ed, l), -1);
    EXPECT_EQ(mpctune_select(&p, 0, points, n, kx, kScheduleKy, ad, bd, nullptr, l), -1);
    EXPECT_TRUE(same_params(p, before)) << "a refused selection changed the parameters";
  }
  // The last point is still a point.
  mpctune_params p = stale_params();
  EXPECT_EQ(mpctune_select(&p, points - 1, points, n, kx, kScheduleKy, ad, bd, ed, l), 0);
  EXPECT_EQ(p.ky, kScheduleKy[points - 1]);
}

Config schedule_config() {
  const std::string file = "examples/four_shift_schedule.yaml";
  std::ifstream in(std::string(MPCTUNE_SOURCE_DIR) + "/" + file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return load_config(file, text.str()).config;
}

// Each point's closed loop as the study verified it is the runtime with that point's rows of
// the schedule header, bit for bit.
TEST(SoftwareInTheLoop, ScheduleTablesHoldWhatEachPointVerified) {
  const Config c = schedule_config();
  const std::vector<PointStudy> points = run_schedule(StudyCommand::kTune, c, true);
  ASSERT_EQ(points.size(), static_cast<std::size_t>(FOUR_SHIFT_POINTS));
  EXPECT_EQ(points[FOUR_SHIFT_POINT_DOWN_5_3].name, "down_5_3");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Study& study = points[i].study;
    ASSERT_EQ(study.verdict, Verdict::kPass) << points[i].name << ": " << study.failure;
    const ClosedLoopSetup setup = closed_loop_setup(c.schedule[i].config, *study.design, study.mpc->gain);
    for (const ScenarioResult& r : study.closed_loop->scenarios) {
      GoldenRuntime runtime(setup, r.scenario, point_params(static_cast<int>(i), false));
      Trace golden = simulate(setup, r.scenario, runtime);
      for (double& y : golden.output) y *= 1.0 / kRadPerSecPerRpm;  // as the study reports it
      EXPECT_EQ(golden.torque_Nm, r.trace.torque_Nm) << points[i].name << " " << r.scenario.name;
      EXPECT_EQ(golden.output, r.trace.output) << points[i].name << " " << r.scenario.name;
    }
  }
}

/// One runtime state and one mpctune_params through a sequence of shifts: each start selects
/// the shift's point with mpctune_select and continues from the torque the previous shift left
/// applied.
class ScheduledRuntime final : public Controller {
 public:
  /// The application's own settings, kept by every selection: no observer, no limits.
  ScheduledRuntime() {
    p_.use_observer = 0;
    p_.sample_time_s = FOUR_SHIFT_SAMPLE_TIME_S;
    p_.torque_min_Nm = -MPCTUNE_RT_NO_LIMIT;
    p_.torque_max_Nm = MPCTUNE_RT_NO_LIMIT;
    p_.torque_rate_max_Nm_per_s = MPCTUNE_RT_NO_LIMIT;
  }
  void select(int point, double applied_torque_Nm) {
    ASSERT_EQ(select_point(&p_, point), 0);
    applied_ = applied_torque_Nm;
  }
  void start(const Eigen::VectorXd& x, double /*torque at a de-energized start*/) override {
    x_[0] = static_cast<mpctune_real>(x(0));
    ASSERT_EQ(mpctune_start(&p_, &s_, x_, static_cast<mpctune_real>(applied_)), 0);
  }
  double step(double w, const Eigen::VectorXd& x, double y) override {
    x_[0] = static_cast<mpctune_real>(x(0));
    return static_cast<double>(mpctune_step(&p_, &s_, static_cast<mpctune_real>(w), x_, static_cast<mpctune_real>(y)));
  }
  double estimate() const override { return static_cast<double>(s_.estimate); }
  const mpctune_params& params() const { return p_; }

 private:
  mpctune_params p_{};
  mpctune_state s_{};
  mpctune_real x_[MPCTUNE_RT_MAX_N] = {};
  double applied_ = 0.0;
};

// A sequence of shifts through one header and one runtime state: up 1-3, up 3-5, down 5-3,
// down 3-1. At each start the torque continues from the applied one (the first step adds only
// the law's first increment, Ky w - Kx [0; y], to it), and each shift settles at its target.
TEST(SoftwareInTheLoop, ScheduleRunsASequenceOfShiftsWithoutABump) {
  const Config c = schedule_config();
  const std::vector<PointStudy> points = run_schedule(StudyCommand::kTune, c, false);
  ScheduledRuntime runtime;
  double applied = 0.0;
  Scenario nominal;
  nominal.name = "nominal";
  for (int point :
       {FOUR_SHIFT_POINT_UP_1_3, FOUR_SHIFT_POINT_UP_3_5, FOUR_SHIFT_POINT_DOWN_5_3, FOUR_SHIFT_POINT_DOWN_3_1}) {
    const std::size_t i = static_cast<std::size_t>(point);
    const Study& study = points[i].study;
    ASSERT_EQ(study.verdict, Verdict::kPass) << points[i].name;
    const ClosedLoopSetup setup = closed_loop_setup(c.schedule[i].config, *study.design, study.mpc->gain);
    runtime.select(point, applied);
    const Trace trace = simulate(setup, nominal, runtime);
    const mpctune_params& p = runtime.params();
    const mpctune_real w = static_cast<mpctune_real>(setup.target_output),
                       y = static_cast<mpctune_real>(setup.initial_output);
    const mpctune_real first = static_cast<mpctune_real>(applied) + (p.ky * w - p.kx[FOUR_SHIFT_NX - 1] * y);
    EXPECT_EQ(trace.torque_Nm.front(), static_cast<double>(first)) << points[i].name;
    const StepMetrics m = step_metrics(trace, setup.initial_output, study.spec->settling_band, std::nullopt);
    EXPECT_TRUE(m.settling_time_s.has_value())
        << points[i].name << " does not settle after a start at " << applied << " N m";
    applied = trace.torque_Nm.back();
  }
  EXPECT_NE(applied, 0.0) << "the sequence should carry a torque from shift to shift";
}
#endif

}  // namespace
}  // namespace mpctune
