// libFuzzer harness: the bytes are a config file, run as `mpctune tune CONFIG --header FILE`
// runs it (mpctune::config, mpctune::study, mpctune::codegen): loader, design, weight recovery,
// closed loop, header text.
// Invalid input must end in mpctune::Error; any other exception, a sanitizer report, or a
// header for a run that did not pass is a finding (docs/fuzzing.md).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "mpctune/codegen/header.hpp"
#include "mpctune/config/config.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/study/study.hpp"

namespace {

// Inputs the harness leaves after the loader, to keep the fuzzer fast: long horizons (NLopt
// takes seconds at Np = 200) and long simulations. The loader itself sees every input.
constexpr int kMaxFuzzHorizon = 24;
constexpr double kMaxFuzzSimulatedSamples = 2.0e4;  // duration / T, per scenario

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "mpctune fuzz finding: %s\n", what);
  std::abort();
}

bool fast_enough(const mpctune::Config& c) {
  if (c.prediction_horizon && *c.prediction_horizon > kMaxFuzzHorizon) return false;
  if (c.tuner.max_iterations > 3000) return false;
  const double samples = c.duration_s / c.design.sample_time_s;
  return samples <= kMaxFuzzSimulatedSamples;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::optional<mpctune::LoadedConfig> loaded;
  try {
    loaded = mpctune::load_config("fuzz.yaml", text);
    if (!fast_enough(loaded->config)) return 0;
  } catch (const mpctune::Error& e) {
    if (e.kind() != mpctune::ErrorKind::kInvalidInput) finding("the loader threw an error that is not kInvalidInput");
    return 0;
  }
  mpctune::Study study;
  std::string header;
  try {
    study = mpctune::run_study(mpctune::StudyCommand::kTune, loaded->config, true);
    if (study.artifact) header = mpctune::render_header(*study.artifact, {"fuzz.yaml", text, "fuzz_gains.h", {}});
  } catch (const mpctune::Error&) {
    return 0;  // invalid input (or a core refusal), reported with its message
  }
  // What reaches an ECU: a header only for a pass, from exact weights, with finite gains.
  if (!header.empty()) {
    if (study.verdict != mpctune::Verdict::kPass || !study.failure.empty())
      finding("a header for a run that did not pass");
    if (!study.tuning || study.tuning->status != mpctune::TunerStatus::kExact)
      finding("a header without exact weights");
    if (!study.mpc || !(study.mpc->pole_distance <= study.config->pole_tolerance)) finding("a header whose poles miss");
    if (!study.mpc->gain.Kx.allFinite() || !std::isfinite(study.mpc->gain.Ky))
      finding("a header with a non-finite gain");
  }
  if (study.verdict == mpctune::Verdict::kPass && !study.failure.empty()) finding("a pass with a failure");
  if (study.verdict != mpctune::Verdict::kPass && study.failure.empty()) finding("a failure without a reason");
  return 0;
}
