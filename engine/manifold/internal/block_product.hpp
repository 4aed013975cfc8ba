#pragma once
// Y = B·X for a block of b columns at once, B = −½·H·(S∘S)·H (mds.hpp), S in memory. One pass
// over S serves all b columns: the product is memory-bound, so a pass costs about what one
// single-vector product costs (the warm block Lanczos's whole point). Reads only the
// upper triangle, like DoubleCentredSquaredDistances, with the same fixed row ranges and
// scatter buffers, so the result is identical for any thread count.

#include <Eigen/Core>
#include <vector>

#include "engine/manifold/geodesic_store.hpp"
#include "engine/manifold/matrix_types.hpp"

namespace mv::internal {

/// n×b, one point per row so that a point's b entries are contiguous (the inner loop).
using RowBlock = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class BlockDoubleCentredSquaredDistances {
 public:
  /// S symmetric with a zero diagonal, held by reference; b in [1, kMaxColumns].
  explicit BlockDoubleCentredSquaredDistances(const Eigen::Ref<const GeodesicMatrix>& distances);
  /// S in an append's layout (AppendedGeodesicStore), held by reference: the old block's
  /// upper triangle as above, the appended rows whole (their old columns serve both sides).
  explicit BlockDoubleCentredSquaredDistances(const AppendedGeodesicStore& distances);

  static constexpr Eigen::Index kMaxColumns = 8;

  Eigen::Index rows() const { return distances_.rows() + appended_.rows(); }
  /// y = B·x, x and y n×b.
  void apply(const RowBlock& x, RowBlock& y) const;

 private:
  static constexpr Eigen::Index kParts = 16;

  /// y += the appended rows' part of S∘S·x (x centred).
  void add_appended(const RowBlock& x, RowBlock& y) const;

  Eigen::Ref<const GeodesicMatrix> distances_;
  Eigen::Ref<const GeodesicMatrix> appended_;
  mutable RowBlock centred_;
  mutable std::vector<double> scattered_;
};

/// The same product for S in a GeodesicStore, read `rows_per_read` rows at a time: whole
/// rows (a block of rows is all a store gives), each row's sums in a fixed order, so the
/// result is identical for any thread count (not bit-equal to the in-memory triangle's).
class StreamedBlockDoubleCentredSquaredDistances {
 public:
  StreamedBlockDoubleCentredSquaredDistances(const GeodesicStore& store, Eigen::Index rows_per_read);

  Eigen::Index rows() const { return store_.points(); }
  void apply(const RowBlock& x, RowBlock& y) const;

 private:
  const GeodesicStore& store_;
  Eigen::Index rows_per_read_;
  mutable GeodesicMatrix buffer_;
};

}  // namespace mv::internal
