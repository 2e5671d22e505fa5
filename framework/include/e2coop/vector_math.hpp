#pragma once
// Batched elementary functions for the planners' vector kernels, run on the vector path in use
// (vector_path.hpp). Each is plain IEEE arithmetic (no libm call, no FMA contraction), so every
// path gives the same results to the bit; they are not libm's to the bit (within the error stated).

namespace e2coop {

/// out[i] = e^x[i] for i < n. Cody-Waite reduction by ln 2 and a rational approximation on
/// |r| <= ln 2 / 2 (the classic fdlibm scheme): within 1 ulp of e^x for x in [-708.39, 709] (where
/// e^x is a normal number; tests/test_vector_math.cpp); 0 below (e^x < 2.3e-308 there), +inf above,
/// NaN for NaN. out may be x.
void expBatch(int n, const double* x, double* out);
/// expBatch of one value, the same bits, without the vector path's dispatch (for a caller with
/// one value at a time).
double expOne(double x);

}  // namespace e2coop
