#include "a2l.hpp"

#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "elf.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"
#include "output.hpp"

namespace mpctune::cli {
namespace {

std::string read_file(const std::string& path, const char* option) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::kInvalidInput, option, quoted(path) + " (cannot be read)", "a file that can be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

int fill_a2l_addresses(const A2lOptions& o) {
  const std::string image = read_file(o.elf, "--elf");
  const std::string text = read_file(o.a2l, "--a2l");
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::size_t scalar_bytes = 0;
  for (const std::string& line : lines) {
    const std::vector<std::string> w = words(line);
    if (w.size() >= 3 && w[0] == "FNC_VALUES")
      scalar_bytes = w[2] == "FLOAT64_IEEE" ? 8 : w[2] == "FLOAT32_IEEE" ? 4 : 0;
  }
  if (scalar_bytes == 0) {
    throw Error(ErrorKind::kInvalidInput, "--a2l",
                quoted(o.a2l) + " without FNC_VALUES of FLOAT32_IEEE or FLOAT64_IEEE",
                "an A2L file that mpctune tune --a2l wrote");
  }
  int filled = 0;
  std::size_t begin = 0;  // the line of the open CHARACTERISTIC
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::vector<std::string> w = words(lines[i]);
    if (w.size() >= 2 && w[0] == "/begin" && w[1] == "CHARACTERISTIC") begin = i;
    if (!(w.size() >= 2 && w[0] == "/end" && w[1] == "CHARACTERISTIC")) continue;
    const std::string name = words(lines[begin]).at(2);
    std::size_t kind_line = 0, count = 1;
    std::string symbol;
    unsigned long long offset = 0;
    for (std::size_t k = begin + 1; k < i; ++k) {
      const std::vector<std::string> f = words(lines[k]);
      if (f.empty()) continue;
      if (f[0] == "VALUE" || f[0] == "VAL_BLK") kind_line = k;
      if (f[0] == "MATRIX_DIM" && f.size() == 4) count = std::stoul(f[1]) * std::stoul(f[2]) * std::stoul(f[3]);
      if (f[0] == "SYMBOL_LINK" && f.size() == 3 && f[1].size() > 2) {
        symbol = f[1].substr(1, f[1].size() - 2);
        offset = std::stoull(f[2]);
      }
    }
    if (kind_line == 0 || symbol.empty()) {
      throw Error(ErrorKind::kInvalidInput, "--a2l", name + " without VALUE or VAL_BLK and SYMBOL_LINK",
                  "an A2L file that mpctune tune --a2l wrote");
    }
    const std::optional<ElfSymbol> s = find_elf_symbol(o.elf, image, symbol);
    if (!s) {
      throw Error(ErrorKind::kInvalidInput, "--elf", quoted(o.elf) + " without the symbol " + symbol,
                  "the ECU image linked with the header's calibration source file");
    }
    if (offset + count * scalar_bytes > s->size) {
      throw Error(
          ErrorKind::kInvalidInput, "--elf", fmt::format("{} of {} bytes in {}", symbol, s->size, quoted(o.elf)),
          fmt::format("at least {} bytes for {} ({} at offset {}): an image built with the header's runtime and scalar",
                      offset + count * scalar_bytes, name, count, offset));
    }
    std::string& line = lines[kind_line];
    const std::size_t at = line.find("0x");
    line.replace(at, line.find(' ', at) - at, fmt::format("0x{:08X}", s->address + offset));
    ++filled;
  }
  std::string out;
  for (const std::string& line : lines) out += line + "\n";
  write_output(o.a2l, out);
  return filled;
}

}  // namespace mpctune::cli
