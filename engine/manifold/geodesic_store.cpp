#include "engine/manifold/geodesic_store.hpp"

#include <stdexcept>

#include "engine/parallel/parallel_for.hpp"
#include <string>

namespace mv {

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
