#include "common/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;

using AtomicFileTest = slung::test::ScratchDirectoryTest;

TEST_F(AtomicFileTest, WritesAndReplacesWholeFile) {
  const std::string path = (dir_ / "out.txt").string();
  WriteFileAtomically(path, "first version, longer than the second\n");
  WriteFileAtomically(path, "second\n", {.fsync = true});
  EXPECT_EQ(ReadFile(path), "second\n");
  EXPECT_EQ(Listing(), std::set<std::string>{"out.txt"});  // no temporary left behind
}

TEST_F(AtomicFileTest, WriterAppearsOnlyOnCommit) {
  const std::string path = (dir_ / "pieces.txt").string();
  WriteFileAtomically(path, "old\n");
  {
    AtomicFileWriter writer(path);
    writer.Write("new ");
    writer.Write("text\n");
    EXPECT_EQ(ReadFile(path), "old\n");  // still the old file while pieces are written
    writer.Commit();
    EXPECT_THROW(writer.Write("more"), FileError);
  }
  EXPECT_EQ(ReadFile(path), "new text\n");
  {
    AtomicFileWriter abandoned(path);
    abandoned.Write("never committed");
  }
  EXPECT_EQ(ReadFile(path), "new text\n");
  EXPECT_EQ(Listing(), std::set<std::string>{"pieces.txt"});  // the temporary is removed
}

TEST_F(AtomicFileTest, MissingDirectoryThrowsNamingPathAndLeavesNothing) {
  const std::string path = (dir_ / "no_such_dir" / "out.csv").string();
  try {
    WriteFileAtomically(path, "data");
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(path));
    EXPECT_EQ(e.path(), path);
  }
  EXPECT_TRUE(Listing().empty());
}

TEST_F(AtomicFileTest, ReadOnlyDirectoryThrowsNamingPath) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
  const fs::path locked = dir_ / "locked";
  fs::create_directories(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  const std::string path = (locked / "out.csv").string();
  EXPECT_THAT([&] { WriteFileAtomically(path, "t,x\n0,1\n"); },
              ::testing::ThrowsMessage<FileError>(::testing::HasSubstr(path)));
  fs::permissions(locked, fs::perms::owner_all);
  EXPECT_TRUE(fs::is_empty(locked));
}

TEST_F(AtomicFileTest, ParentIsAFileThrows) {
  const std::string blocker = (dir_ / "plain_file").string();
  WriteFileAtomically(blocker, "x");
  const std::string path = blocker + "/out.csv";
  EXPECT_THROW(WriteFileAtomically(path, "t,x\n0,1\n"), FileError);
  EXPECT_EQ(Listing(), std::set<std::string>{"plain_file"});
}

TEST_F(AtomicFileTest, FailedRenameRemovesTemporaryFile) {
  // The temporary file is written fully, then rename onto a non-empty directory fails.
  const fs::path target = dir_ / "target";
  fs::create_directories(target / "child");
  try {
    WriteJson(target.string(), nlohmann::json{{"a", 1}});
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(target.string()));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("rename"));
  }
  EXPECT_EQ(Listing(), std::set<std::string>{"target"});
  EXPECT_TRUE(fs::is_directory(target / "child"));
}

TEST_F(AtomicFileTest, JsonIsIndentedWithNewline) {
  const std::string path = (dir_ / "m.json").string();
  WriteJson(path, nlohmann::json{{"b", 2}, {"a", std::nan("")}});
  EXPECT_EQ(ReadFile(path), "{\n  \"a\": null,\n  \"b\": 2\n}\n");
}

}  // namespace
}  // namespace slung
