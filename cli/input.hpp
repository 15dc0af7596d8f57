// Reading the config: from a file, or from standard input for "-".
#pragma once

#include <string>

namespace mpctune::cli {

/// The name of the config in messages and in the header's banner: the path, or for "-" (the
/// config on standard input) "<stdin>".
std::string config_name(const std::string& path);

/// The config's text, at most kMaxConfigBytes + 1 bytes (the config layer refuses a larger
/// one). Throws Error placed at the file when it cannot be opened or read.
std::string read_config_file(const std::string& path);

}  // namespace mpctune::cli
