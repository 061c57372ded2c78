// The instruction sets of the wide inner loops (the depth renderer's, perception's), chosen at run
// time. Every set does the same IEEE operations as the baseline (no FMA), so results are the same
// to the bit whichever the CPU has; the libraries' tests switch between them to check that.
#pragma once

#include <cstdint>

namespace swarmcare {

enum class SimdKernels : std::uint8_t {
  kBaseline,  // SSE2 / scalar: any x86-64, any other CPU
  kAvx2,
  kAvx512,  // F, DQ, VL and BW
};

// The widest set this CPU has that is no wider than `requested` (the baseline on every CPU but an
// x86-64, and with compilers other than GCC and Clang, whose per-function target attributes the
// wide loops are built with).
inline SimdKernels AvailableKernels(SimdKernels requested) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  const bool has_avx2 = __builtin_cpu_supports("avx2");
  const bool has_avx512 = has_avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                          __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
  if (requested == SimdKernels::kAvx512 && has_avx512) return SimdKernels::kAvx512;
  if (requested != SimdKernels::kBaseline && has_avx2) return SimdKernels::kAvx2;
#else
  (void)requested;
#endif
  return SimdKernels::kBaseline;
}

}  // namespace swarmcare
