#pragma once
// A numeric 2-D HDF5 dataset as a matrix, through the HDF5 C API: the `isomap` command
// reads `file.h5:/path`, benchmarks and tests write their inputs. Independent of the
// archive's layout: any dataset of any integer or float type, converted to double.

#include <string>
#include <utility>

#include "io/archive/matrix_csv.hpp"

namespace mv::io {

/// Reads dataset `path` of `file`: 2-D [rows, cols] (1-D reads as one column). Throws
/// ArchiveError ("file:path: ...") when the file or dataset cannot be opened, it is not
/// numeric, has another rank, or holds a non-finite value.
RowMatrixXd read_matrix_dataset(const std::string& file, const std::string& path);

/// True when `file` opens as HDF5 and holds an object at `path`. Throws ArchiveError when
/// `file` exists and is not HDF5.
bool has_matrix_dataset(const std::string& file, const std::string& path);

/// What write_matrix_dataset does when the dataset is already in the file.
enum class ExistingDataset { refuse, replace };

/// Writes `matrix` as dataset `path` (intermediate groups created) of `file`, float64, or
/// float32 when `as_float32`. An existing HDF5 file keeps everything else it holds; an
/// existing dataset at `path` is refused or replaced (`existing`); a file that exists and is
/// not HDF5 is refused. The write is atomic: a copy of the file (or a new one) is written
/// beside it and renamed over it, so a failure or a kill leaves the file as it was.
/// Throws ArchiveError naming the file and dataset.
void write_matrix_dataset(const std::string& file, const std::string& path, const Eigen::Ref<const RowMatrixXd>& matrix,
                          bool as_float32 = false, ExistingDataset existing = ExistingDataset::refuse);

/// Splits "file.h5:/path/in/file" at the last ":/" into (file, "/path/in/file"); two
/// empty strings when `spec` names no dataset (no ":/" after a file name).
std::pair<std::string, std::string> split_dataset_spec(const std::string& spec);

}  // namespace mv::io
