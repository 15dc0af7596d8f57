#include "input.hpp"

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
  return text;
}

}  // namespace

std::string config_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

std::string read_config_file(const std::string& path) {
  if (path == "-") return read_config(std::cin, config_name(path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::kInvalidInput, "cannot open the config file").at(path, 0);
  return read_config(in, path);
}

}  // namespace mpctune::cli
