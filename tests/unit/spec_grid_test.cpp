// Specs that hold by construction (settling_rule: closed_loop, the default): over a grid of
// specs on three plants, tune either passes with no tolerance at all (verify tolerances 0), or
// refuses the spec as infeasible, and then a search written here, apart from the rule, finds no
// design that meets it either: it tries a grid of dominant pole pairs of its own (complex pairs
// by radius and angle, and real pairs), each given to tune as spec.poles with the horizon on
// auto, and judges each by the same tune run with no tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "mpctune/config/config.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/units.hpp"
#include "mpctune/study/study.hpp"

namespace mpctune {
namespace {

struct PlantCase {
  const char* name;
  const char* plant;  // the plant: section
  int order;
  double pole;        // the plant's other open-loop pole (order 2), kept as the extra pole
  double sample_time_s;
};

const PlantCase kPlants[] = {
    {"paper_shaft", "plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}\n", 1, 0.0, 0.01},
    {"heavy_shaft", "plant: {inertia: 0.1, damping: 0.01, sample_time_s: 0.02}\n", 1, 0.0, 0.02},
    {"torque_lag",
     "plant:\n  A: [[-0.057291666666666664, 52.083333333333336], [0.0, -200.0]]\n  B: [0.0, 200.0]\n"
     "  C: [1.0, 0.0]\n  E: [52.083333333333336, 0.0]\n  sample_time_s: 0.01\n",
     2, std::exp(-2.0), 0.01},
};

std::string config_text(const PlantCase& p, const std::string& spec) {
  return std::string("name: grid\n") + p.plant +
         "shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}\n"
         "spec:\n" + spec +
         "mpc: {prediction_horizon: auto, control_horizon: 1}\n"
         "verify: {overshoot_tolerance: 0, settling_tolerance_s: 0}\nheader: {scalar: double}\n";
}

Study tune(const std::string& text) {
  return run_study(StudyCommand::kTune, load_config("grid.yaml", text).config, false);
}

std::string number(double v) { return format_number(v); }

/// The independent search: some pole pair of this grid whose tune passes with no tolerance.
bool some_pair_meets(const PlantCase& p, double overshoot, double settling_s, double band) {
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
  const std::string limits = "  overshoot: " + number(overshoot) + "\n  settling_time_s: " + number(settling_s) +
                             "\n  settling_band: " + number(band) + "\n";
  for (const auto& [a, b] : pairs) {
    std::string poles = "[[" + number(a.real()) + ", " + number(a.imag()) + "], [" + number(b.real()) + ", " +
                        number(b.imag()) + "]";
    if (p.order == 2) poles += ", [" + number(p.pole) + ", 0]";
    poles += "]";  // spec.poles lists all n + 1: the pair, and the plant's other pole
    const std::string text = config_text(p, "  poles: " + poles + "\n");
    Config c = load_config("grid.yaml", text).config;
    const Study s = run_study(StudyCommand::kTune, c, false);
    if (s.verdict != Verdict::kPass || !s.closed_loop) continue;
    const StepMetrics& m = s.closed_loop->scenarios.front().metrics;
    // spec.poles carries no transient spec, so judge here against the one asked, as verify does.
    if (m.overshoot <= overshoot && m.settling_time_s && *m.settling_time_s <= settling_s) {
      // The band: recompute the settling time with the spec's band from the trace.
      const ScenarioResult& r = s.closed_loop->scenarios.front();
      const StepMetrics banded = step_metrics(r.trace, r.trace.output.front(), band, std::nullopt);
      if (banded.overshoot <= overshoot && banded.settling_time_s && *banded.settling_time_s <= settling_s) return true;
    }
  }
  return false;
}

TEST(SpecGrid, EverySpecPassesWithNoToleranceOrNoDesignMeetsIt) {
  int passed = 0, refused = 0;
  for (const PlantCase& p : kPlants) {
    const double T = p.sample_time_s;
    for (const double overshoot : {0.05, 0.15, 0.3}) {  // 0: see docs/theory.md §4, the closed-loop rule
      for (const int samples : {5, 20, 100}) {
        for (const double band : {0.01, 0.05}) {
          const double ts = samples * T;
          const std::string spec = "  overshoot: " + number(overshoot) + "\n  settling_time_s: " + number(ts) +
                                   "\n  settling_band: " + number(band) + "\n";
          const std::string what = std::string(p.name) + " overshoot " + number(overshoot) + ", " +
                                   std::to_string(samples) + " samples, band " + number(band);
          const Study s = tune(config_text(p, spec));
          if (s.verdict == Verdict::kPass) {
            const StepMetrics& m = s.closed_loop->scenarios.front().metrics;
            EXPECT_LE(m.overshoot, overshoot) << what;
            ASSERT_TRUE(m.settling_time_s) << what;
            EXPECT_LE(*m.settling_time_s, ts) << what;
            ++passed;
            continue;
          }
          EXPECT_EQ(s.verdict, Verdict::kInfeasible) << what << ": " << s.failure;
          EXPECT_FALSE(s.failure.empty()) << what;
          EXPECT_FALSE(some_pair_meets(p, overshoot, ts, band)) << what << " was refused (" << s.failure
                                                               << "), but a pole pair of the test's own grid meets it";
          ++refused;
        }
      }
    }
  }
  RecordProperty("passed", passed);
  RecordProperty("refused", refused);
  EXPECT_GT(passed, 0);
}

}  // namespace
}  // namespace mpctune
