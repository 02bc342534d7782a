// Damage on disk for the tests of the run files' checksums (tests/test_h5_checksum.cpp) and of resuming a
// damaged run (tests/protocol/test_feeding_program.cpp): one byte of a dataset's stored data flipped, not the
// file's metadata, so that what catches it is the dataset's Fletcher-32 checksum.
#pragma once

#include <hdf5.h>

#include <fstream>
#include <string>

namespace test_damage {

// The file offset of the first stored byte of dataset `name`, whatever its layout (chunked: the first chunk;
// contiguous: the data's offset); HADDR_UNDEF if the file or the dataset cannot be opened.
inline haddr_t first_data_byte(const std::string& path, const std::string& name) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) return HADDR_UNDEF;
  const hid_t dset = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (dset < 0) {
    H5Fclose(file);
    return HADDR_UNDEF;
  }
  const hid_t dcpl = H5Dget_create_plist(dset);
  haddr_t addr = HADDR_UNDEF;
  if (H5Pget_layout(dcpl) == H5D_CHUNKED) {
    const hid_t space = H5Dget_space(dset);
    hsize_t offset[2] = {0, 0};
    unsigned filter_mask = 0;
    hsize_t size = 0;
    H5Dget_chunk_info(dset, space, 0, offset, &filter_mask, &addr, &size);
    H5Sclose(space);
  } else {
    addr = H5Dget_offset(dset);
  }
  H5Pclose(dcpl);
  H5Dclose(dset);
  H5Fclose(file);
  return addr;
}

// XORs the byte at file offset `at` with 0x5a (applied twice it undoes itself).
inline void flip_byte(const std::string& path, haddr_t at) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(at));
  char c = 0;
  f.read(&c, 1);
  c = static_cast<char>(c ^ 0x5a);
  f.seekp(static_cast<std::streamoff>(at));
  f.write(&c, 1);
}

}  // namespace test_damage
