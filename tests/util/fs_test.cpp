// Atomic outputs (util/fs): nothing appears or changes at the destination before Commit, and an
// abandoned writer leaves no temporary file and the previous content intact.
#include "the_sean/util/fs.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "testing/test_utils.hpp"
#include "the_sean/util/error.hpp"

namespace the_sean {
namespace {

int Entries(const std::string& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.is_regular_file() ? 1 : 0;
  return n;
}

TEST(AtomicFileWriter, PublishesOnCommitOnly) {
  testing::TempDir dir("fs_atomic");
  const std::string path = dir / "sub/out.csv";
  AtomicFileWriter w(path);
  w.Write("a,b\n");
  w.Write("1,2\n");
  EXPECT_FALSE(FileExists(path));
  w.Commit();
  EXPECT_EQ(ReadFile(path), "a,b\n1,2\n");
  EXPECT_EQ(Entries(dir / "sub"), 1);  // no temporary file left
  EXPECT_THROW(w.Write("late"), IoError);
}

TEST(AtomicFileWriter, AbandonedWriterKeepsThePreviousFile) {
  testing::TempDir dir("fs_abandon");
  const std::string path = dir / "out.txt";
  WriteFileAtomic(path, "good\n");
  {
    AtomicFileWriter w(path);
    w.Write("half-written");
  }  // destroyed without Commit, e.g. by an exception in a run
  EXPECT_EQ(ReadFile(path), "good\n");
  EXPECT_EQ(Entries(dir.path()), 1);
}

TEST(AtomicFileWriter, UnwritableDirectoryIsAnIoError) {
  testing::TempDir dir("fs_bad");
  WriteFileAtomic(dir / "file", "x");
  EXPECT_THROW(AtomicFileWriter(dir / "file/inside.txt"), IoError);  // parent is a file
}

}  // namespace
}  // namespace the_sean
