#pragma once
// Plain numeric matrices as CSV: no header, one row per line, values separated by commas
// (spaces around them allowed), LF or CRLF. The `isomap` command reads its points and
// writes its embedding this way.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace mv::io {

/// Row-major, so a row (a point) is contiguous, as in engine/manifold.
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Reads a matrix ("-" = standard input); blank lines are skipped. Throws ParseError ("file:line: ...") for a file
/// that cannot be opened, a value that is not a finite number, a row whose width differs
/// from the first row's, or a file without rows.
RowMatrixXd read_matrix_csv(const std::string& file);

/// Reads non-negative integer indices, any number per line (commas or spaces between):
/// sequence breaks. Throws ParseError on anything else. An empty file gives no indices.
std::vector<long> read_index_csv(const std::string& file);

/// Writes the matrix with the shortest digits that read back to the same doubles ("-" =
/// standard output). Writes `file.partial` and renames it over `file`, so a reader never
/// sees half a file. Throws
/// ParseError (line 0) when the file cannot be written.
void write_matrix_csv(const std::string& file, const Eigen::Ref<const RowMatrixXd>& matrix);

}  // namespace mv::io
