// mpctune command line: one options struct per command, one exit path (docs/design.md §4).
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <vector>

#include "a2l.hpp"
#include "built_with.hpp"
#include "compare.hpp"
#include "input.hpp"
#include "mpctune/codegen/calibration.hpp"
#include "mpctune/codegen/header.hpp"
#include "mpctune/config/config.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"
#include "mpctune/core/version.hpp"
#include "mpctune/study/parallel.hpp"
#include "mpctune/study/study.hpp"
#include "output.hpp"
#include "plot.hpp"
#include "report.hpp"
#include "sweep.hpp"

namespace mpctune::cli {
namespace {

struct Options {
  std::string config;
  std::string json;                 // "" = none, "-" = stdout
  std::string csv;                  // tune, verify, sim: the traces
  std::string plot;                 // tune, verify, sim: .svg or .png
  std::string header;               // tune: the C gain header
  std::string report;               // tune, verify, sim: the HTML report
  std::string dcm;                  // tune: the calibration values as a DAMOS DCM file
  std::string a2l;                  // tune: the ASAP2 description of the calibration struct
  std::vector<std::string> set;     // --set KEY=VALUE, in order
  std::optional<std::string> jobs;  // tune, verify, sim: threads for the robustness study (none: every core)
  bool quiet = false;               // no readable report and no progress line
  bool verbose = false;             // every stage on standard error, with its time
  // poles
  std::string overshoot, settling_time, sample_time, band = format_number(kDefaultSettlingBand), rule = "envelope";
};

/// What a long run is doing, on standard error: with --verbose every stage as a line with the
/// time since the start; otherwise, on a terminal, one line rewritten in place once the run has
/// taken a second, and cleared at the end. Never with --quiet, never into a file or pipe.
class ProgressLine {
 public:
  explicit ProgressLine(const Options& o)
      : verbose_(o.verbose && !o.quiet), terminal_(!o.quiet && ::isatty(STDERR_FILENO) == 1) {}
  ~ProgressLine() {
    if (shown_) std::cerr << "\r\033[K" << std::flush;
  }
  void operator()(const std::string& stage) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (verbose_) {
      std::cerr << "mpctune: " << readable(elapsed, 3) << " s: " << stage << "\n";
    } else if (terminal_ && elapsed > 1.0) {
      std::cerr << "\r\033[Kmpctune: " << stage << " ..." << std::flush;
      shown_ = true;
    }
  }

 private:
  bool verbose_, terminal_, shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// The study command a subcommand names (CLI11 has accepted only these names).
StudyCommand study_command(const std::string& name) {
  for (StudyCommand c : {StudyCommand::kDesign, StudyCommand::kTune, StudyCommand::kVerify}) {
    if (name == to_string(c)) return c;
  }
  return StudyCommand::kSim;
}

/// With header.storage: calibration, FILE.c is written beside FILE.h and includes it by name:
/// a file, not standard output, whose name an #include "..." holds as it is.
void check_calibration_header(const std::string& header) {
  const std::string name = std::filesystem::path(header).filename().string();
  const bool plain = name.size() > 2 && name.compare(name.size() - 2, 2, ".h") == 0 &&
                     std::all_of(name.begin(), name.end(), [](char ch) {
                       return std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_' || ch == '-' || ch == '.';
                     });
  if (!header.empty() && (header == "-" || !plain)) {
    throw Error(ErrorKind::kInvalidInput, "--header", quoted(header),
                "a file FILE.h (letters, digits, _, - and .) with header.storage: calibration, which also writes "
                "FILE.c beside it, including FILE.h");
  }
}

/// The files a design, tune, verify, sim or poles run reads and writes (check_distinct_files);
/// with `calibration_source`, FILE.c beside --header's FILE.h too.
void check_files(const Options& o, bool calibration_source) {
  std::vector<NamedFile> outputs{{"--json", o.json},     {"--csv", o.csv}, {"--plot", o.plot}, {"--report", o.report},
                                 {"--header", o.header}, {"--dcm", o.dcm}, {"--a2l", o.a2l}};
  if (calibration_source && !o.header.empty()) {
    outputs.push_back({"--header's .c", calibration_source_name(o.header)});
  }
  check_distinct_files({{"CONFIG", o.config}}, outputs);
}

/// design, tune, verify and sim on a config with a schedule: every point through the study, a
/// report per point, the worst point's verdict and exit code for the whole.
void run_schedule_command(const Options& o, const LoadedConfig& loaded, Report& report, int jobs) {
  for (const auto& [option, value] :
       {std::pair{"--csv", o.csv}, {"--plot", o.plot}, {"--report", o.report}, {"--dcm", o.dcm}, {"--a2l", o.a2l}}) {
    if (!value.empty()) {
      throw Error(ErrorKind::kInvalidInput, option, quoted(value) + " with a schedule: section",
                  "no " + std::string(option) + " for a schedule (the JSON report holds every point)");
    }
  }
  if (!o.header.empty() && loaded.config.header_calibration) {
    throw Error(ErrorKind::kInvalidInput, "header.storage", "calibration with a schedule: section",
                "define (a schedule's header holds its tables as macros)");
  }
  if (!o.header.empty()) {  // every index macro P_POINT_<NAME> within C89's 31 characters
    for (const SchedulePoint& p : loaded.config.schedule) {
      const std::string macro = loaded.config.header_prefix + "_POINT_" + upper_case(p.name);
      if (macro.size() > kMaxIdentifierLength) {
        throw locate(Error(ErrorKind::kInvalidInput, p.path + ".name",
                           quoted(p.name) + ", whose index macro " + macro + " has " + std::to_string(macro.size()) +
                               " characters",
                           "a name that keeps it within " + std::to_string(kMaxIdentifierLength) +
                               " (or a shorter header.prefix)"),
                     loaded.source);
      }
    }
  }
  ProgressLine progress(o);
  const std::vector<PointStudy> points = run_schedule(
      study_command(report.command), loaded.config, !o.header.empty(),
      [&](const std::string& stage) { progress(stage); }, jobs);
  report.config = loaded.config;
  const Report* worst = nullptr;
  for (const PointStudy& p : points) {
    Report point;
    static_cast<Study&>(point) = p.study;
    point.command = report.command;
    point.config_file = report.config_file;
    point.point = p.name;
    point.exit_code = exit_code(point.verdict);
    report.schedule.push_back(std::move(point));
  }
  for (const Report& point : report.schedule) {
    if (!worst || point.exit_code > worst->exit_code) worst = &point;
  }
  report.verdict = worst->verdict;
  report.exit_code = worst->exit_code;
  if (!worst->failure.empty()) report.failure = "schedule point " + worst->point + ": " + worst->failure;
  if (o.header.empty() || !report.failure.empty()) return;  // a header only when every point passed
  std::vector<PointArtifact> artifacts;
  for (const PointStudy& p : points) artifacts.push_back({p.name, *p.study.artifact});
  report.header_text = render_schedule_header(
      artifacts, {std::filesystem::path(report.config_file).filename().string(), report.config_text,
                  std::filesystem::path(o.header).filename().string(), o.set});
}

/// design, tune, verify and sim: the config file, read once, through the study; an error the
/// study finds is placed at its key's line.
void run_config_command(const Options& o, Report& report, bool& outputs_checked) {
  report.config_file = config_name(o.config);
  const int jobs = parse_jobs(o.jobs);
  const std::string text = read_config_file(o.config);
  report.config_text = text;
  report.overrides = o.set;
  std::vector<Override> overrides;
  for (const std::string& item : o.set) overrides.push_back(parse_override(item));
  const LoadedConfig loaded = load_config(report.config_file, text, overrides);
  if (loaded.config.header_calibration) {
    check_calibration_header(o.header);
    outputs_checked = false;  // a clash with FILE.c is a usage error of the outputs: no error JSON either
    check_files(o, true);
    outputs_checked = true;
  }
  if (!o.a2l.empty() && !loaded.config.header_calibration) {
    throw Error(ErrorKind::kInvalidInput, "--a2l", quoted(o.a2l) + " with header.storage: define",
                "header.storage: calibration (an A2L describes the calibration struct, which has addresses)");
  }
  if (!loaded.config.schedule.empty()) {
    run_schedule_command(o, loaded, report, jobs);
    return;
  }
  try {
    ProgressLine progress(o);
    static_cast<Study&>(report) = run_study(
        study_command(report.command), loaded.config, !o.header.empty() || !o.dcm.empty() || !o.a2l.empty(),
        [&](const std::string& stage) { progress(stage); }, jobs);
    report.exit_code = exit_code(report.verdict);
    if (report.artifact) {
      const HeaderSource source{std::filesystem::path(report.config_file).filename().string(), text,
                                std::filesystem::path(o.header).filename().string(), o.set};
      report.header_text = render_header(*report.artifact, source);
      if (report.artifact->calibration && !o.header.empty()) {
        report.calibration_text = render_calibration_source(*report.artifact, source);
      }
      if (!o.dcm.empty()) report.dcm_text = render_dcm(*report.artifact, source);
      if (!o.a2l.empty()) report.a2l_text = render_a2l(*report.artifact, source);
      if (o.header.empty()) report.header_text.clear();
    }
  } catch (const Error& e) {
    throw locate(e, loaded.source);
  }
}

double option_number(const std::string& text, const char* option) {
  std::string why;
  const auto value = parse_decimal(text, &why);
  if (!value) {
    throw Error(ErrorKind::kInvalidInput, option, quoted(text) + why, kDecimalExpected);
  }
  return *value;
}

void run_poles_command(const Options& o, Report& report) {
  TransientSpec spec;
  spec.overshoot = option_number(o.overshoot, "--overshoot");
  spec.settling_time_s = option_number(o.settling_time, "--settling-time");
  spec.settling_band = option_number(o.band, "--band");
  const auto rule = settling_rule_from_string(o.rule);
  if (rule == SettlingRule::kClosedLoop) {
    throw Error(ErrorKind::kInvalidInput, "--rule", "'" + o.rule + "'",
                "envelope, damped_envelope or classic: the closed_loop rule predicts a plant's step, which "
                "poles has not (mpctune design CONFIG shows its poles)");
  }
  if (!rule) {
    throw Error(ErrorKind::kInvalidInput, "--rule", "'" + o.rule + "'", "envelope, damped_envelope or classic");
  }
  spec.rule = *rule;
  const double T = option_number(o.sample_time, "--sample-time");
  if (!(T > 0.0)) {
    throw Error(ErrorKind::kInvalidInput, "--sample-time", o.sample_time, "a time > 0 [s]");
  }
  report.spec = spec;
  report.sample_time_s = T;
  try {
    report.second_order = second_order_from_spec(spec);
    const auto pair = dominant_poles(*report.second_order, T);
    report.poles = {pair[0], pair[1]};
  } catch (const Error& e) {
    // core names the config keys; here they are command-line options.
    for (const auto& [key, option] : {std::pair{"spec.overshoot", "--overshoot"},
                                      {"spec.settling_time_s", "--settling-time"},
                                      {"spec.settling_band", "--band"},
                                      {"spec.settling_rule", "--rule"},
                                      {"plant.sample_time_s", "--sample-time"}}) {
      if (e.field() == key) throw e.renamed(option);
    }
    throw;
  }
}

/// A figure's name must end in .svg or .png ("" is no figure).
void check_figure_name(const std::string& plot) {
  if (!plot.empty() && figure_format(plot).empty()) {
    throw Error(ErrorKind::kInvalidInput, "--plot", "'" + plot + "'", "a file name ending in .svg or .png");
  }
}

/// Usage checks on the outputs of a command with rows (sweep, compare), before any work.
void check_row_outputs(const std::string& csv, const std::string& json, const std::string& plot) {
  if (csv == "-" && json == "-") {
    throw Error(ErrorKind::kInvalidInput, "--json, --csv", "both as - (standard output)", "at most one");
  }
  check_figure_name(plot);
}

/// Usage checks on the output options, before any work: one stream on standard output, and a
/// figure type we can draw.
void check_outputs(const Options& o) {
  const int on_stdout = (o.json == "-") + (o.csv == "-") + (o.header == "-") + (o.dcm == "-") + (o.a2l == "-");
  if (on_stdout > 1) {
    throw Error(ErrorKind::kInvalidInput, "--json, --csv, --header, --dcm, --a2l",
                "more than one of them as - (standard output)", "at most one");
  }
  check_figure_name(o.plot);
  const std::size_t n = o.report.size();
  if (!o.report.empty() && (n <= 5 || o.report.compare(n - 5, 5, ".html") != 0)) {
    throw Error(ErrorKind::kInvalidInput, "--report", quoted(o.report), "a file name ending in .html");
  }
}

void emit(const Options& o, const Report& report) {
  // Standard output carries either the readable report or one machine-readable stream.
  if (!o.quiet && o.json != "-" && o.csv != "-" && o.header != "-" && o.dcm != "-" && o.a2l != "-")
    std::cout << to_text(report) << std::flush;
  // The JSON report goes last, so that it never claims a success a later write failed.
  if (!report.calibration_text.empty()) {
    write_outputs({{o.header, report.header_text}, {calibration_source_name(o.header), report.calibration_text}});
  } else if (!report.header_text.empty()) {
    write_output(o.header, report.header_text);
  }
  if (!report.dcm_text.empty()) write_output(o.dcm, report.dcm_text);
  if (!report.a2l_text.empty()) write_output(o.a2l, report.a2l_text);
  if (!o.plot.empty() && report.closed_loop) write_plot(o.plot, report);
  if (!o.report.empty()) {
    write_output(o.report, to_html(report, report.closed_loop ? figure_svg(report, o.report) : std::string()));
  }
  if (!o.csv.empty() && report.closed_loop) write_output(o.csv, to_csv(*report.closed_loop));
  if (!o.json.empty()) write_output(o.json, to_json(report).dump(2) + "\n");
  if (!report.failure.empty()) std::cerr << "mpctune: fail: " << report.failure << "\n";
}

/// The footer of --help: what each exit code means (docs/design.md §4).
constexpr const char* kExitCodeHelp = R"(Exit codes:
  0  pass: everything asked for was done and every check passed
  1  internal error (a bug: please report it)
  2  invalid input: a config value, an option or the command line; nothing is written
  3  infeasible: no controller of this form meets the request (the reason is printed)
  4  the weights' solver stopped without an answer
  5  verification failed: poles, the simulated spec or the float check missed
  6  an output could not be written; the file is left as it was)";

/// A bash completion script from the same definitions as --help: the commands, each one's
/// options, and file names after an option that takes a FILE and for CONFIG.
std::string bash_completion(const CLI::App& app) {
  std::string commands, cases, file_options;
  for (const CLI::App* sub : app.get_subcommands({})) {
    commands += sub->get_name() + " ";
    std::string options;
    for (const CLI::Option* opt : sub->get_options()) {
      for (const std::string& name : opt->get_lnames()) {
        options += (options.empty() ? "--" : " --") + name;
        if (opt->get_type_name() == "FILE" && file_options.find("--" + name + "|") == std::string::npos) {
          file_options += "--" + name + "|";
        }
      }
    }
    cases += "    " + sub->get_name() + ") options=\"" + options + "\" ;;\n";
  }
  file_options.pop_back();
  return "# bash completion for mpctune, generated by `mpctune --bash-completion` from the definitions\n"
         "# behind its --help.\n"
         "_mpctune() {\n"
         "  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]} options\n"
         "  if [ \"$COMP_CWORD\" -eq 1 ]; then\n"
         "    COMPREPLY=($(compgen -W \"" +
         commands +
         "--help --version\" -- \"$cur\"))\n"
         "    return\n"
         "  fi\n"
         "  case \"$prev\" in\n"
         "    " +
         file_options +
         ") COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n"
         "  esac\n"
         "  case \"${COMP_WORDS[1]}\" in\n" +
         cases +
         "    *) options=\"\" ;;\n"
         "  esac\n"
         "  if [[ $cur == -* ]]; then\n"
         "    COMPREPLY=($(compgen -W \"$options\" -- \"$cur\"))\n"
         "  else\n"
         "    COMPREPLY=($(compgen -f -- \"$cur\"))\n"
         "  fi\n"
         "}\n"
         "complete -o filenames -F _mpctune mpctune\n";
}

int run(int argc, char** argv) {
  CLI::App app{"mpctune: from a gear-shift speed requirement to verified MPC gains", "mpctune"};
  app.set_version_flag("--version", std::string("mpctune ") + MPCTUNE_VERSION + "\nbuilt with " + MPCTUNE_BUILT_WITH);
  app.require_subcommand(1);
  app.footer(kExitCodeHelp);
  Options o;
  auto add_common = [&](CLI::App* sub, bool with_config) {
    if (with_config) {
      sub->add_option("CONFIG", o.config, "YAML configuration (- for standard input)")->required()->type_name("FILE");
    }
    sub->add_option("--json", o.json, "also write the report as JSON to FILE (- for stdout)")->type_name("FILE");
    sub->add_flag("--quiet", o.quiet, "no readable report on standard output and no progress line");
    if (with_config) {
      sub->add_flag("--verbose", o.verbose, "every stage on standard error, with the time it started");
      sub->add_option("--set", o.set, "use VALUE for the config key KEY (a path such as spec.overshoot); repeatable")
          ->type_name("KEY=VALUE")
          ->take_all()
          ->allow_extra_args(false);
    }
  };
  add_common(app.add_subcommand("design", "plant, discrete plant, poles and Ackermann gain"), true);
  auto add_outputs = [&](CLI::App* sub) {
    sub->add_option("--csv", o.csv, "write the simulated traces as CSV to FILE (- for stdout)")->type_name("FILE");
    sub->add_option("--plot", o.plot, "draw the simulated traces to FILE.svg or FILE.png")->type_name("FILE");
    sub->add_option("--report", o.report,
                    "write a self-contained HTML report (config, design, figure, verdict) to FILE.html")
        ->type_name("FILE");
    sub->add_option("--jobs", o.jobs,
                    "threads to run the robustness: section's samples and corners on (default: every core)")
        ->type_name("INT");
  };
  CLI::App* tune = app.add_subcommand("tune", "design, weights Q and R that reproduce the gain, closed-loop check");
  add_common(tune, true);
  add_outputs(tune);
  tune->add_option("--header", o.header, "write the C gain header to FILE when everything passed")->type_name("FILE");
  tune->add_option("--dcm", o.dcm, "write the calibratable values as a DAMOS DCM file to FILE when everything passed")
      ->type_name("FILE");
  tune->add_option("--a2l", o.a2l,
                   "write the ASAP2 (A2L) description of the calibration struct to FILE when "
                   "everything passed (header.storage: calibration)")
      ->type_name("FILE");
  CLI::App* sim = app.add_subcommand("sim", "closed-loop scenarios with the config's weights (or the Ackermann gain)");
  add_common(sim, true);
  add_outputs(sim);
  CLI::App* verify = app.add_subcommand("verify", "the config's weights: MPC gain, poles and closed loop");
  add_common(verify, true);
  add_outputs(verify);
  CLI::App* poles = app.add_subcommand("poles", "discrete poles of a transient spec (no config)");
  poles->add_option("--overshoot", o.overshoot, "maximum overshoot, a fraction in [0, 1)")
      ->required()
      ->type_name("FLOAT");
  poles->add_option("--settling-time", o.settling_time, "settling time [s]")->required()->type_name("FLOAT");
  poles->add_option("--sample-time", o.sample_time, "sample time [s]")->required()->type_name("FLOAT");
  poles->add_option("--band", o.band, "settling band, a fraction of the step (default " + o.band + ")")
      ->type_name("FLOAT");
  poles->add_option("--rule", o.rule, "envelope (default), damped_envelope or classic")->type_name("RULE");
  add_common(poles, false);
  SweepOptions sweep_options;
  CLI::App* sweep = app.add_subcommand("sweep", "tune at every point of a grid over config keys; one row per point");
  sweep->add_option("CONFIG", sweep_options.config, "YAML configuration (- for standard input)")
      ->required()
      ->type_name("FILE");
  sweep
      ->add_option(
          "--set", sweep_options.set,
          "sweep KEY over COUNT values from START to STOP (KEY=START:STOP:COUNT), or set it (KEY=VALUE); repeatable")
      ->type_name("KEY=RANGE|VALUE")
      ->take_all()
      ->allow_extra_args(false)
      ->required();
  sweep->add_option("--jobs", sweep_options.jobs, "threads to run the points on (default: every core)")
      ->type_name("INT");
  sweep->add_option("--csv", sweep_options.csv, "write the rows as CSV to FILE (- for stdout; the default)")
      ->type_name("FILE");
  sweep->add_option("--json", sweep_options.json, "write the rows as JSON to FILE (- for stdout)")->type_name("FILE");
  sweep
      ->add_option("--plot", sweep_options.plot,
                   "draw the feasibility map over the first two keys to FILE.svg or FILE.png")
      ->type_name("FILE");
  sweep->add_flag("--quiet", sweep_options.quiet, "no progress line on a terminal");
  CompareOptions compare_options;
  CLI::App* compare = app.add_subcommand("compare",
                                         "tune several configs: their rows side by side, their nominal runs in one "
                                         "figure; exits with the worst config's code");
  compare
      ->add_option("CONFIG", compare_options.configs,
                   "two or more YAML configurations (one may be - for standard input)")
      ->required()
      ->type_name("FILE");
  compare->add_option("--csv", compare_options.csv, "write the rows as CSV to FILE (- for stdout)")->type_name("FILE");
  compare->add_option("--json", compare_options.json, "write the rows as JSON to FILE (- for stdout)")
      ->type_name("FILE");
  compare->add_option("--plot", compare_options.plot, "draw the nominal runs overlaid to FILE.svg or FILE.png")
      ->type_name("FILE");
  compare->add_flag("--quiet", compare_options.quiet, "no table on standard output");
  A2lOptions a2l_options;
  CLI::App* a2l = app.add_subcommand("a2l", "fill in the addresses of an A2L file from the ECU's ELF image");
  a2l->add_option("--elf", a2l_options.elf, "the linked ECU image (ELF) with the calibration struct")
      ->required()
      ->type_name("FILE");
  a2l->add_option("--a2l", a2l_options.a2l, "the A2L file of tune --a2l, rewritten in place")
      ->required()
      ->type_name("FILE");
  for (CLI::App* sub : app.get_subcommands({})) sub->footer(kExitCodeHelp);
  if (argc == 2 && std::string(argv[1]) == "--bash-completion") {  // for the build; not in --help
    std::cout << bash_completion(app);
    return kSuccess;
  }

  // A first word that names no command: say which one was meant (CLI11 would only say that a
  // command is required).
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  std::string command_list;
  for (const std::string& name : names) command_list += (command_list.empty() ? "" : ", ") + name;
  if (argc < 2) {
    std::cerr << "mpctune: error: a command is required (commands: " << command_list << "; mpctune --help)\n";
    return kInvalidInput;
  }
  if (argv[1][0] != '-') {
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      const std::optional<std::string> near = closest_name(argv[1], names);
      std::cerr << "mpctune: error: " << quoted(argv[1]) << " is not a command"
                << (near ? "; did you mean '" + *near + "'?" : std::string()) << " (commands: " << command_list << "; "
                << "mpctune --help)\n";
      return kInvalidInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e) == 0 ? kSuccess : kInvalidInput;
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e) == 0 ? kSuccess : kInvalidInput;
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e) == 0 ? kSuccess : kInvalidInput;
  } catch (const CLI::ParseError& e) {
    std::cerr << "mpctune: error: " << e.what() << " (mpctune --help)\n";
    return kInvalidInput;
  }

  Report report;
  report.command = app.get_subcommands().front()->get_name();
  bool outputs_checked = false;  // a usage error of the output options themselves writes nothing
  try {
    check_outputs(o);
    check_files(o, false);
    outputs_checked = true;
    if (report.command == "sweep") {
      report.config_file = config_name(sweep_options.config);
      outputs_checked = false;
      check_row_outputs(sweep_options.csv, sweep_options.json, sweep_options.plot);
      check_distinct_files(
          {{"CONFIG", sweep_options.config}},
          {{"--csv", sweep_options.csv}, {"--json", sweep_options.json}, {"--plot", sweep_options.plot}});
      outputs_checked = true;
      return run_sweep_command(sweep_options);
    }
    if (report.command == "compare") {
      outputs_checked = false;
      check_row_outputs(compare_options.csv, compare_options.json, compare_options.plot);
      check_compare_configs(compare_options.configs);
      std::vector<NamedFile> configs;
      for (const std::string& c : compare_options.configs) configs.push_back({"CONFIG", c});
      check_distinct_files(
          configs,
          {{"--csv", compare_options.csv}, {"--json", compare_options.json}, {"--plot", compare_options.plot}});
      outputs_checked = true;
      return run_compare_command(compare_options);
    }
    if (report.command == "a2l") {  // --a2l is rewritten in place; it must not be the image
      check_distinct_files({{"--elf", a2l_options.elf}}, {{"--a2l", a2l_options.a2l}});
      const int filled = fill_a2l_addresses(a2l_options);
      std::cout << "mpctune a2l: " << filled << " addresses from " << a2l_options.elf << " written to "
                << a2l_options.a2l << "\n";
      return kSuccess;
    }
    if (report.command == "poles") {
      run_poles_command(o, report);
    } else {
      run_config_command(o, report, outputs_checked);
    }
    emit(o, report);
    return report.exit_code;
  } catch (const Error& e) {
    std::cerr << "mpctune: error: " << e.what() << "\n";
    const int code = exit_code(e);
    // The one output of a refused command: the error as JSON, where --json asks for it.
    const std::string& json = report.command == "sweep"     ? sweep_options.json
                              : report.command == "compare" ? compare_options.json
                                                            : o.json;
    if (!json.empty() && outputs_checked) {
      try {
        write_output(json, error_json(report, e, code).dump(2) + "\n");
      } catch (const WriteError& w) {
        std::cerr << "mpctune: error: " << w.what() << "\n";
        return kOutputFailed;
      }
    }
    return code;
  } catch (const WriteError& e) {
    std::cerr << "mpctune: error: " << e.what() << "\n";
    return kOutputFailed;
  } catch (const std::exception& e) {
    std::cerr << "mpctune: internal error: " << e.what() << "\n";
    return kInternal;
  }
}

}  // namespace
}  // namespace mpctune::cli

int main(int argc, char** argv) {
  mpctune::cli::remove_temporary_files_on_signals();
  try {
    return mpctune::cli::run(argc, argv);
  } catch (...) {  // run catches every std::exception; anything else is a bug too
    std::cerr << "mpctune: internal error: an exception of unknown type\n";
    return mpctune::cli::kInternal;
  }
}
