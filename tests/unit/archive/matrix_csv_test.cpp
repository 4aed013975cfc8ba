// CSV matrices: exact round trip of doubles, the accepted spellings, and file:line errors.

#include "io/archive/matrix_csv.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "io/motion/parse_error.hpp"

namespace mv::io {
namespace {

namespace fs = std::filesystem;

std::string write_text(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(MV_TEST_TMP_DIR) / "matrix_csv";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string error_of(const std::string& path) {
  try {
    read_matrix_csv(path);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(MatrixCsv, RoundTripsDoublesExactly) {
  RowMatrixXd m(3, 4);
  m << 0.1, -1e-300, 1.0 / 3.0, 123456789.0, std::numeric_limits<double>::max(),
      std::numeric_limits<double>::denorm_min(), -0.0, 2.5, 1e22, -7, 0.30000000000000004, 1;
  const std::string path = write_text("round_trip.csv", "");
  write_matrix_csv(path, m);
  const RowMatrixXd back = read_matrix_csv(path);
  ASSERT_EQ(back.rows(), 3);
  ASSERT_EQ(back.cols(), 4);
  for (Eigen::Index i = 0; i < m.size(); ++i) EXPECT_EQ(back.data()[i], m.data()[i]);
  EXPECT_FALSE(fs::exists(path + ".partial"));
}

TEST(MatrixCsv, AcceptsSpacesCrlfBlankLinesAndWhitespaceSeparation) {
  const RowMatrixXd m = read_matrix_csv(write_text("spelling.csv", " 1, 2 ,+3\r\n\n4,5e0,-6\r\n"));
  RowMatrixXd expected(2, 3);
  expected << 1, 2, 3, 4, 5, -6;
  EXPECT_EQ(m, expected);
  EXPECT_EQ(read_matrix_csv(write_text("spaces.csv", "1 2\n3\t4\n")), (RowMatrixXd(2, 2) << 1, 2, 3, 4).finished());
}

TEST(MatrixCsv, ErrorsSayFileAndLine) {
  const std::string ragged = write_text("ragged.csv", "1,2,3\n\n4,5\n");
  EXPECT_EQ(error_of(ragged), ragged + ":3: expected 3 values (as on line 1), got 2");
  const std::string word = write_text("word.csv", "1,2\n3,abc\n");
  EXPECT_EQ(error_of(word), word + ":2: column 2: expected a finite number, got 'abc'");
  const std::string nan = write_text("nan.csv", "1,nan\n");
  EXPECT_EQ(error_of(nan), nan + ":1: column 2: expected a finite number, got 'nan'");
  const std::string empty_field = write_text("empty_field.csv", "1,,2\n");
  EXPECT_EQ(error_of(empty_field), empty_field + ":1: column 2: expected a finite number, got ''");
  const std::string empty = write_text("empty.csv", "\n\n");
  EXPECT_EQ(error_of(empty), empty + ":2: no rows: expected one point per line");
  EXPECT_EQ(error_of("/nonexistent/x.csv"), "/nonexistent/x.csv: cannot open file");
}

TEST(IndexCsv, ReadsIndicesAndRejectsTheRest) {
  EXPECT_EQ(read_index_csv(write_text("breaks.csv", "100\n250, 300\n\n")), (std::vector<long>{100, 250, 300}));
  EXPECT_TRUE(read_index_csv(write_text("no_breaks.csv", "")).empty());
  const std::string bad = write_text("bad_breaks.csv", "10\n-3\n");
  try {
    read_index_csv(bad);
    FAIL() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), bad + ":2: expected a non-negative integer index, got '-3'");
  }
}

}  // namespace
}  // namespace mv::io
