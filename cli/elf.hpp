// Reading the symbol table of an ELF image (32 or 64 bit, either byte order), for
// `mpctune a2l --elf`: the ELF format read directly, no library. The image is untrusted input:
// every table must lie inside the file, the symbol tables may not overlap, and the work is
// linear in the file's size whatever the tables say.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>

namespace mpctune::cli {

/// A symbol of the image: its value (the address) and size, and the name of its section.
struct ElfSymbol {
  std::uint64_t address = 0;
  std::uint64_t size = 0;
  std::string section;
};

/// What the image says of itself and of the symbols asked for.
struct ElfSymbols {
  bool wide = false;        ///< ELFCLASS64 (else 32-bit: addresses below 2^32)
  bool big_endian = false;  ///< ELFDATA2MSB
  /// The defined symbols among the names asked for, from .symtab, else .dynsym; a name the image
  /// does not define is absent.
  std::map<std::string, ElfSymbol> found;
};

/// The symbols `names` of the image `bytes` (read from `file`, named in messages). Throws
/// Error(kInvalidInput, "--elf") naming the offset and the field when `bytes` is not an ELF
/// image, a table lies outside it, an entry is smaller than the format's, or two symbol tables
/// overlap. Time and memory are linear in bytes.size() plus the names' lengths.
ElfSymbols find_elf_symbols(const std::string& file, const std::string& bytes, const std::set<std::string>& names);

}  // namespace mpctune::cli
