#pragma once
// Where geodesic distances live when N×N does not fit in memory: block-wise shortest paths
// (blockwise_geodesics.hpp) write complete rows into a GeodesicStore as each block of sources
// finishes, and the streamed MDS operator (streamed_mds.hpp) reads them back block by block.
// The engine sees only this interface; io/archive/geodesic_file.hpp stores the matrix in a
// chunked HDF5 dataset, MemoryGeodesicStore keeps it in memory (tests, small N).
//
// Calls come from one thread at a time (the drivers call the store between parallel
// phases), so an implementation need not be thread-safe.

#include <Eigen/Core>
#include <functional>
#include <memory>

#include "engine/manifold/matrix_types.hpp"

namespace mv {

class GeodesicStore {
 public:
  virtual ~GeodesicStore() = default;
  /// N: the matrix is N×N.
  virtual Eigen::Index points() const = 0;
  /// Stores complete rows [first, first + rows.rows()); rows.cols() == points().
  virtual void write_rows(Eigen::Index first, const GeodesicMatrix& rows) = 0;
  /// Reads the rectangle [row0, row0 + out.rows()) × [col0, col0 + out.cols()) into `out`
  /// (sized by the caller); only rows written before may be read.
  virtual void read_block(Eigen::Index row0, Eigen::Index col0, GeodesicMatrix& out) const = 0;
};

/// The store as one N×N matrix in memory.
class MemoryGeodesicStore final : public GeodesicStore {
 public:
  /// Not zero-filled: only written rows may be read, and an N×N fill would be a pass over
  /// memory of its own (the incremental update writes every row anyway).
  explicit MemoryGeodesicStore(Eigen::Index n);
  Eigen::Index points() const override { return matrix_.rows(); }
  void write_rows(Eigen::Index first, const GeodesicMatrix& rows) override;
  void read_block(Eigen::Index row0, Eigen::Index col0, GeodesicMatrix& out) const override;
  const GeodesicMatrix& matrix() const { return matrix_; }

 private:
  GeodesicMatrix matrix_;
};

/// Geodesics after an append, in the layout the in-place update leaves them
/// (incremental.hpp's update_geodesics_in_place): the old points' N_old × N_old block where
/// it was, and the appended points' rows, (N − N_old) × N. An old row's appended columns are
/// the appended rows' entries (the matrix is symmetric), so growing the matrix allocates and
/// copies no N × N. Filled by the update, read through the store interface or, faster, by
/// the block product over both parts (internal/block_product.hpp).
class AppendedGeodesicStore final : public GeodesicStore {
 public:
  /// `old_distances`: N_old × N_old; nothing appended yet.
  explicit AppendedGeodesicStore(GeodesicMatrix old_distances);
  Eigen::Index points() const override { return old_.rows() + appended_.rows(); }
  /// Not supported (throws std::logic_error): the parts are written by the update.
  void write_rows(Eigen::Index first, const GeodesicMatrix& rows) override;
  void read_block(Eigen::Index row0, Eigen::Index col0, GeodesicMatrix& out) const override;

  Eigen::Index old_points() const { return old_.rows(); }
  /// The old block, updated in place; the appended rows, (N − N_old) × N.
  GeodesicMatrix& old_block() { return old_; }
  const GeodesicMatrix& old_block() const { return old_; }
  GeodesicMatrix& appended_rows() { return appended_; }
  const GeodesicMatrix& appended_rows() const { return appended_; }

 private:
  GeodesicMatrix old_;
  GeodesicMatrix appended_;
};

/// Makes the store for an N-point problem (StIsomapOptions::geodesic_store).
using GeodesicStoreFactory = std::function<std::unique_ptr<GeodesicStore>(Eigen::Index points)>;

}  // namespace mv
