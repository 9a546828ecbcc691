// Writes that appear whole or not at all, and never through a link planted next to the output.
#include "passivearm/experiments/io/atomic_write.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "passivearm/experiments/runner.hpp"
#include "passivearm/model/error.hpp"
#include "read_text.hpp"
#include "scratch_directory.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  return passivearm::testing::ScratchDirectory("atomic_" + name);
}

using passivearm::testing::ReadText;

// A killed run's temporary that someone replaced by a link to a file outside the folder: the
// next write removes the link, leaves its target alone and writes the file.
TEST(AtomicWrite, AStaleTemporaryLinkIsRemovedNotFollowed) {
  const fs::path dir = FreshDir("link");
  const fs::path outside = dir / "outside.txt";
  std::ofstream(outside) << "keep";
  fs::create_directory(dir / "out");
  const fs::path target = dir / "out" / "r.txt";
  const fs::path planted = dir / "out" / "r.txt.tmp.2147483647.0123456789abcdef";  // no such pid
  fs::create_symlink(outside, planted);
  WriteFileAtomically(target.string(), "new", false);
  EXPECT_EQ(ReadText(target), "new");
  EXPECT_EQ(ReadText(outside), "keep");
  EXPECT_FALSE(fs::exists(fs::symlink_status(planted)));
}

TEST(AtomicWrite, ATemporaryOfARunningProcessIsKept) {
  const fs::path dir = FreshDir("alive");
  const fs::path own = dir / ("r.txt.tmp." + std::to_string(::getpid()) + ".00");
  std::ofstream(own) << "in progress";
  WriteFileAtomically((dir / "r.txt").string(), "done", false);
  EXPECT_TRUE(fs::exists(own));
}

// The folder is read once, at the first write; each later write still removes its own file's
// stale temporaries from that listing, and only those.
TEST(AtomicWrite, EachWriteRemovesOnlyItsOwnFilesStaleTemporaries) {
  const fs::path dir = FreshDir("listing");
  const std::string dead = ".tmp.2147483647.0123456789abcdef";  // no such pid
  for (const char* name : {"a.txt", "b.txt", "c.txt"}) std::ofstream(dir / (name + dead)) << "x";
  const fs::path own = dir / ("b.txt.tmp." + std::to_string(::getpid()) + ".00");
  std::ofstream(own) << "in progress";
  WriteFileAtomically((dir / "a.txt").string(), "a", false);
  EXPECT_FALSE(fs::exists(dir / ("a.txt" + dead)));
  EXPECT_TRUE(fs::exists(dir / ("b.txt" + dead)));
  EXPECT_TRUE(fs::exists(dir / ("c.txt" + dead)));
  WriteFileAtomically((dir / "b.txt").string(), "b", false);
  EXPECT_FALSE(fs::exists(dir / ("b.txt" + dead)));
  EXPECT_TRUE(fs::exists(own));
  EXPECT_TRUE(fs::exists(dir / ("c.txt" + dead)));
  WriteFileAtomically((dir / "c.txt").string(), "c", false);
  EXPECT_FALSE(fs::exists(dir / ("c.txt" + dead)));
  EXPECT_EQ(ReadText(dir / "b.txt"), "b");
}

// What keeps a sweep's writes linear in its runs: the folder is not read again after the first
// write, so a temporary that appears later is left for the next process (docs/results.md).
TEST(AtomicWrite, AFolderIsReadOnceAtItsFirstWrite) {
  const fs::path dir = FreshDir("once");
  WriteFileAtomically((dir / "a.txt").string(), "a", false);
  const fs::path later = dir / "b.txt.tmp.2147483647.0123456789abcdef";  // no such pid
  std::ofstream(later) << "x";
  WriteFileAtomically((dir / "b.txt").string(), "b", false);
  EXPECT_EQ(ReadText(dir / "b.txt"), "b");
  EXPECT_TRUE(fs::exists(later));
  RemoveStaleTemporaries((dir / "b.txt").string());  // the explicit call reads the folder
  EXPECT_FALSE(fs::exists(later));
}

TEST(AtomicWrite, AnExistingFileOrLinkNeedsOverwrite) {
  const fs::path dir = FreshDir("exists");
  std::ofstream(dir / "a.txt") << "old";
  fs::create_symlink(dir / "nowhere", dir / "b.txt");  // dangling: still an entry
  for (const char* name : {"a.txt", "b.txt"}) {
    try {
      WriteFileAtomically((dir / name).string(), "new", false);
      ADD_FAILURE() << name << " was overwritten";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("--overwrite"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(ReadText(dir / "a.txt"), "old");
  WriteFileAtomically((dir / "a.txt").string(), "new", true);
  EXPECT_EQ(ReadText(dir / "a.txt"), "new");
  for (const auto& entry : fs::directory_iterator(dir))  // no temporary left behind
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos);
}

TEST(AtomicWrite, TemporaryNamesAreNotPredictable) {
  const std::string a = TemporaryPathFor("x.h5"), b = TemporaryPathFor("x.h5");
  EXPECT_NE(a, b);
  EXPECT_EQ(a.rfind("x.h5.tmp." + std::to_string(::getpid()) + ".", 0), 0u) << a;
}

// The HDF5 result goes the same way.
TEST(AtomicWrite, AResultFileIsNotWrittenThroughAPlantedLink) {
  const fs::path dir = FreshDir("result");
  const fs::path outside = dir / "outside.h5";
  std::ofstream(outside) << "keep";
  fs::create_directory(dir / "out");
  fs::create_symlink(outside, dir / "out" / "fig5b_ideal.h5.tmp.2147483647.ffff");
  RunOptions o;
  o.output_dir = (dir / "out").string();
  const RunReport r = RunExperimentFile(
      std::string(PASSIVEARM_SOURCE_DIR) + "/experiments/configs/fig5b_ideal.yaml", o);
  EXPECT_EQ(r.status, RunStatus::kOk);
  EXPECT_EQ(ReadText(outside), "keep");
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "fig5b_ideal.h5"));
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir / "out")) ++entries;
  EXPECT_EQ(entries, 1);
}

}  // namespace
}  // namespace passivearm::experiments
