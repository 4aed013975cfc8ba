// Objects in an archive that this code did not write. Strings (format_version 2): stored
// fixed-length and read back exactly; variable-length strings, and string types that claim
// absurd sizes, refused before anything is read, naming the file and the object. Numeric
// datasets whose shape claims more than their storage could hold: refused before
// allocating. The foreign objects are made through the raw HDF5 C API.

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "io/archive/archive.hpp"
#include "tests/support/fresh_dir.hpp"
#include "tests/support/unwritten_dataset.hpp"

namespace mv::io {
namespace {

namespace fs = std::filesystem;

constexpr char kTool[] = "motionvocab test";

fs::path fresh_dir(const std::string& name) { return test::fresh_dir("archive_strings", name); }

// Opens `path` read-write for the raw API, runs `edit`, closes.
void edit_raw(const fs::path& path, const std::function<void(hid_t)>& edit) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  edit(file);
  ASSERT_GE(H5Fclose(file), 0);
}

hid_t variable_string_type() {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  return type;
}

// Replaces (or adds) a scalar variable-length string attribute, as format_version 1 wrote them.
void put_variable_attribute(hid_t file, const std::string& object, const std::string& name, const char* text) {
  if (H5Aexists_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT) > 0) {
    H5Adelete_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT);
  }
  const hid_t type = variable_string_type();
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attribute =
      H5Acreate_by_name(file, object.c_str(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(H5Awrite(attribute, type, &text), 0);
  H5Aclose(attribute);
  H5Sclose(space);
  H5Tclose(type);
}

// A one-session archive (session "s", stream "t") written by this code.
fs::path small_archive(const std::string& name) {
  const fs::path path = fresh_dir(name) / "a.h5";
  Skeleton skeleton;
  Joint root;
  root.name = "root";
  root.channels = {ChannelType::Xposition, ChannelType::Zrotation};
  skeleton.joints.push_back(root);
  Motion motion;
  motion.skeleton = skeleton;
  motion.frame_time_s = 0.01;
  motion.frames = Eigen::MatrixXf::Ones(3, 2);
  ArchiveWriter writer(path.string(), kTool);
  writer.create_session("s", "notes");
  writer.add_stream("s", "t", motion,
                    {.source_path = "t.bvh",
                     .source_sha256 = std::string(64, 'a'),
                     .ingested_at = "2024-05-01T12:00:00Z",
                     .tool_version = kTool});
  writer.commit();
  return path;
}

// Expects `read` to throw an ArchiveError whose message holds every one of `parts`.
void expect_refused(const std::function<void()>& read, const std::vector<std::string>& parts) {
  try {
    read();
    FAIL() << "expected an ArchiveError";
  } catch (const ArchiveError& e) {
    for (const std::string& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(ArchiveStrings, RoundTripExactlyIncludingEmptyUtf8AndLong) {
  const fs::path path = fresh_dir("round_trip") / "a.h5";
  const std::vector<std::string> values = {"", "a", "Grüße, 東京", std::string(300, 'x'), ""};
  // Over 64 KiB: more than fits in a compact attribute.
  const std::string long_text(200000, 'y');
  {
    ArchiveWriter writer(path.string(), kTool);
    writer.create_group("/extra");
    writer.write_strings("/extra/values", values, "value");
    writer.write_strings("/extra/none", {}, "value");
    writer.write_strings("/extra/empty", {""}, "value");
    writer.write_attribute<std::string>("/extra", "long", long_text);
    writer.write_attribute<std::string>("/extra", "empty", "");
    writer.commit();
  }
  const ArchiveReader reader(path.string());
  EXPECT_EQ(reader.read_strings("/extra/values"), values);
  EXPECT_TRUE(reader.read_strings("/extra/none").empty());
  EXPECT_EQ(reader.read_strings("/extra/empty"), std::vector<std::string>{""});
  EXPECT_EQ(reader.read_attribute<std::string>("/extra", "long"), long_text);
  EXPECT_EQ(reader.read_attribute<std::string>("/extra", "empty"), "");
}

TEST(ArchiveStrings, Version1ArchiveAsksForReingest) {
  const fs::path path = small_archive("version1");
  edit_raw(path, [](hid_t file) {
    put_variable_attribute(file, "/", "format", "motionvocab-archive");
    const long long one = 1;
    const hid_t attribute = H5Aopen_by_name(file, "/", "format_version", H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Awrite(attribute, H5T_NATIVE_LLONG, &one), 0);
    H5Aclose(attribute);
  });
  const std::vector<std::string> parts = {path.string(), "format_version 1", "re-ingest"};
  expect_refused([&] { ArchiveReader reader(path.string()); }, parts);
  expect_refused([&] { ArchiveWriter writer(path.string(), kTool); }, parts);
}

TEST(ArchiveStrings, VariableLengthAttributeIsRefusedNamingIt) {
  const fs::path path = small_archive("vlen_attribute");
  edit_raw(path, [](hid_t file) { put_variable_attribute(file, "/sessions/s", "notes", "old style"); });
  const ArchiveReader reader(path.string());
  expect_refused([&] { (void)reader.session("s"); },
                 {path.string() + ":/sessions/s:", "attribute 'notes'", "variable-length strings are not read"});
}

TEST(ArchiveStrings, VariableLengthDatasetIsRefusedNamingIt) {
  const std::string names = "/sessions/s/streams/t/skeleton/names";
  const fs::path path = small_archive("vlen_dataset");
  edit_raw(path, [&](hid_t file) {
    H5Ldelete(file, names.c_str(), H5P_DEFAULT);
    const hid_t type = variable_string_type();
    const hsize_t one = 1;
    const hid_t space = H5Screate_simple(1, &one, nullptr);
    const hid_t dataset = H5Dcreate2(file, names.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const char* root[] = {"root"};
    EXPECT_GE(H5Dwrite(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, root), 0);
    H5Dclose(dataset);
    H5Sclose(space);
    H5Tclose(type);
  });
  const ArchiveReader reader(path.string());
  expect_refused([&] { (void)reader.read_motion("s", "t"); },
                 {path.string() + ":" + names + ":", "expected a fixed-length string"});
}

TEST(ArchiveStrings, AbsurdStringSizeIsRefusedBeforeAllocating) {
  const fs::path path = small_archive("huge");
  edit_raw(path, [](hid_t file) {
    // 100 strings of 1 MiB each, never written (no storage is allocated for them).
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, std::size_t{1} << 20);
    const hsize_t count = 100;
    const hid_t space = H5Screate_simple(1, &count, nullptr);
    H5Dclose(H5Dcreate2(file, "/huge", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Sclose(space);
    H5Tclose(type);
  });
  const ArchiveReader reader(path.string());
  expect_refused([&] { (void)reader.read_strings("/huge"); }, {path.string() + ":/huge:", "64 MiB"});
}

// A chunked dataset of 2^31 doubles (16 GiB) with no chunk written: a damaged dataspace
// looks like this. The reader must refuse it by its storage, not try to allocate it.
TEST(ArchiveShapes, ShapeClaimingMoreThanItStoresIsRefusedBeforeAllocating) {
  const fs::path path = small_archive("huge_numeric");
  edit_raw(path, [](hid_t file) {
    test::create_unwritten_dataset(file, "/huge", H5T_NATIVE_DOUBLE, {hsize_t{1} << 21, hsize_t{1} << 10},
                                   {1024, 1024});
  });
  const ArchiveReader reader(path.string());
  expect_refused([&] { (void)reader.read_array<double>("/huge"); },
                 {path.string() + ":/huge:", "claims 17179869184 bytes but stores 0"});
}

// A shape whose size in bytes wraps around 64 bits (2^33 × 2^30 floats): without a
// checked product the buffer would be sized from the wrapped count.
TEST(ArchiveShapes, ShapeWhoseSizeOverflowsIsRefused) {
  const fs::path path = small_archive("overflow");
  edit_raw(path, [](hid_t file) {
    test::create_unwritten_dataset(file, "/wraps", H5T_NATIVE_FLOAT, {hsize_t{1} << 33, hsize_t{1} << 30}, {1, 1024});
  });
  const ArchiveReader reader(path.string());
  expect_refused([&] { (void)reader.read_array<float>("/wraps"); }, {path.string() + ":/wraps:", "too large to hold"});
}

// A dataset that stores what it claims is read (the bound is not a size limit).
TEST(ArchiveShapes, LargeDatasetThatStoresItsBytesIsRead) {
  const fs::path path = small_archive("large_ok");
  std::vector<double> values(std::size_t{1} << 20);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<double>(i % 977) * 0.5;
  {
    ArchiveWriter writer(path.string(), kTool);
    writer.write_array<double>("/large", {values.size() / 4, 4}, std::span<const double>(values), ArrayOptions{});
    writer.commit();
  }
  const ArchiveReader reader(path.string());
  const ArrayData<double> read = reader.read_array<double>("/large");
  EXPECT_EQ(read.shape, (std::vector<std::size_t>{values.size() / 4, 4}));
  EXPECT_EQ(read.values, values);
}

}  // namespace
}  // namespace mv::io
