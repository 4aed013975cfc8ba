// verify_archive (inspect --verify): a full read that names every damaged dataset and
// keeps reading the rest. Damage is made by flipping bytes inside a chunk whose address
// HDF5 itself reports, so the test does not depend on the file layout.

#include "io/archive/archive_verify.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/archive/archive.hpp"
#include "io/motion/bvh.hpp"
#include "tests/support/fresh_dir.hpp"
#include "tests/support/unwritten_dataset.hpp"

namespace mv::io {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) { return test::fresh_dir("archive_verify", name); }

StreamSource source_for(const std::string& name) {
  return {.source_path = name,
          .source_sha256 = std::string(64, 'b'),
          .ingested_at = "2024-05-01T12:00:00Z",
          .tool_version = "motionvocab test"};
}

// Two sessions of real capture (compressed, chunked frames) and a compressed generic array.
void write_two_sessions(const fs::path& path) {
  ArchiveWriter writer(path.string(), "motionvocab test");
  writer.create_session("a");
  writer.add_stream("a", "t", read_bvh(std::string(MV_SAMPLE_DATA_DIR) + "/05_01.bvh"), source_for("a"));
  writer.create_session("b");
  writer.add_stream("b", "t", read_bvh(std::string(MV_SAMPLE_DATA_DIR) + "/cmu-13_26.bvh"), source_for("b"));
  std::vector<double> values(3000 * 4);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<double>(i % 97) * 0.25;
  writer.create_group("/extra");
  ArrayOptions options;
  options.axes = "row,col";
  writer.write_array<double>("/extra/values", {3000, 4}, values, options);
  writer.commit();
}

// File address and size of chunk `index` of a chunked dataset.
std::pair<haddr_t, hsize_t> chunk_location(const fs::path& path, const std::string& dataset, hsize_t index) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(file, dataset.c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  hsize_t offset[3] = {0, 0, 0};
  unsigned mask = 0;
  haddr_t address = 0;
  hsize_t size = 0;
  const herr_t status = H5Dget_chunk_info(d, space, index, offset, &mask, &address, &size);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(file);
  EXPECT_GE(status, 0) << dataset;
  return {address, size};
}

void flip_bytes(const fs::path& path, std::uint64_t at, int count) {
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  for (int i = 0; i < count; ++i) {
    char byte = 0;
    file.seekg(static_cast<std::streamoff>(at + i));
    file.read(&byte, 1);
    byte = static_cast<char>(~byte);
    file.seekp(static_cast<std::streamoff>(at + i));
    file.write(&byte, 1);
  }
}

// Datasets in the file, counted independently of verify_archive (H5Ovisit).
std::size_t count_datasets(const fs::path& path) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  std::size_t count = 0;
  H5Ovisit2(
      file, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t, const char*, const H5O_info_t* info, void* data) -> herr_t {
        if (info->type == H5O_TYPE_DATASET) ++*static_cast<std::size_t*>(data);
        return 0;
      },
      &count, H5O_INFO_BASIC);
  H5Fclose(file);
  return count;
}

TEST(ArchiveVerify, IntactArchiveReadsEveryDataset) {
  const fs::path path = fresh_dir("intact") / "a.h5";
  write_two_sessions(path);
  const ArchiveVerification result = verify_archive(path.string());
  EXPECT_TRUE(result.damaged.empty()) << result.damaged.front().path << ": " << result.damaged.front().error;
  EXPECT_EQ(result.datasets_ok, count_datasets(path));
  // At least the two frame matrices and the generic array, as float32 / float64.
  EXPECT_GE(result.bytes_read, (599u * 132 + 3029u * 96) * 4 + 3000u * 4 * 8);
}

TEST(ArchiveVerify, FlippedChunkIsNamedAndTheOtherSessionsStayReadable) {
  const fs::path path = fresh_dir("flipped") / "a.h5";
  write_two_sessions(path);
  // Closed before the file is opened again below (HDF5 refuses a second open with other
  // close-degree properties while the first is open).
  const Motion a_before = ArchiveReader(path.string()).read_motion("a", "t");
  // Session b's frames span several chunks (HDF5 1.10 cannot locate the chunk of a
  // single-chunk dataset through H5Dget_chunk_info).
  const std::string damaged = "/sessions/b/streams/t/frames";
  const auto [address, size] = chunk_location(path, damaged, 0);
  ASSERT_GT(size, 64u);
  flip_bytes(path, address + size / 2, 4);

  const ArchiveVerification result = verify_archive(path.string());
  ASSERT_EQ(result.damaged.size(), 1u);
  EXPECT_EQ(result.damaged[0].path, damaged);
  EXPECT_EQ(result.datasets_ok + 1, count_datasets(path));

  // The stage-facing reads: the damaged stream fails naming its dataset; the rest reads.
  const ArchiveReader reader(path.string());
  EXPECT_EQ(reader.session_names(), (std::vector<std::string>{"a", "b"}));
  try {
    reader.read_motion("b", "t");
    FAIL() << "a damaged chunk must not read back";
  } catch (const ArchiveError& e) {
    EXPECT_NE(std::string(e.what()).find(damaged), std::string::npos) << e.what();
  }
  const Motion a_after = reader.read_motion("a", "t");
  EXPECT_EQ(a_after.frames, a_before.frames);
  EXPECT_EQ(reader.read_array<double>("/extra/values").values.size(), 3000u * 4);
}

TEST(ArchiveVerify, EveryDamagedDatasetIsNamed) {
  const fs::path path = fresh_dir("two_damaged") / "a.h5";
  write_two_sessions(path);
  const std::vector<std::string> targets = {"/extra/values", "/sessions/b/streams/t/frames"};
  for (const std::string& target : targets) {
    const auto [address, size] = chunk_location(path, target, 0);
    flip_bytes(path, address + size / 3, 2);
  }
  const ArchiveVerification result = verify_archive(path.string());
  ASSERT_EQ(result.damaged.size(), 2u);
  EXPECT_EQ(result.damaged[0].path, targets[0]);  // link-name order
  EXPECT_EQ(result.damaged[1].path, targets[1]);
  EXPECT_NE(result.damaged[0].error.find("HDF5"), std::string::npos) << result.damaged[0].error;
}

TEST(ArchiveVerify, VariableLengthDatasetIsReportedNotRead) {
  const fs::path path = fresh_dir("vlen") / "a.h5";
  write_two_sessions(path);
  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    const hsize_t one = 1;
    const hid_t space = H5Screate_simple(1, &one, nullptr);
    const hid_t d = H5Dcreate2(file, "/extra/names", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const char* text[] = {"old style"};
    EXPECT_GE(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text), 0);
    H5Dclose(d);
    H5Sclose(space);
    H5Tclose(type);
    H5Fclose(file);
  }
  const ArchiveVerification result = verify_archive(path.string());
  ASSERT_EQ(result.damaged.size(), 1u);
  EXPECT_EQ(result.damaged[0].path, "/extra/names");
  EXPECT_NE(result.damaged[0].error.find("variable-length data is not read"), std::string::npos)
      << result.damaged[0].error;
  EXPECT_EQ(result.datasets_ok + 1, count_datasets(path));
}

// A shape that claims 2^40 rows with nothing stored (a damaged dataspace): reading it row
// block by row block would take hours of fill values; it is reported instead.
TEST(ArchiveVerify, ShapeClaimingMoreThanItStoresIsReportedNotRead) {
  const fs::path path = fresh_dir("huge_shape") / "a.h5";
  write_two_sessions(path);
  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    test::create_unwritten_dataset(file, "/extra/huge", H5T_NATIVE_DOUBLE, {hsize_t{1} << 40, 2}, {4096, 2});
    H5Fclose(file);
  }
  const ArchiveVerification result = verify_archive(path.string());
  ASSERT_EQ(result.damaged.size(), 1u);
  EXPECT_EQ(result.damaged[0].path, "/extra/huge");
  EXPECT_NE(result.damaged[0].error.find("claims 17592186044416 bytes but 0 are stored"), std::string::npos)
      << result.damaged[0].error;
  EXPECT_EQ(result.datasets_ok + 1, count_datasets(path));
}

// HDF5 1.10.8 segfaults walking this file's damaged dense group (found by archive_fuzz):
// the crash is reported at "/", and verify itself survives it.
TEST(ArchiveVerify, AWalkThatCrashesHdf5IsReportedNotFatal) {
  const ArchiveVerification result =
      verify_archive(std::string(MV_TEST_DATA_DIR) + "/fuzz-regressions/archive-verify-segv-H5B2_open.h5");
  ASSERT_FALSE(result.damaged.empty());
  EXPECT_EQ(result.damaged.front().path, "/");
  EXPECT_NE(result.damaged.front().error.find("the walk crashed HDF5: killed by signal"), std::string::npos)
      << result.damaged.front().error;
}

TEST(ArchiveVerify, NotHdf5IsAnArchiveError) {
  const fs::path path = fresh_dir("garbage") / "a.h5";
  std::ofstream(path) << "not an archive\n";
  EXPECT_THROW(verify_archive(path.string()), ArchiveError);
}

}  // namespace
}  // namespace mv::io
