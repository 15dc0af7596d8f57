// How a long computation says what it is doing, without printing: a callback the caller may
// give (the program shows it on a terminal), called with a short phrase at each stage.
#pragma once

#include <functional>
#include <string>

namespace mpctune {

/// Called with what starts now ("tuning the weights at Np = 6"); empty: nobody listens.
using Progress = std::function<void(const std::string& stage)>;

inline void report_progress(const Progress& progress, const std::string& stage) {
  if (progress) progress(stage);
}

}  // namespace mpctune
