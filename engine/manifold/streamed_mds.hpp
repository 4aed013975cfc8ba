#pragma once
// Classical MDS (mds.hpp) of a distance matrix held in a GeodesicStore: the Spectra
// operator reads the matrix block of rows by block of rows for every product
// y = −½·H·(S∘S)·H·x, so memory is O(rows_per_read · N) whatever N. (The incremental
// update's eigensolve from a previous embedding is warm_mds.hpp.)

#include <Eigen/Core>
#include <vector>

#include "engine/manifold/geodesic_store.hpp"
#include "engine/manifold/mds.hpp"

namespace mv {

/// y = B·x for S in a store. Each row's dot product runs in a fixed order and rows are
/// independent, so the product is identical for any thread count.
class StreamedDoubleCentredSquaredDistances {
 public:
  using Scalar = double;

  /// `rows_per_read`: rows read from the store at once (≥ 1).
  StreamedDoubleCentredSquaredDistances(const GeodesicStore& store, Eigen::Index rows_per_read);

  Eigen::Index rows() const { return store_.points(); }
  Eigen::Index cols() const { return store_.points(); }
  void perform_op(const double* x_in, double* y_out) const;

 private:
  const GeodesicStore& store_;
  Eigen::Index rows_per_read_;
  mutable GeodesicMatrix buffer_;
};

/// Rows per read so that one read holds about `bytes` of floats (at least 1 row).
Eigen::Index rows_for_bytes(Eigen::Index points, double bytes);

/// Classical MDS of the matrix in `store` (the fixed start vector of classical_mds). Reads
/// about 64 MiB at a time.
MdsResult streamed_classical_mds(const GeodesicStore& store, const MdsOptions& options);

/// Residual variance per dimension (residual_variance.hpp) against the matrix in `store`,
/// read block by block (its upper triangle).
Eigen::VectorXd streamed_residual_variance(const GeodesicStore& store,
                                           const Eigen::Ref<const Eigen::MatrixXd>& embedding);

}  // namespace mv
