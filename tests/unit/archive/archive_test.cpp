// The HDF5 archive: exact round trip of a designed Motion, the on-disk layout checked
// through the raw HDF5 C API (not through the reader under test), and crash safety:
// the writer lock, uncommitted writes leaving the archive byte-identical, stale partials.

#include "io/archive/archive.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "io/archive/archive_layout.hpp"
#include "io/archive/internal/hdf5_file.hpp"
#include "tests/support/fresh_dir.hpp"

namespace mv::io {
namespace {

namespace fs = std::filesystem;

constexpr char kTool[] = "motionvocab test";

fs::path fresh_dir(const std::string& name) { return test::fresh_dir("archive", name); }

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

Joint make_joint(std::string name, int parent, Eigen::Vector3d offset, std::vector<ChannelType> channels) {
  Joint joint;
  joint.name = std::move(name);
  joint.parent = parent;
  joint.offset = offset;
  joint.channels = std::move(channels);
  return joint;
}

// An ASF-style figure: non-identity axes, end sites, a joint without channels, a position
// channel on a non-root joint, mixed rotation orders, and a length unit.
Motion designed_motion(int frames = 7) {
  using C = ChannelType;
  Skeleton skeleton;
  skeleton.joints.push_back(
      make_joint("root", -1, {0.0, 0.0, 0.0},
                 {C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Yrotation, C::Xrotation}));
  skeleton.joints.push_back(
      make_joint("lowerback", 0, {0.1, 1.0 / 3.0, -0.2}, {C::Xrotation, C::Yrotation, C::Zrotation}));
  skeleton.joints.back().axis =
      (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  skeleton.joints.push_back(make_joint("lhumerus", 1, {2.0, 0.0, std::sqrt(2.0)}, {C::Yposition, C::Zrotation}));
  skeleton.joints.back().axis = Eigen::AngleAxisd(M_PI / 7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  skeleton.joints.back().end_site = Eigen::Vector3d(0.0, -7.25, 1e-300);
  skeleton.joints.push_back(make_joint("lfingers", 2, {0.0, -1.0, 0.0}, {}));
  skeleton.joints.back().end_site = Eigen::Vector3d(0.5, 0.25, -0.125);
  skeleton.joints.push_back(make_joint("rfemur", 0, {-1.0, -2.0, 0.5}, {C::Zrotation, C::Xrotation}));
  skeleton.joints.back().end_site = Eigen::Vector3d(0.0, -17.0, 0.0);
  int column = 0;
  for (Joint& joint : skeleton.joints) {
    joint.first_channel = column;
    column += static_cast<int>(joint.channels.size());
  }
  skeleton.metres_per_unit = 0.0254 / 0.45;
  Motion motion;
  motion.skeleton = skeleton;
  motion.frame_time_s = 1.0 / 120.0;
  motion.frames.resize(frames, column);
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < column; ++c) motion.frames(f, c) = std::sin(0.37f * f + 1.3f * c) * 180.0f;
  }
  motion.frames(0, 0) = -0.0f;
  motion.frames(0, 1) = std::numeric_limits<float>::denorm_min();
  motion.frames(0, 2) = std::numeric_limits<float>::max();
  return motion;
}

StreamSource source_for(const std::string& name) {
  return {.source_path = "/data/" + name + ".amc",
          .source_sha256 = std::string(64, 'a'),
          .ingested_at = "2024-05-01T12:00:00Z",
          .tool_version = "motionvocab 9.9.9"};
}

// Writes `sessions` sessions of one stream each and commits.
void write_archive(const fs::path& path, int sessions, int first = 0) {
  ArchiveWriter writer(path.string(), kTool);
  for (int s = first; s < first + sessions; ++s) {
    const std::string name = std::string("s").append(std::to_string(s));
    writer.create_session(name, std::string("notes of ").append(name));
    writer.add_stream(name, "t", designed_motion(5 + s), source_for(name));
  }
  writer.commit();
}

// ---- Raw HDF5 helpers: an independent path to what is on disk. ----

struct RawFile {
  hid_t id;
  explicit RawFile(const fs::path& path) : id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~RawFile() { H5Fclose(id); }
};

// Strings are stored fixed-length, UTF-8, null-padded (io/archive/internal/fixed_strings.hpp).
std::string raw_string_attribute(hid_t file, const std::string& object, const std::string& name) {
  const hid_t attribute = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(attribute, 0) << object << " @" << name;
  const hid_t type = H5Aget_type(attribute);
  EXPECT_EQ(H5Tget_class(type), H5T_STRING);
  EXPECT_EQ(H5Tis_variable_str(type), 0) << object << " @" << name;
  EXPECT_EQ(H5Tget_cset(type), H5T_CSET_UTF8);
  EXPECT_EQ(H5Tget_strpad(type), H5T_STR_NULLPAD);
  std::string value(H5Tget_size(type), '\0');
  EXPECT_GE(H5Aread(attribute, type, value.data()), 0);
  value.resize(std::strlen(value.c_str()));
  H5Tclose(type);
  H5Aclose(attribute);
  return value;
}

double raw_double_attribute(hid_t file, const std::string& object, const std::string& name) {
  const hid_t attribute = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  double value = std::nan("");
  EXPECT_GE(H5Aread(attribute, H5T_NATIVE_DOUBLE, &value), 0) << object << " @" << name;
  H5Aclose(attribute);
  return value;
}

long long raw_int_attribute(hid_t file, const std::string& object, const std::string& name) {
  const hid_t attribute = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  long long value = -12345;
  EXPECT_GE(H5Aread(attribute, H5T_NATIVE_LLONG, &value), 0) << object << " @" << name;
  H5Aclose(attribute);
  return value;
}

// ---- Round trip ----

TEST(Archive, MotionRoundTripsExactly) {
  const fs::path dir = fresh_dir("round_trip");
  const fs::path path = dir / "a.h5";
  const Motion original = designed_motion();
  const StreamSource source = source_for("86_01");
  {
    ArchiveWriter writer(path.string(), kTool);
    writer.create_session("86", "subject 86");
    writer.add_stream("86", "86_01", original, source);
    writer.commit();
  }
  const ArchiveReader reader(path.string());
  EXPECT_EQ(reader.format_version(), 2);
  EXPECT_EQ(reader.created_by(), kTool);
  ASSERT_EQ(reader.session_names(), std::vector<std::string>{"86"});
  const SessionInfo session = reader.session("86");
  EXPECT_EQ(session.notes, "subject 86");
  ASSERT_EQ(session.streams.size(), 1u);
  const StreamInfo& info = session.streams[0];
  EXPECT_EQ(info.name, "86_01");
  EXPECT_EQ(info.order, 0);
  EXPECT_EQ(info.n_frames, original.frames.rows());
  EXPECT_EQ(info.n_channels, 13);
  EXPECT_EQ(info.frame_time_s, 1.0 / 120.0);
  EXPECT_EQ(info.source.source_path, source.source_path);
  EXPECT_EQ(info.source.source_sha256, source.source_sha256);
  EXPECT_EQ(info.source.ingested_at, source.ingested_at);
  EXPECT_EQ(info.source.tool_version, source.tool_version);
  EXPECT_EQ(info.object_path(), "/sessions/86/streams/86_01");

  const Motion back = reader.read_motion("86", "86_01");
  EXPECT_EQ(back.frame_time_s, original.frame_time_s);
  ASSERT_EQ(back.frames.rows(), original.frames.rows());
  ASSERT_EQ(back.frames.cols(), original.frames.cols());
  // Bitwise: -0.0f and the denormal must survive too.
  EXPECT_EQ(std::memcmp(back.frames.data(), original.frames.data(), sizeof(float) * original.frames.size()), 0);
  EXPECT_TRUE(std::signbit(back.frames(0, 0)));
  ASSERT_TRUE(back.skeleton.metres_per_unit.has_value());
  EXPECT_EQ(*back.skeleton.metres_per_unit, 0.0254 / 0.45);
  ASSERT_EQ(back.skeleton.joint_count(), original.skeleton.joint_count());
  for (int j = 0; j < original.skeleton.joint_count(); ++j) {
    const Joint& a = original.skeleton.joints[j];
    const Joint& b = back.skeleton.joints[j];
    SCOPED_TRACE(a.name);
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.parent, a.parent);
    EXPECT_EQ(b.first_channel, a.first_channel);
    EXPECT_EQ(b.channels, a.channels);
    EXPECT_EQ(b.offset, a.offset);  // exact: float64 storage of float64 values
    EXPECT_EQ(b.axis, a.axis);
    ASSERT_EQ(b.end_site.has_value(), a.end_site.has_value());
    if (a.end_site) {
      EXPECT_EQ(*b.end_site, *a.end_site);
    }
  }
  EXPECT_EQ(back.skeleton.channel_names(), original.skeleton.channel_names());
}

TEST(Archive, SkeletonWithoutUnitGetsAnEstimateMarkedAsOne) {
  const fs::path path = fresh_dir("no_unit") / "a.h5";
  Motion motion = designed_motion();
  motion.skeleton.metres_per_unit.reset();
  {
    ArchiveWriter writer(path.string(), kTool);
    writer.create_session("s");
    writer.add_stream("s", "t", motion, source_for("t"));
    writer.commit();
  }
  // Read back, the skeleton still has no unit of its own ...
  EXPECT_FALSE(ArchiveReader(path.string()).read_motion("s", "t").skeleton.metres_per_unit.has_value());
  // ... but the archive says how big one is, guessed from the rest pose: the lowerback at
  // 1/3 above the root, rfemur's end site 2 + 17 below it, so 19 1/3 units taken as 1.70 m.
  const ArchiveReader reader(path.string());
  const std::string skeleton = "/sessions/s/streams/t/skeleton";
  EXPECT_NEAR(reader.read_attribute<double>(skeleton, "metres_per_unit"), 1.70 / (19.0 + 1.0 / 3.0), 1e-12);
  EXPECT_EQ(reader.read_attribute<std::string>(skeleton, "metres_per_unit_source").rfind("estimated: ", 0), 0u);
}

// ---- Layout, read back through the raw C API ----

TEST(Archive, LayoutAttributesAndAxesAsDocumented) {
  const fs::path path = fresh_dir("layout") / "a.h5";
  const Motion motion = designed_motion();
  {
    ArchiveWriter writer(path.string(), kTool);
    writer.create_session("86", "subject 86");
    writer.add_stream("86", "86_01", motion, source_for("86_01"));
    writer.commit();
  }
  RawFile raw(path);
  ASSERT_GE(raw.id, 0);
  EXPECT_EQ(raw_string_attribute(raw.id, "/", "format"), "motionvocab-archive");
  EXPECT_EQ(raw_int_attribute(raw.id, "/", "format_version"), 2);
  EXPECT_EQ(raw_string_attribute(raw.id, "/", "created_by"), kTool);
  EXPECT_EQ(raw_int_attribute(raw.id, "/sessions/86", "n_streams"), 1);
  EXPECT_EQ(raw_string_attribute(raw.id, "/sessions/86", "notes"), "subject 86");
  const std::string stream = "/sessions/86/streams/86_01";
  EXPECT_EQ(raw_string_attribute(raw.id, stream, "source_path"), "/data/86_01.amc");
  EXPECT_EQ(raw_string_attribute(raw.id, stream, "source_sha256"), std::string(64, 'a'));
  EXPECT_EQ(raw_double_attribute(raw.id, stream, "frame_time_s"), 1.0 / 120.0);
  EXPECT_EQ(raw_int_attribute(raw.id, stream, "n_frames"), 7);
  EXPECT_EQ(raw_string_attribute(raw.id, stream, "ingested_at"), "2024-05-01T12:00:00Z");
  EXPECT_EQ(raw_int_attribute(raw.id, stream, "order"), 0);
  EXPECT_EQ(raw_string_attribute(raw.id, stream, "tool_version"), "motionvocab 9.9.9");
  EXPECT_NEAR(raw_double_attribute(raw.id, stream + "/skeleton", "metres_per_unit"), 0.0254 / 0.45, 0);

  const std::vector<std::pair<std::string, std::string>> axes = {
      {"frames", "frame,channel"},           {"channels", "channel"},
      {"skeleton/names", "joint"},           {"skeleton/parents", "joint"},
      {"skeleton/offsets", "joint,xyz"},     {"skeleton/axis", "joint,row,column"},
      {"skeleton/end_site", "joint,xyz"},    {"skeleton/has_end_site", "joint"},
      {"skeleton/channel_types", "channel"}, {"skeleton/first_channel", "joint"},
      {"skeleton/channel_count", "joint"}};
  for (const auto& [name, expected] : axes) {
    EXPECT_EQ(raw_string_attribute(raw.id, stream + "/" + name, "axes"), expected) << name;
  }
  EXPECT_NE(raw_string_attribute(raw.id, stream + "/frames", "units").find("degrees"), std::string::npos);

  // Element types as documented.
  auto type_of = [&](const std::string& name, H5T_class_t expected_class, std::size_t expected_size) {
    const hid_t dataset = H5Dopen2(raw.id, (stream + "/" + name).c_str(), H5P_DEFAULT);
    const hid_t type = H5Dget_type(dataset);
    EXPECT_EQ(H5Tget_class(type), expected_class) << name;
    if (expected_size > 0) {
      EXPECT_EQ(H5Tget_size(type), expected_size) << name;
    }
    H5Tclose(type);
    H5Dclose(dataset);
  };
  type_of("frames", H5T_FLOAT, 4);
  type_of("channels", H5T_STRING, 0);
  type_of("skeleton/parents", H5T_INTEGER, 4);
  type_of("skeleton/offsets", H5T_FLOAT, 8);
  type_of("skeleton/axis", H5T_FLOAT, 8);
  type_of("skeleton/has_end_site", H5T_INTEGER, 1);
  type_of("skeleton/channel_types", H5T_INTEGER, 1);

  // channels: "Joint.Xrotation" in column order.
  const hid_t channels = H5Dopen2(raw.id, (stream + "/channels").c_str(), H5P_DEFAULT);
  const hid_t stored = H5Dget_type(channels);
  EXPECT_EQ(H5Tis_variable_str(stored), 0);
  const std::size_t width = H5Tget_size(stored);
  EXPECT_EQ(width, std::string("lowerback.Xrotation").size());  // the longest name
  std::vector<char> bytes(13 * width);
  ASSERT_GE(H5Dread(channels, stored, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()), 0);
  auto name = [&](std::size_t i) {
    const std::string text(bytes.data() + i * width, width);
    return text.substr(0, text.find('\0'));
  };
  EXPECT_EQ(name(0), "root.Xposition");
  EXPECT_EQ(name(3), "root.Zrotation");
  EXPECT_EQ(name(6), "lowerback.Xrotation");
  EXPECT_EQ(name(9), "lhumerus.Yposition");
  EXPECT_EQ(name(11), "rfemur.Zrotation");
  EXPECT_EQ(name(12), "rfemur.Xrotation");
  H5Tclose(stored);
  H5Dclose(channels);

  // Frames: chunked, shuffle + deflate(4) + fletcher32.
  const hid_t frames = H5Dopen2(raw.id, (stream + "/frames").c_str(), H5P_DEFAULT);
  const hid_t creation = H5Dget_create_plist(frames);
  EXPECT_EQ(H5Pget_layout(creation), H5D_CHUNKED);
  ASSERT_EQ(H5Pget_nfilters(creation), 3);
  std::vector<H5Z_filter_t> filters;
  for (unsigned i = 0; i < 3; ++i) {
    unsigned flags = 0;
    std::size_t n_values = 4;
    unsigned values[4] = {};
    char name[64];
    unsigned config = 0;
    filters.push_back(H5Pget_filter2(creation, i, &flags, &n_values, values, sizeof(name), name, &config));
    if (filters.back() == H5Z_FILTER_DEFLATE) {
      ASSERT_GE(n_values, 1u);
      EXPECT_EQ(values[0], 4u);
    }
  }
  EXPECT_EQ(filters, (std::vector<H5Z_filter_t>{H5Z_FILTER_SHUFFLE, H5Z_FILTER_DEFLATE, H5Z_FILTER_FLETCHER32}));
  hsize_t chunk[2] = {};
  ASSERT_EQ(H5Pget_chunk(creation, 2, chunk), 2);
  EXPECT_EQ(chunk[0], 7u);  // never more rows than the stream has
  EXPECT_EQ(chunk[1], 13u);
  H5Pclose(creation);
  H5Dclose(frames);
}

TEST(Archive, ChunksHoldAtMost1024RowsAndAboutOneMebibyte) {
  EXPECT_EQ(internal::chunk_rows(5000, 62 * 4), 1024u);
  EXPECT_EQ(internal::chunk_rows(300, 62 * 4), 300u);
  EXPECT_EQ(internal::chunk_rows(5000, 1000 * 4), 262u);  // floor(1048576 / 4000)
  EXPECT_EQ(internal::chunk_rows(5000, 4 << 20), 1u);     // a row larger than a chunk
  EXPECT_EQ(internal::chunk_rows(1, 8), 1u);
}

TEST(Archive, CorruptedChunkIsDetectedByChecksum) {
  const fs::path path = fresh_dir("corrupt") / "a.h5";
  {
    ArchiveWriter writer(path.string(), kTool);
    writer.create_session("s");
    writer.add_stream("s", "t", designed_motion(400), source_for("t"));
    writer.commit();
  }
  haddr_t address = 0;
  hsize_t size = 0;
  {
    RawFile raw(path);
    const hid_t frames = H5Dopen2(raw.id, "/sessions/s/streams/t/frames", H5P_DEFAULT);
    const hid_t space = H5Dget_space(frames);
    hsize_t offset[2];
    unsigned mask = 0;
    ASSERT_GE(H5Dget_chunk_info(frames, space, 0, offset, &mask, &address, &size), 0);
    H5Sclose(space);
    H5Dclose(frames);
  }
  ASSERT_GT(size, 8u);
  {
    std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(static_cast<std::streamoff>(address + size / 2));
    char byte = 0;
    file.seekg(static_cast<std::streamoff>(address + size / 2));
    file.read(&byte, 1);
    byte = static_cast<char>(byte ^ 0x5A);
    file.seekp(static_cast<std::streamoff>(address + size / 2));
    file.write(&byte, 1);
  }
  const ArchiveReader reader(path.string());
  try {
    reader.read_motion("s", "t");
    FAIL() << "a flipped byte in a chunk must not read back silently";
  } catch (const ArchiveError& e) {
    EXPECT_NE(std::string(e.what()).find("/sessions/s/streams/t/frames"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

// ---- Generic datasets and attributes for later stages ----

TEST(Archive, GenericArraysAttributesAndGroups) {
  const fs::path path = fresh_dir("generic") / "a.h5";
  const std::vector<std::int64_t> segments = {0, 10, 10, 25, 25, 31};
  const std::vector<double> embedding = {0.5, -1.25, 3e-310, 7.0};
  {
    ArchiveWriter writer(path.string(), kTool);
    writer.create_group("/vocab/s");
    writer.write_array<std::int64_t>("/vocab/s/segment_range", {3, 2}, segments,
                                     {.axes = "segment,bound", .units = "frames", .compress = true});
    writer.write_array<double>("/vocab/s/embedding1", {2, 2}, embedding,
                               {.axes = "segment,dimension", .units = "", .compress = true});
    writer.write_array<float>("/vocab/s/empty", {0, 4}, std::span<const float>(),
                              {.axes = "segment,dof", .units = "", .compress = true});
    writer.write_strings("/vocab/s/labels", {"walk", "ünïcode", ""}, "primitive");
    writer.write_attribute<std::string>("/vocab/s", "params", "k: 5\n");
    writer.write_attribute<double>("/vocab/s", "c_ctn", 10.5);
    writer.write_attribute<std::int64_t>("/vocab/s", "k", 5);
    writer.write_attribute<std::int64_t>("/vocab/s", "k", 6);  // overwrite
    writer.create_group("/vocab/b");
    writer.create_group("/vocab/a");
    EXPECT_TRUE(writer.exists("/vocab/s/embedding1"));  // reads see the uncommitted state
    EXPECT_THROW(writer.write_array<double>("/vocab/s/embedding1", {1}, std::vector<double>{1.0}, {}), ArchiveError);
    writer.commit();
  }
  const ArchiveReader reader(path.string());
  const ArrayData<std::int64_t> range = reader.read_array<std::int64_t>("/vocab/s/segment_range");
  EXPECT_EQ(range.shape, (std::vector<std::size_t>{3, 2}));
  EXPECT_EQ(range.values, segments);
  const ArrayData<double> read_embedding = reader.read_array<double>("/vocab/s/embedding1");
  EXPECT_EQ(read_embedding.values, embedding);
  const ArrayData<float> empty = reader.read_array<float>("/vocab/s/empty");
  EXPECT_EQ(empty.shape, (std::vector<std::size_t>{0, 4}));
  EXPECT_TRUE(empty.values.empty());
  EXPECT_EQ(reader.read_strings("/vocab/s/labels"), (std::vector<std::string>{"walk", "ünïcode", ""}));
  EXPECT_EQ(reader.read_attribute<std::string>("/vocab/s", "params"), "k: 5\n");
  EXPECT_EQ(reader.read_attribute<double>("/vocab/s", "c_ctn"), 10.5);
  EXPECT_EQ(reader.read_attribute<std::int64_t>("/vocab/s", "k"), 6);
  EXPECT_EQ(reader.read_attribute<std::string>("/vocab/s/segment_range", "units"), "frames");
  EXPECT_TRUE(reader.exists("/vocab"));
  EXPECT_TRUE(reader.exists("/"));
  EXPECT_FALSE(reader.exists("/vocab/s/embedding2"));
  EXPECT_FALSE(reader.exists("/vocab/s/embedding1/below_a_dataset"));
  EXPECT_FALSE(reader.exists("/nothing/here"));
  EXPECT_EQ(reader.children("/vocab"), (std::vector<std::string>{"s", "b", "a"}));  // creation order
  EXPECT_THROW(reader.read_array<double>("/vocab/s/labels"), ArchiveError);
  EXPECT_THROW(reader.read_strings("/vocab/s/embedding1"), ArchiveError);
  EXPECT_THROW(reader.read_attribute<std::string>("/vocab/s", "c_ctn"), ArchiveError);
  EXPECT_THROW(reader.read_attribute<double>("/vocab/s", "missing"), ArchiveError);
}

// Over 8 members a group stores its links densely (fractal heap, B-trees), listed in
// native order and sorted by the reader; a group without creation order sorts by name.
TEST(Archive, ChildrenOfLargeGroupsKeepCreationOrder) {
  const fs::path path = fresh_dir("large_group") / "a.h5";
  std::vector<std::string> names;
  for (int i = 20; i > 0; --i)
    names.push_back(std::string("g").append(std::to_string(i)));  // not "g" + : GCC 12 -Wrestrict
  {
    ArchiveWriter writer(path.string(), kTool);
    for (const std::string& name : names) writer.create_group("/many/" + name);
    writer.commit();
  }
  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t plain = H5Gcreate2(file, "/plain", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    for (const char* name : {"b", "c", "a"}) H5Gclose(H5Gcreate2(plain, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Gclose(plain);
    H5Fclose(file);
  }
  const ArchiveReader reader(path.string());
  EXPECT_EQ(reader.children("/many"), names);
  EXPECT_EQ(reader.children("/plain"), (std::vector<std::string>{"a", "b", "c"}));
}

TEST(Archive, SessionsAndStreamsKeepTheirOrder) {
  const fs::path path = fresh_dir("order") / "a.h5";
  {
    ArchiveWriter writer(path.string(), kTool);
    for (const char* session : {"zeta", "alpha", "mid"}) writer.create_session(session);
    for (const char* stream : {"c", "a", "b"})
      writer.add_stream("alpha", stream, designed_motion(3), source_for(stream));
    writer.commit();
    // Replacing keeps a stream's place.
    writer.replace_stream("alpha", "c", designed_motion(9), source_for("c2"));
    writer.commit();
  }
  const ArchiveReader reader(path.string());
  EXPECT_EQ(reader.session_names(), (std::vector<std::string>{"zeta", "alpha", "mid"}));
  const SessionInfo alpha = reader.session("alpha");
  ASSERT_EQ(alpha.streams.size(), 3u);
  EXPECT_EQ(alpha.streams[0].name, "c");
  EXPECT_EQ(alpha.streams[0].n_frames, 9);
  EXPECT_EQ(alpha.streams[0].source.source_path, "/data/c2.amc");
  EXPECT_EQ(alpha.streams[1].name, "a");
  EXPECT_EQ(alpha.streams[2].name, "b");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(alpha.streams[i].order, i);
  EXPECT_EQ(reader.read_attribute<std::int64_t>("/sessions/alpha", "n_streams"), 3);
  EXPECT_EQ(reader.sessions().size(), 3u);
}

TEST(Archive, RewritingAStreamReusesTheFreedSpace) {
  // A replaced stream's old blocks are freed and reused by the new one (same open file),
  // so --force does not grow the archive by a stream each time.
  const fs::path path = fresh_dir("free_space") / "a.h5";
  {
    ArchiveWriter writer(path.string(), kTool);
    writer.create_session("s");
    writer.add_stream("s", "t", designed_motion(20000), source_for("t"));
    writer.add_stream("s", "last", designed_motion(20000), source_for("last"));  // t is not at the end
    writer.commit();
  }
  const auto two_streams = fs::file_size(path);
  for (int round = 0; round < 4; ++round) {
    ArchiveWriter writer(path.string(), kTool);
    writer.replace_stream("s", "t", designed_motion(20000), source_for("t"));
    writer.commit();
  }
  EXPECT_LT(fs::file_size(path), two_streams * 5 / 4) << "first " << two_streams;
}

TEST(Archive, RefusesClashesAndUnusableNames) {
  const fs::path path = fresh_dir("clashes") / "a.h5";
  ArchiveWriter writer(path.string(), kTool);
  writer.create_session("s");
  writer.add_stream("s", "t", designed_motion(), source_for("t"));
  EXPECT_THROW(writer.create_session("s"), ArchiveError);
  EXPECT_THROW(writer.add_stream("s", "t", designed_motion(), source_for("t")), ArchiveError);
  EXPECT_THROW(writer.add_stream("missing", "t", designed_motion(), source_for("t")), ArchiveError);
  EXPECT_THROW(writer.replace_stream("s", "missing", designed_motion(), source_for("t")), ArchiveError);
  EXPECT_THROW(writer.create_session("a/b"), std::invalid_argument);
  EXPECT_THROW(writer.create_session(""), std::invalid_argument);
  EXPECT_THROW(writer.create_session("_global"), std::invalid_argument);  // /vocab/_global is taken
  EXPECT_THROW(writer.add_stream("s", "..", designed_motion(), source_for("t")), std::invalid_argument);
  Motion wrong = designed_motion();
  wrong.frames.conservativeResize(wrong.frames.rows(), 5);
  EXPECT_THROW(writer.add_stream("s", "u", wrong, source_for("u")), std::invalid_argument);
  Motion no_rate = designed_motion();
  no_rate.frame_time_s = 0.0;
  EXPECT_THROW(writer.add_stream("s", "u", no_rate, source_for("u")), std::invalid_argument);
  // Refused calls changed nothing: the stream is still the only one.
  EXPECT_EQ(writer.session("s").streams.size(), 1u);
}

// ---- Crash safety ----

TEST(Archive, SecondWriterFailsAtOnceNamingTheHolder) {
  const fs::path path = fresh_dir("lock") / "a.h5";
  write_archive(path, 1);
  {
    ArchiveWriter first(path.string(), kTool);
    try {
      ArchiveWriter second(path.string(), kTool);
      FAIL() << "a second writer must not open";
    } catch (const ArchiveBusyError& e) {
      EXPECT_EQ(std::string(e.what()), "archive " + path.string() + " is in use by another motionvocab process (pid " +
                                           std::to_string(::getpid()) + ")");
    }
    // Readers are not blocked by the writer.
    EXPECT_EQ(ArchiveReader(path.string()).session_names().size(), 1u);
  }
  // Released with the first writer.
  EXPECT_NO_THROW(ArchiveWriter(path.string(), kTool));
}

TEST(Archive, ASymlinkedArchiveSharesTheLockAndStaysALink) {
  const fs::path dir = fresh_dir("symlink");
  const fs::path real = dir / "real.h5";
  write_archive(real, 1);
  fs::create_symlink(real, dir / "link.h5");
  {
    ArchiveWriter through_link((dir / "link.h5").string(), kTool);
    EXPECT_THROW(ArchiveWriter(real.string(), kTool), ArchiveBusyError);
    through_link.create_session("added");
    through_link.commit();
  }
  EXPECT_TRUE(fs::is_symlink(dir / "link.h5"));
  EXPECT_EQ(ArchiveReader(real.string()).session_names(), (std::vector<std::string>{"s0", "added"}));
}

TEST(Archive, UncommittedWriterLeavesTheArchiveByteIdentical) {
  const fs::path path = fresh_dir("uncommitted") / "a.h5";
  write_archive(path, 2);
  const std::string before = file_bytes(path);
  {
    ArchiveWriter writer(path.string(), kTool);
    writer.create_session("extra");
    writer.add_stream("extra", "t", designed_motion(50), source_for("extra"));
    writer.remove("/sessions/s0");
    writer.write_attribute<std::string>("/", "created_by", "someone else");
    EXPECT_TRUE(writer.has_uncommitted_changes());
    EXPECT_TRUE(fs::exists(path.string() + ".partial"));
  }
  EXPECT_EQ(file_bytes(path), before);
  EXPECT_FALSE(fs::exists(path.string() + ".partial"));
  EXPECT_EQ(ArchiveReader(path.string()).session_names(), (std::vector<std::string>{"s0", "s1"}));
}

TEST(Archive, UncommittedNewArchiveLeavesNoFile) {
  const fs::path path = fresh_dir("uncommitted_new") / "a.h5";
  {
    ArchiveWriter writer(path.string(), kTool);
    writer.create_session("s");
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path.string() + ".partial"));
}

TEST(Archive, StalePartialFromAKilledWriterIsIgnored) {
  const fs::path dir = fresh_dir("stale");
  const fs::path path = dir / "a.h5";
  // No archive yet, a stale partial (garbage) from a killed process.
  { std::ofstream(path.string() + ".partial") << "half-written garbage"; }
  write_archive(path, 1);
  EXPECT_EQ(ArchiveReader(path.string()).session_names(), std::vector<std::string>{"s0"});
  // An archive and a stale partial holding a different, readable archive.
  write_archive(dir / "other.h5", 3, 10);
  fs::copy_file(dir / "other.h5", path.string() + ".partial", fs::copy_options::overwrite_existing);
  {
    ArchiveWriter writer(path.string(), kTool);
    EXPECT_EQ(writer.session_names(), std::vector<std::string>{"s0"});  // not the partial's
    writer.create_session("s1");
    writer.add_stream("s1", "t", designed_motion(), source_for("s1"));
    writer.commit();
  }
  EXPECT_FALSE(fs::exists(path.string() + ".partial"));
  const ArchiveReader reader(path.string());
  EXPECT_EQ(reader.session_names(), (std::vector<std::string>{"s0", "s1"}));
  EXPECT_EQ(reader.read_motion("s0", "t").frames.rows(), 5);
}

TEST(Archive, SeveralCommitsFromOneWriter) {
  const fs::path path = fresh_dir("commits") / "a.h5";
  ArchiveWriter writer(path.string(), kTool);
  for (int s = 0; s < 3; ++s) {
    const std::string name = std::string("s").append(std::to_string(s));
    writer.create_session(name);
    writer.add_stream(name, "t", designed_motion(4 + s), source_for(name));
    writer.commit();
    EXPECT_FALSE(writer.has_uncommitted_changes());
    EXPECT_FALSE(fs::exists(path.string() + ".partial"));
    // What is committed is visible to an independent reader at once.
    const ArchiveReader reader(path.string());
    EXPECT_EQ(reader.session_names().size(), static_cast<std::size_t>(s + 1));
    EXPECT_EQ(reader.read_motion(name, "t").frames.rows(), 4 + s);
  }
  // Committing nothing rewrites nothing.
  const std::string before = file_bytes(path);
  writer.commit();
  EXPECT_EQ(file_bytes(path), before);
}

TEST(Archive, FailedWriteDiscardsTheUncommittedBatch) {
  const fs::path path = fresh_dir("failed_write") / "a.h5";
  write_archive(path, 1);
  const std::string before = file_bytes(path);
  ArchiveWriter writer(path.string(), kTool);
  writer.create_session("half");
  // HDF5 itself fails: the parent group does not exist.
  EXPECT_THROW(writer.write_array<double>("/sessions/half/no_group/x", {1}, std::vector<double>{1.0}, {}),
               ArchiveError);
  EXPECT_FALSE(writer.has_uncommitted_changes());
  EXPECT_FALSE(writer.exists("/sessions/half"));
  writer.commit();
  EXPECT_EQ(file_bytes(path), before);
}

TEST(Archive, RejectsFilesThatAreNotArchives) {
  const fs::path dir = fresh_dir("not_archives");
  try {
    ArchiveReader reader((dir / "missing.h5").string());
    FAIL();
  } catch (const ArchiveError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.h5"), std::string::npos) << e.what();
  }
  { std::ofstream(dir / "text.h5") << "not hdf5 at all\n"; }
  try {
    ArchiveReader reader((dir / "text.h5").string());
    FAIL();
  } catch (const ArchiveError& e) {
    EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos) << e.what();
  }
  const fs::path foreign = dir / "foreign.h5";
  H5Fclose(H5Fcreate(foreign.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  const std::string foreign_bytes = file_bytes(foreign);
  try {
    ArchiveReader reader(foreign.string());
    FAIL();
  } catch (const ArchiveError& e) {
    EXPECT_NE(std::string(e.what()).find("not a motionvocab archive"), std::string::npos) << e.what();
  }
  // A writer refuses it too, and leaves it alone.
  EXPECT_THROW(ArchiveWriter(foreign.string(), kTool), ArchiveError);
  EXPECT_EQ(file_bytes(foreign), foreign_bytes);
}

TEST(Archive, RefusesANewerFormatVersion) {
  const fs::path path = fresh_dir("newer") / "a.h5";
  write_archive(path, 1);
  {
    ArchiveWriter writer(path.string(), kTool);
    writer.write_attribute<std::int64_t>("/", "format_version", 3);
    writer.commit();
  }
  try {
    ArchiveReader reader(path.string());
    FAIL();
  } catch (const ArchiveError& e) {
    EXPECT_NE(std::string(e.what()).find("format_version 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mv::io
