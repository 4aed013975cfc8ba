#include "engine/manifold/geodesic_store.hpp"

#include <stdexcept>

#include "engine/numeric/huge_pages.hpp"
#include "engine/parallel/parallel_for.hpp"
#include <string>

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

}  // namespace mv
