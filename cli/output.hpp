// Writing results: atomically to a file (temp file in the same folder, then rename), or to
// standard output for "-".
#pragma once

#include <stdexcept>
#include <string>

namespace mpctune::cli {

/// A file could not be written (exit 6). The target is left as it was.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes `content` to `path` atomically, or to stdout when path is "-".
/// Throws WriteError naming the path and the system's reason.
void write_output(const std::string& path, const std::string& content);

}  // namespace mpctune::cli
