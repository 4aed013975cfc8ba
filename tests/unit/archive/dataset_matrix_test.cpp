// HDF5 matrix datasets: round trip, float32 storage, conversion of other types (written
// with the raw HDF5 C API), and errors naming file and object.

#include "io/archive/dataset_matrix.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>

#include "io/archive/archive_error.hpp"

namespace mv::io {
namespace {

namespace fs = std::filesystem;

std::string temp_file(const std::string& name) {
  const fs::path dir = fs::path(MV_TEST_TMP_DIR) / "dataset_matrix";
  fs::create_directories(dir);
  return (dir / name).string();
}

TEST(DatasetMatrix, RoundTripsAndCreatesGroups) {
  RowMatrixXd m(3, 2);
  m << 1.0 / 3.0, -2, 1e-300, 4, 5, 6.25;
  const std::string file = temp_file("round_trip.h5");
  fs::remove(file);
  write_matrix_dataset(file, "/bench/points", m);
  EXPECT_EQ(read_matrix_dataset(file, "/bench/points"), m);
  write_matrix_dataset(file, "/p", m, /*as_float32=*/true);
  const RowMatrixXd f = read_matrix_dataset(file, "/p");
  EXPECT_EQ(f(0, 0), static_cast<double>(static_cast<float>(1.0 / 3.0)));
  EXPECT_EQ(f(2, 1), 6.25);
}

TEST(DatasetMatrix, ConvertsIntegersAndReadsOneDimensionalAsAColumn) {
  const std::string file = temp_file("int.h5");
  const hid_t f = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t dims[1] = {4};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t d = H5Dcreate2(f, "v", H5T_STD_I32LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const int values[4] = {3, -1, 4, 1};
  H5Dwrite(d, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
  H5Dclose(d);
  H5Sclose(space);
  H5Fclose(f);
  const RowMatrixXd m = read_matrix_dataset(file, "/v");
  ASSERT_EQ(m.rows(), 4);
  ASSERT_EQ(m.cols(), 1);
  EXPECT_EQ(m(1, 0), -1.0);
}

TEST(DatasetMatrix, ErrorsNameFileAndObject) {
  const std::string file = temp_file("errors.h5");
  write_matrix_dataset(file, "/points", RowMatrixXd::Zero(2, 2), false, ExistingDataset::replace);
  try {
    read_matrix_dataset(file, "/missing");
    FAIL();
  } catch (const ArchiveError& e) {
    EXPECT_EQ(std::string(e.what()), file + ":/missing: no such dataset");
  }
  EXPECT_THROW(read_matrix_dataset(temp_file("absent.h5"), "/points"), ArchiveError);
  RowMatrixXd bad = RowMatrixXd::Zero(3, 2);
  bad(1, 1) = std::nan("");
  write_matrix_dataset(file, "/points", bad, false, ExistingDataset::replace);
  try {
    read_matrix_dataset(file, "/points");
    FAIL();
  } catch (const ArchiveError& e) {
    EXPECT_EQ(std::string(e.what()), file + ":/points: row 1 holds a non-finite value");
  }
}

TEST(DatasetMatrix, AddsToAFileAndReplacesOnlyWhenAsked) {
  const std::string file = temp_file("adds.h5");
  fs::remove(file);
  write_matrix_dataset(file, "/keep", RowMatrixXd::Constant(1, 3, 2.0));
  write_matrix_dataset(file, "/g/new", RowMatrixXd::Constant(2, 1, 5.0));
  EXPECT_EQ(read_matrix_dataset(file, "/keep"), RowMatrixXd::Constant(1, 3, 2.0));
  EXPECT_EQ(read_matrix_dataset(file, "/g/new"), RowMatrixXd::Constant(2, 1, 5.0));
  EXPECT_TRUE(has_matrix_dataset(file, "/g/new"));
  EXPECT_FALSE(has_matrix_dataset(file, "/g/other"));

  const std::uintmax_t size = fs::file_size(file);
  try {
    write_matrix_dataset(file, "/keep", RowMatrixXd::Zero(1, 1));
    FAIL();
  } catch (const ArchiveError& e) {
    EXPECT_EQ(std::string(e.what()), file + ":/keep: exists; not replaced (--force replaces it)");
  }
  EXPECT_EQ(fs::file_size(file), size);
  EXPECT_EQ(read_matrix_dataset(file, "/keep"), RowMatrixXd::Constant(1, 3, 2.0));
  EXPECT_FALSE(fs::exists(file + ".partial"));

  write_matrix_dataset(file, "/keep", RowMatrixXd::Zero(1, 1), false, ExistingDataset::replace);
  EXPECT_EQ(read_matrix_dataset(file, "/keep"), RowMatrixXd::Zero(1, 1));
  EXPECT_EQ(read_matrix_dataset(file, "/g/new"), RowMatrixXd::Constant(2, 1, 5.0));

  const std::string text = temp_file("text.h5");
  { std::ofstream(text) << "not hdf5"; }
  EXPECT_THROW(write_matrix_dataset(text, "/p", RowMatrixXd::Zero(1, 1), false, ExistingDataset::replace),
               ArchiveError);
  EXPECT_EQ(fs::file_size(text), 8u);
}

TEST(DatasetMatrix, SplitsDatasetSpecs) {
  EXPECT_EQ(split_dataset_spec("a/b.h5:/points"), std::make_pair(std::string("a/b.h5"), std::string("/points")));
  EXPECT_EQ(split_dataset_spec("x.h5:/g/d"), std::make_pair(std::string("x.h5"), std::string("/g/d")));
  EXPECT_EQ(split_dataset_spec("points.csv"), std::make_pair(std::string(), std::string()));
}

}  // namespace
}  // namespace mv::io
