#include "engine/manifold/internal/block_product.hpp"

#include <immintrin.h>

#include "engine/manifold/internal/triangle_parts.hpp"
#include "engine/manifold/internal/vector_unit.hpp"
#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mv::internal {

namespace {

/// Row i of the upper triangle (columns (i, n)): y_i += Σ_j S_ij²·x_j and z_j += S_ij²·x_i,
/// for B columns. Four interleaved sums per column break the add latency chain; they are
/// combined in a fixed order.
template <int B>
void row_kernel(const float* row, const double* x, double* y_i, double* z, Eigen::Index i, Eigen::Index n) {
  double acc[4][B] = {};
  double xi[B];
  for (int c = 0; c < B; ++c) xi[c] = x[i * B + c];
  Eigen::Index j = i + 1;
  for (; j + 4 <= n; j += 4) {
    for (int l = 0; l < 4; ++l) {
      const double d = row[j + l];
      const double s = d * d;
      const double* xj = x + (j + l) * B;
      double* zj = z + (j + l) * B;
      for (int c = 0; c < B; ++c) {
        acc[l][c] += s * xj[c];
        zj[c] += s * xi[c];
      }
    }
  }
  for (int c = 0; c < B; ++c) y_i[c] = (acc[0][c] + acc[1][c]) + (acc[2][c] + acc[3][c]);
  for (; j < n; ++j) {
    const double d = row[j];
    const double s = d * d;
    for (int c = 0; c < B; ++c) {
      y_i[c] += s * x[j * B + c];
      z[j * B + c] += s * xi[c];
    }
  }
}

/// row_kernel<4 V> with V AVX2 registers per point: the same operations in the same order
/// (separate multiply and add, no FMA), so the same doubles as the portable kernel.
template <int V>
[[gnu::target("avx2")]] void row_kernel_avx2(const float* row, const double* x, double* y_i, double* z, Eigen::Index i,
                                             Eigen::Index n) {
  constexpr int B = 4 * V;
  __m256d acc[4][V], xi[V];
  for (int v = 0; v < V; ++v) {
    xi[v] = _mm256_loadu_pd(x + i * B + 4 * v);
    for (int l = 0; l < 4; ++l) acc[l][v] = _mm256_setzero_pd();
  }
  Eigen::Index j = i + 1;
  for (; j + 4 <= n; j += 4) {
    __m256d d = _mm256_cvtps_pd(_mm_loadu_ps(row + j));
    d = _mm256_mul_pd(d, d);
    const __m256d s[4] = {_mm256_permute4x64_pd(d, 0x00), _mm256_permute4x64_pd(d, 0x55),
                          _mm256_permute4x64_pd(d, 0xAA), _mm256_permute4x64_pd(d, 0xFF)};
    for (int l = 0; l < 4; ++l) {
      const double* xj = x + (j + l) * B;
      double* zj = z + (j + l) * B;
      for (int v = 0; v < V; ++v) {
        acc[l][v] = _mm256_add_pd(acc[l][v], _mm256_mul_pd(s[l], _mm256_loadu_pd(xj + 4 * v)));
        _mm256_storeu_pd(zj + 4 * v, _mm256_add_pd(_mm256_loadu_pd(zj + 4 * v), _mm256_mul_pd(s[l], xi[v])));
      }
    }
  }
  for (int v = 0; v < V; ++v) {
    _mm256_storeu_pd(y_i + 4 * v,
                     _mm256_add_pd(_mm256_add_pd(acc[0][v], acc[1][v]), _mm256_add_pd(acc[2][v], acc[3][v])));
  }
  alignas(32) double xs[B];
  for (int v = 0; v < V; ++v) _mm256_store_pd(xs + 4 * v, xi[v]);
  for (; j < n; ++j) {
    const double d = row[j];
    const double s = d * d;
    for (int c = 0; c < B; ++c) {
      y_i[c] += s * x[j * B + c];
      z[j * B + c] += s * xs[c];
    }
  }
}

/// Four rows i0..i0+3 at once for b = 4·V (AVX2 + FMA, V registers per point): each load
/// and store of z_j serves four rows, which makes the pass memory-bound again. Fixed order:
/// the rows' corner of the triangle first, then j ascending with two interleaved sums per
/// row, z_j updated row 0 to 3.
/// z_j and the sums of rows [r_first, 4) for one column j (four_rows_avx2's step).
template <int V>
[[gnu::target("avx2,fma")]] inline void four_rows_column(const float* const* rows, const double* x, double* z,
                                                         Eigen::Index j, int r_first, int r_last, int u,
                                                         const __m256d (*xi)[V], __m256d (*acc)[2][V]) {
  constexpr int B = 4 * V;
  __m256d xj[V], zj[V];
  for (int v = 0; v < V; ++v) {
    xj[v] = _mm256_loadu_pd(x + j * B + 4 * v);
    zj[v] = _mm256_loadu_pd(z + j * B + 4 * v);
  }
  for (int r = r_first; r < r_last; ++r) {
    const double d = rows[r][j];
    const __m256d s = _mm256_set1_pd(d * d);
    for (int v = 0; v < V; ++v) {
      acc[r][u][v] = _mm256_fmadd_pd(s, xj[v], acc[r][u][v]);
      zj[v] = _mm256_fmadd_pd(s, xi[r][v], zj[v]);
    }
  }
  for (int v = 0; v < V; ++v) _mm256_storeu_pd(z + j * B + 4 * v, zj[v]);
}

template <int V>
[[gnu::target("avx2,fma")]] void four_rows_avx2(const float* first_row, Eigen::Index pitch, const double* x, double* y,
                                                double* z, Eigen::Index i0, Eigen::Index n) {
  constexpr int B = 4 * V;
  const float* rows[4] = {first_row, first_row + pitch, first_row + 2 * pitch, first_row + 3 * pitch};
  __m256d xi[4][V], acc[4][2][V];
  for (int r = 0; r < 4; ++r) {
    for (int v = 0; v < V; ++v) {
      xi[r][v] = _mm256_loadu_pd(x + (i0 + r) * B + 4 * v);
      acc[r][0][v] = acc[r][1][v] = _mm256_setzero_pd();
    }
  }
  // The corner: column i0 + c is in the triangle of rows r < c.
  for (int c = 1; c < 4; ++c) four_rows_column<V>(rows, x, z, i0 + c, 0, c, 0, xi, acc);
  Eigen::Index j = i0 + 4;
  for (; j + 2 <= n; j += 2) {
    four_rows_column<V>(rows, x, z, j, 0, 4, 0, xi, acc);
    four_rows_column<V>(rows, x, z, j + 1, 0, 4, 1, xi, acc);
  }
  for (; j < n; ++j) four_rows_column<V>(rows, x, z, j, 0, 4, 0, xi, acc);
  for (int r = 0; r < 4; ++r) {
    for (int v = 0; v < V; ++v) _mm256_storeu_pd(y + (i0 + r) * B + 4 * v, _mm256_add_pd(acc[r][0][v], acc[r][1][v]));
  }
}

/// y_i = Σ_j S_ij²·x_j over a whole row, B columns, four interleaved sums per column.
template <int B>
void full_row(const float* row, const double* x, double* y_i, Eigen::Index n) {
  double acc[4][B] = {};
  Eigen::Index j = 0;
  for (; j + 4 <= n; j += 4) {
    for (int l = 0; l < 4; ++l) {
      const double d = row[j + l];
      const double s = d * d;
      for (int c = 0; c < B; ++c) acc[l][c] += s * x[(j + l) * B + c];
    }
  }
  for (int c = 0; c < B; ++c) y_i[c] = (acc[0][c] + acc[1][c]) + (acc[2][c] + acc[3][c]);
  for (; j < n; ++j) {
    const double d = row[j];
    for (int c = 0; c < B; ++c) y_i[c] += d * d * x[j * B + c];
  }
}

using FullRowKernel = void (*)(const float*, const double*, double*, Eigen::Index);

FullRowKernel full_row_for(Eigen::Index b) {
  switch (b) {
    case 1:
      return full_row<1>;
    case 2:
      return full_row<2>;
    case 3:
      return full_row<3>;
    case 4:
      return full_row<4>;
    case 5:
      return full_row<5>;
    case 6:
      return full_row<6>;
    case 7:
      return full_row<7>;
    case 8:
      return full_row<8>;
    default:
      throw std::invalid_argument("block product: " + std::to_string(b) + " columns, expected 1 to 8");
  }
}

using Kernel = void (*)(const float*, const double*, double*, double*, Eigen::Index, Eigen::Index);

Kernel kernel_for(Eigen::Index b) {
  const bool avx2 = vector_unit() != VectorUnit::sse2;
  if (avx2 && b == 4) return row_kernel_avx2<1>;
  if (avx2 && b == 8) return row_kernel_avx2<2>;
  switch (b) {
    case 1:
      return row_kernel<1>;
    case 2:
      return row_kernel<2>;
    case 3:
      return row_kernel<3>;
    case 4:
      return row_kernel<4>;
    case 5:
      return row_kernel<5>;
    case 6:
      return row_kernel<6>;
    case 7:
      return row_kernel<7>;
    case 8:
      return row_kernel<8>;
    default:
      throw std::invalid_argument("block product: " + std::to_string(b) + " columns, expected 1 to 8");
  }
}

/// Column means in index order, subtracted (H·x).
void centre_columns(RowBlock& x) {
  const Eigen::Index n = x.rows(), b = x.cols();
  for (Eigen::Index c = 0; c < b; ++c) {
    double sum = 0;
    for (Eigen::Index i = 0; i < n; ++i) sum += x(i, c);
    const double mean = sum / static_cast<double>(n);
    for (Eigen::Index i = 0; i < n; ++i) x(i, c) -= mean;
  }
}

}  // namespace

BlockDoubleCentredSquaredDistances::BlockDoubleCentredSquaredDistances(
    const Eigen::Ref<const GeodesicMatrix>& distances)
    : distances_(distances),
      appended_(Eigen::Map<const GeodesicMatrix>(nullptr, 0, distances.cols())) {  // nothing appended
  if (distances.rows() != distances.cols()) {
    throw std::invalid_argument("BlockDoubleCentredSquaredDistances: distance matrix is " +
                                std::to_string(distances.rows()) + "x" + std::to_string(distances.cols()) +
                                ", expected square");
  }
}

BlockDoubleCentredSquaredDistances::BlockDoubleCentredSquaredDistances(const AppendedGeodesicStore& distances)
    : distances_(distances.old_block()), appended_(distances.appended_rows()) {
  if (appended_.cols() != rows()) {
    throw std::invalid_argument("BlockDoubleCentredSquaredDistances: appended rows of width " +
                                std::to_string(appended_.cols()) + " for " + std::to_string(rows()) + " points");
  }
}

void BlockDoubleCentredSquaredDistances::add_appended(const RowBlock& x, RowBlock& y) const {
  const Eigen::Index n_old = distances_.rows(), m = appended_.rows(), n = rows(), b = x.cols();
  if (m == 0) return;
  // Their own rows, whole.
  const FullRowKernel kernel = full_row_for(b);
  mv::parallel_for(Eigen::Index{0}, m,
                   [&](Eigen::Index r) { kernel(appended_.row(r).data(), x.data(), y.row(n_old + r).data(), n); });
  // Their old columns are the old rows' appended columns: y_j += Σ_r S_rj²·x_(n_old+r), each
  // j summed over r in order, in fixed column ranges.
  constexpr Eigen::Index kColumns = 512;
  mv::parallel_for(Eigen::Index{0}, (n_old + kColumns - 1) / kColumns, [&](Eigen::Index part) {
    const Eigen::Index j0 = part * kColumns, j1 = std::min(n_old, j0 + kColumns);
    std::vector<double> sum(static_cast<size_t>((j1 - j0) * b), 0.0);
    for (Eigen::Index r = 0; r < m; ++r) {
      const float* row = appended_.row(r).data();
      const double* xr = x.row(n_old + r).data();
      for (Eigen::Index j = j0; j < j1; ++j) {
        const double d = row[j];
        const double s = d * d;
        double* out = sum.data() + (j - j0) * b;
        for (Eigen::Index c = 0; c < b; ++c) out[c] += s * xr[c];
      }
    }
    for (Eigen::Index j = j0; j < j1; ++j) {
      for (Eigen::Index c = 0; c < b; ++c) y(j, c) += sum[static_cast<size_t>((j - j0) * b + c)];
    }
  });
}

void BlockDoubleCentredSquaredDistances::apply(const RowBlock& x_in, RowBlock& y) const {
  // The triangle runs over the old block (all of S when nothing is appended).
  const Eigen::Index n_all = rows(), n = distances_.rows(), b = x_in.cols();
  if (x_in.rows() != n_all)
    throw std::invalid_argument("block product: block has " + std::to_string(x_in.rows()) + " rows");
  const Kernel kernel = kernel_for(b);
  const bool avx2 = vector_unit() != VectorUnit::sse2;
  const auto four_rows = !avx2 ? nullptr : b == 4 ? four_rows_avx2<1> : b == 8 ? four_rows_avx2<2> : nullptr;
  RowBlock& x = centred_;  // kept between calls: fresh memory is dear to touch
  x = x_in;
  centre_columns(x);
  y.resize(n_all, b);
  // Row ranges of equal triangle area (as mds.cpp), each scattering into its own buffer;
  // the buffers are added in range order.
  const std::vector<Eigen::Index> first = internal::equal_triangle_parts(n, kParts);
  const Eigen::Index parts = static_cast<Eigen::Index>(first.size()) - 1;
  const size_t stride = static_cast<size_t>(n * b);
  scattered_.assign(static_cast<size_t>(parts) * stride, 0.0);
  mv::parallel_for(Eigen::Index{0}, parts, [&](Eigen::Index p) {
    double* z = scattered_.data() + static_cast<size_t>(p) * stride;
    const Eigen::Index end = first[static_cast<size_t>(p) + 1];
    Eigen::Index i = first[static_cast<size_t>(p)];
    if (four_rows) {
      for (; i + 4 <= end; i += 4)
        four_rows(distances_.row(i).data(), distances_.outerStride(), x.data(), y.data(), z, i, n);
    }
    for (; i < end; ++i) kernel(distances_.row(i).data(), x.data(), y.row(i).data(), z, i, n);
  });
  mv::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 1024), [&](const tbb::blocked_range<Eigen::Index>& r) {
    for (Eigen::Index i = r.begin(); i != r.end(); ++i) {
      for (Eigen::Index c = 0; c < b; ++c) {
        double sum = y(i, c);
        for (Eigen::Index p = 0; p < parts && first[static_cast<size_t>(p)] < i; ++p) {
          sum += scattered_[static_cast<size_t>(p) * stride + static_cast<size_t>(i * b + c)];
        }
        y(i, c) = sum;
      }
    }
  });
  add_appended(x, y);
  centre_columns(y);
  y *= -0.5;
}

StreamedBlockDoubleCentredSquaredDistances::StreamedBlockDoubleCentredSquaredDistances(const GeodesicStore& store,
                                                                                       Eigen::Index rows_per_read)
    : store_(store), rows_per_read_(std::max<Eigen::Index>(1, rows_per_read)) {}

void StreamedBlockDoubleCentredSquaredDistances::apply(const RowBlock& x_in, RowBlock& y) const {
  const Eigen::Index n = rows(), b = x_in.cols();
  if (x_in.rows() != n)
    throw std::invalid_argument("block product: block has " + std::to_string(x_in.rows()) + " rows");
  const FullRowKernel kernel = full_row_for(b);
  RowBlock x = x_in;
  centre_columns(x);
  y.resize(n, b);
  for (Eigen::Index begin = 0; begin < n; begin += rows_per_read_) {
    const Eigen::Index count = std::min(rows_per_read_, n - begin);
    buffer_.resize(count, n);
    store_.read_block(begin, 0, buffer_);
    mv::parallel_for(tbb::blocked_range<Eigen::Index>(0, count, 8), [&](const tbb::blocked_range<Eigen::Index>& r) {
      for (Eigen::Index i = r.begin(); i != r.end(); ++i)
        kernel(buffer_.row(i).data(), x.data(), y.row(begin + i).data(), n);
    });
  }
  centre_columns(y);
  y *= -0.5;
}

}  // namespace mv::internal
