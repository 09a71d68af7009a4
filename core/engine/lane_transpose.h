// Moving ball motion into the bonded lanes and pair forces out of them, eight lanes at a
// time as 8 x 8 transposes of whole vectors instead of one double per load and store:
// the copies, not the laws, were half the bonded kernel's time. Pure data movement,
// so the numbers are those of the element-by-element copy (test: LaneTranspose.*).
// GCC vector extensions: AVX-512 turns each shuffle into one instruction, other
// targets get the same result from whatever they have.
#pragma once

#include <cstddef>
#include <cstring>

namespace rockcut {

using Row8 = double __attribute__((vector_size(64)));
using Index8 = long long __attribute__((vector_size(64)));

// r[k][c] -> r[c][k]
[[gnu::always_inline]] inline void transpose8(Row8 (&r)[8]) {
  constexpr Index8 lo = {0, 8, 2, 10, 4, 12, 6, 14}, hi = {1, 9, 3, 11, 5, 13, 7, 15};
  constexpr Index8 pairs_lo = {0, 1, 8, 9, 4, 5, 12, 13}, pairs_hi = {2, 3, 10, 11, 6, 7, 14, 15};
  constexpr Index8 half_lo = {0, 1, 2, 3, 8, 9, 10, 11}, half_hi = {4, 5, 6, 7, 12, 13, 14, 15};
  Row8 t[8], u[8];
  for (int k = 0; k < 4; ++k) {
    t[2 * k] = __builtin_shuffle(r[2 * k], r[2 * k + 1], lo);
    t[2 * k + 1] = __builtin_shuffle(r[2 * k], r[2 * k + 1], hi);
  }
  for (int h = 0; h < 2; ++h) {
    const int b = 4 * h;
    u[b + 0] = __builtin_shuffle(t[b + 0], t[b + 2], pairs_lo);
    u[b + 1] = __builtin_shuffle(t[b + 1], t[b + 3], pairs_lo);
    u[b + 2] = __builtin_shuffle(t[b + 0], t[b + 2], pairs_hi);
    u[b + 3] = __builtin_shuffle(t[b + 1], t[b + 3], pairs_hi);
  }
  for (int c = 0; c < 4; ++c) {
    r[c] = __builtin_shuffle(u[c], u[c + 4], half_lo);
    r[c + 4] = __builtin_shuffle(u[c], u[c + 4], half_hi);
  }
}

// Eight runs of 8 doubles (at from[0..7]) into eight runs (at to[0..7]), transposed:
// to[c][k] = from[k][c]. Records to lanes (a ball's motion at from[k], lane columns at
// to[c]) and lanes to records (the other way round) are the same move.
[[gnu::always_inline]] inline void transpose8x8(const double* const (&from)[8],
                                                double* const (&to)[8]) {
  // memcpy, not a vector return: that would change the ABI where AVX-512 is off.
  Row8 r[8];
  for (int k = 0; k < 8; ++k) std::memcpy(&r[k], from[k], sizeof(Row8));
  transpose8(r);
  for (int c = 0; c < 8; ++c) std::memcpy(to[c], &r[c], sizeof(Row8));
}

}  // namespace rockcut
