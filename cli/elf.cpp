#include "elf.hpp"

#include <algorithm>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"

namespace mpctune::cli {
namespace {

constexpr std::uint64_t kSymtab = 2, kDynsym = 11, kNobits = 8;  // sh_type
constexpr std::size_t kMaxNameRead = 4096;                       // a section's name, read for messages

/// The image's bytes, read as the image's integers. Every read is checked against the file's
/// size and a read past it throws, naming the field and its offset.
class Reader {
 public:
  Reader(const std::string& file, const std::string& bytes) : file_(file), bytes_(bytes) {}
  void set_format(bool wide, bool big) {
    wide_ = wide;
    big_ = big;
  }
  bool wide() const { return wide_; }
  std::uint64_t size() const { return bytes_.size(); }

  [[noreturn]] void fail(std::uint64_t at, const std::string& what) const {
    throw Error(ErrorKind::kInvalidInput, "--elf",
                fmt::format("{} ({} at offset 0x{:X}, in a file of {} bytes)", quoted(file_), what, at, bytes_.size()),
                "the ECU's linked ELF image, with its symbol table");
  }
  /// True when [at, at + length) lies inside the file.
  bool inside(std::uint64_t at, std::uint64_t length) const { return at <= size() && size() - at >= length; }
  std::uint64_t read(std::uint64_t at, int size, const char* field) const {
    if (!inside(at, static_cast<std::uint64_t>(size))) fail(at, std::string(field) + " past the end");
    std::uint64_t value = 0;
    for (int i = 0; i < size; ++i) {
      const std::uint64_t byte =
          static_cast<unsigned char>(bytes_[at + static_cast<std::uint64_t>(big_ ? i : size - 1 - i)]);
      value = (value << 8) | byte;
    }
    return value;
  }
  /// A word: 8 bytes in a 64-bit image, 4 in a 32-bit one.
  std::uint64_t word(std::uint64_t at, const char* field) const { return read(at, wide_ ? 8 : 4, field); }
  /// The NUL-terminated string at `at` if it ends before `end` and within `limit` characters;
  /// nullopt otherwise. Reads at most limit + 1 bytes, so a long string costs nothing per use.
  std::optional<std::string> text(std::uint64_t at, std::uint64_t end, std::size_t limit) const {
    end = std::min(end, size());
    if (at >= end) return std::nullopt;
    const std::uint64_t stop = std::min<std::uint64_t>(end, at + limit + 1);
    const char* begin = bytes_.data() + at;
    const char* nul = std::find(begin, bytes_.data() + stop, '\0');
    if (nul == bytes_.data() + stop) return std::nullopt;
    return std::string(begin, nul);
  }

 private:
  const std::string& file_;
  const std::string& bytes_;
  bool wide_ = true, big_ = false;
};

struct Section {
  std::uint64_t header;  // the offset of its header, for messages
  std::uint64_t name, type, offset, size, link, entry_size;
};

}  // namespace

ElfSymbols find_elf_symbols(const std::string& file, const std::string& bytes, const std::set<std::string>& names) {
  if (bytes.size() < 52 ||
      bytes.compare(0, 4,
                    "\x7f"
                    "ELF") != 0 ||
      (bytes[4] != 1 && bytes[4] != 2) || (bytes[5] != 1 && bytes[5] != 2)) {
    throw Error(ErrorKind::kInvalidInput, "--elf", quoted(file) + " (not an ELF image)",
                "the ECU's linked ELF image, with its symbol table");
  }
  Reader r(file, bytes);
  ElfSymbols out;
  out.wide = bytes[4] == 2;
  out.big_endian = bytes[5] == 2;
  r.set_format(out.wide, out.big_endian);
  const bool w = out.wide;
  if (w && bytes.size() < 64) r.fail(0, "a 64-bit ELF header cut short");
  const std::uint64_t table = r.word(w ? 0x28 : 0x20, "e_shoff");
  const std::uint64_t entry = r.read(w ? 0x3A : 0x2E, 2, "e_shentsize");
  const std::uint64_t count = r.read(w ? 0x3C : 0x30, 2, "e_shnum");
  const std::uint64_t names_index = r.read(w ? 0x3E : 0x32, 2, "e_shstrndx");
  const std::uint64_t header_size = w ? 64 : 40, symbol_size = w ? 24 : 16;
  if (count > 0 && entry < header_size) {
    r.fail(w ? 0x3A : 0x2E, fmt::format("e_shentsize {}, less than a section header's {} bytes", entry, header_size));
  }
  if (count > 0 && !r.inside(table, count * entry)) {
    r.fail(table, fmt::format("a section header table of {} entries of {} bytes past the end", count, entry));
  }
  std::vector<Section> sections;
  sections.reserve(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::uint64_t at = table + i * entry;
    sections.push_back({at, r.read(at, 4, "sh_name"), r.read(at + 4, 4, "sh_type"),
                        r.word(at + (w ? 24 : 16), "sh_offset"), r.word(at + (w ? 32 : 20), "sh_size"),
                        r.read(at + (w ? 40 : 24), 4, "sh_link"), r.word(at + (w ? 56 : 36), "sh_entsize")});
  }
  // The symbol tables and their string tables inside the file, the symbol tables apart from each
  // other: so every byte of a symbol table is read once, whatever the headers say.
  std::vector<const Section*> tables;
  for (const Section& s : sections) {
    if ((s.type != kSymtab && s.type != kDynsym) || s.size == 0) continue;
    if (!r.inside(s.offset, s.size)) r.fail(s.header, "a symbol table that lies past the end");
    if (s.entry_size < symbol_size) {
      r.fail(s.header,
             fmt::format("a symbol table's sh_entsize {}, less than a symbol's {} bytes", s.entry_size, symbol_size));
    }
    if (s.link >= sections.size() || sections[s.link].type == kNobits ||
        !r.inside(sections[s.link].offset, sections[s.link].size)) {
      r.fail(s.header, fmt::format("a symbol table whose string table (section {}) lies outside the file", s.link));
    }
    tables.push_back(&s);
  }
  std::vector<const Section*> by_offset = tables;
  std::sort(by_offset.begin(), by_offset.end(),
            [](const Section* a, const Section* b) { return a->offset < b->offset; });
  for (std::size_t i = 1; i < by_offset.size(); ++i) {
    if (by_offset[i]->offset < by_offset[i - 1]->offset + by_offset[i - 1]->size) {
      r.fail(by_offset[i]->header, "a symbol table that overlaps another");
    }
  }
  if (names_index != 0 && names_index < sections.size() &&
      !r.inside(sections[names_index].offset, sections[names_index].size)) {
    r.fail(sections[names_index].header, "a section name table (e_shstrndx) that lies past the end");
  }
  std::size_t longest = 0;
  for (const std::string& n : names) longest = std::max(longest, n.size());
  const auto section_name = [&](std::uint64_t index) -> std::string {
    if (index >= sections.size() || names_index >= sections.size()) return std::string();
    const Section& strings = sections[names_index];
    return r.text(strings.offset + sections[index].name, strings.offset + strings.size, kMaxNameRead).value_or("");
  };
  for (const std::uint64_t wanted : {kSymtab, kDynsym}) {  // .symtab first, then .dynsym
    for (const Section* s : tables) {
      if (s->type != wanted) continue;
      const Section& strings = sections[s->link];
      for (std::uint64_t at = s->offset; s->offset + s->size - at >= s->entry_size; at += s->entry_size) {
        const std::uint64_t shndx = r.read(at + (w ? 6 : 14), 2, "st_shndx");
        if (shndx == 0) continue;  // SHN_UNDEF: a reference, not the definition
        const std::uint64_t name_at = r.read(at, 4, "st_name");
        const std::optional<std::string> name =
            r.text(strings.offset + name_at, strings.offset + strings.size, longest);
        if (!name || names.count(*name) == 0 || out.found.count(*name) != 0) continue;
        ElfSymbol symbol;
        symbol.address = w ? r.read(at + 8, 8, "st_value") : r.read(at + 4, 4, "st_value");
        symbol.size = w ? r.read(at + 16, 8, "st_size") : r.read(at + 8, 4, "st_size");
        symbol.section = section_name(shndx);
        out.found.emplace(*name, symbol);
      }
    }
  }
  return out;
}

}  // namespace mpctune::cli
