#pragma once
// Branch-free selection for loops the compiler vectorises. GCC 12 vectorises `c ? a : b` when c
// compares values of the iteration, but not when c is the same for every iteration (a setting of
// the study): pick() selects through a bit mask instead, which vectorises either way and returns
// exactly a or b (the bits of one of them).
#include <bit>
#include <cstdint>

namespace h2vtol {

inline double pick(bool c, double a, double b) {
  const std::uint64_t m = std::uint64_t{0} - static_cast<std::uint64_t>(c);
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & m) |
                               (std::bit_cast<std::uint64_t>(b) & ~m));
}

// std::min / std::max as the scalar models call them: min(a, b) is a unless b < a, max(a, b)
// is a unless a < b (so NaN and signed zeros come out as they would there).
inline double min_of(double a, double b) { return b < a ? b : a; }
inline double max_of(double a, double b) { return a < b ? b : a; }

}  // namespace h2vtol
