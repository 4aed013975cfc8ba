#include "io/archive/dataset_matrix.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "engine/numeric/finite.hpp"
#include "engine/numeric/huge_pages.hpp"
#include "io/archive/archive_error.hpp"
#include "io/archive/internal/hdf5_handle.hpp"
#include "io/archive/internal/storage_bound.hpp"

namespace mv::io {

namespace {

using internal::Handle;

/// Silences HDF5's automatic error printing while in scope (errors become exceptions).
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

}  // namespace

std::pair<std::string, std::string> split_dataset_spec(const std::string& spec) {
  const size_t at = spec.rfind(":/");
  if (at == std::string::npos || at == 0) return {};
  return {spec.substr(0, at), spec.substr(at + 1)};
}

RowMatrixXd read_matrix_dataset(const std::string& file, const std::string& path) {
  const QuietErrors quiet;
  const Handle f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) throw ArchiveError(file, "", "cannot open as an HDF5 file");
  if (H5Lexists(f.get(), path.c_str(), H5P_DEFAULT) <= 0) {
    throw ArchiveError(file, path, "no such dataset");
  }
  const Handle d(H5Dopen2(f.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) throw ArchiveError(file, path, "cannot open as a dataset");
  const Handle type(H5Dget_type(d.get()), H5Tclose);
  const H5T_class_t type_class = H5Tget_class(type.get());
  if (type_class != H5T_FLOAT && type_class != H5T_INTEGER) {
    throw ArchiveError(file, path, "not a numeric dataset (expected integers or floats)");
  }
  const Handle space(H5Dget_space(d.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank != 1 && rank != 2) {
    throw ArchiveError(file, path, "rank " + std::to_string(rank) + "; expected a 2-D [points, dims] dataset");
  }
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  const std::size_t claimed = internal::saturated_bytes(std::span<const hsize_t>(dims, 2), sizeof(double));
  const std::size_t stored = static_cast<std::size_t>(H5Dget_storage_size(d.get()));
  if (claimed == std::numeric_limits<std::size_t>::max() || !internal::storage_can_hold(stored, claimed)) {
    throw ArchiveError(file, path,
                       "the shape " + std::to_string(dims[0]) + " x " + std::to_string(dims[1]) +
                           " claims more than the " + std::to_string(stored) + " bytes stored (damaged?)");
  }
  RowMatrixXd m(static_cast<Eigen::Index>(dims[0]), static_cast<Eigen::Index>(dims[1]));
  numeric::advise_huge_pages(m.data(), sizeof(double) * static_cast<size_t>(m.size()));
  if (m.size() > 0 && H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, m.data()) < 0) {
    throw ArchiveError(file, path, "cannot read dataset");
  }
  if (const size_t at = numeric::first_non_finite(m.data(), static_cast<size_t>(m.size()));
      at != static_cast<size_t>(m.size())) {
    throw ArchiveError(file, path,
                       "row " + std::to_string(at / static_cast<size_t>(m.cols())) + " holds a non-finite value");
  }
  return m;
}

bool has_matrix_dataset(const std::string& file, const std::string& path) {
  const QuietErrors quiet;
  if (H5Fis_hdf5(file.c_str()) <= 0) throw ArchiveError(file, "", "exists and is not an HDF5 file; not overwritten");
  const Handle f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) throw ArchiveError(file, "", "cannot open HDF5 file");
  return H5Lexists(f.get(), path.c_str(), H5P_DEFAULT) > 0;
}

void write_matrix_dataset(const std::string& file, const std::string& path, const Eigen::Ref<const RowMatrixXd>& matrix,
                          bool as_float32, ExistingDataset existing) {
  namespace fs = std::filesystem;
  const QuietErrors quiet;
  const std::string partial = file + ".partial";
  std::error_code error;
  const bool exists = fs::exists(file, error);
  if (exists && H5Fis_hdf5(file.c_str()) <= 0) {
    throw ArchiveError(file, "", "exists and is not an HDF5 file; not overwritten");
  }
  const auto fail = [&](const std::string& what) {
    fs::remove(partial, error);
    throw ArchiveError(file, path, what);
  };
  {
    if (exists && !fs::copy_file(file, partial, fs::copy_options::overwrite_existing, error)) {
      fail("cannot copy to " + partial + ": " + error.message());
    }
    const Handle f(exists ? H5Fopen(partial.c_str(), H5F_ACC_RDWR, H5P_DEFAULT)
                          : H5Fcreate(partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                   H5Fclose);
    if (!f.valid()) fail(exists ? "cannot open a copy for writing" : "cannot create HDF5 file");
    if (H5Lexists(f.get(), path.c_str(), H5P_DEFAULT) > 0) {
      if (existing == ExistingDataset::refuse) fail("exists; not replaced (--force replaces it)");
      if (H5Ldelete(f.get(), path.c_str(), H5P_DEFAULT) < 0) fail("cannot remove the dataset it replaces");
    }
    const hsize_t dims[2] = {static_cast<hsize_t>(matrix.rows()), static_cast<hsize_t>(matrix.cols())};
    const Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose);
    const Handle links(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    H5Pset_create_intermediate_group(links.get(), 1);
    const hid_t file_type = as_float32 ? H5T_IEEE_F32LE : H5T_IEEE_F64LE;
    const Handle d(H5Dcreate2(f.get(), path.c_str(), file_type, space.get(), links.get(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Dclose);
    if (!d.valid()) fail("cannot create dataset");
    // Rows may have padding (a Ref to a block): copy only then.
    RowMatrixXd copy;
    const double* data = matrix.data();
    if (matrix.outerStride() != matrix.cols()) {
      copy = matrix;
      data = copy.data();
    }
    if (matrix.size() > 0 && H5Dwrite(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
      fail("cannot write dataset");
    }
    if (H5Fflush(f.get(), H5F_SCOPE_GLOBAL) < 0) fail("cannot flush");
  }
  // On disk before it takes the file's name, so a crash leaves the old file or the new one.
  const int descriptor = ::open(partial.c_str(), O_RDONLY);
  const bool synced = descriptor >= 0 && ::fsync(descriptor) == 0;
  if (descriptor >= 0) ::close(descriptor);
  if (!synced) fail("cannot sync " + partial + " to disk");
  fs::rename(partial, file, error);
  if (error) fail("cannot rename " + partial + " over it: " + error.message());
}

}  // namespace mv::io
