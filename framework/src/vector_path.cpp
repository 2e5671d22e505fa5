#include "e2coop/vector_path.hpp"

#include <atomic>
#include <cstdlib>
#include <stdexcept>

namespace e2coop {
namespace {

bool cpuHasAvx2() {
#if defined(__x86_64__) && defined(__GNUC__)
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

/// The path E2COOP_VECTOR_PATH asks for, or the widest available one.
VectorPath initialPath() {
  const char* asked = std::getenv("E2COOP_VECTOR_PATH");
  if (asked == nullptr || *asked == '\0') return cpuHasAvx2() ? VectorPath::Avx2 : VectorPath::Baseline;
  const std::string name(asked);
  for (VectorPath path : {VectorPath::Baseline, VectorPath::Avx2}) {
    if (name != vectorPathName(path)) continue;
    if (!vectorPathAvailable(path))
      throw std::invalid_argument("E2COOP_VECTOR_PATH: '" + name +
                                  "' is not available on this CPU (expected baseline)");
    return path;
  }
  throw std::invalid_argument("E2COOP_VECTOR_PATH: unknown path '" + name +
                              "' (expected baseline or avx2)");
}

std::atomic<int>& current() {
  static std::atomic<int> path{int(initialPath())};
  return path;
}

}  // namespace

VectorPath vectorPath() { return VectorPath(current().load(std::memory_order_relaxed)); }

void setVectorPath(VectorPath path) {
  if (!vectorPathAvailable(path))
    throw std::invalid_argument(std::string("setVectorPath: '") + vectorPathName(path) +
                                "' is not available on this CPU");
  current().store(int(path), std::memory_order_relaxed);
}

const char* vectorPathName(VectorPath path) {
  return path == VectorPath::Avx2 ? "avx2" : "baseline";
}

bool vectorPathAvailable(VectorPath path) {
  return path == VectorPath::Baseline || (path == VectorPath::Avx2 && cpuHasAvx2());
}

std::vector<VectorPath> availableVectorPaths() {
  std::vector<VectorPath> paths{VectorPath::Baseline};
  if (cpuHasAvx2()) paths.push_back(VectorPath::Avx2);
  return paths;
}

}  // namespace e2coop
