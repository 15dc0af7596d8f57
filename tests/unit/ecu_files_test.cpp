// The readers of `mpctune a2l` as parsers of untrusted input (cli/elf.hpp, cli/a2l.hpp): every
// malformed field of an ELF image or an A2L file is an Error naming the option and, for the
// A2L, the line; the addresses of a well-formed pair are the symbol's plus the offsets; and
// images built to make a reader quadratic (aliased section headers, names sharing one long
// string) are refused or read in one pass. The images are built here, byte by byte, from the
// ELF specification's layouts.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "a2l.hpp"
#include "elf.hpp"
#include "mpctune/core/error.hpp"

namespace {

using mpctune::Error;
using mpctune::cli::fill_a2l;
using mpctune::cli::find_elf_symbols;

/// An ELF image: null, .symtab, .strtab and .shstrtab sections, the symbols given.
struct Symbol {
  std::string name;
  std::uint64_t value, size;
};

class ElfBuilder {
 public:
  ElfBuilder(bool wide, bool big) : wide_(wide), big_(big) {}

  void put(std::string& out, std::uint64_t at, std::uint64_t value, int size) const {
    if (out.size() < at + static_cast<std::uint64_t>(size)) out.resize(at + static_cast<std::uint64_t>(size), '\0');
    for (int i = 0; i < size; ++i) {
      const int shift = 8 * (big_ ? size - 1 - i : i);
      out[at + static_cast<std::uint64_t>(i)] = static_cast<char>((value >> shift) & 0xFF);
    }
  }

  /// The image; `shared_name` makes every symbol but the first point at one string of that many
  /// characters; `copies` repeats the .symtab's section header that many more times.
  std::string build(const std::vector<Symbol>& symbols, std::size_t shared_name = 0, int copies = 0) const {
    const std::uint64_t sym_size = wide_ ? 24 : 16, sh_size = wide_ ? 64 : 40, eh_size = wide_ ? 64 : 52;
    std::string strtab(1, '\0');
    std::vector<std::uint64_t> name_at;
    for (const Symbol& s : symbols) {
      name_at.push_back(strtab.size());
      strtab += s.name + '\0';
    }
    std::uint64_t long_at = 0;
    if (shared_name > 0) {
      long_at = strtab.size();
      strtab += std::string(shared_name, 'x') + '\0';
    }
    const std::string shstrtab = std::string("\0.symtab\0.strtab\0.shstrtab\0", 27);
    std::string out(eh_size, '\0');
    out.replace(0, 4,
                "\x7f"
                "ELF");
    out[4] = wide_ ? 2 : 1;
    out[5] = big_ ? 2 : 1;
    out[6] = 1;
    const std::uint64_t symtab_at = out.size();
    out.resize(symtab_at + sym_size * (symbols.size() + 1), '\0');  // entry 0 is the null symbol
    for (std::size_t i = 0; i < symbols.size(); ++i) {
      const std::uint64_t at = symtab_at + sym_size * (i + 1);
      put(out, at, i == 0 || shared_name == 0 ? name_at[i] : long_at, 4);
      if (wide_) {
        put(out, at + 6, 1, 2);  // st_shndx: defined in section 1
        put(out, at + 8, symbols[i].value, 8);
        put(out, at + 16, symbols[i].size, 8);
      } else {
        put(out, at + 4, symbols[i].value, 4);
        put(out, at + 8, symbols[i].size, 4);
        put(out, at + 14, 1, 2);
      }
    }
    const std::uint64_t strtab_at = out.size();
    out += strtab;
    const std::uint64_t shstrtab_at = out.size();
    out += shstrtab;
    const std::uint64_t table = out.size();
    const int count = 4 + copies;
    out.resize(table + sh_size * static_cast<std::uint64_t>(count), '\0');
    const auto header = [&](int index, std::uint64_t name, std::uint64_t type, std::uint64_t offset, std::uint64_t size,
                            std::uint64_t link, std::uint64_t entsize) {
      const std::uint64_t at = table + sh_size * static_cast<std::uint64_t>(index);
      put(out, at, name, 4);
      put(out, at + 4, type, 4);
      put(out, at + (wide_ ? 24 : 16), offset, wide_ ? 8 : 4);
      put(out, at + (wide_ ? 32 : 20), size, wide_ ? 8 : 4);
      put(out, at + (wide_ ? 40 : 24), link, 4);
      put(out, at + (wide_ ? 56 : 36), entsize, wide_ ? 8 : 4);
    };
    const std::uint64_t symtab_size = sym_size * (symbols.size() + 1);
    header(1, 1, 2, symtab_at, symtab_size, 2, sym_size);
    header(2, 9, 3, strtab_at, strtab.size(), 0, 0);
    header(3, 17, 3, shstrtab_at, shstrtab.size(), 0, 0);
    for (int k = 0; k < copies; ++k) header(4 + k, 1, 2, symtab_at, symtab_size, 2, sym_size);
    put(out, wide_ ? 0x28 : 0x20, table, wide_ ? 8 : 4);
    put(out, wide_ ? 0x3A : 0x2E, sh_size, 2);
    put(out, wide_ ? 0x3C : 0x30, static_cast<std::uint64_t>(count), 2);
    put(out, wide_ ? 0x3E : 0x32, 3, 2);
    return out;
  }

 private:
  bool wide_, big_;
};

/// The message of the Error that `f` throws, or "" (a failure) when it throws none.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no Error";
  return "";
}

TEST(Elf, FindsTheSymbolInEveryClassAndByteOrder) {
  for (const bool wide : {false, true}) {
    for (const bool big : {false, true}) {
      const std::string image = ElfBuilder(wide, big).build({{"other", 0x100, 4}, {"CAL", 0x20001000, 792}});
      const auto symbols = find_elf_symbols("ecu.elf", image, {"CAL", "missing"});
      EXPECT_EQ(symbols.wide, wide);
      EXPECT_EQ(symbols.big_endian, big);
      ASSERT_EQ(symbols.found.count("CAL"), 1u) << wide << big;
      EXPECT_EQ(symbols.found.at("CAL").address, 0x20001000u);
      EXPECT_EQ(symbols.found.at("CAL").size, 792u);
      EXPECT_EQ(symbols.found.at("CAL").section, ".symtab");  // section 1 of the builder
      EXPECT_EQ(symbols.found.count("missing"), 0u);
    }
  }
}

// Aliased section headers: 60 000 headers naming one symbol table are refused at once, not read
// 60 000 times.
TEST(Elf, OverlappingSymbolTablesAreRefused) {
  const std::string image = ElfBuilder(true, false).build({{"CAL", 0x1000, 792}}, 0, 60000);
  const std::string message = error_of([&] { find_elf_symbols("ecu.elf", image, {"CAL"}); });
  EXPECT_NE(message.find("--elf: got 'ecu.elf' (a symbol table that overlaps another at offset 0x"), std::string::npos)
      << message;
}

// Names that share one string of 2 MB: each name is read no further than the longest name asked
// for, so the image is read once.
TEST(Elf, NamesSharingOneLongStringAreReadOnce) {
  std::vector<Symbol> symbols(100000, Symbol{"s", 0x10, 4});
  symbols.front() = {"CAL", 0x1000, 792};
  const std::string image = ElfBuilder(false, false).build(symbols, 2000000);
  const auto found = find_elf_symbols("ecu.elf", image, {"CAL", "MISSING_SYMBOL"});
  EXPECT_EQ(found.found.size(), 1u);
}

TEST(Elf, MalformedTablesNameTheFieldAndOffset) {
  const ElfBuilder b(true, false);
  const std::string good = b.build({{"CAL", 0x1000, 792}});
  struct Case {
    std::uint64_t at;
    std::uint64_t value;
    int size;
    const char* message;
  };
  const std::uint64_t table = 64 + 24 * 2 + 5 + 27;  // after the header, the symbols, the strings
  for (const Case& c : {
           Case{0x28, 0xFFFFFFFFFFFFull, 8, "a section header table of 4 entries of 64 bytes past the end at offset"},
           Case{0x3A, 16, 2, "e_shentsize 16, less than a section header's 64 bytes"},
           Case{table + 64 + 56, 0, 8, "a symbol table's sh_entsize 0, less than a symbol's 24 bytes"},
           Case{table + 64 + 32, 1u << 30, 8, "a symbol table that lies past the end"},
           Case{table + 64 + 40, 9, 4, "a symbol table whose string table (section 9) lies outside the file"},
       }) {
    std::string image = good;
    b.put(image, c.at, c.value, c.size);
    const std::string message = error_of([&] { find_elf_symbols("ecu.elf", image, {"CAL"}); });
    EXPECT_NE(message.find(c.message), std::string::npos) << message;
    EXPECT_EQ(message.rfind("--elf: got 'ecu.elf' (", 0), 0u) << message;
  }
  EXPECT_NE(error_of([] {
              find_elf_symbols("x",
                               "\x7f"
                               "ELF",
                               {"CAL"});
            }).find("not an ELF image"),
            std::string::npos);
}

/// The A2L that tune --a2l writes for one array and one value (the lines as render_a2l gives).
std::string a2l_text() {
  return "/* a comment\n   over two lines */\n"
         "ASAP2_VERSION 1 71\n"
         "/begin PROJECT P \"p\"\n"
         "  /begin MODULE P \"m\"\n"
         "    /begin MOD_COMMON \"\"\n"
         "      BYTE_ORDER MSB_LAST\n"
         "    /end MOD_COMMON\n"
         "    /begin RECORD_LAYOUT RL_FLOAT32\n"
         "      FNC_VALUES 1 FLOAT32_IEEE COLUMN_DIR DIRECT\n"
         "    /end RECORD_LAYOUT\n"
         "    /begin COMPU_METHOD CM_Nm \"Nm\"\n"
         "      IDENTICAL \"%11.9\" \"Nm\"\n"
         "    /end COMPU_METHOD\n"
         "    /begin CHARACTERISTIC CAL.kx \"state gain\"\n"
         "      VAL_BLK 0x00000000 RL_FLOAT32 0 CM_Nm -1 1\n"
         "      MATRIX_DIM 2 1 1\n"
         "      SYMBOL_LINK \"CAL\" 8\n"
         "    /end CHARACTERISTIC\n"
         "    /begin CHARACTERISTIC CAL.ky \"gain\"\n"
         "      VALUE 0x00000000 RL_FLOAT32 0 CM_Nm -1 1\n"
         "      SYMBOL_LINK \"CAL\" 60\n"
         "    /end CHARACTERISTIC\n"
         "  /end MODULE\n"
         "/end PROJECT\n";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(A2l, AddressesAndByteOrderComeFromTheImage) {
  for (const bool big : {false, true}) {
    const std::string image = ElfBuilder(false, big).build({{"CAL", 0x20000100, 792}});
    const auto filled = fill_a2l("cal.a2l", a2l_text(), "ecu.elf", image);
    EXPECT_EQ(filled.filled, 2);
    std::string expected = replaced(a2l_text(), "VAL_BLK 0x00000000", "VAL_BLK 0x20000108");
    expected = replaced(expected, "VALUE 0x00000000", "VALUE 0x2000013C");
    if (big) expected = replaced(expected, "MSB_LAST", "MSB_FIRST");
    EXPECT_EQ(filled.text, expected);
  }
}

TEST(A2l, WhatMpctuneDoesNotWriteIsRefusedAtItsLine) {
  const std::string image = ElfBuilder(true, false).build({{"CAL", 0x1000, 792}});
  struct Case {
    std::string text;
    const char* message;
  };
  const std::string t = a2l_text();
  for (const Case& c : std::vector<Case>{
           {"/end MODULE\n" + t, "cal.a2l:1: --a2l: got /end MODULE without its /begin"},
           {replaced(t, "MATRIX_DIM 2 1 1", "MATRIX_DIM a 1 1"),
            "cal.a2l:17: --a2l: got MATRIX_DIM of CAL.kx with 'a'; expected whole numbers from 1 to 65535"},
           {replaced(t, "MATRIX_DIM 2 1 1", "MATRIX_DIM 70000 1 1"),
            "cal.a2l:17: --a2l: got MATRIX_DIM of CAL.kx "
            "with '70000' (too large)"},
           {replaced(t, "MATRIX_DIM 2 1 1", "MATRIX_DIM 2 1"), "cal.a2l:17: --a2l: got MATRIX_DIM of CAL.kx with 2"},
           {replaced(t, "SYMBOL_LINK \"CAL\" 8", "SYMBOL_LINK \"CAL\" x"),
            "cal.a2l:18: --a2l: got SYMBOL_LINK of CAL.kx with the offset 'x'"},
           {replaced(t, "SYMBOL_LINK \"CAL\" 8", "SYMBOL_LINK \"CAL\" -8"),
            "cal.a2l:18: --a2l: got SYMBOL_LINK of CAL.kx with the offset '-8' (too small)"},
           {replaced(t, "SYMBOL_LINK \"CAL\" 8", "SYMBOL_LINK CAL 8"), "cal.a2l:18: --a2l: got SYMBOL_LINK of CAL.kx"},
           {replaced(t, "VALUE 0x00000000", "VALUE 12"),
            "cal.a2l:21: --a2l: got VALUE of CAL.ky with the address '12'"},
           {replaced(t, "VALUE 0x00000000", "VALUE 0x100000000"),
            "cal.a2l:21: --a2l: got VALUE of CAL.ky with the address '0x100000000'"},
           {replaced(t, "VALUE 0x00000000 RL_FLOAT32", "VALUE 0x00000000 RL_FLOAT"),
            "cal.a2l:21: --a2l: got VALUE of CAL.ky with the record layout 'RL_FLOAT'"},
           {replaced(t, "      MATRIX_DIM 2 1 1\n", ""), "cal.a2l:18: --a2l: got CAL.kx, a VAL_BLK without MATRIX_DIM"},
           {replaced(t, "      SYMBOL_LINK \"CAL\" 60\n", ""), "cal.a2l:22: --a2l: got CAL.ky without SYMBOL_LINK"},
           {replaced(t, "  /end MODULE\n/end PROJECT\n", ""),
            "cal.a2l:5: --a2l: got /begin MODULE never ended by /end"},
           {replaced(t, "    /end CHARACTERISTIC\n  /end MODULE", "  /end MODULE"),
            "cal.a2l:23: --a2l: got /end MODULE inside /begin CHARACTERISTIC of line 20"},
           {replaced(t, "    /end MOD_COMMON\n", "      /begin IF_DATA XCP\n      /end IF_DATA\n    /end MOD_COMMON\n"),
            "cal.a2l:8: --a2l: got /begin IF_DATA in MOD_COMMON (tool-specific data of a master A2L)"},
           {replaced(t, "ASAP2_VERSION 1 71\n", "ASAP2_VERSION 1 71\n/include \"master.a2l\"\n"),
            "cal.a2l:4: --a2l: got /include (a master A2L that includes others)"},
           {replaced(t, "FLOAT32_IEEE", "SLONG"), "cal.a2l:10: --a2l: got FNC_VALUES of 'SLONG'"},
           {replaced(t, "BYTE_ORDER MSB_LAST", "BYTE_ORDER LITTLE"), "cal.a2l:7: --a2l: got BYTE_ORDER 'LITTLE'"},
           {replaced(t, "\"gain\"", "\"gain"), "cal.a2l:20: --a2l: got a string \" never closed on its line"},
           {t + "/* open\n", "cal.a2l:26: --a2l: got a comment /* never closed"},
           {"", "cal.a2l:1: --a2l: got no CHARACTERISTIC"},
           // A keyword quoted, or a block keyword after the first word, which would hide a block.
           {replaced(t, "BYTE_ORDER MSB_LAST", "BYTE_ORDER \"MSB_LAST\""),
            "cal.a2l:7: --a2l: got BYTE_ORDER 'MSB_LAST'"},
           {replaced(t, "ASAP2_VERSION 1 71", "ASAP2_VERSION 1 71 /include \"x.a2l\""),
            "cal.a2l:3: --a2l: got /include after 'ASAP2_VERSION' on one line"},
           {replaced(t, "    /begin COMPU_METHOD CM_Nm",
                     "    X /begin CHARACTERISTIC Y \"y\"\n    /begin COMPU_METHOD CM_Nm"),
            "cal.a2l:12: --a2l: got /begin after 'X' on one line"},
       }) {
    const std::string message = error_of([&] { fill_a2l("cal.a2l", c.text, "ecu.elf", image); });
    EXPECT_EQ(message.rfind(c.message, 0), 0u) << c.message << "\n" << message;
  }
}

TEST(A2l, AddressesBeyondAsap2AndSmallSymbolsAreRefused) {
  const std::string high = ElfBuilder(true, false).build({{"CAL", 0x100000000ull, 792}});
  EXPECT_NE(error_of([&] { fill_a2l("cal.a2l", a2l_text(), "ecu.elf", high); })
                .find("--elf: got CAL at 0x100000000 in 'ecu.elf' (CAL.kx at offset 8); expected addresses that "
                      "ASAP2's 32 bits hold"),
            std::string::npos);
  const std::string edge = ElfBuilder(false, false).build({{"CAL", 0xFFFFFFF0u, 792}});
  EXPECT_NE(error_of([&] { fill_a2l("cal.a2l", a2l_text(), "ecu.elf", edge); }).find("ASAP2's 32 bits"),
            std::string::npos);
  const std::string small = ElfBuilder(false, false).build({{"CAL", 0x1000, 12}});
  EXPECT_NE(error_of([&] {
              fill_a2l("cal.a2l", a2l_text(), "ecu.elf", small);
            }).find("--elf: got CAL of 12 bytes in 'ecu.elf'; expected at least 16 bytes for CAL.kx"),
            std::string::npos);
  const std::string none = ElfBuilder(false, false).build({{"OTHER", 0x1000, 792}});
  EXPECT_NE(error_of([&] { fill_a2l("cal.a2l", a2l_text(), "ecu.elf", none); }).find("without the symbol CAL"),
            std::string::npos);
}

}  // namespace
