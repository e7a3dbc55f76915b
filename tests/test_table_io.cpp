// Tables round-trip through CSV (17 digits) and HDF5 (bit for bit), with their metadata; a
// failed write leaves no file behind.
#include <filesystem>

#include <gtest/gtest.h>

#include "pendular/errors.hpp"
#include "src/io/atomic_file.hpp"
#include "src/io/table.hpp"

using namespace pendular;

namespace {
io::Table sample() {
  io::Table t;
  t.columns = {{"St", "-", "Stokes number", std::vector<double>{0.5, 1.0 / 3.0, 2e-300}},
               {"outcome", "-", "label", std::vector<std::string>{"rebound", "agglomerated", "rebound"}},
               {"e", "-", "restitution", std::vector<double>{0.0, 0.123456789012345678, 1.0}}};
  t.metadata = {{"case_name", "x"}, {"rtol", 1e-12}, {"case", {{"a", 1}}}};
  return t;
}

void expect_same(const io::Table& a, const io::Table& b) {
  ASSERT_EQ(a.columns.size(), b.columns.size());
  for (std::size_t i = 0; i < a.columns.size(); ++i) {
    EXPECT_EQ(a.columns[i].name, b.columns[i].name);
    EXPECT_EQ(a.columns[i].values, b.columns[i].values);  // exact: 17 digits round-trip
  }
  EXPECT_EQ(a.metadata, b.metadata);
}
}  // namespace

TEST(TableIO, CsvRoundTrip) {
  const auto path = (std::filesystem::temp_directory_path() / "pendular_table.csv").string();
  io::write_table(path, sample());
  expect_same(sample(), io::read_table(path));
}

TEST(TableIO, Hdf5RoundTripWithUnits) {
  const auto path = (std::filesystem::temp_directory_path() / "pendular_table.h5").string();
  io::write_table(path, sample());
  const io::Table back = io::read_table(path);
  expect_same(sample(), back);
  EXPECT_EQ(back.columns[0].description, "Stokes number");
  EXPECT_EQ(back.columns[0].unit, "-");
}

// A study's metadata passes the 64 KiB that an HDF5 attribute may hold in the original file
// format (71 kB for 18 SPH runs with their matched references): written and read back whole.
TEST(TableIO, Hdf5KeepsMetadataBeyond64KiB) {
  const auto path = (std::filesystem::temp_directory_path() / "pendular_table_large.h5").string();
  io::Table t = sample();
  for (int i = 0; i < 2000; ++i) t.metadata["runs"].push_back({{"name", "run_" + std::to_string(i)}, {"e", 0.1 * i}});
  ASSERT_GT(t.metadata.dump().size(), 65536u);
  io::write_table(path, t);
  expect_same(t, io::read_table(path));
}

TEST(TableIO, UnknownExtensionIsBadInput) {
  EXPECT_THROW(io::write_table("/tmp/pendular_table.xlsx", sample()), InputError);
  EXPECT_FALSE(std::filesystem::exists("/tmp/pendular_table.xlsx"));
}

TEST(TableIO, MissingFolderIsBadInputAndWritesNothing) {
  EXPECT_THROW(io::write_table("/tmp/pendular-no-such-dir/t.csv", sample()), InputError);
  EXPECT_FALSE(std::filesystem::exists("/tmp/pendular-no-such-dir"));
}

// Files that must appear together (a study's CSV, HDF5 and JSON) are written first and committed
// last: when a later one fails, none of them is there.
TEST(TableIO, FilesWrittenTogetherAppearOnlyWhenCommitted) {
  const auto dir = std::filesystem::temp_directory_path() / "pendular_table_together";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    io::AtomicFile csv(dir / "t.csv"), h5(dir / "t.h5");
    io::write_table(csv, sample());
    io::write_table(h5, sample());
    // the third file fails here: neither table is committed
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  {
    io::AtomicFile csv(dir / "t.csv"), h5(dir / "t.h5");
    io::write_table(csv, sample());
    io::write_table(h5, sample());
    EXPECT_FALSE(std::filesystem::exists(dir / "t.csv"));
    csv.commit();
    h5.commit();
  }
  expect_same(sample(), io::read_table((dir / "t.csv").string()));
  expect_same(sample(), io::read_table((dir / "t.h5").string()));
  std::filesystem::remove_all(dir);
}

TEST(TableIO, HostileTextRoundTripsThroughCsvAndHdf5) {
  io::Table t = sample();
  const std::vector<std::string> names = {"a,b", "say \"hi\"", "two\nlines", " padded ", "#hash", "µm ∅"};
  t.columns = {{"label", "-", "text", names}, {"x", "-", "number", std::vector<double>(names.size(), 0.25)}};
  t.metadata = {{"case_name", "a,b\n# not a comment"}, {"case", {{"name", "x\"y"}}}};
  for (const char* ext : {".csv", ".h5"}) {
    const auto path = (std::filesystem::temp_directory_path() / (std::string("pendular_hostile") + ext)).string();
    io::write_table(path, t);
    expect_same(t, io::read_table(path));
  }
}
