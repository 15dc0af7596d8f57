// libFuzzer harness: the bytes are an A2L file, read as `mpctune a2l --a2l` reads it
// (cli/a2l.hpp), against the image in $MPCTUNE_FUZZ_ELF (a program linked with a calibration
// source, see fuzz/CMakeLists.txt), or none. Invalid input must end in mpctune::Error; any other
// exception, a sanitizer report, a timeout, or a filled file that is not the input with its
// addresses and byte order changed is a finding (docs/fuzzing.md).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "a2l.hpp"
#include "mpctune/core/error.hpp"

namespace {

std::string image() {
  const char* path = std::getenv("MPCTUNE_FUZZ_ELF");
  if (!path) return std::string();
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string elf = image();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mpctune::cli::FilledA2l filled = mpctune::cli::fill_a2l("fuzz.a2l", text, "fuzz.elf", elf);
    // Only the addresses (0x and 8 hex digits) and the byte order may change, so at most the
    // lengths of what they replaced, and one newline at the end.
    if (filled.filled <= 0 || filled.text.size() > text.size() + 10 * static_cast<std::size_t>(filled.filled) + 2) {
      std::fprintf(stderr, "mpctune fuzz finding: the filled A2L is not the input with its addresses\n");
      std::abort();
    }
  } catch (const mpctune::Error&) {
  }
  return 0;
}
