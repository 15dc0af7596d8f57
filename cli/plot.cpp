// write_plot: picks the device, loads the plot module (plot/plot_module.cpp) on first use, hands
// it the traces as the plain arrays of its C ABI (plot/plot_abi.h), draws into a temporary file
// and commits it to the target by write_output's rules (output.hpp).
#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

#include "module.hpp"
#include "mpctune/core/text.hpp"
#include "output.hpp"
#include "plot_abi.h"

namespace mpctune::cli {
namespace {

/// PLplot does not report a failed write (a full file system, say): a complete figure ends as
/// its format does, a PNG with its IEND chunk, an SVG with its closing tag.
bool is_complete(const std::string& file, const std::string& ext) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  const std::streamoff size = in.tellg();
  if (size <= 0) return false;
  std::string tail(static_cast<std::size_t>(std::min<std::streamoff>(size, 64)), '\0');
  in.seekg(size - static_cast<std::streamoff>(tail.size()));
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  if (!in) return false;
  if (ext == "png") {
    const std::string iend("\0\0\0\0IEND\xAE\x42\x60\x82", 12);
    return tail.size() >= iend.size() && tail.compare(tail.size() - iend.size(), iend.size(), iend) == 0;
  }
  const std::string close = "</svg>";
  const auto last = tail.find_last_not_of(" \t\r\n");
  return last != std::string::npos && last + 1 >= close.size() &&
         tail.compare(last + 1 - close.size(), close.size(), close) == 0;
}

}  // namespace

std::string figure_format(const std::string& path) {
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  return ext == "svg" || ext == "png" ? ext : "";
}

/// The plot module's function `name`, loaded on first use; throws WriteError for `path`.
void* plot_function(const char* name, const std::string& path) {
  std::string error;
  void* f = load_module_symbol(MPCTUNE_PLOT_MODULE_NAME, module_folders(reinterpret_cast<const void*>(&write_plot)),
                               {"mpctune_plot_abi_version", MPCTUNE_PLOT_ABI_VERSION}, name, &error);
  if (f == nullptr) throw WriteError("cannot write " + path + ": the plotter could not be loaded: " + error);
  return f;
}

namespace {

/// Draws with `draw(file, device)` into the staged file `out`, in the format `ext`, and checks
/// that the figure is complete; `path` names it in messages.
template <typename Draw>
void draw_figure(StagedOutput& out, const std::string& ext, const std::string& path, Draw draw) {
  draw(out.temp_path().c_str(), ext == "svg" ? "svg" : "pngcairo");
  if (!is_complete(out.temp_path(), ext)) {
    throw WriteError("cannot write " + path + ": the figure in " + out.temp_path() +
                     " came out incomplete (is the file system full?)");
  }
}

/// Draws with `draw(file, device)` into a temporary file and commits it to `path` by
/// write_output's rules, once the figure is complete.
template <typename Draw>
void write_figure(const std::string& path, Draw draw) {
  const std::string ext = figure_format(path);
  if (ext.empty()) throw WriteError("cannot write " + path + ": expected a file name ending in .svg or .png");
  // Created here, so that PLplot, which ends the process when it cannot open its file, can.
  StagedOutput out(path, "." + ext);
  draw_figure(out, ext, path, draw);
  out.commit();
}

/// A scenario's traces as the plot module's run, named `name`.
mpctune_plot_run plot_run(const ScenarioResult& r, const char* name) {
  const Trace& t = r.trace;
  return {name,
          r.scenario.observer,
          t.t_s.size(),
          t.t_s.data(),
          t.output.data(),
          t.torque_Nm.data(),
          t.disturbance_Nm.data(),
          t.estimate_Nm.data(),
          r.scenario.torque_limit_Nm.value_or(0.0)};
}

/// What the runs of `report` (which has a closed loop) are measured against: the target and
/// band of its nominal run, and the spec's overshoot limit and settling time where it has one.
mpctune_plot_reference plot_reference(const Report& report) {
  const ClosedLoopReport& closed_loop = *report.closed_loop;
  const Trace& nominal = closed_loop.scenarios.front().trace;
  const double target = nominal.target.back(), step = target - nominal.output.front();
  mpctune_plot_reference reference{target, closed_loop.band, 0, 0.0, 0.0};
  if (report.spec) {
    reference.has_spec = 1;
    reference.overshoot_level = target + (step < 0.0 ? -1.0 : 1.0) * report.spec->overshoot * std::abs(step);
    reference.settling_time_s = report.spec->settling_time_s;
  }
  return reference;
}

/// Draws the closed loop of `report` with the plot module's mpctune_plot_draw; `path` names the
/// figure in messages.
void draw_report(const char* file, const char* device, const std::string& path, const Report& report) {
  const auto draw = reinterpret_cast<decltype(&mpctune_plot_draw)>(plot_function("mpctune_plot_draw", path));
  const ClosedLoopReport& closed_loop = *report.closed_loop;
  std::vector<mpctune_plot_run> runs;
  for (const ScenarioResult& r : closed_loop.scenarios) runs.push_back(plot_run(r, r.scenario.name.c_str()));
  std::string title = report.config ? report.config->name + " (" + report.config_file + ")" : report.config_file;
  if (!report.poles.empty()) title += ": poles " + poles_text(report.poles, "+-");
  if (report.mpc) title += ", Np = " + std::to_string(report.mpc->prediction_horizon);
  if (report.command != "sim") title += report.failure.empty() ? ", pass" : ", fail";
  const mpctune_plot_figure figure{runs.data(), runs.size(), closed_loop.units == "rpm", plot_reference(report),
                                   title.c_str()};
  draw(file, device, &figure);
}

}  // namespace

void write_plot(const std::string& path, const Report& report) {
  write_figure(path, [&](const char* file, const char* device) { draw_report(file, device, path, report); });
}

std::string figure_svg(const Report& report, const std::string& path) {
  StagedOutput scratch = StagedOutput::scratch(".svg");
  draw_figure(scratch, "svg", path,
              [&](const char* file, const char* device) { draw_report(file, device, path, report); });
  return scratch.contents();
}

void write_overlay(const std::string& path, const std::vector<OverlayDesign>& designs, const std::string& title) {
  const auto draw =
      reinterpret_cast<decltype(&mpctune_plot_draw_overlay)>(plot_function("mpctune_plot_draw_overlay", path));
  std::vector<mpctune_plot_run> runs;
  std::vector<mpctune_plot_reference> references;
  for (const OverlayDesign& d : designs) {
    runs.push_back(plot_run(d.report->closed_loop->scenarios.front(), d.label.c_str()));
    references.push_back(plot_reference(*d.report));
  }
  const bool rpm = !designs.empty() && designs.front().report->closed_loop->units == "rpm";
  const mpctune_plot_overlay overlay{runs.data(), references.data(), runs.size(), rpm, title.c_str()};
  write_figure(path, [&](const char* file, const char* device) { draw(file, device, &overlay); });
}

void write_map(const std::string& path, const FeasibilityMap& map) {
  const auto draw = reinterpret_cast<decltype(&mpctune_plot_draw_map)>(plot_function("mpctune_plot_draw_map", path));
  const mpctune_plot_map plain{map.title.c_str(), map.x_label.c_str(), map.y_label.c_str(),  map.x.size(),
                               map.x.data(),      map.y.data(),        map.exit_code.data(), map.horizon.data()};
  write_figure(path, [&](const char* file, const char* device) { draw(file, device, &plain); });
}

}  // namespace mpctune::cli
