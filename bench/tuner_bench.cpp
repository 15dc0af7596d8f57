// Tuning latency (docs/performance.md). Not part of the test suite: run `make bench`.
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "mpctune/config/config.hpp"
#include "mpctune/core/simulation.hpp"
#include "mpctune/core/units.hpp"
#include "mpctune/study/closed_loop.hpp"
#include "mpctune/study/study.hpp"
#include "mpctune/study/sweep.hpp"
#include "mpctune/tuner/tuner.hpp"

namespace {

using namespace mpctune;

DesignInputs paper_inputs() {
  DesignInputs in;
  in.plant = make_shaft(0.0192, 0.0011);
  in.sample_time_s = 0.01;
  in.spec = Poles{{0.8971, 0.1434}, {0.8971, -0.1434}};
  return in;
}

TunerOptions with(TunerBackend backend) {
  TunerOptions o;
  o.backend = backend;
  return o;
}

// The paper's case as `mpctune tune` runs it: design, weights (balanced), forward check.
void BM_PaperPipeline(benchmark::State& state, TunerBackend backend) {
  const DesignInputs in = paper_inputs();
  for (auto _ : state) {
    const Design d = design(in);
    const TunerResult t = tune_weights(d, 6, 1, with(backend));
    if (t.status != TunerStatus::kExact) state.SkipWithError("not exact");
    benchmark::DoNotOptimize(t.check.gain.Kx.data());
  }
}

// Weights alone at longer prediction horizons (Nc = 1) and for the Nc = 3 NLP.
void BM_Tune(benchmark::State& state, TunerBackend backend) {
  const Design d = design(paper_inputs());
  const int np = static_cast<int>(state.range(0));
  const int nc = static_cast<int>(state.range(1));
  for (auto _ : state) {
    const TunerResult t = tune_weights(d, np, nc, with(backend));
    if (t.status != TunerStatus::kExact) state.SkipWithError("not exact");
    benchmark::DoNotOptimize(t.check.gain.Kx.data());
  }
}

BENCHMARK_CAPTURE(BM_PaperPipeline, nlopt, TunerBackend::kNlopt)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PaperPipeline, ipopt, TunerBackend::kIpopt)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Tune, nlopt, TunerBackend::kNlopt)
    ->Args({50, 1})
    ->Args({200, 1})
    ->Args({10, 3})
    ->Args({20, 3})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Tune, ipopt, TunerBackend::kIpopt)
    ->Args({50, 1})
    ->Args({200, 1})
    ->Args({10, 3})
    ->Args({20, 3})
    ->Unit(benchmark::kMicrosecond);

// The smallest-horizon search for a light shaft (J = 0.05, b = 0.004, T = 5 ms, 8 %/0.25 s/2 %,
// envelope rule), from Np = 2: the simplex probes of N_c = 1 and the centre at the horizon found.
void BM_HorizonSearch(benchmark::State& state) {
  DesignInputs in;
  in.plant = make_shaft(0.05, 0.004);
  in.sample_time_s = 0.005;
  TransientSpec spec;
  spec.overshoot = 0.08;
  spec.settling_time_s = 0.25;
  spec.settling_band = 0.02;
  in.spec = spec;
  const Design d = design(in);
  for (auto _ : state) {
    const TunerResult t = tune_weights(d, 2, 1, TunerOptions{});
    if (!t.min_prediction_horizon) state.SkipWithError("no horizon found");
    const TunerResult at = tune_weights(d, *t.min_prediction_horizon, 1, TunerOptions{});
    if (at.status != TunerStatus::kExact) state.SkipWithError("not exact");
    benchmark::DoNotOptimize(at.check.q.data());
  }
}
BENCHMARK(BM_HorizonSearch)->Unit(benchmark::kMicrosecond);

// Simulation throughput: the paper's scenario set (nominal, disturbed, with the observer),
// 2 s at T = 10 ms integrated exactly over each sample, the MPC the float runtime as in tune;
// items = simulated samples.
void BM_PaperScenarios(benchmark::State& state) {
  const Design d = design(paper_inputs());
  ClosedLoopSetup s;
  s.plant = make_shaft(0.0192, 0.0011);
  s.inertia_kgm2 = 0.0192;
  s.damping_Nms = 0.0011;
  s.discrete = d.discrete;
  s.gain = {d.ackermann.K, d.ackermann.Ky};
  s.observer_gain = Eigen::RowVectorXd::Constant(1, 2.0);
  s.initial_output = 3058.0 * kRadPerSecPerRpm;
  s.target_output = s.initial_output * 10.318 / 27.806;
  Scenario nominal, disturbed, compensated;
  nominal.name = "nominal";
  disturbed.name = "disturbed";
  disturbed.disturbance = Disturbance::paper();
  compensated = disturbed;
  compensated.name = "compensated";
  compensated.observer = true;
  std::int64_t samples = 0;
  for (auto _ : state) {
    for (const Scenario* sc : {&nominal, &disturbed, &compensated}) {
      const Trace t = simulate(s, *sc, *make_controller(s, *sc, true));
      samples += static_cast<std::int64_t>(t.t_s.size());
      benchmark::DoNotOptimize(t.output.data());
    }
  }
  state.SetItemsProcessed(samples);
}
BENCHMARK(BM_PaperScenarios)->Unit(benchmark::kMicrosecond);

// The demo config's text (examples/hdct_1to3_upshift.yaml), read once.
const std::string& demo_text() {
  static const std::string text = [] {
    std::ifstream in(MPCTUNE_SOURCE_DIR "/examples/hdct_1to3_upshift.yaml");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  return text;
}

/// The demo config's overrides for a range: its formula rule (as shipped; 0), the closed_loop rule
/// at its Np = 6 (1), or the closed_loop rule with mpc.prediction_horizon: auto (2: the gentlest
/// design over every Np up to mpc.horizon_bound, then the smallest Np that realizes it).
std::vector<Override> demo_overrides(std::int64_t range) {
  std::vector<Override> set;
  if (range >= 1) set.push_back({"spec.settling_rule", "closed_loop"});
  if (range == 2) set.push_back({"mpc.prediction_horizon", "auto"});
  return set;
}

/// `command` on the demo config with demo_overrides(range): items = studies.
void run_demo(benchmark::State& state, StudyCommand command) {
  const std::vector<Override> set = demo_overrides(state.range(0));
  const Config config = load_config("hdct_1to3_upshift.yaml", demo_text(), set).config;
  for (auto _ : state) {
    const Study study = run_study(command, config, false, Progress());
    if (study.verdict != Verdict::kPass) state.SkipWithError("not a pass");
    benchmark::DoNotOptimize(study.design->ackermann.K.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) == 0 ? "envelope" : state.range(0) == 1 ? "closed_loop Np=6" : "closed_loop auto");
}

// The design alone (discretization, the poles, Ackermann) of the demo config: items = designs.
// With the closed_loop rule this is its whole search, each candidate's gain and predicted step,
// and the simplex's test of which gains the MPC realizes at the demo's Np = 6.
void BM_Design(benchmark::State& state) { run_demo(state, StudyCommand::kDesign); }
BENCHMARK(BM_Design)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The design of the two examples above order 1 on their defaults, where the weights place the
// extra poles: examples/torque_lag_upshift.yaml (range 0: order 2, mpc.prediction_horizon: auto,
// the search over horizons included) and examples/two_inertia_upshift.yaml (range 1: order 3,
// N_p = 25). Each candidate pair costs one linear program (phase I, phase II, a centre) and a
// predicted step: items = designs.
void BM_DesignAboveOrderOne(benchmark::State& state) {
  const char* name = state.range(0) == 0 ? "torque_lag_upshift.yaml" : "two_inertia_upshift.yaml";
  std::ifstream in(std::string(MPCTUNE_SOURCE_DIR "/examples/") + name);
  std::stringstream text;
  text << in.rdbuf();
  const Config config = load_config(name, text.str()).config;
  for (auto _ : state) {
    const Study study = run_study(StudyCommand::kDesign, config, false, Progress());
    if (!study.design || !study.design->closed_loop || !study.design->closed_loop->placed_by_weights) {
      state.SkipWithError("no design placed by the weights");
    }
    benchmark::DoNotOptimize(study.design->ackermann.K.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) == 0 ? "torque_lag auto" : "two_inertia Np=25");
}
BENCHMARK(BM_DesignAboveOrderOne)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The whole chain of `mpctune tune` in-process on the demo config (design, weights, the three
// scenarios in float, verdict), without reading or writing files: items = designs.
void BM_TuneChain(benchmark::State& state) { run_demo(state, StudyCommand::kTune); }
BENCHMARK(BM_TuneChain)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// A sweep of 100 points (overshoot 0.1-0.3 by settling time 0.3-0.5 s, 10 x 10) on the demo
// config with 1 and 2 threads: items = points, wall-clock time (the scaling over cores).
void BM_Sweep(benchmark::State& state) {
  const std::vector<SweepAxis> axes = {parse_sweep_axis("spec.overshoot", "0.1:0.3:10"),
                                       parse_sweep_axis("spec.settling_time_s", "0.3:0.5:10")};
  const int jobs = static_cast<int>(state.range(0));
  std::int64_t points = 0;
  for (auto _ : state) {
    run_sweep("hdct_1to3_upshift.yaml", demo_text(), {}, axes, jobs, [&](const SweepRow& row) {
      benchmark::DoNotOptimize(row.overshoot);
      ++points;
    });
  }
  state.SetItemsProcessed(points);
}
BENCHMARK(BM_Sweep)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// 10 000 points (overshoot 0-0.3 by settling time 0.2-1.2 s, 100 x 100) of the closed_loop rule
// with mpc.prediction_horizon: auto on the demo config, on 2 threads, once: items = points.
void BM_SweepGentlest(benchmark::State& state) {
  const std::vector<SweepAxis> axes = {parse_sweep_axis("spec.overshoot", "0:0.3:100"),
                                       parse_sweep_axis("spec.settling_time_s", "0.2:1.2:100")};
  std::int64_t points = 0;
  for (auto _ : state) {
    run_sweep("hdct_1to3_upshift.yaml", demo_text(), demo_overrides(2), axes, 2, [&](const SweepRow& row) {
      benchmark::DoNotOptimize(row.overshoot);
      ++points;
    });
  }
  state.SetItemsProcessed(points);
}
BENCHMARK(BM_SweepGentlest)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);

// A schedule of N points on the demo config, each with its own inertia (1 000 and 10 000):
// loading it (read_schedule) and tuning every point with the header (run_schedule, 2 threads).
// items = points; linear in N when the time per item stays the same.
std::string schedule_text(std::int64_t points) {
  std::string text = demo_text() + "schedule:\n";
  for (std::int64_t i = 0; i < points; ++i) {
    text += "  - name: p" + std::to_string(i) +
            "\n    plant: {inertia: " + format_number(0.0192 + 1e-7 * static_cast<double>(i)) + "}\n";
  }
  return text;
}

void BM_ScheduleLoad(benchmark::State& state) {
  const std::string text = schedule_text(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(load_config("schedule.yaml", text, {}).config.schedule.size());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_ScheduleLoad)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_ScheduleTune(benchmark::State& state) {
  const Config config = load_config("schedule.yaml", schedule_text(state.range(0)), {}).config;
  for (auto _ : state) benchmark::DoNotOptimize(run_schedule(StudyCommand::kTune, config, true, Progress(), 2).size());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_ScheduleTune)->Arg(1000)->Arg(10000)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
