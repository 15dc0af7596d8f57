// The mpctune executable as a user runs it: exit codes (docs/design.md §4), reports, JSON and the
// corpus of bad configs in tests/bad_configs/ (each file's first line says what it expects).
#include <gtest/gtest.h>

#include <charconv>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "run_mpctune.hpp"

namespace {

namespace fs = std::filesystem;

using mpctune_test::RunResult;
using mpctune_test::slurp;

const fs::path kSource = MPCTUNE_SOURCE_DIR;

fs::path scratch_dir() {
  const fs::path dir = fs::temp_directory_path() / ("mpctune_cli_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

/// The shortest text that reads back to `v` (as a config reads it).
std::string format_double(double v) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, r.ptr);
}

/// `c` as the character reference PLplot's SVG device writes ("&#x61;" for 'a').
std::string fmt_hex(unsigned char c) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "&#x%x;", static_cast<unsigned>(c));
  return buffer;
}

/// Runs mpctune with `args` (a shell-quoted string) from the source folder, with `env`
/// (e.g. "LC_ALL=de_DE.UTF-8") added to its environment.
RunResult mpctune(const std::string& args, const std::string& env = "") {
  static const fs::path dir = scratch_dir();
  return mpctune_test::run_mpctune(dir, args, env);
}

TEST(Cli, DesignOfThePaperExample) {
  const RunResult r = mpctune("design examples/hdct_1to3_upshift.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("poles        0.902395 ± 0.137397i"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("verdict      pass"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

// Every metric of the report carries its unit, with or without a shift: rpm with one, the
// shaft's rad/s without, and the model's output units for a model.
TEST(Cli, ReportMetricsCarryTheirUnits) {
  const fs::path dir = scratch_dir();
  const std::string shaft =
      "name: no_shift\nplant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}\n"
      "spec: {overshoot: 0.15, settling_time_s: 0.4}\nstep: {initial: 0, target: 100}\n";
  const std::string model =
      "name: no_shift\nplant: {A: [[-0.0573]], B: [52.08], C: [1], sample_time_s: 0.01}\n"
      "spec: {overshoot: 0.15, settling_time_s: 0.4}\n";
  struct Case {
    std::string text, iae;
  };
  for (const Case& c : {Case{shaft, " rad/s s,"}, Case{model, " output units s,"}}) {
    std::ofstream(dir / "no_shift.yaml") << c.text;
    const RunResult r = mpctune("sim '" + (dir / "no_shift.yaml").string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string unit = c.iae.substr(1, c.iae.size() - 4);  // "rad/s" or "output units"
    const std::size_t at = r.out.find("nominal: ");
    ASSERT_NE(at, std::string::npos) << r.out;
    const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
    EXPECT_NE(line.find(" of the step, settling "), std::string::npos) << line;
    EXPECT_NE(line.find(c.iae), std::string::npos) << line;
    EXPECT_EQ(line.substr(line.size() - unit.size() - 1), " " + unit) << "the ripple's unit ends the line: " << line;
  }
  const RunResult shifted = mpctune("sim examples/hdct_1to3_upshift.yaml");
  EXPECT_NE(shifted.out.find("IAE 184.2 rpm s, in sync from 0.32 s, ripple 0.168 rpm\n"), std::string::npos)
      << shifted.out;
}

// The README shows the demo's reports (the paper's design, and the default rule's beside it);
// each must be what the command prints.
TEST(Cli, ReadmeShowsTheRealOutput) {
  const std::string readme = slurp(kSource / "README.md");
  for (const std::string args : {"tune examples/hdct_1to3_upshift.yaml",
                                 "tune examples/hdct_1to3_upshift.yaml --set spec.settling_rule=closed_loop "
                                 "--set mpc.prediction_horizon=auto"}) {
    const std::string prompt = "$ mpctune " + args + "\n";
    const std::size_t begin = readme.find(prompt);
    ASSERT_NE(begin, std::string::npos) << args;
    const std::size_t end = readme.find("```", begin);
    const std::string shown = readme.substr(begin + prompt.size(), end - begin - prompt.size());
    const RunResult r = mpctune(args);
    EXPECT_EQ(r.exit_code, 0) << args;
    EXPECT_EQ(shown, r.out) << args;
  }
}

TEST(Cli, JsonHasTheKeysOfTheDesign) {
  const RunResult r = mpctune("design examples/hdct_1to3_upshift.yaml --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* key :
       {"\"tool\"", "\"version\"", "\"name\": \"hdct_sync\"", "\"exit_code\": 0", "\"verdict\": \"pass\"",
        "\"sample_time_s\": 0.01", "\"Ad\"", "\"Bd\"", "\"Ed\"", "\"Cd\"", "\"zeta\"", "\"omega_n\"", "\"poles\"",
        "\"Kx\"", "\"Ky\"", "\"weights\": null", "\"mpc\": null"}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
  }
  EXPECT_EQ(r.out.find("mpctune 0.1.0 design"), std::string::npos) << "text report mixed into JSON";
}

TEST(Cli, JsonFileIsWrittenAndDeterministic) {
  const fs::path dir = scratch_dir();
  const RunResult a = mpctune("design examples/hdct_1to3_upshift.yaml --json '" + (dir / "a.json").string() + "'");
  const RunResult b = mpctune("design examples/hdct_1to3_upshift.yaml --json '" + (dir / "b.json").string() + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(slurp(dir / "a.json"), slurp(dir / "b.json"));
  EXPECT_EQ(a.out, b.out);
}

// mpctune never reads the locale: a German locale (decimal comma) changes no byte.
TEST(Cli, OutputDoesNotDependOnTheLocale) {
  const RunResult plain = mpctune("tune examples/hdct_1to3_upshift.yaml --json -");
  const RunResult german =
      mpctune("tune examples/hdct_1to3_upshift.yaml --json -", "LC_ALL=de_DE.UTF-8 LANG=de_DE.UTF-8");
  ASSERT_EQ(plain.exit_code, 0);
  EXPECT_EQ(plain.out, german.out);
}

TEST(Cli, VerifyTable2ReportsTheTruthWithExit5) {
  const RunResult r = mpctune("verify examples/paper_table2.yaml --json -");
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_NE(r.out.find("\"verdict\": \"fail\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"exit_code\": 5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"closed_loop_poles\""), std::string::npos) << r.out;
}

/// A copy of an example with `from` replaced by `to` (which must occur), in the scratch folder.
fs::path variant(const char* example, const std::string& from, const std::string& to, const std::string& name) {
  std::string text = slurp(kSource / "examples" / example);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const fs::path path = scratch_dir() / name;
  std::ofstream(path) << text;
  return path;
}

// The pass path of verify: the same weights against a tolerance they meet (0.0184 < 0.02).
TEST(Cli, VerifyPassesWithinAWiderTolerance) {
  const fs::path config = variant("paper_table2.yaml", "pole_tolerance: 1.0e-3", "pole_tolerance: 0.02", "wide.yaml");
  const RunResult r = mpctune("verify '" + config.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("verdict      pass"), std::string::npos) << r.out;
}

TEST(Cli, TuneThePaperExample) {
  const RunResult r = mpctune("tune examples/hdct_1to3_upshift.yaml --json -");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* key : {"\"status\": \"exact\"", "\"backend\": \"nlopt\"", "\"centred\": true",
                          "\"min_prediction_horizon\": null", "\"prediction_horizon\": 6", "\"verdict\": \"pass\""}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
  }
}

// A third-order model given as A, B, C, E: all four poles placed and the weights exact.
TEST(Cli, TuneTheThirdOrderExample) {
  const RunResult r = mpctune("tune examples/two_inertia_upshift.yaml --json -");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"order\": 3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"status\": \"exact\""), std::string::npos) << r.out;
}

// With the envelope formula the torsional mode keeps its light damping (the plant's own poles):
// the weights are exact, but the simulated shift misses the spec, so tune exits 5 and says why.
TEST(Cli, TuneExits5WhenTheSimulationMissesTheSpec) {
  const fs::path config = variant("two_inertia_upshift.yaml", "  settling_band_rpm: 50\n",
                                  "  settling_band_rpm: 50\n  settling_rule: envelope\n", "ringing.yaml");
  const RunResult r = mpctune("tune '" + config.string() + "' --json -");
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_NE(r.out.find("\"status\": \"exact\""), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("the nominal closed loop misses the spec"), std::string::npos) << r.err;
}

// The motor's torque limit in the nominal run makes the spec unreachable: exit 5.
TEST(Cli, TuneExits5UnderATorqueLimit) {
  const fs::path config =
      variant("hdct_1to3_upshift.yaml", "{name: nominal}", "{name: nominal, torque_limit_Nm: 15}", "limited.yaml");
  const RunResult r = mpctune("tune '" + config.string() + "'");
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_NE(r.err.find("settling time 0.43 s"), std::string::npos) << r.err;
}

TEST(Cli, SimWritesCsvAndPlots) {
  const fs::path dir = scratch_dir();
  for (const char* ext : {"svg", "png"}) {
    const fs::path plot = dir / (std::string("sim.") + ext), csv = dir / "sim.csv";
    fs::remove(plot);
    const RunResult r =
        mpctune("sim examples/hdct_1to3_upshift.yaml --csv '" + csv.string() + "' --plot '" + plot.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;  // PLplot says nothing
    ASSERT_TRUE(fs::exists(plot));
    EXPECT_GT(fs::file_size(plot), 20000u) << ext;
    const std::string text = slurp(csv);
    EXPECT_EQ(text.rfind("scenario,t_s,speed_rpm,target_rpm,torque_Nm,disturbance_Nm,estimate_Nm\n", 0), 0u);
    EXPECT_NE(text.find("\ncompensated,2,"), std::string::npos);  // the last sample of the last run
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 3 * 201);
  }
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << "left behind: " << entry.path();
  }
}

nlohmann::json scenario(const nlohmann::json& report, const std::string& name) {
  for (const auto& s : report["simulation"]["scenarios"]) {
    if (s["name"] == name) return s;
  }
  ADD_FAILURE() << "no scenario " << name;
  return {};
}

// Fig. 5: with the paper's disturbance the observer cuts the ripple after settling, more at
// L = 2 than at L = 0.5, and brings the shift into the 50 rpm window soon after 0.4 s.
TEST(Cli, ObserverSuppressesTheRipple) {
  const RunResult r = mpctune("sim examples/paper_fig5.yaml --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double plain = scenario(j, "disturbed")["ripple"], low = scenario(j, "observer_L0_5")["ripple"],
               high = scenario(j, "observer_L2")["ripple"];
  EXPECT_GT(plain, 100.0);  // wider than the +-50 rpm window
  EXPECT_LT(low, 0.7 * plain);
  EXPECT_LT(high, 0.5 * low);
  EXPECT_LT(scenario(j, "observer_L2")["sync_time_s"].get<double>(), 0.5);
  EXPECT_EQ(j["simulation"]["scenarios"][0]["name"], "nominal");
}

// The disturbance-error bound of each observer run, eps / (1 - |1 - L Ed|) with eps the
// largest change of d(kT) in the run: eq. 22 over 2 s changes by up to 1.4209 N m per sample
// (tests/reference/theory_checks.py), so 5.46 N m at L = 0.5 (L Ed < 1, eq. 20's eps / (L Ed))
// and 1.48 N m at L = 2 (L Ed > 1, where eq. 20 would give 1.36 N m). None for runs without it.
TEST(Cli, ReportsTheDisturbanceErrorBound) {
  const RunResult r = mpctune("sim examples/paper_fig5.yaml --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double Ed = j["plant"]["Ed"][0];
  for (const auto& [name, L] : {std::pair<const char*, double>{"observer_L0_5", 0.5}, {"observer_L2", 2.0}}) {
    const auto s = scenario(j, name);
    const double eps = s["max_disturbance_change_Nm"];
    EXPECT_NEAR(eps, 1.4209, 5e-5) << name;
    EXPECT_NEAR(s["disturbance_error_bound_Nm"].get<double>(), eps / (1.0 - std::abs(1.0 - L * Ed)), 1e-12) << name;
  }
  EXPECT_NEAR(scenario(j, "observer_L0_5")["disturbance_error_bound_Nm"].get<double>(), 5.4579, 5e-5);
  EXPECT_NEAR(scenario(j, "observer_L2")["disturbance_error_bound_Nm"].get<double>(), 1.4822, 5e-5);
  for (const char* name : {"nominal", "disturbed"}) {
    EXPECT_TRUE(scenario(j, name)["disturbance_error_bound_Nm"].is_null()) << name;
    EXPECT_TRUE(scenario(j, name)["max_disturbance_change_Nm"].is_null()) << name;
  }
  const RunResult text = mpctune("sim examples/paper_fig5.yaml");
  EXPECT_NE(text.out.find("observer_L2: fail, overshoot 0.1479 of the step, settling 0.43 s"), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find(", disturbance-error bound 1.48 N m\n"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("eq. 20"), std::string::npos) << text.out;
}

// Fig. 8: both PI baselines synchronize far later than the MPC with the observer.
TEST(Cli, PiBaselinesAreSlower) {
  const RunResult r = mpctune("sim examples/paper_fig8.yaml --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double mpc = scenario(j, "mpc_observer")["sync_time_s"];
  for (const char* pi : {"pi_1", "pi_2"}) {
    const auto s = scenario(j, pi);
    EXPECT_TRUE(s["sync_time_s"].is_null() || s["sync_time_s"].get<double>() > mpc + 1.0) << pi;
  }
}

// Mismatch and noise run from the config, and the same seed gives the same bytes.
TEST(Cli, MismatchAndNoiseScenarios) {
  const fs::path config = variant("hdct_1to3_upshift.yaml", "    - {name: nominal}",
                                  "    - {name: nominal}\n    - {name: heavy, inertia_scale: 1.3, damping_scale: 2}\n"
                                  "    - {name: noisy, noise_std: 2.0, noise_seed: 3}",
                                  "robust.yaml");
  const RunResult a = mpctune("sim '" + config.string() + "' --csv -");
  const RunResult b = mpctune("sim '" + config.string() + "' --csv -");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.out.find("\nheavy,"), std::string::npos);
  EXPECT_NE(a.out.find("\nnoisy,"), std::string::npos);
  EXPECT_EQ(a.out, b.out);
}

// Output options are checked before any work, so a bad one leaves nothing behind (not even the
// JSON error: the options themselves are what is wrong).
TEST(Cli, BadOutputOptionsAreUsageErrors) {
  const fs::path json = scratch_dir() / "early.json";
  fs::remove(json);
  const RunResult gif = mpctune("sim examples/hdct_1to3_upshift.yaml --json '" + json.string() + "' --plot out.gif");
  EXPECT_EQ(gif.exit_code, 2) << gif.err;
  EXPECT_NE(gif.err.find(".svg or .png"), std::string::npos) << gif.err;
  const RunResult both = mpctune("sim examples/hdct_1to3_upshift.yaml --json - --csv -");
  EXPECT_EQ(both.exit_code, 2) << both.err;
  EXPECT_FALSE(fs::exists(json));
}

// A figure that cannot be written: exit 6, and neither the JSON nor a temporary file is left.
TEST(Cli, UnwritablePlotExits6AndWritesNoReport) {
  const fs::path json = scratch_dir() / "late.json";
  fs::remove(json);
  const RunResult r =
      mpctune("sim examples/hdct_1to3_upshift.yaml --json '" + json.string() + "' --plot /nonexistent/dir/figure.svg");
  EXPECT_EQ(r.exit_code, 6) << r.err;
  EXPECT_EQ(r.err.find("PLPLOT"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(json));
}

// A folder, as the config file or on standard input, is a read error that says so (it opens as
// a stream that reads nothing, which the parser would call an empty config).
TEST(Cli, AFolderIsNotAConfig) {
  const RunResult file = mpctune("design examples");
  EXPECT_EQ(file.exit_code, 2);
  EXPECT_EQ(file.err, "mpctune: error: examples: it is a folder; expected a config file\n");
  const RunResult in = mpctune("design - < examples");
  EXPECT_EQ(in.exit_code, 2);
  EXPECT_EQ(in.err, "mpctune: error: <stdin>: standard input is a folder; expected a config file\n");
}

// A scenario that diverges is a result: the others are still reported, and sim exits 0.
TEST(Cli, DivergingScenarioIsReportedNotFatal) {
  const fs::path config =
      variant("hdct_1to3_upshift.yaml", "    - {name: nominal}",
              "    - {name: nominal}\n    - {name: hot, controller: {pi: {kp: 100, ki: 0}}}", "hot.yaml");
  const RunResult r = mpctune("sim '" + config.string() + "' --json -");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(scenario(j, "hot")["diverged_at_s"].is_number());
  EXPECT_TRUE(scenario(j, "nominal")["diverged_at_s"].is_null());
  EXPECT_FALSE(scenario(j, "hot")["pass"].get<bool>());
  // A partial run measures nothing: every metric is null (a settling time of 0 would be a lie),
  // and the text says so beside the time it diverged.
  for (const char* metric :
       {"overshoot", "settling_time_s", "rise_time_s", "peak_torque_Nm", "iae", "sync_time_s", "ripple"}) {
    EXPECT_TRUE(scenario(j, "hot")[metric].is_null()) << metric;
    EXPECT_FALSE(scenario(j, "nominal")[metric].is_null()) << metric;
  }
  const RunResult text = mpctune("sim '" + config.string() + "'");
  EXPECT_NE(text.out.find("hot: fail, DIVERGED at "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find(" s, so no metrics\n"), std::string::npos) << text.out;
}

// At N_c = 1 the centre is mpctune's own computation: the backend does not change a bit of
// it, and the report says how it was found and that the project's KKT check passed.
TEST(Cli, TuneWithIpoptGivesTheSameCentre) {
  const fs::path ipopt = variant("hdct_1to3_upshift.yaml", "mpc:", "tuner: {backend: ipopt}\nmpc:", "ipopt.yaml");
  const fs::path nlopt = variant("hdct_1to3_upshift.yaml", "mpc:", "tuner: {backend: nlopt}\nmpc:", "nlopt.yaml");
  const RunResult a = mpctune("tune '" + ipopt.string() + "' --json -");
  const RunResult b = mpctune("tune '" + nlopt.string() + "' --json -");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["weights"]["Q"], jb["weights"]["Q"]);
  EXPECT_EQ(ja["mpc"]["Kx"], jb["mpc"]["Kx"]);
  EXPECT_EQ(ja["weights"]["method"], "newton");
  EXPECT_TRUE(ja["weights"]["centred"].get<bool>());
  EXPECT_TRUE(ja["weights"]["solver_status"].is_null()) << "no backend solve was needed";
  const RunResult text = mpctune("tune '" + ipopt.string() + "'");
  EXPECT_NE(text.out.find("tuner        balanced: exact, the analytic centre by mpctune's Newton method"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("certified by mpctune's own KKT check"), std::string::npos) << text.out;
}

// At Np = 5 the paper's poles are out of reach: exit 3, and the smallest horizon is named.
// (The demo config: the Table 2 example's weights are for Np = 6, and tune checks them.)
TEST(Cli, TuneBelowTheSmallestHorizonExits3) {
  const fs::path config =
      variant("hdct_1to3_upshift.yaml", "prediction_horizon: 6", "prediction_horizon: 5", "np5.yaml");
  const RunResult r = mpctune("tune '" + config.string() + "' --json -");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.out.find("\"min_prediction_horizon\": 6"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"status\": \"unreachable\""), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("smallest prediction horizon that reaches it is 6"), std::string::npos) << r.err;
}

// Each solver outcome that is not an exact match, forced on both backends: its named status
// in the JSON report, its exit code, and no header (docs/design.md §4). NaN inside a solver and
// NLopt's round-off stop are forced on the backends themselves (Backends.* in tuner_test).
TEST(Cli, SolverFaultsAreNamedStatusesAndWriteNoHeader) {
  struct Case {
    const char* tuner;
    const char* from;
    const char* to;
    int exit_code;
    const char* status;
    const char* solver_status;
  };
  const Case cases[] = {
      {"{backend: ipopt, max_iterations: 1}", "", "", 4, "iteration_limit", "Maximum_Iterations_Exceeded"},
      {"{backend: nlopt, max_iterations: 1}", "", "", 4, "iteration_limit", "NLOPT_MAXEVAL_REACHED"},
      {"{backend: ipopt}", "prediction_horizon: 6", "prediction_horizon: 5", 3, "unreachable", ""},
      {"{backend: nlopt}", "prediction_horizon: 6", "prediction_horizon: 5", 3, "unreachable", ""},
  };
  for (const Case& c : cases) {
    fs::path config =
        variant("hdct_1to3_upshift.yaml", "mpc:", std::string("tuner: ") + c.tuner + "\nmpc:", "fault.yaml");
    if (*c.from) {
      std::string text = slurp(config);
      text.replace(text.find(c.from), std::string(c.from).size(), c.to);
      std::ofstream(config) << text;
    }
    const fs::path header = scratch_dir() / "fault.h";
    fs::remove(header);
    const RunResult r = mpctune("tune '" + config.string() + "' --json - --header '" + header.string() + "'");
    const std::string what = std::string(c.tuner) + " " + c.to;
    EXPECT_EQ(r.exit_code, c.exit_code) << what << "\n" << r.err;
    EXPECT_NE(r.out.find(std::string("\"status\": \"") + c.status + "\""), std::string::npos) << what << "\n" << r.out;
    if (*c.solver_status) {
      EXPECT_NE(r.out.find(std::string("\"solver_status\": \"") + c.solver_status + "\""), std::string::npos) << what;
    } else {  // the solver's own word is always there
      EXPECT_NE(r.out.find("\"solver_status\": \""), std::string::npos) << what;
      EXPECT_EQ(r.out.find("\"solver_status\": \"\""), std::string::npos) << what;
    }
    EXPECT_NE(r.err.find("mpctune: fail: "), std::string::npos) << what << "\n" << r.err;
    EXPECT_FALSE(fs::exists(header)) << what;
  }
}

// The third-order plant at Np = 2, Nc = 2: the search names 23, where Ipopt finds exact
// weights; 22 is out of reach on both backends. (Probes on NLopt, tried for speed, named 31:
// at Nc = 2 SLSQP misses exact matches that Ipopt finds; found in review.)
TEST(Cli, HorizonSearchOnTheThirdOrderPlant) {
  const fs::path config = variant(
      "two_inertia_upshift.yaml", "  settling_band_rpm: 50\nmpc:\n  prediction_horizon: 25\n  control_horizon: 1",
      "  settling_band_rpm: 50\n  extra_poles: [[0.76, 0.52], [0.76, -0.52]]\n  settling_rule: envelope\n"
      "mpc:\n  prediction_horizon: 2\n  control_horizon: 2",
      "search.yaml");
  const RunResult r = mpctune("tune '" + config.string() + "' --json -");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.out.find("\"min_prediction_horizon\": 23"), std::string::npos) << r.err;
}

TEST(Cli, TuneNeedsHorizons) {
  const fs::path config =
      variant("hdct_1to3_upshift.yaml", "mpc:\n  prediction_horizon: 6\n  control_horizon: 1\n", "", "nompc.yaml");
  const RunResult r = mpctune("tune '" + config.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("mpc"), std::string::npos) << r.err;
}

TEST(Cli, VerifyNeedsWeights) {
  const RunResult r = mpctune("verify examples/hdct_1to3_upshift.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("weights"), std::string::npos) << r.err;
}

TEST(Cli, PolesCommand) {
  const RunResult r = mpctune("poles --overshoot 0.15 --settling-time 0.4 --sample-time 0.01 --json -");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"settling_rule\": \"envelope\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"plant\": null"), std::string::npos) << r.out;
  const RunResult classic = mpctune("poles --overshoot 0 --settling-time 0.4 --sample-time 0.01 --rule classic");
  EXPECT_EQ(classic.exit_code, 0) << classic.err;
  EXPECT_NE(classic.out.find("zeta 1,"), std::string::npos) << classic.out;
}

TEST(Cli, PolesCommandRejectsBadNumbers) {
  for (const char* args :
       {"--overshoot 1.5 --settling-time 0.4 --sample-time 0.01",
        "--overshoot 0.1 --settling-time nan --sample-time 0.01", "--overshoot 0.1 --settling-time 0.4 --sample-time 0",
        "--overshoot 0.1 --settling-time 0.4 --sample-time 0.01 --rule fast",
        "--overshoot 0x1 --settling-time 0.4 --sample-time 0.01", "--overshoot 0.1 --settling-time 0.4"}) {
    const RunResult r = mpctune(std::string("poles ") + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
  }
}

TEST(Cli, UsageErrorsExit2AndHelpExits0) {
  EXPECT_EQ(mpctune("").exit_code, 2);
  EXPECT_EQ(mpctune("frobnicate x.yaml").exit_code, 2);
  EXPECT_EQ(mpctune("design").exit_code, 2);
  EXPECT_EQ(mpctune("design does/not/exist.yaml").exit_code, 2);
  EXPECT_EQ(mpctune("--help").exit_code, 0);
  const RunResult v = mpctune("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find("0.1.0"), std::string::npos) << v.out;
}

// --help names the kinds of its arguments and lists the exit codes; a mistyped command gets a
// suggestion; --version names the libraries.
TEST(Cli, HelpVersionAndMistypedCommands) {
  const RunResult help = mpctune("tune --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("CONFIG FILE REQUIRED"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--header FILE"), std::string::npos) << help.out;
  EXPECT_EQ(help.out.find(" TEXT "), std::string::npos) << help.out;
  for (const char* code :
       {"  0  pass", "  2  invalid input", "  3  infeasible", "  5  verification failed", "  6  an output"}) {
    EXPECT_NE(help.out.find(code), std::string::npos) << code << "\n" << help.out;
  }
  EXPECT_NE(mpctune("poles --help").out.find("--overshoot FLOAT REQUIRED"), std::string::npos);
  const RunResult typo = mpctune("tun examples/hdct_1to3_upshift.yaml");
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_EQ(typo.err.rfind("mpctune: error: 'tun' is not a command; did you mean 'tune'?", 0), 0u) << typo.err;
  const RunResult none = mpctune("");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.err.rfind("mpctune: error: a command is required", 0), 0u) << none.err;
  const RunResult option = mpctune("design --bogus examples/hdct_1to3_upshift.yaml");
  EXPECT_EQ(option.exit_code, 2);
  EXPECT_EQ(option.err.rfind("mpctune: error: ", 0), 0u) << option.err;
  const RunResult v = mpctune("--version");
  for (const char* library : {"mpctune 0.1.0", "Eigen 3.", "NLopt 2.", "Ipopt 3.", "yaml-cpp 0.", "PLplot 5."}) {
    EXPECT_NE(v.out.find(library), std::string::npos) << library << "\n" << v.out;
  }
}

// --set KEY=VALUE gives the same run as a file that holds the value; its mistakes are placed
// at --set, with the key, and only the JSON error is written.
TEST(Cli, SetOverridesAConfigKey) {
  const fs::path dir = scratch_dir();
  std::string text = slurp(kSource / "examples/hdct_1to3_upshift.yaml");
  const std::size_t at = text.find("overshoot: 0.15");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 15, "overshoot: 0.2");
  std::ofstream(dir / "edited.yaml") << text;
  const RunResult edited = mpctune("tune '" + (dir / "edited.yaml").string() + "' --json -");
  const RunResult set = mpctune("tune examples/hdct_1to3_upshift.yaml --set spec.overshoot=0.2 --json -");
  ASSERT_EQ(set.exit_code, 0) << set.err;
  const auto a = nlohmann::json::parse(edited.out), b = nlohmann::json::parse(set.out);
  for (const char* key : {"spec", "ackermann", "weights", "mpc", "simulation", "verdict"})
    EXPECT_EQ(a[key], b[key]) << key;
  // A key the file lacks, with the section above it, and an element of a list.
  const RunResult added = mpctune("design examples/hdct_1to3_upshift.yaml --set tuner.backend=ipopt --json -");
  EXPECT_EQ(added.exit_code, 0) << added.err;
  const RunResult element = mpctune("design examples/two_inertia_upshift.yaml --set 'plant.A[0][0]=-0.5' --json -");
  ASSERT_EQ(element.exit_code, 0) << element.err;
  EXPECT_EQ(nlohmann::json::parse(element.out)["plant"]["A"][0][0], -0.5);
  struct Bad {
    const char* set;
    const char* message;
  };
  for (const Bad& bad :
       {Bad{"spec.overshot=0.2",
            "mpctune: error: --set: spec.overshot: got an unknown key (did you mean 'overshoot'?)"},
        Bad{"spec.overshoot=abc", "mpctune: error: --set: spec.overshoot: got 'abc'; expected a finite decimal"},
        Bad{"plant.inertia=-1", "mpctune: error: --set: plant.inertia: got -1; expected a finite inertia > 0"},
        Bad{"observer.gain=9", "mpctune: error: --set: observer.gain: got L E_d = "},
        Bad{"'plant.A[5]=1'", "mpctune: error: --set: plant.A[5]: got 'plant.A[5]'; expected [i] only after a list"},
        Bad{"name.x=1", "mpctune: error: --set: name.x: got 'name.x'; expected name to be a mapping"},
        // A conflict with a key of the file is placed at --set, naming the key --set gave.
        Bad{"spec.settling_band=0.02",
            "mpctune: error: --set: spec.settling_band: got it together with spec.settling_band_rpm"},
        Bad{"step.target=5", "mpctune: error: --set: step: got it together with shift; expected one of the two"},
        Bad{"novalue", "mpctune: error: --set: got 'novalue'; expected KEY=VALUE"},
        // An index past any whole number, and a value of two YAML documents (issue 27).
        Bad{"'plant.A[99999999999999999999999]=1'",
            "mpctune: error: --set: plant.A[99999999999999999999999]: got 'plant.A[99999999999999999999999]'; expected "
            "[i] only after a list"},
        Bad{"'spec.overshoot=0.1\n---\n0.2'",
            "mpctune: error: --set: spec.overshoot: got '0.1\n---\n0.2' (a second YAML document); expected one YAML "
            "value"}}) {
    fs::remove(dir / "out.json");
    const RunResult r = mpctune(std::string("tune examples/hdct_1to3_upshift.yaml --json '") +
                                (dir / "out.json").string() + "' --set " + bad.set);
    EXPECT_EQ(r.exit_code, 2) << bad.set;
    EXPECT_EQ(r.err.rfind(bad.message, 0), 0u) << bad.set << "\n" << r.err;
    const auto error = nlohmann::json::parse(slurp(dir / "out.json"))["error"];
    EXPECT_TRUE(error["file"] == "--set" || error["field"] == "--set") << bad.set << "\n" << error.dump();
  }
}

// The sweep's ranges in the config's grammar: COUNT a whole number as the config reads one, a
// range with a part missing or extra named by its key, a key swept twice or swept and set
// refused naming it; exit 2 and nothing written.
TEST(Cli, SweepRangesFollowOneGrammar) {
  const fs::path dir = scratch_dir();
  const std::string out = (dir / "sweep_grammar.csv").string();
  struct Bad {
    const char* sets;
    const char* message;
  };
  for (const Bad& bad : {
           Bad{"spec.overshoot=0.1:0.2:3.0", "--set: spec.overshoot: got '0.1:0.2:3.0'; expected START:STOP:COUNT"},
           Bad{"spec.overshoot=0.1:0.2:1e1", "--set: spec.overshoot: got '0.1:0.2:1e1'; expected START:STOP:COUNT"},
           Bad{"spec.overshoot=0.1:0.2:02", "--set: spec.overshoot: got '0.1:0.2:02'; expected START:STOP:COUNT"},
           Bad{"spec.overshoot=0.1:0.2", "--set: spec.overshoot: got '0.1:0.2'; expected START:STOP:COUNT"},
           Bad{"spec.overshoot=0.1:0.2:3:4", "--set: spec.overshoot: got '0.1:0.2:3:4'; expected START:STOP:COUNT"},
           Bad{"spec.overshoot=0.1:0.2:2 --set spec.overshoot=0.1:0.3:2",
               "--set: spec.overshoot: got swept again; expected each key swept once"},
           Bad{"spec.overshoot=0.1:0.2:2 --set spec.overshoot=0.3",
               "--set: spec.overshoot: got a value '0.3' for a key that is swept; expected a key either swept"},
           Bad{"plant.inertia=0.01:0.02:2 --set plant=0",
               "--set: plant: got a value '0' for a key that is swept (plant.inertia); expected a key either swept"},
           // The limits: a grid of more than 1 000 000 points, a map of more than 10 000 cells.
           Bad{"spec.overshoot=0.1:0.2:2000 --set spec.settling_time_s=0.3:0.5:1000",
               "--set: got a grid of more than 1000000 points; expected at most 1000000"},
           Bad{"spec.overshoot=0.1:0.2:200 --set spec.settling_time_s=0.3:0.5:100 --plot map.png",
               "--plot: got 'map.png' of a map of 20000 cells (spec.overshoot by spec.settling_time_s); expected at "
               "most "
               "10000 cells"},
       }) {
    fs::remove(out);
    const RunResult r =
        mpctune(std::string("sweep examples/hdct_1to3_upshift.yaml --csv '") + out + "' --set " + bad.sets);
    EXPECT_EQ(r.exit_code, 2) << bad.sets << "\n" << r.err;
    EXPECT_NE(r.err.find(std::string("mpctune: error: ") + bad.message), std::string::npos) << bad.sets << "\n"
                                                                                            << r.err;
    EXPECT_FALSE(fs::exists(out)) << bad.sets;
  }
  // +3 is a whole number in the config (YAML's integers take a sign), and so in a range.
  const RunResult plus = mpctune("sweep examples/hdct_1to3_upshift.yaml --set spec.overshoot=0.1:0.2:+2 --quiet");
  EXPECT_EQ(plus.exit_code, 0) << plus.err;
}

// A sweep's rows equal single runs of the same points, on any number of jobs; a point whose
// config is invalid is a row (exit 2 and its reason), and the sweep still exits 0.
TEST(Cli, SweepRowsEqualSingleRuns) {
  const fs::path dir = scratch_dir();
  const std::string sweep =
      "sweep examples/hdct_1to3_upshift.yaml --set spec.overshoot=0.1:1:3 --set spec.settling_time_s=0.3:0.5:3 --quiet";
  const RunResult one = mpctune(sweep + " --jobs 1 --csv '" + (dir / "one.csv").string() + "' --json '" +
                                (dir / "one.json").string() + "'");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.out,
            "sweep of examples/hdct_1to3_upshift.yaml: 9 points, " +
                std::to_string(nlohmann::json::parse(slurp(dir / "one.json"))["passed"].get<int>()) + " pass, " +
                std::to_string(9 - nlohmann::json::parse(slurp(dir / "one.json"))["passed"].get<int>()) + " fail\n");
  const RunResult map =
      mpctune(sweep + " --json '" + (dir / "map.json").string() + "' --plot '" + (dir / "map.png").string() + "'");
  ASSERT_EQ(map.exit_code, 0) << map.err;
  EXPECT_EQ(slurp(dir / "map.png").substr(1, 3), "PNG");  // the feasibility map
  const RunResult two = mpctune(sweep + " --jobs 2");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(two.out, slurp(dir / "one.csv"));  // without --csv and --json the rows go to stdout
  const auto rows = nlohmann::json::parse(slurp(dir / "one.json"))["rows"];
  ASSERT_EQ(rows.size(), 9u);
  int invalid = 0;
  for (const auto& row : rows) {
    const std::string overshoot = format_double(row["spec.overshoot"].get<double>());
    const std::string settling = format_double(row["spec.settling_time_s"].get<double>());
    const RunResult single = mpctune("tune examples/hdct_1to3_upshift.yaml --set spec.overshoot=" + overshoot +
                                     " --set spec.settling_time_s=" + settling + " --json -");
    EXPECT_EQ(row["exit_code"].get<int>(), single.exit_code) << overshoot << " " << settling;
    if (single.exit_code == 2) {
      ++invalid;
      EXPECT_NE(single.err.find(row["reason"].get<std::string>()), std::string::npos) << single.err;
      continue;
    }
    const auto j = nlohmann::json::parse(single.out);
    EXPECT_EQ(row["verdict"], j["verdict"]);
    EXPECT_EQ(row["prediction_horizon"], j["mpc"]["prediction_horizon"]);
    if (!j["simulation"].is_null()) {
      EXPECT_EQ(row["overshoot"], j["simulation"]["scenarios"][0]["overshoot"]);
      EXPECT_EQ(row["settling_time_s"], j["simulation"]["scenarios"][0]["settling_time_s"]);
      EXPECT_EQ(row["peak_torque_Nm"], j["simulation"]["scenarios"][0]["peak_torque_Nm"]);
    }
    EXPECT_EQ(row["reason"].is_null() ? std::string() : row["reason"].get<std::string>(),
              j["failure"].is_null() ? std::string() : j["failure"].get<std::string>());
  }
  EXPECT_EQ(invalid, 3);  // overshoot 1 is outside [0, 1)
  // A range that is not one, or a key that does not exist: exit 2 before any point runs.
  EXPECT_EQ(mpctune("sweep examples/hdct_1to3_upshift.yaml --set spec.overshoot=0.1:0.2:0").exit_code, 2);
  const RunResult unknown = mpctune("sweep examples/hdct_1to3_upshift.yaml --set spec.overshot=0.1:0.2:2");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.err.rfind("mpctune: error: --set: spec.overshot: got an unknown key", 0), 0u) << unknown.err;
}

// compare's rows equal single `tune` runs of the same configs; it exits with the worst config's
// code; its CSV has a row per config; its figure is the same bytes every time.
TEST(Cli, CompareRowsEqualSingleTuneRuns) {
  const fs::path dir = scratch_dir() / "compare";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path limited = variant("hdct_1to3_upshift.yaml", "{name: nominal}", "{name: nominal, torque_limit_Nm: 15}",
                                   "compare_limited.yaml");
  const std::vector<std::string> configs{"examples/hdct_1to3_upshift.yaml", "examples/paper_table2.yaml",
                                         limited.string()};
  const std::string list = "compare " + configs[0] + " " + configs[1] + " '" + configs[2] + "'";
  const RunResult r = mpctune(list + " --json '" + (dir / "c.json").string() + "' --csv '" + (dir / "c.csv").string() +
                              "' --plot '" + (dir / "c.png").string() + "'");
  EXPECT_EQ(r.exit_code, 5) << r.err;  // the torque-limited config's, the worst
  EXPECT_EQ(r.err,
            "mpctune: fail: " + configs[2] + ": " +
                nlohmann::json::parse(mpctune("tune '" + configs[2] + "' --json -").out)["failure"].get<std::string>() +
                "\n");
  for (const char* word : {"hdct_sync ", "paper_table2 ", "0.902395 +- 0.137397i", "0.8971 +- 0.1434i", "6/1",
                           "fail (exit 5)", "36.53 N m", "verdict      fail (exit 5, the worst config's)"}) {
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r.out;
  }
  const auto j = nlohmann::json::parse(slurp(dir / "c.json"));
  EXPECT_EQ(j["command"], "compare");
  EXPECT_EQ(j["exit_code"], 5);
  ASSERT_EQ(j["rows"].size(), configs.size());
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const auto& row = j["rows"][i];
    const RunResult single = mpctune("tune '" + configs[i] + "' --json -");
    const auto t = nlohmann::json::parse(single.out);
    EXPECT_EQ(row["config"], configs[i]);
    EXPECT_EQ(row["exit_code"].get<int>(), single.exit_code) << configs[i];
    EXPECT_EQ(row["exit_code"], t["exit_code"]);
    EXPECT_EQ(row["name"], t["name"]);
    EXPECT_EQ(row["verdict"], t["verdict"]);
    EXPECT_EQ(row["reason"], t["failure"]);
    EXPECT_EQ(row["poles"], t["spec"]["poles"]);
    EXPECT_EQ(row["prediction_horizon"], t["mpc"]["prediction_horizon"]);
    EXPECT_EQ(row["control_horizon"], t["mpc"]["control_horizon"]);
    EXPECT_EQ(row["min_prediction_horizon"], t["weights"]["min_prediction_horizon"]);
    EXPECT_EQ(row["Q"], t["weights"]["Q"]);
    EXPECT_EQ(row["R"], t["weights"]["R"]);
    const auto& nominal = t["simulation"]["scenarios"][0];
    EXPECT_EQ(nominal["name"], "nominal");
    EXPECT_EQ(row["overshoot"], nominal["overshoot"]);
    EXPECT_EQ(row["settling_time_s"], nominal["settling_time_s"]);
    EXPECT_EQ(row["peak_torque_Nm"], nominal["peak_torque_Nm"]);
  }
  const std::string csv = slurp(dir / "c.csv");
  EXPECT_EQ(
      csv.rfind("config,name,verdict,exit_code,poles,prediction_horizon,min_prediction_horizon,control_horizon,Q,R,"
                "overshoot,settling_time_s,peak_torque_Nm,reason\n",
                0),
      0u)
      << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3);
  EXPECT_NE(csv.find("\nexamples/paper_table2.yaml,paper_table2,pass,0,0.8971+0.1434i 0.8971-0.1434i,6,"),
            std::string::npos)
      << csv;
  // The figure: a PNG, and the same bytes again, as PNG and as SVG.
  EXPECT_EQ(slurp(dir / "c.png").substr(1, 3), "PNG");
  EXPECT_GT(fs::file_size(dir / "c.png"), 20000u);
  ASSERT_EQ(mpctune(list + " --quiet --plot '" + (dir / "again.png").string() + "'").exit_code, 5);
  EXPECT_TRUE(slurp(dir / "c.png") == slurp(dir / "again.png"));
  for (const char* name : {"one.svg", "two.svg"}) {
    const RunResult svg = mpctune(list + " --quiet --plot '" + (dir / name).string() + "'");
    EXPECT_EQ(svg.exit_code, 5);
    EXPECT_EQ(svg.out, "");
  }
  EXPECT_TRUE(slurp(dir / "one.svg") == slurp(dir / "two.svg"));
  // The legend names each config (the two of one name by their place in the list), the title
  // which failed; PLplot writes text as character references.
  const auto svg_text = [](const std::string& text) {
    std::string out;
    for (unsigned char c : text) out += fmt_hex(c);
    return out;
  };
  for (const char* text : {"hdct_sync (1)", "paper_table2", "hdct_sync (3)",
                           "compare: the nominal runs of 3 configs, 2 pass; failed: hdct_sync (3)"}) {
    EXPECT_NE(slurp(dir / "one.svg").find(">" + svg_text(text) + "</tspan>"), std::string::npos) << text;
  }
  // One config from standard input.
  const RunResult in = mpctune("compare - examples/paper_table2.yaml --json - < examples/hdct_1to3_upshift.yaml");
  ASSERT_EQ(in.exit_code, 0) << in.err;
  const auto rows = nlohmann::json::parse(in.out)["rows"];
  EXPECT_EQ(rows[0]["config"], "<stdin>");
  EXPECT_EQ(rows[0]["Q"], j["rows"][0]["Q"]);
}

// A compare list with one broken config exits 2 with that config's error and writes nothing: the
// files that were there stay as they were (with --json, the error object replaces the JSON, as
// for every command). Fewer than two configs, or standard input twice, are usage errors.
TEST(Cli, CompareWithABrokenConfigWritesNothing) {
  const fs::path dir = scratch_dir() / "compare_broken";
  struct Broken {
    const char* config;
    const char* message;
  };
  for (const Broken& bad :
       {Broken{"tests/bad_configs/35_negative_inertia.yaml",
               "mpctune: error: tests/bad_configs/35_negative_inertia.yaml:5: plant.inertia: got -0.0192"},
        Broken{"tests/bad_configs/95_observer_gain_unstable.yaml",  // found by the study
               "mpctune: error: tests/bad_configs/95_observer_gain_unstable.yaml:13: observer.gain"}}) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const char* name : {"c.png", "c.csv", "c.json"}) std::ofstream(dir / name) << "before " << name;
    const std::string outputs = " --plot '" + (dir / "c.png").string() + "' --csv '" + (dir / "c.csv").string() + "'";
    const RunResult r = mpctune("compare examples/hdct_1to3_upshift.yaml " + std::string(bad.config) + outputs);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind(bad.message, 0), 0u) << r.err;
    const RunResult json = mpctune("compare " + std::string(bad.config) + " examples/hdct_1to3_upshift.yaml" + outputs +
                                   " --json '" + (dir / "c.json").string() + "'");
    EXPECT_EQ(json.exit_code, 2) << json.err;
    EXPECT_EQ(json.err, r.err);
    EXPECT_EQ(slurp(dir / "c.png"), "before c.png");
    EXPECT_EQ(slurp(dir / "c.csv"), "before c.csv");
    const auto error = nlohmann::json::parse(slurp(dir / "c.json"));
    EXPECT_EQ(error["command"], "compare");
    EXPECT_EQ(error["verdict"], "error");
    EXPECT_EQ(error["error"]["file"], bad.config);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 3);  // no temporary file
  }
  // Usage errors: nothing runs and nothing is written, not even the JSON.
  for (const char* usage :
       {"compare examples/hdct_1to3_upshift.yaml", "compare - - < examples/hdct_1to3_upshift.yaml", "compare",
        "compare examples/hdct_1to3_upshift.yaml examples/paper_table2.yaml --plot c.pdf"}) {
    const RunResult r = mpctune(std::string(usage) + " --json '" + (dir / "c.json").string() + "'");
    EXPECT_EQ(r.exit_code, 2) << usage << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("mpctune: error: ", 0), 0u) << r.err;
    EXPECT_EQ(slurp(dir / "c.json").rfind("{", 0), 0u) << usage;  // still the error object from above
  }
  EXPECT_EQ(mpctune("compare examples/hdct_1to3_upshift.yaml").err,
            "mpctune: error: CONFIG: got 1 config; expected at least two configs to compare\n");
  EXPECT_EQ(mpctune("compare examples/hdct_1to3_upshift.yaml examples/paper_table2.yaml --json - --csv -").err,
            "mpctune: error: --json, --csv: got both as - (standard output); expected at most one\n");
  // Speeds in rpm and outputs in their own units share no axis.
  const RunResult units = mpctune("compare examples/hdct_1to3_upshift.yaml tests/determinism/shaft_np11.yaml --plot '" +
                                  (dir / "c.png").string() + "'");
  EXPECT_EQ(units.exit_code, 2);
  EXPECT_EQ(units.err.rfind("mpctune: error: --plot: got configs with a shift", 0), 0u) << units.err;
  EXPECT_EQ(slurp(dir / "c.png"), "before c.png");
}

// --quiet prints no report; --verbose names every stage on standard error; neither changes
// what is written or the exit code.
TEST(Cli, QuietAndVerbose) {
  const RunResult plain = mpctune("tune examples/hdct_1to3_upshift.yaml --json -");
  const RunResult quiet = mpctune("tune examples/hdct_1to3_upshift.yaml --quiet");
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_EQ(quiet.out, "");
  EXPECT_EQ(quiet.err, "");
  const RunResult verbose = mpctune("tune examples/hdct_1to3_upshift.yaml --verbose --json -");
  EXPECT_EQ(verbose.exit_code, 0);
  EXPECT_EQ(verbose.out, plain.out);
  for (const char* stage : {"s: tuning the weights at Np = 6\n", "s: simulating the scenario nominal\n",
                            "s: simulating the scenario compensated\n"}) {
    EXPECT_NE(verbose.err.find(stage), std::string::npos) << stage << "\n" << verbose.err;
  }
  std::istringstream lines(verbose.err);
  for (std::string line; std::getline(lines, line);) EXPECT_EQ(line.rfind("mpctune: ", 0), 0u) << line;
  EXPECT_EQ(plain.err, "");  // no progress line into a file
  // On a terminal (script(1) gives one), a run of over a second (here 4000 Monte Carlo runs of
  // 100 s) shows its stage in one line, cleared before the report.
  if (std::system("command -v script > /dev/null") == 0) {
    const fs::path out = scratch_dir() / "pty.out";
    const std::string command = "cd '" MPCTUNE_SOURCE_DIR "' && script -qec \"'" MPCTUNE_EXE
                                "' sim examples/robustness_study.yaml --set simulation.duration_s=100 --set "
                                "robustness.samples=4000 --jobs 1 --json /dev/null\" /dev/null > '" +
                                out.string() + "'";
    ASSERT_EQ(std::system(command.c_str()), 0);
    const std::string screen = slurp(out);
    EXPECT_NE(screen.find("\r\x1b[Kmpctune: robustness: the largest inertia error"), std::string::npos)
        << screen.substr(0, 300);
    EXPECT_NE(screen.find("\r\x1b[Kmpctune 0.1.0 sim: "), std::string::npos) << screen.substr(0, 300);
  }
  const RunResult failing = mpctune("tune examples/hdct_1to3_upshift.yaml --quiet --set mpc.prediction_horizon=3");
  EXPECT_EQ(failing.exit_code, 3);
  EXPECT_EQ(failing.out, "");
  EXPECT_EQ(failing.err.rfind("mpctune: fail: ", 0), 0u) << failing.err;  // the reason stays
}

// "-" reads the config from standard input: the same report as from the file, named <stdin>.
TEST(Cli, ConfigFromStandardInput) {
  const RunResult file = mpctune("tune examples/hdct_1to3_upshift.yaml --json -");
  const RunResult in = mpctune("tune - --json - < examples/hdct_1to3_upshift.yaml");
  ASSERT_EQ(in.exit_code, 0) << in.err;
  const auto a = nlohmann::json::parse(file.out), b = nlohmann::json::parse(in.out);
  EXPECT_EQ(b["config"], "<stdin>");
  EXPECT_EQ(a["mpc"], b["mpc"]);
  EXPECT_EQ(a["simulation"], b["simulation"]);
  const RunResult bad = mpctune("design - < tests/bad_configs/35_negative_inertia.yaml");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("mpctune: error: <stdin>:5: plant.inertia: got -0.0192"), std::string::npos) << bad.err;
}

TEST(Cli, UnwritableJsonExits6) {
  const RunResult r = mpctune("design examples/hdct_1to3_upshift.yaml --json /nonexistent/dir/out.json");
  EXPECT_EQ(r.exit_code, 6) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/dir/out.json"), std::string::npos) << r.err;
}

// Invalid input writes nothing but, where --json asks for it, the error as JSON (its kind,
// field, value, expected, file, line and the message of standard error), whatever the command
// and whatever other outputs were asked for.
TEST(Cli, BadInputWritesOnlyTheJsonError) {
  const fs::path dir = scratch_dir() / "bad_outputs";
  for (const char* command : {"design", "tune", "verify", "sim"}) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    const bool design = std::string(command) == "design";  // it takes --json only
    const RunResult r =
        mpctune(std::string(command) + " tests/bad_configs/95_observer_gain_unstable.yaml --json '" +
                (dir / "r.json").string() + "'" +
                (design ? "" : " --csv '" + (dir / "r.csv").string() + "' --plot '" + (dir / "r.png").string() + "'") +
                (std::string(command) == "tune" ? " --header '" + (dir / "r.h").string() + "'" : ""));
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.err;
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << command;
    const auto j = nlohmann::json::parse(slurp(dir / "r.json"));
    EXPECT_EQ(j["command"], command);
    EXPECT_EQ(j["exit_code"], 2);
    EXPECT_EQ(j["verdict"], "error");
    EXPECT_EQ(j["error"]["kind"], "invalid_input");
    EXPECT_EQ(j["error"]["field"], "observer.gain");
    EXPECT_EQ(j["error"]["value"].get<std::string>().rfind("L E_d = 2.08", 0), 0u)
        << j.dump();  // the corpus's fragment
    EXPECT_NE(j["error"]["message"].get<std::string>().find(j["error"]["value"].get<std::string>() + "; expected " +
                                                            j["error"]["expected"].get<std::string>()),
              std::string::npos);
    EXPECT_EQ(j["error"]["file"], "tests/bad_configs/95_observer_gain_unstable.yaml");
    EXPECT_EQ(j["error"]["line"], 13);
    EXPECT_EQ("mpctune: error: " + j["error"]["message"].get<std::string>() + "\n", r.err);
  }
}

// The header of every example equals its golden copy byte for byte (regenerate: make golden).
TEST(Header, GoldenCopies) {
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "examples")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string name = entry.path().stem().string();
    const fs::path out = scratch_dir() / (name + ".h");
    const RunResult r = mpctune("tune examples/" + name + ".yaml --header '" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << name << "\n" << r.err;
    EXPECT_EQ(slurp(out), slurp(kSource / "tests/golden" / (name + ".h")))
        << name << ": the header differs from tests/golden/" << name << ".h (make golden regenerates)";
    ++compared;
  }
  EXPECT_EQ(compared, 10);  // the examples, one golden header each
}

// Two runs give the same bytes, also in a German locale.
TEST(Header, Deterministic) {
  const fs::path a = scratch_dir() / "a.h", b = scratch_dir() / "b.h";
  ASSERT_EQ(mpctune("tune examples/hdct_1to3_upshift.yaml --header '" + a.string() + "'").exit_code, 0);
  ASSERT_EQ(mpctune("tune examples/hdct_1to3_upshift.yaml --header '" + b.string() + "'",
                    "LC_ALL=de_DE.UTF-8 LANG=de_DE.UTF-8")
                .exit_code,
            0);
  EXPECT_EQ(slurp(a), slurp(b));
  EXPECT_EQ(slurp(a).find(','), slurp(a).find(", "));  // no decimal commas: every comma separates
}

// A failed run never writes a header and never touches an existing one.
TEST(Header, FailureSafety) {
  const fs::path dir = scratch_dir() / "headers";
  fs::create_directories(dir);
  const fs::path header = dir / "gains.h";
  std::ofstream(header) << "/* the header an ECU build has now */\n";
  const std::string before = slurp(header);
  const fs::path limited =
      variant("hdct_1to3_upshift.yaml", "{name: nominal}", "{name: nominal, torque_limit_Nm: 15}", "fail5.yaml");
  for (const std::string& args : {std::string("'tests/bad_configs/95_observer_gain_unstable.yaml'"),  // exit 2
                                  "'" + limited.string() + "'",                                       // exit 5
                                  std::string("examples/hdct_1to3_upshift.yaml --bogus")}) {          // usage
    const RunResult r = mpctune("tune " + args + " --header '" + header.string() + "'");
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_EQ(slurp(header), before) << args;
  }
  const RunResult unwritable = mpctune("tune examples/hdct_1to3_upshift.yaml --header /nonexistent/dir/gains.h");
  EXPECT_EQ(unwritable.exit_code, 6) << unwritable.err;
  for (const auto& entry : fs::directory_iterator(dir)) EXPECT_EQ(entry.path(), header) << "left behind";
}

// A config file name is data, not template: "@OBSERVER@.yaml" stays a name in the banner.
TEST(Header, FileNameIsNotTemplate) {
  const fs::path config = scratch_dir() / "@OBSERVER@.yaml";
  fs::copy_file(kSource / "examples/hdct_1to3_upshift.yaml", config, fs::copy_options::overwrite_existing);
  const fs::path header = scratch_dir() / "odd.h";
  ASSERT_EQ(mpctune("tune '" + config.string() + "' --header '" + header.string() + "'").exit_code, 0);
  const std::string text = slurp(header);
  EXPECT_NE(text.find("config       @OBSERVER@.yaml (FNV-1a 64"), std::string::npos) << text;
  EXPECT_EQ(text.find("#define HDCT_SYNC_OBSERVER_GAIN"), text.rfind("#define HDCT_SYNC_OBSERVER_GAIN"));
  EXPECT_EQ(std::system(("bash '" + (kSource / "tests/codegen/compile_matrix.sh").string() + "' '" + header.string() +
                         "' > /dev/null")
                            .c_str()),
            0);
}

// A value a float cannot hold, too large or too small, is refused before anything is written.
TEST(Header, FloatRangeIsChecked) {
  const fs::path config =
      variant("two_inertia_upshift.yaml", "  E: [0.0, 20.0, 0.0]", "  E: [0.0, 1.0e-50, 0.0]", "tiny.yaml");
  std::string text = slurp(config);
  text.replace(text.find("scalar: double"), 14, "scalar: float");
  std::ofstream(config) << text;
  const fs::path header = scratch_dir() / "tiny.h";
  fs::remove(header);
  const RunResult r = mpctune("tune '" + config.string() + "' --header '" + header.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("header.scalar"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(header));
}

// A header's symbols stay within 31 characters: a name of 19 (more than 17) without a
// header.prefix is refused by tune, with or without --header, before any work; the commands
// that emit no symbol take it.
TEST(Header, NameShortEnoughForItsSymbols) {
  const fs::path config =
      variant("hdct_1to3_upshift.yaml", "name: hdct_sync", "name: hdct_sync_1to3_upsh", "long_name.yaml");
  const fs::path header = scratch_dir() / "long_name.h";
  fs::remove(header);
  const std::string message =
      "long_name.yaml:4: name: got 'hdct_sync_1to3_upsh' (19 characters) without a header.prefix; "
      "expected at most 17 characters, or a header.prefix that is a C identifier of at most 17 "
      "characters (letters, digits and _, starting with a letter, not ending with _, no __), outside the runtime's "
      "MPCTUNE_ and mpctune_ names, so that HDCT_SYNC_1TO3_UPSH_OBSERVER_GAIN and the other symbols stay within 31";
  for (const std::string& outputs : {" --header '" + header.string() + "'", std::string()}) {
    const RunResult r = mpctune("tune '" + config.string() + "'" + outputs);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(header));
  }
  EXPECT_EQ(mpctune("design '" + config.string() + "'").exit_code, 0) << "design emits no symbol";
  EXPECT_EQ(mpctune("sim '" + config.string() + "'").exit_code, 0) << "sim emits no symbol";
}

// header.prefix sets every symbol's prefix, the include guard's too, whatever the name; the
// default is the name in upper case.
TEST(Header, PrefixKeyNamesTheSymbols) {
  const RunResult r = mpctune(
      "tune examples/hdct_1to3_upshift.yaml --header - --set name=hdct_sync_1to3_upshift "
      "--set header.prefix=SYNC13");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("/* SYNC13_GAINS_H: MPC gains for hdct_sync_1to3_upshift,", 0), 0u) << r.out.substr(0, 80);
  for (const char* symbol : {"#define SYNC13_KX {", "#define SYNC13_OBSERVER_GAIN {", "#define SYNC13_PARAMS(",
                             "#endif /* SYNC13_GAINS_H */"}) {
    EXPECT_NE(r.out.find(symbol), std::string::npos) << symbol;
  }
  EXPECT_EQ(r.out.find("HDCT_SYNC"), std::string::npos);
  const RunResult bad = mpctune("design examples/hdct_1to3_upshift.yaml --set header.prefix=SYNC_OF_THE_1TO3_UPSHIFT");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(
      bad.err.find("--set: header.prefix: got 'SYNC_OF_THE_1TO3_UPSHIFT' (24 characters); expected a C identifier"),
      std::string::npos)
      << bad.err;
}

// header.storage: calibration: --header FILE.h also writes FILE.c; both equal the golden pair
// (make golden regenerates them), float and double.
TEST(Calibration, GoldenCopies) {
  for (const std::string name : {"hdct_1to3_upshift", "paper_fig5"}) {
    const fs::path dir = scratch_dir() / ("calibration_" + name);
    fs::create_directories(dir);
    const RunResult r = mpctune("tune examples/" + name + ".yaml --set header.storage=calibration --header '" +
                                (dir / (name + ".h")).string() + "'");
    ASSERT_EQ(r.exit_code, 0) << name << "\n" << r.err;
    for (const std::string ext : {".h", ".c"}) {
      EXPECT_EQ(slurp(dir / (name + ext)), slurp(kSource / "tests/golden/calibration" / (name + ext)))
          << name << ext << " differs from tests/golden/calibration (make golden regenerates)";
    }
  }
}

// The section is configurable; the struct stays one, and the header no longer has the gain
// macros. A section only with calibration storage, and a name a linker takes.
TEST(Calibration, SectionAndBadInput) {
  const RunResult r = mpctune(
      "tune examples/hdct_1to3_upshift.yaml --set header.storage=calibration "
      "--set header.section=.cal_ram.sync --header '" +
      (scratch_dir() / "sec.h").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string c = slurp(scratch_dir() / "sec.c"), h = slurp(scratch_dir() / "sec.h");
  EXPECT_NE(
      c.find("const volatile mpctune_params HDCT_SYNC_CALIBRATION __attribute__((section(\".cal_ram.sync\"))) = {"),
      std::string::npos)
      << c;
  EXPECT_NE(c.find("#include \"sec.h\""), std::string::npos);
  EXPECT_NE(h.find("extern const volatile mpctune_params HDCT_SYNC_CALIBRATION;"), std::string::npos);
  for (const char* gone : {"#define HDCT_SYNC_KX", "#define HDCT_SYNC_KY", "#define HDCT_SYNC_OBSERVER_GAIN",
                           "#define HDCT_SYNC_PARAMS"}) {
    EXPECT_EQ(h.find(gone), std::string::npos) << gone;
  }
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"--set header.storage=calibration --set 'header.section=\".cal ram\"' --header x.h",
       "header.section: got '.cal ram'; expected a linker section name"},
      {"--set header.storage=calibration --set header.section=1cal --header x.h", "header.section: got '1cal'"},
      {"--set header.section=.cal --header x.h", "header.section: got '.cal' with storage: define"},
      {"--set header.storage=eeprom --header x.h", "header.storage: got 'eeprom'; expected define or calibration"},
      {"--set header.storage=calibration --header -", "--header: got '-'; expected a file FILE.h"},
      {"--set header.storage=calibration --header 'gains file.h'",
       "--header: got 'gains file.h'; expected a file FILE.h"},
      {"--set header.storage=calibration --header gains.hpp", "--header: got 'gains.hpp'; expected a file FILE.h"},
  };
  for (const Case& k : cases) {
    const RunResult bad = mpctune("tune examples/hdct_1to3_upshift.yaml " + k.args);
    EXPECT_EQ(bad.exit_code, 2) << k.args << "\n" << bad.err;
    EXPECT_NE(bad.err.find(k.message), std::string::npos) << k.args << "\n" << bad.err;
  }
}

// Both files or neither: when FILE.c cannot be written (a directory stands there), FILE.h is
// not written either and no temporary file is left; an existing pair stays as it was.
// Two runs writing one --header at once may leave one run's FILE.h beside the other's FILE.c:
// the pair carries the values' run id, and such a mix does not compile (the same run's pair
// does). The A2L and the DCM carry the same id.
TEST(Calibration, AMixedPairDoesNotCompile) {
  const fs::path dir = scratch_dir() / "mixed";
  fs::create_directories(dir);
  const auto write = [&](const std::string& set, const std::string& name) {
    const RunResult r =
        mpctune("tune examples/hdct_1to3_upshift.yaml --set header.storage=calibration " + set + " --header '" +
                (dir / (name + ".h")).string() + "' --a2l '" + (dir / (name + ".a2l")).string() + "' --dcm '" +
                (dir / (name + ".dcm")).string() + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
  };
  write("", "a");
  write("--set plant.inertia=0.02", "b");
  const auto compiles = [&](const std::string& header_of) {
    fs::copy_file(dir / (header_of + ".h"), dir / "gains.h", fs::copy_options::overwrite_existing);
    std::string c = slurp(dir / "a.c");
    c.replace(c.find("#include \"a.h\""), 14, "#include \"gains.h\"");
    std::ofstream(dir / "gains.c") << c;
    const std::string command = "cc -std=c99 -c -I'" + (kSource / "runtime").string() + "' '" +
                                (dir / "gains.c").string() + "' -o '" + (dir / "gains.o").string() + "' 2>'" +
                                (dir / "cc.err").string() + "'";
    return std::system(command.c_str()) == 0;
  };
  EXPECT_TRUE(compiles("a")) << slurp(dir / "cc.err");
  EXPECT_FALSE(compiles("b"));
  EXPECT_NE(slurp(dir / "cc.err").find("a.h is not the header of this file's run"), std::string::npos)
      << slurp(dir / "cc.err");
  const auto id_of = [](const std::string& text, const std::string& before) {
    const std::size_t at = text.find(before);
    return at == std::string::npos ? std::string("none") : text.substr(at + before.size(), 12);
  };
  const std::string id = id_of(slurp(dir / "a.h"), "_RUN_ID ");
  EXPECT_NE(id, id_of(slurp(dir / "b.h"), "_RUN_ID "));
  EXPECT_EQ(id_of(slurp(dir / "a.a2l"), "Run id "), id);
  EXPECT_EQ(id_of(slurp(dir / "a.dcm"), "Run id "), id);
  EXPECT_EQ(id_of(slurp(dir / "a.c"), "!= "), id);
}

// The artifacts say what made them: the fingerprint covers the config's bytes and the --set
// arguments, the regenerate line repeats them (a */ in a value cannot end the comment), and the
// JSON records them. Two runs that differ only in a --set value carry different fingerprints.
TEST(Header, TheFingerprintCoversTheSetArguments) {
  const fs::path dir = scratch_dir() / "traced";
  fs::create_directories(dir);
  const auto run = [&](const std::string& set, const std::string& name) {
    const RunResult r = mpctune("tune examples/hdct_1to3_upshift.yaml " + set + " --header '" +
                                (dir / (name + ".h")).string() + "' --dcm '" + (dir / (name + ".dcm")).string() +
                                "' --json '" + (dir / (name + ".json")).string() + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
  };
  run("", "plain");
  run("--set 'spec.settling_time_s=0.2 # */ a comment' --set mpc.prediction_horizon=40", "set");
  run("--set 'spec.settling_time_s=0.25' --set mpc.prediction_horizon=40", "other");
  const auto fingerprint_of = [&](const std::string& name) {
    const std::string text = slurp(dir / (name + ".h"));
    const std::size_t at = text.find("fingerprint ");
    return at == std::string::npos ? std::string("none") : text.substr(at + 12, 16);
  };
  EXPECT_NE(fingerprint_of("plain"), fingerprint_of("set"));
  EXPECT_NE(fingerprint_of("set"), fingerprint_of("other"));
  const std::string header = slurp(dir / "set.h");
  EXPECT_NE(header.find(" * regenerate with: mpctune tune hdct_1to3_upshift.yaml --set 'spec.settling_time_s=0.2 # * / "
                        "a comment' --set 'mpc.prediction_horizon=40' --header <this file>\n"),
            std::string::npos)
      << header;
  EXPECT_EQ(header.find("*/"), header.find("*/\n#ifndef")) << "the banner ends at its own */ only";
  EXPECT_NE(slurp(dir / "set.dcm").find(fingerprint_of("set")), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "set.json"));
  EXPECT_EQ(j["set"], nlohmann::json::array({"spec.settling_time_s=0.2 # */ a comment", "mpc.prediction_horizon=40"}));
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "plain.json"))["set"], nlohmann::json::array());
  // The plain run's banner names no --set.
  EXPECT_EQ(slurp(dir / "plain.h").find("--set"), std::string::npos);
}

// FILE.c checks at compile time the layout that the A2L assumes: the size of mpctune_params and
// the offset of every field the A2L names, the same offsets as its SYMBOL_LINKs. It compiles as
// C89 where the layout holds, and a layout that differs (here the double struct packed to
// 2 bytes, as an ABI that aligns a double below its size would lay it out) stops the build on
// the P_LAYOUT_1 line.
TEST(Calibration, TheLayoutTheA2lAssumesIsCheckedAtCompileTime) {
  const fs::path dir = scratch_dir() / "layout";
  fs::create_directories(dir);
  for (const char* example : {"hdct_1to3_upshift", "paper_fig5"}) {
    const std::string name = example;
    const RunResult r = mpctune("tune examples/" + name + ".yaml --set header.storage=calibration --header '" +
                                (dir / (name + ".h")).string() + "' --a2l '" + (dir / (name + ".a2l")).string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string source = slurp(dir / (name + ".c")), a2l = slurp(dir / (name + ".a2l"));
    int links = 0;
    for (std::size_t at = a2l.find("/begin CHARACTERISTIC "); at != std::string::npos;
         at = a2l.find("/begin CHARACTERISTIC ", at + 1)) {
      const std::size_t field = a2l.find('.', at) + 1, end = a2l.find(' ', field);
      const std::size_t link = a2l.find("SYMBOL_LINK ", at), offset = a2l.find(' ', a2l.find('"', link + 13)) + 1;
      const std::string check = "(offsetof(mpctune_params, " + a2l.substr(field, end - field) +
                                ") == " + a2l.substr(offset, a2l.find('\n', offset) - offset) + "u)";
      EXPECT_NE(source.find(check), std::string::npos) << name << ": " << check << "\n" << source;
      ++links;
    }
    EXPECT_EQ(links, 6) << name;
    const bool is_double = name == "paper_fig5";
    const auto compiles = [&](const std::string& flags) {
      const std::string command = "cc -std=c89 -pedantic -Werror -c " + flags +
                                  (is_double ? " -DMPCTUNE_RT_DOUBLE" : "") + " -I'" + (kSource / "runtime").string() +
                                  "' '" + (dir / (name + ".c")).string() + "' -o '" + (dir / "gains.o").string() +
                                  "' 2>'" + (dir / "cc.err").string() + "'";
      return std::system(command.c_str()) == 0;
    };
    EXPECT_TRUE(compiles("")) << name << ": " << slurp(dir / "cc.err");
    if (is_double) {
      EXPECT_FALSE(compiles("-fpack-struct=2")) << name;
      EXPECT_NE(slurp(dir / "cc.err").find("PAPER_FIG5_LAYOUT_1"), std::string::npos) << slurp(dir / "cc.err");
    }
  }
}

TEST(Calibration, BothFilesOrNeither) {
  const fs::path dir = scratch_dir() / "pair";
  fs::create_directories(dir / "gains.c");
  const RunResult r = mpctune("tune examples/hdct_1to3_upshift.yaml --set header.storage=calibration --header '" +
                              (dir / "gains.h").string() + "'");
  EXPECT_EQ(r.exit_code, 6) << r.err;
  EXPECT_FALSE(fs::exists(dir / "gains.h"));
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1) << "only the directory gains.c";
  fs::remove(dir / "gains.c");
  std::ofstream(dir / "gains.h") << "old h\n";
  std::ofstream(dir / "gains.c") << "old c\n";
  const RunResult fails = mpctune(
      "tune examples/hdct_1to3_upshift.yaml --set header.storage=calibration "
      "--set simulation.scenarios[0].torque_limit_Nm=15 --header '" +
      (dir / "gains.h").string() + "'");
  EXPECT_NE(fails.exit_code, 0);
  EXPECT_EQ(slurp(dir / "gains.h"), "old h\n");
  EXPECT_EQ(slurp(dir / "gains.c"), "old c\n");
}

/// The blocks of a DCM file: name -> the value texts of its WERT lines. Fails the test on any
/// line outside the few this writer uses, or a block without END.
std::map<std::string, std::vector<std::string>> dcm_values(const std::string& text) {
  std::map<std::string, std::vector<std::string>> out;
  std::istringstream in(text);
  std::string line, name;
  bool format = false;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word.empty() || word[0] == '*') continue;
    if (word == "KONSERVIERUNG_FORMAT") {
      words >> word;
      format = word == "2.0";
    } else if (word == "FESTWERT" || word == "FESTWERTEBLOCK") {
      EXPECT_TRUE(name.empty()) << "a block inside " << name;
      words >> name;
      out[name];
      std::size_t count = 1;
      if (word == "FESTWERTEBLOCK") words >> count;
      out[name].reserve(count);
      out[name].push_back(std::to_string(count));  // first: the stated count
    } else if (word == "WERT") {
      std::size_t on_line = 0;
      for (std::string v; words >> v; ++on_line) out[name].push_back(v);
      EXPECT_LE(on_line, 6u) << name << ": a WERT line of more than six values";
    } else if (word == "END") {
      name.clear();
    } else {
      EXPECT_TRUE(word == "LANGNAME" || word == "EINHEIT_W") << "unknown line: " << line;
    }
  }
  EXPECT_TRUE(format) << "no KONSERVIERUNG_FORMAT 2.0";
  EXPECT_TRUE(name.empty()) << name << " has no END";
  return out;
}

// tune --dcm: every calibratable value, named as its C symbol, reads back (strtof for a float
// header, strtod for a double one) to exactly the header's literal; each block states its
// count and a unit; the same bytes in another locale.
TEST(Dcm, ValuesReadBackToTheHeaderLiterals) {
  int compared = 0;
  for (const std::string name : {"hdct_1to3_upshift", "paper_fig5", "two_inertia_upshift"}) {
    const fs::path h = scratch_dir() / (name + "_dcm.h"), dcm = scratch_dir() / (name + ".dcm");
    const RunResult r =
        mpctune("tune examples/" + name + ".yaml --header '" + h.string() + "' --dcm '" + dcm.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string header = slurp(h), text = slurp(dcm);
    const bool is_float = header.find(" * scalar       float") != std::string::npos;
    EXPECT_EQ(text.find("EINHEIT_W \"\""), std::string::npos) << "a block without a unit";
    const auto values = dcm_values(text);
    EXPECT_GE(values.size(), 2u);
    for (const auto& [symbol, entries] : values) {
      const std::size_t at = header.find("#define " + symbol + " ");
      ASSERT_NE(at, std::string::npos) << symbol << " is no macro of the header";
      std::string literal = header.substr(at + symbol.size() + 9, header.find('\n', at) - at - symbol.size() - 9);
      std::vector<std::string> literals;
      for (char& ch : literal) {
        if (ch == '{' || ch == '}' || ch == ',') ch = ' ';
      }
      std::istringstream words(literal);
      for (std::string w; words >> w;) literals.push_back(w);
      ASSERT_EQ(entries.size(), literals.size() + 1) << symbol;
      EXPECT_EQ(entries[0], std::to_string(literals.size())) << symbol << ": the stated count";
      for (std::size_t i = 0; i < literals.size(); ++i) {
        if (is_float) {
          EXPECT_EQ(literals[i].back(), 'f');
          EXPECT_EQ(std::strtof(entries[i + 1].c_str(), nullptr), std::strtof(literals[i].c_str(), nullptr))
              << symbol << i;
        } else {
          EXPECT_EQ(std::strtod(entries[i + 1].c_str(), nullptr), std::strtod(literals[i].c_str(), nullptr))
              << symbol << i;
        }
        ++compared;
      }
    }
    const RunResult again = mpctune("tune examples/" + name + ".yaml --dcm -", "LC_ALL=de_DE.UTF-8 LANG=de_DE.UTF-8");
    EXPECT_EQ(again.out, text) << "the same bytes in another locale";
  }
  EXPECT_GE(compared, 3 + 2 + 5);
}

// In calibration storage the DCM names the struct's fields, the limits with them.
TEST(Dcm, CalibrationStorageNamesTheFields) {
  const RunResult r = mpctune("tune examples/hdct_1to3_upshift.yaml --set header.storage=calibration --dcm -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto values = dcm_values(r.out);
  for (const char* field : {"HDCT_SYNC_CALIBRATION.ky", "HDCT_SYNC_CALIBRATION.kx",
                            "HDCT_SYNC_CALIBRATION.observer_gain", "HDCT_SYNC_CALIBRATION.torque_min_Nm",
                            "HDCT_SYNC_CALIBRATION.torque_max_Nm", "HDCT_SYNC_CALIBRATION.torque_rate_max_Nm_per_s"}) {
    EXPECT_EQ(values.count(field), 1u) << field << "\n" << r.out;
  }
  const RunResult fail = mpctune("tune examples/hdct_1to3_upshift.yaml --set mpc.prediction_horizon=3 --dcm '" +
                                 (scratch_dir() / "fail.dcm").string() + "'");
  EXPECT_NE(fail.exit_code, 0);
  EXPECT_FALSE(fs::exists(scratch_dir() / "fail.dcm")) << "written only on a pass";
  EXPECT_EQ(mpctune("tune examples/hdct_1to3_upshift.yaml --dcm - --json -").exit_code, 2) << "one stream on stdout";
}

// tune --a2l describes the calibration struct: refused (exit 2, before any work) with the
// define storage, which has no addresses; deterministic in any locale; the a2l command's bad
// input exits 2.
TEST(A2l, NeedsCalibrationStorageAndIsDeterministic) {
  const RunResult define =
      mpctune("tune examples/hdct_1to3_upshift.yaml --a2l '" + (scratch_dir() / "d.a2l").string() + "'");
  EXPECT_EQ(define.exit_code, 2);
  EXPECT_NE(define.err.find("--a2l: got '"), std::string::npos) << define.err;
  EXPECT_NE(define.err.find("expected header.storage: calibration"), std::string::npos) << define.err;
  EXPECT_FALSE(fs::exists(scratch_dir() / "d.a2l"));
  const std::string args = "tune examples/hdct_1to3_upshift.yaml --set header.storage=calibration --a2l -";
  const RunResult a = mpctune(args), b = mpctune(args, "LC_ALL=de_DE.UTF-8 LANG=de_DE.UTF-8");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(a.out.find("ASAP2_VERSION 1 71"), a.out.find("ASAP2_VERSION"));
  for (const char* name :
       {"CHARACTERISTIC HDCT_SYNC_CALIBRATION.ky ", "CHARACTERISTIC HDCT_SYNC_CALIBRATION.kx ",
        "CHARACTERISTIC HDCT_SYNC_CALIBRATION.observer_gain ", "CHARACTERISTIC HDCT_SYNC_CALIBRATION.torque_min_Nm ",
        "CHARACTERISTIC HDCT_SYNC_CALIBRATION.torque_max_Nm ",
        "CHARACTERISTIC HDCT_SYNC_CALIBRATION.torque_rate_max_Nm_per_s "}) {
    EXPECT_NE(a.out.find(name), std::string::npos) << name;
  }
  EXPECT_NE(a.out.find("      BYTE_ORDER MSB_LAST\n"), std::string::npos) << "little endian by default";
  const RunResult big = mpctune(args + " --set header.byte_order=big");
  ASSERT_EQ(big.exit_code, 0) << big.err;
  EXPECT_NE(big.out.find("      BYTE_ORDER MSB_FIRST\n"), std::string::npos) << big.out;
  // eq. 21 for the shaft: 0 < L < 2 / Ed = 3.841099973, the float values strictly inside.
  EXPECT_NE(a.out.find("VAL_BLK 0x00000000 RL_FLOAT32 0 CM_Nm_s_rad 1.1754943508222875e-38 3.841099739074707\n"),
            std::string::npos)
      << a.out;
  const RunResult missing = mpctune("a2l --elf /nonexistent.elf --a2l x.a2l");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--elf: got '/nonexistent.elf' (cannot be read)"), std::string::npos) << missing.err;
}

TEST(Header, OneStreamOnStandardOutput) {
  const RunResult r = mpctune("tune examples/hdct_1to3_upshift.yaml --header - --json -");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const RunResult h = mpctune("tune examples/hdct_1to3_upshift.yaml --header -");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_EQ(h.out.rfind("/* HDCT_SYNC_GAINS_H", 0), 0u) << "the header alone on stdout";
}

// Inputs too large to keep in tests/bad_configs: each is refused by the limits checked before
// yaml-cpp parses (docs/config.md), with exit 2 and a short message.
TEST(Cli, HugeInputsAreRefusedBeforeParsing) {
  struct Case {
    const char* file;
    std::string text;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"ten_megabytes.yaml", "name: x\n" + std::string(10 << 20, '#') + "\n", "larger than 1048576 bytes"},
      {"flow_100k_deep.yaml", "name: x\nplant: " + std::string(100000, '[') + std::string(100000, ']') + "\n",
       "nesting is deeper than 40 levels"},
      {"many_items.yaml",
       "name: [" +
           [] {
             std::string s;
             for (int i = 0; i < 524000; ++i) s += ":,";
             return s;
           }() +
           "]\n",
       "more than 60000 YAML items"},
      {"long_scalar.yaml",
       "name: x\nplant:\n  inertia: 0.1\n  damping: 0.01\n  sample_time_s: " + std::string(900000, '1') + "\n",
       "(900000 characters)"},
  };
  for (const Case& c : cases) {
    const fs::path file = scratch_dir() / c.file;
    std::ofstream(file, std::ios::binary) << c.text;
    const RunResult r = mpctune("design '" + file.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << c.file << "\n" << r.err.substr(0, 400);
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.file << "\n" << r.err.substr(0, 400);
    EXPECT_LT(r.err.size(), 400u) << c.file << ": the message echoes the input";
    EXPECT_TRUE(r.out.empty()) << c.file;
  }
}

// The fuzz dictionary (fuzz/config.dict) names every key the config reader accepts: the keys
// are read from the lists of config/src/config.cpp's expect_mapping calls (and kScenarioKeys).
TEST(Fuzz, DictionaryHasEveryConfigKey) {
  const std::string source = slurp(kSource / "config/src/config.cpp");
  const std::string dictionary = slurp(kSource / "fuzz/config.dict");
  int keys = 0;
  std::vector<std::size_t> lists;
  for (std::size_t at = source.find("expect_mapping("); at != std::string::npos;
       at = source.find("expect_mapping(", at + 1)) {
    const std::size_t open = source.find('{', at);
    if (open < source.find(';', at)) lists.push_back(open);  // a list in the call itself
  }
  lists.push_back(source.find('{', source.find("kScenarioKeys = ")));
  for (const std::size_t open : lists) {
    const std::size_t close = source.find('}', open);
    const std::string list = source.substr(open, close - open);
    for (std::size_t q = list.find('"'); q != std::string::npos; q = list.find('"', q + 1)) {
      const std::size_t end = list.find('"', q + 1);
      const std::string key = list.substr(q + 1, end - q - 1);
      EXPECT_NE(dictionary.find("=\"" + key + ":\""), std::string::npos) << key << " is missing from fuzz/config.dict";
      ++keys;
      q = end;
    }
  }
  EXPECT_GE(keys, 60);
}

// Depth is counted as YAML nests, not per colon: JSON written with " : " separators passes.
TEST(Cli, JsonStyleConfigIsAccepted) {
  const RunResult r = mpctune("design tests/cli/json_style_config.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// A bad weights: section is refused by every command that reads a config, tune included
// (which finds weights of its own and once ignored these): exit 2, the same message.
TEST(Cli, BadWeightsAreRefusedByEveryCommand) {
  for (const char* name :
       {"43_Q_wrong_length", "44_R_zero", "45_negative_Q_entry", "66_R_list_wrong_length", "110_weights_overflow"}) {
    const std::string file = std::string("tests/bad_configs/") + name + ".yaml";
    const RunResult design = mpctune("design " + file);
    ASSERT_EQ(design.exit_code, 2) << name << "\n" << design.err;
    for (const char* command : {"tune", "verify", "sim"}) {
      const RunResult r = mpctune(std::string(command) + " " + file);
      EXPECT_EQ(r.exit_code, 2) << command << " " << name << "\n" << r.err;
      EXPECT_EQ(r.err, design.err) << command << " " << name;
    }
  }
}

// Every file in tests/bad_configs starts with  # expect: exit=N message="fragment".
TEST(Cli, BadConfigCorpus) {
  const std::string prefix = "# expect: exit=", middle = " message=\"";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "tests/bad_configs")) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    const std::size_t at = first.find(middle);
    ASSERT_TRUE(first.rfind(prefix, 0) == 0 && at != std::string::npos && first.back() == '"')
        << entry.path() << ": first line " << first;
    const int expected_exit = std::stoi(first.substr(prefix.size(), at - prefix.size()));
    const std::string fragment = first.substr(at + middle.size(), first.size() - at - middle.size() - 1);
    const std::string name = entry.path().filename().string();
    const RunResult r = mpctune("design tests/bad_configs/" + name);
    EXPECT_EQ(r.exit_code, expected_exit) << name << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << name << ": stderr lacks \"" << fragment << "\"\n" << r.err;
    if (r.exit_code == 2) {  // invalid input: located, and no report
      EXPECT_NE(r.err.find(name + ":"), std::string::npos) << name << ": no file:line\n" << r.err;
      EXPECT_TRUE(r.out.empty()) << name << ": printed a report for bad input\n" << r.out;
    }
    ++files;
  }
  EXPECT_GE(files, 25);
}

}  // namespace

// Without a scenarios list every plant gets the nominal step, and with an observer section the
// same step with the observer on; no disturbance is assumed (the paper's belongs to its
// examples). The limits a run is judged against are the spec plus the verify: tolerances, in
// the JSON and stated in the text report, and each scenario's pass or fail is shown.
TEST(Cli, DefaultScenariosAndTheStatedLimits) {
  std::string text = slurp(kSource / "examples/hdct_1to3_upshift.yaml");
  const std::size_t at = text.find("  scenarios:");
  ASSERT_NE(at, std::string::npos);
  text.erase(at);  // the simulation section's scenarios list is its last entry in the file
  const fs::path config = scratch_dir() / "default_scenarios.yaml";
  std::ofstream(config) << text << "verify:\n  overshoot_tolerance: 0.002\n";
  const RunResult r = mpctune("tune '" + config.string() + "' --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& scenarios = j["simulation"]["scenarios"];
  ASSERT_EQ(scenarios.size(), 2u) << r.out;
  EXPECT_EQ(scenarios[0]["name"], "nominal");
  EXPECT_EQ(scenarios[1]["name"], "observer");
  for (const auto& s : scenarios) {
    EXPECT_TRUE(s["max_disturbance_change_Nm"].is_null() || s["max_disturbance_change_Nm"] == 0.0) << s;
  }
  EXPECT_EQ(j["simulation"]["overshoot_allowed"].get<double>(), 0.15 + 0.002);
  EXPECT_EQ(j["simulation"]["settling_time_allowed_s"].get<double>(), 0.4 + 0.01);  // one sample
  const RunResult t = mpctune("tune '" + config.string() + "'");
  EXPECT_NE(t.out.find("nominal: pass, overshoot"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("judged       on the nominal run: overshoot <= 0.152 (spec 0.15 + verify.overshoot_tolerance "
                       "0.002), settled by 0.41 s (spec 0.4 s + verify.settling_tolerance_s 0.01 s)"),
            std::string::npos)
      << t.out;
}

// mpc.prediction_horizon: auto takes the smallest Np that reaches the gain: the same design as
// the config run at that Np, and one step less is out of reach (exit 3). With weights (which
// have one entry per step) it is refused.
TEST(Cli, AutoPredictionHorizonIsTheSmallestThatReaches) {
  for (const char* overshoot : {"0.15", "0.1"}) {
    const std::string set = std::string(" --set spec.overshoot=") + overshoot;
    const RunResult a =
        mpctune("tune examples/hdct_1to3_upshift.yaml --set mpc.prediction_horizon=auto" + set + " --json -");
    ASSERT_EQ(a.exit_code, 0) << a.err;
    const auto ja = nlohmann::json::parse(a.out);
    const int np = ja["mpc"]["prediction_horizon"];
    EXPECT_TRUE(ja["mpc"]["prediction_horizon_auto"].get<bool>());
    const RunResult at = mpctune(
        "tune examples/hdct_1to3_upshift.yaml --set mpc.prediction_horizon=" + std::to_string(np) + set + " --json -");
    ASSERT_EQ(at.exit_code, 0) << at.err;
    const auto jat = nlohmann::json::parse(at.out);
    EXPECT_EQ(ja["weights"]["Q"], jat["weights"]["Q"]) << overshoot;
    EXPECT_EQ(ja["mpc"]["Kx"], jat["mpc"]["Kx"]) << overshoot;
    const RunResult below =
        mpctune("tune examples/hdct_1to3_upshift.yaml --set mpc.prediction_horizon=" + std::to_string(np - 1) + set +
                " --json -");
    EXPECT_EQ(below.exit_code, 3) << overshoot << ": Np = " << np - 1 << "\n" << below.out;
    EXPECT_TRUE(ja["mpc"]["horizon_below"].is_null()) << "the envelope rule's horizon is the tuner's search";
  }
  // With the closed_loop rule auto takes the gentlest design over Np up to mpc.horizon_bound and
  // the smallest Np that realizes it; the JSON carries what shows the horizon below short. The
  // same design at that Np given is the same gains; at a shorter Np the design needs more
  // torque, and the JSON says a gentler one exists and where.
  const std::string rule_set = "--set spec.settling_rule=closed_loop ";
  const RunResult rule =
      mpctune("tune examples/hdct_1to3_upshift.yaml " + rule_set + "--set mpc.prediction_horizon=auto --json -");
  ASSERT_EQ(rule.exit_code, 0) << rule.err;
  const auto jr = nlohmann::json::parse(rule.out);
  const int rule_np = jr["mpc"]["prediction_horizon"].get<int>();
  const auto& below = jr["mpc"]["horizon_below"];
  ASSERT_TRUE(below.is_object()) << rule.out;
  EXPECT_EQ(below["prediction_horizon"].get<int>(), rule_np - 1);
  EXPECT_TRUE(below["certified"].get<bool>());
  EXPECT_EQ(jr["spec"]["closed_loop"]["horizon_bound"], 60);
  EXPECT_TRUE(jr["spec"]["closed_loop"]["gentler"].is_null());
  const RunResult same = mpctune("tune examples/hdct_1to3_upshift.yaml " + rule_set +
                                 "--set mpc.prediction_horizon=" + std::to_string(rule_np) + " --json -");
  ASSERT_EQ(same.exit_code, 0) << same.err;
  const auto js = nlohmann::json::parse(same.out);
  EXPECT_EQ(js["mpc"]["Kx"], jr["mpc"]["Kx"]);
  EXPECT_TRUE(js["spec"]["closed_loop"]["gentler"].is_null());
  const RunResult shorter = mpctune("tune examples/hdct_1to3_upshift.yaml " + rule_set + "--json -");  // Np = 6
  ASSERT_EQ(shorter.exit_code, 0) << shorter.err;
  const auto jsh = nlohmann::json::parse(shorter.out);
  const auto& gentler = jsh["spec"]["closed_loop"]["gentler"];
  ASSERT_TRUE(gentler.is_object()) << shorter.out;
  EXPECT_EQ(gentler["prediction_horizon"], rule_np);
  EXPECT_EQ(gentler["objective"], "peak_torque");
  EXPECT_EQ(gentler["value"], jr["spec"]["closed_loop"]["predicted_peak_torque_Nm"]);
  EXPECT_EQ(gentler["here_value"], jsh["spec"]["closed_loop"]["predicted_peak_torque_Nm"]);
  EXPECT_LT(gentler["value"].get<double>(), gentler["here_value"].get<double>());
  const RunResult weights = mpctune("verify examples/paper_table2.yaml --set mpc.prediction_horizon=auto");
  EXPECT_EQ(weights.exit_code, 2);
  EXPECT_NE(weights.err.find("--set: mpc.prediction_horizon: got auto with a weights: section"), std::string::npos)
      << weights.err;
}

// robustness: {require: true}: a design whose robust spec fails is a failed verification (exit
// 5) with the reason in words, and no header is written; without require the same study is a
// report only, and the header is written. The JSON carries the margins (null only without a
// crossing) and the counts.
TEST(Cli, RobustnessRequireFailsAndWritesNoHeader) {
  const fs::path header = scratch_dir() / "robust_require.h";
  fs::remove(header);
  const std::string box = "--set 'robustness={samples: 30, inertia: 0.4, damping: 0.5}'";
  const RunResult strict = mpctune("tune examples/hdct_1to3_upshift.yaml " + box +
                                   " --set robustness.require=true --header '" + header.string() + "' --json -");
  EXPECT_EQ(strict.exit_code, 5) << strict.err;
  EXPECT_FALSE(fs::exists(header));
  EXPECT_NE(strict.err.find("mpctune: fail: robustness.require: the robustness study misses the spec"),
            std::string::npos)
      << strict.err;
  const nlohmann::json j = nlohmann::json::parse(strict.out);
  EXPECT_EQ(j["verdict"], "fail");
  const auto& r = j["robustness"];
  EXPECT_EQ(r["samples"], 30);
  EXPECT_LT(r["samples_passed"].get<int>() + r["corners_passed"].get<int>(), 30 + 4);
  EXPECT_EQ(r["pass"], false);
  for (const char* key : {"gain_margin_db", "phase_margin_deg", "delay_margin_s"})
    EXPECT_TRUE(r[key].is_number()) << key;

  const RunResult loose =
      mpctune("tune examples/hdct_1to3_upshift.yaml " + box + " --header '" + header.string() + "'");
  EXPECT_EQ(loose.exit_code, 0) << loose.err;
  EXPECT_TRUE(fs::exists(header));
  EXPECT_NE(loose.out.find("robustness   30 samples (seed 1)"), std::string::npos) << loose.out;
  EXPECT_NE(loose.out.find("margins      gain "), std::string::npos) << loose.out;
  fs::remove(header);
}

// The robustness study on --jobs 1, 2 and 3 writes the same bytes (the JSON report and the
// readable one) for tune, verify and sim; another seed writes other numbers. A bad --jobs is
// exit 2 naming the option and the value, for these commands and for sweep, with the JSON error.
TEST(Cli, RobustnessIsTheSameOnAnyNumberOfJobs) {
  const fs::path dir = scratch_dir();
  const std::string weights =
      "--set 'weights={Q: [0.000688872242, 0.000430162676, 0.000381656864, 0.000427533523, "
      "0.000674662704, 0.0196786802], R: 1}'";
  const std::string box = " --set 'robustness={samples: 24, seed: 5, inertia: 0.3, damping: 0.5, noise_std: 0.5}'";
  for (const std::string command : {"tune", "verify", "sim"}) {
    const std::string run =
        command + " examples/hdct_1to3_upshift.yaml" + (command == "tune" ? "" : " " + weights) + box;
    std::string json, text;
    for (const char* jobs : {"1", "2", "3"}) {
      const fs::path file = dir / ("jobs" + std::string(jobs) + ".json");
      const RunResult r = mpctune(run + " --jobs " + jobs + " --json '" + file.string() + "'");
      ASSERT_LE(r.exit_code, 5) << command << " " << jobs << r.err;
      const std::string written = slurp(file);
      ASSERT_NE(written.find("\"robustness\": {"), std::string::npos) << command;
      if (json.empty()) {
        json = written;
        text = r.out;
        continue;
      }
      EXPECT_EQ(written, json) << command << " on " << jobs << " jobs";
      EXPECT_EQ(r.out, text) << command << " on " << jobs << " jobs";
    }
    const RunResult other = mpctune(run + " --set robustness.seed=6 --jobs 3 --json -");
    EXPECT_NE(nlohmann::json::parse(other.out)["robustness"]["sample_statistics"],
              nlohmann::json::parse(json)["robustness"]["sample_statistics"])
        << command;
  }
  for (const std::string command : {"tune", "verify", "sim", "sweep"}) {
    const std::string run = command + " examples/hdct_1to3_upshift.yaml" +
                            (command == "sweep" ? " --set spec.overshoot=0.1:0.2:2" : std::string());
    for (const std::string bad : {"0", "-1", "abc", "1.5", "5000"}) {
      const fs::path file = dir / "bad_jobs.json";
      fs::remove(file);
      const RunResult r = mpctune(run + " --jobs=" + bad + " --json '" + file.string() + "'");
      EXPECT_EQ(r.exit_code, 2) << command << " --jobs " << bad;
      EXPECT_EQ(r.err.rfind(
                    "mpctune: error: --jobs: got '" + bad + "'; expected a whole number of threads from 1 to 1024", 0),
                0u)
          << command << "\n"
          << r.err;
      EXPECT_EQ(r.out, "") << command << " --jobs " << bad;
      ASSERT_TRUE(fs::exists(file)) << command << " --jobs " << bad;
      EXPECT_EQ(nlohmann::json::parse(slurp(file))["error"]["field"], "--jobs") << command;
    }
  }
  EXPECT_EQ(mpctune("tune examples/hdct_1to3_upshift.yaml --jobs -1").exit_code, 2);  // -1 as the value, not an option
}

namespace {

const char* kScheduleConfig = R"(name: sched_cli
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec: {overshoot: 0.15, settling_time_s: 0.4, settling_band_rpm: 50, settling_rule: envelope}
mpc: {prediction_horizon: auto}
schedule:
  - {name: up_1_3}
  - name: up_3_5
    shift: {motor_speed_rpm: 4000, from_ratio: 10.318, to_ratio: 6.5}
    plant: {inertia: 0.025}
  - name: down_3_1
    shift: {motor_speed_rpm: 1500, from_ratio: 10.318, to_ratio: 27.806}
    spec: {settling_band: 0.02, overshoot: 0.1}
)";

// A schedule's text report is a table of its points; its JSON has a schedule list whose entries
// are the JSON of each point's design run alone (its name in place of the run's own keys).
TEST(Cli, ScheduleReportsATableAndEachPointAsASingleDesign) {
  const fs::path dir = scratch_dir();
  std::ofstream(dir / "schedule.yaml") << kScheduleConfig;
  const RunResult text = mpctune("tune '" + (dir / "schedule.yaml").string() + "'");
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("schedule: 3 points, the nominal scenario of each\n\n"
                          "point     poles                  Np/Nc  overshoot  settling  peak torque  verdict\n"
                          "up_1_3    0.902395 +- 0.137397i  6/1    0.1505     0.32 s    36.53 N m    pass\n"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("\nverdict      pass\n"), std::string::npos) << text.out;
  const RunResult r = mpctune("tune '" + (dir / "schedule.yaml").string() + "' --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::ordered_json::parse(r.out);
  EXPECT_EQ(j["verdict"], "pass");
  ASSERT_EQ(j["schedule"].size(), 3u);
  std::ofstream(dir / "up_3_5.yaml")
      << "name: sched_cli\nplant: {inertia: 0.025, damping: 0.0011, sample_time_s: 0.01}\n"
         "shift: {motor_speed_rpm: 4000, from_ratio: 10.318, to_ratio: 6.5}\n"
         "spec: {overshoot: 0.15, settling_time_s: 0.4, settling_band_rpm: 50, settling_rule: envelope}\n"
         "mpc: {prediction_horizon: auto}\n";
  const RunResult alone = mpctune("tune '" + (dir / "up_3_5.yaml").string() + "' --json -");
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  auto single = nlohmann::ordered_json::parse(alone.out);
  for (const char* key : {"tool", "command", "config", "name"}) single.erase(key);
  auto entry = j["schedule"][1];
  EXPECT_EQ(entry["name"], "up_3_5");
  entry.erase("name");
  EXPECT_EQ(entry, single);
  for (const char* key : {"Kx", "Ky"}) EXPECT_FALSE(j["schedule"][2]["mpc"][key].is_null()) << key;
  EXPECT_FALSE(j["schedule"][2]["weights"].is_null());
  EXPECT_FALSE(j["schedule"][2]["simulation"].is_null());
}

// The schedule's verdict and exit code are the worst point's, and each failure is named.
TEST(Cli, ScheduleExitsWithTheWorstPointsCode) {
  const fs::path dir = scratch_dir();
  std::ofstream(dir / "schedule_fail.yaml")
      << std::string(kScheduleConfig) +
             "  - {name: fixed_np, mpc: {prediction_horizon: 6}, shift: "
             "{motor_speed_rpm: 4000, from_ratio: 10.318, to_ratio: 6.5}, plant: {inertia: 0.025}}\n"
             "  - {name: misses, mpc: {prediction_horizon: 6}, shift: "
             "{motor_speed_rpm: 1500, from_ratio: 10.318, to_ratio: 27.806}}\n";
  const RunResult r = mpctune("tune '" + (dir / "schedule_fail.yaml").string() + "' --json -");
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["schedule"].size(), 5u);
  EXPECT_EQ(j["schedule"][3]["exit_code"], 3);
  EXPECT_EQ(j["schedule"][4]["exit_code"], 5) << j["schedule"][4]["failure"];
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_EQ(j["exit_code"], 5);
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_EQ(j["failure"].get<std::string>().rfind("schedule point misses: ", 0), 0u) << j["failure"];
  const RunResult text = mpctune("tune '" + (dir / "schedule_fail.yaml").string() + "'");
  EXPECT_NE(text.out.find("fail         fixed_np: no diagonal weights"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("verdict      fail (exit 5, the worst point's)"), std::string::npos) << text.out;
  // What has no meaning per schedule yet is refused before any work, naming the option.
  const RunResult csv = mpctune("sim '" + (dir / "schedule_fail.yaml").string() + "' --csv -");
  EXPECT_EQ(csv.exit_code, 2);
  EXPECT_NE(csv.err.find("mpctune: error: --csv: got '-' with a schedule: section"), std::string::npos) << csv.err;
  EXPECT_TRUE(csv.out.empty()) << csv.out;
  // compare and sweep run one design per config: a schedule is refused at its line.
  for (const std::string& command :
       {std::string("compare examples/hdct_1to3_upshift.yaml"), std::string("sweep --set spec.overshoot=0.1:0.2:2")}) {
    const RunResult refused = mpctune(command.substr(0, command.find(' ')) + " '" +
                                      (dir / "schedule_fail.yaml").string() + "'" + command.substr(command.find(' ')));
    EXPECT_EQ(refused.exit_code, 2) << command << "\n" << refused.err;
    EXPECT_NE(refused.err.find("schedule_fail.yaml:6: schedule: got a schedule of 5 points for "), std::string::npos)
        << command << "\n"
        << refused.err;
  }
}

}  // namespace

namespace {

/// The text of `#define NAME ...` in `header` after the name, or "" without one.
std::string macro_value(const std::string& header, const std::string& name) {
  const std::size_t at = header.find("#define " + name + " ");
  if (at == std::string::npos) return "";
  const std::size_t begin = at + name.size() + 9;
  return header.substr(begin, header.find('\n', begin) - begin);
}

// --header on a schedule: one header whose tables hold, at each point's index, the values the
// same design run alone emits (bit for bit, as literals), and none when a point fails.
TEST(Header, ScheduleTablesHoldEachPointAlone) {
  const fs::path dir = scratch_dir();
  const fs::path header = dir / "four_shift.h", single = dir / "down_5_3.h";
  const RunResult r = mpctune("tune examples/four_shift_schedule.yaml --header '" + header.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = slurp(header);
  EXPECT_EQ(macro_value(text, "FOUR_SHIFT_POINTS"), "4");
  EXPECT_EQ(macro_value(text, "FOUR_SHIFT_POINT_DOWN_5_3"), "3");
  // down_5_3 alone: its values at the top level (the rest of the file as it is).
  const RunResult alone = mpctune(
      "tune examples/four_shift_schedule.yaml --set shift.motor_speed_rpm=1800 "
      "--set shift.from_ratio=6.2 --set shift.to_ratio=10.318 --set plant.inertia=0.0214 "
      "--set spec.overshoot=0.1 --set 'schedule=[{name: x}]' --header '" +
      single.string() + "'");
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  const std::string one = slurp(single);
  const std::string kx = macro_value(text, "FOUR_SHIFT_KX_TABLE"), ky = macro_value(text, "FOUR_SHIFT_KY_TABLE");
  const std::string row = macro_value(one, "FOUR_SHIFT_KX_TABLE");  // "{ { ... } }": one point's table
  EXPECT_NE(kx.find(", " + row.substr(2, row.size() - 4) + " }"), std::string::npos) << kx << "\n" << row;
  EXPECT_NE(ky.find(", " + macro_value(one, "FOUR_SHIFT_KY_TABLE").substr(2)), std::string::npos) << ky << "\n" << one;
  EXPECT_NE(macro_value(text, "FOUR_SHIFT_AD_TABLE").find(", " + macro_value(one, "FOUR_SHIFT_AD_TABLE").substr(2)),
            std::string::npos);
  // A failing point: no header, an existing file left as it was.
  std::ofstream(dir / "failing.yaml") << slurp(kSource / "examples/four_shift_schedule.yaml")
                                      << "  - {name: short_np, mpc: {prediction_horizon: 6}, shift: "
                                         "{motor_speed_rpm: 1800, from_ratio: 6.2, to_ratio: 10.318}}\n";
  std::ofstream(dir / "kept.h") << "kept";
  const RunResult failed =
      mpctune("tune '" + (dir / "failing.yaml").string() + "' --header '" + (dir / "kept.h").string() + "'");
  EXPECT_NE(failed.exit_code, 0);
  EXPECT_EQ(slurp(dir / "kept.h"), "kept");
  // An index macro beyond 31 characters is refused before any work, at the point's name.
  const RunResult longer = mpctune(
      "tune examples/four_shift_schedule.yaml --set header.prefix=FOUR_SHIFT_SCHEDU "
      "--header '" +
      (dir / "long.h").string() + "'");
  EXPECT_EQ(longer.exit_code, 2);
  EXPECT_NE(longer.err.find("four_shift_schedule.yaml:36: schedule[2].name: got 'down_3_1', whose index macro "
                            "FOUR_SHIFT_SCHEDU_POINT_DOWN_3_1 has 32 characters"),
            std::string::npos)
      << longer.err;
  EXPECT_FALSE(fs::exists(dir / "long.h"));
}

}  // namespace
