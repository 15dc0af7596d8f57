// The HTML report of tune, verify and sim (--report): one page that needs nothing else, for a
// reviewer's browser or an archive. What it says comes from the readable report's lines and the
// study's own results; the figure is the plot module's SVG, inlined.
#include <string_view>

#include <fmt/format.h>

#include "mpctune/core/text.hpp"
#include "mpctune/core/version.hpp"
#include "report.hpp"

namespace mpctune::cli {
namespace {

/// `text` with the five characters that HTML gives a meaning written as references.
std::string escaped(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// The SVG document without what only a separate file needs (the XML declaration and the
/// DOCTYPE): from its <svg element on.
std::string_view inline_svg(std::string_view svg) {
  const auto start = svg.find("<svg");
  return start == std::string_view::npos ? std::string_view() : svg.substr(start);
}

// Okabe-Ito's bluish green and vermillion, as in the figures, with the word beside them.
constexpr const char* kStyle = R"(
body { font-family: sans-serif; color: #1e1e1e; max-width: 72em; margin: 1.5em auto; padding: 0 1em; }
h1 { font-size: 1.4em; }
h2 { font-size: 1.15em; border-bottom: 1px solid #bbb; padding-bottom: 0.2em; margin-top: 1.6em; }
table { border-collapse: collapse; }
th, td { text-align: left; vertical-align: top; padding: 0.2em 0.8em 0.2em 0; }
table.scenarios th, table.scenarios td { border-bottom: 1px solid #ddd; padding-right: 1.2em; }
table.scenarios td.number { text-align: right; font-variant-numeric: tabular-nums; }
td.text { font-family: monospace; white-space: pre-wrap; }
.verdict { font-size: 1.2em; font-weight: bold; padding: 0.4em 0.8em; border-left: 0.5em solid; }
.pass { border-color: #009e73; background: #e6f5f0; }
.fail { border-color: #d55e00; background: #fbece3; }
td.pass, td.fail { font-weight: bold; }
figure { margin: 0; }
figure svg { width: 100%; height: auto; }
pre { background: #f4f4f4; padding: 0.8em; overflow-x: auto; }
footer { margin-top: 2em; color: #6e6e6e; font-size: 0.85em; }
)";

/// The per-scenario table: what each closed-loop run measured, and whether it met the spec.
std::string scenario_table(const ClosedLoopReport& cl) {
  const std::string speed = cl.units == "rpm" ? "rpm" : "output units";
  std::string out = fmt::format(
      "<table class=\"scenarios\">\n<tr><th>scenario</th><th>controller</th><th>overshoot</th>"
      "<th>settling time [s]</th><th>rise time [s]</th><th>peak torque [N m]</th>"
      "<th>IAE [{} s]</th><th>ripple [{}]</th><th>meets the spec</th></tr>\n",
      speed, speed);
  const auto time = [](const std::optional<double>& t, const char* none) {
    return t ? readable(*t, 4) : std::string(none);
  };
  for (const ScenarioResult& s : cl.scenarios) {
    std::string controller = s.scenario.pi ? "PI" : s.scenario.observer ? "MPC with observer" : "MPC";
    if (s.scenario.torque_limit_Nm)
      controller += fmt::format(", |u| &le; {} N m", readable(*s.scenario.torque_limit_Nm));
    std::string verdict = "<td>not judged</td>";
    if (s.trace.diverged_at_s) {
      verdict = fmt::format("<td class=\"fail\">diverged at {} s</td>", readable(*s.trace.diverged_at_s, 4));
    } else if (s.meets_spec) {
      verdict = *s.meets_spec ? "<td class=\"pass\">pass</td>" : "<td class=\"fail\">fail</td>";
    }
    if (!s.metrics) {  // diverged: the partial run measures nothing
      out += fmt::format("<tr><td>{}</td><td>{}</td><td colspan=\"6\">no metrics: the run diverged</td>{}</tr>\n",
                         escaped(s.scenario.name), controller, verdict);
      continue;
    }
    const StepMetrics& m = *s.metrics;
    out += fmt::format(
        "<tr><td>{}</td><td>{}</td><td class=\"number\">{}</td><td class=\"number\">{}</td>"
        "<td class=\"number\">{}</td><td class=\"number\">{}</td><td class=\"number\">{}</td>"
        "<td class=\"number\">{}</td>{}</tr>\n",
        escaped(s.scenario.name), controller, readable(m.overshoot, 4), time(m.settling_time_s, "not settled"),
        time(m.rise_time_s, "never"), readable(m.peak_torque_Nm, 4), readable(m.iae, 4), readable(m.ripple, 3),
        verdict);
  }
  return out +
         "</table>\n<p>The verdict judges the nominal run; the other scenarios are measured against the "
         "same spec for review.</p>\n";
}

}  // namespace

std::string to_html(const Report& r, const std::string& figure_svg) {
  const std::string title = report_title(r);
  std::string out = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n"
      "<style>{}</style>\n</head>\n<body>\n<h1>{}</h1>\n",
      escaped(title), kStyle, escaped(title));
  std::vector<ReportLine> lines = report_lines(r);
  const ReportLine verdict = lines.back();
  lines.pop_back();
  const bool pass = r.failure.empty();
  out += fmt::format("<p class=\"verdict {}\">{}</p>\n", pass ? "pass" : "fail", escaped(verdict.text));

  out += "<h2>Design chain</h2>\n<table>\n";
  for (const ReportLine& l : lines) {
    out += fmt::format("<tr><th>{}</th><td class=\"text\">{}</td></tr>\n", escaped(l.label), escaped(l.text));
  }
  out += "</table>\n";

  if (r.closed_loop) {
    out += "<h2>Closed loop</h2>\n";
    const std::string_view svg = inline_svg(figure_svg);
    if (!svg.empty()) out += fmt::format("<figure>\n{}\n</figure>\n", svg);
    out += scenario_table(*r.closed_loop);
  }

  out += "<h2>Config</h2>\n";
  out += fmt::format("<p>{}</p>\n", escaped(r.config_file));
  if (!r.overrides.empty()) {
    out += "<p>with these values given on the command line (--set):</p>\n<ul>\n";
    for (const std::string& o : r.overrides) out += fmt::format("<li><code>{}</code></li>\n", escaped(o));
    out += "</ul>\n";
  }
  out += fmt::format("<pre>{}</pre>\n", escaped(r.config_text));
  out += fmt::format("<footer>written by mpctune {}</footer>\n</body>\n</html>\n", MPCTUNE_VERSION);
  return out;
}

}  // namespace mpctune::cli
