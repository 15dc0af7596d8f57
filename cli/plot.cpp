// write_plot: picks the device, loads the plot module (plot_module.cpp) on first use, draws
// into a temporary file and commits it to the target by write_output's rules (output.hpp).
#include "plot.hpp"

#include <algorithm>
#include <fstream>

#include "mpctune/tuner/module.hpp"
#include "output.hpp"

namespace mpctune::cli {
namespace {

using DrawFn = void (*)(const std::string&, const char*, const ClosedLoopReport&);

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
  // Created here, so that PLplot, which ends the process when it cannot open its file, can.
  StagedOutput out(path, "." + ext);
  draw(out.temp_path(), ext == "svg" ? "svg" : "pngcairo", report);
  if (!is_complete(out.temp_path(), ext)) {
    throw WriteError("cannot write " + path + ": the figure in " + out.temp_path() +
                     " came out incomplete (is the file system full?)");
  }
  out.commit();
}

}  // namespace mpctune::cli
