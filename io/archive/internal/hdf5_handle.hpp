#pragma once
// Ownership of HDF5 identifiers (one close function per kind), and HDF5's error stack
// turned into text for our exceptions instead of being printed to stderr.

#include <hdf5.h>

#include <string>
#include <utility>

namespace mv::io::internal {

/// Turns off HDF5's automatic error printing, once per process: every failure becomes
/// an ArchiveError that carries the message instead.
void silence_hdf5_errors();

/// The messages on HDF5's error stack, outermost first, joined by "; "; clears the stack.
std::string take_hdf5_error_stack();

/// Owns one identifier and closes it with the H5?close that matches its kind.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);

  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      closer_ = other.closer_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now and reports whether the close succeeded (files flush on close).
  bool close() {
    if (id_ < 0) return true;
    const herr_t status = closer_(std::exchange(id_, H5I_INVALID_HID));
    return status >= 0;
  }
  void reset() { close(); }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

inline Handle file_handle(hid_t id) { return {id, H5Fclose}; }
inline Handle group_handle(hid_t id) { return {id, H5Gclose}; }
inline Handle dataset_handle(hid_t id) { return {id, H5Dclose}; }
inline Handle dataspace_handle(hid_t id) { return {id, H5Sclose}; }
inline Handle datatype_handle(hid_t id) { return {id, H5Tclose}; }
inline Handle attribute_handle(hid_t id) { return {id, H5Aclose}; }
inline Handle property_handle(hid_t id) { return {id, H5Pclose}; }
inline Handle object_handle(hid_t id) { return {id, H5Oclose}; }

}  // namespace mv::io::internal
