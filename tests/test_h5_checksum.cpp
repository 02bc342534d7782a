// The HDF5 layer's integrity guarantee: a dataset whose stored bytes were damaged on disk is refused on reading,
// whatever its size. Small datasets (the batch table, the checkpoint's generator state and step counters) were
// stored without any check before, so a flipped byte resumed or fitted silently with a wrong number; large ones
// had only zlib's check. Every dataset now carries HDF5's Fletcher-32 checksum (src/h5/h5file.cpp).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "h5file.hpp"

namespace {

// The file offset of the first stored byte of dataset `name`, whatever its layout (chunked or contiguous), so
// that the damage test below damages the data itself and not the file's metadata.
haddr_t first_data_byte(const std::string& path, const std::string& name) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t dset = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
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

void flip_byte(const std::string& path, haddr_t at) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(at));
  char c = 0;
  f.read(&c, 1);
  c = static_cast<char>(c ^ 0x5a);
  f.seekp(static_cast<std::streamoff>(at));
  f.write(&c, 1);
}

class DamagedDataset : public ::testing::TestWithParam<std::size_t> {};

TEST_P(DamagedDataset, IsRefusedNamingItInsteadOfReadWrong) {
  const std::size_t n = GetParam();
  const std::string path =
      (std::filesystem::temp_directory_path() / ("h5_checksum_" + std::to_string(n) + ".h5")).string();
  std::vector<double> values(n);
  for (std::size_t i = 0; i < n; ++i) values[i] = 0.5 + static_cast<double>(i);
  {
    h5::File f(path, h5::Mode::Truncate);
    h5::Group root = f.root();
    root.write("values", values);
    f.close();
  }
  {  // Undamaged, the data reads back exactly: the checksum does not alter what is stored.
    const h5::File f(path, h5::Mode::Read);
    EXPECT_EQ(f.root().read_doubles("values"), values);
  }
  const haddr_t at = first_data_byte(path, "/values");
  ASSERT_NE(at, HADDR_UNDEF);
  flip_byte(path, at);
  try {
    const h5::File f(path, h5::Mode::Read);
    const std::vector<double> back = f.root().read_doubles("values");
    ADD_FAILURE() << "a damaged dataset of " << n << " values was read without an error; first value "
                  << back.at(0) << " (written " << values[0] << ")";
  } catch (const h5::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("values"), std::string::npos) << what;
    EXPECT_NE(what.find("damaged"), std::string::npos) << what;
  }
  std::remove(path.c_str());
}

// 8 values: a small dataset (stored uncompressed); 5000: above the compression threshold of 4096 values.
INSTANTIATE_TEST_SUITE_P(SmallAndCompressed, DamagedDataset, ::testing::Values(std::size_t{8}, std::size_t{5000}));

}  // namespace
