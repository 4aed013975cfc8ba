#include "io/archive/geodesic_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>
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
  if (H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) <= 0 &&
      H5Tget_size(type) <= (std::size_t{1} << 20)) {
    text.resize(H5Tget_size(type));
    if (H5Aread(attribute, type, text.data()) < 0) text.clear();
  }
  H5Tclose(type);
  H5Aclose(attribute);
  text.resize(std::strlen(text.c_str()));  // fixed-length strings may be NUL-padded
  return text;
}

namespace {

template <class T>
bool write_vector(hid_t file, const char* path, hid_t type, const std::vector<T>& values) {
  const hsize_t size[1] = {static_cast<hsize_t>(values.size())};
  const hid_t space = H5Screate_simple(1, size, nullptr);
  const hid_t dataset = H5Dcreate2(file, path, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const bool ok =
      dataset >= 0 && (values.empty() || H5Dwrite(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
  if (dataset >= 0) H5Dclose(dataset);
  H5Sclose(space);
  return ok;
}

// At most `limit` values: a damaged or foreign file must not make us allocate its claim.
template <class T>
std::optional<std::vector<T>> read_vector(hid_t file, const char* path, hid_t type, std::size_t limit) {
  if (H5Lexists(file, path, H5P_DEFAULT) <= 0) return std::nullopt;
  const hid_t dataset = H5Dopen2(file, path, H5P_DEFAULT);
  if (dataset < 0) return std::nullopt;
  const hid_t space = H5Dget_space(dataset);
  hsize_t size[1] = {0};
  std::optional<std::vector<T>> out;
  if (H5Sget_simple_extent_ndims(space) == 1 && H5Sget_simple_extent_dims(space, size, nullptr) == 1 &&
      size[0] <= limit) {
    std::vector<T> values(static_cast<std::size_t>(size[0]));
    if (values.empty() || H5Dread(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0)
      out = std::move(values);
  }
  H5Sclose(space);
  H5Dclose(dataset);
  return out;
}

}  // namespace

void Hdf5GeodesicStore::write_graph(const NeighborhoodGraph& graph) {
  if (file_ < 0) fail(path_, "the store is closed");
  if (graph.vertex_count() != points_) fail(path_, "a graph of " + std::to_string(graph.vertex_count()) + " vertices");
  const hid_t group = H5Gcreate2(file_, "/graph", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (group < 0) fail(path_, "cannot create /graph");
  H5Gclose(group);
  static_assert(sizeof(Eigen::Index) == sizeof(std::int64_t));
  if (!write_vector(file_, "/graph/row_offsets", H5T_NATIVE_INT64, graph.row_offsets) ||
      !write_vector(file_, "/graph/columns", H5T_NATIVE_INT64, graph.columns) ||
      !write_vector(file_, "/graph/weights", H5T_NATIVE_DOUBLE, graph.weights)) {
    fail(path_, "cannot write the graph (disk full?)");
  }
}

std::optional<NeighborhoodGraph> Hdf5GeodesicStore::read_graph() const {
  if (file_ < 0) return std::nullopt;
  // A neighbourhood graph has a few dozen edges per vertex at most; more is not ours.
  const std::size_t edges_limit = static_cast<std::size_t>(points_) * 1024;
  auto offsets =
      read_vector<Eigen::Index>(file_, "/graph/row_offsets", H5T_NATIVE_INT64, static_cast<std::size_t>(points_) + 1);
  auto columns = read_vector<Eigen::Index>(file_, "/graph/columns", H5T_NATIVE_INT64, edges_limit);
  auto weights = read_vector<double>(file_, "/graph/weights", H5T_NATIVE_DOUBLE, edges_limit);
  if (!offsets || !columns || !weights || offsets->size() != static_cast<std::size_t>(points_) + 1 ||
      columns->size() != weights->size() || offsets->front() != 0 ||
      offsets->back() != static_cast<Eigen::Index>(columns->size()) ||
      !std::is_sorted(offsets->begin(), offsets->end()) ||
      std::any_of(columns->begin(), columns->end(), [&](Eigen::Index c) { return c < 0 || c >= points_; })) {
    return std::nullopt;
  }
  NeighborhoodGraph graph;
  graph.row_offsets = std::move(*offsets);
  graph.columns = std::move(*columns);
  graph.weights = std::move(*weights);
  return graph;
}

}  // namespace mv::io
