#include "io/archive/internal/fixed_strings.hpp"

#include <algorithm>
#include <limits>

namespace mv::io::internal {

Handle fixed_string_type(std::size_t width) {
  Handle type = datatype_handle(H5Tcopy(H5T_C_S1));
  if (!type.valid() || H5Tset_size(type.get(), std::max<std::size_t>(width, 1)) < 0 ||
      H5Tset_strpad(type.get(), H5T_STR_NULLPAD) < 0 || H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0) {
    return {};
  }
  return type;
}

std::size_t string_width(const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const std::string& value : values) width = std::max(width, value.size());
  return width;
}

std::vector<char> pack_strings(const std::vector<std::string>& values, std::size_t width) {
  std::vector<char> bytes(values.size() * width, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::copy_n(values[i].data(), std::min(values[i].size(), width), bytes.data() + i * width);
  }
  return bytes;
}

std::vector<std::string> unpack_strings(const std::vector<char>& bytes, std::size_t width) {
  std::vector<std::string> values;
  values.reserve(width == 0 ? 0 : bytes.size() / width);
  for (std::size_t at = 0; width > 0 && at + width <= bytes.size(); at += width) {
    const char* text = bytes.data() + at;
    values.emplace_back(text, std::find(text, text + width, '\0'));
  }
  return values;
}

std::string unreadable_string_type(hid_t type, std::size_t count) {
  // Asked of the type alone: nothing here touches the data (or the global heap).
  if (H5Tis_variable_str(type) > 0 || H5Tdetect_class(type, H5T_VLEN) > 0) {
    return "expected a fixed-length string; variable-length strings are not read (HDF5 1.10 "
           "global-heap bugs; an archive older than format_version 2 must be re-ingested)";
  }
  if (H5Tget_class(type) != H5T_STRING) return "expected a fixed-length string";
  const std::size_t width = H5Tget_size(type);
  if (width == 0) return "string type of size 0";
  if (count > std::numeric_limits<std::size_t>::max() / width || count * width > kMaxStringBytes) {
    return std::to_string(count) + " strings of " + std::to_string(width) + " bytes exceed the " +
           std::to_string(kMaxStringBytes >> 20) + " MiB a string dataset or attribute may hold (damaged?)";
  }
  return "";
}

}  // namespace mv::io::internal
