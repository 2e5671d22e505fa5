#include "e2coop/vector_math.hpp"

#include <cstdint>
#include <cstring>

#include "e2coop/vector_path.hpp"

namespace e2coop {
namespace {

/// e^x of one lane, branch-free so that a loop over lanes vectorises. x = k ln 2 + r with
/// k the nearest integer to x / ln 2 (found by the 1.5 * 2^52 shift, which leaves k in the low bits)
/// and r split into hi - lo (ln 2 in two parts, hi exact in k * ln2_hi); e^r = 1 + r + r c / (2 - c)
/// with c = r - r^2 P(r^2); then 2^k scales it through the exponent bits.
inline __attribute__((always_inline)) double expLane(double v) {
  constexpr double kInvLn2 = 1.44269504088896338700e+00;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kShift = 6755399441055744.0;  // 1.5 * 2^52
  constexpr double kP1 = 1.66666666666666019037e-01, kP2 = -2.77777777770155933842e-03,
                   kP3 = 6.61375632143793436117e-05, kP4 = -1.65339022054652515390e-06,
                   kP5 = 4.13813679705723846039e-08;
  constexpr double kLowest = -708.39, kHighest = 709.0;  // 2^k stays a normal number
  std::uint64_t shift_bits;
  std::memcpy(&shift_bits, &kShift, sizeof shift_bits);
  // Clamped into range for the arithmetic; the result is replaced below outside it.
  const double a = v < kLowest ? kLowest : v > kHighest ? kHighest : v;
  const double shifted = a * kInvLn2 + kShift;
  const double k = shifted - kShift;
  const double hi = a - k * kLn2Hi;
  const double lo = k * kLn2Lo;
  const double r = hi - lo;
  const double t = r * r;
  const double c = r - t * (kP1 + t * (kP2 + t * (kP3 + t * (kP4 + t * kP5))));
  const double y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
  // 2^k: k sits in the low bits of `shifted` (as an offset from the shift's own bits).
  std::uint64_t shifted_bits;
  std::memcpy(&shifted_bits, &shifted, sizeof shifted_bits);
  const std::uint64_t scale_bits = (shifted_bits - shift_bits + 1023u) << 52;
  double scale;
  std::memcpy(&scale, &scale_bits, sizeof scale);
  const double e = y * scale;
  return v < kLowest ? 0.0 : v > kHighest ? __builtin_inf() : v != v ? v : e;
}

inline __attribute__((always_inline)) void expLanes(int n, const double* x, double* out) {
  for (int i = 0; i < n; ++i) out[i] = expLane(x[i]);
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) void expAvx2(int n, const double* x, double* out) {
  expLanes(n, x, out);
}
#endif

}  // namespace

double expOne(double x) { return expLane(x); }

void expBatch(int n, const double* x, double* out) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (vectorPath() == VectorPath::Avx2) {
    expAvx2(n, x, out);
    return;
  }
#endif
  expLanes(n, x, out);
}

}  // namespace e2coop
