#include "input.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <iostream>

#include "mpctune/config/config.hpp"
#include "mpctune/core/error.hpp"

namespace mpctune::cli {
namespace {

/// Reads at most kMaxConfigBytes + 1 bytes: YamlReader::parse refuses a larger file. In
/// pieces, so that a config of a few kilobytes costs a few kilobytes (a buffer of the whole
/// limit, zero-filled, cost every run 256 page faults, about 3 ms of system time).
std::string read_config(std::istream& in, const std::string& shown) {
  std::string text;
  std::array<char, 16384> piece{};
  while (in && text.size() <= kMaxConfigBytes) {
    in.read(piece.data(), static_cast<std::streamsize>(std::min(piece.size(), kMaxConfigBytes + 1 - text.size())));
    text.append(piece.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw Error(ErrorKind::kInvalidInput, "cannot read the config file").at(shown, 0);
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    throw Error(ErrorKind::kInvalidInput,
                "the config holds a NUL byte at byte " + std::to_string(nul + 1) + "; expected a text file (YAML)")
        .at(shown, 0);
  }
  return text;
}

}  // namespace

std::string config_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

std::string read_config_file(const std::string& path) {
  // A folder opens as a stream that reads nothing: say what it is, not that it holds no config.
  struct stat st {};
  const bool folder = path == "-" ? ::fstat(STDIN_FILENO, &st) == 0 && S_ISDIR(st.st_mode)
                                  : ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
  if (folder) {
    throw Error(ErrorKind::kInvalidInput,
                std::string(path == "-" ? "standard input is" : "it is") + " a folder; expected a config file")
        .at(config_name(path), 0);
  }
  if (path == "-") return read_config(std::cin, config_name(path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::kInvalidInput, "cannot open the config file").at(path, 0);
  return read_config(in, path);
}

}  // namespace mpctune::cli
