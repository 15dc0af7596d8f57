// libFuzzer harness: the bytes are a config file, run as `mpctune tune CONFIG --header FILE`
// runs it (cli/pipeline.hpp): loader, design, weight recovery, closed loop, header text.
// Invalid input must end in mpctune::Error; any other exception, a sanitizer report, or a
// header for a run that did not pass is a finding (docs/fuzzing.md).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "config.hpp"
#include "mpctune/core/error.hpp"
#include "pipeline.hpp"

namespace {

// Inputs the harness leaves after the loader, to keep the fuzzer fast: long horizons (NLopt
// takes seconds at Np = 200) and long simulations. The loader itself sees every input.
constexpr int kMaxFuzzHorizon = 24;
constexpr double kMaxFuzzSimulatedSamples = 2.0e4;  // duration / T * substeps, per scenario

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "mpctune fuzz finding: %s\n", what);
  std::abort();
}

bool fast_enough(const mpctune::cli::Config& c) {
  if (c.prediction_horizon && *c.prediction_horizon > kMaxFuzzHorizon) return false;
  if (c.tuner.max_iterations > 3000) return false;
  const double samples = c.duration_s / c.design.sample_time_s * c.substeps;
  return samples <= kMaxFuzzSimulatedSamples;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    mpctune::cli::YamlReader reader("fuzz.yaml");
    const mpctune::cli::Config config = mpctune::cli::parse_config(text, reader);
    if (!fast_enough(config)) return 0;
  } catch (const mpctune::Error& e) {
    if (e.kind() != mpctune::ErrorKind::kInvalidInput) finding("the loader threw an error that is not kInvalidInput");
    return 0;
  }
  mpctune::cli::Report report;
  report.command = "tune";
  try {
    mpctune::cli::run_pipeline("fuzz.yaml", text, true, report);
  } catch (const mpctune::Error&) {
    return 0;  // invalid input (or a core refusal), reported with its message
  }
  // What reaches an ECU: a header only for a pass, from exact weights, with finite gains.
  if (!report.header_text.empty()) {
    if (report.exit_code != 0 || !report.failure.empty()) finding("a header for a run that did not pass");
    if (!report.tuning || report.tuning->status != mpctune::TunerStatus::kExact) finding("a header without exact weights");
    if (!report.mpc || !(report.mpc->pole_distance <= report.config->pole_tolerance)) finding("a header whose poles miss");
    if (!report.mpc->gain.Kx.allFinite() || !std::isfinite(report.mpc->gain.Ky)) finding("a header with a non-finite gain");
  }
  if (report.exit_code == 0 && !report.failure.empty()) finding("exit 0 with a failure");
  if (report.exit_code != 0 && report.failure.empty()) finding("a failure exit without a reason");
  return 0;
}
