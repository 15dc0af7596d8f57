#include "sweep.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "input.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"
#include "mpctune/core/version.hpp"
#include "mpctune/study/parallel.hpp"
#include "mpctune/study/sweep.hpp"
#include "output.hpp"
#include "plot.hpp"
#include "report.hpp"

namespace mpctune::cli {

namespace {

using Json = nlohmann::ordered_json;

/// A stream written as it goes: standard output, or a staged file committed at the end (so a
/// failure leaves the old file as it was).
class Sink {
 public:
  explicit Sink(const std::string& path, const char* suffix) {
    if (path == "-") {
      out_ = &std::cout;
      return;
    }
    staged_ = std::make_unique<StagedOutput>(path, suffix);
    file_.open(staged_->temp_path(), std::ios::binary | std::ios::trunc);
    out_ = &file_;
    path_ = path;
  }
  std::ostream& out() { return *out_; }
  void commit() {
    out_->flush();
    if (!*out_) throw WriteError("cannot write " + (path_.empty() ? std::string("standard output") : path_));
    if (staged_) {
      file_.close();
      staged_->commit();
    }
  }

 private:
  std::unique_ptr<StagedOutput> staged_;
  std::ofstream file_;
  std::ostream* out_ = nullptr;
  std::string path_;
};

int row_exit_code(const SweepRow& row) {
  if (row.verdict) return exit_code(*row.verdict);
  if (row.error) return exit_code(*row.error);
  return kInternal;
}

}  // namespace

int run_sweep_command(const SweepOptions& o) {
  const int jobs = parse_jobs(o.jobs);
  std::vector<Override> fixed;
  std::vector<SweepAxis> axes;
  for (const std::string& item : o.set) {
    const Override set = parse_override(item);
    // A value with a colon outside YAML's brackets and quotes is a range: START:STOP:COUNT,
    // checked as one (a part missing or extra is an error naming the key); anything else is one
    // value, read as the config would read it.
    if (set.value.find(':') != std::string::npos && set.value.find_first_of(" {}[]'\"") == std::string::npos) {
      axes.push_back(parse_sweep_axis(set.key, set.value));
    } else {
      fixed.push_back(set);
    }
  }
  const std::string name = config_name(o.config);
  const std::string text = read_config_file(o.config);

  std::optional<Sink> csv, json;
  const bool rows_to_stdout = o.csv.empty() && o.json.empty();
  if (!o.csv.empty() || rows_to_stdout) csv.emplace(rows_to_stdout ? "-" : o.csv, ".csv");
  if (!o.json.empty()) json.emplace(o.json, ".json");
  const bool progress = !o.quiet && ::isatty(STDERR_FILENO) == 1;
  std::size_t points = 1;
  for (const SweepAxis& a : axes) points *= static_cast<std::size_t>(a.count);

  // The feasibility map over the first two keys: one cell per pair of their values (memory in
  // the cells, not the points). With more keys, a cell holds several points: its exit code is
  // the worst of them, its horizon the largest.
  FeasibilityMap map;
  std::size_t stride_x = points, stride_y = 1;
  const std::size_t count_y = axes.size() > 1 ? static_cast<std::size_t>(axes[1].count) : 1;
  if (!o.plot.empty()) {
    stride_x = points / static_cast<std::size_t>(axes[0].count);
    stride_y = stride_x / count_y;
    const std::size_t cells = static_cast<std::size_t>(axes[0].count) * count_y;
    if (cells > kMaxMapCells) {
      throw Error(ErrorKind::kInvalidInput, "--plot",
                  mpctune::quoted(o.plot) + " of a map of " + std::to_string(cells) + " cells (" + axes[0].key +
                      " by " + (axes.size() > 1 ? axes[1].key : std::string("nothing")) + ")",
                  "at most " + std::to_string(kMaxMapCells) + " cells (fewer values of the first two keys)");
    }
    map.title = "sweep of " + name;
    map.x_label = axes[0].key;
    map.y_label = axes.size() > 1 ? axes[1].key : "";
    map.x.resize(cells);
    map.y.resize(cells);
    map.exit_code.assign(cells, 0);
    map.horizon.assign(cells, 0);
  }
  std::vector<std::string> keys;
  for (const SweepAxis& a : axes) keys.push_back(a.key);
  bool first = true;
  std::size_t passed = 0, rows = 0;
  auto last_progress = std::chrono::steady_clock::now();
  run_sweep(name, text, fixed, axes, jobs, [&](const SweepRow& row) {
    if (first) {  // the headers, once the sweep is known to run
      if (csv) {
        for (const SweepAxis& a : axes) csv->out() << csv_field(a.key) << ",";
        csv->out() << "verdict,exit_code,prediction_horizon,min_prediction_horizon,overshoot,settling_time_s,peak_"
                      "torque_Nm,reason\n";
      }
      if (json) {
        json->out() << "{\n  \"tool\": " << Json({{"name", "mpctune"}, {"version", MPCTUNE_VERSION}}).dump()
                    << ",\n  \"command\": \"sweep\",\n  \"config\": " << Json(name).dump()
                    << ",\n  \"keys\": " << Json(keys).dump() << ",\n  \"rows\": [";
      }
      first = false;
    }
    const int code = row_exit_code(row);
    const char* verdict = code == kSuccess ? "pass" : "fail";
    passed += code == kSuccess;
    ++rows;
    if (csv) {
      for (const std::string& v : row.values) csv->out() << csv_field(v) << ",";
      csv->out() << verdict << "," << code << "," << csv_optional(row.prediction_horizon) << ","
                 << csv_optional(row.min_prediction_horizon) << "," << csv_optional(row.overshoot) << ","
                 << csv_optional(row.settling_time_s) << "," << csv_optional(row.peak_torque_Nm) << ","
                 << csv_field(row.reason) << "\n";
    }
    if (json) {
      json->out() << (row.index ? ",\n    " : "\n    ") << sweep_row_json(keys, row, code).dump();
    }
    if (!o.plot.empty()) {
      const std::size_t ix = row.index / stride_x, iy = (row.index / stride_y) % count_y, cell = ix * count_y + iy;
      map.x[cell] = std::stod(row.values[0]);
      map.y[cell] = axes.size() > 1 ? std::stod(row.values[1]) : 0.0;
      map.exit_code[cell] = std::max(map.exit_code[cell], code);
      const std::optional<int> np = code == kSuccess ? row.prediction_horizon : row.min_prediction_horizon;
      map.horizon[cell] = std::max(map.horizon[cell], np.value_or(0));
    }
    const auto now = std::chrono::steady_clock::now();
    if (progress && (now - last_progress > std::chrono::milliseconds(100) || rows == points)) {
      last_progress = now;
      std::cerr << "\rsweep: " << rows << " of " << points << " points, " << passed << " pass" << std::flush;
    }
  });
  if (progress) std::cerr << "\n";
  if (json) json->out() << "\n  ],\n  \"points\": " << rows << ",\n  \"passed\": " << passed << "\n}\n";
  if (!o.plot.empty()) write_map(o.plot, map);
  if (csv) csv->commit();
  if (json) json->commit();
  if (!rows_to_stdout && o.csv != "-" && o.json != "-") {
    std::cout << "sweep of " << name << ": " << rows << " points, " << passed << " pass, " << rows - passed
              << " fail\n";
  }
  return kSuccess;
}

}  // namespace mpctune::cli
