// The HDF5 layer's integrity guarantee: a dataset or attribute whose stored bytes were damaged on disk is refused
// on reading, whatever its size, naming it (attributes below). Small datasets (the batch table, the checkpoint's generator state and step counters) were
// stored without any check before, so a flipped byte resumed or fitted silently with a wrong number; large ones
// had only zlib's check. Every dataset now carries HDF5's Fletcher-32 checksum (src/h5/h5file.cpp).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "h5_damage.hpp"
#include "h5file.hpp"

namespace {

using test_damage::first_data_byte;
using test_damage::flip_byte;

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

// ------------------------------------------------------------------------------------------ every dataset
// File::verify_datasets reads every dataset, in every group, through its checksum: what `dem run --resume` does
// to a finished run before taking it as done (reading its status and scene checked only the metadata, so a
// flipped byte in /profile or /particles data went unseen).
TEST(VerifyDatasets, ADamagedDatasetInASubgroupIsNamedAndAnIntactFilePasses) {
  const std::string path = (std::filesystem::temp_directory_path() / "h5_verify_datasets.h5").string();
  std::vector<double> small(8), large(5000);  // uncompressed and compressed, as in DamagedDataset
  for (std::size_t i = 0; i < large.size(); ++i) large[i] = 0.25 * static_cast<double>(i);
  for (std::size_t i = 0; i < small.size(); ++i) small[i] = 1.5 + static_cast<double>(i);
  {
    h5::File f(path, h5::Mode::Truncate);
    h5::Group root = f.root();
    root.write("top", small);
    h5::Group g = root.create_group("profile");
    g.create_group("branch").write("sigma_zz_Pa", large);
    g.write("empty", std::vector<double>{});  // no stored bytes: nothing to check, no error
    f.close();
  }
  EXPECT_EQ(h5::File(path, h5::Mode::Read).verify_datasets(), 3u);  // top, empty and sigma_zz_Pa
  for (const char* name : {"/profile/branch/sigma_zz_Pa", "/top"}) {
    SCOPED_TRACE(name);
    const haddr_t at = first_data_byte(path, name);
    ASSERT_NE(at, HADDR_UNDEF);
    flip_byte(path, at);
    try {
      const std::size_t n = h5::File(path, h5::Mode::Read).verify_datasets();
      ADD_FAILURE() << "a damaged " << name << " passed the check of " << n << " datasets";
    } catch (const h5::Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string("dataset '") + name + "' in " + path), std::string::npos) << what;
      EXPECT_NE(what.find("checksum"), std::string::npos) << what;  // HDF5's reason: the Fletcher-32 sum
      EXPECT_NE(what.find("damaged"), std::string::npos) << what;
    }
    flip_byte(path, at);  // undone (x ^ m ^ m = x): the file passes again
    EXPECT_EQ(h5::File(path, h5::Mode::Read).verify_datasets(), 3u);
  }
  std::remove(path.c_str());
}

// ------------------------------------------------------------------------------------------ attributes
// Attributes live in the file's metadata, which the 1.8 format dem writes checksums (object headers, the root's
// dense attribute storage in a fractal heap): HDF5 refuses a damaged one itself. The HDF5 layer took that
// refusal for "no such attribute" (H5Aexists < 0 read as false): a flipped byte in the scene text was reported
// as "missing attribute 'scene_yaml'", and a checkpoint as "written by an older dem", the path of files from
// before an attribute existed. Now it is an error naming the attribute and HDF5's reason.

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The offset of the only occurrence of `bytes` in the file (the test's values are chosen unique).
haddr_t only_occurrence(const std::string& path, const std::string& bytes) {
  const std::string all = file_bytes(path);
  const std::size_t at = all.find(bytes);
  if (at == std::string::npos || all.find(bytes, at + 1) != std::string::npos) return HADDR_UNDEF;
  return static_cast<haddr_t>(at);
}

// A scene-like text and a double of values found nowhere else in the file: the text on the root (dense attribute
// storage, File), the number on a subgroup (compact storage in its object header), as a run file has them.
const std::string kScene = [] {
  std::string s = "# the scene of tests/test_h5_checksum.cpp\n";
  for (int i = 0; i < 40; ++i) s += "key_" + std::to_string(i) + ": " + std::to_string(1000 + i) + "\n";
  return s;
}();
constexpr double kDiameter = 0.00212345678901234;

std::string write_attributes(const std::string& tag) {
  const std::string path = (std::filesystem::temp_directory_path() / ("h5_attr_" + tag + ".h5")).string();
  h5::File f(path, h5::Mode::Truncate);
  h5::Group root = f.root();
  root.set_attribute("kind", "run");
  root.set_attribute("scene_yaml", kScene);
  root.create_group("material").set_attribute("particle_diameter_m", kDiameter);
  f.close();
  return path;
}

void expect_damaged(const std::function<void()>& read, const std::string& name) {
  try {
    read();
    ADD_FAILURE() << "a damaged '" << name << "' was read, or reported absent, without an error";
  } catch (const h5::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'" + name), std::string::npos) << what;  // '/material' or 'scene_yaml'
    EXPECT_NE(what.find("checksum"), std::string::npos) << what;  // HDF5's reason
    EXPECT_NE(what.find("damaged"), std::string::npos) << what;
    EXPECT_EQ(what.find("missing"), std::string::npos) << what;
  }
}

TEST(DamagedAttribute, UndamagedReadBackExactly) {
  const std::string path = write_attributes("intact");
  const h5::File f(path, h5::Mode::Read);
  EXPECT_EQ(f.root().attribute_string("scene_yaml"), kScene);
  EXPECT_EQ(f.root().open_group("material").attribute_double("particle_diameter_m"), kDiameter);
  EXPECT_FALSE(f.root().has_attribute("no_such_attribute"));  // absent is still absent, not an error
  std::remove(path.c_str());
}

TEST(DamagedAttribute, SceneTextIsRefusedNamingItNotReportedAbsent) {
  const std::string path = write_attributes("scene");
  const haddr_t at = only_occurrence(path, "key_17: 1017");
  ASSERT_NE(at, HADDR_UNDEF);
  flip_byte(path, at + 8);  // a digit: the text would still be valid YAML
  const h5::File f(path, h5::Mode::Read);
  expect_damaged([&] { (void)f.root().has_attribute("scene_yaml"); }, "scene_yaml");
  expect_damaged([&] { (void)f.root().attribute_string("scene_yaml"); }, "scene_yaml");
  std::remove(path.c_str());
}

TEST(DamagedAttribute, NumberInAGroupIsRefusedNamingTheGroup) {
  const std::string path = write_attributes("number");
  std::string value(sizeof kDiameter, '\0');
  std::memcpy(value.data(), &kDiameter, sizeof kDiameter);
  const haddr_t at = only_occurrence(path, value);
  ASSERT_NE(at, HADDR_UNDEF);
  flip_byte(path, at);  // the lowest byte of the mantissa: a number only slightly off
  const h5::File f(path, h5::Mode::Read);
  expect_damaged([&] { (void)f.root().open_group("material").attribute_double("particle_diameter_m"); }, "/material");
  std::remove(path.c_str());
}

}  // namespace
