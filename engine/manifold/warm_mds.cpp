#include "engine/manifold/warm_mds.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "engine/manifold/internal/block_product.hpp"
#include "engine/manifold/streamed_mds.hpp"

namespace mv {

namespace {

using internal::RowBlock;

/// A fixed pseudo-random value per (row, column): SplitMix64, the same on every platform.
double pseudo_random(Eigen::Index i, Eigen::Index column) {
  std::uint64_t z = static_cast<std::uint64_t>(i) * 0x100000001B3ull +
                    static_cast<std::uint64_t>(column) * 0xD1B54A32D192ED03ull + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53 - 0.5;
}

/// Row i of S (valid until the next call).
using RowOf = std::function<const float*(Eigen::Index)>;

/// The previous embedding extended to the new points by the out-of-sample formula of
/// Isomap (Bengio et al. 2004; out_of_sample.hpp): y_x = −½ Λ⁻¹ Yᵀ (δ²_x − μ), with Λ = YᵀY
/// (the previous eigenvalues). Yᵀμ is a constant per column; it is taken from old points,
/// for which the formula must give back their own coordinates (the mean over kReferenceRows
/// evenly spaced ones, through the new distances: an estimate, the iteration corrects it).
Eigen::MatrixXd extended_embedding(Eigen::Index n, const RowOf& row_of,
                                   const Eigen::Ref<const Eigen::MatrixXd>& previous) {
  constexpr Eigen::Index kReferenceRows = 16;
  const Eigen::Index n_old = std::min(n, previous.rows()), dims = previous.cols();
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(n, dims);
  y.topRows(n_old) = previous.topRows(n_old);
  if (n_old == n || n_old == 0) return y;
  // Σ_j S_ij² Y_j· for a row i of S (its old columns).
  auto squared_projection = [&](Eigen::Index i) {
    Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(dims);
    const float* row = row_of(i);
    for (Eigen::Index j = 0; j < n_old; ++j) sum += (static_cast<double>(row[j]) * row[j]) * previous.row(j);
    return sum;
  };
  const Eigen::RowVectorXd lambda = previous.topRows(n_old).colwise().squaredNorm();
  Eigen::RowVectorXd constant = Eigen::RowVectorXd::Zero(dims);
  const Eigen::Index references = std::min(kReferenceRows, n_old);
  for (Eigen::Index r = 0; r < references; ++r) {
    const Eigen::Index i = r * n_old / references;
    constant += 2.0 * lambda.cwiseProduct(previous.row(i)) + squared_projection(i);
  }
  constant /= static_cast<double>(references);
  for (Eigen::Index x = n_old; x < n; ++x) {
    y.row(x) =
        -0.5 * (squared_projection(x) - constant).cwiseQuotient(lambda.cwiseMax(std::numeric_limits<double>::min()));
  }
  return y;
}

/// The start block: the extended previous columns (unit length), then the extra columns.
RowBlock start_block(Eigen::Index n, const RowOf& row_of, const Eigen::Ref<const Eigen::MatrixXd>& previous,
                     Eigen::Index b) {
  const Eigen::MatrixXd extended = extended_embedding(n, row_of, previous);
  RowBlock x = RowBlock::Zero(n, b);
  for (Eigen::Index c = 0; c < b; ++c) {
    if (c < extended.cols() && extended.col(c).norm() > 0) {
      x.col(c) = extended.col(c) / extended.col(c).norm();
    } else {
      for (Eigen::Index i = 0; i < n; ++i) x(i, c) = pseudo_random(i, c);
    }
  }
  return x;
}

/// An orthonormal basis of the centred columns (B's range is orthogonal to the ones vector).
RowBlock orthonormal_centred(const Eigen::MatrixXd& x) {
  Eigen::MatrixXd centred = x.rowwise() - x.colwise().mean();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(centred);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(x.rows(), x.cols());
  return q;
}

/// The iteration for any block operator; `cold` is the fallback solve.
template <class Op, class Cold>
WarmMdsResult iterate(const Op& op, const RowOf& row_of, const MdsOptions& options,
                      const Eigen::Ref<const Eigen::MatrixXd>& previous_embedding, const WarmMdsOptions& warm,
                      const Cold& cold) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("MdsOptions: " + why);
  const Eigen::Index d = options.dims;
  const Eigen::Index b = d + warm.extra_columns;
  if (warm.extra_columns < 0 || b > internal::BlockDoubleCentredSquaredDistances::kMaxColumns || warm.max_passes < 1 ||
      !(warm.tolerance_floor >= 0)) {
    throw std::invalid_argument(
        "WarmMdsOptions: extra_columns = " + std::to_string(warm.extra_columns) + ", max_passes = " +
        std::to_string(warm.max_passes) + ", tolerance_floor = " + std::to_string(warm.tolerance_floor) +
        "; violated: 0 <= extra_columns, dims + extra_columns <= 8, max_passes >= 1, tolerance_floor >= 0");
  }
  const Eigen::Index n = op.rows();
  const double tolerance = std::max(options.tolerance, warm.tolerance_floor);
  WarmMdsResult result;
  if (n < b + 2) {  // too small for a block: the cold solve handles (or rejects) it
    result.mds = cold();
    result.fell_back = true;
    return result;
  }
  // Block Krylov from the previous embedding: each pass applies B to one new orthonormal
  // block (the last product, orthogonalised against the basis), and Rayleigh–Ritz runs over
  // the whole basis. The basis holds the subspace iteration's B^k·X, so it converges at
  // least as fast per pass, and in practice in fewer: the best polynomial of degree k in B
  // filters better than B^k.
  RowBlock q = orthonormal_centred(start_block(n, row_of, previous_embedding, b)), w;
  // The basis and its images are allocated once, at their largest: each pass then only
  // touches its own block of columns (fresh pages are dear on a virtual machine).
  const Eigen::Index capacity = std::min<Eigen::Index>(b * warm.max_passes, n - 1);
  Eigen::MatrixXd basis(n, capacity), images(n, capacity), h = Eigen::MatrixXd::Zero(capacity, capacity);
  Eigen::Index k = 0;  // basis columns so far
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors, next;
  bool converged = false;
  while (!converged && result.passes < warm.max_passes) {
    op.apply(q, w);
    ++result.passes;
    basis.middleCols(k, b) = q;
    images.middleCols(k, b) = w;
    k += b;
    // Rayleigh–Ritz in span(basis): H = basisᵀ·images, one new block of columns per pass
    // (symmetric: the earlier images are kept, so the earlier columns stand); the Ritz
    // pairs, largest first, and their true residuals (B·(basis·e) = images·e, so no further
    // product is needed).
    h.block(0, k - b, k, b) = basis.leftCols(k).transpose() * images.middleCols(k - b, b);
    h.block(k - b, 0, b, k - b) = h.block(0, k - b, k - b, b).transpose();
    const Eigen::MatrixXd hk = 0.5 * (h.topLeftCorner(k, k) + h.topLeftCorner(k, k).transpose());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> small(hk);
    const Eigen::VectorXd theta = small.eigenvalues().reverse();
    const Eigen::MatrixXd e = small.eigenvectors().rowwise().reverse().leftCols(d);
    vectors = basis.leftCols(k) * e;
    const Eigen::MatrixXd bv = images.leftCols(k) * e;
    converged = theta.allFinite();
    for (Eigen::Index m = 0; m < d && converged; ++m) {
      const double residual = (bv.col(m) - theta[m] * vectors.col(m)).norm();
      converged = residual <=
                  tolerance * std::max(std::abs(theta[m]), std::pow(std::numeric_limits<double>::epsilon(), 2.0 / 3.0));
    }
    values = theta;
    if (converged || result.passes == warm.max_passes || k + b > capacity) break;
    // The next block: the last product without its parts in the basis ("twice is enough"
    // for Gram–Schmidt against a basis this small), centred, orthonormal.
    next = w;
    for (int round = 0; round < 2; ++round) {
      next -= basis.leftCols(k) * (basis.leftCols(k).transpose() * next);
      next = orthonormal_centred(next);
    }
    q = next;
  }
  if (!converged) {
    result.mds = cold();
    result.fell_back = true;
    result.mds.summary.message = "warm block Krylov iteration did not converge in " + std::to_string(result.passes) +
                                 " passes; solved cold" +
                                 (result.mds.summary.message.empty() ? "" : ": " + result.mds.summary.message);
    return result;
  }
  MdsResult& mds = result.mds;
  mds.summary.status = EigenSolverStatus::converged;
  mds.summary.message.clear();
  mds.summary.iterations = result.passes;
  mds.summary.matrix_vector_products = result.passes * b;
  mds.summary.lanczos_vectors = k;
  mds.eigenvalues = values.head(d);
  Eigen::MatrixXd v = vectors.leftCols(d);
  internal::fix_column_signs(v);
  mds.embedding.resize(n, d);
  for (Eigen::Index m = 0; m < d; ++m) mds.embedding.col(m) = v.col(m) * std::sqrt(std::max(0.0, mds.eigenvalues[m]));
  return result;
}

}  // namespace

WarmMdsResult warm_classical_mds(const Eigen::Ref<const GeodesicMatrix>& distances, const MdsOptions& options,
                                 const Eigen::Ref<const Eigen::MatrixXd>& previous_embedding,
                                 const WarmMdsOptions& warm) {
  const internal::BlockDoubleCentredSquaredDistances op(distances);
  const RowOf row_of = [&](Eigen::Index i) { return distances.row(i).data(); };
  return iterate(op, row_of, options, previous_embedding, warm, [&] { return classical_mds(distances, options); });
}

WarmMdsResult warm_classical_mds(const AppendedGeodesicStore& distances, const MdsOptions& options,
                                 const Eigen::Ref<const Eigen::MatrixXd>& previous_embedding,
                                 const WarmMdsOptions& warm) {
  const internal::BlockDoubleCentredSquaredDistances op(distances);
  const Eigen::Index n_old = distances.old_points();
  // Only the old rows' first N_old entries are read (the extension's references), and the
  // appended rows whole.
  const RowOf row_of = [&](Eigen::Index i) {
    return i < n_old ? distances.old_block().row(i).data() : distances.appended_rows().row(i - n_old).data();
  };
  return iterate(op, row_of, options, previous_embedding, warm,
                 [&] { return streamed_classical_mds(distances, options); });
}

WarmMdsResult warm_streamed_classical_mds(const GeodesicStore& store, const MdsOptions& options,
                                          const Eigen::Ref<const Eigen::MatrixXd>& previous_embedding,
                                          const WarmMdsOptions& warm) {
  constexpr double kReadBytes = 64.0 * 1024 * 1024;  // as streamed_classical_mds
  const internal::StreamedBlockDoubleCentredSquaredDistances op(store, rows_for_bytes(store.points(), kReadBytes));
  GeodesicMatrix row(1, store.points());
  const RowOf row_of = [&](Eigen::Index i) {
    store.read_block(i, 0, row);
    return row.data();
  };
  return iterate(op, row_of, options, previous_embedding, warm, [&] { return streamed_classical_mds(store, options); });
}

}  // namespace mv
