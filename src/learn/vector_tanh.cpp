#include "learn/vector_tanh.hpp"

#include <cmath>
#include <cstddef>

#if defined(__x86_64__)
#include <immintrin.h>

// glibc's libmvec (GLIBC_2.35), under the x86-64 vector function ABI's names. Each is
// declared with the instruction set it needs, so that its vector arguments are passed in
// that set's registers.
extern "C" {
__m128 _ZGVbN4v_tanhf(__m128);
__attribute__((target("avx2"))) __m256 _ZGVdN8v_tanhf(__m256);
__attribute__((target("avx512f"))) __m512 _ZGVeN16v_tanhf(__m512);
}
#endif

namespace ffr {
namespace {

/// The elements the vector loop left, one by one.
void scalar_tanh(const float* x, float* y, std::size_t from, std::size_t n) {
  for (std::size_t k = from; k < n; ++k) y[k] = std::tanh(x[k]);
}

#if defined(__x86_64__)
__attribute__((target("avx512f"))) void tanh_avx512(const float* x, float* y, std::size_t n) {
  std::size_t k = 0;
  for (; k + 16 <= n; k += 16) _mm512_storeu_ps(y + k, _ZGVeN16v_tanhf(_mm512_loadu_ps(x + k)));
  scalar_tanh(x, y, k, n);
}

__attribute__((target("avx2"))) void tanh_avx2(const float* x, float* y, std::size_t n) {
  std::size_t k = 0;
  for (; k + 8 <= n; k += 8) _mm256_storeu_ps(y + k, _ZGVdN8v_tanhf(_mm256_loadu_ps(x + k)));
  scalar_tanh(x, y, k, n);
}

void tanh_sse2(const float* x, float* y, std::size_t n) {
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) _mm_storeu_ps(y + k, _ZGVbN4v_tanhf(_mm_loadu_ps(x + k)));
  scalar_tanh(x, y, k, n);
}

using TanhKernel = void (*)(const float*, float*, std::size_t);

TanhKernel widest_kernel() {
  if (__builtin_cpu_supports("avx512f")) return tanh_avx512;
  if (__builtin_cpu_supports("avx2")) return tanh_avx2;
  return tanh_sse2;
}
#endif

}  // namespace

void vector_tanh(std::span<const float> x, std::span<float> y) {
#if defined(__x86_64__)
  static const TanhKernel kernel = widest_kernel();
  kernel(x.data(), y.data(), x.size());
#else
  scalar_tanh(x.data(), y.data(), 0, x.size());
#endif
}

}  // namespace ffr
