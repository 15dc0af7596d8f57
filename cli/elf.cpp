#include "elf.hpp"

#include <vector>

#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"

namespace mpctune::cli {
namespace {

/// The image's bytes, read as the image's integers; any read past the end throws.
class Reader {
 public:
  Reader(const std::string& file, const std::string& bytes) : file_(file), bytes_(bytes) {}
  void set_format(bool wide, bool big) {
    wide_ = wide;
    big_ = big;
  }
  bool wide() const { return wide_; }
  std::uint64_t read(std::uint64_t at, int size) const {
    if (at > bytes_.size() || bytes_.size() - at < static_cast<std::uint64_t>(size)) {
      throw Error(ErrorKind::kInvalidInput, "--elf", quoted(file_), "an ELF image whose tables lie inside the file");
    }
    std::uint64_t value = 0;
    for (int i = 0; i < size; ++i) {
      const std::uint64_t byte =
          static_cast<unsigned char>(bytes_[at + static_cast<std::uint64_t>(big_ ? i : size - 1 - i)]);
      value = (value << 8) | byte;
    }
    return value;
  }
  /// A word: 8 bytes in a 64-bit image, 4 in a 32-bit one.
  std::uint64_t word(std::uint64_t at) const { return read(at, wide_ ? 8 : 4); }
  std::string text(std::uint64_t at) const {
    std::string out;
    for (std::uint64_t k = at; read(k, 1) != 0; ++k) out += bytes_[k];
    return out;
  }

 private:
  const std::string& file_;
  const std::string& bytes_;
  bool wide_ = true, big_ = false;
};

struct Section {
  std::uint64_t name, type, offset, size, link, entry_size;
};

}  // namespace

std::optional<ElfSymbol> find_elf_symbol(const std::string& file, const std::string& bytes, const std::string& name) {
  if (bytes.size() < 52 ||
      bytes.compare(0, 4,
                    "\x7f"
                    "ELF") != 0 ||
      (bytes[4] != 1 && bytes[4] != 2) || (bytes[5] != 1 && bytes[5] != 2)) {
    throw Error(ErrorKind::kInvalidInput, "--elf", quoted(file) + " (not an ELF image)",
                "the ECU's linked ELF image, with its symbol table");
  }
  Reader r(file, bytes);
  r.set_format(bytes[4] == 2, bytes[5] == 2);
  const bool w = r.wide();
  const std::uint64_t table = r.word(w ? 0x28 : 0x20);
  const std::uint64_t entry = r.read(w ? 0x3A : 0x2E, 2), count = r.read(w ? 0x3C : 0x30, 2);
  const std::uint64_t names_index = r.read(w ? 0x3E : 0x32, 2);
  std::vector<Section> sections;
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::uint64_t at = table + i * entry;
    sections.push_back({r.read(at, 4), r.read(at + 4, 4), r.word(at + (w ? 24 : 16)), r.word(at + (w ? 32 : 20)),
                        r.read(at + (w ? 40 : 24), 4), r.word(at + (w ? 56 : 36))});
  }
  const auto section_name = [&](std::uint64_t index) {
    return index < sections.size() && names_index < sections.size()
               ? r.text(sections[names_index].offset + sections[index].name)
               : std::string();
  };
  for (const std::uint64_t wanted : {2u, 11u}) {  // SHT_SYMTAB, then SHT_DYNSYM
    for (const Section& s : sections) {
      if (s.type != wanted || s.entry_size == 0 || s.link >= sections.size()) continue;
      for (std::uint64_t at = s.offset; at + s.entry_size <= s.offset + s.size; at += s.entry_size) {
        if (r.read(at + (w ? 6 : 14), 2) == 0) continue;  // SHN_UNDEF: a reference, not the definition
        if (r.text(sections[s.link].offset + r.read(at, 4)) != name) continue;
        ElfSymbol symbol;
        symbol.address = w ? r.read(at + 8, 8) : r.read(at + 4, 4);
        symbol.size = w ? r.read(at + 16, 8) : r.read(at + 8, 4);
        symbol.section = section_name(w ? r.read(at + 6, 2) : r.read(at + 14, 2));
        return symbol;
      }
    }
  }
  return std::nullopt;
}

}  // namespace mpctune::cli
