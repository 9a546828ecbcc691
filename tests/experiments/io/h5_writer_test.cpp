// The in-memory HDF5 image that AtomicFile builds: its block size (from the expected size)
// changes how memory grows, never what is written.
#include "h5_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "read_text.hpp"
#include "scratch_directory.hpp"

namespace passivearm::experiments::h5 {
namespace {

namespace fs = std::filesystem;

// A file of about 1 MB of doubles and a string dataset, built with the given expectation.
void WriteSample(const fs::path& path, size_t expected_bytes, const std::vector<double>& values) {
  AtomicFile file(path.string(), /*overwrite=*/true, expected_bytes);
  H5::Group root = file.Root();
  WriteMatrix(root, "values", values.data(), values.size() / 4, 4, "1");
  WriteStrings(root, "names", {"alpha", "beta", std::string(5000, 'g')}, "");
  file.Commit();
}

TEST(AtomicFile, TheExpectedSizeChangesNoByteOfTheFile) {
  const fs::path dir = passivearm::testing::ScratchDirectory("h5_writer");
  std::vector<double> values(1 << 17);
  for (size_t k = 0; k < values.size(); ++k) values[k] = 0.5 * static_cast<double>(k) - 7.0;
  // Unknown (16 MB blocks), far too small (64 kB blocks: the image grows block by block), and
  // right.
  WriteSample(dir / "unknown.h5", 0, values);
  WriteSample(dir / "small.h5", 1, values);
  WriteSample(dir / "right.h5", values.size() * sizeof(double), values);
  const std::string unknown = passivearm::testing::ReadText(dir / "unknown.h5");
  EXPECT_GT(unknown.size(), values.size() * sizeof(double));
  EXPECT_EQ(passivearm::testing::ReadText(dir / "small.h5"), unknown);
  EXPECT_EQ(passivearm::testing::ReadText(dir / "right.h5"), unknown);

  // And it reads back: every value, and the long string whole.
  H5::H5File file((dir / "small.h5").string(), H5F_ACC_RDONLY);
  H5::DataSet ds = file.openDataSet("values");
  std::vector<double> back(values.size());
  ds.read(back.data(), H5::PredType::NATIVE_DOUBLE);
  EXPECT_EQ(back, values);
  H5::DataSet names = file.openDataSet("names");
  std::vector<char*> strings(3);
  const H5::StrType t = Utf8String();
  names.read(strings.data(), t);
  EXPECT_EQ(std::string(strings[2]), std::string(5000, 'g'));
  H5Dvlen_reclaim(t.getId(), names.getSpace().getId(), H5P_DEFAULT, strings.data());
}

}  // namespace
}  // namespace passivearm::experiments::h5
