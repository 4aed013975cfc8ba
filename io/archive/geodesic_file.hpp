#pragma once
// A GeodesicStore (engine/manifold/geodesic_store.hpp) in a scratch HDF5 file: dataset
// /geodesics, float32 [N, N], chunked in square tiles so both reads the engine makes are
// cheap — a block of complete rows (the MDS product) touches one row of tiles, a column
// slab of earlier rows (the block-wise symmetry) a column of tiles. No compression: every
// product reads the whole matrix and deflate would dominate it.
//
// The file is scratch, not part of the archive (whose commits copy the whole file): it is
// created next to it, removed when the store is destroyed unless `keep`, and readable with
// h5py (axes "source,target", units of the input).

#include <Eigen/Core>
#include <optional>
#include <string>

#include "engine/manifold/geodesic_store.hpp"
#include "engine/manifold/neighborhood_graph.hpp"

namespace mv::io {

class Hdf5GeodesicStore final : public GeodesicStore {
 public:
  /// Creates `path` (replaced if it exists) for an N×N matrix in `tile`×`tile` chunks.
  /// Throws ArchiveError when the file cannot be created.
  Hdf5GeodesicStore(const std::string& path, Eigen::Index points, Eigen::Index tile = 256, bool keep = false);
  /// Opens an existing store read-only (kept on destruction).
  static std::unique_ptr<Hdf5GeodesicStore> open(const std::string& path);
  ~Hdf5GeodesicStore() override;
  Hdf5GeodesicStore(const Hdf5GeodesicStore&) = delete;
  Hdf5GeodesicStore& operator=(const Hdf5GeodesicStore&) = delete;

  Eigen::Index points() const override { return points_; }
  void write_rows(Eigen::Index first, const GeodesicMatrix& rows) override;
  void read_block(Eigen::Index row0, Eigen::Index col0, GeodesicMatrix& out) const override;
  const std::string& path() const { return path_; }
  /// Keeps the file: writes `provenance` (text, e.g. JSON saying what the matrix is of) as
  /// the dataset's attribute "provenance" and closes it, checking that the close flushed.
  /// The store cannot be read or written after. Throws ArchiveError on failure.
  void keep_with(const std::string& provenance);
  /// The "provenance" attribute ("" when there is none).
  std::string provenance() const;
  /// Stores the graph the geodesics are of (/graph/row_offsets, columns, weights), so a
  /// later update need not rebuild it; before keep_with. Throws ArchiveError on failure.
  void write_graph(const NeighborhoodGraph& graph);
  /// The stored graph; nullopt when there is none or it is not a graph of points() vertices.
  std::optional<NeighborhoodGraph> read_graph() const;
  /// Bytes written and read so far (for benchmarks).
  double bytes_written() const { return written_; }
  double bytes_read() const { return read_; }

 private:
  Hdf5GeodesicStore() = default;
  std::string path_;
  Eigen::Index points_ = 0;
  bool keep_ = false;
  long long file_ = -1;
  long long dataset_ = -1;
  double written_ = 0;
  mutable double read_ = 0;
};

}  // namespace mv::io
