// libFuzzer target: the planner-configuration loader, under the contract of fuzz_targets.hpp
// (input format there). Built with -DE2COOP_FUZZ=ON and clang; run by scripts/fuzz.sh.
#include <cstdio>
#include <cstdlib>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string violation = e2coop::fuzz::checkContract([&] {
    e2coop::fuzz::loadPlannerConfigInput(std::string_view(reinterpret_cast<const char*>(data), size));
  });
  if (!violation.empty()) {
    std::fprintf(stderr, "fuzz_planner_config: contract violated: %s\n", violation.c_str());
    std::abort();
  }
  return 0;
}
