#include "engine/manifold/internal/pair_kernels.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>

#include "engine/manifold/internal/vector_unit.hpp"

namespace mv::internal {

namespace {

[[gnu::target("avx512f")]] double dot_tail(__m512d acc, const double* x, const double* y, Eigen::Index k,
                                           Eigen::Index n) {
  alignas(64) double lane[8];
  _mm512_store_pd(lane, acc);
  double sum = ((lane[0] + lane[4]) + (lane[2] + lane[6])) + ((lane[1] + lane[5]) + (lane[3] + lane[7]));
  for (; k < n; ++k) sum += x[k] * y[k];
  return sum;
}

/// Four rows at a time: four independent FMA chains share each load of x.
[[gnu::target("avx512f")]] void dot_rows_avx512(const double* x, const double* rows, Eigen::Index count, Eigen::Index n,
                                                double* out) {
  Eigen::Index m = 0;
  for (; m + 4 <= count; m += 4) {
    __m512d acc[4] = {_mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd()};
    Eigen::Index k = 0;
    for (; k + 8 <= n; k += 8) {
      const __m512d xv = _mm512_loadu_pd(x + k);
      for (int r = 0; r < 4; ++r) acc[r] = _mm512_fmadd_pd(xv, _mm512_loadu_pd(rows + (m + r) * n + k), acc[r]);
    }
    for (int r = 0; r < 4; ++r) out[m + r] = dot_tail(acc[r], x, rows + (m + r) * n, k, n);
  }
  for (; m < count; ++m) {
    __m512d acc = _mm512_setzero_pd();
    Eigen::Index k = 0;
    for (; k + 8 <= n; k += 8) acc = _mm512_fmadd_pd(_mm512_loadu_pd(x + k), _mm512_loadu_pd(rows + m * n + k), acc);
    out[m] = dot_tail(acc, x, rows + m * n, k, n);
  }
}

void dot_rows_portable(const double* x, const double* rows, Eigen::Index count, Eigen::Index n, double* out) {
  for (Eigen::Index m = 0; m < count; ++m) {
    const double* y = rows + m * n;
    double lane[4] = {0, 0, 0, 0};
    Eigen::Index k = 0;
    for (; k + 4 <= n; k += 4) {
      for (int l = 0; l < 4; ++l) lane[l] += x[k + l] * y[k + l];
    }
    double sum = (lane[0] + lane[2]) + (lane[1] + lane[3]);
    for (; k < n; ++k) sum += x[k] * y[k];
    out[m] = sum;
  }
}

// Four vectors of columns at a time, so each broadcast of p[c] serves 64 (AVX-512) or 32
// (AVX2) distances.
[[gnu::target("avx512f")]] void spread_avx512(const float* p, Eigen::Index directions, const float* columns,
                                              Eigen::Index width, float* out) {
  Eigen::Index j = 0;
  for (; j + 64 <= width; j += 64) {
    __m512 acc[4] = {_mm512_setzero_ps(), _mm512_setzero_ps(), _mm512_setzero_ps(), _mm512_setzero_ps()};
    for (Eigen::Index c = 0; c < directions; ++c) {
      const __m512 pc = _mm512_set1_ps(p[c]);
      const float* column = columns + c * width + j;
      for (int v = 0; v < 4; ++v) {
        const __m512 d = _mm512_sub_ps(_mm512_loadu_ps(column + 16 * v), pc);
        acc[v] = _mm512_fmadd_ps(d, d, acc[v]);
      }
    }
    for (int v = 0; v < 4; ++v) _mm512_storeu_ps(out + j + 16 * v, acc[v]);
  }
  for (; j < width; j += 16) {
    __m512 acc = _mm512_setzero_ps();
    for (Eigen::Index c = 0; c < directions; ++c) {
      const __m512 d = _mm512_sub_ps(_mm512_loadu_ps(columns + c * width + j), _mm512_set1_ps(p[c]));
      acc = _mm512_fmadd_ps(d, d, acc);
    }
    _mm512_storeu_ps(out + j, acc);
  }
}

[[gnu::target("avx2,fma")]] void spread_avx2(const float* p, Eigen::Index directions, const float* columns,
                                             Eigen::Index width, float* out) {
  for (Eigen::Index j = 0; j < width; j += 16) {
    __m256 acc0 = _mm256_setzero_ps(), acc1 = _mm256_setzero_ps();
    for (Eigen::Index c = 0; c < directions; ++c) {
      const __m256 pc = _mm256_set1_ps(p[c]);
      const float* column = columns + c * width + j;
      const __m256 d0 = _mm256_sub_ps(_mm256_loadu_ps(column), pc);
      const __m256 d1 = _mm256_sub_ps(_mm256_loadu_ps(column + 8), pc);
      acc0 = _mm256_fmadd_ps(d0, d0, acc0);
      acc1 = _mm256_fmadd_ps(d1, d1, acc1);
    }
    _mm256_storeu_ps(out + j, acc0);
    _mm256_storeu_ps(out + j + 8, acc1);
  }
}

void spread_sse2(const float* p, Eigen::Index directions, const float* columns, Eigen::Index width, float* out) {
  for (Eigen::Index j = 0; j < width; j += 16) {
    __m128 acc[4] = {_mm_setzero_ps(), _mm_setzero_ps(), _mm_setzero_ps(), _mm_setzero_ps()};
    for (Eigen::Index c = 0; c < directions; ++c) {
      const __m128 pc = _mm_set1_ps(p[c]);
      for (int v = 0; v < 4; ++v) {
        const __m128 d = _mm_sub_ps(_mm_loadu_ps(columns + c * width + j + 4 * v), pc);
        acc[v] = _mm_add_ps(acc[v], _mm_mul_ps(d, d));
      }
    }
    for (int v = 0; v < 4; ++v) _mm_storeu_ps(out + j + 4 * v, acc[v]);
  }
}

// The exact distance keeps 32 partial sums (lane l sums the k ≡ l (mod 32) terms in order,
// four independent chains of 8 for the FMA latency), added in a fixed tree at the end.
constexpr int kLanes = 32;

double add_lanes(double (&lane)[kLanes]) {
  for (int width = kLanes / 2; width >= 1; width /= 2) {
    for (int l = 0; l < width; ++l) lane[l] += lane[l + width];
  }
  return lane[0];
}

[[gnu::target("avx512f")]] double distance_avx512(const double* x, const double* y, Eigen::Index n) {
  __m512d acc[4] = {_mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd()};
  Eigen::Index k = 0;
  for (; k + kLanes <= n; k += kLanes) {
    for (int v = 0; v < 4; ++v) {
      const __m512d d = _mm512_sub_pd(_mm512_loadu_pd(x + k + 8 * v), _mm512_loadu_pd(y + k + 8 * v));
      acc[v] = _mm512_fmadd_pd(d, d, acc[v]);
    }
  }
  for (int v = 0; k + 8 * v < n && v < 4; ++v) {
    // Masked-off lanes load 0 from both: they add fma(0, 0, s) = s.
    const Eigen::Index left = std::min<Eigen::Index>(8, n - k - 8 * v);
    const __mmask8 mask = static_cast<__mmask8>((1u << left) - 1);
    const __m512d d =
        _mm512_sub_pd(_mm512_maskz_loadu_pd(mask, x + k + 8 * v), _mm512_maskz_loadu_pd(mask, y + k + 8 * v));
    acc[v] = _mm512_fmadd_pd(d, d, acc[v]);
  }
  alignas(64) double lane[kLanes];
  for (int v = 0; v < 4; ++v) _mm512_store_pd(lane + 8 * v, acc[v]);
  return add_lanes(lane);
}

[[gnu::target("avx2,fma")]] double distance_avx2(const double* x, const double* y, Eigen::Index n) {
  __m256d acc[8];
  for (__m256d& a : acc) a = _mm256_setzero_pd();
  Eigen::Index k = 0;
  for (; k + kLanes <= n; k += kLanes) {
    for (int v = 0; v < 8; ++v) {
      const __m256d d = _mm256_sub_pd(_mm256_loadu_pd(x + k + 4 * v), _mm256_loadu_pd(y + k + 4 * v));
      acc[v] = _mm256_fmadd_pd(d, d, acc[v]);
    }
  }
  alignas(32) double lane[kLanes];
  for (int v = 0; v < 8; ++v) _mm256_store_pd(lane + 4 * v, acc[v]);
  for (Eigen::Index l = 0; k + l < n; ++l) {
    const double d = x[k + l] - y[k + l];
    lane[l] = std::fma(d, d, lane[l]);
  }
  return add_lanes(lane);
}

double distance_sse2(const double* x, const double* y, Eigen::Index n) {
  __m128d acc[16];
  for (__m128d& a : acc) a = _mm_setzero_pd();
  Eigen::Index k = 0;
  for (; k + kLanes <= n; k += kLanes) {
    for (int v = 0; v < 16; ++v) {
      const __m128d d = _mm_sub_pd(_mm_loadu_pd(x + k + 2 * v), _mm_loadu_pd(y + k + 2 * v));
      acc[v] = _mm_add_pd(acc[v], _mm_mul_pd(d, d));
    }
  }
  alignas(16) double lane[kLanes];
  for (int v = 0; v < 16; ++v) _mm_store_pd(lane + 2 * v, acc[v]);
  for (Eigen::Index l = 0; k + l < n; ++l) {
    const double d = x[k + l] - y[k + l];
    lane[l] += d * d;
  }
  return add_lanes(lane);
}

/// The indices set in `mask` (bit b for index base + b), in increasing order.
void append_bits(unsigned mask, Eigen::Index base, std::vector<Eigen::Index>& out) {
  while (mask != 0) {
    out.push_back(base + __builtin_ctz(mask));
    mask &= mask - 1;
  }
}

[[gnu::target("avx512f")]] void at_most_avx512(const float* values, Eigen::Index count, float threshold,
                                               std::vector<Eigen::Index>& out) {
  const __m512 t = _mm512_set1_ps(threshold);
  Eigen::Index j = 0;
  for (; j + 16 <= count; j += 16) {
    const __mmask16 mask = _mm512_cmp_ps_mask(_mm512_loadu_ps(values + j), t, _CMP_LE_OQ);
    if (mask != 0) append_bits(mask, j, out);
  }
  for (; j < count; ++j) {
    if (values[j] <= threshold) out.push_back(j);
  }
}

void at_most_sse2(const float* values, Eigen::Index count, float threshold, std::vector<Eigen::Index>& out) {
  const __m128 t = _mm_set1_ps(threshold);
  Eigen::Index j = 0;
  for (; j + 4 <= count; j += 4) {
    const int mask = _mm_movemask_ps(_mm_cmple_ps(_mm_loadu_ps(values + j), t));
    if (mask != 0) append_bits(static_cast<unsigned>(mask), j, out);
  }
  for (; j < count; ++j) {
    if (values[j] <= threshold) out.push_back(j);
  }
}

}  // namespace

void dot_rows(const double* x, const double* rows, Eigen::Index count, Eigen::Index n, double* out) {
  if (vector_unit() == VectorUnit::avx512) return dot_rows_avx512(x, rows, count, n, out);
  return dot_rows_portable(x, rows, count, n, out);
}

double squared_distance(const double* x, const double* y, Eigen::Index n) {
  switch (vector_unit()) {
    case VectorUnit::avx512:
      return distance_avx512(x, y, n);
    case VectorUnit::avx2:
      return distance_avx2(x, y, n);
    case VectorUnit::sse2:
      return distance_sse2(x, y, n);
  }
  return distance_sse2(x, y, n);
}

void squared_spread(const float* p, Eigen::Index directions, const float* columns, Eigen::Index width, float* out) {
  switch (vector_unit()) {
    case VectorUnit::avx512:
      return spread_avx512(p, directions, columns, width, out);
    case VectorUnit::avx2:
      return spread_avx2(p, directions, columns, width, out);
    case VectorUnit::sse2:
      return spread_sse2(p, directions, columns, width, out);
  }
}

void append_at_most(const float* values, Eigen::Index count, float threshold, std::vector<Eigen::Index>& out) {
  if (vector_unit() == VectorUnit::avx512) return at_most_avx512(values, count, threshold, out);
  return at_most_sse2(values, count, threshold, out);
}

}  // namespace mv::internal
