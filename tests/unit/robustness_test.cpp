// The robustness study (study/robustness.hpp, docs/design.md §2.12): Monte Carlo reproducible by
// seed, each sample a function of (seed, index) alone, perturbations uniform in the box, the
// order statistics and counts as defined, the corners, the delay, the inertia search's
// boundary, and robustness.require in the verdict.
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

#include "mpctune/config/config.hpp"
#include "mpctune/study/study.hpp"

namespace mpctune {
namespace {

const std::string kPaper = R"(name: robust_test
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec: {overshoot: 0.15, settling_time_s: 0.4, settling_band_rpm: 50, settling_rule: envelope}
mpc: {prediction_horizon: 6, control_horizon: 1}
)";

Study study_of(const std::string& robustness, const std::string& extra = "", StudyCommand command = StudyCommand::kTune,
               bool header = false, int jobs = 1) {
  const LoadedConfig loaded = load_config("robust.yaml", kPaper + extra + "robustness: " + robustness + "\n");
  return run_study(command, loaded.config, header, {}, jobs);
}

/// The shortest text that reads back to `v`.
std::string exact(double v) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, r.ptr);
}

bool same(const RobustRun& a, const RobustRun& b) {
  const bool same_metrics =
      a.metrics.has_value() == b.metrics.has_value() &&
      (!a.metrics || (a.metrics->overshoot == b.metrics->overshoot &&
                      a.metrics->settling_time_s == b.metrics->settling_time_s && a.metrics->iae == b.metrics->iae));
  return a.inertia_scale == b.inertia_scale && a.damping_scale == b.damping_scale && a.noise_seed == b.noise_seed &&
         same_metrics && a.meets_spec == b.meets_spec;
}

const char* kBox = "{samples: 40, seed: 7, inertia: 0.3, damping: 0.5, noise_std: 0.5}";

TEST(Robustness, TheSameSeedGivesTheSameRunsAnotherSeedOthers) {
  const RobustnessReport a = *study_of(kBox).robustness, b = *study_of(kBox).robustness;
  const RobustnessReport c = *study_of("{samples: 40, seed: 8, inertia: 0.3, damping: 0.5, noise_std: 0.5}").robustness;
  ASSERT_EQ(a.samples.size(), 40u);
  int differ = 0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_TRUE(same(a.samples[i], b.samples[i])) << i;
    differ += !same(a.samples[i], c.samples[i]);
  }
  EXPECT_EQ(differ, 40);
}

// On 1, 2 and 3 jobs the study is the same, run by run (the samples and the corners in their
// order), and so are the counts, the order statistics, the inertia search and the failure;
// another seed on 3 jobs gives other runs. A job count below 1 is refused as --jobs.
TEST(Robustness, TheRunsAreTheSameOnAnyNumberOfJobs) {
  const RobustnessReport one = *study_of(kBox, "", StudyCommand::kTune, false, 1).robustness;
  ASSERT_EQ(one.samples.size(), 40u);
  ASSERT_EQ(one.corners.size(), 4u);
  const auto same_runs = [](const std::vector<RobustRun>& a, const std::vector<RobustRun>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!same(a[i], b[i]) || a[i].diverged != b[i].diverged ||
          a[i].metrics.value().peak_torque_Nm != b[i].metrics.value().peak_torque_Nm) {
        return false;
      }
    }
    return true;
  };
  for (int jobs : {2, 3}) {
    const RobustnessReport r = *study_of(kBox, "", StudyCommand::kTune, false, jobs).robustness;
    EXPECT_TRUE(same_runs(r.samples, one.samples)) << jobs;
    EXPECT_TRUE(same_runs(r.corners, one.corners)) << jobs;
    EXPECT_EQ(r.samples_passed, one.samples_passed) << jobs;
    EXPECT_EQ(r.corners_passed, one.corners_passed) << jobs;
    EXPECT_EQ(r.all_statistics->worst_overshoot, one.all_statistics->worst_overshoot) << jobs;
    EXPECT_EQ(r.all_statistics->p95_overshoot, one.all_statistics->p95_overshoot) << jobs;
    EXPECT_EQ(r.all_statistics->p95_settling_time_s, one.all_statistics->p95_settling_time_s) << jobs;
    EXPECT_EQ(r.inertia_error_below, one.inertia_error_below) << jobs;
    EXPECT_EQ(r.inertia_error_above, one.inertia_error_above) << jobs;
    EXPECT_EQ(r.failure, one.failure) << jobs;
  }
  const RobustnessReport other =
      *study_of("{samples: 40, seed: 8, inertia: 0.3, damping: 0.5, noise_std: 0.5}", "", StudyCommand::kTune, false, 3)
           .robustness;
  EXPECT_FALSE(same_runs(other.samples, one.samples));
  for (int bad : {0, -1}) {
    try {
      study_of(kBox, "", StudyCommand::kTune, false, bad);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "--jobs") << bad;
    }
  }
}

// Each sample's numbers follow from (seed, index) alone: the first 10 of 40 samples are the 10
// samples of a run that asks for 10, so any split of the samples over jobs gives the same runs.
TEST(Robustness, ASampleDependsOnlyOnTheSeedAndItsIndex) {
  const RobustnessReport all = *study_of(kBox).robustness;
  const RobustnessReport few =
      *study_of("{samples: 10, seed: 7, inertia: 0.3, damping: 0.5, noise_std: 0.5}").robustness;
  for (std::size_t i = 0; i < few.samples.size(); ++i) EXPECT_TRUE(same(all.samples[i], few.samples[i])) << i;
}

// Uniform in [1 - f, 1 + f]: inside the box, mean 1 and a quarter in each quarter of it, within
// four standard deviations of a binomial count.
TEST(Robustness, PerturbationsAreUniformInTheBox) {
  RobustnessOptions o;
  o.seed = 3;
  o.inertia = 0.2;
  o.damping = 0.6;
  const int n = 20000;
  int quarter[2][4] = {};
  for (int i = 0; i < n; ++i) {
    const RobustRun r = perturbation(o, static_cast<std::uint32_t>(i));
    ASSERT_GE(r.inertia_scale, 0.8);
    ASSERT_LT(r.inertia_scale, 1.2);
    ASSERT_GE(r.damping_scale, 0.4);
    ASSERT_LT(r.damping_scale, 1.6);
    ++quarter[0][static_cast<int>((r.inertia_scale - 0.8) / 0.1)];
    ++quarter[1][static_cast<int>((r.damping_scale - 0.4) / 0.3)];
  }
  const double sd = std::sqrt(n * 0.25 * 0.75);
  for (const auto& axis : quarter) {
    for (int count : axis) EXPECT_NEAR(count, n / 4.0, 4 * sd);
  }
  EXPECT_NE(perturbation(o, 0).noise_seed, perturbation(o, 1).noise_seed);
}

// The counts and the order statistics recomputed from the runs, by their definitions: a run
// meets the spec when it is within the nominal run's allowance; the 95th percentile is the
// ceil(0.95 n)-th smallest.
TEST(Robustness, CountsAndPercentilesFollowFromTheRuns) {
  const Study s = study_of(kBox);
  const RobustnessReport& r = *s.robustness;
  const ClosedLoopReport::Allowed& a = *s.closed_loop->allowed;
  std::vector<double> overshoot, settling;
  int passed = 0;
  for (const RobustRun& run : r.samples) {
    const bool meets = run.metrics.value().overshoot <= a.overshoot + a.overshoot_tolerance &&
                       run.metrics.value().settling_time_s &&
                       *run.metrics.value().settling_time_s <= a.settling_time_s + a.settling_tolerance_s;
    EXPECT_EQ(run.meets_spec, meets);
    passed += meets;
    overshoot.push_back(run.metrics.value().overshoot);
    settling.push_back(run.metrics.value().settling_time_s.value_or(1e300));
  }
  EXPECT_EQ(r.samples_passed, passed);
  EXPECT_GT(passed, 0);
  EXPECT_LT(passed, 40);  // the box is wide enough to fail some
  std::sort(overshoot.begin(), overshoot.end());
  std::sort(settling.begin(), settling.end());
  const std::size_t rank = 38;  // ceil(0.95 * 40)
  EXPECT_EQ(r.sample_statistics->p95_overshoot, overshoot[rank - 1]);
  EXPECT_EQ(r.sample_statistics->worst_overshoot, overshoot.back());
  EXPECT_EQ(r.sample_statistics->p95_settling_time_s.value_or(1e300), settling[rank - 1]);
  ASSERT_EQ(r.corners.size(), 4u);
  EXPECT_GE(r.all_statistics->worst_overshoot, r.sample_statistics->worst_overshoot);
  EXPECT_FALSE(r.failure.empty());
  EXPECT_EQ(s.verdict, Verdict::kPass);  // without require, a report only
}

TEST(Robustness, TheCornersAreTheBoxsVertices) {
  const RobustnessReport r = *study_of("{samples: 0, inertia: 0.25}").robustness;
  ASSERT_EQ(r.corners.size(), 2u);
  EXPECT_EQ(r.corners[0].inertia_scale, 0.75);
  EXPECT_EQ(r.corners[1].inertia_scale, 1.25);
  EXPECT_EQ(r.corners[0].damping_scale, 1.0);
  EXPECT_FALSE(r.sample_statistics.has_value());
  EXPECT_TRUE(study_of("{samples: 0, inertia: 0.25, corners: false}").robustness->corners.empty());
}

// With nothing varied, the one corner is the nominal run itself; one sample of delay changes it.
TEST(Robustness, TheUnperturbedRunIsTheNominalOneAndADelayChangesIt) {
  const Study s = study_of("{samples: 0}");
  ASSERT_EQ(s.robustness->corners.size(), 1u);
  const StepMetrics& nominal = s.closed_loop->scenarios.front().metrics.value();
  EXPECT_EQ(s.robustness->corners[0].metrics.value().overshoot, nominal.overshoot);
  EXPECT_EQ(s.robustness->corners[0].metrics.value().iae, nominal.iae);
  const Study late = study_of("{samples: 0, delay_samples: 1}");
  EXPECT_GT(late.robustness->corners[0].metrics.value().overshoot, nominal.overshoot);
}

// The inertia search returns a boundary: J (1 + d) meets the spec and a little beyond does not,
// checked with the nominal scenario's own inertia_scale (run_closed_loop, not the search).
TEST(Robustness, TheInertiaErrorIsTheBoundaryOfTheSpec) {
  const RobustnessReport r = *study_of("{samples: 0}").robustness;
  ASSERT_TRUE(r.inertia_error_above.has_value());
  ASSERT_GT(*r.inertia_error_above, 0.0);
  ASSERT_LT(*r.inertia_error_above, 0.9);
  const auto meets = [](double scale) {
    const LoadedConfig loaded = load_config(
        "robust.yaml", kPaper + "simulation: {scenarios: [{name: nominal, inertia_scale: " + exact(scale) + "}]}\n");
    return run_study(StudyCommand::kTune, loaded.config, false).verdict == Verdict::kPass;
  };
  EXPECT_TRUE(meets(1.0 + *r.inertia_error_above - 1e-6));
  EXPECT_FALSE(meets(1.0 + *r.inertia_error_above + 1e-6));
}

TEST(Robustness, RequireFailsTheVerdictAndWithholdsTheHeader) {
  const Study loose = study_of(kBox, "", StudyCommand::kTune, true);
  EXPECT_EQ(loose.verdict, Verdict::kPass);
  EXPECT_TRUE(loose.artifact.has_value());
  const Study strict = study_of("{samples: 40, seed: 7, inertia: 0.3, damping: 0.5, noise_std: 0.5, require: true}", "",
                                StudyCommand::kTune, true);
  EXPECT_EQ(strict.verdict, Verdict::kVerificationFailed);
  EXPECT_FALSE(strict.artifact.has_value());
  EXPECT_NE(strict.failure.find("robustness"), std::string::npos) << strict.failure;
  const Study sim = study_of("{samples: 40, seed: 7, inertia: 0.3, require: true}", "", StudyCommand::kSim);
  EXPECT_EQ(sim.verdict, Verdict::kPass);  // sim has no verdict
  EXPECT_TRUE(sim.robustness.has_value());
  // A box the design holds in: require passes.
  EXPECT_EQ(study_of("{samples: 10, inertia: 0.01, require: true}").verdict, Verdict::kPass);
}

// float32 runs the controller in float under a double header: the unperturbed corner then
// differs from the nominal run (in double) only by float's rounding.
TEST(Robustness, Float32RunsTheControllerInFloat) {
  const std::string header = "header: {scalar: double}\n";
  const Study in_double = study_of("{samples: 0}", header);
  const Study in_float = study_of("{samples: 0, float32: true}", header);
  EXPECT_FALSE(in_double.robustness->float_scalar);
  EXPECT_TRUE(in_float.robustness->float_scalar);
  const double nominal = in_double.closed_loop->scenarios.front().metrics.value().iae;
  EXPECT_EQ(in_double.robustness->corners[0].metrics.value().iae, nominal);
  EXPECT_NE(in_float.robustness->corners[0].metrics.value().iae, nominal);
  EXPECT_NEAR(in_float.robustness->corners[0].metrics.value().iae, nominal, 1e-4 * nominal);
}

// verify runs the study too, and require fails it; a model plant runs it without the inertia
// search, with the margins.
TEST(Robustness, VerifyAndModelPlants) {
  const std::string weights =
      "weights: {Q: [0.000688872242, 0.000430162676, 0.000381656864, 0.000427533523, "
      "0.000674662704, 0.0196786802], R: 1}\n";
  const Study verify = study_of("{samples: 20, inertia: 0.3, require: true}", weights, StudyCommand::kVerify);
  EXPECT_EQ(verify.verdict, Verdict::kVerificationFailed) << verify.failure;
  const LoadedConfig model = load_config("model.yaml", R"(name: model
plant: {A: [[-0.0573]], B: [52.08], C: [1], sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
mpc: {prediction_horizon: 6}
robustness: {samples: 5, noise_std: 0.001}
)");
  const Study s = run_study(StudyCommand::kTune, model.config, false);
  ASSERT_TRUE(s.robustness.has_value());
  EXPECT_FALSE(s.robustness->inertia_error_above.has_value());
  EXPECT_TRUE(s.robustness->margins.phase_margin_deg.has_value());
  EXPECT_EQ(s.robustness->samples.size(), 5u);
  EXPECT_EQ(s.robustness->samples[0].inertia_scale, 1.0);
}

}  // namespace
}  // namespace mpctune
