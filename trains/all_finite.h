#pragma once
// Whether every value of p[0, n) is finite: Eigen's allFinite() in fewer instructions (it tests
// z - z == z - z one element at a time). The fleet checks every follower's state at every
// sampling instant (trains::Agent::observe: a non-finite state ends the run), 300 000 times in
// the paper case.
//
// x * 0 is ±0 for a finite x and NaN for an infinite or NaN one, and a sum of zeros is a zero,
// of anything with a NaN a NaN. Four sums in two SSE2 registers (the GCC / Clang vector
// extension; the compiler did not pack the scalar loop). IEEE arithmetic is required:
// -ffast-math, -ffinite-math-only or -fno-signed-zeros would let the compiler fold x * 0 to 0 (the
// build sets none; the check below catches the first two).
#include <cstddef>
#include <cstring>

namespace railcosim::trains {

#if defined(__FAST_MATH__) || defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#error "trains::all_finite needs IEEE semantics for x * 0 (no -ffast-math / -ffinite-math-only)"
#endif

inline bool all_finite(const double* p, std::size_t n) {
  typedef double Pair __attribute__((vector_size(16)));
  const Pair zero = {0.0, 0.0};
  Pair a = zero, b = zero, x, y;
  std::size_t i = 0;
  for (; i + 3 < n; i += 4) {
    std::memcpy(&x, p + i, sizeof x);
    std::memcpy(&y, p + i + 2, sizeof y);
    a += x * zero;
    b += y * zero;
  }
  if (i + 1 < n) {
    std::memcpy(&x, p + i, sizeof x);
    a += x * zero;
    i += 2;
  }
  a += b;
  double s = a[0] + a[1];
  if (i < n) s += p[i] * 0.0;
  return s == 0.0;
}

}  // namespace railcosim::trains
