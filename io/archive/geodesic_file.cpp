#include "io/archive/geodesic_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <utility>
#include <memory>

#include "io/archive/archive_error.hpp"

namespace mv::io {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw ArchiveError(path, "/geodesics", what);
}

/// Selects the rectangle [row0, row0 + rows) × [col0, col0 + cols) of the file space.
hid_t select(hid_t dataset, Eigen::Index row0, Eigen::Index col0, Eigen::Index rows, Eigen::Index cols) {
  const hid_t space = H5Dget_space(dataset);
  const hsize_t start[2] = {static_cast<hsize_t>(row0), static_cast<hsize_t>(col0)};
  const hsize_t count[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  return space;
}

}  // namespace

Hdf5GeodesicStore::Hdf5GeodesicStore(const std::string& path, Eigen::Index points, Eigen::Index tile, bool keep)
    : path_(path), points_(points), keep_(keep) {
  if (points < 1) fail(path, "need at least one point");
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) fail(path, "cannot create the scratch file");
  const hsize_t dims[2] = {static_cast<hsize_t>(points), static_cast<hsize_t>(points)};
  const hsize_t side = static_cast<hsize_t>(std::clamp<Eigen::Index>(tile, 1, points));
  const hsize_t chunk[2] = {side, side};
  const hid_t space = H5Screate_simple(2, dims, nullptr);
  const hid_t create = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(create, 2, chunk);
  H5Pset_fill_time(create, H5D_FILL_TIME_NEVER);
  // The chunk cache holds one row of tiles, so writing a block of rows narrower than a tile
  // does not rewrite its tiles from disk each time.
  const hid_t access = H5Pcreate(H5P_DATASET_ACCESS);
  const size_t row_of_tiles = static_cast<size_t>(side * dims[1] * sizeof(float));
  H5Pset_chunk_cache(access, 12421, row_of_tiles + (1u << 20), 1.0);
  dataset_ = H5Dcreate2(file_, "/geodesics", H5T_NATIVE_FLOAT, space, H5P_DEFAULT, create, access);
  H5Pclose(access);
  H5Pclose(create);
  H5Sclose(space);
  if (dataset_ < 0) fail(path, "cannot create the dataset");
}

std::unique_ptr<Hdf5GeodesicStore> Hdf5GeodesicStore::open(const std::string& path) {
  std::unique_ptr<Hdf5GeodesicStore> store(new Hdf5GeodesicStore());
  store->path_ = path;
  store->keep_ = true;
  store->file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (store->file_ < 0) fail(path, "cannot open");
  store->dataset_ = H5Dopen2(store->file_, "/geodesics", H5P_DEFAULT);
  if (store->dataset_ < 0) fail(path, "no dataset /geodesics");
  const hid_t space = H5Dget_space(store->dataset_);
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  if (rank != 2 || dims[0] != dims[1]) fail(path, "not a square 2-D dataset");
  store->points_ = static_cast<Eigen::Index>(dims[0]);
  return store;
}

Hdf5GeodesicStore::~Hdf5GeodesicStore() {
  if (dataset_ >= 0) H5Dclose(dataset_);
  if (file_ >= 0) H5Fclose(file_);
  if (!keep_ && !path_.empty()) std::remove(path_.c_str());
}

void Hdf5GeodesicStore::write_rows(Eigen::Index first, const GeodesicMatrix& rows) {
  if (first < 0 || rows.cols() != points_ || first + rows.rows() > points_) fail(path_, "rows outside the matrix");
  if (rows.rows() == 0) return;
  const hid_t file_space = select(dataset_, first, 0, rows.rows(), rows.cols());
  const hsize_t mem_dims[2] = {static_cast<hsize_t>(rows.rows()), static_cast<hsize_t>(rows.cols())};
  const hid_t mem_space = H5Screate_simple(2, mem_dims, nullptr);
  const herr_t status = H5Dwrite(dataset_, H5T_NATIVE_FLOAT, mem_space, file_space, H5P_DEFAULT, rows.data());
  H5Sclose(mem_space);
  H5Sclose(file_space);
  if (status < 0) fail(path_, "write of rows " + std::to_string(first) + ".. failed (disk full?)");
  written_ += 4.0 * static_cast<double>(rows.size());
}

void Hdf5GeodesicStore::read_block(Eigen::Index row0, Eigen::Index col0, GeodesicMatrix& out) const {
  if (row0 < 0 || col0 < 0 || row0 + out.rows() > points_ || col0 + out.cols() > points_) {
    fail(path_, "block outside the matrix");
  }
  if (out.size() == 0) return;
  const hid_t file_space = select(dataset_, row0, col0, out.rows(), out.cols());
  const hsize_t mem_dims[2] = {static_cast<hsize_t>(out.rows()), static_cast<hsize_t>(out.cols())};
  const hid_t mem_space = H5Screate_simple(2, mem_dims, nullptr);
  const herr_t status = H5Dread(dataset_, H5T_NATIVE_FLOAT, mem_space, file_space, H5P_DEFAULT, out.data());
  H5Sclose(mem_space);
  H5Sclose(file_space);
  if (status < 0) fail(path_, "read failed");
  read_ += 4.0 * static_cast<double>(out.size());
}

void Hdf5GeodesicStore::keep_with(const std::string& provenance) {
  if (dataset_ < 0) fail(path_, "the store is closed");
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, std::max<std::size_t>(1, provenance.size()));
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attribute = H5Acreate2(dataset_, "provenance", type, space, H5P_DEFAULT, H5P_DEFAULT);
  const std::string text = provenance.empty() ? std::string(1, '\0') : provenance;
  const bool written = attribute >= 0 && H5Awrite(attribute, type, text.data()) >= 0;
  if (attribute >= 0) H5Aclose(attribute);
  H5Sclose(space);
  H5Tclose(type);
  const bool closed = H5Dclose(std::exchange(dataset_, -1)) >= 0 && H5Fclose(std::exchange(file_, -1)) >= 0;
  keep_ = true;
  if (!written || !closed) fail(path_, "cannot write and close the kept file (disk full?)");
}

std::string Hdf5GeodesicStore::provenance() const {
  if (dataset_ < 0 || H5Aexists(dataset_, "provenance") <= 0) return "";
  const hid_t attribute = H5Aopen(dataset_, "provenance", H5P_DEFAULT);
  if (attribute < 0) return "";
  const hid_t type = H5Aget_type(attribute);
  std::string text;
  if (H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) <= 0 && H5Tget_size(type) <= (std::size_t{1} << 20)) {
    text.resize(H5Tget_size(type));
    if (H5Aread(attribute, type, text.data()) < 0) text.clear();
  }
  H5Tclose(type);
  H5Aclose(attribute);
  text.resize(std::strlen(text.c_str()));  // fixed-length strings may be NUL-padded
  return text;
}

}  // namespace mv::io
