#include "io/archive/internal/hdf5_handle.hpp"

#include <mutex>
#include <vector>

namespace mv::io::internal {

void silence_hdf5_errors() {
  static std::once_flag once;
  std::call_once(once, [] {
    // No HDF5 cleanup at exit: after a failed close (a full disk during the flush), HDF5's
    // atexit handler closes the file again and crashes. Every file is closed explicitly
    // (commit), and a partial still open at exit is abandoned anyway (copy-on-write).
    // Must come before any other HDF5 call; it only fails when it is too late.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  });
}

namespace {

herr_t collect_message(unsigned /*n*/, const H5E_error2_t* error, void* client_data) {
  auto* messages = static_cast<std::vector<std::string>*>(client_data);
  if (error->desc != nullptr && error->desc[0] != '\0') messages->emplace_back(error->desc);
  return 0;
}

}  // namespace

std::string take_hdf5_error_stack() {
  std::vector<std::string> messages;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_message, &messages);
  H5Eclear2(H5E_DEFAULT);
  std::string text;
  for (const std::string& message : messages) {
    if (!text.empty()) text += "; ";
    text += message;
  }
  return text;
}

}  // namespace mv::io::internal
