#pragma once
// Which vector unit the batched kernels run on (EnvironmentField::valuesAndDepths, the energy
// model's thrust-solve lanes, expBatch in vector_math.hpp, and the E2Coop fitness built on them). The library is built for baseline x86-64 (SSE2) and carries a second
// copy of each batched kernel compiled for AVX2; the widest path the CPU has is picked when the
// library is first used. Every path does the same IEEE operations in the same order (no FMA
// contraction, no reassociation), so all of them give the same results to the bit and the same
// flights (tests/test_field.cpp, VectorPath*).
//
// E2COOP_VECTOR_PATH=baseline|avx2 in the environment chooses the path instead (an unknown name,
// or a path this CPU does not have, is refused with a one-line error when the library is first
// used).
#include <string>
#include <vector>

namespace e2coop {

enum class VectorPath { Baseline, Avx2 };

/// The path in use.
VectorPath vectorPath();
/// Chooses the path (tests and benchmarks); throws std::invalid_argument when this CPU does not
/// have it.
void setVectorPath(VectorPath path);
/// "baseline" or "avx2".
const char* vectorPathName(VectorPath path);
/// Whether this build and CPU can run the path.
bool vectorPathAvailable(VectorPath path);
/// The paths this build and CPU can run, narrowest first.
std::vector<VectorPath> availableVectorPaths();

}  // namespace e2coop
