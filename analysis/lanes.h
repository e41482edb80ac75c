#pragma once
// Four floats as one value (GCC/Clang vector extension: SSE on x86-64, NEON on ARM, plain
// scalar code elsewhere), for the few loops the compiler does not vectorise by itself.
// Loads and stores go through memcpy: no alignment is assumed.
#include <cstring>

namespace jali::analysis {

using Lanes = float __attribute__((vector_size(16)));
using LaneMask = int __attribute__((vector_size(16)));  // comparison results: 0 or -1 per lane
inline constexpr int kLanes = 4;

inline Lanes load_lanes(const float* p) noexcept {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

inline void store_lanes(float* p, Lanes v) noexcept { std::memcpy(p, &v, sizeof v); }

// Lanes of two vectors picked by index (0-3: a, 4-7: b).
#if defined(__clang__)
#define JALI_SHUFFLE_LANES(a, b, i0, i1, i2, i3) __builtin_shufflevector(a, b, i0, i1, i2, i3)
#else
#define JALI_SHUFFLE_LANES(a, b, i0, i1, i2, i3) __builtin_shuffle(a, b, ::jali::analysis::LaneMask{i0, i1, i2, i3})
#endif

// For the hot dot-product loops: an AVX2 copy picked at load time where the CPU has it
// (x86-64 with GCC), the baseline code otherwise. Without FMA, so both copies compute the
// same lanes in the same order and give bit-identical results.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__SANITIZE_THREAD__)
#define JALI_WIDE_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define JALI_WIDE_VECTOR_CLONES
#endif

}  // namespace jali::analysis
