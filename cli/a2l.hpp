// `mpctune a2l --elf ECU.elf --a2l FILE`: the addresses of an A2L file that `tune --a2l` wrote,
// filled in from the ECU image's symbol table, the file rewritten atomically. Both files are
// untrusted input: the A2L is read by a grammar of what mpctune writes, the image by elf.hpp.
#pragma once

#include <string>

namespace mpctune::cli {

struct A2lOptions {
  std::string elf;
  std::string a2l;
};

/// The A2L text with its addresses filled in, and how many.
struct FilledA2l {
  std::string text;
  int filled = 0;
};

/// Every CHARACTERISTIC's address becomes its SYMBOL_LINK's symbol's address plus the link's
/// offset, and BYTE_ORDER that of the image (MSB_FIRST for a big-endian one, MSB_LAST for a
/// little-endian one). `a2l_name` and `elf_name` are the files' names, for messages. Throws
/// Error(kInvalidInput):
/// - "--a2l", placed at the file's line, for anything mpctune does not write: a block that is not
///   one of mpctune's (IF_DATA, /include: a master A2L), an /end without its /begin, a block left
///   open, a characteristic without exactly one VALUE or VAL_BLK with a hex address, a MATRIX_DIM
///   that is not three whole numbers from 1 to 65535, a SYMBOL_LINK that is not a C identifier and
///   an offset from 0 to 2^31 - 1, a record layout that is not FLOAT32_IEEE or FLOAT64_IEEE;
/// - "--elf" for an image that is not ELF, or lacks the symbol, or whose symbol is smaller than
///   the fields, or that puts a field at an address ASAP2's 32 bits cannot hold.
/// Time and memory are linear in the sizes of the two files.
FilledA2l fill_a2l(const std::string& a2l_name, const std::string& a2l_text, const std::string& elf_name,
                   const std::string& image);

/// fill_a2l on the two files, and the A2L written back (write_output). Throws as fill_a2l does,
/// Error for a file that cannot be read, and WriteError; on any of them the file is left as it
/// was. Returns the number of addresses written.
int fill_a2l_addresses(const A2lOptions& options);

}  // namespace mpctune::cli
