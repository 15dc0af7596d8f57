// The plotter, built as its own shared module and loaded by cli/plot.cpp on first use: PLplot
// and its dependencies cost every process about 4 ms of start-up (docs/performance.md). Only
// the C types of plot_abi.h cross its boundary.
#include <plplot.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "plot_abi.h"

namespace {

// cmap0: 0 background, 1 axes and labels, then one colour per scenario: the Okabe-Ito palette,
// which readers with any common colour-vision deficiency tell apart (blue, orange, bluish green,
// vermillion, reddish purple, sky blue, yellow).
constexpr int kScenarioColours[][3] = {{0, 114, 178},   {230, 159, 0},  {0, 158, 115}, {213, 94, 0},
                                       {204, 121, 167}, {86, 180, 233}, {240, 228, 66}};
constexpr int kColours = static_cast<int>(sizeof kScenarioColours / sizeof kScenarioColours[0]);

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void add(const double* v, size_t size) {
    for (size_t k = 0; k < size; ++k) add(v[k]);
  }
  void pad() {
    const double margin = hi > lo ? 0.05 * (hi - lo) : std::max(1.0, 0.05 * std::abs(hi));
    lo -= margin;
    hi += margin;
  }
};

/// One of a run's traces, `y`, against its time.
void line(const mpctune_plot_run& run, const double* y, int colour, int style) {
  plcol0(colour);
  pllsty(style);
  plline(static_cast<PLINT>(run.samples), run.t_s, y);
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
  pllegend(&width, &height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE,
           0.02, 0.0, 0.05, 0, 1, 1, 0, 0, n, opts.data(), 1.0, 0.7, 1.8, 0.0, text_colours.data(), text.data(),
           nullptr, nullptr, nullptr, nullptr, colours.data(), styles.data(), widths.data(), nullptr, nullptr, nullptr,
           nullptr);
}

/// One panel: a viewport that leaves the right for the legend, its axes and labels.
void panel(double x0, double x1, const Range& y, const char* ylabel, const char* title) {
  pladv(0);
  plvpor(0.10, 0.76, 0.16, 0.84);
  plwind(x0, x1, y.lo, y.hi);
  plcol0(1);
  plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  pllab("time [s]", ylabel, title);
}

/// Two reference values that draw the same line: equal but for rounding (the start of a model's
/// run is its steady state, solved to about 1e-15).
bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }

bool same_spec(const mpctune_plot_reference& a, const mpctune_plot_reference& b) {
  return same(a.overshoot_level, b.overshoot_level) && same(a.settling_time_s, b.settling_time_s);
}

/// Draws into `file` with the PLplot device `device` ("svg" or "pngcairo") the runs, each
/// measured against its reference: the speed with its target, band and the spec's limits; the
/// error around the band, zoomed; the torque with its limits; and the disturbance with its
/// estimate, only where a run has one. A reference line that every run shares (the spec's: every
/// run with a spec) is drawn once, in black or grey; one that differs is drawn per run, in the
/// run's colour.
void draw(const char* file, const char* device, const char* title, bool rpm, const mpctune_plot_run* runs,
          const std::vector<mpctune_plot_reference>& refs) {
  const size_t n = refs.size();
  double t0 = runs[0].t_s[0];
  double t1 = runs[0].t_s[runs[0].samples - 1];
  bool disturbed = false, shared_target = true, shared_band = true, shared_spec = true, all_spec = true;
  const mpctune_plot_reference* spec = nullptr;  // the first run's with a spec
  std::string spec_runs;                         // " of a, b": the runs with a spec
  for (size_t i = 0; i < n; ++i) {
    t0 = std::min(t0, runs[i].t_s[0]);
    t1 = std::max(t1, runs[i].t_s[runs[i].samples - 1]);
    for (size_t k = 0; k < runs[i].samples && !disturbed; ++k) {
      disturbed = runs[i].disturbance_Nm[k] != 0.0 || runs[i].estimate_Nm[k] != 0.0;
    }
    shared_target = shared_target && same(refs[i].target, refs[0].target);
    shared_band = shared_band && same(refs[i].band, refs[0].band);
    all_spec = all_spec && refs[i].has_spec;
    if (refs[i].has_spec) {
      if (spec == nullptr) spec = &refs[i];
      shared_spec = shared_spec && same_spec(refs[i], *spec);
      spec_runs += (spec_runs.empty() ? " of " : ", ") + std::string(runs[i].name);
    }
  }
  if (all_spec) spec_runs.clear();  // the spec's lines are every run's

  plsdev(device);
  plsfnam(file);
  plspage(0.0, 0.0, 1000, disturbed ? 1300 : 1000, 0, 0);
  plscol0(0, 255, 255, 255);
  plscol0(1, 30, 30, 30);
  plscol0(15, 110, 110, 110);  // the spec's lines
  for (int i = 0; i < kColours; ++i) {
    plscol0(2 + i, kScenarioColours[i][0], kScenarioColours[i][1], kScenarioColours[i][2]);
  }
  plssub(1, disturbed ? 4 : 3);
  plinit();
  plschr(0.0, 0.85);

  std::vector<std::string> names;
  std::vector<PLINT> colours, solid;
  for (size_t i = 0; i < n; ++i) {
    names.push_back(runs[i].name);
    colours.push_back(2 + static_cast<PLINT>(i % kColours));
    solid.push_back(1);
  }
  double band = 0.0;  // the error panel's zoom: four of the widest band
  for (const mpctune_plot_reference& r : refs) band = std::max(band, r.band);
  const char* unit = rpm ? "rpm" : "output units";
  const auto vertical = [](double t, const Range& y) { pljoin(t, y.lo, t, y.hi); };
  // Draws `lines` of the runs' references (of those with a spec, for `spec_only`): once, in
  // `shared_colour`, when they share them, else for each run in its own colour.
  const auto each = [&](bool shared, PLINT shared_colour, bool spec_only, auto lines) {
    bool drawn = false;
    for (size_t i = 0; i < n; ++i) {
      if ((spec_only && !refs[i].has_spec) || (shared && drawn)) continue;
      plcol0(shared ? shared_colour : colours[i]);
      lines(refs[i]);
      drawn = true;
    }
  };
  const bool shared_lines = shared_target && shared_band;  // the band's lines around the target

  // 1. Speed: target (solid), settling band (dashed), the spec's overshoot limit and settling
  //    time (dotted, grey).
  Range speed;
  for (size_t i = 0; i < n; ++i) {
    speed.add(runs[i].output, runs[i].samples);
    speed.add(refs[i].target + refs[i].band);
    speed.add(refs[i].target - refs[i].band);
    if (refs[i].has_spec) speed.add(refs[i].overshoot_level);
  }
  speed.pad();
  const std::string speed_label = rpm ? "speed [rpm]" : "output y = C x [output units]";
  const std::string speed_title =
      spec == nullptr ? "target and settling band (dashed)"
      : shared_spec
          ? "target, settling band (dashed), the spec's overshoot limit and settling time (grey)" + spec_runs
          : std::string("target, settling band (dashed), each spec's overshoot limit and settling time (dotted)");
  panel(t0, t1, speed, speed_label.c_str(), speed_title.c_str());
  plcol0(1);
  plmtex("t", 4.4, 0.5, 0.5, title);
  each(shared_target, 1, false, [&](const mpctune_plot_reference& r) { pljoin(t0, r.target, t1, r.target); });
  each(shared_lines, 1, false, [&](const mpctune_plot_reference& r) {
    pllsty(2);
    pljoin(t0, r.target + r.band, t1, r.target + r.band);
    pljoin(t0, r.target - r.band, t1, r.target - r.band);
    pllsty(1);
  });
  each(shared_spec, 15, true, [&](const mpctune_plot_reference& r) {
    pllsty(3);
    pljoin(t0, r.overshoot_level, t1, r.overshoot_level);
    vertical(r.settling_time_s, speed);
    pllsty(1);
  });
  for (size_t i = 0; i < n; ++i) line(runs[i], runs[i].output, colours[i], 1);
  std::vector<std::string> speed_names = names;
  std::vector<PLINT> speed_colours = colours, speed_styles = solid;
  const char* own = " (run colour)";
  speed_names.push_back(std::string("target") + (shared_target ? "" : own));
  speed_colours.push_back(1);
  speed_styles.push_back(1);
  speed_names.push_back(std::string("band") + (shared_lines ? "" : own));
  speed_colours.push_back(1);
  speed_styles.push_back(2);
  if (spec != nullptr) {
    speed_names.push_back(std::string("spec limits") + (shared_spec ? "" : own));
    speed_colours.push_back(shared_spec ? 15 : 1);
    speed_styles.push_back(3);
  }
  legend(speed_names, speed_colours, speed_styles);

  // 2. The error y - target, zoomed to four bands.
  Range error;
  error.add(-4.0 * band);
  error.add(4.0 * band);
  std::vector<double> e;
  const std::string error_label = std::string("y - target [") + unit + "]";
  panel(t0, t1, error, error_label.c_str(), "error around the settling band (dashed), zoomed");
  each(shared_band, 1, false, [&](const mpctune_plot_reference& r) {
    pllsty(2);
    pljoin(t0, r.band, t1, r.band);
    pljoin(t0, -r.band, t1, -r.band);
    pllsty(1);
  });
  plcol0(1);
  pljoin(t0, 0.0, t1, 0.0);
  each(shared_spec, 15, true, [&](const mpctune_plot_reference& r) {
    pllsty(3);
    vertical(r.settling_time_s, error);
    pllsty(1);
  });
  for (size_t i = 0; i < n; ++i) {
    e.resize(runs[i].samples);
    for (size_t k = 0; k < runs[i].samples; ++k) {
      e[k] = std::clamp(runs[i].output[k] - refs[i].target, error.lo, error.hi);  // clipped to the panel
    }
    line(runs[i], e.data(), colours[i], 1);
  }
  legend(names, colours, solid);

  // 3. Applied torque, with each run's limit (dashed).
  Range torque;
  for (size_t i = 0; i < n; ++i) {
    torque.add(runs[i].torque_Nm, runs[i].samples);
    if (runs[i].torque_limit_Nm > 0.0) {
      torque.add(runs[i].torque_limit_Nm);
      torque.add(-runs[i].torque_limit_Nm);
    }
  }
  torque.pad();
  panel(t0, t1, torque, "torque [N m]", "applied motor torque; dashed: a run's torque limit");
  std::vector<std::string> torque_names = names;
  std::vector<PLINT> torque_colours = colours, torque_styles = solid;
  for (size_t i = 0; i < n; ++i) {
    line(runs[i], runs[i].torque_Nm, colours[i], 1);
    if (runs[i].torque_limit_Nm > 0.0) {
      plcol0(colours[i]);
      pllsty(2);
      pljoin(t0, runs[i].torque_limit_Nm, t1, runs[i].torque_limit_Nm);
      pljoin(t0, -runs[i].torque_limit_Nm, t1, -runs[i].torque_limit_Nm);
      pllsty(1);
      torque_names.push_back(names[i] + " limit");
      torque_colours.push_back(colours[i]);
      torque_styles.push_back(2);
    }
  }
  legend(torque_names, torque_colours, torque_styles);

  // 4. Disturbance (solid) and the observer's estimate (dashed), where there is one.
  if (disturbed) {
    Range dist;
    std::vector<std::string> dist_names;
    std::vector<PLINT> dist_colours, dist_styles;
    for (size_t i = 0; i < n; ++i) {
      dist.add(runs[i].disturbance_Nm, runs[i].samples);
      dist.add(runs[i].estimate_Nm, runs[i].samples);
    }
    dist.pad();
    panel(t0, t1, dist, "torque [N m]", "disturbance (solid) and observer estimate (dashed)");
    for (size_t i = 0; i < n; ++i) {
      line(runs[i], runs[i].disturbance_Nm, colours[i], 1);
      dist_names.push_back(names[i] + " d");
      dist_colours.push_back(colours[i]);
      dist_styles.push_back(1);
      if (runs[i].observer) {
        line(runs[i], runs[i].estimate_Nm, colours[i], 2);
        dist_names.push_back(names[i] + " estimate");
        dist_colours.push_back(colours[i]);
        dist_styles.push_back(2);
      }
    }
    legend(dist_names, dist_colours, dist_styles);
  }
  plend();
}

/// The feasibility map: a filled circle per passing cell, a cross per failing one (blue and
/// orange, which colour-blind readers tell apart), each labelled with its horizon.
void draw_map(const std::string& file, const char* device, const mpctune_plot_map& map) {
  plsdev(device);
  plsfnam(file.c_str());
  plspage(0.0, 0.0, 1000, 800, 0, 0);
  plscol0(0, 255, 255, 255);
  plscol0(1, 30, 30, 30);
  plscol0(2, 0, 114, 178);  // pass: blue
  plscol0(3, 230, 159, 0);  // fail: orange
  plinit();
  plschr(0.0, 0.85);
  Range x, y;
  x.add(map.x, map.cells);
  y.add(map.y, map.cells);
  x.pad();
  y.pad();
  plcol0(1);
  plenv(x.lo, x.hi, y.lo, y.hi, 0, 0);
  pllab(map.x_label, map.y_label, "");
  plmtex("t", 2.0, 0.5, 0.5, map.title);
  const bool labels = map.cells <= 400;
  for (size_t i = 0; i < map.cells; ++i) {
    const bool pass = map.exit_code[i] == 0;
    PLFLT px = map.x[i], py = map.y[i];
    plcol0(pass ? 2 : 3);
    plssym(0.0, pass ? 1.6 : 1.4);
    plpoin(1, &px, &py, pass ? 17 : 5);  // a filled circle, a cross
    if (labels && (map.horizon[i] > 0 || !pass)) {
      plcol0(1);
      const std::string np = map.horizon[i] > 0 ? std::to_string(map.horizon[i]) : "";
      const std::string text = pass ? np : "e" + std::to_string(map.exit_code[i]) + (np.empty() ? "" : " " + np);
      plptex(px, py + 0.025 * (y.hi - y.lo), 0.0, 0.0, 0.5, text.c_str());
    }
  }
  plcol0(1);
  plmtex("t", 0.6, 0.5, 0.5, "dot: pass (its Np);  cross: fail (exit code; the Np that would reach the gain)");
  plend();
}

/// Something to draw: at least one run, and no run without samples.
bool has_samples(const mpctune_plot_run* runs, size_t count) {
  if (count == 0) return false;
  for (size_t i = 0; i < count; ++i) {
    if (runs[i].samples == 0) return false;
  }
  return true;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) void mpctune_plot_draw_map(const char* file, const char* device,
                                                                             const mpctune_plot_map* map) {
  if (map->cells == 0) return;
  try {
    draw_map(file, device, *map);
  } catch (...) {
  }
}

extern "C" __attribute__((visibility("default"))) unsigned mpctune_plot_abi_version(void) {
  return MPCTUNE_PLOT_ABI_VERSION;
}

// No exception leaves the module: a figure cut short is found incomplete by the program.
extern "C" __attribute__((visibility("default"))) void mpctune_plot_draw(const char* file, const char* device,
                                                                         const mpctune_plot_figure* figure) {
  try {
    if (has_samples(figure->runs, figure->run_count)) {
      draw(file, device, figure->title, figure->rpm != 0, figure->runs,
           std::vector<mpctune_plot_reference>(figure->run_count, figure->reference));
    }
  } catch (...) {
  }
}

extern "C" __attribute__((visibility("default"))) void mpctune_plot_draw_overlay(const char* file, const char* device,
                                                                                 const mpctune_plot_overlay* overlay) {
  try {
    if (has_samples(overlay->runs, overlay->run_count)) {
      draw(file, device, overlay->title, overlay->rpm != 0, overlay->runs,
           std::vector<mpctune_plot_reference>(overlay->references, overlay->references + overlay->run_count));
    }
  } catch (...) {
  }
}
