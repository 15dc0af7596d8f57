// Tuning latency (docs/performance.md). Not part of the test suite: run `make bench`.
#include <benchmark/benchmark.h>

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
    ->Args({50, 1})->Args({200, 1})->Args({10, 3})->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Tune, ipopt, TunerBackend::kIpopt)
    ->Args({50, 1})->Args({200, 1})->Args({10, 3})->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
