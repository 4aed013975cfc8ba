#include "engine/manifold/internal/gram_kernel.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cstring>

#include "engine/manifold/internal/vector_unit.hpp"

namespace mv::internal {

namespace {

// Depth chunk: a strip of 4–6 rows of A (8–12 KB) stays in L1 while the B strips stream from L2.
constexpr Eigen::Index kDepthChunk = 512;

// Each kernel accumulates an R×C block of dot products over one depth chunk [k0, k1) and
// adds the sums to g. The reduction order is fixed, so results are reproducible.

/// Adds the 128-bit lanes (0, 2) of x and y to their lanes (1, 3): [x0+x1, x2+x3, y0+y1, y2+y3].
[[gnu::target("avx512f")]] __m512 fold_lanes(__m512 x, __m512 y) {
  constexpr __mmask16 kAll = 0xFFFF;
  return _mm512_add_ps(_mm512_mask_shuffle_f32x4(x, kAll, x, y, 0x88), _mm512_mask_shuffle_f32x4(x, kAll, x, y, 0xDD));
}

/// Lane sums of the 16 accumulators acc[r][c] (r, c < 4), added to g[r·ldg + c] for r < rows.
/// A shuffle tree (15 vector adds) instead of 16 separate horizontal sums: per depth chunk, those cost
/// a third as many instructions as the FMAs themselves. The shuffles are the masked forms
/// with a full mask and a defined source: GCC 12's unmasked ones read an uninitialised
/// vector and trip -Wuninitialized.
[[gnu::target("avx512f")]] void add_lane_sums(const __m512 (&acc)[4][4], float* g, Eigen::Index ldg, int rows) {
  constexpr __mmask16 kAll = 0xFFFF;
  // Level 1, 16 → 8: within each 128-bit lane, positions 0 and 2 hold partial sums of the
  // first vector, 1 and 3 of the second.
  __m512 pair[8];
  for (int p = 0; p < 8; ++p) {
    const __m512 x = acc[(2 * p) / 4][(2 * p) % 4];
    const __m512 y = acc[(2 * p + 1) / 4][(2 * p + 1) % 4];
    pair[p] = _mm512_add_ps(_mm512_mask_unpacklo_ps(x, kAll, x, y), _mm512_mask_unpackhi_ps(x, kAll, x, y));
  }
  // Level 2, 8 → 4: each 128-bit lane holds one partial sum of four consecutive vectors.
  __m512 quad[4];
  for (int q = 0; q < 4; ++q) {
    const __m512d x = _mm512_castps_pd(pair[2 * q]);
    const __m512d y = _mm512_castps_pd(pair[2 * q + 1]);
    quad[q] = _mm512_add_ps(_mm512_castpd_ps(_mm512_mask_unpacklo_pd(x, 0xFF, x, y)),
                            _mm512_castpd_ps(_mm512_mask_unpackhi_pd(x, 0xFF, x, y)));
  }
  // Levels 3 and 4 fold the four 128-bit lanes.
  const __m512 sums = fold_lanes(fold_lanes(quad[0], quad[1]), fold_lanes(quad[2], quad[3]));
  // 128-bit lane r now holds row r's four column sums.
  alignas(64) float lane[16];
  _mm512_store_ps(lane, sums);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < 4; ++c) g[r * ldg + c] += lane[4 * r + c];
  }
}

/// Six rows of A against four of B: 24 accumulators, 10 loads per 24 FMAs (a 4 × 4 block
/// needs 8 per 16), which the L2-streamed B rows favour.
[[gnu::target("avx512f")]] void block_avx512(const float* a, const float* b, Eigen::Index stride, Eigen::Index k0,
                                             Eigen::Index k1, float* g, Eigen::Index ldg) {
  constexpr int R = 6, C = 4;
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
  // Rows 0–3, then rows 4–5 with two zero rows, through the 16-way tree.
  const __m512 zero = _mm512_setzero_ps();
  const __m512 first[4][4] = {{acc[0][0], acc[0][1], acc[0][2], acc[0][3]},
                              {acc[1][0], acc[1][1], acc[1][2], acc[1][3]},
                              {acc[2][0], acc[2][1], acc[2][2], acc[2][3]},
                              {acc[3][0], acc[3][1], acc[3][2], acc[3][3]}};
  const __m512 rest[4][4] = {{acc[4][0], acc[4][1], acc[4][2], acc[4][3]},
                             {acc[5][0], acc[5][1], acc[5][2], acc[5][3]},
                             {zero, zero, zero, zero},
                             {zero, zero, zero, zero}};
  add_lane_sums(first, g, ldg, 4);
  add_lane_sums(rest, g + 4 * ldg, ldg, 2);
}

[[gnu::target("avx2,fma")]] float hsum256(__m256 v) {
  const __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  const __m128 t = _mm_add_ps(s, _mm_movehl_ps(s, s));
  return _mm_cvtss_f32(_mm_add_ss(t, _mm_shuffle_ps(t, t, 1)));
}

[[gnu::target("avx2,fma")]] void block_avx2(const float* a, const float* b, Eigen::Index stride, Eigen::Index k0,
                                            Eigen::Index k1, float* g, Eigen::Index ldg) {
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

void block_sse2(const float* a, const float* b, Eigen::Index stride, Eigen::Index k0, Eigen::Index k1, float* g,
                Eigen::Index ldg) {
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

template <int R, int C, class Block>
void tile(const float* a, Eigen::Index rows_a, const float* b, Eigen::Index rows_b, Eigen::Index depth,
          Eigen::Index stride, float* g, Eigen::Index ldg, Block block) {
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

const char* gram_kernel_name() { return to_string(vector_unit()); }

void gram_tile(const float* a, Eigen::Index rows_a, const float* b, Eigen::Index rows_b, Eigen::Index depth,
               Eigen::Index stride, float* g, Eigen::Index ldg) {
  // Depth rounded up to the vector width: the padding is zero.
  const Eigen::Index padded = (depth + 15) / 16 * 16;
  switch (vector_unit()) {
    case VectorUnit::avx512:
      return tile<6, 4>(a, rows_a, b, rows_b, padded, stride, g, ldg, block_avx512);
    case VectorUnit::avx2:
      return tile<4, 3>(a, rows_a, b, rows_b, padded, stride, g, ldg, block_avx2);
    case VectorUnit::sse2:
      return tile<4, 3>(a, rows_a, b, rows_b, padded, stride, g, ldg, block_sse2);
  }
}

}  // namespace mv::internal
