#include "io/archive/archive_verify.hpp"

#include <hdf5.h>

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/archive/archive_error.hpp"
#include "io/archive/internal/hdf5_handle.hpp"
#include "io/archive/internal/isolated_child.hpp"
#include "io/archive/internal/storage_bound.hpp"

namespace mv::io {

namespace {

using internal::Handle;

// Reads are made in blocks of whole rows of about this many bytes, so verifying a large
// archive needs little memory.
constexpr std::size_t kBlockBytes = std::size_t{32} << 20;
// No dataset of ours has rows this big; a damaged header that claims one must not make
// verify allocate it.
constexpr std::size_t kMaxRowBytes = std::size_t{64} << 20;

// Record kinds from the children (internal/isolated_child.hpp).
constexpr char kLink = 'L';        // a hard link found by the walk
constexpr char kWalkFailed = 'W';  // the walk stopped with an HDF5 error
constexpr char kWalkDone = 'E';    // the walk is over: per-object records follow
constexpr char kNotDataset = 'N';  // an object that is not a dataset: nothing to read
constexpr char kReadOk = 'K';      // a dataset read in full; payload: bytes read
constexpr char kDamaged = 'D';     // an object that cannot be read; payload: why

// Link-name order as an ordered H5Lvisit gives it: a group's members right after it.
bool path_before(const std::string& a, const std::string& b) {
  const auto rank = [](char c) { return c == '/' ? 0 : static_cast<unsigned char>(c) + 1; };
  return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(),
                                      [&](char x, char y) { return rank(x) < rank(y); });
}

// "" when every value of the dataset reads back, else what failed.
std::string read_dataset(hid_t file, const std::string& path, std::size_t& bytes_read) {
  // Taken at once: the next HDF5 call (even a close) clears the error stack.
  const auto failed = [](const std::string& what) {
    return what + " (HDF5: " + internal::take_hdf5_error_stack() + ")";
  };
  const Handle dataset(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) return failed("cannot open dataset");
  const Handle stored_type(H5Dget_type(dataset.get()), H5Tclose);
  const Handle space(H5Dget_space(dataset.get()), H5Sclose);
  if (!stored_type.valid() || !space.valid()) return failed("cannot read the dataset's type or shape");
  // Judged by the stored type, before any read: variable-length data lives in HDF5 1.10's
  // global heap, whose reads crash or hang on a damaged file.
  if (H5Tis_variable_str(stored_type.get()) > 0 || H5Tdetect_class(stored_type.get(), H5T_VLEN) > 0) {
    return "unsupported: variable-length data is not read (HDF5 1.10 global-heap bugs); expected fixed-length "
           "strings or numbers (an archive older than format_version 2?)";
  }
  const Handle type(H5Tget_native_type(stored_type.get(), H5T_DIR_ASCEND), H5Tclose);
  if (!type.valid()) return failed("unsupported element type");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) return failed("cannot read the dataset's shape");
  if (rank == 0) {  // scalar
    const std::size_t size = H5Tget_size(type.get());
    if (size > kMaxRowBytes) return "an element of " + std::to_string(size) + " bytes (damaged type?)";
    std::vector<unsigned char> one(size);
    if (H5Dread(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, one.data()) < 0) return failed("cannot read");
    bytes_read += one.size();
    return "";
  }
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  const std::size_t element = H5Tget_size(type.get());
  std::size_t row_elements = 1;  // saturates at kMaxRowBytes + 1: a damaged shape may overflow
  for (int d = 1; d < rank; ++d) {
    const hsize_t n = dims[static_cast<std::size_t>(d)];
    row_elements = n == 0 ? 0 : row_elements > kMaxRowBytes / n ? kMaxRowBytes + 1 : row_elements * n;
  }
  if (element > kMaxRowBytes || row_elements > kMaxRowBytes / std::max<std::size_t>(1, element)) {
    return "a row of " + std::to_string(row_elements) + " x " + std::to_string(element) + " bytes (damaged shape?)";
  }
  const std::size_t stored = static_cast<std::size_t>(H5Dget_storage_size(dataset.get()));
  const std::size_t claimed = internal::saturated_bytes(dims, element);
  if (!internal::storage_can_hold(stored, claimed)) {
    return "the shape claims " + std::to_string(claimed) + " bytes but " + std::to_string(stored) +
           " are stored (damaged shape?)";
  }
  const std::size_t row_bytes = std::max<std::size_t>(1, row_elements * element);
  const hsize_t block_rows = std::max<hsize_t>(1, kBlockBytes / row_bytes);
  std::vector<unsigned char> buffer;
  for (hsize_t first = 0; first < dims[0]; first += block_rows) {
    std::vector<hsize_t> start(dims.size(), 0), count = dims;
    count[0] = std::min(block_rows, dims[0] - first);
    start[0] = first;
    if (H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0) {
      return failed("cannot select rows");
    }
    const Handle memory(H5Screate_simple(rank, count.data(), nullptr), H5Sclose);
    buffer.resize(static_cast<std::size_t>(count[0]) * row_bytes);
    if (H5Dread(dataset.get(), type.get(), memory.get(), space.get(), H5P_DEFAULT, buffer.data()) < 0) {
      return failed("cannot read rows " + std::to_string(first) + ".." + std::to_string(first + count[0] - 1));
    }
    bytes_read += buffer.size();
  }
  return "";
}

// One child's work: unless `links` is given, walk the file first (each link sent as
// found, then kWalkDone), sort what was found the way the parent does, then check every
// link from `first` on, one record each.
void verify_in_child(const std::string& path, const std::vector<std::string>* given, std::size_t first,
                     internal::RecordWriter& out) {
  const Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) throw ArchiveError(path, "", "cannot open as HDF5");
  std::vector<std::string> found;
  if (given == nullptr) {
    struct Walk {
      internal::RecordWriter& out;
      std::vector<std::string>& found;
    } walk{out, found};
    // Native order, sorted after: for an ordered walk HDF5 1.10 builds a table of a dense
    // group's links, and frees uninitialised entries when a damaged link stops it.
    const auto visit = [](hid_t, const char* name, const H5L_info_t* info, void* data) -> herr_t {
      if (info->type != H5L_TYPE_HARD) return 0;
      auto& w = *static_cast<Walk*>(data);
      w.found.push_back(std::string("/") + name);
      w.out.write(kLink, w.found.back());
      return 0;
    };
    if (H5Lvisit(file.get(), H5_INDEX_NAME, H5_ITER_NATIVE, visit, &walk) < 0) {
      out.write(kWalkFailed, internal::take_hdf5_error_stack());
    }
    out.write(kWalkDone, "");
    std::sort(found.begin(), found.end(), path_before);
  }
  const std::vector<std::string>& links = given != nullptr ? *given : found;
  for (std::size_t i = first; i < links.size(); ++i) {
    H5O_info_t info;
    std::size_t bytes = 0;
    if (H5Oget_info_by_name2(file.get(), links[i].c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) {
      out.write(kDamaged, "cannot read the object header (" + internal::take_hdf5_error_stack() + ")");
    } else if (info.type != H5O_TYPE_DATASET) {
      out.write(kNotDataset, "");
    } else if (const std::string problem = read_dataset(file.get(), links[i], bytes); !problem.empty()) {
      out.write(kDamaged, problem);
    } else {
      out.write(kReadOk, std::to_string(bytes));
    }
  }
}

}  // namespace

// The walk and the reads run in a child process (internal/isolated_child.hpp), since
// HDF5 1.10.8 segfaults on some damaged groups (tests/data/fuzz-regressions/README.md). A
// child that dies costs the object it was on: that object is reported and a new child goes
// on with the next one. An intact file takes one child.
ArchiveVerification verify_archive(const std::string& path) {
  internal::silence_hdf5_errors();
  {
    const Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) throw ArchiveError(path, "", "cannot open as HDF5 (" + internal::take_hdf5_error_stack() + ")");
  }
  ArchiveVerification result;
  std::vector<std::string> links;
  bool walked = false;
  std::string walk_error;
  std::size_t next = 0;  // the link the next per-object record is about
  const auto on_record = [&](char kind, std::string payload) {
    if (!walked) {
      if (kind == kLink) links.push_back(std::move(payload));
      if (kind == kWalkFailed) walk_error = "HDF5: " + payload;
      if (kind == kWalkDone) {
        walked = true;
        std::sort(links.begin(), links.end(), path_before);
      }
      return;
    }
    const std::string& link = links.at(next++);
    if (kind == kDamaged) result.damaged.push_back({link, std::move(payload)});
    if (kind == kReadOk) {
      ++result.datasets_ok;
      result.bytes_read += static_cast<std::size_t>(std::stoull(payload));
    }
  };
  bool first_child = true;
  while (first_child || next < links.size()) {
    const std::size_t first = next;
    const bool walking = first_child;
    internal::ChildEnd end;
    try {
      end = internal::run_in_child(
          [&](internal::RecordWriter& out) { verify_in_child(path, walking ? nullptr : &links, first, out); },
          on_record);
    } catch (const std::runtime_error& e) {
      throw ArchiveError(path, "", std::string("cannot verify: ") + e.what());
    }
    first_child = false;
    if (!walked) {  // the walk itself ended the child
      walked = true;
      std::sort(links.begin(), links.end(), path_before);
      walk_error = "the walk crashed HDF5: " + (end.clean ? std::string("it stopped early") : end.how);
    } else if (next < links.size() && (!end.clean || next == first)) {
      // The child ended on this object (a clean end before the last is a child that stopped early).
      result.damaged.push_back(
          {links[next], end.clean ? "its reader stopped early" : "reading it crashed HDF5: " + end.how});
      ++next;
    }
  }
  // A damaged group stops the walk; what was collected before it is still checked.
  if (!walk_error.empty())
    result.damaged.insert(result.damaged.begin(), {"/", "cannot walk every group (" + walk_error + ")"});
  return result;
}

}  // namespace mv::io
