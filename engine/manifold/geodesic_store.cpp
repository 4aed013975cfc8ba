#include "engine/manifold/geodesic_store.hpp"

#include <stdexcept>
#include <string>

namespace mv {

void MemoryGeodesicStore::write_rows(Eigen::Index first, const GeodesicMatrix& rows) {
  if (first < 0 || rows.cols() != points() || first + rows.rows() > points()) {
    throw std::invalid_argument("MemoryGeodesicStore: rows [" + std::to_string(first) + ", " +
                                std::to_string(first + rows.rows()) + ") x " + std::to_string(rows.cols()) +
                                " outside " + std::to_string(points()) + "x" + std::to_string(points()));
  }
  matrix_.middleRows(first, rows.rows()) = rows;
}

void MemoryGeodesicStore::read_block(Eigen::Index row0, Eigen::Index col0, GeodesicMatrix& out) const {
  if (row0 < 0 || col0 < 0 || row0 + out.rows() > points() || col0 + out.cols() > points()) {
    throw std::invalid_argument("MemoryGeodesicStore: block outside the matrix");
  }
  out = matrix_.block(row0, col0, out.rows(), out.cols());
}

}  // namespace mv
