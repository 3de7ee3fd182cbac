#include "analysis/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <string>

namespace slung {
namespace {

namespace fs = std::filesystem;

// A fresh, empty directory for one test, removed afterwards.
class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("slung_atomic_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::set<std::string> Listing() const {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      names.insert(entry.path().filename().string());
    }
    return names;
  }

  fs::path dir_;
};

TimeSeries Example() {
  TimeSeries s(2, {"x", "y"});
  s.Append(0.0, Eigen::Vector2d(1.0 / 3.0, -2.5e-12));
  s.Append(0.1, Eigen::Vector2d(12345.678901234, std::numeric_limits<double>::quiet_NaN()));
  s.Append(0.2, Eigen::Vector2d(-std::numeric_limits<double>::infinity(), 0.0));
  return s;
}

TEST_F(AtomicFileTest, WritesAndReplacesWholeFile) {
  const std::string path = (dir_ / "out.txt").string();
  WriteFileAtomically(path, "first version, longer than the second\n");
  WriteFileAtomically(path, "second\n", {.fsync = true});
  EXPECT_EQ(ReadFile(path), "second\n");
  EXPECT_EQ(Listing(), std::set<std::string>{"out.txt"});  // no temporary left behind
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
  EXPECT_THAT([&] { WriteCsv(path, Example()); },
              ::testing::ThrowsMessage<FileError>(::testing::HasSubstr(path)));
  fs::permissions(locked, fs::perms::owner_all);
  EXPECT_TRUE(fs::is_empty(locked));
}

TEST_F(AtomicFileTest, ParentIsAFileThrows) {
  const std::string blocker = (dir_ / "plain_file").string();
  WriteFileAtomically(blocker, "x");
  const std::string path = blocker + "/out.csv";
  EXPECT_THROW(WriteCsv(path, Example()), FileError);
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

TEST_F(AtomicFileTest, CsvFormatIsFixedAndRoundTrips) {
  const TimeSeries s = Example();
  const std::string text = FormatCsv(s);
  EXPECT_EQ(text,
            "t,x,y\n"
            "0,0.3333333333,-2.5e-12\n"
            "0.1,12345.6789,nan\n"
            "0.2,-inf,0\n");
  EXPECT_EQ(FormatCsv(s), text);  // same inputs, same bytes

  const std::string path = (dir_ / "s.csv").string();
  WriteCsv(path, s, 17);
  const TimeSeries r = ReadCsv(path);
  ASSERT_EQ(r.size(), s.size());
  EXPECT_EQ(r.labels(), s.labels());
  for (int k = 0; k < s.size(); ++k) {
    EXPECT_EQ(r.time(k), s.time(k));  // 17 digits round-trip doubles exactly
    for (int c = 0; c < 2; ++c) {
      if (std::isnan(s.value(k, c))) {
        EXPECT_TRUE(std::isnan(r.value(k, c)));
      } else {
        EXPECT_EQ(r.value(k, c), s.value(k, c));
      }
    }
  }
}

TEST_F(AtomicFileTest, UnlabelledColumnsGetNames) {
  TimeSeries s(2);
  s.Append(1.0, Eigen::Vector2d(2.0, 3.0));
  EXPECT_EQ(FormatCsv(s), "t,c0,c1\n1,2,3\n");
}

TEST_F(AtomicFileTest, MalformedCsvNamesSourceAndLine) {
  EXPECT_THAT([] { ParseCsv("t,x\n0,1\n0.1,abc\n", "run.csv"); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("run.csv:3")));
  EXPECT_THROW(ParseCsv("t,x\n0,1,2\n"), std::invalid_argument);
  EXPECT_THROW(ParseCsv("t,x\n1,1\n0,1\n"), std::invalid_argument);  // time goes backwards
  EXPECT_THROW(ParseCsv(""), std::invalid_argument);
  EXPECT_THROW(ReadCsv((dir_ / "absent.csv").string()), FileError);
}

TEST_F(AtomicFileTest, JsonIsIndentedWithNewline) {
  const std::string path = (dir_ / "m.json").string();
  WriteJson(path, nlohmann::json{{"b", 2}, {"a", std::nan("")}});
  EXPECT_EQ(ReadFile(path), "{\n  \"a\": null,\n  \"b\": 2\n}\n");
}

}  // namespace
}  // namespace slung
