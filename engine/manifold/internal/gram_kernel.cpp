#include "engine/manifold/internal/gram_kernel.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cstring>

namespace mv::internal {

namespace {

// Depth chunk: a 4-row strip of A (8 KB) stays in L1 while the B strips stream from L2.
constexpr Eigen::Index kDepthChunk = 512;

// Each kernel accumulates an R×C block of dot products over one depth chunk [k0, k1) and
// adds the sums to g. The reduction order is fixed, so results are reproducible.

/// Pairwise sum of the 16 lanes (GCC 12's _mm512_reduce_add_ps trips -Wuninitialized).
[[gnu::target("avx512f")]] float hsum512(__m512 v) {
  alignas(64) float lane[16];
  _mm512_store_ps(lane, v);
  for (int width = 8; width > 0; width /= 2) {
    for (int i = 0; i < width; ++i) lane[i] += lane[i + width];
  }
  return lane[0];
}

[[gnu::target("avx512f")]] void block_avx512(const float* a, const float* b, Eigen::Index stride,
                                              Eigen::Index k0, Eigen::Index k1, float* g,
                                              Eigen::Index ldg) {
  constexpr int R = 4, C = 4;
  __m512 acc[R][C];
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) acc[r][c] = _mm512_setzero_ps();
  for (Eigen::Index k = k0; k < k1; k += 16) {
    __m512 av[R];
    for (int r = 0; r < R; ++r) av[r] = _mm512_loadu_ps(a + r * stride + k);
    for (int c = 0; c < C; ++c) {
      const __m512 bv = _mm512_loadu_ps(b + c * stride + k);
      for (int r = 0; r < R; ++r) acc[r][c] = _mm512_fmadd_ps(av[r], bv, acc[r][c]);
    }
  }
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) g[r * ldg + c] += hsum512(acc[r][c]);
}

[[gnu::target("avx2,fma")]] float hsum256(__m256 v) {
  const __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  const __m128 t = _mm_add_ps(s, _mm_movehl_ps(s, s));
  return _mm_cvtss_f32(_mm_add_ss(t, _mm_shuffle_ps(t, t, 1)));
}

[[gnu::target("avx2,fma")]] void block_avx2(const float* a, const float* b, Eigen::Index stride,
                                             Eigen::Index k0, Eigen::Index k1, float* g,
                                             Eigen::Index ldg) {
  constexpr int R = 4, C = 3;
  __m256 acc[R][C];
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) acc[r][c] = _mm256_setzero_ps();
  for (Eigen::Index k = k0; k < k1; k += 8) {
    __m256 bv[C];
    for (int c = 0; c < C; ++c) bv[c] = _mm256_loadu_ps(b + c * stride + k);
    for (int r = 0; r < R; ++r) {
      const __m256 av = _mm256_loadu_ps(a + r * stride + k);
      for (int c = 0; c < C; ++c) acc[r][c] = _mm256_fmadd_ps(av, bv[c], acc[r][c]);
    }
  }
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) g[r * ldg + c] += hsum256(acc[r][c]);
}

float hsum128(__m128 v) {
  const __m128 t = _mm_add_ps(v, _mm_movehl_ps(v, v));
  return _mm_cvtss_f32(_mm_add_ss(t, _mm_shuffle_ps(t, t, 1)));
}

void block_sse2(const float* a, const float* b, Eigen::Index stride, Eigen::Index k0,
                Eigen::Index k1, float* g, Eigen::Index ldg) {
  constexpr int R = 4, C = 3;
  __m128 acc[R][C];
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) acc[r][c] = _mm_setzero_ps();
  for (Eigen::Index k = k0; k < k1; k += 4) {
    __m128 bv[C];
    for (int c = 0; c < C; ++c) bv[c] = _mm_loadu_ps(b + c * stride + k);
    for (int r = 0; r < R; ++r) {
      const __m128 av = _mm_loadu_ps(a + r * stride + k);
      for (int c = 0; c < C; ++c) acc[r][c] = _mm_add_ps(acc[r][c], _mm_mul_ps(av, bv[c]));
    }
  }
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) g[r * ldg + c] += hsum128(acc[r][c]);
}

enum class Kernel { avx512, avx2, sse2 };

Kernel pick_kernel() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return Kernel::avx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return Kernel::avx2;
  return Kernel::sse2;
}

template <int R, int C, class Block>
void tile(const float* a, Eigen::Index rows_a, const float* b, Eigen::Index rows_b,
          Eigen::Index depth, Eigen::Index stride, float* g, Eigen::Index ldg, Block block) {
  const Eigen::Index ra = (rows_a + R - 1) / R * R;
  const Eigen::Index rb = (rows_b + C - 1) / C * C;
  for (Eigen::Index i = 0; i < ra; ++i) std::memset(g + i * ldg, 0, sizeof(float) * rb);
  for (Eigen::Index k0 = 0; k0 < depth; k0 += kDepthChunk) {
    const Eigen::Index k1 = std::min(depth, k0 + kDepthChunk);
    for (Eigen::Index i = 0; i < ra; i += R) {
      for (Eigen::Index j = 0; j < rb; j += C) {
        block(a + i * stride, b + j * stride, stride, k0, k1, g + i * ldg + j, ldg);
      }
    }
  }
}

}  // namespace

const char* gram_kernel_name() {
  switch (pick_kernel()) {
    case Kernel::avx512: return "avx512";
    case Kernel::avx2: return "avx2";
    case Kernel::sse2: return "sse2";
  }
  return "sse2";
}

void gram_tile(const float* a, Eigen::Index rows_a, const float* b, Eigen::Index rows_b,
               Eigen::Index depth, Eigen::Index stride, float* g, Eigen::Index ldg) {
  // Depth rounded up to the vector width: the padding is zero.
  const Eigen::Index padded = (depth + 15) / 16 * 16;
  switch (pick_kernel()) {
    case Kernel::avx512: return tile<4, 4>(a, rows_a, b, rows_b, padded, stride, g, ldg, block_avx512);
    case Kernel::avx2: return tile<4, 3>(a, rows_a, b, rows_b, padded, stride, g, ldg, block_avx2);
    case Kernel::sse2: return tile<4, 3>(a, rows_a, b, rows_b, padded, stride, g, ldg, block_sse2);
  }
}

}  // namespace mv::internal
