#include "engine/manifold/geodesic_store.hpp"

#include <algorithm>
#include <stdexcept>

#include "engine/numeric/huge_pages.hpp"
#include "engine/parallel/parallel_for.hpp"
#include <string>
#include <utility>

namespace mv {

// Huge pages before first touch: the first write of an N×N matrix is paid per page.
MemoryGeodesicStore::MemoryGeodesicStore(Eigen::Index n) : matrix_(n, n) {
  numeric::advise_huge_pages(matrix_.data(), sizeof(float) * static_cast<size_t>(matrix_.size()));
}

void MemoryGeodesicStore::write_rows(Eigen::Index first, const GeodesicMatrix& rows) {
  if (first < 0 || rows.cols() != points() || first + rows.rows() > points()) {
    throw std::invalid_argument("MemoryGeodesicStore: rows [" + std::to_string(first) + ", " +
                                std::to_string(first + rows.rows()) + ") x " + std::to_string(rows.cols()) +
                                " outside " + std::to_string(points()) + "x" + std::to_string(points()));
  }
  // Row by row in parallel: a copy of this size is memory-bound, and one core does not
  // reach the memory's bandwidth.
  mv::parallel_for(Eigen::Index{0}, rows.rows(), [&](Eigen::Index r) { matrix_.row(first + r) = rows.row(r); });
}

void MemoryGeodesicStore::read_block(Eigen::Index row0, Eigen::Index col0, GeodesicMatrix& out) const {
  if (row0 < 0 || col0 < 0 || row0 + out.rows() > points() || col0 + out.cols() > points()) {
    throw std::invalid_argument("MemoryGeodesicStore: block outside the matrix");
  }
  mv::parallel_for(Eigen::Index{0}, out.rows(),
                   [&](Eigen::Index r) { out.row(r) = matrix_.block(row0 + r, col0, 1, out.cols()); });
}

AppendedGeodesicStore::AppendedGeodesicStore(GeodesicMatrix old_distances)
    : old_(std::move(old_distances)), appended_(0, old_.rows()) {
  if (old_.rows() != old_.cols()) {
    throw std::invalid_argument("AppendedGeodesicStore: old distances " + std::to_string(old_.rows()) + "x" +
                                std::to_string(old_.cols()) + ", expected square");
  }
}

void AppendedGeodesicStore::write_rows(Eigen::Index, const GeodesicMatrix&) {
  throw std::logic_error("AppendedGeodesicStore: rows are written by update_geodesics_in_place, not through the store");
}

void AppendedGeodesicStore::read_block(Eigen::Index row0, Eigen::Index col0, GeodesicMatrix& out) const {
  const Eigen::Index n = points(), n_old = old_points();
  if (row0 < 0 || col0 < 0 || row0 + out.rows() > n || col0 + out.cols() > n || appended_.cols() != n) {
    throw std::invalid_argument("AppendedGeodesicStore: block outside the matrix");
  }
  const Eigen::Index cols = out.cols();
  mv::parallel_for(Eigen::Index{0}, out.rows(), [&](Eigen::Index r) {
    const Eigen::Index i = row0 + r;
    if (i >= n_old) {
      out.row(r) = appended_.block(i - n_old, col0, 1, cols);
      return;
    }
    // The old block's part of the row, then its appended columns (the appended rows' column i).
    const Eigen::Index in_old = std::clamp<Eigen::Index>(n_old - col0, 0, cols);
    if (in_old > 0) out.block(r, 0, 1, in_old) = old_.block(i, col0, 1, in_old);
    for (Eigen::Index c = in_old; c < cols; ++c) out(r, c) = appended_(col0 + c - n_old, i);
  });
}

}  // namespace mv
