#pragma once
// A chunked HDF5 dataset created and never written: no chunk is allocated, so it stores
// nothing whatever shape it claims. What a damaged dataspace looks like to a reader.

#include <hdf5.h>

#include <vector>

namespace mv::test {

inline void create_unwritten_dataset(hid_t file, const char* path, hid_t type, const std::vector<hsize_t>& dims,
                                     const std::vector<hsize_t>& chunk) {
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(plist, static_cast<int>(chunk.size()), chunk.data());
  H5Dclose(H5Dcreate2(file, path, type, space, H5P_DEFAULT, plist, H5P_DEFAULT));
  H5Pclose(plist);
  H5Sclose(space);
}

}  // namespace mv::test
