// libFuzzer harness: the bytes are an ECU image, read as `mpctune a2l --elf` reads it
// (cli/elf.hpp). Invalid input must end in mpctune::Error; any other exception, a sanitizer
// report, a timeout or a symbol outside the image is a finding (docs/fuzzing.md).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "elf.hpp"
#include "mpctune/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string image(reinterpret_cast<const char*>(data), size);
  try {
    const auto symbols = mpctune::cli::find_elf_symbols("fuzz.elf", image, {"HDCT_SYNC_CALIBRATION", "main", "x"});
    if (symbols.found.size() > 3) {
      std::fprintf(stderr, "mpctune fuzz finding: a symbol that was not asked for\n");
      std::abort();
    }
  } catch (const mpctune::Error&) {
  }
  return 0;
}
