// Specimen files: a bit-for-bit round trip, same seed same specimen, and clear errors naming the file.
#include "specimen/regular_packing.h"
#include "specimen/specimen_file.h"

#include "io/hdf5_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace rockdem {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rockdem_test_specimen_" + std::to_string(::getpid()) + "_" + name)).string();
}

Specimen small_specimen(std::uint64_t seed, Lattice lattice = Lattice::HexagonalClosePacked) {
  RegularPackingParams p;
  p.lattice = lattice;
  p.radius = 3.5e-3;
  p.box = {Vec3(-0.02, -0.02, 0.0), Vec3(0.02, 0.02, 0.05)};
  p.seed = seed;
  return regular_packing(p);
}

// Bitwise equality of everything a specimen holds.
void expect_identical(const Specimen& a, const Specimen& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.bonds.size(), b.bonds.size());
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(std::memcmp(a.position.data(), b.position.data(), a.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.radius.data(), b.radius.data(), a.size() * sizeof(double)), 0);
  // An unbonded specimen has no bonds: data() may then be null, which memcmp must not be given (UBSan).
  EXPECT_TRUE(a.bonds.empty() ||
              std::memcmp(a.bonds.data(), b.bonds.data(), a.bonds.size() * sizeof(BondSpec)) == 0);
  EXPECT_EQ(std::memcmp(&a.box, &b.box, sizeof(Box)), 0);
  EXPECT_EQ(a.provenance.packing, b.provenance.packing);
  EXPECT_EQ(a.provenance.seed, b.provenance.seed);
  EXPECT_EQ(a.provenance.parameters, b.provenance.parameters);
  EXPECT_EQ(a.provenance.code_version, b.provenance.code_version);
}

void expect_error_naming(const std::string& path, const std::string& also) {
  try {
    read_specimen(path);
    FAIL() << "no error reading " << path;
  } catch (const SpecimenFileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(also), std::string::npos) << what;
  }
}

TEST(SpecimenFile, RoundTripBitForBit) {
  Specimen s = small_specimen(42);
  s.provenance.seed = 0xfedcba9876543210ULL;  // a seed above 2^63 survives the int64 attribute
  ASSERT_FALSE(s.bonds.empty());
  const std::string path = temp_path("roundtrip.h5");
  write_specimen(path, s);
  expect_identical(s, read_specimen(path));
  EXPECT_NE(s.provenance.code_version.find("rockdem"), std::string::npos);
  EXPECT_NE(s.provenance.parameters.find("packing = \"hcp\""), std::string::npos);
  std::filesystem::remove(path);
}

TEST(SpecimenFile, UnbondedSpecimenRoundTrips) {
  Specimen s = small_specimen(1, Lattice::SimpleCubic);
  s.bonds.clear();
  const std::string path = temp_path("unbonded.h5");
  write_specimen(path, s);
  expect_identical(s, read_specimen(path));
  std::filesystem::remove(path);
}

TEST(SpecimenFile, SameSeedSameSpecimenOtherSeedOtherStrengths) {
  const Specimen a = small_specimen(7), b = small_specimen(7), c = small_specimen(8);
  expect_identical(a, b);
  ASSERT_EQ(a.bonds.size(), c.bonds.size());
  EXPECT_NE(std::memcmp(a.bonds.data(), c.bonds.data(), a.bonds.size() * sizeof(BondSpec)), 0);
}

TEST(SpecimenFile, MissingFileIsNamed) {
  expect_error_naming(temp_path("does_not_exist.h5"), "cannot be opened");
}

TEST(SpecimenFile, CorruptFileIsNamed) {
  const std::string garbage = temp_path("garbage.h5");
  std::ofstream(garbage) << "this is not an HDF5 file\n";
  expect_error_naming(garbage, "cannot be opened");

  // A real specimen file cut to half its length.
  const std::string cut = temp_path("truncated.h5");
  write_specimen(cut, small_specimen(3));
  std::filesystem::resize_file(cut, std::filesystem::file_size(cut) / 2);
  expect_error_naming(cut, "specimen file");
  std::filesystem::remove(garbage);
  std::filesystem::remove(cut);
}

TEST(SpecimenFile, OtherHdf5AndInconsistentContentAreNamed) {
  const std::string other = temp_path("other.h5");
  {
    Hdf5File f(other, Hdf5File::Mode::Create);
    f.write("/data", std::vector<double>{1, 2, 3});
  }
  expect_error_naming(other, "not a rockdem specimen");
  // A run file is a specimen file too (its /specimen group): reuse of an earlier run's specimen.

  // A bond to a particle that is not in the specimen.
  Specimen s = small_specimen(3);
  s.bonds.push_back({0, 999999, 1.0, 1.0});
  const std::string bad = temp_path("badbond.h5");
  write_specimen(bad, s);
  expect_error_naming(bad, "bond (0, 999999)");

  // A dataset missing.
  {
    Hdf5File f(bad, Hdf5File::Mode::Create);
    f.set_attribute("/", "format", std::string("rockdem-specimen"));
    f.set_attribute("/", "format_version", std::int64_t{2});
    f.write("/specimen/id", std::vector<std::uint32_t>{0});
  }
  expect_error_naming(bad, "/specimen/position");
  std::filesystem::remove(other);
  std::filesystem::remove(bad);
}

}  // namespace
}  // namespace rockdem
