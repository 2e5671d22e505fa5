// libFuzzer target: `--set` arguments (split, applied to a built-in scenario and to a real E2Coop
// planner), under the contract of fuzz_targets.hpp (input format there). Built with
// -DE2COOP_FUZZ=ON and clang: scripts/fuzz.sh.
#include <cstdio>
#include <cstdlib>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string violation = e2coop::fuzz::checkContract([&] {
    e2coop::fuzz::loadSetInput(std::string_view(reinterpret_cast<const char*>(data), size));
  });
  if (!violation.empty()) {
    std::fprintf(stderr, "fuzz_set: contract violated: %s\n", violation.c_str());
    std::abort();
  }
  return 0;
}
