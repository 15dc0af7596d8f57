// The plotter, built as its own shared module and loaded by plot.cpp on first use: PLplot and
// its dependencies cost every process about 4 ms of start-up (docs/performance.md).
#include <plplot.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "mpctune/study/closed_loop.hpp"

namespace mpctune {
namespace {

// cmap0: 0 background, 1 axes and labels, then one colour per scenario.
constexpr int kScenarioColours[][3] = {{31, 119, 180}, {214, 39, 40},  {44, 160, 44}, {255, 127, 14},
                                       {148, 103, 189}, {140, 86, 75}, {127, 127, 127}};
constexpr int kColours = static_cast<int>(sizeof kScenarioColours / sizeof kScenarioColours[0]);

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void pad() {
    const double margin = hi > lo ? 0.05 * (hi - lo) : std::max(1.0, 0.05 * std::abs(hi));
    lo -= margin;
    hi += margin;
  }
};

void line(const std::vector<double>& x, const std::vector<double>& y, int colour, int style) {
  plcol0(colour);
  pllsty(style);
  plline(static_cast<PLINT>(x.size()), x.data(), y.data());
  pllsty(1);
}

void legend(const std::vector<std::string>& names, const std::vector<PLINT>& colours,
            const std::vector<PLINT>& styles) {
  const auto n = static_cast<PLINT>(names.size());
  std::vector<const char*> text;
  for (const std::string& s : names) text.push_back(s.c_str());
  const std::vector<PLINT> opts(names.size(), PL_LEGEND_LINE);
  const std::vector<PLINT> text_colours(names.size(), 1);
  const std::vector<PLFLT> widths(names.size(), 1.0);
  PLFLT width = 0.0, height = 0.0;
  pllegend(&width, &height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           PL_POSITION_RIGHT | PL_POSITION_TOP | PL_POSITION_INSIDE, 0.01, 0.02, 0.08, 0, 1, 1, 0, 0,
           n, opts.data(), 1.0, 0.7, 1.8, 0.0, text_colours.data(), text.data(), nullptr, nullptr,
           nullptr, nullptr, colours.data(), styles.data(), widths.data(), nullptr, nullptr, nullptr,
           nullptr);
}

/// Draws into `temp` with the PLplot device `device` ("svg" or "pngcairo").
void draw(const std::string& temp, const char* device, const ClosedLoopReport& report) {
  const auto& runs = report.scenarios;
  const std::vector<double>& t = runs.front().trace.t_s;

  plsdev(device);
  plsfnam(temp.c_str());
  plspage(0.0, 0.0, 1000, 1100, 0, 0);
  plscol0(0, 255, 255, 255);
  plscol0(1, 30, 30, 30);
  for (int i = 0; i < kColours; ++i) {
    plscol0(2 + i, kScenarioColours[i][0], kScenarioColours[i][1], kScenarioColours[i][2]);
  }
  plssub(1, 3);
  plinit();
  plschr(0.0, 0.85);

  std::vector<std::string> names;
  std::vector<PLINT> colours, solid;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    names.push_back(runs[i].scenario.name);
    colours.push_back(2 + static_cast<PLINT>(i % kColours));
    solid.push_back(1);
  }
  const bool rpm = report.units == "rpm";
  const double target = runs.front().trace.target.back();

  // 1. Speed and target with the settling band.
  Range speed;
  for (const auto& r : runs) for (double y : r.trace.output) speed.add(y);
  speed.add(target + report.band);
  speed.add(target - report.band);
  speed.pad();
  plcol0(1);
  plenv(t.front(), t.back(), speed.lo, speed.hi, 0, 2);
  pllab("time [s]", rpm ? "speed [rpm]" : "output", "speed and target; dashed: settling band");
  plcol0(1);
  pljoin(t.front(), target, t.back(), target);
  pllsty(2);
  pljoin(t.front(), target + report.band, t.back(), target + report.band);
  pljoin(t.front(), target - report.band, t.back(), target - report.band);
  pllsty(1);
  for (std::size_t i = 0; i < runs.size(); ++i) line(t, runs[i].trace.output, colours[i], 1);
  legend(names, colours, solid);

  // 2. Applied torque.
  Range torque;
  for (const auto& r : runs) for (double u : r.trace.torque_Nm) torque.add(u);
  torque.pad();
  plcol0(1);
  plenv(t.front(), t.back(), torque.lo, torque.hi, 0, 2);
  pllab("time [s]", "torque [N m]", "applied motor torque");
  for (std::size_t i = 0; i < runs.size(); ++i) line(t, runs[i].trace.torque_Nm, colours[i], 1);
  legend(names, colours, solid);

  // 3. Disturbance (solid) and the observer's estimate (dashed).
  Range dist;
  std::vector<std::string> dist_names;
  std::vector<PLINT> dist_colours, dist_styles;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    for (double d : runs[i].trace.disturbance_Nm) dist.add(d);
    for (double d : runs[i].trace.estimate_Nm) dist.add(d);
  }
  dist.pad();
  plcol0(1);
  plenv(t.front(), t.back(), dist.lo, dist.hi, 0, 2);
  pllab("time [s]", "torque [N m]", "disturbance (solid) and observer estimate (dashed)");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    line(t, runs[i].trace.disturbance_Nm, colours[i], 1);
    dist_names.push_back(runs[i].scenario.name + " d");
    dist_colours.push_back(colours[i]);
    dist_styles.push_back(1);
    if (runs[i].scenario.observer) {
      line(t, runs[i].trace.estimate_Nm, colours[i], 2);
      dist_names.push_back(runs[i].scenario.name + " estimate");
      dist_colours.push_back(colours[i]);
      dist_styles.push_back(2);
    }
  }
  legend(dist_names, dist_colours, dist_styles);
  plend();
}

}  // namespace
}  // namespace mpctune

extern "C" __attribute__((visibility("default"))) void mpctune_draw_plot(
    const std::string& temp, const char* device, const mpctune::ClosedLoopReport& report) {
  mpctune::draw(temp, device, report);
}
