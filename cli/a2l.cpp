#include "a2l.hpp"

#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "elf.hpp"
#include "mpctune/codegen/identifier.hpp"
#include "mpctune/config/config.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"
#include "output.hpp"

namespace mpctune::cli {
namespace {

constexpr const char* kExpected = "an A2L file that mpctune tune --a2l wrote";
constexpr std::size_t kMaxSymbolName = 255;
constexpr long long kMaxDimension = 65535;          // MATRIX_DIM's UWORD
constexpr long long kMaxOffset = 2147483647;        // SYMBOL_LINK's LONG, not negative
constexpr std::uint64_t kMaxAddress = 0xFFFFFFFFu;  // ASAP2's ULONG addresses

std::string read_file(const std::string& path, const char* option) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::kInvalidInput, option, quoted(path) + " (cannot be read)", "a file that can be read");
  std::ostringstream text;
  text << in.rdbuf();
  if (!in.good() && !in.eof()) {
    throw Error(ErrorKind::kInvalidInput, option, quoted(path) + " (cannot be read)", "a file that can be read");
  }
  return text.str();
}

struct Token {
  std::string text;
  std::size_t column = 0;
  bool quoted = false;
};

/// The blocks of mpctune's A2L, each with the block it sits in ("" the top of the file).
const std::map<std::string, std::string>& block_parents() {
  static const std::map<std::string, std::string> parents = {{"PROJECT", ""},
                                                             {"MODULE", "PROJECT"},
                                                             {"MOD_COMMON", "MODULE"},
                                                             {"MOD_PAR", "MODULE"},
                                                             {"MEMORY_SEGMENT", "MOD_PAR"},
                                                             {"RECORD_LAYOUT", "MODULE"},
                                                             {"COMPU_METHOD", "MODULE"},
                                                             {"CHARACTERISTIC", "MODULE"}};
  return parents;
}

struct Characteristic {
  std::size_t begin = 0;  // the line of its /begin
  std::string name;
  std::optional<std::size_t> kind_line;  // VALUE or VAL_BLK
  std::size_t address_column = 0, address_length = 0;
  bool block = false;  // VAL_BLK
  std::string layout;
  std::optional<std::uint64_t> count;  // MATRIX_DIM's product
  std::optional<std::string> symbol;
  std::uint64_t offset = 0;
};

class A2lReader {
 public:
  A2lReader(const std::string& name, const std::string& text) : name_(name) {
    std::size_t at = 0;
    while (at < text.size()) {
      const std::size_t newline = text.find('\n', at);
      const std::size_t end = newline == std::string::npos ? text.size() : newline;
      lines_.push_back(text.substr(at, end - at));
      at = end + 1;
    }
  }

  [[noreturn]] void fail(std::size_t line, const std::string& what, const std::string& expected = kExpected) const {
    throw Error(ErrorKind::kInvalidInput, "--a2l", what, expected).at(name_, static_cast<int>(line + 1));
  }

  void read() {
    std::vector<std::pair<std::string, std::size_t>> open;  // the blocks open, with their lines
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      const std::vector<Token> t = tokens(i);
      if (t.empty()) continue;
      const std::string& key = t[0].text;
      const std::string inside = open.empty() ? "" : open.back().first;
      if (t[0].quoted) fail(i, "a string " + quoted(key) + " where a keyword belongs");
      // A block opens and ends only as a line's first word, as mpctune writes it: a /begin or
      // /include further on would hide a block from this reader.
      for (std::size_t k = 1; k < t.size(); ++k) {
        if (!t[k].quoted && (t[k].text == "/begin" || t[k].text == "/end" || t[k].text == "/include")) {
          fail(i, t[k].text + " after " + quoted(key) + " on one line",
               kExpected + std::string(", one block keyword a line"));
        }
      }
      if (key == "/include")
        fail(i, "/include (a master A2L that includes others)", kExpected + std::string(", alone"));
      if (key == "/begin") {
        if (t.size() < 2 || t[1].quoted) fail(i, "/begin without a block name");
        const std::string& kind = t[1].text;
        const auto parent = block_parents().find(kind);
        if (parent == block_parents().end() || parent->second != inside) {
          fail(i, "/begin " + kind + (inside.empty() ? " at the top" : " in " + inside) +
                      (kind == "IF_DATA" ? " (tool-specific data of a master A2L)" : ""));
        }
        if (kind == "CHARACTERISTIC" || kind == "RECORD_LAYOUT") {
          if (t.size() < 3 || t[2].quoted) fail(i, "/begin " + kind + " without a name");
        }
        if (kind == "CHARACTERISTIC") {
          characteristics_.push_back({});
          characteristics_.back().begin = i;
          characteristics_.back().name = t[2].text;
        }
        if (kind == "RECORD_LAYOUT") layout_ = t[2].text;
        open.emplace_back(kind, i);
        continue;
      }
      if (key == "/end") {
        if (t.size() != 2 || t[1].quoted) fail(i, "/end without exactly one block name");
        if (open.empty()) fail(i, "/end " + t[1].text + " without its /begin");
        if (t[1].text != inside) {
          fail(i,
               "/end " + t[1].text + " inside /begin " + inside + " of line " + std::to_string(open.back().second + 1));
        }
        if (inside == "CHARACTERISTIC") check(characteristics_.back(), i);
        open.pop_back();
        continue;
      }
      if (inside.empty()) {
        if (key != "ASAP2_VERSION") fail(i, quoted(key) + " at the top of the file");
      } else if (inside == "CHARACTERISTIC") {
        field(characteristics_.back(), t, i);
      } else if (inside == "RECORD_LAYOUT") {
        if (key != "FNC_VALUES" || t.size() < 3) fail(i, quoted(key) + " in a RECORD_LAYOUT");
        const std::size_t bytes = t[2].quoted                   ? 0
                                  : t[2].text == "FLOAT32_IEEE" ? 4
                                  : t[2].text == "FLOAT64_IEEE" ? 8
                                                                : 0;
        if (bytes == 0)
          fail(i, "FNC_VALUES of " + quoted(t[2].text), "FLOAT32_IEEE or FLOAT64_IEEE, as mpctune writes");
        layouts_[layout_] = bytes;
      } else if (inside == "MOD_COMMON" && key == "BYTE_ORDER") {
        if (t.size() != 2 || t[1].quoted || (t[1].text != "MSB_FIRST" && t[1].text != "MSB_LAST")) {
          fail(i, "BYTE_ORDER " + (t.size() > 1 ? quoted(t[1].text) : std::string("without a value")),
               "MSB_FIRST or MSB_LAST");
        }
        byte_order_ = {i, t[1].column, t[1].text.size()};
      }
      // Any other line of PROJECT, MODULE, MOD_COMMON, MOD_PAR, MEMORY_SEGMENT and COMPU_METHOD
      // is kept as written.
    }
    if (comment_open_) fail(*comment_open_, "a comment /* never closed");
    if (!open.empty()) fail(open.back().second, "/begin " + open.back().first + " never ended by /end");
    if (characteristics_.empty()) fail(0, "no CHARACTERISTIC");
  }

  /// The addresses filled in from the image.
  FilledA2l fill(const std::string& elf_name, const std::string& image) {
    std::set<std::string> names;
    for (const Characteristic& c : characteristics_) names.insert(*c.symbol);
    const ElfSymbols elf = find_elf_symbols(elf_name, image, names);
    FilledA2l out;
    for (const Characteristic& c : characteristics_) {
      const auto s = elf.found.find(*c.symbol);
      if (s == elf.found.end()) {
        throw Error(ErrorKind::kInvalidInput, "--elf", quoted(elf_name) + " without the symbol " + *c.symbol,
                    "the ECU image linked with the header's calibration source file");
      }
      const std::uint64_t bytes = *c.count * layouts_.at(c.layout);
      if (c.offset > s->second.size || s->second.size - c.offset < bytes) {
        throw Error(ErrorKind::kInvalidInput, "--elf",
                    fmt::format("{} of {} bytes in {}", *c.symbol, s->second.size, quoted(elf_name)),
                    fmt::format("at least {} bytes for {} ({} at offset {}): an image built with the header's runtime "
                                "and scalar, by an ABI that lays mpctune_params out as the A2L does (int and enum of "
                                "4 bytes, each real aligned to its size; i386 aligns a double to 4 bytes, and FILE.c "
                                "then stops the build at P_LAYOUT)",
                                c.offset + bytes, c.name, *c.count, c.offset));
      }
      const std::uint64_t address = s->second.address + c.offset;
      if (s->second.address > kMaxAddress || address > kMaxAddress || kMaxAddress - address < bytes - 1) {
        throw Error(ErrorKind::kInvalidInput, "--elf",
                    fmt::format("{} at 0x{:X} in {} ({} at offset {})", *c.symbol, s->second.address, quoted(elf_name),
                                c.name, c.offset),
                    "addresses that ASAP2's 32 bits hold (below 0x100000000)");
      }
      lines_[*c.kind_line].replace(c.address_column, c.address_length, fmt::format("0x{:08X}", address));
      ++out.filled;
    }
    if (byte_order_) {
      lines_[byte_order_->line].replace(byte_order_->column, byte_order_->length,
                                        elf.big_endian ? "MSB_FIRST" : "MSB_LAST");
    }
    for (const std::string& line : lines_) out.text += line + "\n";
    return out;
  }

 private:
  /// The words and strings of line i outside comments (/* */ across lines, // to the end).
  std::vector<Token> tokens(std::size_t i) {
    const std::string& line = lines_[i];
    std::vector<Token> out;
    std::size_t at = 0;
    while (at < line.size()) {
      if (comment_open_) {
        const std::size_t close = line.find("*/", at);
        if (close == std::string::npos) return out;
        comment_open_.reset();
        at = close + 2;
        continue;
      }
      const char ch = line[at];
      if (ch == ' ' || ch == '\t' || ch == '\r') {
        ++at;
      } else if (line.compare(at, 2, "/*") == 0) {
        comment_open_ = i;
        at += 2;
      } else if (line.compare(at, 2, "//") == 0) {
        return out;
      } else if (ch == '"') {
        std::size_t end = at + 1;
        while (end < line.size() && line[end] != '"') end += line[end] == '\\' ? 2 : 1;
        if (end >= line.size()) fail(i, "a string \" never closed on its line");
        out.push_back({line.substr(at + 1, end - at - 1), at, true});
        at = end + 1;
      } else {
        std::size_t end = at;
        while (end < line.size() && line[end] != ' ' && line[end] != '\t' && line[end] != '\r' && line[end] != '"' &&
               line.compare(end, 2, "/*") != 0) {
          ++end;
        }
        out.push_back({line.substr(at, end - at), at, false});
        at = end;
      }
    }
    return out;
  }

  /// A line inside a CHARACTERISTIC.
  void field(Characteristic& c, const std::vector<Token>& t, std::size_t i) {
    const std::string& key = t[0].text;
    std::string why;
    if (key == "VALUE" || key == "VAL_BLK") {
      if (c.kind_line) fail(i, "a second VALUE or VAL_BLK in " + c.name);
      const std::string& address = t.size() > 1 ? t[1].text : std::string();
      const bool hex = address.size() > 2 && address.size() <= 10 && address.compare(0, 2, "0x") == 0 &&
                       address.find_first_not_of("0123456789abcdefABCDEF", 2) == std::string::npos;
      if (!hex || t[1].quoted) {
        fail(i, key + " of " + c.name + " with the address " + (address.empty() ? "missing" : quoted(address)),
             "an address 0x followed by 1 to 8 hex digits");
      }
      if (t.size() < 3 || t[2].quoted || layouts_.count(t[2].text) == 0) {
        fail(i, key + " of " + c.name + " with the record layout " + (t.size() < 3 ? "missing" : quoted(t[2].text)),
             "a RECORD_LAYOUT defined above it");
      }
      c.kind_line = i;
      c.address_column = t[1].column;
      c.address_length = address.size();
      c.block = key == "VAL_BLK";
      c.layout = t[2].text;
    } else if (key == "MATRIX_DIM") {
      if (c.count) fail(i, "a second MATRIX_DIM in " + c.name);
      if (t.size() != 4) fail(i, "MATRIX_DIM of " + c.name + " with " + std::to_string(t.size() - 1) + " numbers", "3");
      std::uint64_t count = 1;
      for (std::size_t k = 1; k < 4; ++k) {
        const std::optional<long long> d = parse_whole(t[k].text, 1, kMaxDimension, &why);
        if (!d || t[k].quoted) {
          fail(i, "MATRIX_DIM of " + c.name + " with " + quoted(t[k].text) + why, "whole numbers from 1 to 65535");
        }
        count *= static_cast<std::uint64_t>(*d);
      }
      c.count = count;
    } else if (key == "SYMBOL_LINK") {
      if (c.symbol) fail(i, "a second SYMBOL_LINK in " + c.name);
      if (t.size() != 3 || !t[1].quoted || t[1].text.size() > kMaxSymbolName || !is_c_identifier(t[1].text)) {
        fail(i, "SYMBOL_LINK of " + c.name + (t.size() > 1 ? " " + quoted(t[1].text) : std::string()),
             "SYMBOL_LINK \"NAME\" OFFSET with NAME a C identifier of the image");
      }
      const std::optional<long long> offset = parse_whole(t[2].text, 0, kMaxOffset, &why);
      if (!offset || t[2].quoted) {
        fail(i, "SYMBOL_LINK of " + c.name + " with the offset " + quoted(t[2].text) + why,
             "a whole number from 0 to 2147483647");
      }
      c.symbol = t[1].text;
      c.offset = static_cast<std::uint64_t>(*offset);
    } else {
      fail(i, quoted(key) + " in the CHARACTERISTIC " + c.name);
    }
  }

  /// A CHARACTERISTIC at its /end (line i): one VALUE or VAL_BLK, MATRIX_DIM with VAL_BLK only, a SYMBOL_LINK.
  void check(Characteristic& c, std::size_t i) const {
    if (!c.kind_line) fail(i, c.name + " without VALUE or VAL_BLK");
    if (c.block != c.count.has_value()) {
      fail(i, c.name + (c.block ? ", a VAL_BLK without MATRIX_DIM" : ", a VALUE with MATRIX_DIM"));
    }
    if (!c.symbol) fail(i, c.name + " without SYMBOL_LINK");
    if (!c.count) c.count = 1;
  }

  struct Place {
    std::size_t line, column, length;
  };
  std::string name_;
  std::vector<std::string> lines_;
  std::optional<std::size_t> comment_open_;  // the line where an open /* began
  std::vector<Characteristic> characteristics_;
  std::map<std::string, std::size_t> layouts_;  // RECORD_LAYOUT name: bytes per value
  std::string layout_;                          // the RECORD_LAYOUT open
  std::optional<Place> byte_order_;
};

}  // namespace

FilledA2l fill_a2l(const std::string& a2l_name, const std::string& a2l_text, const std::string& elf_name,
                   const std::string& image) {
  A2lReader reader(a2l_name, a2l_text);
  reader.read();
  return reader.fill(elf_name, image);
}

int fill_a2l_addresses(const A2lOptions& o) {
  const std::string image = read_file(o.elf, "--elf");
  const std::string text = read_file(o.a2l, "--a2l");
  const FilledA2l filled = fill_a2l(o.a2l, text, o.elf, image);
  write_output(o.a2l, filled.text);
  return filled.filled;
}

}  // namespace mpctune::cli
