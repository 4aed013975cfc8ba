#include "io/archive/internal/hdf5_file.hpp"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <utility>

#include "io/archive/internal/fixed_strings.hpp"
#include "io/archive/internal/storage_bound.hpp"

namespace mv::io::internal {

namespace {

static_assert(sizeof(hid_t) == sizeof(std::int64_t));

constexpr std::size_t kMaxChunkRows = 1024;
constexpr std::size_t kChunkBytes = std::size_t{1} << 20;
constexpr unsigned kDeflateLevel = 4;

// In-memory type of T, and the portable little-endian type it is stored as.
template <ArchiveNumber T>
hid_t memory_type() {
  if constexpr (std::is_same_v<T, float>) return H5T_NATIVE_FLOAT;
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, std::int8_t>) return H5T_NATIVE_INT8;
  if constexpr (std::is_same_v<T, std::uint8_t>) return H5T_NATIVE_UINT8;
  if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
}
template <ArchiveNumber T>
hid_t storage_type() {
  if constexpr (std::is_same_v<T, float>) return H5T_IEEE_F32LE;
  if constexpr (std::is_same_v<T, double>) return H5T_IEEE_F64LE;
  if constexpr (std::is_same_v<T, std::int8_t>) return H5T_STD_I8LE;
  if constexpr (std::is_same_v<T, std::uint8_t>) return H5T_STD_U8LE;
  if constexpr (std::is_same_v<T, std::int32_t>) return H5T_STD_I32LE;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_STD_I64LE;
}

// "/a/b/c" -> {"a", "b", "c"}.
std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (begin <= path.size()) {
    const std::size_t end = std::min(path.find('/', begin), path.size());
    if (end > begin) parts.push_back(path.substr(begin, end - begin));
    begin = end + 1;
  }
  return parts;
}

// A member's name and creation order (-1 when not tracked).
using Member = std::pair<std::int64_t, std::string>;
herr_t collect_member(hid_t /*group*/, const char* name, const H5L_info_t* info, void* client_data) {
  static_cast<std::vector<Member>*>(client_data)->emplace_back(info->corder_valid ? info->corder : -1, name);
  return 0;
}

// Reads `count` fixed-length strings of the stored type `file_type` through `read`
// (H5Dread or H5Aread bound to its object), after checking the type: a refused type is
// never read. Returns the refusal, or "" with `values` filled.
template <class Read>
std::string read_fixed_strings(hid_t file_type, std::size_t count, std::vector<std::string>& values, Read read) {
  if (std::string refusal = unreadable_string_type(file_type, count); !refusal.empty()) return refusal;
  const std::size_t width = H5Tget_size(file_type);
  Handle memory = fixed_string_type(width);
  std::vector<char> bytes(count * width);
  if (!memory.valid() || (count > 0 && read(memory.get(), bytes.data()) < 0)) return "cannot read strings";
  values = unpack_strings(bytes, width);
  return "";
}

std::size_t element_count(const std::vector<hsize_t>& dims) {
  return std::accumulate(dims.begin(), dims.end(), std::size_t{1}, std::multiplies<>());
}

}  // namespace

std::size_t chunk_rows(std::size_t rows, std::size_t row_bytes) {
  const std::size_t by_size = row_bytes == 0 ? kMaxChunkRows : kChunkBytes / row_bytes;
  return std::max<std::size_t>(1, std::min({rows, kMaxChunkRows, by_size}));
}

Hdf5File::Hdf5File(const std::string& path, std::string display_name, Mode mode)
    : display_name_(std::move(display_name)) {
  silence_hdf5_errors();
  // Close "semi": closing the file fails while an object is still open, so a handle
  // leak shows as an error instead of silently deferring the flush.
  Handle access = property_handle(H5Pcreate(H5P_FILE_ACCESS));
  if (!access.valid() || H5Pset_fclose_degree(access.get(), H5F_CLOSE_SEMI) < 0) {
    fail("", "cannot create file access properties");
  }
  // HDF5 1.8 object headers when writing: a fixed-length string attribute over 64 KiB (a
  // long config or summary) then moves to dense storage instead of failing to fit.
  if (mode != Mode::kRead && H5Pset_libver_bounds(access.get(), H5F_LIBVER_V18, H5F_LIBVER_V18) < 0) {
    fail("", "cannot set the file format version");
  }
  if (mode == Mode::kCreate) {
    Handle creation = property_handle(H5Pcreate(H5P_FILE_CREATE));
    if (!creation.valid() ||
        H5Pset_link_creation_order(creation.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED) < 0) {
      fail("", "cannot create file creation properties");
    }
    file_ = file_handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, creation.get(), access.get()));
    if (!file_.valid()) fail("", "cannot create HDF5 file '" + path + "'");
    return;
  }
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 < 0) fail("", "cannot open file");
  if (is_hdf5 == 0) fail("", "not an HDF5 file");
  const unsigned flags = mode == Mode::kRead ? H5F_ACC_RDONLY : H5F_ACC_RDWR;
  file_ = file_handle(H5Fopen(path.c_str(), flags, access.get()));
  if (!file_.valid()) fail("", mode == Mode::kRead ? "cannot open for reading" : "cannot open for writing");
}

void Hdf5File::close() {
  if (!file_.valid()) return;
  if (H5Fflush(file_.get(), H5F_SCOPE_LOCAL) < 0) fail("", "cannot flush");
  if (!file_.close()) fail("", "cannot close (an object inside is still open?)");
}

void Hdf5File::fail(const std::string& object_path, const std::string& what) const {
  const std::string stack = take_hdf5_error_stack();
  throw ArchiveError(display_name_, object_path, stack.empty() ? what : what + " (HDF5: " + stack + ")");
}

bool Hdf5File::exists(const std::string& object_path) const {
  if (object_path.empty() || object_path.front() != '/') return false;
  std::string prefix;
  for (const std::string& part : split_path(object_path)) {
    prefix += "/" + part;
    const htri_t found = H5Lexists(file_.get(), prefix.c_str(), H5P_DEFAULT);
    if (found <= 0) {
      take_hdf5_error_stack();  // a dataset in the middle of the path is "not found" too
      return false;
    }
  }
  return true;
}

Handle Hdf5File::open_object(const std::string& object_path) const {
  if (!exists(object_path)) fail(object_path, "no such object");
  Handle object = object_handle(H5Oopen(file_.get(), object_path.c_str(), H5P_DEFAULT));
  if (!object.valid()) fail(object_path, "cannot open object");
  return object;
}

Handle Hdf5File::open_dataset(const std::string& dataset_path) const {
  if (!exists(dataset_path)) fail(dataset_path, "no such dataset");
  Handle dataset = dataset_handle(H5Dopen2(file_.get(), dataset_path.c_str(), H5P_DEFAULT));
  if (!dataset.valid()) fail(dataset_path, "cannot open as a dataset");
  return dataset;
}

std::vector<std::string> Hdf5File::children(const std::string& group_path) const {
  if (!exists(group_path)) fail(group_path, "no such group");
  Handle group = group_handle(H5Gopen2(file_.get(), group_path.c_str(), H5P_DEFAULT));
  if (!group.valid()) fail(group_path, "cannot open as a group");
  Handle creation = property_handle(H5Gget_create_plist(group.get()));
  unsigned order_flags = 0;
  if (!creation.valid() || H5Pget_link_creation_order(creation.get(), &order_flags) < 0) {
    fail(group_path, "cannot read group properties");
  }
  const bool by_creation = (order_flags & H5P_CRT_ORDER_INDEXED) != 0;
  // Native order, sorted here: for an ordered walk HDF5 1.10 builds a table of a dense
  // group's links, and frees uninitialised entries when a damaged link stops it.
  std::vector<Member> members;
  if (H5Literate(group.get(), by_creation ? H5_INDEX_CRT_ORDER : H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, collect_member,
                 &members) < 0) {
    fail(group_path, "cannot list members");
  }
  if (!by_creation) {
    for (Member& member : members) member.first = 0;
  }
  std::sort(members.begin(), members.end());
  std::vector<std::string> names;
  names.reserve(members.size());
  for (Member& member : members) names.push_back(std::move(member.second));
  return names;
}

template <ArchiveNumber T>
ArrayData<T> Hdf5File::read_array(const std::string& dataset_path) const {
  Handle dataset = open_dataset(dataset_path);
  Handle type = datatype_handle(H5Dget_type(dataset.get()));
  const H5T_class_t type_class = type.valid() ? H5Tget_class(type.get()) : H5T_NO_CLASS;
  if (type_class != H5T_INTEGER && type_class != H5T_FLOAT) {
    fail(dataset_path, "expected a numeric dataset");
  }
  Handle space = dataspace_handle(H5Dget_space(dataset.get()));
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 0) fail(dataset_path, "cannot read the dataset's shape");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0) {
    fail(dataset_path, "cannot read the dataset's shape");
  }
  // A damaged dataspace can claim any shape (storage_bound.hpp); the size must not wrap
  // around either, or HDF5 would write the true size into a short buffer.
  const std::size_t claimed = saturated_bytes(dims, sizeof(T));
  if (claimed == std::numeric_limits<std::size_t>::max()) {
    fail(dataset_path, "the dataset's shape is too large to hold (damaged?)");
  }
  const std::size_t stored = static_cast<std::size_t>(H5Dget_storage_size(dataset.get()));
  if (!storage_can_hold(stored, claimed)) {
    fail(dataset_path, "the dataset claims " + std::to_string(claimed) + " bytes but stores " + std::to_string(stored) +
                           " (damaged?)");
  }
  ArrayData<T> data;
  data.shape.assign(dims.begin(), dims.end());
  data.values.resize(claimed / sizeof(T));
  if (!data.values.empty() &&
      H5Dread(dataset.get(), memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.values.data()) < 0) {
    fail(dataset_path, "cannot read dataset (corrupt chunk or checksum mismatch?)");
  }
  return data;
}

std::vector<std::string> Hdf5File::read_strings(const std::string& dataset_path) const {
  Handle dataset = open_dataset(dataset_path);
  Handle type = datatype_handle(H5Dget_type(dataset.get()));
  if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING) {
    fail(dataset_path, "expected a string dataset");
  }
  Handle space = dataspace_handle(H5Dget_space(dataset.get()));
  const hssize_t count = space.valid() ? H5Sget_simple_extent_npoints(space.get()) : -1;
  if (count < 0) fail(dataset_path, "cannot read the dataset's shape");
  std::vector<std::string> values;
  const std::string refusal =
      read_fixed_strings(type.get(), static_cast<std::size_t>(count), values, [&](hid_t memory, void* buffer) {
        return H5Dread(dataset.get(), memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
      });
  if (!refusal.empty()) fail(dataset_path, refusal);
  return values;
}

bool Hdf5File::has_attribute(const std::string& object_path, const std::string& name) const {
  if (!exists(object_path) && object_path != "/") return false;
  const htri_t found = H5Aexists_by_name(file_.get(), object_path.c_str(), name.c_str(), H5P_DEFAULT);
  if (found < 0) fail(object_path, "cannot look up attribute '" + name + "'");
  return found > 0;
}

template <ArchiveAttribute T>
T Hdf5File::read_attribute(const std::string& object_path, const std::string& name) const {
  if (!has_attribute(object_path, name)) fail(object_path, "no attribute '" + name + "'");
  Handle attribute =
      attribute_handle(H5Aopen_by_name(file_.get(), object_path.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attribute.valid()) fail(object_path, "cannot open attribute '" + name + "'");
  Handle type = datatype_handle(H5Aget_type(attribute.get()));
  Handle space = dataspace_handle(H5Aget_space(attribute.get()));
  if (!type.valid() || !space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1) {
    fail(object_path, "attribute '" + name + "' is not a single value");
  }
  const H5T_class_t type_class = H5Tget_class(type.get());
  if constexpr (std::is_same_v<T, std::string>) {
    if (type_class != H5T_STRING) fail(object_path, "attribute '" + name + "' is not a string");
    std::vector<std::string> values;
    const std::string refusal = read_fixed_strings(
        type.get(), 1, values, [&](hid_t memory, void* buffer) { return H5Aread(attribute.get(), memory, buffer); });
    if (!refusal.empty()) fail(object_path, "attribute '" + name + "': " + refusal);
    return std::move(values.front());
  } else {
    if (type_class != H5T_INTEGER && type_class != H5T_FLOAT) {
      fail(object_path, "attribute '" + name + "' is not a number");
    }
    T value{};
    const hid_t memory = std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
    if (H5Aread(attribute.get(), memory, &value) < 0) {
      fail(object_path, "cannot read attribute '" + name + "'");
    }
    return value;
  }
}

void Hdf5File::create_group(const std::string& group_path) {
  Handle creation = property_handle(H5Pcreate(H5P_GROUP_CREATE));
  if (!creation.valid() ||
      H5Pset_link_creation_order(creation.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED) < 0) {
    fail(group_path, "cannot create group properties");
  }
  std::string prefix;
  for (const std::string& part : split_path(group_path)) {
    prefix += "/" + part;
    if (exists(prefix)) continue;
    Handle group = group_handle(H5Gcreate2(file_.get(), prefix.c_str(), H5P_DEFAULT, creation.get(), H5P_DEFAULT));
    if (!group.valid()) fail(prefix, "cannot create group");
  }
}

void Hdf5File::remove(const std::string& object_path) {
  if (!exists(object_path)) fail(object_path, "cannot remove: no such object");
  if (H5Ldelete(file_.get(), object_path.c_str(), H5P_DEFAULT) < 0) {
    fail(object_path, "cannot remove");
  }
}

void Hdf5File::copy_from(const Hdf5File& source, const std::string& object_path) {
  if (!source.exists(object_path)) source.fail(object_path, "cannot copy: no such object");
  if (exists(object_path)) fail(object_path, "cannot copy: the object exists already");
  const Handle links(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(links.get(), 1);
  if (H5Ocopy(source.file_.get(), object_path.c_str(), file_.get(), object_path.c_str(), H5P_DEFAULT, links.get()) <
      0) {
    fail(object_path, "cannot copy from " + source.name());
  }
}

template <ArchiveNumber T>
void Hdf5File::write_array(const std::string& dataset_path, const std::vector<std::size_t>& shape,
                           std::span<const T> values, const ArrayOptions& options) {
  const std::vector<hsize_t> dims(shape.begin(), shape.end());
  if (element_count(dims) != values.size()) {
    fail(dataset_path, "cannot write: shape holds " + std::to_string(element_count(dims)) + " values, got " +
                           std::to_string(values.size()));
  }
  if (exists(dataset_path)) fail(dataset_path, "cannot write: the dataset exists already");
  Handle space = dataspace_handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  Handle creation = property_handle(H5Pcreate(H5P_DATASET_CREATE));
  if (!space.valid() || !creation.valid()) fail(dataset_path, "cannot create dataspace");
  const bool chunked = options.compress && !dims.empty() && values.size() > 0;
  if (chunked) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = chunk_rows(dims[0], sizeof(T) * values.size() / dims[0]);
    if (H5Pset_chunk(creation.get(), static_cast<int>(chunk.size()), chunk.data()) < 0 ||
        H5Pset_shuffle(creation.get()) < 0 || H5Pset_deflate(creation.get(), kDeflateLevel) < 0 ||
        H5Pset_fletcher32(creation.get()) < 0) {
      fail(dataset_path, "cannot set up chunking and filters");
    }
  }
  Handle dataset = dataset_handle(H5Dcreate2(file_.get(), dataset_path.c_str(), storage_type<T>(), space.get(),
                                             H5P_DEFAULT, creation.get(), H5P_DEFAULT));
  if (!dataset.valid()) fail(dataset_path, "cannot create dataset");
  if (!values.empty() && H5Dwrite(dataset.get(), memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    fail(dataset_path, "cannot write dataset");
  }
  dataset.reset();
  write_attribute<std::string>(dataset_path, "axes", options.axes);
  if (!options.units.empty()) write_attribute<std::string>(dataset_path, "units", options.units);
}

void Hdf5File::write_strings(const std::string& dataset_path, const std::vector<std::string>& values,
                             const std::string& axes) {
  if (exists(dataset_path)) fail(dataset_path, "cannot write: the dataset exists already");
  const std::size_t width = string_width(values);
  check_string_size(dataset_path, "strings", values.size(), width);
  const hsize_t count = values.size();
  Handle space = dataspace_handle(H5Screate_simple(1, &count, nullptr));
  Handle type = fixed_string_type(width);
  if (!space.valid() || !type.valid()) fail(dataset_path, "cannot create string type");
  Handle dataset = dataset_handle(
      H5Dcreate2(file_.get(), dataset_path.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!dataset.valid()) fail(dataset_path, "cannot create dataset");
  const std::vector<char> bytes = pack_strings(values, width);
  if (!values.empty() && H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) < 0) {
    fail(dataset_path, "cannot write strings");
  }
  dataset.reset();
  write_attribute<std::string>(dataset_path, "axes", axes);
}

// What could not be read back is not written.
void Hdf5File::check_string_size(const std::string& object_path, const std::string& what, std::size_t count,
                                 std::size_t width) const {
  if (count > kMaxStringBytes / width) {
    fail(object_path, "cannot write " + what + ": " + std::to_string(count) + " x " + std::to_string(width) +
                          " bytes is more than the " + std::to_string(kMaxStringBytes >> 20) + " MiB a reader accepts");
  }
}

template <ArchiveAttribute T>
void Hdf5File::write_attribute(const std::string& object_path, const std::string& name, const T& value) {
  if (has_attribute(object_path, name) &&
      H5Adelete_by_name(file_.get(), object_path.c_str(), name.c_str(), H5P_DEFAULT) < 0) {
    fail(object_path, "cannot replace attribute '" + name + "'");
  }
  Handle space = dataspace_handle(H5Screate(H5S_SCALAR));
  Handle string_type;
  std::vector<char> text;  // a string value, null-padded to its type's size
  hid_t file_type;
  hid_t memory;
  if constexpr (std::is_same_v<T, std::string>) {
    const std::size_t width = std::max<std::size_t>(value.size(), 1);
    check_string_size(object_path, "attribute '" + name + "'", 1, width);
    string_type = fixed_string_type(width);
    text = pack_strings({value}, width);
    file_type = memory = string_type.get();
  } else if constexpr (std::is_same_v<T, double>) {
    file_type = H5T_IEEE_F64LE;
    memory = H5T_NATIVE_DOUBLE;
  } else {
    file_type = H5T_STD_I64LE;
    memory = H5T_NATIVE_INT64;
  }
  if (!space.valid() || file_type < 0) fail(object_path, "cannot create attribute type");
  Handle attribute = attribute_handle(H5Acreate_by_name(file_.get(), object_path.c_str(), name.c_str(), file_type,
                                                        space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!attribute.valid()) fail(object_path, "cannot create attribute '" + name + "'");
  herr_t status;
  if constexpr (std::is_same_v<T, std::string>) {
    status = H5Awrite(attribute.get(), memory, text.data());
  } else {
    status = H5Awrite(attribute.get(), memory, &value);
  }
  if (status < 0) fail(object_path, "cannot write attribute '" + name + "'");
}

#define MV_INSTANTIATE_ARRAY(T)                                                                                   \
  template ArrayData<T> Hdf5File::read_array<T>(const std::string&) const;                                        \
  template void Hdf5File::write_array<T>(const std::string&, const std::vector<std::size_t>&, std::span<const T>, \
                                         const ArrayOptions&);
MV_INSTANTIATE_ARRAY(float)
MV_INSTANTIATE_ARRAY(double)
MV_INSTANTIATE_ARRAY(std::int8_t)
MV_INSTANTIATE_ARRAY(std::uint8_t)
MV_INSTANTIATE_ARRAY(std::int32_t)
MV_INSTANTIATE_ARRAY(std::int64_t)
#undef MV_INSTANTIATE_ARRAY

#define MV_INSTANTIATE_ATTRIBUTE(T)                                                     \
  template T Hdf5File::read_attribute<T>(const std::string&, const std::string&) const; \
  template void Hdf5File::write_attribute<T>(const std::string&, const std::string&, const T&);
MV_INSTANTIATE_ATTRIBUTE(std::string)
MV_INSTANTIATE_ATTRIBUTE(double)
MV_INSTANTIATE_ATTRIBUTE(std::int64_t)
#undef MV_INSTANTIATE_ATTRIBUTE

}  // namespace mv::io::internal
