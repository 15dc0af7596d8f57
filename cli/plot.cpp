// write_plot: picks the device, loads the plot module (plot_module.cpp) on first use, draws
// into a temporary file in the same folder and renames it over the target.
#include "plot.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "mpctune/tuner/module.hpp"
#include "output.hpp"

namespace mpctune::cli {
namespace {

using DrawFn = void (*)(const std::string&, const char*, const ClosedLoopReport&);

}  // namespace

void write_plot(const std::string& path, const ClosedLoopReport& report) {
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (ext != "svg" && ext != "png") {
    throw WriteError("cannot write " + path + ": expected a file name ending in .svg or .png");
  }
  static std::string error;
  static const auto draw = reinterpret_cast<DrawFn>(load_module_symbol(
      MPCTUNE_PLOT_MODULE_NAME,
      {folder_of(reinterpret_cast<const void*>(&write_plot)),
       folder_of(reinterpret_cast<const void*>(&write_plot)) + "/../lib/mpctune",  // installed
       MPCTUNE_MODULE_BUILD_DIR, MPCTUNE_MODULE_INSTALL_DIR},
      "mpctune_draw_plot", &error));
  if (draw == nullptr) throw WriteError("cannot write " + path + ": the plotter could not be loaded: " + error);
  const std::string temp = path + ".tmp" + std::to_string(::getpid()) + "." + ext;
  // PLplot ends the process when it cannot open its file, so make sure it can.
  if (std::FILE* probe = std::fopen(temp.c_str(), "wb")) {
    std::fclose(probe);
  } else {
    throw WriteError("cannot write " + path + ": cannot create " + temp + ": " + std::strerror(errno));
  }
  draw(temp, ext == "svg" ? "svg" : "pngcairo", report);
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    std::remove(temp.c_str());
    throw WriteError("cannot write " + path + ": rename from " + temp + " failed");
  }
}

}  // namespace mpctune::cli
