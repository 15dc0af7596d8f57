#include "mpctune/codegen/identifier.hpp"

#include <algorithm>
#include <string>

namespace mpctune {

bool is_c_identifier(const std::string& s) {
  static const char* const kKeywords[] = {
      // C (C89 to C11)
      "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else", "enum", "extern",
      "float", "for", "goto", "if", "inline", "int", "long", "register", "restrict", "return", "short", "signed",
      "sizeof", "static", "struct", "switch", "typedef", "union", "unsigned", "void", "volatile", "while",
      // C++ (to C++20), with the alternative tokens
      "alignas", "alignof", "and", "and_eq", "asm", "bitand", "bitor", "bool", "catch", "char8_t", "char16_t",
      "char32_t", "class", "co_await", "co_return", "co_yield", "compl", "concept", "const_cast", "consteval",
      "constexpr", "constinit", "decltype", "delete", "dynamic_cast", "explicit", "export", "false", "friend",
      "mutable", "namespace", "new", "noexcept", "not", "not_eq", "nullptr", "operator", "or", "or_eq", "private",
      "protected", "public", "reinterpret_cast", "requires", "static_assert", "static_cast", "template", "this",
      "thread_local", "throw", "true", "try", "typeid", "typename", "using", "virtual", "wchar_t", "xor", "xor_eq"};
  auto letter = [](char ch) { return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z'); };
  if (s.empty() || !letter(s[0]) || s.find("__") != std::string::npos) return false;
  for (const char* k : kKeywords) {
    if (s == k) return false;
  }
  return std::all_of(s.begin(), s.end(), [&](char ch) { return letter(ch) || ch == '_' || (ch >= '0' && ch <= '9'); });
}

std::string prefix_expected(const std::string& prefix) {
  return "a C identifier of at most " + std::to_string(kMaxPrefixLength) +
         " characters (letters, digits and _, starting with a letter, not ending with _, no __), outside the "
         "runtime's MPCTUNE_ and mpctune_ names, so that " +
         prefix + "_OBSERVER_GAIN and the other symbols stay within " + std::to_string(kMaxIdentifierLength) +
         " and clash with nothing";
}

bool is_symbol_prefix(const std::string& prefix) {
  const std::string upper = upper_case(prefix);
  const bool runtimes = upper == "MPCTUNE" || upper.rfind("MPCTUNE_", 0) == 0;
  return is_c_identifier(prefix) && prefix.size() <= kMaxPrefixLength && prefix.back() != '_' && !runtimes;
}

bool is_special_section(const std::string& s) {
  // The sections that the tool chain, the loader or the C library give a meaning: code, start-up
  // code and constructor tables (.init_array runs each word as a function), zero-filled,
  // uninitialised and thread-local storage, the interrupt vectors, the symbol and relocation
  // tables, debug information. A name is special when it is one of these or one of these followed
  // by "." and more (.bss.x, .text.f). .data and .rodata are not: they hold initialised data, and
  // the start-up code copies .data to RAM.
  static const char* const kSpecial[] = {".init",       ".init_array",    ".fini",
                                         ".fini_array", ".preinit_array", ".ctors",
                                         ".dtors",      ".text",          ".bss",
                                         ".sbss",       ".tbss",          ".tdata",
                                         ".got",        ".plt",           ".dynamic",
                                         ".dynsym",     ".dynstr",        ".interp",
                                         ".symtab",     ".strtab",        ".shstrtab",
                                         ".rel",        ".rela",          ".hash",
                                         ".note",       ".comment",       ".stack",
                                         ".heap",       ".isr_vector",    ".vectors",
                                         ".ARM",        ".noinit",        ".gcc_except_table",
                                         ".stab",       ".stabstr"};
  for (const char* k : kSpecial) {
    const std::string name = k;
    if (s == name || (s.size() > name.size() && s.compare(0, name.size(), name) == 0 && s[name.size()] == '.')) {
      return true;
    }
  }
  // Families named by a prefix alone: debug information (.debug_info, .zdebug_line), the GNU
  // tools' own (.gnu.version, .gnu_debuglink), unwinding tables (.eh_frame_hdr).
  for (const char* prefix : {".debug", ".zdebug", ".gnu", ".eh_frame"}) {
    if (s.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

bool is_linker_section(const std::string& s) {
  auto letter = [](char ch) { return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z'); };
  auto digit = [](char ch) { return ch >= '0' && ch <= '9'; };
  return !s.empty() && !digit(s[0]) && std::any_of(s.begin(), s.end(), letter) &&
         std::all_of(s.begin(), s.end(), [&](char ch) { return letter(ch) || digit(ch) || ch == '_' || ch == '.'; }) &&
         !is_special_section(s);
}

std::string upper_case(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  }
  return out;
}

}  // namespace mpctune
